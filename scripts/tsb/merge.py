"""Run folders (job.yaml + metrics.csv) -> one runs.csv.

One row per job; status is ok (metrics.csv exists), failed (status file with non-zero exit) or
missing (never finished). The metric columns are metrics.csv's own; `sequence`, `variant`, `seed`
and `params` come from job.yaml (metrics.csv's sequence/method are kept as run_sequence and
run_method: an ablation run of aa-the-sean reports method aa-the-sean).
"""

import csv
import os

import yaml

from .csvio import METRICS_COLUMNS, read_metrics, read_text, write_rows

JOB_COLUMNS = ["job_id", "sequence", "paper_name", "dataset", "variant", "method", "sean", "seed", "params",
               "status", "run_dir"]
METRIC_COLUMNS = [c for c in METRICS_COLUMNS if c not in ("sequence", "method")]
RUNS_COLUMNS = JOB_COLUMNS + METRIC_COLUMNS + ["run_sequence", "run_method", "job_wall_s"]


def params_str(params):
    return ";".join("%s=%s" % (k, v) for k, v in sorted((params or {}).items()))


def read_job(run_dir):
    with open(os.path.join(run_dir, "job.yaml")) as fh:
        return yaml.safe_load(fh)


def _status_file(run_dir):
    p = os.path.join(run_dir, "status")
    if not os.path.exists(p):
        return {}
    try:
        return yaml.safe_load(read_text(p)) or {}
    except yaml.YAMLError:
        return {}


def collect(runs_dir, base_dir):
    """Rows of runs.csv for every job folder under runs_dir (sorted by job id)."""
    rows = []
    if not os.path.isdir(runs_dir):
        raise ValueError("%s: no runs folder" % runs_dir)
    for name in sorted(os.listdir(runs_dir)):
        d = os.path.join(runs_dir, name)
        if not os.path.isfile(os.path.join(d, "job.yaml")):
            continue
        job = read_job(d)
        st = _status_file(d)
        row = {"job_id": job["id"], "sequence": job["sequence"], "paper_name": job.get("paper_name") or "",
               "dataset": job.get("dataset") or "", "variant": job["variant"], "method": job["method"],
               "sean": job.get("sean") or "", "seed": job["seed"], "params": params_str(job.get("params")),
               "run_dir": os.path.relpath(d, base_dir), "job_wall_s": st.get("wall_s", "")}
        mpath = os.path.join(d, "metrics.csv")
        if os.path.exists(mpath):
            m = read_metrics(mpath)
            row["status"] = "ok"
            for c in METRIC_COLUMNS:
                row[c] = m[c]
            row["run_sequence"] = m["sequence"]
            row["run_method"] = m["method"]
        else:
            row["status"] = "failed" if st.get("exit_code") not in (None, 0) else "missing"
        rows.append(row)
    return rows


def merge(out_dir, runs_csv=None):
    """Writes <out_dir>/runs.csv from <out_dir>/runs/*; returns the rows."""
    runs_csv = runs_csv or os.path.join(out_dir, "runs.csv")
    rows = collect(os.path.join(out_dir, "runs"), os.path.dirname(os.path.abspath(runs_csv)))
    write_rows(runs_csv, RUNS_COLUMNS, rows)
    return rows


# The fixed-rate baselines of every full-twin table set under results/ (10 twins, then 04c / 04d),
# seeds 0-2, as folders relative to the set.
TWIN_BASELINES = [("../twins-full-head", {"esvo": "esvo", "esvo2": "esvo2"}),
                  ("../twins-full-cd", {"esvo": "esvo", "esvo2": "esvo2"})]


def combine_with_baselines(here, sources, out="runs.csv"):
    """combine(HERE, TWIN_BASELINES + sources) and a one-line report; returns the row count."""
    n = combine(here, TWIN_BASELINES + list(sources), out)
    print("%d rows -> %s" % (n, os.path.join(here, out)))
    return n


def combine(here, sources, out="runs.csv"):
    """Rows of several runs.csv into HERE/OUT: sources = [(subfolder, {variant: new name}), ...].

    Keeps only the listed variants, renames them, rewrites run_dir relative to HERE and job_id to
    <sequence>__<variant>__s<seed>; every esvo2 row is also written as aa-the-sean-sean-none
    (`--method aa-the-sean --sean none` gives a trajectory byte-identical to esvo2's). Returns the
    number of rows written.
    """
    rows, header = [], None
    for sub, rename in sources:
        with open(os.path.join(here, sub, "runs.csv")) as f:
            r = csv.DictReader(f)
            header = header or r.fieldnames
            for row in r:
                if row["variant"] not in rename:
                    continue
                row = dict(row)
                row["variant"] = rename[row["variant"]]
                row["run_dir"] = os.path.join(sub, row["run_dir"])
                row["job_id"] = "%s__%s__s%s" % (row["sequence"], row["variant"], row["seed"])
                rows.append(row)
                if row["variant"] == "esvo2":
                    alias = dict(row, variant="aa-the-sean-sean-none", method="aa-the-sean", sean="none")
                    alias["job_id"] = "%s__%s__s%s" % (row["sequence"], alias["variant"], row["seed"])
                    rows.append(alias)
    with open(os.path.join(here, out), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        w.writerows(rows)
    return len(rows)
