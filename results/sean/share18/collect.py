#!/usr/bin/python3
"""Per-run SEAN time and run time of the share18 sweeps -> shares.csv, and the share per method,
binary and dataset (as results/twins-r4/share.py: (trigger_decide + trigger_observe) / the
top-level stages of timing.csv, summed over the runs of a dataset).
Usage: /usr/bin/python3 results/sean/share18/collect.py /work/share18"""
import collections
import csv
import os
import sys

TOP = {"read_events", "event_update", "trigger_decide", "ts_render", "aa_render", "initialization",
       "trigger_observe", "tracking", "mapping"}
root = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
rows = []
for sub, binary in (("base_ts", "6519377"), ("ts", "d7b8d95"), ("shift_ts", "88f9c70"),
                    ("base_aa", "6519377"), ("aa", "d7b8d95"), ("shift_aa", "88f9c70")):
    runs = os.path.join(root, sub, "runs.csv")
    for r in csv.DictReader(open(runs)):
        if r["status"] != "ok":
            continue
        t = {x["stage"]: float(x["total_ms"]) for x in csv.DictReader(open(os.path.join(root, sub, r["run_dir"], "timing.csv")))}
        rows.append({"method": r["method"], "binary": binary, "dataset": r["dataset"], "sequence": r["sequence"],
                     "seed": r["seed"], "decisions": r["decisions"],
                     "sean_ms": "%.3f" % (t.get("trigger_decide", 0.0) + t.get("trigger_observe", 0.0)),
                     "train_ms": "%.3f" % t.get("sean_train", 0.0),
                     "run_ms": "%.3f" % sum(v for k, v in t.items() if k in TOP)})
with open(os.path.join(here, "shares.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
acc = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0])
for r in rows:
    a = acc[(r["method"], r["dataset"], r["binary"])]
    a[0] += float(r["sean_ms"]); a[1] += float(r["train_ms"]); a[2] += float(r["run_ms"]); a[3] += int(r["decisions"])
print("| method | dataset | binary | SEAN share | SEAN ms per tick | of it training | share without training |")
print("|---|---|---|---|---|---|---|")
for (m, d, b), (s, tr, tot, n) in sorted(acc.items()):
    print("| %s | %s | %s | %.1f %% | %.3f | %.3f | %.1f %% |" % (m, d, b, 100 * s / tot, s / n, tr / n, 100 * (s - tr) / tot))
