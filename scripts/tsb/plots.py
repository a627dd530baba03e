"""Plots of runs and table sets (PNG + SVG): the paper's Fig. 5 and trigger rasters.

  trajectories   estimate(s) SE(3)-aligned to the ground truth (Umeyama, as evo), top and side view
                 (Fig. 5a/b)
  ape_time       translation APE [cm] over time of the aligned estimate(s)
  rates_speed    camera speed from the ground truth and TTR / MTR in a sliding window (Fig. 5c)
  raster         executed tracking / mapping triggers per tick (and re-initialisations) per policy
plot_set also writes the paper's Fig. 5 panels at the top of the plots folder when the set has the
sequences: fig5a_* (indoor1) and fig5b_* (indoor3) trajectories, fig5c_* (TS-THE-SEAN on indoor1).
"""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import catalog, tum  # noqa: E402
from .csvio import read_decisions, read_rows, read_text  # noqa: E402

COLORS = {"gt": "k", "esvo": "tab:blue", "esvo2": "tab:orange", "ts-the-sean": "tab:green",
          "aa-the-sean": "tab:red", "ts-event-count": "tab:cyan", "aa-event-count": "tab:olive",
          "aa-the-sean-sean-none": "tab:gray", "aa-the-sean-sean-map": "tab:purple",
          "aa-the-sean-sean-track": "tab:brown"}
LABELS = {"esvo": "ESVO", "esvo2": "ESVO2 w/o IMU", "ts-the-sean": "TS-THE-SEAN", "aa-the-sean": "AA-THE-SEAN",
          "ts-event-count": "TS-event-count", "aa-event-count": "AA-event-count",
          "aa-the-sean-sean-none": "AA-THE-SEAN (no SEAN)", "aa-the-sean-sean-map": "AA-THE-SEAN (map SEAN)",
          "aa-the-sean-sean-track": "AA-THE-SEAN (track SEAN)"}


def save(fig, path_noext):
    os.makedirs(os.path.dirname(path_noext) or ".", exist_ok=True)
    out = []
    for ext in ("png", "svg"):
        p = "%s.%s" % (path_noext, ext)
        fig.savefig(p, dpi=120, bbox_inches="tight")
        out.append(p)
    plt.close(fig)
    return out


def sliding_rate(t, x, window_s):
    """100 * mean of x over [t_i - w/2, t_i + w/2] for every tick i."""
    t = np.asarray(t)
    c = np.concatenate([[0.0], np.cumsum(np.nan_to_num(x))])
    lo = np.searchsorted(t, t - window_s / 2.0, side="left")
    hi = np.searchsorted(t, t + window_s / 2.0, side="right")
    n = np.maximum(hi - lo, 1)
    return 100.0 * (c[hi] - c[lo]) / n


def gt_speeds(gt, window_s=0.2):
    """Linear [m/s] and angular [rad/s] camera speed at the ground-truth stamps, central differences
    over window_s or 2.5 ground-truth intervals where the ground truth is sparser (DSEC: 10 Hz; a
    0.2 s window there would hold one pose and give 0)."""
    gt_t = np.asarray(gt[0])
    sw = max(window_s, 2.5 * float(np.median(np.diff(gt_t)))) if len(gt_t) > 1 else window_s
    return tum.speed(gt_t, gt[1], window_s=sw), tum.angular_speed(gt_t, gt[2], window_s=sw)


def rate_correlations(dec, gt, window_s=1.0, skip_s=0.0):
    """Fig. 5(c) as numbers for one run: Pearson correlations over its decision ticks (initialised,
    inside the ground truth, from skip_s after the first tick on) between the ground-truth camera
    speed v, the event activity N_e (decisions.csv `n_e`, events of the last 30 ms) in the sliding
    window, and the sliding-window MTR / TTR; also the angular speed w (image motion of a distant
    scene is mostly rotation). SEAN sees only events, so its triggers can follow v only as far as
    N_e does. Returns a dict with keys speed_ne, angular_ne, ne_mtr, ne_ttr, speed_mtr, speed_ttr
    (nan where a series is constant); gt = (stamps, positions, quaternions xyzw) as tum.read_tum."""
    gt_t = gt[0]
    t = np.asarray(dec["t"], dtype=float)
    gv, gw = gt_speeds(gt)
    ok = (np.asarray(dec["initialized"]) > 0) & (t >= gt_t[0]) & (t <= gt_t[-1])
    if len(t):
        ok &= t >= t[0] + skip_s
    series = {"speed": np.interp(t, gt_t, gv), "angular": np.interp(t, gt_t, gw), "ne": sliding_rate(t, dec["n_e"], window_s) / 100.0,
              "mtr": sliding_rate(t, dec["mapped"], window_s), "ttr": sliding_rate(t, dec["tracked"], window_s)}

    def corr(a, b):
        x, y = series[a][ok], series[b][ok]
        return float(np.corrcoef(x, y)[0, 1]) if len(x) > 2 and np.std(x) > 0 and np.std(y) > 0 else float("nan")

    return {"speed_ne": corr("speed", "ne"), "angular_ne": corr("angular", "ne"), "ne_mtr": corr("ne", "mtr"), "ne_ttr": corr("ne", "ttr"),
            "speed_mtr": corr("speed", "mtr"), "speed_ttr": corr("speed", "ttr")}


