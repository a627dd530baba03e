#!/usr/bin/python3
"""Per run (seed 0): APE, TTR, MTR, the age of the map at each tracking (ticks since the last map),
and the gaps between trackings, for ESVO2, AA-THE-SEAN and its single-agent ablations.
Usage (from the repository root): /usr/bin/python3 -B results/twins-r12/track_gaps.py"""
import numpy as np, sys, os, glob
sys.path.insert(0,'scripts')
from tsb import tum
from tsb.csvio import read_decisions
def stats(D):
    dec = read_decisions(D+'/decisions.csv')
    tr = dec['tracked'] > 0; mp = dec['mapped'] > 0; ini = dec['initialized'] > 0
    age = []; gap = []; last_map = None; last_tr = None
    for i in range(len(tr)):
        if mp[i]: last_map = i
        if tr[i] and ini[i]:
            if last_map is not None: age.append(i - last_map)
            if last_tr is not None: gap.append(i - last_tr)
            last_tr = i
    r = tum.ape(tum.read_tum(D+'/groundtruth.txt'), tum.read_tum(D+'/trajectory.txt'))
    age = np.array(age); gap = np.array(gap)
    return 100*np.sqrt(np.mean(r.errors**2)), tr.mean()*100, mp.mean()*100, age.mean(), np.percentile(age,90), gap.mean(), (gap>=3).mean()*100
print('run | APE cm | TTR | MTR | mean map age at a track [ticks] | p90 | mean track gap | gaps >= 3 ticks [%]')
for seq in ['mvsec_indoor_flying1','mvsec_indoor_flying2','rpg_desk','rpg_box','dsec_zurich_city_04b']:
    for D in ['results/twins-full-head/runs/%s__esvo2__s0'%seq, 'results/twins-r12/aa/runs/%s__aa-the-sean-r12__s0'%seq, 'results/twins-r12/ablation/runs/%s__aa-the-sean-r12-sean-map__s0'%seq, 'results/twins-r12/ablation/runs/%s__aa-the-sean-r12-sean-track__s0'%seq]:
        if not os.path.isdir(D): continue
        print('%-60s %6.2f %5.1f %5.1f %6.1f %5.0f %5.2f %5.1f' % ((D.split('/')[-1],) + stats(D)))
