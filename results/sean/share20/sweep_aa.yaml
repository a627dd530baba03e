name: share20-aa
binary: /work/bin_s20/the_sean_bench
out: /work/share20/aa
seeds: 3
threads: 1
sequences:
- name: rpg_box
  path: /work/tw/full27/rpg_box
- name: rpg_monitor
  path: /work/tw/full27/rpg_monitor
- name: rpg_bin
  path: /work/tw/full27/rpg_bin
- name: rpg_desk
  path: /work/tw/full27/rpg_desk
- name: mvsec_indoor_flying1
  path: /work/tw/full27/mvsec_indoor_flying1
- name: mvsec_indoor_flying2
  path: /work/tw/full27/mvsec_indoor_flying2
- name: mvsec_indoor_flying3
  path: /work/tw/full27/mvsec_indoor_flying3
- name: dsec_zurich_city_04b
  path: /work/tw/full27/dsec_zurich_city_04b
- name: dsec_zurich_city_04e
  path: /work/tw/full27/dsec_zurich_city_04e
- name: dsec_zurich_city_04c
  path: /work/tw/full27/dsec_zurich_city_04c
- name: dsec_zurich_city_04d
  path: /work/tw/full27/dsec_zurich_city_04d
- name: dsec_zurich_city_04a
  path: /work/tw/full27/dsec_zurich_city_04a
methods:
- name: aa-the-sean-r12
  method: aa-the-sean
