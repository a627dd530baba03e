#!/usr/bin/python3
"""Sweeps of `the_sean_bench run`: expand a spec, run it locally or as a Slurm array, merge, tabulate.

  sweep.py expand SPEC [--out DIR]          write DIR/jobs.tsv, DIR/commands.sh, DIR/runs/<id>/job.yaml
  sweep.py run SPEC [--jobs N] [--runner auto|parallel|xargs|serial] [--out DIR]
                                            run the unfinished jobs (resumable; Ctrl-C safe), then merge
  sweep.py slurm SPEC [--out DIR] [--script FILE] [--partition P] [--time T] [--cpus-per-task C]
                 [--mem M] [--max-parallel K] [--all] [--submit] [--wait]
                                            write an sbatch job-array script for the same job list
  sweep.py status SPEC|DIR                  finished / started / not started
  sweep.py merge DIR                        DIR/runs/* -> DIR/runs.csv
  sweep.py tables DIR [--tables-dir D]      DIR/runs.csv -> Tables I-IV + per-twin tests (Markdown + LaTeX) in DIR/tables
  sweep.py plots DIR                        per-sequence plots of a table set into DIR/plots
  sweep.py summary DIR                      print a small Table II (APE, TTR, MTR, % change) of DIR/runs.csv

The spec format is documented in scripts/tsb/sweep.py. See results/README.md.
"""

import argparse
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from tsb import merge, sweep, tables  # noqa: E402


def _jobs_from(arg, out=None, binary=None, write=True):
    """(jobs, out dir, tsv) from a spec file, or from a sweep folder holding jobs.tsv."""
    if os.path.isdir(arg) and os.path.exists(os.path.join(arg, "jobs.tsv")):
        tsv = os.path.join(os.path.abspath(arg), "jobs.tsv")
        return sweep.read_jobs_tsv(tsv), os.path.dirname(tsv), tsv
    spec = sweep.load_spec(arg)
    jobs, out_dir = sweep.expand(spec, out=out, binary=binary)
    tsv = sweep.write_jobs(jobs, out_dir, spec) if write else os.path.join(out_dir, "jobs.tsv")
    return jobs, out_dir, tsv


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("expand", "run", "slurm", "status"):
        p = sub.add_parser(name)
        p.add_argument("spec", help="sweep spec (YAML), or a sweep folder with jobs.tsv")
        p.add_argument("--out", help="sweep folder (default: the spec's out)")
        p.add_argument("--binary", help="the_sean_bench (default: $TSB_BIN, the spec's binary, build/apps/...)")
        if name == "run":
            p.add_argument("--jobs", "-j", type=int, default=os.cpu_count() or 1)
            p.add_argument("--runner", default="auto", help="auto (GNU parallel if installed, else xargs -P), "
                                                            "parallel, xargs or serial")
            p.add_argument("--no-merge", action="store_true", help="do not write runs.csv afterwards")
        if name == "slurm":
            p.add_argument("--script", help="sbatch file (default: OUT/sweep.sbatch)")
            p.add_argument("--partition")
            p.add_argument("--time", dest="time_limit", help="time limit per task, e.g. 01:00:00")
            p.add_argument("--cpus-per-task", type=int, default=1)
            p.add_argument("--mem", help="memory per task, e.g. 4G")
            p.add_argument("--max-parallel", type=int, help="array throttle (%%K)")
            p.add_argument("--sbatch-arg", action="append", default=[], help="extra #SBATCH line (repeatable)")
            p.add_argument("--all", action="store_true", help="include finished jobs in the array")
            p.add_argument("--submit", action="store_true", help="run sbatch on the script")
            p.add_argument("--wait", action="store_true", help="with --submit: sbatch --wait")
    p = sub.add_parser("merge")
    p.add_argument("dir")
    p = sub.add_parser("tables")
    p.add_argument("dir")
    p.add_argument("--tables-dir")
    p = sub.add_parser("summary")
    p.add_argument("dir")
    p = sub.add_parser("plots")
    p.add_argument("dir")
    p.add_argument("--window", type=float, default=1.0, help="sliding window of TTR/MTR [s]")
    a = ap.parse_args(argv)

    try:
        if a.cmd == "expand":
            jobs, out, tsv = _jobs_from(a.spec, a.out, a.binary)
            print("%d jobs -> %s (commands in %s)" % (len(jobs), tsv, os.path.join(out, "commands.sh")))
            return 0
        if a.cmd == "status":
            jobs, out, tsv = _jobs_from(a.spec, a.out, a.binary, write=False)
            st = sweep.status(jobs)
            print("%(jobs)d jobs: %(finished)d finished, %(started_unfinished)d started but unfinished, "
                  "%(not_started)d not started" % st)
            return 0 if st["finished"] == st["jobs"] else 1
        if a.cmd == "run":
            jobs, out, tsv = _jobs_from(a.spec, a.out, a.binary)
            rc, _ = sweep.run_local(tsv, jobs, max(1, a.jobs), a.runner, log=sweep.main_log)
            if not a.no_merge and rc != 130:
                rows = merge.merge(out)
                print("merged %d runs (%d ok) -> %s" % (len(rows), sum(r["status"] == "ok" for r in rows),
                                                       os.path.join(out, "runs.csv")))
            return rc
        if a.cmd == "slurm":
            jobs, out, tsv = _jobs_from(a.spec, a.out, a.binary)
            name = "tsb-" + os.path.basename(out.rstrip("/"))
            text = sweep.slurm_script(tsv, jobs, name, a.partition, a.time_limit, a.cpus_per_task, a.mem,
                                      a.max_parallel, only_pending=not a.all, extra_sbatch=a.sbatch_arg)
            if text is None:
                print("all %d jobs are finished: nothing to submit" % len(jobs))
                return 0
            script = a.script or os.path.join(out, "sweep.sbatch")
            with open(script, "w") as fh:
                fh.write(text)
            print("wrote %s (%d jobs); submit with: sbatch %s" % (script, len(jobs), script))
            if a.submit:
                cmd = ["sbatch"] + (["--wait"] if a.wait else []) + [script]
                return subprocess.call(cmd)
            return 0
        if a.cmd == "merge":
            rows = merge.merge(a.dir)
            print("merged %d runs (%d ok) -> %s" % (len(rows), sum(r["status"] == "ok" for r in rows),
                                                   os.path.join(a.dir, "runs.csv")))
            return 0
        if a.cmd == "tables":
            files = tables.build_all(os.path.join(a.dir, "runs.csv"), a.tables_dir or os.path.join(a.dir, "tables"))
            print("wrote %d table files to %s" % (len(files), os.path.dirname(files[0])))
            return 0
        if a.cmd == "summary":
            sys.stdout.write(tables.summary_text(os.path.join(a.dir, "runs.csv")))
            return 0
        if a.cmd == "plots":
            from tsb import plots
            files = plots.plot_set(a.dir, window_s=a.window)
            print("wrote %d plot files to %s" % (len(files), os.path.join(a.dir, "plots")))
            return 0
    except (sweep.SpecError, ValueError, OSError) as e:
        print("sweep.py %s: error: %s" % (a.cmd, e), file=sys.stderr)
        return 2
    return 2


if __name__ == "__main__":
    sys.exit(main())
