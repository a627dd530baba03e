name: sean_b_dsec
out: /work/main/results/sean/b_dsec
sequences:
- name: dsec_zurich_city_04a
  path: /work/tw/sean_dsec_zurich_city_04a_2s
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
threads: 1
