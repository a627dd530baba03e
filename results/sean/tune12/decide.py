#!/usr/bin/python3
"""Round 12's rule (README): AA with gain 0.1 and lower r_idle_track vs the current preset on the 6 tuning twins.

Usage: /usr/bin/python3 -B results/sean/tune12/decide.py"""
import csv
import os
import statistics as st

here = os.path.dirname(os.path.abspath(__file__))
twins = ["rpg_box_s101", "rpg_monitor_s102", "mvsec1_post_s103", "mvsec3_post_s104", "dsec_a_post_s105",
         "dsec_e_post_s106"]
settings = ["aa-g0.1-rt0.5", "aa-g0.1-rt0.6", "aa-g0.1-rt0.7"]
runs = {}


def load(sub, variant, name, only=None):
    for r in csv.DictReader(open(os.path.join(here, sub, "runs.csv"))):
        if r["variant"] == variant and r["status"] == "ok" and (only is None or r["sequence"] in only):
            runs.setdefault((name, r["sequence"]), []).append(
                (float(r["ape_rms_cm"]), float(r["ttr_pct"]), float(r["mtr_pct"]), int(r["reinits"])))


load("../tune7", "esvo", "esvo")
load("../tune6", "esvo2", "esvo2")
load("../tune7", "ts-cap0", "ts")
load("../tune6", "aa-rt0.9-cap5", "aa")
for n in settings:
    load(".", n, n)
load("../tune11", "aa-g0.1", "aa-g0.1-rt0.9")


def mean(n, t, i=0):
    return st.mean(v[i] for v in runs[(n, t)])


def change(a, b, i=0):
    return 100 * st.mean((mean(a, t, i) - mean(b, t, i)) / mean(b, t, i) for t in twins)


def worse(a, b):
    return [t for t in twins if mean(a, t) > 1.1 * mean(b, t)]


for m, b in [("aa", "esvo2")]:
    names = [m] + settings + ["aa-g0.1-rt0.9"]
    print("## %s vs %s (APE cm mean±std / TTR / MTR (reinits))\n" % (m, b))
    print("| twin | %s | " % b + " | ".join(names) + " |")
    print("|---|---|" + "---|" * len(names))
    for t in twins:
        print("| %s | " % t + " | ".join("%.2f±%.2f / %.1f / %.1f (%d)" % (
            mean(n, t), st.stdev(v[0] for v in runs[(n, t)]), mean(n, t, 1), mean(n, t, 2),
            sum(v[3] for v in runs[(n, t)])) for n in [b] + names) + " |")
    print()
    cur = change(m, b)
    best = None
    for n in names:
        c, ttr, mtr, w = change(n, b), change(n, b, 1), change(n, b, 2), worse(n, b)
        print("%-8s APE %+.1f %%, TTR %+.1f %%, MTR %+.1f %%, worse > 10 %%: %s" % (n, c, ttr, mtr, w or "none"))
        if n != m and ttr <= -15 and mtr <= -35 and (best is None or c < best[1]):
            best = (n, c, len(w))
    ok = best is not None and best[1] < cur and best[2] <= len(worse(m, b))
    print("candidate:", best, "-> adopt" if ok else "-> keep the current preset", "\n")
