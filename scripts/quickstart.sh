#!/usr/bin/env bash
# The README's main command: installs the dependencies (apt), builds, simulates the demo twin, runs
# esvo, esvo2, ts-the-sean and aa-the-sean on it, prints a small Table II (APE, TTR, MTR with the
# % change against the fixed-rate baseline) and says where the plots are.
# Usage: bash scripts/quickstart.sh [--duration S] [--jobs N]   (outputs in results/demo/)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PY="/usr/bin/python3 -B"
DUR=6 JOBS=$(nproc)
while [[ $# -gt 0 ]]; do
  case $1 in
    --duration) DUR=${2:?}; shift 2 ;;
    --jobs) JOBS=${2:?}; shift 2 ;;
    *) echo "quickstart: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
T0=$(date +%s)
bash "$ROOT/scripts/install_deps.sh"
bash "$ROOT/scripts/build.sh"
BIN=${TSB_BIN:-${TSB_BUILD_DIR:-$ROOT/build}/apps/the_sean_bench}
TWIN=$ROOT/build/twins/demo-${DUR}s
if [[ ! -f $TWIN/groundtruth.txt ]]; then
  echo "quickstart: simulating the demo twin ($DUR s) into $TWIN"
  rm -rf "$TWIN.tmp"
  "$BIN" simulate --preset demo --duration "$DUR" --out "$TWIN.tmp"
  mv "$TWIN.tmp" "$TWIN"
fi
OUT=$ROOT/results/demo
mkdir -p "$OUT"
cat >"$OUT/sweep.yaml" <<YAML
name: demo
binary: $BIN
out: $OUT
seeds: 1
sequences: [{name: demo, path: $TWIN}]
methods: [esvo, esvo2, ts-the-sean, aa-the-sean]
YAML
$PY "$ROOT/scripts/sweep.py" run "$OUT/sweep.yaml" --jobs "$JOBS"
$PY "$ROOT/scripts/sweep.py" plots "$OUT" >/dev/null
echo
echo "Table II on the demo twin (synthetic scene; % change against ESVO / ESVO2 w/o IMU):"
$PY "$ROOT/scripts/sweep.py" summary "$OUT"
echo "plots: $OUT/plots/demo/{trajectories,ape_time,rates_speed,raster}.png (and .svg)"
echo "runs:  $OUT/runs/*/ (metrics.csv, decisions.csv, trajectory.txt, timing.csv)"
echo "quickstart: done in $(( $(date +%s) - T0 )) s"
