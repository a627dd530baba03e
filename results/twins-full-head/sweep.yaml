name: twins-head
binary: /work/lead2/build/apps/the_sean_bench
out: /work/main/results/twins-full-head
seeds: 1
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
methods:
- name: ts-the-sean
  method: ts-the-sean
- name: esvo
  method: esvo
- name: aa-the-sean
  method: aa-the-sean
- name: esvo2
  method: esvo2
# Re-run after the first pass: the 6 MVSEC esvo2 / aa-the-sean jobs, after configs/mapping/esvo2_mvsec.yaml
# switched aa_sort_recency back off (the first pass had it on: esvo2 APE 6.3 / 8.3 / 10.1 cm on
# indoor_flying1/2/3; off: 5.8 / 5.7 / 5.6 cm). The binary is the one of the final commit.
