name: sean-tune12
binary: /work/bin_t13/the_sean_bench
out: /work/main/results/sean/tune12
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
- name: aa-g0.1-rt0.5
  method: aa-the-sean
  sets:
    trigger.sean.network.input_gain: 0.1
    trigger.sean.reward.r_idle_track: 0.5
- name: aa-g0.1-rt0.6
  method: aa-the-sean
  sets:
    trigger.sean.network.input_gain: 0.1
    trigger.sean.reward.r_idle_track: 0.6
- name: aa-g0.1-rt0.7
  method: aa-the-sean
  sets:
    trigger.sean.network.input_gain: 0.1
    trigger.sean.reward.r_idle_track: 0.7
