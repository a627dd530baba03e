#!/usr/bin/env bash
# Regenerates THE-SEAN's Tables I-IV (and Fig. 5-style plots) on real datasets or on digital twins.
#
#   scripts/reproduce_tables.sh --twins DIR     [options]   twins in DIR (missing ones are simulated)
#   scripts/reproduce_tables.sh --data-root DIR [options]   datasets laid out as configs/sequences/ says
#
# Options:
#   --jobs N            parallel runs (default: nproc); each run uses one thread
#   --seeds K           seeds 0..K-1 per sequence and method (default 1); tables show mean±std
#   --sequences LIST    comma list of names (rpg_box), paper names (box), datasets (rpg,mvsec,dsec) or all
#   --quick             short windows: twins of --quick-duration s (simulated into DIR/quick-<S>s/), or the
#                       first --quick-duration s of each recording with --data-root
#   --quick-duration S  (default 2)
#   --out DIR           results folder (default results/twins, results/twins-quick, results/datasets, ...)
#   --binary FILE       the_sean_bench (default $TSB_BIN or build/apps/the_sean_bench)
#   --runner R          auto|parallel|xargs|serial (default auto: GNU parallel if installed)
#   --slurm             write OUT/sweep.sbatch (job array; --jobs N throttles it to N tasks at a time)
#                       instead of running locally; after the array finished, run again with --tables-only
#   --tables-only       only merge runs.csv, write the tables and the plots
#   --no-plots          skip the plots
#
# Every run is one `the_sean_bench run` (OUT/commands.sh); finished runs (metrics.csv present) are
# skipped, so an interrupted call resumes where it stopped. Writes OUT/runs/<job>/, OUT/runs.csv,
# OUT/tables/*.md|tex, OUT/plots/<sequence>/*.png|svg, OUT/machine.txt, OUT/command.txt.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PY="/usr/bin/python3 -B"
JOBS_SET=0 TWINS="" DATA="" JOBS=$(nproc) SEEDS=1 SEQS=all QUICK=0 QDUR=2 OUT="" RUNNER=auto SLURM=0 TABLES_ONLY=0 PLOTS=1
BIN=${TSB_BIN:-$ROOT/build/apps/the_sean_bench}
ARGS_ORIG=("$@")
die() { echo "reproduce_tables: $*" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case $1 in
    --twins) TWINS=${2:?}; shift 2 ;;
    --data-root) DATA=${2:?}; shift 2 ;;
    --jobs|-j) JOBS=${2:?}; JOBS_SET=1; shift 2 ;;
    --seeds) SEEDS=${2:?}; shift 2 ;;
    --sequences) SEQS=${2:?}; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --quick-duration) QDUR=${2:?}; shift 2 ;;
    --out) OUT=${2:?}; shift 2 ;;
    --binary) BIN=${2:?}; shift 2 ;;
    --runner) RUNNER=${2:?}; shift 2 ;;
    --slurm) SLURM=1; shift ;;
    --tables-only) TABLES_ONLY=1; shift ;;
    --no-plots) PLOTS=0; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -n $TWINS || -n $DATA ]] || die "give --twins DIR or --data-root DIR (see --help)"
