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
       results/sean/tune3/forced.py)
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
from tsb.plots import forced_maps, sliding_rate  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--window-s", type=float, default=1.0)
ap.add_argument("--runs", nargs="+", default=[os.path.join(here, "runs.csv")])
ap.add_argument("--variants", nargs="+", default=["esvo", "ts-the-sean", "esvo2", "aa-the-sean"])
ap.add_argument("--voluntary", type=int, default=0)
a = ap.parse_args()
variants = a.variants
corr = collections.defaultdict(list)
rows = [(os.path.dirname(os.path.abspath(f)), r) for f in a.runs for r in csv.DictReader(open(f))]
for base, r in rows:
    if r["status"] != "ok" or r["variant"] not in variants:
        continue
    d = os.path.join(base, r["run_dir"])
    dec = np.genfromtxt(os.path.join(d, "decisions.csv"), delimiter=",", names=True)
    gt_t, gt_p, _ = tum.read_tum(os.path.join(d, "groundtruth.txt"))
    t = dec["t"]
    # 0.2 s, or 2.5 GT intervals where the GT is sparser (DSEC: 10 Hz)
    sw = max(0.2, 2.5 * float(np.median(np.diff(gt_t))))
    v = np.interp(t, gt_t, tum.speed(gt_t, gt_p, window_s=sw))
    m = dec["initialized"] > 0
    mapped = np.array(dec["mapped"], dtype=float)
    if a.voluntary > 0:
        mapped[np.array(forced_maps(dec["initialized"], dec["a_map"], a.voluntary))] = 0.0
    for key in ("mapped", "tracked"):
        x = sliding_rate(t, mapped if key == "mapped" else dec[key], a.window_s)
        ok = m & (t >= gt_t[0]) & (t <= gt_t[-1])
        c = np.corrcoef(v[ok], x[ok])[0, 1] if np.std(v[ok]) > 0 and np.std(x[ok]) > 0 else float("nan")
        corr[(r["sequence"], r["variant"], key)].append(c)

seqs = sorted({k[0] for k in corr}, key=lambda s: (s[:3] != "rpg", s[:4] != "mvse", s))
print("| twin | " + " | ".join("%s MTR / TTR" % v for v in variants) + " |")
print("|---|" + "---|" * len(variants))
tot = collections.defaultdict(list)
for s in seqs:
    cells = []
    for v in variants:
        cm, ct = (np.nanmean(corr[(s, v, k)]) if corr[(s, v, k)] else float("nan") for k in ("mapped", "tracked"))
        tot[(v, "m")].append(cm)
        tot[(v, "t")].append(ct)
        cells.append("%+.2f / %+.2f" % (cm, ct))
    print("| %s | %s |" % (s, " | ".join(cells)))
print("| mean over twins | %s |" % " | ".join("%+.2f / %+.2f" % (np.nanmean(tot[(v, "m")]), np.nanmean(tot[(v, "t")]))
                                          for v in variants))
