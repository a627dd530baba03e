"""Helpers of the end-to-end script tests (real the_sean_bench binary)."""

import os
import subprocess
import sys

SKIP = 77  # ctest SKIP_RETURN_CODE
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
PY = "/usr/bin/python3"


def binary_missing_feature(binary):
    """None if `simulate` and `run` are implemented in this binary, else why not (the test is then
    skipped: the subcommands land with other issues; once they are in, failures are failures)."""
    if not os.access(binary, os.X_OK):
        return "no executable %s" % binary
    r = subprocess.run([binary, "simulate", "--list"], capture_output=True, text=True)
    if "not implemented" in (r.stdout + r.stderr):
        return "this the_sean_bench has no 'simulate' yet (%s)" % (r.stdout + r.stderr).strip()
    r = subprocess.run([binary, "run", "--help"], capture_output=True, text=True)
    if "--method" not in r.stdout or "not implemented" in (r.stdout + r.stderr):
        return "this the_sean_bench has no 'run' yet"
    return None


def skip_unless_ready(binary):
    why = binary_missing_feature(binary)
    if why:
        print("SKIP: %s" % why)
        sys.exit(SKIP)


def simulate(binary, preset, out, duration, extra=()):
    if os.path.isfile(os.path.join(out, "twin.yaml")):  # written last by simulate
        return out
    tmp = out + ".tmp"
    subprocess.run(["rm", "-rf", tmp], check=True)
    r = subprocess.run(["nice", "-n", "10", binary, "simulate", "--preset", preset, "--out", tmp, "--duration",
                        str(duration)] + list(extra), capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("FAIL simulate %s: exit %d: %s" % (preset, r.returncode, (r.stdout + r.stderr)[-800:]))
    os.replace(tmp, out)
    return out
