#!/usr/bin/python3
"""Per run (seed 0): APE, TTR, MTR (metrics.csv), the age of the map at each tracking (decision
ticks since the last map) and the gaps between trackings, for ESVO2, AA-THE-SEAN and its
single-agent ablations. Usage: /usr/bin/python3 -B results/twins-r12/track_gaps.py"""
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
from tsb.csvio import read_decisions, read_metrics  # noqa: E402


def stats(d):
    dec = read_decisions(os.path.join(d, "decisions.csv"))
    age, gap, last_map, last_track = [], [], None, None
    for i, (tracked, mapped, init) in enumerate(zip(dec["tracked"] > 0, dec["mapped"] > 0, dec["initialized"] > 0)):
        if mapped:
            last_map = i
        if tracked and init:
            if last_map is not None:
                age.append(i - last_map)
            if last_track is not None:
                gap.append(i - last_track)
            last_track = i
    m = read_metrics(os.path.join(d, "metrics.csv"))
    age, gap = np.array(age), np.array(gap)
    return (float(m["ape_rms_cm"]), float(m["ttr_pct"]), float(m["mtr_pct"]), age.mean(), np.percentile(age, 90),
            gap.mean(), 100.0 * (gap >= 3).mean())


print("run | APE cm | TTR | MTR | mean map age at a track [ticks] | p90 | mean track gap | gaps >= 3 ticks [%]")
for seq in ("mvsec_indoor_flying1", "mvsec_indoor_flying2", "rpg_desk", "rpg_box", "dsec_zurich_city_04b"):
    for d in ("../twins-full-head/runs/%s__esvo2__s0", "aa/runs/%s__aa-the-sean-r12__s0",
              "ablation/runs/%s__aa-the-sean-r12-sean-map__s0", "ablation/runs/%s__aa-the-sean-r12-sean-track__s0"):
        d = os.path.join(here, d % seq)
        if os.path.isdir(d):
            print("%-60s %6.2f %6.2f %6.2f %6.1f %5.0f %5.2f %5.1f" % ((os.path.basename(d),) + stats(d)))
