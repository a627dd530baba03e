name: sean-tune6
binary: /work/bin_t6/the_sean_bench
out: /work/main/results/sean/tune6
seeds: 4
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
- name: esvo2
  method: esvo2
- name: aa-rt0.7-cap0
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.7
    trigger.sean.max_idle_ticks_track: 0
- name: aa-rt0.7-cap3
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.7
    trigger.sean.max_idle_ticks_track: 3
- name: aa-rt0.7-cap5
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.7
    trigger.sean.max_idle_ticks_track: 5
- name: aa-rt0.8-cap0
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.8
    trigger.sean.max_idle_ticks_track: 0
- name: aa-rt0.8-cap3
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.8
    trigger.sean.max_idle_ticks_track: 3
- name: aa-rt0.8-cap5
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.8
    trigger.sean.max_idle_ticks_track: 5
- name: aa-rt0.9-cap0
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.9
    trigger.sean.max_idle_ticks_track: 0
- name: aa-rt0.9-cap3
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.9
    trigger.sean.max_idle_ticks_track: 3
- name: aa-rt0.9-cap5
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.9
    trigger.sean.max_idle_ticks_track: 5
- name: aa-rt1.0-cap0
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 1.0
    trigger.sean.max_idle_ticks_track: 0
- name: aa-rt1.0-cap3
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 1.0
    trigger.sean.max_idle_ticks_track: 3
- name: aa-rt1.0-cap5
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 1.0
    trigger.sean.max_idle_ticks_track: 5
