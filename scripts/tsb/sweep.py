"""Sweep specs -> job lists -> local (GNU parallel or xargs -P) or Slurm job-array execution.

A spec (YAML) is the product sequences x methods x parameter grid x seeds:

    name: zncc                       # label (Slurm job name)
    binary: build/apps/the_sean_bench  # default: $TSB_BIN, else the repository's build
    out: results/sweeps/zncc         # jobs.tsv here, one folder per job under runs/
    sequences:                       # a twin/recording path, or a configs/sequences entry
      - {name: rpg_box, path: build/twins/rpg_box}
      - {name: rpg_bin, sequence_config: rpg_bin, data_root: /data}
      - rpg_desk: build/twins/rpg_desk          # shorthand  name: path
    methods:                         # presets, or variants {name, method, sean}
      - esvo
      - {name: aa-the-sean-sean-none, method: aa-the-sean, sean: none}
    grid:                            # cartesian product, each value passed as --set key=value
      mapping.bm_zncc_threshold: [0.1, 0.2]
    sets: {}                         # fixed --set overrides of every job
    seeds: [0, 1]                    # or a count K (seeds 0..K-1)
    threads: 1                       # --threads of every job
    t_start: 0                       # optional window (s, relative to the first event); per
    t_end: 3                         #   sequence entries may set their own
    args: []                         # further arguments of `the_sean_bench run`

Relative paths are taken relative to the current directory and stored absolute. Each job is one
`the_sean_bench run` command with its own output folder <out>/runs/<job id>/, where expansion writes
job.yaml (the job's parameters, for merging). A job is finished when its metrics.csv exists (run
writes it last, atomically), so re-running skips finished jobs and an interrupted job simply runs
again. jobs.tsv (index, id, folder, command; line k = job k) is what scripts/tsb/run_job.sh, GNU
parallel, xargs and the Slurm array (SLURM_ARRAY_TASK_ID = line) execute.
"""

import hashlib
import itertools
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time

import yaml

from . import catalog
from .csvio import read_text, write_text

RUN_JOB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "run_job.sh")


class SpecError(ValueError):
    pass


def _abs(p):
    return os.path.abspath(os.path.expanduser(str(p)))


def load_spec(path):
    with open(path) as fh:
        spec = yaml.safe_load(fh)
    if not isinstance(spec, dict):
        raise SpecError("%s: a sweep spec is a YAML mapping" % path)
    return spec


def _sequences(spec):
    out = []
    for i, s in enumerate(spec.get("sequences") or []):
        if isinstance(s, dict) and len(s) == 1 and "name" not in s:
            (name, path), = s.items()
            s = {"name": name, "path": path}
        if isinstance(s, str):
            raise SpecError("sequences[%d]: give {name, path} or {name, sequence_config, data_root}, got '%s'"
                            % (i, s))
        unknown = set(s) - {"name", "path", "sequence_config", "data_root", "t_start", "t_end", "gt", "dataset",
                            "paper_name"}
        if unknown:
            raise SpecError("sequences[%d]: unknown key(s) %s" % (i, ", ".join(sorted(unknown))))
        if "name" not in s:
            raise SpecError("sequences[%d]: missing 'name'" % i)
        if ("path" in s) == ("sequence_config" in s):
            raise SpecError("sequences[%d] (%s): give exactly one of path, sequence_config" % (i, s["name"]))
        if "sequence_config" in s and "data_root" not in s:
            raise SpecError("sequences[%d] (%s): sequence_config needs data_root" % (i, s["name"]))
        out.append(dict(s))
    if not out:
        raise SpecError("spec has no sequences")
    return out


def _methods(spec):
    out = []
    for i, m in enumerate(spec.get("methods") or []):
        if isinstance(m, str):
            m = {"name": m, "method": m}
        unknown = set(m) - {"name", "method", "sean", "sets", "args"}
        if unknown:
            raise SpecError("methods[%d]: unknown key(s) %s" % (i, ", ".join(sorted(unknown))))
        if "method" not in m:
            raise SpecError("methods[%d]: missing 'method'" % i)
        m.setdefault("name", m["method"])
        if m.get("sean") not in (None, "both", "map", "track", "none"):
            raise SpecError("methods[%d] (%s): sean must be both|map|track|none" % (i, m["name"]))
        out.append(m)
    if not out:
        raise SpecError("spec has no methods")
    return out


