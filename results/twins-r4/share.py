#!/usr/bin/python3
"""SEAN share of the run time per variant and dataset: (trigger_decide + trigger_observe) / sum of the
top-level stages of timing.csv (event reading included), and SEAN ms per decision tick.
Usage: /usr/bin/python3 results/twins-r4/share.py RUNS.csv ..."""
import csv, sys, os, collections
top = {"read_events","event_update","trigger_decide","ts_render","aa_render","initialization","trigger_observe","tracking","mapping"}
for f in sys.argv[1:]:
    base = os.path.dirname(os.path.abspath(f))
    acc = collections.defaultdict(lambda: [0.0, 0.0, 0])
    for r in csv.DictReader(open(f)):
        if r["status"] != "ok" or "sean" not in r["variant"]: continue
        d = os.path.join(base, r["run_dir"])
        t = {x["stage"]: float(x["total_ms"]) for x in csv.DictReader(open(os.path.join(d, "timing.csv")))}
        s = t.get("trigger_decide", 0) + t.get("trigger_observe", 0)
        tot = sum(v for k, v in t.items() if k in top)
        a = acc[(r["variant"], r["dataset"])]; a[0] += s; a[1] += tot; a[2] += int(r["decisions"])
    for k in sorted(acc):
        s, tot, n = acc[k]
        print(f, k, "share %.1f %%, SEAN %.3f ms/tick, total %.2f ms/tick" % (100*s/tot, s/n, tot/n))
