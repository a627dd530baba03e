#!/usr/bin/env bash
# run_job.sh JOBS_TSV K: runs job K (line K of jobs.tsv: index, id, folder, command) of a sweep,
# unless it is finished (its metrics.csv exists; `the_sean_bench run` writes it last, atomically).
# Output of the command goes to <folder>/log.txt; <folder>/status gets exit code, wall time, host.
# Used by GNU parallel, xargs -P and Slurm arrays (K = $SLURM_ARRAY_TASK_ID) alike.
# Env: TSB_NICE (niceness of the command, default 10).
set -uo pipefail
tsv=${1:?usage: run_job.sh JOBS_TSV K}
k=${2:?usage: run_job.sh JOBS_TSV K}
line=$(sed -n "${k}p" "$tsv")
if [[ -z $line ]]; then echo "run_job: $tsv has no job $k" >&2; exit 2; fi
IFS=$'\t' read -r idx id dir cmd <<<"$line"
if [[ $idx != "$k" ]]; then echo "run_job: $tsv line $k holds job $idx" >&2; exit 2; fi
if [[ -f $dir/metrics.csv ]]; then
  # A finished job may still hold the status temporary of an attempt interrupted after its run.
  rm -f "$dir"/status.tmp.*
  echo "skip  $id (finished)"; exit 0
fi
mkdir -p "$dir"
# Leftovers of an interrupted attempt (temporary files of atomic writes, old status).
rm -f "$dir"/*.tmp.* "$dir/status"
t0=$(date +%s.%N)
nice -n "${TSB_NICE:-10}" bash -c "$cmd" >"$dir/log.txt" 2>&1
rc=$?
t1=$(date +%s.%N)
if [[ $rc -eq 0 && ! -f $dir/metrics.csv ]]; then
  echo "run_job: exit 0 but no metrics.csv in $dir" >>"$dir/log.txt"; rc=3
fi
# An interrupt between writing the status temporary and renaming it must not leave it behind.
trap 'rm -f "$dir/status.tmp.$$"; exit 130' INT TERM
wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
printf 'exit_code: %d\nwall_s: %s\nhost: %s\nfinished: %s\n' "$rc" "$wall" "$(hostname)" "$(date -Is)" \
  >"$dir/status.tmp.$$" && mv -f "$dir/status.tmp.$$" "$dir/status"
if [[ $rc -eq 0 ]]; then
  echo "done  $id (${wall} s)"
else
  echo "FAIL  $id (exit $rc, ${wall} s): $(grep -v '^\s*$' "$dir/log.txt" | tail -n 1)"
fi
exit $rc
