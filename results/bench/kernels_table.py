#!/usr/bin/python3
"""kernels.md from the Google Benchmark JSON files of one machine folder: median of the repetitions'
wall time per iteration (real_time) and its coefficient of variation, one row per benchmark, in
file and benchmark order.

Usage: /usr/bin/python3 -B results/bench/kernels_table.py results/bench/AMD_EPYC_2cores/kernels COMMIT "WHEN" > results/bench/kernels.md"""
import glob
import json
import os
import sys

folder, commit, when = sys.argv[1:4]
files = sorted(glob.glob(os.path.join(folder, "bench_*.json")))
ctx = json.load(open(files[0]))["context"]
reps = "3"
print("# Google Benchmark kernels (tests/benchmarks), current code\n")
print("Machine: %s logical CPUs at %s MHz (the project VM), idle apart from this run; commit %s; %s." %
      (ctx["num_cpus"], ctx["mhz_per_cpu"], commit, when))
print("Command, per binary: `build/tests/benchmarks/bench_<name> --benchmark_repetitions=%s "
      "--benchmark_report_aggregates_only=true --benchmark_out_format=json "
      "--benchmark_out=%s/bench_<name>.json`; this table: `/usr/bin/python3 -B results/bench/kernels_table.py %s %s \"%s\"`." %
      (reps, folder, folder, commit, when))
print("Median over %s repetitions of the wall time per iteration (`real_time`), and its coefficient of variation "
      "over the repetitions. `BM_Read`/`BM_Write` format: 0 = DSEC Blosc-zstd, 1 = DSEC uncompressed, 2 = MVSEC "
      "float64 rows, 3 = RPG text (2 M events per camera, both cameras). Raw JSON (incl. counters: events/s, OPs) "
      "in `%s`.\n" % (reps, folder))
print("| binary | benchmark | median | unit | cv |")
print("|---|---|---|---|---|")
for f in files:
    name = os.path.basename(f)[:-5]
    med, cv, order = {}, {}, []
    for b in json.load(open(f))["benchmarks"]:
        r = b.get("run_name", b["name"])
        if r not in order:
            order.append(r)
        if b.get("aggregate_name") == "median":
            med[r] = (b["real_time"], b["time_unit"])
        elif b.get("aggregate_name") == "cv":
            cv[r] = b["real_time"]
    for r in order:
        if r in med:
            print("| %s | `%s` | %.4g | %s | %.1f %% |" % (name, r, med[r][0], med[r][1], 100 * cv.get(r, 0.0)))
