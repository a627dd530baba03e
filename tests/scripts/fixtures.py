"""Hand-made run folders in the documented formats of `the_sean_bench run`, for unit tests of the
merge / table / plot code only (the end-to-end tests use the real binary).

make_table_set(dir, sequences, seeds) writes a sweep (jobs.tsv, runs/<id>/job.yaml via tsb.sweep) and
fills each run folder with metrics.csv, decisions.csv, timing.csv, trajectory.txt, ops.csv whose
numbers are consistent with each other (TTR/MTR = mean of the decisions; APE from the trajectory).
"""

import os

import numpy as np

from tsb import catalog, sweep, tum
from tsb.csvio import DECISIONS_COLUMNS, METRICS_COLUMNS


def _circle_gt(t):
    p = np.stack([np.cos(0.5 * t), np.sin(0.5 * t), 0.1 * np.sin(2 * t)], axis=1)
    q = np.tile([0.0, 0.0, 0.0, 1.0], (len(t), 1))
    return p, q


def write_tum(path, t, p, q):
    with open(path, "w") as fh:
        for i in range(len(t)):
            fh.write("%.9f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n" % ((t[i],) + tuple(p[i]) + tuple(q[i])))


def make_twin(path, duration=3.0):
    os.makedirs(path, exist_ok=True)
    t = np.arange(0.0, duration + 1e-9, 0.005)
    p, q = _circle_gt(t)
    write_tum(os.path.join(path, "groundtruth.txt"), t, p, q)
    return path


def fill_run(job, rng, duration=3.0, no_ape=False, with_ops=True):
    d = job["out_dir"]
    tick = 0.01
    t = np.round(np.arange(tick, duration + 1e-9, tick), 6)
    n = len(t)
    sean = job["method"].endswith("the-sean") and job.get("sean") != "none"
    p_track = 0.75 if sean else 1.0
    p_map = 0.12 if sean else 0.2
    tracked = (rng.random(n) < p_track).astype(int)
    mapped = (rng.random(n) < p_map).astype(int) if sean else (np.arange(n) % 5 == 4).astype(int)
    reinit = np.zeros(n, dtype=int)
    reinit[n // 2] = 1 if job["variant"] == "esvo" else 0
    with open(os.path.join(d, "decisions.csv"), "w") as fh:
        fh.write(",".join(DECISIONS_COLUMNS) + "\n")
        for i in range(n):
            row = {"t": "%.9f" % t[i], "events": 1000, "n_e": 3000, "initialized": 1, "a_track": tracked[i],
                   "a_map": mapped[i], "tracked": tracked[i], "mapped": mapped[i], "reinit": reinit[i],
                   "i_track": "0.5" if tracked[i] else "", "n_sgm": "", "n_bm": "", "n_fused": "", "map_size": 800}
            fh.write(",".join(str(row.get(c, "")) for c in DECISIONS_COLUMNS) + "\n")
    gt_t = np.arange(0.0, duration + 1e-9, 0.005)
    est_t = t[tracked > 0]
    p, q = _circle_gt(est_t)
    noise = {"esvo": 0.05, "esvo2": 0.03, "ts-the-sean": 0.04, "aa-the-sean": 0.02}.get(job["variant"], 0.035)
    p = p + rng.normal(0, noise, p.shape)
    # The estimate lives in its own frame: rotate about z and shift (APE aligns it back).
    c, s = np.cos(0.3), np.sin(0.3)
    r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    p_est = p @ r.T + np.array([0.5, -0.2, 0.1])
    write_tum(os.path.join(d, "trajectory.txt"), est_t, p_est, q)
    gp, gq = _circle_gt(gt_t)
    a = tum.ape((gt_t, gp, gq), (est_t, p_est, q))
    with open(os.path.join(d, "timing.csv"), "w") as fh:
        fh.write("stage,calls,total_ms,mean_ms,p50_ms,p90_ms,p99_ms,max_ms\n")
        for stage, calls, ms in (("read_events", n, 0.2), ("event_update", n, 0.3), ("ts_render", tracked.sum(), 0.4),
                                 ("aa_render", mapped.sum(), 0.6), ("tracking", tracked.sum(), 2.0 + rng.random()),
                                 ("mapping", mapped.sum(), 9.0 + rng.random()), ("initialization", 1, 30.0),
                                 ("block_matching", mapped.sum(), 4.0), ("trigger_decide", n, 0.05),
                                 ("trigger_observe", n, 0.1)):
            fh.write("%s,%d,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f\n" % (stage, calls, calls * ms, ms, ms, ms, ms, ms))
    if with_ops:
        with open(os.path.join(d, "ops.csv"), "w") as fh:
            fh.write("module,calls,ops_total,ops_per_call\n")
            for mod, calls, opc in (("ts", tracked.sum(), 39e6), ("aa", mapped.sum(), 63e6),
                                    ("tracking", tracked.sum(), 1.8e9), ("mapping", mapped.sum(), 2.6e9),
                                    ("sean_forward", n, 5e6), ("sean_backprop", n, 69e6)):
                fh.write("%s,%d,%.0f,%.1f\n" % (mod, calls, calls * opc, opc))
    m = {"sequence": job["sequence"], "method": job["method"],
         "ape_rms_cm": "" if no_ape else "%.3f" % (100 * a.rmse), "ape_std_cm": "" if no_ape else "%.3f" % (100 * a.std),
         "ttr_pct": "%.2f" % (100 * tracked.mean()), "mtr_pct": "%.2f" % (100 * mapped.mean()), "decisions": n,
         "tracks": int(tracked.sum()), "maps": int(mapped.sum()), "reinits": int(reinit.sum()), "events": 1000 * n,
         "duration_s": "%.3f" % duration, "wall_s": "%.3f" % (1 + rng.random()), "rtf": "1.000", "peak_rss_mb": "80.0"}
    with open(os.path.join(d, "metrics.csv"), "w") as fh:
        fh.write(",".join(METRICS_COLUMNS) + "\n" + ",".join(str(m[c]) for c in METRICS_COLUMNS) + "\n")
    with open(os.path.join(d, "status"), "w") as fh:
        fh.write("exit_code: 0\nwall_s: %s\n" % m["wall_s"])


def make_table_set(root, sequences=("rpg_box", "rpg_bin", "dsec_zurich_city_04a"), seeds=(0, 1), missing=(),
                   no_ape=(), with_ops=True):
    """A results folder like reproduce_tables.sh writes, before tables and plots. Returns (jobs, out)."""
    twins = os.path.join(root, "twins")
    spec = {"name": "fixture", "out": os.path.join(root, "set"), "binary": "/bin/false", "seeds": list(seeds),
            "sequences": [{"name": s, "path": make_twin(os.path.join(twins, s))} for s in sequences],
            "methods": [{"name": k, "method": m, **({"sean": sc} if sc else {})}
                        for k, (m, sc) in catalog.VARIANTS.items()]}
    jobs, out = sweep.expand(spec)
    sweep.write_jobs(jobs, out, spec)
    rng = np.random.default_rng(7)
    for j in jobs:
        if j["id"] in missing:
            continue
        fill_run(j, rng, no_ape=j["id"] in no_ape, with_ops=with_ops)
    return jobs, out
