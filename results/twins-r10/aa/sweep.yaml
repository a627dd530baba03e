name: twins-r10-aa
binary: /work/bin_t11/the_sean_bench
out: /work/main/results/twins-r10/aa
seeds: 3
threads: 1
sequences:
- name: dsec_zurich_city_04b
  path: /work/tw/full/dsec_zurich_city_04b
- name: dsec_zurich_city_04e
  path: /work/tw/full/dsec_zurich_city_04e
- name: dsec_zurich_city_04c
  path: /work/tw/full/dsec_zurich_city_04c
- name: dsec_zurich_city_04d
  path: /work/tw/full/dsec_zurich_city_04d
- name: dsec_zurich_city_04a
  path: /work/tw/full/dsec_zurich_city_04a
methods:
- name: aa-the-sean-r10
  method: aa-the-sean
