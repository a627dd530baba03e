#!/usr/bin/python3
"""Round 13's rule (README): TS-THE-SEAN with 32 px cells (gains 2.0 / 0.5 / 0.2) vs the preset (16 px),
all against esvo on the 6 tuning twins; plus the reproduction check of esvo and the preset against
round 7 (same configuration, binary of 2026-12-15).

Usage: /usr/bin/python3 -B results/sean/tune13/decide.py"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import TUNING_TWINS, Runs  # noqa: E402

twins = TUNING_TWINS
candidates = ["ts-c32", "ts-c32-g0.5", "ts-c32-g0.2"]
runs = Runs(here)
for n in ["esvo", "ts"] + candidates:
    runs.load(".", n)
runs.load("../tune7", "esvo", "esvo-r7")
runs.load("../tune7", "ts-cap0", "ts-r7")

print("## Reproduction: this round vs round 7 (seed means, APE cm / TTR / MTR)\n")
for a, b in [("esvo", "esvo-r7"), ("ts", "ts-r7")]:
    same = all(sorted(runs.seeds(a, t)) == sorted(runs.seeds(b, t)) for t in twins)
    print("%s vs %s: %s" % (a, b, "identical metrics on every run" if same else "DIFFERENT"))
print()

names = ["ts"] + candidates
print("## TS variants vs esvo (APE cm mean±std / TTR / MTR (reinits))\n")
runs.table(["esvo"] + names, twins)
cur = runs.change("ts", "esvo", twins)
cur_mtr = runs.change("ts", "esvo", twins, 2)
cur_worse = len(runs.worse("ts", "esvo", twins))
best = None
for n in names:
    c, ttr, mtr = runs.change(n, "esvo", twins), runs.change(n, "esvo", twins, 1), runs.change(n, "esvo", twins, 2)
    w = runs.worse(n, "esvo", twins)
    eligible = n in candidates and ttr <= -15 and mtr <= cur_mtr and len(w) <= cur_worse
    print("%-12s APE %+.1f %%, TTR %+.1f %%, MTR %+.1f %%, worse > 10 %%: %s%s" %
          (n, c, ttr, mtr, w or "none", "  (eligible)" if eligible else ""))
    if eligible and (best is None or c < best[1]):
        best = (n, c)
ok = best is not None and best[1] <= cur
print("\ncandidate:", best, "-> adopt" if ok else "-> keep the current preset")