def forced_maps(initialized, a_map, k):
    """Per tick: True where a map was decided right after >= k idle decision ticks while
    initialised, i.e. where trigger.sean.max_idle_ticks_map = k forced it (decisions.csv columns
    `initialized`, `a_map`)."""
    out, idle = [], 0
    for init, a in zip(initialized, a_map):
        forced = False
        if not int(init):
            idle = 0
        elif int(a):
            forced, idle = idle >= k, 0
        else:
            idle += 1
        out.append(forced)
    return out


class RunData:
    """What the plots need of one run folder: decisions, the estimate, the ground truth, APE."""

    def __init__(self, run_dir, gt_path=None, label=None, variant=None):
        self.dir = run_dir
        self.job = {}
        jp = os.path.join(run_dir, "job.yaml")
        if os.path.exists(jp):
            import yaml
            self.job = yaml.safe_load(read_text(jp)) or {}
        self.variant = variant or self.job.get("variant") or self.job.get("method") or os.path.basename(run_dir)
        self.label = label or LABELS.get(self.variant, self.variant)
        self.notes = []
        self.dec = read_decisions(os.path.join(run_dir, "decisions.csv"))
        self.est = None
        tp = os.path.join(run_dir, "trajectory.txt")
        try:
            self.est = tum.read_tum(tp)
        except (OSError, ValueError) as e:
            self.notes.append("no estimate: %s" % e)
        self.gt = None
        self.gt_path = gt_path or self._find_gt()
        if self.gt_path:
            try:
                self.gt = tum.read_tum(self.gt_path)
            except (OSError, ValueError) as e:
                self.notes.append("no ground truth: %s" % e)
                self.gt = None
        else:
            self.notes.append("no ground truth file found (groundtruth.txt in the run folder, job.yaml gt or "
                              "the twin folder)")
        self.ape = None
        if self.est is not None and self.gt is not None:
            try:
                self.ape = tum.ape(self.gt, self.est, "se3")
            except ValueError as e:
                self.notes.append("no APE: %s" % e)

    def _find_gt(self):
        for p in (os.path.join(self.dir, "groundtruth.txt"), self.job.get("gt"),
                  os.path.join(self.job.get("sequence_path") or "/nonexistent", "groundtruth.txt")):
            if p and os.path.isfile(p):
                return p
        return None

    def aligned_estimate(self):
        if self.ape is None:
            return None
        return tum.apply_alignment(self.est[1], self.ape)


def time_origin(runs):
    """Common time origin of a figure: the first decision tick of its runs (stamps are seconds on
    the recording's clock, e.g. UNIX time)."""
    firsts = [r.dec["t"][0] for r in runs if len(r.dec["t"])]
    return min(firsts) if firsts else 0.0


def _t_label(t0):
    return "t - t0 [s]  (t0 = %.3f s)" % t0


def _gt_window(gt, t0, t1, margin=0.5):
    t, p, _ = gt
    m = (t >= t0 - margin) & (t <= t1 + margin)
    return (t[m], p[m]) if np.any(m) else (t, p)


def plot_trajectories(runs, path_noext, title):
    """Fig. 5a/b: ground truth and every run's SE(3)-aligned estimate; top (x-y) and side (x-z) view."""
    ref = next((r for r in runs if r.gt is not None), None)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    if ref is None:
        for ax in axes:
            ax.text(0.5, 0.5, "no ground truth", ha="center", transform=ax.transAxes)
        fig.suptitle(title)
        return save(fig, path_noext)
    t_all = [r.dec["t"] for r in runs if len(r.dec["t"])]
    t0 = min(t[0] for t in t_all) if t_all else ref.gt[0][0]
    t1 = max(t[-1] for t in t_all) if t_all else ref.gt[0][-1]
    _, gp = _gt_window(ref.gt, t0, t1)
    for ax, (i, j, name) in zip(axes, ((0, 1, "top view (x-y)"), (0, 2, "side view (x-z)"))):
        ax.plot(gp[:, i], gp[:, j], color=COLORS["gt"], lw=2.0, label="ground truth")
        for r in runs:
            xa = r.aligned_estimate()
            if xa is None:
                continue
            ax.plot(xa[:, i], xa[:, j], color=COLORS.get(r.variant), lw=1.2,
                    label="%s (APE %.1f cm)" % (r.label, 100 * r.ape.rmse))
        ax.set_xlabel("xyz"[i] + " [m]")
        ax.set_ylabel("xyz"[j] + " [m]")
        ax.set_title(name)
        ax.axis("equal")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(title + "  (estimates SE(3)-aligned to the ground truth, Umeyama)")
    return save(fig, path_noext)


