name: twins-head
binary: /work/lead2/build/apps/the_sean_bench
out: /work/main/results/twins-full-head
seeds: 3
threads: 1
sequences:
- name: dsec_zurich_city_04b
  path: /work/tw/full/dsec_zurich_city_04b
- name: dsec_zurich_city_04e
  path: /work/tw/full/dsec_zurich_city_04e
- name: mvsec_indoor_flying1
  path: /work/tw/full/mvsec_indoor_flying1
- name: mvsec_indoor_flying2
  path: /work/tw/full/mvsec_indoor_flying2
- name: mvsec_indoor_flying3
  path: /work/tw/full/mvsec_indoor_flying3
- name: rpg_box
  path: /work/tw/full/rpg_box
- name: rpg_monitor
  path: /work/tw/full/rpg_monitor
- name: rpg_bin
  path: /work/tw/full/rpg_bin
- name: rpg_desk
  path: /work/tw/full/rpg_desk
- name: dsec_zurich_city_04a
  path: /work/tw/full/dsec_zurich_city_04a
methods:
- name: ts-the-sean
  method: ts-the-sean
- name: esvo
  method: esvo
- name: aa-the-sean
  method: aa-the-sean
- name: esvo2
  method: esvo2
