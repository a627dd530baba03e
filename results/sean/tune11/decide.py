#!/usr/bin/python3
"""Round 11's rule (README): input gains vs the current presets on the 6 tuning twins.

Usage: /usr/bin/python3 -B results/sean/tune11/decide.py"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import TUNING_TWINS, Runs, targets_rule  # noqa: E402

twins = TUNING_TWINS
gains = ["0.5", "0.2", "0.1"]
runs = Runs(here)
runs.load("../tune7", "esvo")
runs.load("../tune6", "esvo2")
runs.load("../tune7", "ts-cap0", "ts")
runs.load("../tune6", "aa-rt0.9-cap5", "aa")
for m in ["ts", "aa"]:
    for g in gains:
        runs.load(".", "%s-g%s" % (m, g))

for m, b in [("ts", "esvo"), ("aa", "esvo2")]:
    targets_rule(runs, twins, m, b, ["%s-g%s" % (m, g) for g in gains])
