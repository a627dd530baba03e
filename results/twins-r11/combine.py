#!/usr/bin/python3
"""results/twins-r11/runs.csv: the round-11 presets (results/sean/tune11: TS input_gain 0.1; AA unchanged from
round 6) next to their fixed-rate baselines.

  esvo, esvo2                 <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean                 <- ts/ (ts-the-sean-r11), seeds 0-2
  aa-the-sean                 <- ../twins-r6/aa (aa-the-sean-r6: the AA preset is unchanged)
  aa-the-sean-sean-map        <- ../twins-r4/ablation (as in ../twins-r6)
  aa-the-sean-sean-track      <- ../twins-r6/ablation (seed 0)
  aa-the-sean-sean-none       <- the esvo2 rows

Usage: /usr/bin/python3 -B results/twins-r11/combine.py
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb.merge import combine_with_baselines  # noqa: E402

combine_with_baselines(here, [
    ("ts", {"ts-the-sean-r11": "ts-the-sean"}),
    ("../twins-r6/aa", {"aa-the-sean-r6": "aa-the-sean"}),
    ("../twins-r4/ablation", {"aa-the-sean-r4-sean-map": "aa-the-sean-sean-map"}),
    ("../twins-r6/ablation", {"aa-the-sean-r6-sean-track": "aa-the-sean-sean-track"})])
