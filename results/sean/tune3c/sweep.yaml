name: sean-tune3c
binary: /work/bin_dc4f4ff/the_sean_bench
out: /work/main/results/sean/tune3c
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
- name: aa-rt0.7
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 0.7
- name: aa-rm2.4
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_map: 2.4
- name: aa-rm2.4-rt0.8
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_map: 2.4
    trigger.sean.reward.r_idle_track: 0.8
- name: aa-rm3.0
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_map: 3.0
