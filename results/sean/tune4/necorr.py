import sys, os, glob, numpy as np
sys.path.insert(0, "scripts")
from tsb import tum
for d in sorted(glob.glob("results/twins-final/aa/runs/*__aa-the-sean-final__s0")):
    dec = np.genfromtxt(os.path.join(d, "decisions.csv"), delimiter=",", names=True)
    gt_t, gt_p, _ = tum.read_tum(os.path.join(d, "groundtruth.txt"))
    t = dec["t"]; sw = max(0.2, 2.5*float(np.median(np.diff(gt_t))))
    v = np.interp(t, gt_t, tum.speed(gt_t, gt_p, window_s=sw))
    ne = dec["n_e"].astype(float)
    # bias-corrected EMA rate 0.01 and 0.001
    out=[]
    for rate in (0.01, 0.001):
        m=0; w=0; norm=[]
        for x in ne:
            norm.append(x/(m/w) if w>0 else 1.0)
            m=(1-rate)*m+rate*x; w=(1-rate)*w+rate
        norm=np.array(norm)
        out.append(np.corrcoef(v, norm)[0,1])
    print(os.path.basename(d)[:24], "corr(v,Ne)=%+.2f  corr(v,ne/ema.01)=%+.2f  ema.001=%+.2f" % (np.corrcoef(v,ne)[0,1], out[0], out[1]))
