#!/usr/bin/python3
"""Tuning-round tables and selection (results/sean/tune5 ... tune7): per variant, the mean over the
tuning twins of the change of the seed means against the baseline of APE, TTR, TTR over ticks >=
LATE (after exploration) and MTR, re-initialisations, twins worse by > 10 %, then the round's rule.

  select.py DIR --baseline VARIANT --preset VARIANT --rule previous|previous-noreinit|strict
            [--extra FOLDER:VARIANT ...] [--late 100]

DIR's runs.csv holds the candidates; --extra adds a variant from another round's folder (relative
to DIR). Rules (each fixed in its round's README before the runs):
  previous           eligible: APE change <= the preset's; chosen: the largest saving -(dTTR_late + dMTR)
  previous-noreinit  as previous, and 0 re-initialisations
  strict             eligible: 0 re-initialisations, APE change <= 0 and <= the preset's; chosen: the
                     fewest twins worse by > 10 %, ties by the larger saving
"""
import argparse, csv, os, collections

ap = argparse.ArgumentParser()
ap.add_argument("dir")
ap.add_argument("--baseline", required=True)
ap.add_argument("--preset", required=True)
ap.add_argument("--rule", required=True, choices=["previous", "previous-noreinit", "strict"])
ap.add_argument("--extra", action="append", default=[])
ap.add_argument("--late", type=int, default=100)
a = ap.parse_args()
here = os.path.abspath(a.dir)
runs = collections.defaultdict(list)  # (variant, twin) -> [(ape, ttr, ttr_late, mtr, reinits)]

def load(folder, keep):
    base = os.path.join(here, folder)
    for r in csv.DictReader(open(os.path.join(base, "runs.csv"))):
        if r["status"] != "ok" or not keep(r["variant"]): continue
        d = list(csv.DictReader(open(os.path.join(base, r["run_dir"], "decisions.csv"))))[a.late:]
        tl = 100.0 * sum(int(x["tracked"]) for x in d) / max(1, len(d))
        runs[(r["variant"], r["sequence"])].append((float(r["ape_rms_cm"]), float(r["ttr_pct"]), tl,
                                                     float(r["mtr_pct"]), int(r["reinits"])))

extra = dict(e.split(":", 1)[::-1] for e in a.extra)  # variant -> folder
for v, folder in extra.items():
    load(folder, lambda x, v=v: x == v)
load(".", lambda x: x not in extra)
base = a.baseline
twins = sorted({t for v, t in runs if v == base})
variants = [a.preset] + sorted({v for v, t in runs if v not in (base, a.preset)})
mean = lambda xs: sum(xs) / len(xs)
seedmean = lambda v, t, i: mean([x[i] for x in runs[(v, t)]])
print(f"ticks >= {a.late} for TTR_late\n")
print("| variant | APE | TTR | TTR late | MTR | twins APE > +10 % | reinits | saving -(dTTR late + dMTR) |")
print("|---|---|---|---|---|---|---|---|")
res, rein, nworse = {}, {}, {}
for v in variants:
    if not all((v, t) in runs for t in twins): continue
    ch = lambda i: 100 * mean([seedmean(v, t, i) / seedmean(base, t, i) - 1 for t in twins])
    worse = [t for t in twins if seedmean(v, t, 0) > 1.1 * seedmean(base, t, 0)]
    rein[v] = sum(x[4] for t in twins for x in runs[(v, t)])
    nworse[v] = len(worse)
    ape, ttr, tl, mtr = ch(0), ch(1), ch(2), ch(3)
    res[v] = (ape, -(tl + mtr))
    name = v + (" (preset)" if v == a.preset else "")
    print(f"| {name} | {ape:+.1f} % | {ttr:+.1f} % | {tl:+.1f} % | {mtr:+.1f} % | {len(worse)} {' '.join(worse)} | {rein[v]} | {-(tl + mtr):.1f} |")
print()
print("| twin | " + " | ".join([base] + variants) + " |")
print("|---|" + "---|" * (len(variants) + 1))
for t in twins:
    cells = []
    for v in [base] + variants:
        if (v, t) not in runs: cells.append("-"); continue
        ap_ = [x[0] for x in runs[(v, t)]]
        sd = (sum((y - mean(ap_)) ** 2 for y in ap_) / max(1, len(ap_) - 1)) ** 0.5
        cells.append(f"{mean(ap_):.1f}±{sd:.1f} / {seedmean(v, t, 2):.1f} / {seedmean(v, t, 3):.1f}")
    print(f"| {t} | " + " | ".join(cells) + " |")
pa = res[a.preset][0]
if a.rule == "strict":
    ok = [v for v in res if rein[v] == 0 and res[v][0] <= 0.0 and res[v][0] <= pa]
    key = lambda v: (nworse[v], -res[v][1])
else:
    ok = [v for v in res if v != a.preset and res[v][0] <= pa and (a.rule == "previous" or rein[v] == 0)]
    key = lambda v: -res[v][1]
print()
if ok:
    best = min(ok, key=key)
    print(f"rule {a.rule}: eligible {ok}; chosen {best} (saving {res[best][1]:.1f}, twins worse {nworse[best]}; "
          f"preset saving {res[a.preset][1]:.1f}, APE {pa:+.1f} %)")
else:
    print(f"rule {a.rule}: no eligible candidate (preset APE {pa:+.1f} %): preset stays")
