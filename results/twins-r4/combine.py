#!/usr/bin/python3
"""results/twins-r4/runs.csv: the round-4 presets (results/sean/tune4: AA cell_px 32, TS unchanged)
next to their fixed-rate baselines.

  esvo, esvo2              <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean              <- ts/ (ts-the-sean-final: the twins-final preset, rerun with this binary)
  aa-the-sean              <- aa/ (aa-the-sean-r4: cell_px 32), seeds 0-2
  aa-the-sean-sean-map/track <- ablation/ (seed 0, cell_px 32)
  (aa16/: the twins-final AA preset (cell_px 16) rerun with this binary, for the cost comparison;
   not in runs.csv)
  aa-the-sean-sean-none    <- the esvo2 rows (`--method aa-the-sean --sean none` gives a trajectory
                              byte-identical to esvo2's: checked on rpg_desk seed 0)

run_dir is rewritten relative to this folder, so `scripts/sweep.py tables|plots results/twins-r4`
read every run's ops.csv / timing.csv / decisions.csv where it is.
Usage: /usr/bin/python3 -B results/twins-r4/combine.py
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb.merge import combine_with_baselines  # noqa: E402

combine_with_baselines(here, [
    ("ts", {"ts-the-sean-final": "ts-the-sean"}),
    ("aa", {"aa-the-sean-r4": "aa-the-sean"}),
    ("ablation", {"aa-the-sean-r4-sean-map": "aa-the-sean-sean-map",
                  "aa-the-sean-r4-sean-track": "aa-the-sean-sean-track"})])
