#!/usr/bin/env bash
# CI table regeneration: scripts/reproduce_tables.sh on --quick twins of a few sequences (one per
# dataset), then checks that every table is produced, well formed and consistent with runs.csv
# (check_tables.py) and that the plots exist. Exit 0 pass, 1 fail, 77 skip (binary not complete).
# Usage: tables_quick_test.sh BINARY SCRATCH_DIR [SEQUENCES] [QUICK_DURATION_S]
set -uo pipefail
BIN=$1; TMP=$2; SEQS=${3:-rpg_box,mvsec_indoor_flying1,dsec_zurich_city_04a}; QDUR=${4:-1}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
PY="/usr/bin/python3 -B"
$PY -c "import sys; sys.path.insert(0, '$HERE'); import e2e_common as e; sys.exit(e.SKIP if e.binary_missing_feature('$BIN') else 0)" ||
  { echo "SKIP: $($PY -c "import sys; sys.path.insert(0, '$HERE'); import e2e_common as e; print(e.binary_missing_feature('$BIN'))")"; exit 77; }
mkdir -p "$TMP"
# Twins are kept across runs of this test (in the build tree) unless the binary is newer than them;
# the results are always regenerated.
if [[ -d $TMP/twins ]]; then
  find "$TMP/twins" -mindepth 3 -maxdepth 3 -name twin.yaml ! -newer "$BIN" -printf '%h\n' | xargs -r rm -rf
fi
rm -rf "$TMP/set"
t0=$(date +%s)
bash "$ROOT/scripts/reproduce_tables.sh" --twins "$TMP/twins" --quick --quick-duration "$QDUR" --sequences "$SEQS" \
  --jobs "${TSB_JOBS:-2}" --out "$TMP/set" --binary "$BIN"
rc=$?
t1=$(date +%s)
fail=0
[[ $rc -eq 0 ]] || { echo "FAIL reproduce_tables.sh exit $rc"; fail=1; }
$PY "$HERE/check_tables.py" "$TMP/set" || fail=1
IFS=, read -ra seqs <<<"$SEQS"
for s in "${seqs[@]}"; do
  for p in trajectories ape_time rates_speed raster; do
    for ext in png svg; do
      f=$TMP/set/plots/$s/$p.$ext
      [[ -s $f ]] || { echo "FAIL missing plot $f"; fail=1; }
    done
  done
done
n=$(grep -c ',ok,' "$TMP/set/runs.csv" || true)
want=$(( ${#seqs[@]} * 9 ))
[[ $n -eq $want ]] || { echo "FAIL runs.csv has $n ok runs, want $want"; fail=1; }
for f in machine.txt command.txt sweep.yaml jobs.tsv commands.sh; do
  [[ -s $TMP/set/$f ]] || { echo "FAIL missing $TMP/set/$f"; fail=1; }
done
echo "tables_quick_test: $([[ $fail -eq 0 ]] && echo ok || echo FAIL) in $((t1 - t0)) s (${#seqs[@]} sequences x 9 variants, ${QDUR} s twins)"
exit $fail
