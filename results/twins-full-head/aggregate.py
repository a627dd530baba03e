#!/usr/bin/python3
"""Seed means and mean changes of the SEAN methods vs their baselines from sweep runs.csv files (methods by the sweep variant name).

Usage: /usr/bin/python3 -B results/twins-full-head/aggregate.py RUNS.csv [RUNS.csv ...]
           [--pair SEAN:BASELINE ...]   (default: ts-the-sean:esvo aa-the-sean:esvo2)
Several runs.csv files are pooled (e.g. a variant sweep and the baselines of twins-full-head).
Prints, per pair, the mean over the twins of (SEAN seed mean - baseline seed mean) / baseline seed
mean for APE RMS, TTR and MTR, with and without the 04a twin, the twins whose APE is worse by
> 10 %, then one Markdown row per twin (mean±std over seeds / TTR / MTR, summed reinits).
"""
import argparse
import collections
import csv
import statistics as st

ap = argparse.ArgumentParser()
ap.add_argument("runs", nargs="+")
ap.add_argument("--pair", action="append", default=None)
a = ap.parse_args()
pairs = [tuple(p.split(":")) for p in (a.pair or ["ts-the-sean:esvo", "aa-the-sean:esvo2"])]

d = collections.defaultdict(list)
reinits = collections.defaultdict(int)
for path in a.runs:
    for r in csv.DictReader(open(path)):
        if r["status"] != "ok":
            continue
        d[(r["sequence"], r["variant"])].append((float(r["ape_rms_cm"]), float(r["ttr_pct"]), float(r["mtr_pct"])))
        reinits[(r["sequence"], r["variant"])] += int(r["reinits"])


def mean(x, i):
    return st.mean(v[i] for v in x)


def std(x, i):
    return st.stdev([v[i] for v in x]) if len(x) > 1 else 0.0


methods = []
for p in pairs:
    methods += [m for m in (p[1], p[0]) if m not in methods]
seqs = sorted(s for s in set(k[0] for k in d) if all((s, m) in d for m in methods))
for sean, base in pairs:
    for subset in ("all", "without 04a"):
        ch = [[], [], []]
        worse = []
        for s in seqs:
            if subset != "all" and s.endswith("04a"):
                continue
            x, b = d[(s, sean)], d[(s, base)]
            for i in range(3):
                ch[i].append(100 * (mean(x, i) - mean(b, i)) / mean(b, i))
            if ch[0][-1] > 10:
                worse.append("%s %+.0f%%" % (s, ch[0][-1]))
        print("%s vs %s, %s (%d twins): APE %+.1f %%, TTR %+.1f %%, MTR %+.1f %%; APE worse by > 10 %%: %s" % (
            sean, base, subset, len(ch[0]), st.mean(ch[0]), st.mean(ch[1]), st.mean(ch[2]), worse or "none"))
print()
print("| twin | " + " | ".join(methods) + " | reinits (" + " / ".join(methods) + ") |")
print("|---" * (len(methods) + 2) + "|")
for s in seqs:
    cells = ["%.1f±%.1f / %.1f / %.1f" % (mean(d[(s, m)], 0), std(d[(s, m)], 0), mean(d[(s, m)], 1), mean(d[(s, m)], 2))
             for m in methods]
    print("| %s | %s | %s |" % (s, " | ".join(cells), " / ".join(str(reinits[(s, m)]) for m in methods)))
