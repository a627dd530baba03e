#!/usr/bin/env bash
# Simulates digital twins of the paper's sequences into DIR.
#
#   scripts/simulate_twins.sh DIR [--jobs N] [--presets LIST] [--duration S] [--binary FILE]
#
#   --jobs N        twins simulated at the same time (default: nproc). Each twin is one
#                   `the_sean_bench simulate --threads 1` process: the events are byte-identical for
#                   any thread count, and independent processes keep the cores busier than one twin
#                   on N threads (which waits at every render step for the slowest tile).
#   --presets LIST  comma list of presets, or all (default: the 12 paper twins; `simulate --list`)
#   --duration S    simulate only the first S seconds of each window (default: the full window)
#   --binary FILE   the_sean_bench (default $TSB_BIN or build/apps/the_sean_bench)
#
# Twins start largest first (expected events of `simulate --list`), so the last to finish is a
# small one. Each twin is written to DIR/<preset>.tmp and renamed to DIR/<preset> when complete;
# complete twins (twin.yaml present) are skipped, so an interrupted call resumes. Per twin:
# DIR/<preset>.log (simulate's output); one line per twin in DIR/times.txt (wall s); at the end
# the total wall time and disk size. Exit 1 if any twin failed (named on stderr).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
die() { echo "simulate_twins: $*" >&2; exit 2; }
DIR="" JOBS=$(nproc) PRESETS=all DUR="" BIN=${TSB_BIN:-$ROOT/build/apps/the_sean_bench}
while [[ $# -gt 0 ]]; do
  case $1 in
    --jobs|-j) JOBS=${2:?}; shift 2 ;;
    --presets) PRESETS=${2:?}; shift 2 ;;
    --duration) DUR=${2:?}; shift 2 ;;
    --binary) BIN=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [[ -z $DIR ]] || die "more than one DIR given ('$DIR', '$1')"; DIR=$1; shift ;;
  esac
done
[[ -n $DIR ]] || die "give the output folder DIR (see --help)"
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || die "--jobs must be a positive integer, got '$JOBS'"
[[ -z $DUR || $DUR =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--duration must be a number of seconds, got '$DUR'"
[[ -x $BIN ]] || die "no the_sean_bench at $BIN (build it: bash scripts/build.sh, or pass --binary)"

# Presets with their expected event counts (M), largest first; `demo` only when asked for.
LIST=$("$BIN" simulate --list) || die "'$BIN simulate --list' failed"
mapfile -t KNOWN < <(awk 'NR > 1 && $5 ~ /^[0-9.]+$/ && $6 == "M" {print $1, $5}' <<<"$LIST")
declare -A EXP=()
for l in "${KNOWN[@]}"; do EXP[${l% *}]=${l#* }; done
if [[ $PRESETS == all ]]; then
  WANT=()
  for l in "${KNOWN[@]}"; do [[ ${l% *} == demo ]] || WANT+=("${l% *}"); done
else
  IFS=, read -r -a WANT <<<"$PRESETS"
  for p in "${WANT[@]}"; do
    [[ -n ${EXP[$p]:-} ]] || die "unknown preset '$p' (allowed: $(printf "%s\n" "${!EXP[@]}" | sort | paste -sd" "))"
  done
fi
mkdir -p "$DIR"
DIR=$(cd "$DIR" && pwd)
mapfile -t TODO < <(for p in "${WANT[@]}"; do
  [[ -f $DIR/$p/twin.yaml ]] || echo "${EXP[$p]} $p"; done | sort -k1,1gr | awk '{print $2}')
if [[ ${#TODO[@]} -eq 0 ]]; then echo "simulate_twins: all ${#WANT[@]} twin(s) already in $DIR"; exit 0; fi
echo "simulate_twins: ${#TODO[@]} twin(s) into $DIR, $JOBS at a time: ${TODO[*]}"

one() {  # one twin: DIR/<p>.tmp -> DIR/<p>; appends its wall time to DIR/times.txt
  local p=$1 t0 rc=0
  t0=$(date +%s.%N)
  rm -rf "$DIR/$p.tmp"
  "$BIN" simulate --preset "$p" --out "$DIR/$p.tmp" --threads 1 ${DUR:+--duration "$DUR"} \
    >"$DIR/$p.log" 2>&1 || rc=$?
  local wall
  wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
  if [[ $rc -eq 0 && -f $DIR/$p.tmp/twin.yaml ]]; then
    rm -rf "${DIR:?}/$p"; mv "$DIR/$p.tmp" "$DIR/$p"
    echo "$p wall_s $wall" >>"$DIR/times.txt"
    echo "  $p: $(grep -m1 'simulated in' "$DIR/$p.log" | sed 's/^[^,]*, //')"
  else
    echo "  $p: FAILED (exit $rc): $(tail -n 1 "$DIR/$p.log") (log: $DIR/$p.log)" >&2
    return 1
  fi
}
export -f one
export BIN DIR DUR
T0=$(date +%s)
rc=0
printf '%s\n' "${TODO[@]}" | xargs -P "$JOBS" -I{} bash -c 'one "$1"' _ {} || rc=1
T=$(( $(date +%s) - T0 ))
echo "simulate_twins: ${#TODO[@]} twin(s) in ${T} s wall ($(awk -v t="$T" 'BEGIN {printf "%.1f", t / 60}') min), $JOBS at a time; $(du -sh "$DIR" | cut -f1) in $DIR"
[[ $rc -eq 0 ]] || { echo "simulate_twins: some twins failed (see above)" >&2; exit 1; }
