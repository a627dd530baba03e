#!/usr/bin/env bash
# Performance measurement (never part of the test suite):
#  1. Google Benchmark kernels (build/tests/benchmarks/bench_*) -> results/bench/<machine>/<name>.json
#  2. whole runs on digital twins: real-time factor (sequence s / wall s, and sequence s / CPU s
#     user+sys for a loaded machine), peak RSS (/usr/bin/time -v) per method with 2 threads, the
#     same run on a short prefix (--short S, default 3 s) to show whether memory grows with sequence
#     length, and the per-stage time per sequence second from timing.csv (where the time goes)
#     -> results/bench/<machine>/runs.csv, stages.csv and results/bench/pipeline.md (machine:
#     lscpu model, nproc, load average before and after).
# Usage: scripts/bench.sh [--twins DIR] [--presets "rpg_box mvsec_indoor_flying1 dsec_zurich_city_04a"]
#                         [--twin-dirs "DIR ..."] (explicit twin folders instead of --twins/--presets)
#                         [--methods "esvo esvo2"] [--threads 2] [--no-kernels] [--short S]
#                         [--duration S] (twin length to simulate if missing; default: full preset)
#                         [--report FILE] (default results/bench/pipeline.md)
#                         [--sim-memory "PRESET S1 S2" | off] (simulate peak RSS at two spans, default
#                         "mvsec_indoor_flying1 8 24" -> simulate_memory.csv; the twins are deleted after;
#                         both past the first seconds, in which the peak still rises: 3 s 244 MB, 8 s 279 MB)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${TSB_BUILD_DIR:-$ROOT/build}
BIN=$BUILD/apps/the_sean_bench
TWINS=$BUILD/twins
PRESETS="rpg_box mvsec_indoor_flying1 dsec_zurich_city_04a"
METHODS="esvo esvo2"
TWIN_DIRS=""
SHORT=3
REPORT=""
THREADS=2
KERNELS=1
DURATION=""
SIM_MEM="mvsec_indoor_flying1 8 24"
ORIG_ARGS="$*"
while [[ $# -gt 0 ]]; do
  case $1 in
    --twins) TWINS=$2; shift 2 ;;
    --presets) PRESETS=$2; shift 2 ;;
    --methods) METHODS=$2; shift 2 ;;
    --threads) THREADS=$2; shift 2 ;;
    --no-kernels) KERNELS=0; shift ;;
    --duration) DURATION=$2; shift 2 ;;
    --twin-dirs) TWIN_DIRS=$2; shift 2 ;;
    --short) SHORT=$2; shift 2 ;;
    --report) REPORT=$2; shift 2 ;;
    --sim-memory) SIM_MEM=$2; shift 2 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/p}' "$0"; exit 0 ;;
    *) echo "bench.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
if [[ $SIM_MEM != off ]]; then
  read -r sim_preset sim_s1 sim_s2 sim_extra <<<"$SIM_MEM"
  if [[ -z ${sim_s2:-} || -n ${sim_extra:-} ]]; then
    echo "bench.sh: --sim-memory wants \"PRESET S1 S2\" or off, got '$SIM_MEM'" >&2; exit 2
  fi
fi
[[ -x $BIN ]] || bash "$ROOT/scripts/build.sh"

CPU=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
MACHINE=$(echo "${CPU}_$(nproc)cores" | tr -cs 'A-Za-z0-9._-' '_' | sed 's/_$//')
OUT=$ROOT/results/bench/$MACHINE
REPORT=${REPORT:-$ROOT/results/bench/pipeline.md}
LOAD_BEFORE=$(cut -d' ' -f1-3 /proc/loadavg)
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

