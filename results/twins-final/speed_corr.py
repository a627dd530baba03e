#!/usr/bin/python3
"""Fig. 5(c) as numbers: do the THE-SEAN triggers rise with camera speed?

For every run of results/twins-final/runs.csv: the Pearson correlation over the decision ticks
(while initialised) between the ground-truth camera speed (central difference over 0.2 s, or
2.5 GT intervals if sparser, tsb.tum.speed) and the MTR / TTR in a 1 s sliding window (tsb.plots.sliding_rate, the curves of
the fig5c / rates_speed plots). Prints one Markdown row per twin: mean over seeds of corr(speed,
MTR) and corr(speed, TTR) for each variant, plus the mean over twins.
Usage: /usr/bin/python3 -B results/twins-final/speed_corr.py [--window-s 1.0] [--runs CSV ...]
       [--variants V ...] [--voluntary K]   (defaults: this directory's runs.csv, the four headline
       variants; --voluntary K counts only the maps the agent decided itself, i.e. drops the maps
       decided after >= K idle ticks, which trigger.sean.max_idle_ticks_map = K forces, as
       results/sean/tune3/forced.py; --skip-s S drops the first S seconds of decision ticks of every
       run, e.g. 1.3 = SEAN's exploration (epsilon 0.8 -> 0.01 over the first 0.79 s) plus half the
       sliding window, so that no window holds a random exploration action; --activity adds the
       correlations with the event activity N_e that SEAN sees, corr(speed, N_e), corr(angular speed,
       N_e) and corr(N_e, MTR / TTR),
       tsb.plots.rate_correlations)
"""
import argparse
import collections
import csv
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb import tum  # noqa: E402
from tsb.csvio import read_decisions  # noqa: E402
from tsb.plots import forced_maps, rate_correlations  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--window-s", type=float, default=1.0)
ap.add_argument("--runs", nargs="+", default=[os.path.join(here, "runs.csv")])
ap.add_argument("--variants", nargs="+", default=["esvo", "ts-the-sean", "esvo2", "aa-the-sean"])
ap.add_argument("--voluntary", type=int, default=0)
ap.add_argument("--skip-s", type=float, default=0.0)
ap.add_argument("--activity", action="store_true")
a = ap.parse_args()
variants = a.variants
# corr(speed, MTR / TTR); with --activity also corr(speed, N_e), corr(angular speed, N_e), corr(N_e, MTR / TTR)
keys = ("speed_mtr", "speed_ttr") + (("speed_ne", "angular_ne", "ne_mtr", "ne_ttr") if a.activity else ())
corr = collections.defaultdict(list)
rows = [(os.path.dirname(os.path.abspath(f)), r) for f in a.runs for r in csv.DictReader(open(f))]
for base, r in rows:
    if r["status"] != "ok" or r["variant"] not in variants:
        continue
    d = os.path.join(base, r["run_dir"])
    dec = read_decisions(os.path.join(d, "decisions.csv"))
    if a.voluntary > 0:
        dec["mapped"] = dec["mapped"].copy()
        dec["mapped"][np.array(forced_maps(dec["initialized"], dec["a_map"], a.voluntary))] = 0.0
    c = rate_correlations(dec, tum.read_tum(os.path.join(d, "groundtruth.txt")), a.window_s, a.skip_s)
    for key in keys:
        corr[(r["sequence"], r["variant"], key)].append(c[key])

seqs = sorted({k[0] for k in corr}, key=lambda s: (s[:3] != "rpg", s[:4] != "mvse", s))
head = {"speed_mtr": "speed-MTR", "speed_ttr": "speed-TTR", "speed_ne": "speed-N_e", "angular_ne": "angular-N_e", "ne_mtr": "N_e-MTR",
        "ne_ttr": "N_e-TTR"}
print("| twin | " + " | ".join("%s %s" % (v, " / ".join(head[k] for k in keys)) for v in variants) + " |")
print("|---|" + "---|" * len(variants))


def mean(x):
    """nanmean, nan (without a warning) when nothing is finite."""
    return float(np.nanmean(x)) if np.any(np.isfinite(x)) else float("nan")


tot = collections.defaultdict(list)
for s in seqs:
    cells = []
    for v in variants:
        cs = [mean(corr[(s, v, k)]) for k in keys]
        for k, c in zip(keys, cs):
            tot[(v, k)].append(c)
        cells.append(" / ".join("%+.2f" % c for c in cs))
    print("| %s | %s |" % (s, " | ".join(cells)))
print("| mean over twins | %s |" % " | ".join(" / ".join("%+.2f" % mean(tot[(v, k)]) for k in keys) for v in variants))
