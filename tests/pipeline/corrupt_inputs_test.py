#!/usr/bin/python3
"""Corrupted recordings: every failure is a clean one-line error and leaves earlier results alone.

  corrupt_inputs_test.py BIN TWIN SCRATCH [CASES] [SEED]

Makes CASES corrupted copies of the twin TWIN (seeded: one file per case, truncated, overwritten
with random bytes, or zeroed over 1 B .. 4 KB at a random offset; twin.yaml, the simulator's own
record, included) and runs `info` and `run --method aa-the-sean --duration 0.3` on each. Every call
must end within 120 s with exit 0, 1 (data) or 2 (usage/config), a non-zero exit with exactly one
'error:' line on stderr, never a signal or exit 3 (internal error). `run` always writes into the
same --out, which first holds a good run of the intact twin: after every failed run the folder must
be byte-identical to that good run (nothing already written is corrupted by a failure).
Exit 0 = pass, 1 = fail.
"""
import hashlib
import os
import random
import shutil
import subprocess
import sys

BIN, TWIN, SCRATCH = sys.argv[1:4]
CASES = int(sys.argv[4]) if len(sys.argv) > 4 else 16
SEED = int(sys.argv[5]) if len(sys.argv) > 5 else 1


def digest(folder):
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            out[os.path.relpath(p, folder)] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out


def main():
    if not os.path.isfile(os.path.join(TWIN, "twin.yaml")):
        print("FAIL no twin at %s (fixture pipeline_twin did not run)" % TWIN)
        return 1
    shutil.rmtree(SCRATCH, ignore_errors=True)
    os.makedirs(SCRATCH)
    out = os.path.join(SCRATCH, "out")
    run_args = ["--method", "aa-the-sean", "--duration", "0.3", "--quiet", "--out", out]
    r = subprocess.run([BIN, "run", TWIN] + run_args, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        print("FAIL the intact twin does not run: %s" % r.stderr[-500:])
        return 1
    good = digest(out)
    rng = random.Random(SEED)
    files = sorted(os.path.relpath(os.path.join(d, f), TWIN) for d, _, fs in os.walk(TWIN) for f in fs
                   if f != "twin_knots.txt")
    failures, failed_runs = [], 0
    work = os.path.join(SCRATCH, "twin")
    for case in range(CASES):
        shutil.rmtree(work, ignore_errors=True)
        shutil.copytree(TWIN, work)
        rel = rng.choice(files)
        path = os.path.join(work, rel)
        size = os.path.getsize(path)
        mode = rng.choice(["truncate", "bytes", "zero"])
        off = rng.randrange(0, max(1, size))
        with open(path, "r+b") as f:
            if mode == "truncate":
                f.truncate(off)
                what = "%s truncated at %d of %d bytes" % (rel, off, size)
            else:
                n = rng.choice([1, 4, 16, 256, 4096])
                f.seek(off)
                f.write(bytes(rng.randrange(256) for _ in range(n)) if mode == "bytes" else bytes(n))
                what = "%s: %d %s bytes at %d of %d" % (rel, n, "random" if mode == "bytes" else "zero", off, size)
        for cmd in (["info", work], ["run", work] + run_args):
            try:
                r = subprocess.run([BIN] + cmd, capture_output=True, text=True, errors="replace", timeout=120)
            except subprocess.TimeoutExpired:
                failures.append("case %d (%s): %s hangs" % (case, what, cmd[0]))
                continue
            errors = [l for l in r.stderr.splitlines() if "error:" in l]
            if r.returncode not in (0, 1, 2):
                failures.append("case %d (%s): %s exit %d: %s" % (case, what, cmd[0], r.returncode, r.stderr[-300:]))
            elif r.returncode != 0 and len(errors) != 1:
                failures.append("case %d (%s): %s printed %d error lines" % (case, what, cmd[0], len(errors)))
            if cmd[0] == "run" and r.returncode != 0:
                failed_runs += 1
                if digest(out) != good:
                    failures.append("case %d (%s): the failed run changed the earlier results in --out" % (case, what))
            if cmd[0] == "run" and r.returncode == 0:
                # A corruption the run does not notice (e.g. inside unused bytes) may finish: put the
                # good results back for the next case.
                shutil.rmtree(out)
                subprocess.run([BIN, "run", TWIN] + run_args, capture_output=True, timeout=300, check=True)
                good = digest(out)
    for f in failures:
        print("FAIL " + f)
    print("corrupt_inputs: %d cases, %d failed runs, %d failures" % (CASES, failed_runs, len(failures)))
    if failed_runs == 0:
        print("FAIL no corrupted case made run fail: the test checked nothing")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
