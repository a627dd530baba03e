"""Readers of the CSV files `the_sean_bench run` writes (header line + rows, ',' separated)."""

import csv
import math
import os

import numpy as np

METRICS_COLUMNS = ["sequence", "method", "ape_rms_cm", "ape_std_cm", "ttr_pct", "mtr_pct", "decisions", "tracks",
                   "maps", "reinits", "events", "duration_s", "wall_s", "rtf", "peak_rss_mb"]
DECISIONS_COLUMNS = ["t", "events", "n_e", "initialized", "a_track", "a_map", "tracked", "mapped", "reinit",
                     "i_track", "n_sgm", "n_bm", "n_fused", "map_size", "q_map_on", "q_map_off", "q_track_on",
                     "q_track_off", "eps_map", "eps_track", "reward_map", "reward_track", "loss_map", "loss_track"]
TIMING_COLUMNS = ["stage", "calls", "total_ms", "mean_ms", "p50_ms", "p90_ms", "p99_ms", "max_ms"]
OPS_COLUMNS = ["module", "calls", "ops_total", "ops_per_call"]


def to_float(s):
    """float of a CSV field; NaN for an empty field."""
    if s is None:
        return math.nan
    s = s.strip()
    return float(s) if s else math.nan


def read_rows(path, required=None):
    """List of dicts; raises ValueError naming the file if a required column is missing."""
    with open(path, newline="") as fh:
        r = csv.DictReader(fh)
        if r.fieldnames is None:
            raise ValueError("%s: empty file (no header)" % path)
        missing = [c for c in (required or []) if c not in r.fieldnames]
        if missing:
            raise ValueError("%s: missing column(s) %s (header: %s)" % (path, ", ".join(missing),
                                                                        ",".join(r.fieldnames)))
        return list(r)


def read_metrics(path):
    rows = read_rows(path, METRICS_COLUMNS)
    if len(rows) != 1:
        raise ValueError("%s: expected one row, got %d" % (path, len(rows)))
    return rows[0]


def read_decisions(path, columns=("t", "a_track", "a_map", "tracked", "mapped", "reinit", "initialized"),
                   optional=("n_e",)):
    """dict column -> numpy float array (empty fields NaN); `optional` columns are NaN when absent."""
    with open(path, newline="") as fh:
        r = csv.reader(fh)
        header = next(r, None)
        if header is None:
            raise ValueError("%s: empty file (no header)" % path)
        idx = {}
        for c in columns:
            if c not in header:
                raise ValueError("%s: missing column %s" % (path, c))
            idx[c] = header.index(c)
        opt = [c for c in optional if c in header and c not in idx]
        for c in opt:
            idx[c] = header.index(c)
        data = {c: [] for c in idx}
        for row in r:
            for c in idx:
                data[c].append(to_float(row[idx[c]]) if idx[c] < len(row) else math.nan)
    n = len(data[columns[0]]) if columns else 0
    for c in optional:
        data.setdefault(c, [math.nan] * n)
    return {c: np.asarray(v, dtype=np.float64) for c, v in data.items()}


def read_timing(path):
    """stage -> dict(calls, total_ms, mean_ms, ...) as floats."""
    out = {}
    for row in read_rows(path, ["stage", "calls", "total_ms"]):
        out[row["stage"]] = {k: to_float(v) for k, v in row.items() if k != "stage"}
    return out


def read_ops(path):
    """module -> dict(calls, ops_total, ops_per_call); None if the file does not exist."""
    if not os.path.exists(path):
        return None
    out = {}
    for row in read_rows(path, OPS_COLUMNS):
        out[row["module"]] = {k: to_float(row[k]) for k in ("calls", "ops_total", "ops_per_call")}
    return out


def write_rows(path, columns, rows):
    """Writes a CSV atomically (temporary file + rename)."""
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else r.get(c) for c in columns])
    os.replace(tmp, path)


def read_text(path, errors="strict"):
    with open(path, errors=errors) as fh:
        return fh.read()


def write_text(path, text):
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)
