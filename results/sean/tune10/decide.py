#!/usr/bin/python3
"""Round 10's rules A (DSEC) and B (RPG/MVSEC), README, from the runs of this round and of rounds 6, 7, 9.

Usage: /usr/bin/python3 -B results/sean/tune10/decide.py"""
import csv
import filecmp
import os
import statistics as st

here = os.path.dirname(os.path.abspath(__file__))
dsec = ["dsec_a_post_s105", "dsec_e_post_s106"]
rpg_mvsec = ["rpg_box_s101", "rpg_monitor_s102", "mvsec1_post_s103", "mvsec3_post_s104"]
# name -> (folder, variant); zero-start RPG/MVSEC and uncapped DSEC = the current presets
src = {"esvo": ("../tune7", "esvo"), "ts": ("../tune7", "ts-cap0"), "esvo2": ("../tune6", "esvo2"),
       "aa": ("../tune6", "aa-rt0.9-cap5"), "esvo-cv": ("../tune9", "esvo-cv"), "esvo2-cv": ("../tune9", "esvo2-cv"),
       "ts-cap1t": (".", "ts-cap1t"), "aa-cap1t": (".", "aa-cap1t")}
runs = {}
for name, (sub, variant) in src.items():
    for r in csv.DictReader(open(os.path.join(here, sub, "runs.csv"))):
        if r["variant"] == variant and r["status"] == "ok":
            runs.setdefault((name, r["sequence"]), []).append(
                (float(r["ape_rms_cm"]), float(r["ttr_pct"]), float(r["mtr_pct"]), int(r["reinits"])))


def m(name, tw, i=0):
    return st.mean(v[i] for v in runs[(name, tw)])


def change(a, b, twins, i=0):
    return 100 * st.mean((m(a, t, i) - m(b, t, i)) / m(b, t, i) for t in twins)


def worse(a, b, twins):
    return [t for t in twins if m(a, t) > 1.1 * m(b, t)]


def same(tw, variant, ref_folder, ref_variant):
    p = lambda f, v: os.path.join(here, f, "runs", "%s__%s__s0" % (tw, v), "trajectory.txt")
    return filecmp.cmp(p("baselines", variant), p(ref_folder, ref_variant), shallow=False)


def show(rows, twins):
    print("| twin | " + " | ".join(n for n, _ in rows) + " |")
    print("|---|" + "---|" * len(rows))
    for tw in twins:
        cells = []
        for n, _ in rows:
            v = runs[(n, tw)]
            cells.append("%.2f±%.2f / %.1f / %.1f (%d)" % (m(n, tw), st.stdev(x[0] for x in v), m(n, tw, 1), m(n, tw, 2),
                                                           sum(x[3] for x in v)))
        print("| %s | " % tw + " | ".join(cells) + " |")
    print()


def pair(a, b, twins):
    return "APE %+.1f %%, TTR %+.1f %%, MTR %+.1f %%, worse > 10 %%: %s, reinits %d" % (
        change(a, b, twins), change(a, b, twins, 1), change(a, b, twins, 2), worse(a, b, twins) or "none",
        sum(x[3] for t in twins for x in runs[(a, t)]))


print("## A: DSEC tuning twins (APE cm mean±std / TTR / MTR (reinits over seeds))\n")
show([(n, 0) for n in ["esvo", "ts", "ts-cap1t", "esvo2", "aa", "aa-cap1t"]], dsec)
ident_a = all(same(t, "esvo-cap1t", "../tune7", "esvo") and same(t, "esvo2-cap1t", "../tune6", "esvo2") for t in dsec)
print("baselines with the cap byte-identical:", ident_a)
ok_a = ident_a
for s, b in [("ts", "esvo"), ("aa", "esvo2")]:
    print("%s  uncapped: %s" % (s, pair(s, b, dsec)))
    print("%s  capped:   %s" % (s, pair(s + "-cap1t", b, dsec)))
    ok_a &= change(s + "-cap1t", b, dsec) < change(s, b, dsec)
print("rule A met:", ok_a, "\n")

print("## B: RPG/MVSEC tuning twins\n")
show([(n, 0) for n in ["esvo", "ts", "esvo-cv", "ts-cap1t", "esvo2", "aa", "esvo2-cv", "aa-cap1t"]], rpg_mvsec)
ident_b = all(same(t, "esvo-cap1t", "../tune9", "esvo-cv") and same(t, "esvo2-cap1t", "../tune9", "esvo2-cv")
              for t in rpg_mvsec)
print("baselines with the cap byte-identical to the uncapped cv ones:", ident_b)
ok_b = ident_b
for s, b in [("ts", "esvo"), ("aa", "esvo2")]:
    print("%s  current (zero start): %s" % (s, pair(s, b, rpg_mvsec)))
    print("%s  cv + cap vs cv baseline: %s" % (s, pair(s + "-cap1t", b + "-cv", rpg_mvsec)))
    ok_b &= (change(s + "-cap1t", b + "-cv", rpg_mvsec) < change(s, b, rpg_mvsec) and
             len(worse(s + "-cap1t", b + "-cv", rpg_mvsec)) <= len(worse(s, b, rpg_mvsec)))
print("rule B met:", ok_b)
