#!/usr/bin/env bash
# Accuracy table of results/mapping/README.md: mapping with ground-truth poses on the 10 s twins,
# both variants. Usage: results/mapping/run_table.sh BUILD_DIR OUT_DIR [twin_dir ...]
# (default twins: /work/tw/mapping_rpg_box /work/tw/mapping_mvsec_indoor_flying1 /work/tw/mapping_dsec_zurich_city_04a)
set -euo pipefail
B=${1:?build dir}/apps/the_sean_bench
OUT=${2:?out dir}
shift 2
TWINS=("$@")
[ ${#TWINS[@]} -gt 0 ] || TWINS=(/work/tw/mapping_rpg_box /work/tw/mapping_mvsec_indoor_flying1 /work/tw/mapping_dsec_zurich_city_04a)
mkdir -p "$OUT"
for tw in "${TWINS[@]}"; do
  name=$(basename "$tw")
  seq=$tw
  for m in esvo esvo2; do
    /usr/bin/time -f "%U %S" -o "$OUT/$name.$m.cpu" \
      "$B" map "$seq" --poses "$tw/groundtruth.txt" --method "$m" --t-end 10 --threads 1 --quiet \
      --out "$OUT/$name.$m" > "$OUT/$name.$m.log"
    python3 - "$OUT/$name.$m/summary.json" "$name" "$m" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {sys.argv[3]} | {s['frames']} | {s['points']:.0f} / {s['points_median']} / {s['points_min']} | "
      f"{100*s['median_rel_err']:.2f} | {100*s['p90_rel_err']:.2f} | {s['within5_pct']:.1f} | {s['within10_pct']:.1f} | {s['outlier_pct']:.1f} |")
PY
  done
done
