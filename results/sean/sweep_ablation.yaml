# Table III ablation (AA-THE-SEAN with the mapping / tracking SEAN on or off) on the RPG and DSEC
# twins, 3 seeds. `both` and the esvo2 baseline are in sweep_main.yaml.
name: sean_ablation
out: /work/main/results/sean/ablation
sequences:
  - {name: rpg_box, path: /work/tw/demo}
  - {name: dsec_zurich_city_04a, path: /work/tw/sean_dsec_zurich_city_04a_2s}
methods:
  - {name: aa-the-sean-map, method: aa-the-sean, sean: map}
  - {name: aa-the-sean-track, method: aa-the-sean, sean: track}
  - {name: aa-the-sean-none, method: aa-the-sean, sean: none}
seeds: [1, 2, 3]
threads: 1