def _seeds(spec):
    s = spec.get("seeds", [0])
    if isinstance(s, int):
        if s < 1:
            raise SpecError("seeds: a count must be >= 1, got %d" % s)
        return list(range(s))
    if not isinstance(s, list) or not all(isinstance(x, int) for x in s):
        raise SpecError("seeds: a count or a list of integers")
    return s


def _grid(spec):
    g = spec.get("grid") or {}
    if not isinstance(g, dict):
        raise SpecError("grid: a mapping key.path -> list of values")
    keys = list(g)
    values = [v if isinstance(v, list) else [v] for v in (g[k] for k in keys)]
    return [dict(zip(keys, combo)) for combo in itertools.product(*values)] if keys else [{}]


def _fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _slug(params):
    if not params:
        return ""
    s = "+".join("%s=%s" % (k, _fmt_value(v)) for k, v in params.items())
    s = re.sub(r"[^A-Za-z0-9._=+-]", "_", s)
    if len(s) > 80:
        s = "p" + hashlib.sha1(s.encode()).hexdigest()[:10]
    return s


def expand(spec, out=None, binary=None):
    """List of job dicts (id, out_dir, command, parameters) in a stable order."""
    out = _abs(out or spec.get("out") or "results/sweep")
    binary = _abs(binary or os.environ.get("TSB_BIN") or spec.get("binary") or catalog.DEFAULT_BINARY)
    threads = int(spec.get("threads", 1))
    fixed_sets = spec.get("sets") or {}
    extra = [str(a) for a in (spec.get("args") or [])]
    cat = catalog.load_sequences()
    jobs = []
    seen = set()
    for seq, meth, params, seed in itertools.product(_sequences(spec), _methods(spec), _grid(spec), _seeds(spec)):
        slug = _slug(params)
        jid = "__".join(x for x in (seq["name"], meth["name"], slug, "s%d" % seed) if x)
        if jid in seen:
            raise SpecError("duplicate job id %s (two sequences or methods with the same name?)" % jid)
        seen.add(jid)
        jdir = os.path.join(out, "runs", jid)
        cmd = [binary, "run"]
        info = cat.get(seq["name"], {})
        job = {"id": jid, "sequence": seq["name"], "variant": meth["name"], "method": meth["method"],
               "sean": meth.get("sean"), "seed": seed, "params": dict(params), "threads": threads,
               "dataset": seq.get("dataset", info.get("dataset")),
               "paper_name": seq.get("paper_name", info.get("paper_name")), "out_dir": jdir}
        if "path" in seq:
            job["sequence_path"] = _abs(seq["path"])
            cmd.append(job["sequence_path"])
            gt = seq.get("gt") or os.path.join(job["sequence_path"], "groundtruth.txt")
        else:
            job["sequence_config"] = seq["sequence_config"]
            job["data_root"] = _abs(seq["data_root"])
            cmd += ["--sequence-config", seq["sequence_config"], "--data-root", job["data_root"]]
            gt = seq.get("gt") or (os.path.join(job["data_root"], info["gt"]) if info.get("gt") else
                                   os.path.join(job["data_root"], info.get("path", ""), "groundtruth.txt"))
        job["gt"] = _abs(gt)
        cmd += ["--method", meth["method"], "--out", jdir, "--seed", str(seed), "--threads", str(threads), "--quiet"]
        if meth.get("sean"):
            cmd += ["--sean", meth["sean"]]
        for k, v in list(fixed_sets.items()) + list((meth.get("sets") or {}).items()) + list(params.items()):
            cmd += ["--set", "%s=%s" % (k, _fmt_value(v))]
        for key, flag in (("t_start", "--t-start"), ("t_end", "--t-end")):
            v = seq.get(key, spec.get(key))
            if v is not None:
                job[key] = float(v)
                cmd += [flag, _fmt_value(v)]
        cmd += extra + [str(a) for a in (meth.get("args") or [])]
        job["command"] = cmd
        jobs.append(job)
    return jobs, out


