#!/usr/bin/python3
"""SEAN share of the run per variant and twin family on the tuning twins (as ../../twins-r4/share.py:
(trigger_decide + trigger_observe) / the top-level stages of timing.csv, summed over runs), with the
training sub-stage (sean_train) shown separately.
Usage: /usr/bin/python3 -B results/sean/tune13/share.py"""
import collections
import csv
import os

here = os.path.dirname(os.path.abspath(__file__))
top = {"read_events", "event_update", "trigger_decide", "ts_render", "aa_render", "initialization", "trigger_observe",
       "tracking", "mapping"}
acc = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0])
for r in csv.DictReader(open(os.path.join(here, "runs.csv"))):
    if r["status"] != "ok" or not r["variant"].startswith("ts"):
        continue
    t = {x["stage"]: float(x["total_ms"]) for x in csv.DictReader(open(os.path.join(here, r["run_dir"], "timing.csv")))}
    fam = r["sequence"].split("_")[0]
    a = acc[(r["variant"], fam)]
    a[0] += t.get("trigger_decide", 0) + t.get("trigger_observe", 0)
    a[1] += t.get("sean_train", 0)
    a[2] += sum(v for k, v in t.items() if k in top)
    a[3] += int(r["decisions"])
print("| variant | family | SEAN share | SEAN ms per tick | of it training | share without training |")
print("|---|---|---|---|---|---|")
for (v, fam) in sorted(acc):
    s, tr, tot, n = acc[(v, fam)]
    print("| %s | %s | %.1f %% | %.3f | %.3f | %.1f %% |" % (v, fam, 100 * s / tot, s / n, tr / n, 100 * (s - tr) / tot))
