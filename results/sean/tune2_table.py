#!/usr/bin/env python3
"""Table of results/sean/tune2 (or another folder of run dirs named <method>-<tag>__<twin>__s<seed>):
mean over seeds per (method-tag, twin), change vs the fixed-rate baseline (esvo-base for ts-*,
esvo2-base for aa-*) mean over the same seeds where available.
Usage: tune2_table.py [folder] [tag-filter-substring ...]"""
import csv, glob, os, sys, statistics as st
root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), 'tune2')
filt = sys.argv[2:]
runs = {}
for m in glob.glob(os.path.join(root, '*', 'metrics.csv')):
    d = os.path.basename(os.path.dirname(m))
    name, twin, seed = d.rsplit('__', 2)
    r = list(csv.DictReader(open(m)))[-1]
    runs.setdefault((name, twin), {})[seed] = (float(r['ape_rms_cm']), float(r['ttr_pct']), float(r['mtr_pct']))
def mean(v): return sum(v) / len(v)
def sd(v): return st.stdev(v) if len(v) > 1 else 0.0
print('| twin | method-tag | seeds | APE RMS [cm] | dAPE | TTR [%] | dTTR | MTR [%] | dMTR |')
print('|---|---|---|---|---|---|---|---|---|')
summ = {}
for (name, twin) in sorted(runs, key=lambda k: (k[1], k[0])):
    if filt and not any(f in name for f in filt) and not name.endswith('-base'):
        continue
    s = runs[(name, twin)]
    seeds = sorted(s)
    ape = [s[k][0] for k in seeds]; ttr = [s[k][1] for k in seeds]; mtr = [s[k][2] for k in seeds]
    base = 'esvo-base' if name.startswith('ts-') else 'esvo2-base' if name.startswith('aa-') else None
    cells = ['', '', '']
    if base and (base, twin) in runs:
        b = runs[(base, twin)]
        common = [k for k in seeds if k in b] or sorted(b)
        bm = [mean([b[k][i] for k in common]) for i in range(3)]
        vals = [mean(ape), mean(ttr), mean(mtr)]
        ch = [100 * (vals[i] / bm[i] - 1) for i in range(3)]
        cells = ['%+.0f %%' % c for c in ch]
        summ.setdefault(name, []).append(ch)
    print('| %s | %s | %s | %.2f ± %.2f | %s | %.1f ± %.1f | %s | %.1f ± %.1f | %s |' % (
        twin, name, ','.join(seeds), mean(ape), sd(ape), cells[0], mean(ttr), sd(ttr), cells[1], mean(mtr), sd(mtr), cells[2]))
print()
print('| method-tag | twins | mean dAPE | mean dTTR | mean dMTR |')
print('|---|---|---|---|---|')
for name, chs in sorted(summ.items()):
    print('| %s | %d | %+.0f %% | %+.0f %% | %+.0f %% |' % (name, len(chs), *[mean([c[i] for c in chs]) for i in range(3)]))
