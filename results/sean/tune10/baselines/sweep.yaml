name: sean-tune10-baselines
binary: /work/bin_t10/the_sean_bench
out: /work/main/results/sean/tune10/baselines
seeds:
- 0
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
- name: esvo-cap1t
  method: esvo
  sets:
    tracking.motion_prior: constant_velocity
    tracking.prior_max_extrapolation_ms: 10
- name: esvo2-cap1t
  method: esvo2
  sets:
    tracking.motion_prior: constant_velocity
    tracking.prior_max_extrapolation_ms: 10
