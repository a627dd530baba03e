name: sean_ablation
out: /work/main/results/sean/ablation
sequences:
- name: rpg_box
  path: /work/tw/demo
- name: dsec_zurich_city_04a
  path: /work/tw/sean_dsec_zurich_city_04a_2s
methods:
- name: aa-the-sean-map
  method: aa-the-sean
  sean: map
- name: aa-the-sean-track
  method: aa-the-sean
  sean: track
- name: aa-the-sean-none
  method: aa-the-sean
  sean: none
sets:
  trigger.sean.reward.r_idle_map: 1.8
  trigger.sean.reward.r_idle_track: 0.6
  trigger.sean.reward.idle_decay: per_tick
  trigger.sean.network.idle_input_ticks: 10
seeds:
- 1
threads: 1
