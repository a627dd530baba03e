# Table III ablation (AA-THE-SEAN with the mapping / tracking SEAN on or off) on the RPG and DSEC
# twins, one seed (seed 1; the DSEC runs take ~4 min each on the shared machine). `both` is in sweep_b*.yaml, the esvo2 baseline in sweep_main.yaml.
name: sean_ablation
out: /work/main/results/sean/ablation
sequences:
  - {name: rpg_box, path: /work/tw/demo}
  - {name: dsec_zurich_city_04a, path: /work/tw/sean_dsec_zurich_city_04a_2s}
methods:
  - {name: aa-the-sean-map, method: aa-the-sean, sean: map}
  - {name: aa-the-sean-track, method: aa-the-sean, sean: track}
  - {name: aa-the-sean-none, method: aa-the-sean, sean: none}
sets:  # the committed THE-SEAN settings (see sweep_b.yaml)
  trigger.sean.reward.r_idle_map: 1.8
  trigger.sean.reward.r_idle_track: 0.6
  trigger.sean.reward.idle_decay: per_tick
  trigger.sean.network.idle_input_ticks: 10
seeds: [1]
threads: 1
