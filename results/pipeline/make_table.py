#!/usr/bin/python3
"""Results table of the fixed-rate pipelines on twins vs the paper's Table I.

usage: make_table.py RUN_DIR... > table.md
Each RUN_DIR is a `the_sean_bench run --out` folder (metrics.csv, timing.csv, config.yaml); the
twin preset is read from the sequence's twin.yaml named in config.yaml's header.
"""
import csv, os, re, sys

# THE-SEAN Table I, APE RMS [cm] (issue 6 text).
PAPER = {
    "esvo": {"rpg_box": 6.1, "rpg_monitor": 6.7, "rpg_bin": 4.1, "rpg_desk": 3.4, "mvsec_indoor_flying1": 15.9,
             "mvsec_indoor_flying2": 16.6, "mvsec_indoor_flying3": 10.2, "dsec_zurich_city_04a": 139.4,
             "dsec_zurich_city_04b": 42.9, "dsec_zurich_city_04c": 798.7, "dsec_zurich_city_04d": 992.7,
             "dsec_zurich_city_04e": 58.1},
    "esvo2": {"rpg_box": 4.1, "rpg_monitor": 2.8, "rpg_bin": 2.5, "rpg_desk": 2.5, "mvsec_indoor_flying1": 9.6,
              "mvsec_indoor_flying2": 14.7, "mvsec_indoor_flying3": 9.0, "dsec_zurich_city_04a": 75.8,
              "dsec_zurich_city_04b": 63.7, "dsec_zurich_city_04c": 571.1, "dsec_zurich_city_04d": 615.5,
              "dsec_zurich_city_04e": 58.6},
}
ORDER = list(PAPER["esvo"])


def twin_of(run_dir):
    head = open(os.path.join(run_dir, "config.yaml")).read(2000)
    m = re.search(r"# sequence: (\S+)", head)
    seq = m.group(1) if m else ""
    preset, solver = "?", "?"
    ty = os.path.join(seq, "twin.yaml")
    if os.path.exists(ty):
        m = re.search(r"^preset: (\S+)", open(ty).read(), re.M)
        preset = m.group(1) if m else "?"
    m = re.search(r"^  solver: (\S+)", open(os.path.join(run_dir, "config.yaml")).read(), re.M)
    solver = m.group(1) if m else "?"
    return preset, os.path.basename(seq.rstrip("/")), solver


def tracking_ms(run_dir):
    for r in csv.DictReader(open(os.path.join(run_dir, "timing.csv"))):
        if r["stage"] == "tracking":
            return float(r["p50_ms"]), float(r["mean_ms"])
    return float("nan"), float("nan")


rows = []
for d in sys.argv[1:]:
    m = next(csv.DictReader(open(os.path.join(d, "metrics.csv"))))
    preset, twin, solver = twin_of(d)
    ops = {o["module"]: o for o in csv.DictReader(open(os.path.join(d, "ops.csv")))} if os.path.exists(
        os.path.join(d, "ops.csv")) else {}
    rows.append((preset, twin, m, solver, tracking_ms(d), ops))
rows.sort(key=lambda r: (ORDER.index(r[0]) if r[0] in ORDER else 99, r[2]["method"], r[3]))
print("| twin (preset) | twin folder | method | solver | s | APE RMS cm | APE STD cm | paper APE cm | <= paper | "
      "TTR % | MTR % | reinits | tracking p50 / mean ms | tracking MOPs/call |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for preset, twin, m, solver, (p50, mean), ops in rows:
    paper = PAPER.get(m["method"], {}).get(preset)
    ape = float(m["ape_rms_cm"]) if m["ape_rms_cm"] else float("nan")
    ok = "n/a" if paper is None or ape != ape else ("yes" if ape <= paper else "**no**")
    tops = "%.2f" % (float(ops["tracking"]["ops_per_call"]) / 1e6) if "tracking" in ops else ""
    print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %.2f / %.2f | %s |" % (
        preset, twin, m["method"], solver, m["duration_s"], m["ape_rms_cm"] or "n/a", m["ape_std_cm"] or "n/a",
        paper if paper is not None else "-", ok, m["ttr_pct"], m["mtr_pct"], m["reinits"], p50, mean, tops))
