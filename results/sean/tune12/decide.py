#!/usr/bin/python3
"""Round 12's rule (README): AA with gain 0.1 and lower r_idle_track vs the current preset on the 6 tuning
twins (round 11's gain 0.1 with r_idle_track 0.9 is listed for comparison, not a candidate).

Usage: /usr/bin/python3 -B results/sean/tune12/decide.py"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import TUNING_TWINS, Runs, targets_rule  # noqa: E402

twins = TUNING_TWINS
settings = ["aa-g0.1-rt0.5", "aa-g0.1-rt0.6", "aa-g0.1-rt0.7"]
runs = Runs(here)
runs.load("../tune6", "esvo2")
runs.load("../tune6", "aa-rt0.9-cap5", "aa")
for n in settings:
    runs.load(".", n)
runs.load("../tune11", "aa-g0.1", "aa-g0.1-rt0.9")

targets_rule(runs, twins, "aa", "esvo2", settings, shown=["aa-g0.1-rt0.9"])
