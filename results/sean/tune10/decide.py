#!/usr/bin/python3
"""Round 10's rules A (DSEC) and B (RPG/MVSEC), README, from the runs of this round and of rounds 6, 7, 9.

Usage: /usr/bin/python3 -B results/sean/tune10/decide.py"""
import filecmp
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
from rounds import DSEC_TWINS, RPG_MVSEC_TWINS, Runs  # noqa: E402

dsec = DSEC_TWINS
rpg_mvsec = RPG_MVSEC_TWINS
# name -> (folder, variant); zero-start RPG/MVSEC and uncapped DSEC = the current presets
src = {"esvo": ("../tune7", "esvo"), "ts": ("../tune7", "ts-cap0"), "esvo2": ("../tune6", "esvo2"),
       "aa": ("../tune6", "aa-rt0.9-cap5"), "esvo-cv": ("../tune9", "esvo-cv"), "esvo2-cv": ("../tune9", "esvo2-cv"),
       "ts-cap1t": (".", "ts-cap1t"), "aa-cap1t": (".", "aa-cap1t")}
runs = Runs(here)
for name, (sub, variant) in src.items():
    runs.load(sub, variant, name)
change, worse = runs.change, runs.worse


def same(tw, variant, ref_folder, ref_variant):
    p = lambda f, v: os.path.join(here, f, "runs", "%s__%s__s0" % (tw, v), "trajectory.txt")
    return filecmp.cmp(p("baselines", variant), p(ref_folder, ref_variant), shallow=False)


def pair(a, b, twins):
    return "APE %+.1f %%, TTR %+.1f %%, MTR %+.1f %%, worse > 10 %%: %s, reinits %d" % (
        change(a, b, twins), change(a, b, twins, 1), change(a, b, twins, 2), worse(a, b, twins) or "none",
        runs.reinits(a, twins))


print("## A: DSEC tuning twins (APE cm mean±std / TTR / MTR (reinits over seeds))\n")
runs.table(["esvo", "ts", "ts-cap1t", "esvo2", "aa", "aa-cap1t"], dsec)
ident_a = all(same(t, "esvo-cap1t", "../tune7", "esvo") and same(t, "esvo2-cap1t", "../tune6", "esvo2") for t in dsec)
print("baselines with the cap byte-identical:", ident_a)
ok_a = ident_a
for s, b in [("ts", "esvo"), ("aa", "esvo2")]:
    print("%s  uncapped: %s" % (s, pair(s, b, dsec)))
    print("%s  capped:   %s" % (s, pair(s + "-cap1t", b, dsec)))
    ok_a &= change(s + "-cap1t", b, dsec) < change(s, b, dsec)
print("rule A met:", ok_a, "\n")

print("## B: RPG/MVSEC tuning twins\n")
runs.table(["esvo", "ts", "esvo-cv", "ts-cap1t", "esvo2", "aa", "esvo2-cv", "aa-cap1t"], rpg_mvsec)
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
