name: sean-tune5
binary: /work/bin_t5/the_sean_bench
out: /work/main/results/sean/tune5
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
- name: aa-c32-rt0.7
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.7
- name: aa-c32-rt0.8
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.8
- name: aa-c32-rt0.9
  method: aa-the-sean
  sets:
    trigger.sean.reward.r_idle_track: 0.9
