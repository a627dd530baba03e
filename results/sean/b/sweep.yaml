name: sean_b
out: /work/main/results/sean/b
sequences:
- name: rpg_box
  path: /work/tw/demo
- name: mvsec_indoor_flying1
  path: /work/tw/mvsec1_3s
methods:
- ts-the-sean
- aa-the-sean
sets:
  trigger.sean.reward.r_idle_map: 1.8
  trigger.sean.reward.r_idle_track: 0.6
  trigger.sean.reward.idle_decay: per_tick
  trigger.sean.network.idle_input_ticks: 10
seeds:
- 1
- 2
- 3
threads: 1