def write_jobs(jobs, out, spec=None):
    """Writes <out>/jobs.tsv, <out>/commands.sh and every job folder's job.yaml. Returns jobs.tsv."""
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    lines, cmds = [], ["#!/usr/bin/env bash", "# One `the_sean_bench run` per job (generated by scripts/sweep.py)."]
    for i, j in enumerate(jobs, 1):
        j["index"] = i
        line = shlex.join(j["command"])
        if "\t" in line or "\n" in line:
            raise SpecError("job %s: tab or newline in its command" % j["id"])
        lines.append("%d\t%s\t%s\t%s" % (i, j["id"], j["out_dir"], line))
        cmds.append(line)
        os.makedirs(j["out_dir"], exist_ok=True)
        text = yaml.safe_dump({k: v for k, v in j.items() if k != "out_dir"}, sort_keys=False, width=1 << 20)
        path = os.path.join(j["out_dir"], "job.yaml")
        if not os.path.exists(path) or read_text(path) != text:
            write_text(path, text)
    tsv = os.path.join(out, "jobs.tsv")
    write_text(tsv, "\n".join(lines) + "\n")
    write_text(os.path.join(out, "commands.sh"), "\n".join(cmds) + "\n")
    if spec is not None:
        write_text(os.path.join(out, "sweep.yaml"), yaml.safe_dump(spec, sort_keys=False))
    return tsv


def is_finished(job):
    return os.path.isfile(os.path.join(job["out_dir"], "metrics.csv"))


def read_jobs_tsv(tsv):
    jobs = []
    with open(tsv) as fh:
        for line in fh:
            if line.strip():
                i, jid, jdir, cmd = line.rstrip("\n").split("\t", 3)
                jobs.append({"index": int(i), "id": jid, "out_dir": jdir, "command": shlex.split(cmd)})
    return jobs


def pick_runner(name):
    if name == "auto":
        return "parallel" if shutil.which("parallel") else "xargs"
    if name == "parallel" and not shutil.which("parallel"):
        raise SpecError("--runner parallel: GNU parallel is not installed (apt-get install parallel)")
    if name not in ("parallel", "xargs", "serial"):
        raise SpecError("--runner must be auto|parallel|xargs|serial")
    return name


def run_local(tsv, jobs, n_jobs, runner="auto", log=print):
    """Runs the unfinished jobs of jobs.tsv, n_jobs at a time. Returns (exit code, summary dict).

    The runner (GNU parallel, xargs -P or a serial loop over run_job.sh) runs in its own process
    group; SIGINT/SIGTERM of this process stops it and every running job (their outputs stay
    unfinished, i.e. without metrics.csv), and the next call resumes."""
    runner = pick_runner(runner)
    pending = [j for j in jobs if not is_finished(j)]
    done_before = len(jobs) - len(pending)
    log("sweep: %d jobs, %d finished (skipped), %d to run with %s, %d at a time"
        % (len(jobs), done_before, len(pending), runner, n_jobs))
    summary = {"jobs": len(jobs), "skipped": done_before, "ran": len(pending)}
    if not pending:
        return 0, summary
    out = os.path.dirname(tsv)
    idx_file = os.path.join(out, "pending.txt")
    write_text(idx_file, "".join("%d\n" % j["index"] for j in pending))
    if runner == "parallel":
        cmd = ["parallel", "--will-cite", "--jobs", str(n_jobs), "--line-buffer", "--joblog",
               os.path.join(out, "joblog.txt"), "bash", RUN_JOB, tsv, "{}", "::::", idx_file]
    elif runner == "xargs":
        cmd = ["bash", "-c", 'xargs -P "$1" -n 1 bash "$2" "$3" < "$4"', "xargs", str(n_jobs), RUN_JOB, tsv,
               idx_file]
    else:
        cmd = ["bash", "-c", 'rc=0; while read -r i; do bash "$1" "$2" "$i" || rc=1; done < "$3"; exit $rc',
               "serial", RUN_JOB, tsv, idx_file]
    t0 = time.time()
    proc = subprocess.Popen(cmd, start_new_session=True)
    interrupted = []

    def stop(signum, frame):
        interrupted.append(signum)
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass

    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        while True:
            try:
                proc.wait()
                break
            except InterruptedError:
                continue
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    finished = [j for j in pending if is_finished(j)]
    failed = [j for j in pending if not is_finished(j)]
    summary.update(finished=len(finished), unfinished=len(failed), wall_s=time.time() - t0)
    if interrupted:
        log("sweep: interrupted (signal %d): %d of %d jobs finished this time, %d unfinished; run the same "
            "command again to resume" % (interrupted[0], len(finished), len(pending), len(failed)))
        return 130, summary
    if failed:
        log("sweep: %d job(s) failed (no metrics.csv):" % len(failed))
        for j in failed:
            log("  %s: %s" % (j["id"], _log_tail(j["out_dir"])))
        return 1, summary
    log("sweep: all %d jobs finished (%d ran in %.1f s)" % (len(jobs), len(pending), summary["wall_s"]))
    return 0, summary


