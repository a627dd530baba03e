name: sean-tune9
binary: /work/bin_t9/the_sean_bench
out: /work/main/results/sean/tune9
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
methods:
- name: esvo-cv
  method: esvo
  sets:
    tracking.motion_prior: constant_velocity
- name: esvo2-cv
  method: esvo2
  sets:
    tracking.motion_prior: constant_velocity
- name: ts-cv
  method: ts-the-sean
  sets:
    tracking.motion_prior: constant_velocity
- name: aa-cv
  method: aa-the-sean
  sets:
    tracking.motion_prior: constant_velocity