[[ -n $TWINS && -n $DATA ]] && die "give either --twins or --data-root, not both"
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || die "--jobs must be a positive integer, got '$JOBS'"
[[ $SEEDS =~ ^[1-9][0-9]*$ ]] || die "--seeds must be a positive integer, got '$SEEDS'"
[[ $QDUR =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--quick-duration must be a number of seconds, got '$QDUR'"
if [[ -n $TWINS ]]; then SET=twins; else SET=datasets; fi
[[ $QUICK -eq 1 ]] && SET=$SET-quick
OUT=$(realpath -m "${OUT:-$ROOT/results/$SET}")
[[ -x $BIN ]] || die "no the_sean_bench at $BIN (build it: bash scripts/build.sh, or pass --binary)"
export TSB_BIN=$BIN
T_ALL=$(date +%s)
LOAD0=$(cut -d" " -f1-3 /proc/loadavg)

# Sequences of the set (names from configs/sequences) and their twin presets.
mapfile -t SEQ_LINES < <(cd "$ROOT/scripts" && $PY -c '
import sys
from tsb import catalog
cat = catalog.load_sequences()
try:
    names = catalog.resolve_sequences(sys.argv[1], cat)
except ValueError as e:
    sys.exit("reproduce_tables: %s" % e)
for n in names:
    print(n, cat[n].get("twin_preset") or n)
' "$SEQS")
[[ ${#SEQ_LINES[@]} -gt 0 ]] || exit 2
mkdir -p "$OUT"
STAMP=$OUT/.started.$$
touch "$STAMP"

T_SIM=0
if [[ -n $TWINS && $TABLES_ONLY -eq 0 ]]; then
  mkdir -p "$TWINS"
  TWINS=$(cd "$TWINS" && pwd)
  if [[ $QUICK -eq 1 ]]; then TWIN_DIR=$TWINS/quick-${QDUR}s; else TWIN_DIR=$TWINS; fi
  mkdir -p "$TWIN_DIR"
  todo=()
  for l in "${SEQ_LINES[@]}"; do
    preset=${l#* }
    # twin.yaml is the last file simulate writes: a twin without it is incomplete.
    [[ -f $TWIN_DIR/$preset/twin.yaml && -f $TWIN_DIR/$preset/groundtruth.txt ]] || todo+=("$preset")
  done
  if [[ ${#todo[@]} -gt 0 ]]; then
    echo "reproduce_tables: simulating ${#todo[@]} twin(s) into $TWIN_DIR: ${todo[*]}"
    t0=$(date +%s)
    extra=()
    [[ $QUICK -eq 1 ]] && extra=(--duration "$QDUR")
    # --jobs twins at a time, one thread each, largest first, via <preset>.tmp (interrupt-safe).
    bash "$ROOT/scripts/simulate_twins.sh" "$TWIN_DIR" --jobs "$JOBS" --binary "$BIN" \
      --presets "$(IFS=,; echo "${todo[*]}")" "${extra[@]}" || die "simulating the twins failed (see above)"
    T_SIM=$(( $(date +%s) - t0 ))
  fi
fi

# The sweep spec: every sequence x the paper's methods, ablation variants and event-count baselines.
SPEC=$OUT/sweep.yaml
if [[ $TABLES_ONLY -eq 0 ]]; then
  {
    echo "# Generated by scripts/reproduce_tables.sh ${ARGS_ORIG[*]}"
    echo "name: $SET"
    echo "binary: $BIN"
    echo "out: $OUT"
    echo "seeds: $SEEDS"
    echo "threads: 1"
    if [[ -n $DATA && $QUICK -eq 1 ]]; then echo "t_start: 0"; echo "t_end: $QDUR"; fi
    echo "sequences:"
    for l in "${SEQ_LINES[@]}"; do
      name=${l%% *} preset=${l#* }
      if [[ -n $TWINS ]]; then
        echo "  - {name: $name, path: $TWIN_DIR/$preset}"
      else
        echo "  - {name: $name, sequence_config: $name, data_root: $DATA}"
      fi
    done
    echo "methods:"
    (cd "$ROOT/scripts" && $PY -c '
from tsb import catalog
for label, (method, sean) in catalog.VARIANTS.items():
    print("  - {name: %s, method: %s%s}" % (label, method, ", sean: %s" % sean if sean else ""))')
  } >"$SPEC.tmp"
  mv "$SPEC.tmp" "$SPEC"
  printf '%q ' "$0" "${ARGS_ORIG[@]}" >"$OUT/command.txt"; echo >>"$OUT/command.txt"
fi

T_RUN=0
if [[ $SLURM -eq 1 ]]; then
  throttle=()
  [[ $JOBS_SET -eq 1 ]] && throttle=(--max-parallel "$JOBS")
  $PY "$ROOT/scripts/sweep.py" slurm "$SPEC" "${throttle[@]}"
  echo "reproduce_tables: after the array has finished: $0 ${ARGS_ORIG[*]/--slurm/} --tables-only"
  exit 0
fi
if [[ $TABLES_ONLY -eq 0 ]]; then
  t0=$(date +%s)
  set +e
  $PY "$ROOT/scripts/sweep.py" run "$SPEC" --jobs "$JOBS" --runner "$RUNNER"
  rc=$?
  set -e
  T_RUN=$(( $(date +%s) - t0 ))
  [[ $rc -eq 130 ]] && { echo "reproduce_tables: interrupted; run the same command again to resume" >&2; exit 130; }
  [[ $rc -ne 0 ]] && echo "reproduce_tables: some runs failed (see above); the tables leave them out" >&2
else
  $PY "$ROOT/scripts/sweep.py" merge "$OUT"
fi

t0=$(date +%s)
PRE="Set \`$SET\` ($( [[ -n $TWINS ]] && echo "digital twins: synthetic scenes on the real trajectories and calibrations, not the paper's data" || echo "datasets under $DATA")$( [[ $QUICK -eq 1 ]] && echo "; --quick: ${QDUR} s windows" || true)). "
(cd "$ROOT/scripts" && $PY -c '
import sys
from tsb import tables
files = tables.build_all(sys.argv[1] + "/runs.csv", sys.argv[1] + "/tables", preamble=sys.argv[2] + "\n\n")
print("reproduce_tables: wrote %d table files to %s/tables" % (len(files), sys.argv[1]))' "$OUT" "$PRE")
if [[ $PLOTS -eq 1 ]]; then
  nice -n 10 $PY "$ROOT/scripts/plot_run.py" --set "$OUT"
fi
T_TAB=$(( $(date +%s) - t0 ))

{
  echo "command: $(cat "$OUT/command.txt" 2>/dev/null)"
  echo "date: $(date -Is)"
  echo "host: $(hostname)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "cores: $(nproc)"
  echo "memory_mb: $(free -m | awk '/^Mem:/ {print $2}')"
  echo "binary: $BIN ($("$BIN" --version 2>/dev/null | head -n 1))"
  echo "git: $(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo unknown)"
  echo "jobs: $JOBS"
  echo "loadavg: {at_start: '$LOAD0', at_end: '$(cut -d" " -f1-3 /proc/loadavg)'}  # other work on the machine inflates wall times"
  echo "wall_s: {simulate: $T_SIM, runs: $T_RUN, tables_and_plots: $T_TAB, total: $(( $(date +%s) - T_ALL ))}"
  echo "run_wall_s_sum: $(cd "$ROOT/scripts" && $PY -c '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("%.1f" % sum(float(r["wall_s"]) for r in rows if r["status"] == "ok" and r["wall_s"]))' "$OUT/runs.csv")"
} >"$OUT/machine.txt"
# One line per invocation (a resumed set has several; machine.txt describes the last one).
N_RAN=$(find "$OUT/runs" -mindepth 2 -maxdepth 2 -name status -newer "$STAMP" 2>/dev/null | wc -l)
rm -f "$STAMP"
printf '%s jobs=%s ran=%s simulate_s=%s runs_s=%s tables_plots_s=%s total_s=%s load=%s cmd=%s\n' "$(date -Is)" "$JOBS" \
  "$N_RAN" "$T_SIM" "$T_RUN" "$T_TAB" "$(( $(date +%s) - T_ALL ))" "$LOAD0" "$(cat "$OUT/command.txt" 2>/dev/null)" \
  >>"$OUT/wall_times.log"
echo "reproduce_tables: tables in $OUT/tables (tables.md has all), plots in $OUT/plots, runs in $OUT/runs.csv"
echo "reproduce_tables: wall time $(( $(date +%s) - T_ALL )) s (simulate $T_SIM s, runs $T_RUN s, tables+plots $T_TAB s)"
