#!/usr/bin/python3
"""results/twins-r12/runs.csv: the round-12 presets (results/sean/tune12: AA input_gain 0.1, r_idle_track 0.7; TS
unchanged) next to their fixed-rate baselines.

  esvo, esvo2                 <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean                 <- ts/ (ts-the-sean-r12: the unchanged TS preset rerun with this binary; trajectories
                                 and decisions byte-identical to ../twins-r4/ts, timings of this machine state)
  aa-the-sean                 <- aa/ (aa-the-sean-r12), seeds 0-2
  aa-the-sean-sean-map        <- ablation/ (seed 0; the gain changes the mapping agent too)
  aa-the-sean-sean-track      <- ablation/ (seed 0)
  aa-the-sean-sean-none       <- the esvo2 rows

Usage: /usr/bin/python3 -B results/twins-r12/combine.py
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb.merge import combine_with_baselines  # noqa: E402

combine_with_baselines(here, [
    ("ts", {"ts-the-sean-r12": "ts-the-sean"}),
    ("aa", {"aa-the-sean-r12": "aa-the-sean"}),
    ("ablation", {"aa-the-sean-r12-sean-map": "aa-the-sean-sean-map",
                  "aa-the-sean-r12-sean-track": "aa-the-sean-sean-track"})])
