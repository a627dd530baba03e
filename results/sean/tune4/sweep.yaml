name: sean-tune4
binary: /work/bin_tune4/the_sean_bench
out: /work/main/results/sean/tune4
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
- name: ts-c16-ne01
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 16
    trigger.sean.reward.ne_norm_rate: 0.01
- name: ts-c16-ne001
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 16
    trigger.sean.reward.ne_norm_rate: 0.001
- name: ts-c16-ne0
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 16
    trigger.sean.reward.ne_norm_rate: 0.0
- name: ts-c32-ne01
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.reward.ne_norm_rate: 0.01
- name: ts-c32-ne001
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.reward.ne_norm_rate: 0.001
- name: ts-c32-ne0
  method: ts-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.reward.ne_norm_rate: 0.0
- name: aa-c16-ne01
  method: aa-the-sean
  sets:
    trigger.sean.network.cell_px: 16
    trigger.sean.reward.ne_norm_rate: 0.01
- name: aa-c16-ne001
  method: aa-the-sean
  sets:
    trigger.sean.network.cell_px: 16
    trigger.sean.reward.ne_norm_rate: 0.001
- name: aa-c16-ne0
  method: aa-the-sean
  sets:
    trigger.sean.network.cell_px: 16
    trigger.sean.reward.ne_norm_rate: 0.0
- name: aa-c32-ne01
  method: aa-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.reward.ne_norm_rate: 0.01
- name: aa-c32-ne001
  method: aa-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.reward.ne_norm_rate: 0.001
- name: aa-c32-ne0
  method: aa-the-sean
  sets:
    trigger.sean.network.cell_px: 32
    trigger.sean.reward.ne_norm_rate: 0.0
