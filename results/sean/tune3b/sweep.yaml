name: sean-tune3b
binary: /work/bin_dc4f4ff/the_sean_bench
out: /work/main/results/sean/tune3b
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
- name: ts-rt0.7
  method: ts-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 0.7
- name: ts-rt0.9
  method: ts-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 0.9
- name: aa-rt0.4
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_track: 0.4
- name: aa-rm1.6
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 50
    trigger.sean.reward.r_idle_map: 1.6
- name: aa-idle20
  method: aa-the-sean
  sets:
    trigger.sean.max_idle_ticks_map: 20
- name: aa-map-only
  method: aa-the-sean
  sean: map
  sets:
    trigger.sean.max_idle_ticks_map: 50
- name: aa-track-only
  method: aa-the-sean
  sean: track
  sets:
    trigger.sean.max_idle_ticks_map: 50
