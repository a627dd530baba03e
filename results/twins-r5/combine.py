#!/usr/bin/python3
"""results/twins-r5/runs.csv: the round-5 presets (results/sean/tune5: AA r_idle_track 0.7, cell 32;
TS unchanged) next to their fixed-rate baselines.

  esvo, esvo2                 <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean                 <- ../twins-r4/ts (the unchanged TS preset)
  aa-the-sean                 <- aa/ (aa-the-sean-r5), seeds 0-2
  aa-the-sean-sean-map        <- ../twins-r4/ablation (`--sean map` does not read r_idle_track: the
                                 run with this preset is byte-identical, checked on rpg_desk seed 0)
  aa-the-sean-sean-track      <- ablation/ (seed 0)
  aa-the-sean-sean-none       <- the esvo2 rows (as in ../twins-r4)

Usage: /usr/bin/python3 -B results/twins-r5/combine.py
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb.merge import combine_with_baselines  # noqa: E402

combine_with_baselines(here, [
    ("../twins-r4/ts", {"ts-the-sean-final": "ts-the-sean"}),
    ("aa", {"aa-the-sean-r5": "aa-the-sean"}),
    ("../twins-r4/ablation", {"aa-the-sean-r4-sean-map": "aa-the-sean-sean-map"}),
    ("ablation", {"aa-the-sean-r5-sean-track": "aa-the-sean-sean-track"})])
