name: sean_main
out: /work/main/results/sean/main
sequences:
- name: rpg_box
  path: /work/tw/demo
- name: mvsec_indoor_flying1
  path: /work/tw/mvsec1_3s
- name: dsec_zurich_city_04a
  path: /work/tw/sean_dsec_zurich_city_04a_2s
methods:
- esvo
- ts-the-sean
- esvo2
- aa-the-sean
- ts-event-count
seeds:
- 1
- 2
- 3
threads: 1
