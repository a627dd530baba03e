#!/usr/bin/env bash
# Performance measurement (never part of the test suite):
#  1. Google Benchmark kernels (build/tests/benchmarks/bench_*) -> results/bench/<machine>/<name>.json
#  2. whole runs on digital twins: real-time factor (sequence s / wall s) and peak RSS per method,
#     with 2 threads, plus the same run on a short prefix to show that memory does not grow with
#     sequence length -> results/bench/<machine>/runs.csv and summary.md
# Usage: scripts/bench.sh [--twins DIR] [--presets "rpg_box mvsec_indoor_flying1 dsec_zurich_city_04a"]
#                         [--methods "esvo esvo2 ts-the-sean aa-the-sean"] [--threads 2] [--no-kernels]
#                         [--duration S] (twin length to simulate if missing; default: full preset)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${TSB_BUILD_DIR:-$ROOT/build}
BIN=$BUILD/apps/the_sean_bench
TWINS=$BUILD/twins
PRESETS="rpg_box mvsec_indoor_flying1 dsec_zurich_city_04a"
METHODS="esvo esvo2 ts-the-sean aa-the-sean"
THREADS=2
KERNELS=1
DURATION=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --twins) TWINS=$2; shift 2 ;;
    --presets) PRESETS=$2; shift 2 ;;
    --methods) METHODS=$2; shift 2 ;;
    --threads) THREADS=$2; shift 2 ;;
    --no-kernels) KERNELS=0; shift ;;
    --duration) DURATION=$2; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x $BIN ]] || bash "$ROOT/scripts/build.sh"

CPU=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
MACHINE=$(echo "${CPU}_$(nproc)cores" | tr -cs 'A-Za-z0-9._-' '_' | sed 's/_$//')
OUT=$ROOT/results/bench/$MACHINE
mkdir -p "$OUT"
{
  echo "cpu: \"$CPU\""
  echo "cores: $(nproc)"
  echo "memory_gib: $(awk '/MemTotal/ {printf "%.1f", $2/1048576}' /proc/meminfo)"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
} > "$OUT/machine.yaml"

if [[ $KERNELS -eq 1 ]]; then
  for b in "$BUILD"/tests/benchmarks/bench_*; do
    [[ -x $b ]] || continue
    name=$(basename "$b")
    echo "bench: $name" >&2
    "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
         --benchmark_format=console --benchmark_out_format=json --benchmark_out="$OUT/$name.json" >&2
  done
fi

RUNS=$OUT/runs.csv
echo "preset,method,span,threads,duration_s,wall_s,rtf,peak_rss_mb,events,ape_rms_cm" > "$RUNS"
for p in $PRESETS; do
  if [[ ! -d $TWINS/$p ]]; then
    echo "bench: simulating $p" >&2
    "$BIN" simulate --preset "$p" --out "$TWINS/$p" --threads "$THREADS" ${DURATION:+--duration $DURATION} >&2
  fi
  for m in $METHODS; do
    for span in short full; do
      dir=$OUT/runs/$p/$m/$span
      extra=()
      [[ $span == short ]] && extra=(--t-end 4)
      mkdir -p "$dir"
      /usr/bin/time -v -o "$dir/time.txt" "$BIN" run "$TWINS/$p" --method "$m" --threads "$THREADS" --quiet \
        --out "$dir" "${extra[@]}" > "$dir/stdout.txt"
      rss=$(awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); printf "%.1f", $2/1024}' "$dir/time.txt")
      row=$(tail -1 "$dir/metrics.csv")
      IFS=, read -r _seq _meth ape _std _ttr _mtr _dec _tr _maps _re events duration wall rtf _rss <<<"$row"
      echo "$p,$m,$span,$THREADS,$duration,$wall,$rtf,$rss,$events,$ape" >> "$RUNS"
      echo "bench: $p $m $span: RTF $rtf, peak RSS $rss MB" >&2
    done
  done
done

{
  echo "# Benchmarks on $CPU ($(nproc) cores)"
  echo
  echo "Produced by \`scripts/bench.sh --presets \"$PRESETS\" --methods \"$METHODS\" --threads $THREADS\` at commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null)."
  echo "RTF = sequence seconds / wall seconds (> 1 is faster than real time); peak RSS from /usr/bin/time -v."
  echo "\"short\" is the first 4 s of the same twin: equal peak RSS for short and full shows that memory does not grow with sequence length."
  echo
  echo "| twin | method | span | sequence s | wall s | RTF | peak RSS MB |"
  echo "|---|---|---|---|---|---|---|"
  tail -n +2 "$RUNS" | while IFS=, read -r p m span th dur wall rtf rss ev ape; do
    echo "| $p | $m | $span | $dur | $wall | $rtf | $rss |"
  done
} > "$OUT/summary.md"
echo "bench: wrote $OUT/summary.md" >&2
