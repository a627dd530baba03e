#!/usr/bin/python3
"""Round 9's rule (README) on the 4 RPG/MVSEC tuning twins: baselines with and without the
constant-velocity start, and each THE-SEAN method against its baseline with the same start.

Usage: /usr/bin/python3 -B results/sean/tune9/decide.py"""
import csv
import os
import statistics as st

here = os.path.dirname(os.path.abspath(__file__))
twins = ["rpg_box_s101", "rpg_monitor_s102", "mvsec1_post_s103", "mvsec3_post_s104"]
src = {"esvo": ("../tune7", "esvo"), "ts": ("../tune7", "ts-cap0"), "esvo2": ("../tune6", "esvo2"),
       "aa": ("../tune6", "aa-rt0.9-cap5"), "esvo-cv": (".", "esvo-cv"), "ts-cv": (".", "ts-cv"),
       "esvo2-cv": (".", "esvo2-cv"), "aa-cv": (".", "aa-cv")}
runs = {}
for name, (sub, variant) in src.items():
    for r in csv.DictReader(open(os.path.join(here, sub, "runs.csv"))):
        if r["variant"] == variant and r["sequence"] in twins and r["status"] == "ok":
            runs.setdefault((name, r["sequence"]), []).append((float(r["ape_rms_cm"]), float(r["ttr_pct"]),
                                                               float(r["mtr_pct"]), int(r["reinits"])))


def m(name, tw, i=0):
    return st.mean(v[i] for v in runs[(name, tw)])


print("| twin | " + " | ".join(src) + " |")
print("|---|" + "---|" * len(src))
for tw in twins:
    print("| %s | " % tw + " | ".join("%.2f±%.2f (%d)" % (m(n, tw), st.stdev(v[0] for v in runs[(n, tw)]), len(runs[(n, tw)]))
                                    for n in src) + " |")
print()
for n in src:
    print("%-9s mean APE %.3f cm, TTR %.1f %%, MTR %.1f %%, reinits %d" % (
        n, st.mean(m(n, t) for t in twins), st.mean(m(n, t, 1) for t in twins), st.mean(m(n, t, 2) for t in twins),
        sum(v[3] for t in twins for v in runs[(n, t)])))
print()


def change(a, b, i=0):
    return 100 * st.mean((m(a, t, i) - m(b, t, i)) / m(b, t, i) for t in twins)


ok1 = all(st.mean(m(c, t) for t in twins) <= st.mean(m(b, t) for t in twins) for c, b in
          [("esvo-cv", "esvo"), ("esvo2-cv", "esvo2")])
print("1. baselines not weakened:", ok1)
ok2 = True
for s, b in [("ts", "esvo"), ("aa", "esvo2")]:
    z = change(s, b)
    c = change(s + "-cv", b + "-cv")
    worse = [t for t in twins if m(s + "-cv", t) > 1.1 * m(b + "-cv", t)]
    print("2. %s vs %s: APE %+.1f %% (zero start) -> %+.1f %% (cv); TTR %+.1f -> %+.1f %%; MTR %+.1f -> %+.1f %%; "
          "worse > 10 %% with cv: %s" % (s, b, z, c, change(s, b, 1), change(s + "-cv", b + "-cv", 1), change(s, b, 2),
                                           change(s + "-cv", b + "-cv", 2), worse or "none"))
    ok2 &= c < z
print("rule met:", ok1 and ok2)
