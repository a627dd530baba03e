"""Shared pieces of the tuning rounds' decide.py scripts (results/sean/tune9 ... tune12): seed
results per (name, twin) from sweep runs.csv files, their means, the mean per-twin change against a
baseline, the twins worse by > 10 %, the per-twin Markdown table, round 11/12's rule, and the SEAN
share of runs (run_times, share_table, save_shares; share18/ and share20/collect.py, tune13/share.py).

Each decide.py keeps its own rule as its README states it; this module only holds what they share."""
import collections
import csv
import os
import statistics as st

# The 6 independent tuning twins of /work/tw/tune3 (other scene seeds; MVSEC/DSEC segments outside
# every evaluation window), by family.
RPG_MVSEC_TWINS = ["rpg_box_s101", "rpg_monitor_s102", "mvsec1_post_s103", "mvsec3_post_s104"]
DSEC_TWINS = ["dsec_a_post_s105", "dsec_e_post_s106"]
TUNING_TWINS = RPG_MVSEC_TWINS + DSEC_TWINS

# Top-level stages of a run's timing.csv: their sum is the run time of the SEAN share
# (../twins-r4/share.py); trigger_decide + trigger_observe is SEAN, sean_train its training steps.
TOP_STAGES = {"read_events", "event_update", "trigger_decide", "ts_render", "aa_render", "initialization",
              "trigger_observe", "tracking", "mapping"}


def run_times(run_dir):
    """(SEAN ms, of it training ms, run ms) from run_dir/timing.csv."""
    t = {x["stage"]: float(x["total_ms"]) for x in csv.DictReader(open(os.path.join(run_dir, "timing.csv")))}
    return (t.get("trigger_decide", 0.0) + t.get("trigger_observe", 0.0), t.get("sean_train", 0.0),
            sum(v for k, v in t.items() if k in TOP_STAGES))


def share_table(rows, columns):
    """Markdown table of the SEAN share per group: rows are (group tuple, SEAN ms, training ms, run ms,
    decisions), summed per group; `columns` names the group fields."""
    acc = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0])
    for group, sean, train, run, decisions in rows:
        a = acc[group]
        a[0] += sean
        a[1] += train
        a[2] += run
        a[3] += decisions
    print("| " + " | ".join(columns) + " | SEAN share | SEAN ms per tick | of it training | share without training |")
    print("|---" * (len(columns) + 4) + "|")
    for group in sorted(acc):
        s, tr, tot, n = acc[group]
        print("| %s | %.1f %% | %.3f | %.3f | %.1f %% |" % (" | ".join(group), 100 * s / tot, s / n, tr / n,
                                                         100 * (s - tr) / tot))


def save_shares(here, rows, columns):
    """Writes rows (dicts with sean_ms, train_ms, run_ms, decisions and the `columns`) to
    here/shares.csv and prints their share_table grouped by `columns`."""
    with open(os.path.join(here, "shares.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    share_table([(tuple(r[c] for c in columns), float(r["sean_ms"]), float(r["train_ms"]), float(r["run_ms"]),
                  int(r["decisions"])) for r in rows], columns)


class Runs:
    """(APE RMS cm, TTR %, MTR %, reinits) of every ok run, per (name, twin)."""

    def __init__(self, here):
        self.here = here
        self.runs = {}

    def load(self, folder, variant, name=None, twins=None):
        """Runs of `variant` in HERE/folder/runs.csv (only `twins` if given) under `name` (default: variant)."""
        for r in csv.DictReader(open(os.path.join(self.here, folder, "runs.csv"))):
            if r["variant"] == variant and r["status"] == "ok" and (twins is None or r["sequence"] in twins):
                self.runs.setdefault((name or variant, r["sequence"]), []).append(
                    (float(r["ape_rms_cm"]), float(r["ttr_pct"]), float(r["mtr_pct"]), int(r["reinits"])))

    def seeds(self, name, twin):
        return self.runs[(name, twin)]

    def mean(self, name, twin, i=0):
        """Seed mean of column i (0 APE, 1 TTR, 2 MTR)."""
        return st.mean(v[i] for v in self.runs[(name, twin)])

    def std(self, name, twin):
        """Sample std of APE over seeds."""
        return st.stdev(v[0] for v in self.runs[(name, twin)])

    def reinits(self, name, twins):
        return sum(v[3] for t in twins for v in self.runs[(name, t)])

    def change(self, a, b, twins, i=0):
        """Mean over twins of (a - b) / b of the seed means, in %."""
        return 100 * st.mean((self.mean(a, t, i) - self.mean(b, t, i)) / self.mean(b, t, i) for t in twins)

    def worse(self, a, b, twins):
        """Twins where a's APE seed mean is more than 10 % above b's."""
        return [t for t in twins if self.mean(a, t) > 1.1 * self.mean(b, t)]

    def cell(self, name, twin):
        """APE mean±std / TTR / MTR (reinits over seeds)."""
        return "%.2f±%.2f / %.1f / %.1f (%d)" % (self.mean(name, twin), self.std(name, twin), self.mean(name, twin, 1),
                                                 self.mean(name, twin, 2), self.reinits(name, [twin]))

    def table(self, names, twins):
        """Markdown table, one row per twin, one cell column per name, then an empty line."""
        print("| twin | " + " | ".join(names) + " |")
        print("|---|" + "---|" * len(names))
        for t in twins:
            print("| %s | " % t + " | ".join(self.cell(n, t) for n in names) + " |")
        print()


def targets_rule(runs, twins, preset, baseline, candidates, shown=()):
    """Rounds 11 and 12: among `candidates` whose TTR saving is >= 15 % and MTR saving >= 35 % vs
    `baseline`, the lowest mean APE change; adopted iff it is below the preset's and no more twins
    are worse by > 10 %. `shown` are listed too but not eligible."""
    names = [preset] + list(candidates) + list(shown)
    print("## %s vs %s (APE cm mean±std / TTR / MTR (reinits))\n" % (preset, baseline))
    runs.table([baseline] + names, twins)
    cur = runs.change(preset, baseline, twins)
    best = None
    for n in names:
        c, ttr, mtr = runs.change(n, baseline, twins), runs.change(n, baseline, twins, 1), runs.change(n, baseline, twins, 2)
        w = runs.worse(n, baseline, twins)
        print("%-8s APE %+.1f %%, TTR %+.1f %%, MTR %+.1f %%, worse > 10 %%: %s" % (n, c, ttr, mtr, w or "none"))
        if n in candidates and ttr <= -15 and mtr <= -35 and (best is None or c < best[1]):
            best = (n, c, len(w))
    ok = best is not None and best[1] < cur and best[2] <= len(runs.worse(preset, baseline, twins))
    print("candidate:", best, "-> adopt" if ok else "-> keep the current preset", "\n")
