name: twins-quick
binary: /work/main/build/apps/the_sean_bench
out: /work/main/results/twins-quick
seeds: 1
threads: 1
sequences:
- name: rpg_box
  path: /work/main/build/twins/quick-2s/rpg_box
- name: rpg_monitor
  path: /work/main/build/twins/quick-2s/rpg_monitor
- name: rpg_bin
  path: /work/main/build/twins/quick-2s/rpg_bin
- name: rpg_desk
  path: /work/main/build/twins/quick-2s/rpg_desk
- name: mvsec_indoor_flying1
  path: /work/main/build/twins/quick-2s/mvsec_indoor_flying1
- name: mvsec_indoor_flying2
  path: /work/main/build/twins/quick-2s/mvsec_indoor_flying2
- name: mvsec_indoor_flying3
  path: /work/main/build/twins/quick-2s/mvsec_indoor_flying3
- name: dsec_zurich_city_04a
  path: /work/main/build/twins/quick-2s/dsec_zurich_city_04a
- name: dsec_zurich_city_04b
  path: /work/main/build/twins/quick-2s/dsec_zurich_city_04b
- name: dsec_zurich_city_04c
  path: /work/main/build/twins/quick-2s/dsec_zurich_city_04c
- name: dsec_zurich_city_04d
  path: /work/main/build/twins/quick-2s/dsec_zurich_city_04d
- name: dsec_zurich_city_04e
  path: /work/main/build/twins/quick-2s/dsec_zurich_city_04e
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
