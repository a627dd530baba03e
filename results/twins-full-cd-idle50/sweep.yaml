name: twins-cd-idle50
binary: /work/lead2/build/apps/the_sean_bench
out: /work/main/results/twins-full-cd-idle50
seeds: 3
threads: 1
sets:
  trigger.sean.max_idle_ticks_map: 50
sequences:
- name: dsec_zurich_city_04c
  path: /work/tw/full/dsec_zurich_city_04c
- name: dsec_zurich_city_04d
  path: /work/tw/full/dsec_zurich_city_04d
methods:
- name: ts-the-sean-idle50
  method: ts-the-sean
- name: aa-the-sean-idle50
  method: aa-the-sean