def _log_tail(jdir):
    p = os.path.join(jdir, "log.txt")
    if not os.path.exists(p):
        return "no log.txt (never started)"
    lines = [ln.strip() for ln in read_text(p, errors="replace").splitlines() if ln.strip()]
    return lines[-1] if lines else "empty log.txt"


def _ranges(indices):
    out, start, prev = [], None, None
    for i in sorted(indices):
        if start is None:
            start = prev = i
        elif i == prev + 1:
            prev = i
        else:
            out.append((start, prev))
            start = prev = i
    if start is not None:
        out.append((start, prev))
    return ",".join("%d" % a if a == b else "%d-%d" % (a, b) for a, b in out)


def slurm_script(tsv, jobs, name="tsb-sweep", partition=None, time_limit=None, cpus_per_task=1, mem=None,
                 max_parallel=None, only_pending=True, extra_sbatch=()):
    """Text of an sbatch job-array script running line $SLURM_ARRAY_TASK_ID of jobs.tsv."""
    sel = [j for j in jobs if not (only_pending and is_finished(j))]
    if not sel:
        return None
    out = os.path.dirname(os.path.abspath(tsv))
    array = _ranges([j["index"] for j in sel])
    if max_parallel:
        array += "%%%d" % int(max_parallel)
    lines = ["#!/bin/bash",
             "# Slurm job array generated by scripts/sweep.py from %s (%d of %d jobs)." % (tsv, len(sel), len(jobs)),
             "# Task k runs line k of jobs.tsv through run_job.sh (skips a job whose metrics.csv exists).",
             "#SBATCH --job-name=%s" % re.sub(r"[^A-Za-z0-9_.-]", "_", name),
             "#SBATCH --array=%s" % array,
             "#SBATCH --cpus-per-task=%d" % int(cpus_per_task),
             "#SBATCH --ntasks=1",
             "#SBATCH --output=%s/slurm/%%A_%%a.log" % out]
    if partition:
        lines.append("#SBATCH --partition=%s" % partition)
    if time_limit:
        lines.append("#SBATCH --time=%s" % time_limit)
    if mem:
        lines.append("#SBATCH --mem=%s" % mem)
    lines += ["#SBATCH %s" % e for e in extra_sbatch]
    lines += ["set -uo pipefail",
              "export TSB_NICE=${TSB_NICE:-0}",
              "exec bash %s %s \"$SLURM_ARRAY_TASK_ID\"" % (shlex.quote(RUN_JOB), shlex.quote(os.path.abspath(tsv))),
              ""]
    os.makedirs(os.path.join(out, "slurm"), exist_ok=True)
    return "\n".join(lines)


def status(jobs):
    fin = [j for j in jobs if is_finished(j)]
    started = [j for j in jobs if not is_finished(j) and os.path.exists(os.path.join(j["out_dir"], "log.txt"))]
    return {"jobs": len(jobs), "finished": len(fin), "started_unfinished": len(started),
            "not_started": len(jobs) - len(fin) - len(started)}


def main_log(msg):
    print(msg, flush=True)
    sys.stdout.flush()
