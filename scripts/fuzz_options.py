#!/usr/bin/python3
"""Runs every numeric option key at extreme values and reports what is not a clean result.

For `run`: every numeric leaf of the resolved configuration of each --method (from
`run --print-config`) is set with `--set key=value` to each of: the largest and smallest int, 0, 1
(integer keys) or 1e300, -1e300, 0, 1e-300, 1e12 (number keys), and a short run on TWIN is made.
For `simulate` (--simulate): every numeric leaf of the demo preset's options gets the same values
through `--config`; the `scene.*` keys also on an MVSEC room and a DSEC street preset (0.02 s), since
each scene kind reads its own keys and rejects the others ("is not used by scene kind"). A case is
clean when the command exits 0 (ran) or 2 (a config error naming the key); anything else (a crash,
exit 1 or 3, or no exit within --timeout seconds) is listed, and so is a scene key that no preset's
kind read. Exit status 1 when any case is not clean.

Usage:
  /usr/bin/python3 scripts/fuzz_options.py TWIN [--methods ts-the-sean aa-the-sean] [--jobs 2]
  /usr/bin/python3 scripts/fuzz_options.py --simulate [--jobs 2]
  ... [--keys REGEX] [--sample K --seed S]   only matching keys; a seeded sample of K cases
                                             (ctest: pipeline/fuzz_options)
"""

import argparse
import concurrent.futures
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile

import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
INT_VALUES = ["2147483647", "-2147483648", "0", "1"]
NUMBER_VALUES = ["1e300", "-1e300", "0", "1e-300", "1e12"]
SIM_SKIP = {"preset", "data_dir", "start_s", "duration_s", "threads"}
# One preset per scene kind (RPG tabletop, MVSEC room, DSEC street) for the scene.* keys.
SCENE_PRESETS = ["demo", "mvsec_indoor_flying1", "dsec_zurich_city_04b"]
UNUSED = "is not used by scene kind"


def numeric_leaves(node, prefix=""):
    for key, value in node.items():
        path = f"{prefix}.{key}" if prefix else key
        if isinstance(value, dict):
            yield from numeric_leaves(value, path)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            yield path, value


def values_for(value):
    return INT_VALUES if isinstance(value, int) else NUMBER_VALUES


def nested(key, value):
    """'a.b.c', '3' -> 'a:\\n  b:\\n    c: 3\\n'"""
    parts = key.split(".")
    text = ""
    for depth, part in enumerate(parts[:-1]):
        text += "  " * depth + part + ":\n"
    return text + "  " * (len(parts) - 1) + parts[-1] + ": " + value + "\n"


def run_case(argv, timeout):
    """Exit code (None on timeout) and the last stderr line."""
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # a hang is the finding; SIGTERM would wait for a tick
        proc.communicate()
        return None, "no exit within %g s" % timeout
    lines = [l for l in err.splitlines() if "%" not in l and l.strip()]
    return proc.returncode, (lines[-1] if lines else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("twin", nargs="?", help="sequence for the `run` cases (e.g. a demo twin)")
    ap.add_argument("--simulate", action="store_true", help="fuzz the simulator's options instead")
    ap.add_argument("--binary", default=os.environ.get("TSB_BIN", os.path.join(REPO, "build", "apps", "the_sean_bench")))
    ap.add_argument("--methods", nargs="+", default=["ts-the-sean", "aa-the-sean"])
    ap.add_argument("--duration", type=float, default=0.3, help="seconds of the sequence (run) or simulated")
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--keys", default="", help="only keys matching this regular expression")
    ap.add_argument("--sample", type=int, default=0, help="run a seeded sample of this many cases (0: all)")
    ap.add_argument("--seed", type=int, default=0, help="seed of --sample")
    args = ap.parse_args()
    if not args.simulate and not args.twin:
        ap.error("give TWIN, or --simulate")

    scratch = tempfile.mkdtemp(prefix="tsb_fuzz_options_")
    cases = []  # (label, argv)
    if args.simulate:
        out = subprocess.run([args.binary, "simulate", "--preset", "demo", "--duration", "0.01", "--threads", "1",
                              "--out", os.path.join(scratch, "ref")], capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit("simulate --preset demo failed: " + out.stderr.strip())
        with open(os.path.join(scratch, "ref", "twin.yaml")) as fh:
            options = yaml.safe_load(fh)["options"]
        for key, value in numeric_leaves(options):
            if key in SIM_SKIP:
                continue
            for preset in SCENE_PRESETS if key.startswith("scene.") else SCENE_PRESETS[:1]:
                duration = str(args.duration) if preset == "demo" else "0.02"
                for v in values_for(value):
                    n = len(cases)
                    cfg = os.path.join(scratch, "c%d.yaml" % n)
                    with open(cfg, "w") as fh:
                        fh.write("preset: %s\n" % preset + nested(key, v))
                    cases.append(("simulate %s=%s%s" % (key, v, "" if preset == "demo" else " (" + preset + ")"),
                                  [args.binary, "simulate", "--preset", preset, "--duration", duration,
                                   "--threads", "1", "--config", cfg, "--out", os.path.join(scratch, "o%d" % n)]))
    else:
        for method in args.methods:
            out = subprocess.run([args.binary, "run", args.twin, "--method", method, "--print-config"],
                                 capture_output=True, text=True)
            if out.returncode != 0:
                sys.exit("run --print-config failed: " + out.stderr.strip())
            for key, value in numeric_leaves(yaml.safe_load(out.stdout)):
                for v in values_for(value):
                    n = len(cases)
                    cases.append(("%s %s=%s" % (method, key, v),
                                  [args.binary, "run", args.twin, "--method", method, "--duration", str(args.duration),
                                   "--quiet", "--set", "%s=%s" % (key, v), "--out", os.path.join(scratch, "o%d" % n)]))

    if args.keys:
        cases = [c for c in cases if re.search(args.keys, c[0].split()[1].split("=")[0])]
    if 0 < args.sample < len(cases):
        cases = random.Random(args.seed).sample(cases, args.sample)
    bad = []
    read = {}  # scene key -> whether some preset's kind read it
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = {pool.submit(run_case, argv, args.timeout): label for label, argv in cases}
            for k, f in enumerate(concurrent.futures.as_completed(futures), 1):
                rc, line = f.result()
                if rc not in (0, 2):
                    bad.append((futures[f], rc, line))
                key = futures[f].split()[1].split("=")[0]
                if key.startswith("scene."):
                    read[key] = read.get(key, False) or not (rc == 2 and UNUSED in line)
                if k % 50 == 0 or k == len(cases):
                    print("%d / %d cases, %d not clean" % (k, len(cases), len(bad)), file=sys.stderr)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    for label, rc, line in sorted(bad):
        print("%s: %s  %s" % (label, "timeout" if rc is None else "exit %d" % rc, line))
    unread = sorted(k for k, r in read.items() if not r)
    for key in unread:
        print("%s: read by no scene kind of %s" % (key, ", ".join(SCENE_PRESETS)))
    print("%d cases, %d clean (exit 0 or 2), %d not%s" % (len(cases), len(cases) - len(bad), len(bad),
                                                        ", %d scene keys read by no kind" % len(unread) if read else ""))
    return 1 if bad or unread else 0


if __name__ == "__main__":
    sys.exit(main())
