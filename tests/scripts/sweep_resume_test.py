#!/usr/bin/python3
"""End to end: an 8-job sweep of real `the_sean_bench run` commands on a tiny twin runs with GNU
parallel, is interrupted (SIGINT to the runner) while jobs are running, then resumed: finished jobs
are skipped (their outputs untouched), interrupted ones run again, and all 8 finish.

  sweep_resume_test.py BINARY SCRATCH_DIR [--runner parallel|xargs]
Exit 0 pass, 1 fail, 77 skip (binary without simulate/run).
"""

import argparse
import glob
import os
import shutil
import signal
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import time

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_common import PY, REPO, SKIP, simulate, skip_unless_ready  # noqa: E402

failures = []


def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg, flush=True)
    if not cond:
        failures.append(msg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("scratch")
    ap.add_argument("--runner", default="parallel")
    ap.add_argument("--duration", type=float, default=1.5, help="twin length [s]")
    a = ap.parse_args()
    skip_unless_ready(a.binary)
    if a.runner == "parallel" and not shutil.which("parallel"):
        print("SKIP: GNU parallel is not installed (apt-get install parallel)")
        return SKIP
    os.makedirs(a.scratch, exist_ok=True)
    twin = simulate(a.binary, "demo", os.path.join(a.scratch, "twin_demo"), a.duration)
    out = os.path.join(a.scratch, "sweep")
    shutil.rmtree(out, ignore_errors=True)
    spec = {"name": "resume-test", "binary": os.path.abspath(a.binary), "out": out, "seeds": [0, 1],
            "sequences": [{"name": "demo", "path": twin}],
            "methods": ["esvo", "esvo2", "ts-the-sean", {"name": "aa-the-sean-sean-map", "method": "aa-the-sean",
                                                         "sean": "map"}]}
    spec_path = os.path.join(a.scratch, "resume.yaml")
    with open(spec_path, "w") as fh:
        yaml.safe_dump(spec, fh)
    cmd = [PY, os.path.join(REPO, "scripts", "sweep.py"), "run", spec_path, "--jobs", "2", "--runner", a.runner]

    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    metrics = lambda: sorted(glob.glob(os.path.join(out, "runs", "*", "metrics.csv")))
    deadline = time.time() + 600
    while not metrics() and p.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    text, _ = p.communicate(timeout=120)
    t_int = time.time() - t0
    print(text)
    check(p.returncode == 130, "interrupted sweep exits 130 (got %s)" % p.returncode)
    done1 = metrics()
    check(1 <= len(done1) < 8, "interrupted with %d of 8 jobs finished" % len(done1))
    check("run the same command again to resume" in text, "interrupt message tells how to resume")
    time.sleep(0.5)
    ps = subprocess.run(["pgrep", "-f", os.path.join(out, "runs")], capture_output=True, text=True).stdout.split()
    check(not ps, "no job process is left running after the interrupt (%s)" % " ".join(ps))
    mtimes = {m: os.stat(m).st_mtime_ns for m in done1}
    started = [d for d in glob.glob(os.path.join(out, "runs", "*")) if os.path.exists(os.path.join(d, "log.txt"))]
    interrupted = [d for d in started if not os.path.exists(os.path.join(d, "metrics.csv"))]
    print("interrupted after %.1f s: %d finished, %d interrupted mid-run" % (t_int, len(done1), len(interrupted)))

    r = subprocess.run(cmd, capture_output=True, text=True)
    print(r.stdout + r.stderr)
    check(r.returncode == 0, "resumed sweep exits 0 (got %d)" % r.returncode)
    check("8 jobs, %d finished (skipped), %d to run" % (len(done1), 8 - len(done1)) in r.stdout,
          "resume skips the %d finished jobs" % len(done1))
    check(len(metrics()) == 8, "all 8 jobs finished after resume (%d)" % len(metrics()))
    check(all(os.stat(m).st_mtime_ns == t for m, t in mtimes.items()), "finished jobs were not run again")
    for d in interrupted:
        check(os.path.exists(os.path.join(d, "metrics.csv")), "interrupted job %s ran again" % os.path.basename(d))
    left = glob.glob(os.path.join(out, "runs", "*", "*.tmp.*"))
    check(not left, "no temporary files left (%s)" % left[:3])
    rows = open(os.path.join(out, "runs.csv")).read().splitlines()
    check(len(rows) == 9 and all(",ok," in r for r in rows[1:]), "runs.csv has 8 ok rows")
    for d in glob.glob(os.path.join(out, "runs", "*")):
        job = yaml.safe_load(open(os.path.join(d, "job.yaml")))
        cfg = open(os.path.join(d, "config.yaml")).read()
        check("seed: %d" % job["seed"] in cfg, "%s: config.yaml records seed %d" % (job["id"], job["seed"]))
    r = subprocess.run(cmd, capture_output=True, text=True)
    check("8 finished (skipped), 0 to run" in r.stdout and r.returncode == 0, "a third call runs nothing")
    print("sweep_resume_test: %s in %.1f s" % ("FAIL" if failures else "ok", time.time() - t0))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