# Peak RSS [MB] and user + sys CPU [s] from a `/usr/bin/time -v` report.
peak_rss_mb() { awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); printf "%.1f", $2/1024}' "$1"; }
cpu_s() { awk -F: '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$1"; }

RUNS=$OUT/runs.csv
STAGES=$OUT/stages.csv
echo "twin,method,span,threads,duration_s,wall_s,rtf,cpu_s,rtf_cpu,peak_rss_mb,events,ape_rms_cm,ttr_pct,mtr_pct,reinits,run_dir" > "$RUNS"
echo "twin,method,span,stage,calls,total_ms,ms_per_seq_s,mean_ms,p90_ms" > "$STAGES"
if [[ -z $TWIN_DIRS ]]; then
  for p in $PRESETS; do
    if [[ ! -d $TWINS/$p ]]; then
      echo "bench: simulating $p" >&2
      "$BIN" simulate --preset "$p" --out "$TWINS/$p" --threads "$THREADS" ${DURATION:+--duration $DURATION} >&2
    fi
    TWIN_DIRS="$TWIN_DIRS $TWINS/$p"
  done
fi
for tdir in $TWIN_DIRS; do
  twin=$(basename "$tdir")
  for m in $METHODS; do
    for span in short full; do
      dir=$OUT/runs/$twin/$m/$span
      extra=()
      [[ $span == short ]] && extra=(--duration "$SHORT")
      mkdir -p "$dir"
      /usr/bin/time -v -o "$dir/time.txt" "$BIN" run "$tdir" --method "$m" --threads "$THREADS" --quiet \
        --out "$dir" "${extra[@]}" > "$dir/stdout.txt"
      rss=$(peak_rss_mb "$dir/time.txt")
      cpu=$(cpu_s "$dir/time.txt")
      row=$(tail -1 "$dir/metrics.csv")
      IFS=, read -r _seq _meth ape _std ttr mtr _dec _tr _maps reinits events duration wall rtf _rss <<<"$row"
      rtf_cpu=$(awk -v d="$duration" -v c="$cpu" 'BEGIN {printf "%.3f", (c > 0 ? d / c : 0)}')
      echo "$twin,$m,$span,$THREADS,$duration,$wall,$rtf,$cpu,$rtf_cpu,$rss,$events,$ape,$ttr,$mtr,$reinits,$dir" >> "$RUNS"
      tail -n +2 "$dir/timing.csv" | while IFS=, read -r st calls total mean p50 p90 p99 mx; do
        per=$(awk -v t="$total" -v d="$duration" 'BEGIN {printf "%.2f", (d > 0 ? t / d : 0)}')
        echo "$twin,$m,$span,$st,$calls,$total,$per,$mean,$p90" >> "$STAGES"
      done
      echo "bench: $twin $m $span: RTF $rtf (CPU $rtf_cpu), peak RSS $rss MB" >&2
    done
  done
done
# Simulator memory at two spans of one preset (streaming: the peak must not grow with the span).
SIMMEM=$OUT/simulate_memory.csv
echo "preset,duration_s,threads,cpu_s,peak_rss_mb" > "$SIMMEM"
if [[ $SIM_MEM != off ]]; then
  mkdir -p "$OUT/simulate"
  for d in $sim_s1 $sim_s2; do
    sdir=$OUT/simulate/$sim_preset-${d}s
    rm -rf "$sdir"
    /usr/bin/time -v -o "$sdir.time.txt" "$BIN" simulate --preset "$sim_preset" --duration "$d" --threads "$THREADS" \
      --out "$sdir" > "$sdir.log" 2>&1
    rm -rf "$sdir"
    rss=$(peak_rss_mb "$sdir.time.txt")
    cpu=$(cpu_s "$sdir.time.txt")
    echo "$sim_preset,$d,$THREADS,$cpu,$rss" >> "$SIMMEM"
    echo "bench: simulate $sim_preset --duration $d: peak RSS $rss MB, CPU $cpu s" >&2
  done
fi
LOAD_AFTER=$(cut -d' ' -f1-3 /proc/loadavg)

/usr/bin/python3 - "$RUNS" "$STAGES" "$REPORT" "$CPU" "$(nproc)" "$LOAD_BEFORE" "$LOAD_AFTER" "$THREADS" "$SHORT" \
  "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)" "$ORIG_ARGS" "$SIMMEM" <<'PY'
import csv, sys
runs, stages, report, cpu, ncpu, load0, load1, threads, short, commit, args, simmem = sys.argv[1:13]
R = list(csv.DictReader(open(runs)))
S = list(csv.DictReader(open(stages)))
def target(twin):
    return 0.2 if "dsec" in twin else 1.0
out = []
methods = list(dict.fromkeys(r["method"] for r in R))
fixed = set(methods) <= {"esvo", "esvo2"}
out.append("# Whole-run performance of %s\n" % ("the fixed-rate pipelines" if fixed else ", ".join(methods)))
out.append("Machine: %s, %s logical CPUs (`nproc`), load average %s before and %s after the runs "
           "(1/5/15 min; the machine is shared, so wall-clock RTF is pessimistic: RTF (CPU) = sequence s / "
           "(user + sys) s is the load-independent figure when threads = 1 worth of CPU is available)." %
           (cpu, ncpu, load0, load1))
out.append("Produced by `scripts/bench.sh %s` at commit %s, `--threads %s`. RTF = sequence s / wall s; peak RSS "
           "from `/usr/bin/time -v`; \"short\" = the first %s s of the same twin." % (args, commit, threads, short))
out.append("Targets (issue 6): RTF >= 1.0 on RPG and MVSEC twins, >= 0.2 on DSEC twins; peak RSS flat in "
           "sequence length.\n")
out.append("| twin | method | span | events | sequence s | wall s | RTF | CPU s | RTF (CPU) | target | met (wall / CPU) | peak RSS MB | APE cm | TTR % | MTR % | reinits |")
out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in R:
    t = target(r["twin"])
    met = "%s / %s" % ("yes" if float(r["rtf"]) >= t else "no", "yes" if float(r["rtf_cpu"]) >= t else "no")
    out.append("| %s | %s | %s | %.2f M | %s | %s | %s | %s | %s | %.1f | %s | %s | %s | %s | %s | %s |" % (
        r["twin"], r["method"], r["span"], float(r["events"]) / 1e6, r["duration_s"], r["wall_s"], r["rtf"],
        r["cpu_s"], r["rtf_cpu"], t, met, r["peak_rss_mb"], r["ape_rms_cm"], r["ttr_pct"], r["mtr_pct"],
        r["reinits"]))
out.append("\n## Memory: short prefix vs full twin\n")
out.append("| twin | method | short s | full s | RSS short MB | RSS full MB | growth MB per extra s |")
out.append("|---|---|---|---|---|---|---|")
by = {(r["twin"], r["method"], r["span"]): r for r in R}
for (tw, m, sp), r in by.items():
    if sp != "full" or (tw, m, "short") not in by:
        continue
    s = by[(tw, m, "short")]
    ds = float(r["duration_s"]) - float(s["duration_s"])
    g = (float(r["peak_rss_mb"]) - float(s["peak_rss_mb"])) / ds if ds > 0 else float("nan")
    out.append("| %s | %s | %s | %s | %s | %s | %.2f |" % (tw, m, s["duration_s"], r["duration_s"], s["peak_rss_mb"],
                                                         r["peak_rss_mb"], g))
M = list(csv.DictReader(open(simmem)))
if len(M) == 2:
    a, b = M
    ds = float(b["duration_s"]) - float(a["duration_s"])
    g = (float(b["peak_rss_mb"]) - float(a["peak_rss_mb"])) / ds if ds > 0 else float("nan")
    out.append("\n## Memory of `simulate`: two spans of one preset (`--sim-memory`)\n")
    out.append("| preset | span s | CPU s | peak RSS MB |")
    out.append("|---|---|---|---|")
    for r in M:
        out.append("| %s | %s | %s | %s |" % (r["preset"], r["duration_s"], r["cpu_s"], r["peak_rss_mb"]))
    out.append("\nGrowth: %.2f MB per extra simulated second." % g)
out.append("\n## Where the time goes (full runs, ms of wall time per sequence second, timing.csv)\n")
top = ["read_events", "event_update", "ts_render", "aa_render", "tracking", "mapping", "initialization",
       "trigger_decide", "trigger_observe"]
sub = ["event_selection", "block_matching", "depth_refinement", "fusion", "regularization", "sgm_init",
       "temporal_stereo", "sean_train"]
cols = top + sub
out.append("Top-level stages sum to the run's wall time (minus CSV writing); the mapping sub-stages (right of "
           "`initialization`) are nested in `mapping`/`initialization`, `sean_train` in `trigger_decide`. 1000 ms per sequence s = real time.\n")
out.append("| twin | method | " + " | ".join(cols) + " |")
out.append("|---|---|" + "---|" * len(cols))
st = {}
for s in S:
    if s["span"] == "full":
        st.setdefault((s["twin"], s["method"]), {})[s["stage"]] = s
for (tw, m), d in st.items():
    out.append("| %s | %s | " % (tw, m) + " | ".join(d[c]["ms_per_seq_s"] if c in d else "" for c in cols) + " |")
out.append("\nPer call (full runs): mean / p90 ms of tracking, ts_render and mapping\n")
out.append("| twin | method | tracking calls | tracking mean/p90 ms | ts_render calls | ts_render mean/p90 ms | mapping calls | mapping mean/p90 ms |")
out.append("|---|---|---|---|---|---|---|---|")
for (tw, m), d in st.items():
    cell = lambda c: (d[c]["calls"], "%s / %s" % (d[c]["mean_ms"], d[c]["p90_ms"])) if c in d else ("", "")
    a, b, c = cell("tracking"), cell("ts_render"), cell("mapping")
    out.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (tw, m, a[0], a[1], b[0], b[1], c[0], c[1]))
open(report, "w").write("\n".join(out) + "\n")
print("bench: wrote " + report, file=sys.stderr)
PY
