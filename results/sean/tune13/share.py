#!/usr/bin/python3
"""SEAN share of the run per variant and twin family on the tuning twins (as ../../twins-r4/share.py:
(trigger_decide + trigger_observe) / the top-level stages of timing.csv, summed over runs), with the
training sub-stage (sean_train) shown separately.
Usage: /usr/bin/python3 -B results/sean/tune13/share.py"""
import csv
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import run_times, share_table  # noqa: E402

rows = []
for r in csv.DictReader(open(os.path.join(here, "runs.csv"))):
    if r["status"] == "ok" and r["variant"].startswith("ts"):
        rows.append(((r["variant"], r["sequence"].split("_")[0]),) + run_times(os.path.join(here, r["run_dir"])) +
                    (int(r["decisions"]),))
share_table(rows, ["variant", "family"])
