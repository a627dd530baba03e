#!/usr/bin/python3
"""SEAN share on the 12 full twins with the binary of 6367674 (row sums unrolled), twins regenerated
in the HDF5 1.10 format (/work/tw/full27). Writes shares.csv, prints the share table (as
../share18/collect.py) and checks every trajectory.txt / decisions.csv against the committed
round-12 runs (results/twins-r12/{ts,aa}/runs).
Usage: /usr/bin/python3 results/sean/share20/collect.py /work/share20"""
import csv
import filecmp
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import run_times, save_shares  # noqa: E402

root = sys.argv[1]
r12 = os.path.join(here, "..", "..", "twins-r12")
rows, same, differ = [], 0, []
for sub in ("ts", "aa"):
    for r in csv.DictReader(open(os.path.join(root, sub, "runs.csv"))):
        if r["status"] != "ok":
            continue
        d = os.path.join(root, sub, r["run_dir"])
        sean, train, run = run_times(d)
        rows.append({"method": r["method"], "binary": "6367674", "dataset": r["dataset"], "sequence": r["sequence"],
                     "seed": r["seed"], "decisions": r["decisions"], "sean_ms": "%.3f" % sean,
                     "train_ms": "%.3f" % train, "run_ms": "%.3f" % run})
        ref = os.path.join(r12, sub, "runs", os.path.basename(r["run_dir"]).replace("share20", "r12"))
        ok = all(os.path.exists(os.path.join(ref, f)) and filecmp.cmp(os.path.join(d, f), os.path.join(ref, f), shallow=False)
                 for f in ("trajectory.txt", "decisions.csv"))
        if ok:
            same += 1
        else:
            differ.append(r["run_dir"])
save_shares(here, rows, ["method", "dataset", "binary"])
print("byte-identical to results/twins-r12 (trajectory.txt and decisions.csv): %d of %d runs%s" %
      (same, len(rows), "" if not differ else "; differ: " + " ".join(differ)))
