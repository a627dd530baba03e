name: sean-tune3
binary: /work/bin_dc4f4ff/the_sean_bench
out: /work/main/results/sean/tune3
seeds: 2
threads: 1
sequences:
- name: rpg_box_s101
  path: /work/tw/tune3/rpg_box_s101
- name: rpg_monitor_s102
  path: /work/tw/tune3/rpg_monitor_s102
- name: mvsec1_post_s103
  path: /work/tw/tune3/mvsec1_post_s103
- name: mvsec3_post_s104
  path: /work/tw/tune3/mvsec3_post_s104
- name: dsec_a_post_s105
  path: /work/tw/tune3/dsec_a_post_s105
- name: dsec_e_post_s106
  path: /work/tw/tune3/dsec_e_post_s106
methods:
- esvo
- esvo2
- name: ts-rt0.6
  method: ts-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
- name: ts-rt0.8
  method: ts-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 0.8
- name: ts-rt1.0
  method: ts-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 1.0
- name: aa-rt0.6
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
- name: aa-rt0.8
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 0.8
- name: aa-rt1.0
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 1.0
