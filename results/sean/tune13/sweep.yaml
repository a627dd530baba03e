name: sean-tune13
binary: /work/bin_s20/the_sean_bench
out: /work/main/results/sean/tune13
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
- name: esvo
  method: esvo
- name: ts
  method: ts-the-sean
- name: ts-c32
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 32
- name: ts-c32-g0.5
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.network.input_gain: 0.5
- name: ts-c32-g0.2
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.network.input_gain: 0.2
