#!/usr/bin/python3
"""Events per (input cell, 1 ms step) on 3 M left events from the middle of the mvsec_indoor_flying1 twin (round 11 README).
Usage: /usr/bin/python3 results/sean/tune11/saturation.py"""
import h5py, numpy as np, sys
f = h5py.File('/work/tw/full/mvsec_indoor_flying1/indoor_flying1_data.hdf5', 'r')
ev = f['davis/left/events']
n = ev.shape[0]
a = ev[n//2 : n//2 + 3_000_000]          # x, y, t, p
x, y, t = a[:, 0].astype(int), a[:, 1].astype(int), a[:, 2]
t0 = t[0]
step = np.floor((t - t0) * 1000).astype(int)  # 1 ms steps
for cell in (16, 32):
    cx, cy = 346 // cell + 1, 260 // cell + 1
    key = (step * cy + y // cell) * cx + x // cell
    cnt = np.bincount(key)
    nz = cnt[cnt > 0]
    steps = step.max() + 1
    print("cell %d: %.1f s, active (cell, step) per step %.1f of %d cells; events per active cell-step: median %d, p10 %d, p90 %d; fraction >= 1/g events: g=2: %.2f, g=0.5: %.2f, g=0.2: %.2f, g=0.1: %.2f" % (
        cell, steps / 1000, len(nz) / steps, cx * cy, np.median(nz), np.percentile(nz, 10), np.percentile(nz, 90),
        (nz >= 1).mean(), (nz >= 2).mean(), (nz >= 5).mean(), (nz >= 10).mean()))
