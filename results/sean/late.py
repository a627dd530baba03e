#!/usr/bin/python3
"""Per run folder: APE, TTR, MTR over the whole run and over the ticks after exploration
(tick >= FROM, default 800: epsilon 0.8 - 0.001 k reaches its 0.01 floor at k = 790 decisions).

  late.py [--from K] RUN_DIR [RUN_DIR ...]
"""
import csv, os, sys

args = sys.argv[1:]
k0 = 800
if args and args[0] == "--from":
    k0 = int(args[1]); args = args[2:]
print(f"| run | APE RMS [cm] | TTR [%] | MTR [%] | TTR ticks >= {k0} [%] | MTR ticks >= {k0} [%] | reinits |")
print("|---|---|---|---|---|---|---|")
for d in args:
    m = next(csv.DictReader(open(os.path.join(d, "metrics.csv"))))
    r = list(csv.DictReader(open(os.path.join(d, "decisions.csv"))))
    late = r[k0:]
    f = lambda rows, k: 100.0 * sum(int(x[k] or 0) for x in rows) / max(1, len(rows))
    print(f"| {os.path.basename(d.rstrip('/'))} | {float(m['ape_rms_cm']):.2f} | {float(m['ttr_pct']):.1f} | "
          f"{float(m['mtr_pct']):.1f} | {f(late, 'tracked'):.1f} | {f(late, 'mapped'):.1f} | {m['reinits']} |")
