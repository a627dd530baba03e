#!/usr/bin/python3
"""Round-6 table and selection: mean over the tuning twins of the change of the seed means against
esvo2 (APE, TTR, TTR over ticks >= LATE, MTR) per variant, all from this folder (4 seeds).
  select.py [--late K]   (run from anywhere)"""
import csv, os, sys, collections
here = os.path.dirname(os.path.abspath(__file__))
late = 100
if len(sys.argv) > 2 and sys.argv[1] == "--late": late = int(sys.argv[2])
src = {"esvo2": "../tune3", "aa-rt0.7-cap0": "../tune4"}
runs = collections.defaultdict(list)  # (variant, twin) -> [(ape, ttr, ttr_late, mtr, reinits)]
def load(folder, keep):
    base = os.path.join(here, folder)
    for r in csv.DictReader(open(os.path.join(base, "runs.csv"))):
        if r["status"] != "ok" or not keep(r["variant"]): continue
        d = list(csv.DictReader(open(os.path.join(base, r["run_dir"], "decisions.csv"))))[late:]
        tl = 100.0 * sum(int(x["tracked"]) for x in d) / max(1, len(d))
        runs[(r["variant"], r["sequence"])].append((float(r["ape_rms_cm"]), float(r["ttr_pct"]), tl,
                                                     float(r["mtr_pct"]), int(r["reinits"])))
load(".", lambda v: True)
twins = sorted({t for v, t in runs if v == "esvo2"})
variants = ["aa-rt0.7-cap0"] + sorted({v for v, t in runs if v not in ("esvo2", "aa-rt0.7-cap0")})
mean = lambda xs: sum(xs) / len(xs)
def seedmean(v, t, i): return mean([x[i] for x in runs[(v, t)]])
print(f"ticks >= {late} for TTR_late\n")
print("| variant | APE | TTR | TTR late | MTR | twins APE > +10 % | reinits | saving -(dTTR late + dMTR) |")
print("|---|---|---|---|---|---|---|---|")
res = {}
rein_of = {}
for v in variants:
    if not all((v, t) in runs for t in twins): continue
    ch = lambda i: 100 * mean([seedmean(v, t, i) / seedmean("esvo2", t, i) - 1 for t in twins])
    worse = [t for t in twins if seedmean(v, t, 0) > 1.1 * seedmean("esvo2", t, 0)]
    rein = sum(x[4] for t in twins for x in runs[(v, t)])
    a, tt, tl, m = ch(0), ch(1), ch(2), ch(3)
    res[v] = (a, -(tl + m))
    rein_of[v] = rein
    name = v + (" (round-5 preset)" if v == "aa-rt0.7-cap0" else "")
    print(f"| {name} | {a:+.1f} % | {tt:+.1f} % | {tl:+.1f} % | {m:+.1f} % | {len(worse)} {' '.join(worse)} | {rein} | {-(tl + m):.1f} |")
print()
print("| twin | " + " | ".join(["esvo2"] + variants) + " |")
print("|---|" + "---|" * (len(variants) + 1))
for t in twins:
    cells = []
    for v in ["esvo2"] + variants:
        if (v, t) not in runs: cells.append("-"); continue
        xs = runs[(v, t)]
        a = [x[0] for x in xs]
        sd = (sum((y - mean(a)) ** 2 for y in a) / max(1, len(a) - 1)) ** 0.5
        cells.append(f"{mean(a):.1f}±{sd:.1f} / {seedmean(v, t, 2):.1f} / {seedmean(v, t, 3):.1f}")
    print(f"| {t} | " + " | ".join(cells) + " |")
pa = res["aa-rt0.7-cap0"][0]
ok = [v for v in res if v != "aa-rt0.7-cap0" and res[v][0] <= pa and rein_of[v] == 0]
print()
if ok:
    best = max(ok, key=lambda v: res[v][1])
    print(f"rule: passing {ok}; chosen {best} (saving {res[best][1]:.1f} vs preset {res['aa-rt0.7-cap0'][1]:.1f})")
else:
    print(f"rule: no candidate with 0 re-initialisations has APE change <= the preset's ({pa:+.1f} %): preset stays")
