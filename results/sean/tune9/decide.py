#!/usr/bin/python3
"""Round 9's rule (README) on the 4 RPG/MVSEC tuning twins: baselines with and without the
constant-velocity start, and each THE-SEAN method against its baseline with the same start.

Usage: /usr/bin/python3 -B results/sean/tune9/decide.py"""
import os
import statistics as st
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import RPG_MVSEC_TWINS, Runs  # noqa: E402

twins = RPG_MVSEC_TWINS
src = {"esvo": ("../tune7", "esvo"), "ts": ("../tune7", "ts-cap0"), "esvo2": ("../tune6", "esvo2"),
       "aa": ("../tune6", "aa-rt0.9-cap5"), "esvo-cv": (".", "esvo-cv"), "ts-cv": (".", "ts-cv"),
       "esvo2-cv": (".", "esvo2-cv"), "aa-cv": (".", "aa-cv")}
runs = Runs(here)
for name, (sub, variant) in src.items():
    runs.load(sub, variant, name, twins)
m = runs.mean

print("| twin | " + " | ".join(src) + " |")
print("|---|" + "---|" * len(src))
for tw in twins:
    print("| %s | " % tw + " | ".join("%.2f±%.2f (%d)" % (m(n, tw), runs.std(n, tw), len(runs.seeds(n, tw)))
                                    for n in src) + " |")
print()
for n in src:
    print("%-9s mean APE %.3f cm, TTR %.1f %%, MTR %.1f %%, reinits %d" % (
        n, st.mean(m(n, t) for t in twins), st.mean(m(n, t, 1) for t in twins), st.mean(m(n, t, 2) for t in twins),
        runs.reinits(n, twins)))
print()

ok1 = all(st.mean(m(c, t) for t in twins) <= st.mean(m(b, t) for t in twins) for c, b in
          [("esvo-cv", "esvo"), ("esvo2-cv", "esvo2")])
print("1. baselines not weakened:", ok1)
ok2 = True
for s, b in [("ts", "esvo"), ("aa", "esvo2")]:
    z = runs.change(s, b, twins)
    c = runs.change(s + "-cv", b + "-cv", twins)
    worse = runs.worse(s + "-cv", b + "-cv", twins)
    print("2. %s vs %s: APE %+.1f %% (zero start) -> %+.1f %% (cv); TTR %+.1f -> %+.1f %%; MTR %+.1f -> %+.1f %%; "
          "worse > 10 %% with cv: %s" % (s, b, z, c, runs.change(s, b, twins, 1), runs.change(s + "-cv", b + "-cv", twins, 1),
                                           runs.change(s, b, twins, 2), runs.change(s + "-cv", b + "-cv", twins, 2),
                                           worse or "none"))
    ok2 &= c < z
print("rule met:", ok1 and ok2)
