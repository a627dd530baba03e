#!/usr/bin/python3
"""results/twins-final/runs.csv: the final-preset THE-SEAN runs next to their fixed-rate baselines.

  esvo, esvo2              <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean, aa-the-sean <- ts/ and aa/ (variants ts-the-sean-final / aa-the-sean-final), seeds 0-2
  aa-the-sean-sean-map/track <- ablation/ (seed 0)
  aa-the-sean-sean-none    <- the esvo2 rows (`--method aa-the-sean --sean none` gives a trajectory
                              byte-identical to esvo2's: checked on rpg_desk seed 0)

run_dir is rewritten relative to this folder, so `scripts/sweep.py tables|plots results/twins-final`
read every run's ops.csv / timing.csv / decisions.csv where it is.
Usage: /usr/bin/python3 -B results/twins-final/combine.py
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb.merge import combine_with_baselines  # noqa: E402

combine_with_baselines(here, [
    ("ts", {"ts-the-sean-final": "ts-the-sean"}),
    ("aa", {"aa-the-sean-final": "aa-the-sean"}),
    ("ablation", {"aa-the-sean-sean-map": "aa-the-sean-sean-map",
                  "aa-the-sean-sean-track": "aa-the-sean-sean-track"})])
