name: twins
binary: /work/lead/build/apps/the_sean_bench
out: /work/main/results/twins-full
seeds: 1
threads: 1
sequences:
- name: rpg_box
  path: /work/tw/full/rpg_box
- name: rpg_monitor
  path: /work/tw/full/rpg_monitor
- name: rpg_bin
  path: /work/tw/full/rpg_bin
- name: rpg_desk
  path: /work/tw/full/rpg_desk
- name: mvsec_indoor_flying1
  path: /work/tw/full/mvsec_indoor_flying1
- name: mvsec_indoor_flying2
  path: /work/tw/full/mvsec_indoor_flying2
- name: mvsec_indoor_flying3
  path: /work/tw/full/mvsec_indoor_flying3
- name: dsec_zurich_city_04b
  path: /work/tw/full/dsec_zurich_city_04b
- name: dsec_zurich_city_04e
  path: /work/tw/full/dsec_zurich_city_04e
- name: dsec_zurich_city_04a
  path: /work/tw/full/dsec_zurich_city_04a
methods:
- name: esvo
  method: esvo
- name: esvo2
  method: esvo2
- name: ts-the-sean
  method: ts-the-sean
- name: aa-the-sean
  method: aa-the-sean
- name: aa-the-sean-sean-none
  method: aa-the-sean
  sean: none
- name: aa-the-sean-sean-map
  method: aa-the-sean
  sean: map
- name: aa-the-sean-sean-track
  method: aa-the-sean
  sean: track
- name: ts-event-count
  method: ts-event-count
- name: aa-event-count
  method: aa-event-count