def plot_ape_time(runs, path_noext, title):
    fig, ax = plt.subplots(figsize=(10, 3.6))
    t0 = time_origin(runs)
    any_ape = False
    for r in runs:
        if r.ape is None:
            continue
        any_ape = True
        ax.plot(r.ape.t - t0, 100 * r.ape.errors, color=COLORS.get(r.variant), lw=1.0,
                label="%s (RMS %.1f, STD %.1f cm)" % (r.label, 100 * r.ape.rmse, 100 * r.ape.std))
    if not any_ape:
        ax.text(0.5, 0.5, "no APE (no ground truth or no associated poses)", ha="center", transform=ax.transAxes)
    ax.set_xlabel(_t_label(t0))
    ax.set_ylabel("APE [cm]")
    ax.grid(alpha=0.3)
    if any_ape:
        ax.legend(fontsize=8)
    ax.set_title(title + ": translation APE over time (SE(3)-aligned)")
    return save(fig, path_noext)


def plot_rates_speed(runs, path_noext, title, window_s=1.0):
    """Fig. 5c: camera speed (ground truth) and sliding-window MTR / TTR of each run."""
    fig, (ax_m, ax_t, ax_s) = plt.subplots(3, 1, figsize=(10, 8.2), sharex=True,
                                           gridspec_kw={"height_ratios": [2, 2, 1.3], "hspace": 0.42})
    ref = next((r for r in runs if r.gt is not None), None)
    tz = time_origin(runs)
    for r in runs:
        t = r.dec["t"]
        if len(t) == 0:
            continue
        c = COLORS.get(r.variant)
        ax_m.plot(t - tz, sliding_rate(t, r.dec["mapped"], window_s), color=c, lw=1.2,
                  label="%s (MTR %.1f %%)" % (r.label, 100 * np.nanmean(r.dec["mapped"])))
        ax_t.plot(t - tz, sliding_rate(t, r.dec["tracked"], window_s), color=c, lw=1.2,
                  label="%s (TTR %.1f %%)" % (r.label, 100 * np.nanmean(r.dec["tracked"])))
    ax_m.set_ylabel("MTR [%%] (%.1f s window)" % window_s)
    ax_t.set_ylabel("TTR [%%] (%.1f s window)" % window_s)
    for ax in (ax_m, ax_t):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    if ref is not None and len(ref.dec["t"]):
        gt_t = ref.gt[0]
        v = gt_speeds(ref.gt, window_s=min(0.2, window_s))[0]
        t0, t1 = ref.dec["t"][0], ref.dec["t"][-1]
        m = (gt_t >= t0) & (gt_t <= t1)
        if np.any(m):
            ax_s.plot(gt_t[m] - tz, v[m], color="k", lw=1.2, label="camera speed (ground truth)")
            ax_s.set_ylabel("speed [m/s]")
            ax_s.legend(fontsize=8, loc="upper right")
            # The event activity N_e (what SEAN sees) on a second axis, and per run the correlations
            # of the windowed MTR with the speed and with N_e (printed in the title).
            rt, ne = ref.dec["t"], ref.dec["n_e"]
            if len(rt) > 10 and np.any(np.isfinite(ne)):
                ax_e = ax_s.twinx()
                ax_e.plot(rt - tz, sliding_rate(rt, ne, window_s) / 100.0, color="tab:gray", lw=1.0,
                          label="event activity N_e (%.1f s window)" % window_s)
                ax_e.set_ylabel("N_e [events / 30 ms]", fontsize=8)
                ax_e.legend(fontsize=8, loc="upper left")
            cc, head = [], ""
            for r in runs:
                if len(r.dec["t"]) > 10:
                    c = rate_correlations(r.dec, r.gt if r.gt is not None else ref.gt, window_s)
                    cc.append("%s %+.2f / %+.2f" % (r.label, c["speed_mtr"], c["ne_mtr"]))
                    if r is ref:
                        head = "corr(speed, N_e) %+.2f, corr(angular speed, N_e) %+.2f" % (c["speed_ne"],
                                                                                          c["angular_ne"])
            if cc:
                lines = [head] if head else []
                lines.append("corr(speed, MTR) / corr(N_e, MTR): " + ", ".join(cc[:2]))
                if len(cc) > 2:
                    lines.append(", ".join(cc[2:]))
                ax_s.set_title("\n".join(lines), fontsize=8)
        else:
            ax_s.text(0.5, 0.5, "ground truth does not cover the decision times", ha="center",
                      transform=ax_s.transAxes)
    else:
        ax_s.text(0.5, 0.5, "no ground truth: no speed", ha="center", transform=ax_s.transAxes)
    ax_s.set_xlabel(_t_label(tz))
    ax_s.grid(alpha=0.3)
    fig.suptitle(title + ": trigger rates vs camera speed")
    return save(fig, path_noext)


