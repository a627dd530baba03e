name: twins-cd
binary: /work/lead2/build/apps/the_sean_bench
out: /work/main/results/twins-full-cd
seeds: 3
threads: 1
sequences:
- name: dsec_zurich_city_04c
  path: /work/tw/full/dsec_zurich_city_04c
- name: dsec_zurich_city_04d
  path: /work/tw/full/dsec_zurich_city_04d
methods:
- name: esvo2
  method: esvo2
- name: esvo
  method: esvo
- name: aa-the-sean
  method: aa-the-sean
- name: ts-the-sean
  method: ts-the-sean
