#!/usr/bin/python3
"""Per-run SEAN time and run time of the share18 sweeps -> shares.csv, and the share per method,
binary and dataset (as results/twins-r4/share.py: (trigger_decide + trigger_observe) / the
top-level stages of timing.csv, summed over the runs of a dataset).
Usage: /usr/bin/python3 results/sean/share18/collect.py /work/share18"""
import csv
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import run_times, save_shares  # noqa: E402

root = sys.argv[1]
rows = []
for sub, binary in (("base_ts", "6519377"), ("ts", "d7b8d95"), ("shift_ts", "88f9c70"),
                    ("base_aa", "6519377"), ("aa", "d7b8d95"), ("shift_aa", "88f9c70")):
    runs = os.path.join(root, sub, "runs.csv")
    for r in csv.DictReader(open(runs)):
        if r["status"] != "ok":
            continue
        sean, train, run = run_times(os.path.join(root, sub, r["run_dir"]))
        rows.append({"method": r["method"], "binary": binary, "dataset": r["dataset"], "sequence": r["sequence"],
                     "seed": r["seed"], "decisions": r["decisions"], "sean_ms": "%.3f" % sean,
                     "train_ms": "%.3f" % train, "run_ms": "%.3f" % run})
save_shares(here, rows, ["method", "dataset", "binary"])