def plot_raster(runs, path_noext, title):
    """Executed tracking (|) and mapping triggers per tick for each policy; x = re-initialisation."""
    n = len(runs)
    fig, ax = plt.subplots(figsize=(11, 0.9 + 0.55 * 2 * n))
    yt, yl = [], []
    tz = time_origin(runs)
    for k, r in enumerate(runs):
        t = r.dec["t"] - tz
        base = 2 * (n - 1 - k)
        for j, (col, name) in enumerate((("mapped", "map"), ("tracked", "track"))):
            y = base + j
            sel = t[r.dec[col] > 0.5]
            ax.vlines(sel, y - 0.38, y + 0.38, color=COLORS.get(r.variant, "k"), lw=0.6)
            yt.append(y)
            yl.append("%s %s (%.1f %%)" % (r.label, name, 100 * np.nanmean(r.dec[col]) if len(t) else math.nan))
        reinit = t[r.dec["reinit"] > 0.5]
        if len(reinit):
            ax.plot(reinit, np.full(len(reinit), base + 0.5), "kx", ms=6)
    ax.set_yticks(yt)
    ax.set_yticklabels(yl, fontsize=8)
    ax.set_xlabel(_t_label(tz))
    ax.set_ylim(-0.8, 2 * n - 0.2)
    ax.grid(axis="x", alpha=0.3)
    ax.set_title(title + ": executed triggers per 10 ms tick (x = re-initialisation)")
    return save(fig, path_noext)




def plot_set(results_dir, out_dir=None, window_s=1.0, log=print, sequences=None):
    """Per sequence of runs.csv (lowest seed): trajectories and APE of the paper's methods, rates vs
    speed of the THE-SEAN variants with their baselines, and the trigger raster of every variant."""
    out_dir = out_dir or os.path.join(results_dir, "plots")
    rows = [r for r in read_rows(os.path.join(results_dir, "runs.csv")) if r["status"] == "ok"]
    seqs = []
    for r in rows:
        if r["sequence"] not in seqs and (sequences is None or r["sequence"] in sequences):
            seqs.append(r["sequence"])
    order = list(catalog.load_sequences())
    seqs.sort(key=lambda s: order.index(s) if s in order else len(order))
    files = []
    for s in seqs:
        sr = [r for r in rows if r["sequence"] == s]
        seed = min(int(r["seed"]) for r in sr)
        by_var = {}
        for r in sr:
            if int(r["seed"]) == seed and r["variant"] not in by_var:
                by_var[r["variant"]] = RunData(os.path.join(results_dir, r["run_dir"]), variant=r["variant"])
        variants = [v for v in catalog.VARIANTS if v in by_var] + sorted(v for v in by_var if v not in catalog.VARIANTS)
        main = [by_var[v] for v in catalog.MAIN_VARIANTS if v in by_var]
        name = "%s (%s, seed %d)" % (s, sr[0].get("paper_name") or s, seed)
        d = os.path.join(out_dir, s)
        if main:
            files += plot_trajectories(main, os.path.join(d, "trajectories"), name)
            files += plot_ape_time(main, os.path.join(d, "ape_time"), name)
        rate_runs = [by_var[v] for v in ("esvo", "ts-the-sean", "esvo2", "aa-the-sean") if v in by_var]
        if rate_runs:
            files += plot_rates_speed(rate_runs, os.path.join(d, "rates_speed"), name, window_s)
        files += plot_raster([by_var[v] for v in variants], os.path.join(d, "raster"), name)
        # The paper's Fig. 5: (a) indoor1 and (b) indoor3 trajectories, (c) TS-THE-SEAN MTR vs speed on indoor1.
        fig = {"mvsec_indoor_flying1": "fig5a", "mvsec_indoor_flying3": "fig5b"}.get(s)
        if fig and main:
            files += plot_trajectories(main, os.path.join(out_dir, fig + "_trajectories_" + s), name)
        if s == "mvsec_indoor_flying1" and "ts-the-sean" in by_var:
            files += plot_rates_speed([by_var["ts-the-sean"]], os.path.join(out_dir, "fig5c_mtr_vs_speed_" + s), name,
                                      window_s)
        for v in variants:
            for note in by_var[v].notes:
                log("plots: %s %s: %s" % (s, v, note))
    return files
