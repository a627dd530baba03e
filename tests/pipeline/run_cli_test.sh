#!/usr/bin/env bash
# End-to-end tests of `the_sean_bench run` on a small simulated twin (ctest, tests/pipeline).
#   run_cli_test.sh BIN SCRATCH twin         simulate the twin (fixture set-up)
#   run_cli_test.sh BIN SCRATCH determinism  esvo with --threads 1 and --threads 2: byte-identical
#                                            trajectory.txt, decisions.csv and ops.csv OP columns,
#                                            metrics.csv equal except wall_s, rtf, peak_rss_mb
#   run_cli_test.sh BIN SCRATCH accuracy     the --threads 1 run: files well formed, APE and TTR
#                                            within the bounds below
#   run_cli_test.sh BIN SCRATCH oracle       --oracle both (ground-truth poses for mapping and as
#                                            every tracking start): APE below the plain run's and
#                                            below 1 cm; the oracle is named in config.yaml; a bad
#                                            --oracle value exits 2 naming the allowed values
#   run_cli_test.sh BIN SCRATCH sean_timing  ts-the-sean: the SEAN training steps are timed as
#                                            timing.csv's sub-stage sean_train of trigger_decide (one
#                                            sample per training step) and ops.csv moves their time
#                                            from sean_forward to sean_backprop
#   run_cli_test.sh BIN SCRATCH maps         --save-maps --maps-every 2: maps.csv lists references
#                                            0, 2, 4, ... (>= 3 of them), each PLY exists with the listed
#                                            vertex count and size and has its PNG overlay;
#                                            --maps-every 0 exits 2 (ground-truth
#                                            check of the clouds: tests/eval/map_export_test.cpp)
#   run_cli_test.sh BIN SCRATCH prior_cap    tracking.prior_max_extrapolation_ms 10: a fixed-rate run
#                                            is byte-identical, a run that skips ticks differs
#   run_cli_test.sh BIN SCRATCH print_config --print-config prints the run's config.yaml and writes nothing;
#                                            bad --sean uses exit 2 naming the option
#   run_cli_test.sh BIN SCRATCH failed_run   a run that fails mid-way leaves an earlier run's --out
#                                            folder byte-identical
#   run_cli_test.sh BIN SCRATCH interrupt    SIGTERM to simulate, SIGINT to run: exit 130, one line,
#                                            nothing published (earlier results byte-identical)
# The twin: 1 s of the demo preset (rpg_box, 240x180), clean sensor, contrast 0.4 instead of 0.2
# (half the events, to keep the test short). Bounds (loose but meaningful, not tuned to the
# result): after the SGM initialisation ESVO must track the whole second without loss
# (reinits 0, TTR > 80 %), with APE RMS < 10 cm, i.e. below the paper's ESVO box value (6.1 cm on
# the real 15 s sequence) plus margin; a diverged or frozen tracker drifts by decimetres within
# 1 s at the twin's ~0.5-1 m/s. MTR = maps / decisions must be 20 % +- 2 (every 5th tick).
set -euo pipefail
BIN=$1
SCRATCH=$2
MODE=$3
TWIN=$SCRATCH/twin
fail() { echo "FAIL: $*" >&2; exit 1; }
# md5 of every file under a folder, by relative path (to compare a folder before and after).
tree_md5() { (cd "$1" && find . -type f | sort | xargs md5sum); }

case $MODE in
  twin)
    rm -rf "$SCRATCH"
    mkdir -p "$SCRATCH"
    printf 'events:\n  contrast_pos: 0.4\n  contrast_neg: 0.4\n' > "$SCRATCH/twin_overrides.yaml"
    "$BIN" simulate --preset demo --duration 1.0 --clean --threads 2 --config "$SCRATCH/twin_overrides.yaml" \
      --out "$TWIN" > "$SCRATCH/simulate.log" 2>&1 || { cat "$SCRATCH/simulate.log" >&2; fail "simulate"; }
    [[ -f $TWIN/twin.yaml && -f $TWIN/groundtruth.txt ]] || fail "twin files missing"
    ;;
  determinism)
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    for th in 1 2; do
      "$BIN" run "$TWIN" --method esvo --seed 7 --threads $th --quiet --out "$SCRATCH/det_t$th" \
        > "$SCRATCH/det_t$th.log" 2>&1 || { cat "$SCRATCH/det_t$th.log" >&2; fail "run --threads $th"; }
    done
    cmp "$SCRATCH/det_t1/trajectory.txt" "$SCRATCH/det_t2/trajectory.txt" || fail "trajectory.txt differs"
    cmp "$SCRATCH/det_t1/decisions.csv" "$SCRATCH/det_t2/decisions.csv" || fail "decisions.csv differs"
    # metrics.csv: all columns but wall_s (13), rtf (14), peak_rss_mb (15).
    m1=$(cut -d, -f1-12 "$SCRATCH/det_t1/metrics.csv")
    m2=$(cut -d, -f1-12 "$SCRATCH/det_t2/metrics.csv")
    [[ "$m1" == "$m2" ]] || fail "metrics.csv differs: $m1 vs $m2"
    # ops.csv: module, calls, ops_total, ops_per_call, ops_share_pct (time columns differ).
    o1=$(cut -d, -f1-5 "$SCRATCH/det_t1/ops.csv")
    o2=$(cut -d, -f1-5 "$SCRATCH/det_t2/ops.csv")
    [[ "$o1" == "$o2" ]] || fail "ops.csv OP columns differ"
    [[ $(wc -l < "$SCRATCH/det_t1/trajectory.txt") -gt 50 ]] || fail "trajectory too short"
    ;;
  accuracy)
    R=$SCRATCH/det_t1
    [[ -f $R/metrics.csv ]] || fail "no run (determinism test did not run)"
    for f in config.yaml decisions.csv trajectory.txt groundtruth.txt timing.csv metrics.csv ops.csv; do
      [[ -s $R/$f ]] || fail "$f missing or empty"
    done
    /usr/bin/python3 - "$R" <<'EOF'
import csv, math, os, sys
r = sys.argv[1]
def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)
rows = list(csv.DictReader(open(os.path.join(r, "metrics.csv"))))
if len(rows) != 1:
    fail("metrics.csv: %d rows" % len(rows))
m = rows[0]
want = "sequence,method,ape_rms_cm,ape_std_cm,ttr_pct,mtr_pct,decisions,tracks,maps,reinits,events,duration_s,wall_s,rtf,peak_rss_mb"
if open(os.path.join(r, "metrics.csv")).readline().strip() != want:
    fail("metrics.csv header")
f = {k: float(v) for k, v in m.items() if k not in ("sequence", "method")}
print("metrics: " + ", ".join("%s=%s" % kv for kv in m.items()))
dec, tracks, maps = int(f["decisions"]), int(f["tracks"]), int(f["maps"])
if not 95 <= dec <= 100:
    fail("decisions %d for a 1 s twin at 10 ms ticks" % dec)
if abs(f["ttr_pct"] - 100.0 * tracks / dec) > 0.01 or abs(f["mtr_pct"] - 100.0 * maps / dec) > 0.01:
    fail("TTR/MTR are not 100 tracks / decisions, 100 maps / decisions")
if f["reinits"] != 0:
    fail("tracking lost %d times" % f["reinits"])
if not f["ttr_pct"] > 80.0:
    fail("TTR %.1f %% <= 80 %%" % f["ttr_pct"])
if not abs(f["mtr_pct"] - 20.0) <= 2.0:
    fail("MTR %.1f %% not 20 +- 2 %%" % f["mtr_pct"])
if not (math.isfinite(f["ape_rms_cm"]) and f["ape_rms_cm"] < 10.0):
    fail("APE RMS %.2f cm >= 10 cm" % f["ape_rms_cm"])
# trajectory.txt: TUM, one pose per tracking (+ the initialisation pose), increasing stamps.
traj = [l.split() for l in open(os.path.join(r, "trajectory.txt")) if l.strip() and not l.startswith("#")]
if any(len(t) != 8 for t in traj):
    fail("trajectory.txt: not 8 columns")
ts = [float(t[0]) for t in traj]
if any(b <= a for a, b in zip(ts, ts[1:])):
    fail("trajectory.txt: stamps not increasing")
if len(traj) != tracks + 1:
    fail("trajectory.txt: %d poses, expected tracks + 1 = %d" % (len(traj), tracks + 1))
for t in traj:
    q = [float(x) for x in t[4:8]]
    if abs(math.sqrt(sum(x * x for x in q)) - 1.0) > 1e-4:
        fail("trajectory.txt: quaternion not unit")
# decisions.csv: one row per tick, counts consistent with metrics.
d = list(csv.DictReader(open(os.path.join(r, "decisions.csv"))))
if len(d) != dec:
    fail("decisions.csv: %d rows, %d decisions" % (len(d), dec))
if sum(int(x["tracked"]) for x in d) != tracks or sum(int(x["mapped"]) for x in d) != maps:
    fail("decisions.csv tracked/mapped sums differ from metrics")
# ops.csv: the six Table IV modules; calls match what ran; OPs positive where calls happened.
ops = {o["module"]: o for o in csv.DictReader(open(os.path.join(r, "ops.csv")))}
if list(ops) != ["ts", "aa", "tracking", "mapping", "sean_forward", "sean_backprop"]:
    fail("ops.csv modules %s" % list(ops))
if int(ops["tracking"]["calls"]) != tracks or int(ops["mapping"]["calls"]) != maps:
    fail("ops.csv calls (tracking %s, mapping %s) differ from tracks %d, maps %d" %
         (ops["tracking"]["calls"], ops["mapping"]["calls"], tracks, maps))
if int(ops["aa"]["calls"]) != 0 or int(ops["sean_forward"]["calls"]) != 0:
    fail("esvo has no AA and no SEAN, ops.csv says otherwise")
for k in ("ts", "tracking", "mapping"):
    o = ops[k]
    if not (float(o["ops_total"]) > 0 and abs(float(o["ops_per_call"]) * int(o["calls"]) - float(o["ops_total"])) <=
            1e-6 * float(o["ops_total"]) + int(o["calls"])):
        fail("ops.csv %s: ops_total %s, per call %s, calls %s" % (k, o["ops_total"], o["ops_per_call"], o["calls"]))
share = sum(float(o["ops_share_pct"]) for o in ops.values())
tshare = sum(float(o["time_share_pct"]) for o in ops.values())
if abs(share - 100) > 0.1 or abs(tshare - 100) > 0.1:
    fail("ops.csv shares sum to %.2f / %.2f %%" % (share, tshare))
print("ok")
EOF
    ;;
  oracle)
    R=$SCRATCH/det_t1
    [[ -f $R/metrics.csv ]] || fail "no run (determinism test did not run)"
    "$BIN" run "$TWIN" --method esvo --seed 7 --quiet --oracle both --out "$SCRATCH/oracle" \
      > "$SCRATCH/oracle.log" 2>&1 || { cat "$SCRATCH/oracle.log" >&2; fail "run --oracle both"; }
    grep -q '^# sequence: .* oracle: both$' "$SCRATCH/oracle/config.yaml" || fail "config.yaml does not name the oracle"
    plain=$(tail -1 "$R/metrics.csv" | cut -d, -f3)
    oracle=$(tail -1 "$SCRATCH/oracle/metrics.csv" | cut -d, -f3)
    echo "APE RMS plain $plain cm, oracle both $oracle cm"
    awk -v p="$plain" -v o="$oracle" 'BEGIN { exit !(o < p && o < 1.0) }' || fail "oracle APE $oracle cm not below plain $plain cm and 1 cm"
    set +e
    msg=$("$BIN" run "$TWIN" --oracle everything --out "$SCRATCH/oracle_bad" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 ]] || fail "--oracle everything: exit $rc, expected 2"
    [[ $msg == *"none,map-poses,track-init,both"* ]] || fail "--oracle everything: message does not list the values: $msg"
    [[ ! -e $SCRATCH/oracle_bad ]] || fail "--oracle everything created its output directory"
    ;;
  sean_timing)
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    R=$SCRATCH/sean
    "$BIN" run "$TWIN" --method ts-the-sean --seed 3 --quiet --out "$R" > "$SCRATCH/sean.log" 2>&1 \
      || { cat "$SCRATCH/sean.log" >&2; fail "run ts-the-sean"; }
    /usr/bin/python3 - "$R" <<'EOF'
import csv, os, sys
r = sys.argv[1]
tim = {t["stage"]: t for t in csv.DictReader(open(os.path.join(r, "timing.csv")))}
ops = {o["module"]: o for o in csv.DictReader(open(os.path.join(r, "ops.csv")))}
err = []
steps = int(ops["sean_backprop"]["calls"])
train = decide = 0.0
if steps <= 0:
    err.append("no SEAN training step in 1 s (ops.csv sean_backprop calls %d)" % steps)
if "sean_train" not in tim or int(tim["sean_train"]["calls"]) != steps:
    err.append("timing.csv sean_train calls %s, training steps %d" % (tim.get("sean_train", {}).get("calls"), steps))
else:
    train, decide, observe = (float(tim[k]["total_ms"]) for k in ("sean_train", "trigger_decide", "trigger_observe"))
    if not 0.0 < train <= decide:
        err.append("sean_train %.3f ms not in (0, trigger_decide %.3f ms]" % (train, decide))
    fwd, bp = float(ops["sean_forward"]["time_ms"]), float(ops["sean_backprop"]["time_ms"])
    if abs(fwd - (decide - train)) > 0.01 or abs(bp - (observe + train)) > 0.01:
        err.append("ops.csv SEAN times %.3f / %.3f ms, expected %.3f / %.3f" % (fwd, bp, decide - train, observe + train))
if err:
    sys.exit("FAIL: " + "; ".join(err))
print("ok: %d training steps, %.1f ms of %.1f ms in trigger_decide" % (steps, train, decide))
EOF
    ;;
  maps)
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    R=$SCRATCH/maps
    "$BIN" run "$TWIN" --method esvo --seed 7 --quiet --save-maps --maps-every 2 --out "$R" > "$SCRATCH/maps.log" 2>&1 \
      || { cat "$SCRATCH/maps.log" >&2; fail "run --save-maps"; }
    grep -q "maps: .* written to" "$SCRATCH/maps.log" || fail "summary does not report the maps"
    /usr/bin/python3 - "$R" <<'EOF'
import csv, os, sys
r = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(r, "maps", "maps.csv"))))
err = []
if len(rows) < 3:
    err.append("only %d maps exported" % len(rows))
for k, row in enumerate(rows):
    if int(row["index"]) != 2 * k:
        err.append("row %d has index %s, expected %d" % (k, row["index"], 2 * k))
    p = os.path.join(r, "maps", row["file"])
    if not os.path.isfile(p):
        err.append("missing " + row["file"]); continue
    head = open(p, "rb").read(400).split(b"end_header\n")[0].decode()
    n = [l for l in head.splitlines() if l.startswith("element vertex ")]
    if not n or int(n[0].split()[2]) != int(row["points"]):
        err.append("%s: vertex count %s, maps.csv %s" % (row["file"], n, row["points"]))
    if os.path.getsize(p) != len(head) + len("end_header\n") + 24 * int(row["points"]):
        err.append("%s: size %d" % (row["file"], os.path.getsize(p)))
    png = p[:-4] + ".png"
    if not os.path.isfile(png) or open(png, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        err.append("missing or invalid overlay " + os.path.basename(png))
if err:
    sys.exit("FAIL: " + "; ".join(err[:5]))
print("ok: %d maps exported" % len(rows))
EOF
    set +e
    msg=$("$BIN" run "$TWIN" --save-maps --maps-every 0 --out "$SCRATCH/maps_bad" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 ]] || fail "--maps-every 0: exit $rc, expected 2"
    [[ $msg == *"--maps-every must be >= 1"* ]] || fail "--maps-every 0: $msg"
    ;;
  prior_cap)
    # tracking.prior_max_extrapolation_ms caps the constant-velocity extrapolation at min(gap, cap):
    # with a 10 ms cap a run that tracks every 10 ms tick (esvo2) is byte-identical to the uncapped
    # one; a run that skips tracking ticks (aa-the-sean, exploring) starts some registrations
    # elsewhere and so differs. A negative cap exits 2 naming the key.
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    cv=(--set tracking.motion_prior=constant_velocity)
    cap=(--set tracking.prior_max_extrapolation_ms=10)
    for m in esvo2 aa-the-sean; do
      "$BIN" run "$TWIN" --method $m --seed 7 --quiet "${cv[@]}" --out "$SCRATCH/cv_$m" > "$SCRATCH/cv_$m.log" 2>&1 \
        || { cat "$SCRATCH/cv_$m.log" >&2; fail "run $m"; }
      "$BIN" run "$TWIN" --method $m --seed 7 --quiet "${cv[@]}" "${cap[@]}" --out "$SCRATCH/cap_$m" \
        > "$SCRATCH/cap_$m.log" 2>&1 || { cat "$SCRATCH/cap_$m.log" >&2; fail "run $m with the cap"; }
    done
    cmp "$SCRATCH/cv_esvo2/trajectory.txt" "$SCRATCH/cap_esvo2/trajectory.txt" || fail "esvo2: the cap changed a fixed-rate run"
    grep -q "prior_max_extrapolation_ms: 10" "$SCRATCH/cap_esvo2/config.yaml" || fail "cap not in config.yaml"
    # aa-the-sean must have skipped a tracking tick while initialised (else the cap cannot act)
    skipped=$(awk -F, 'NR > 1 && $4 == 1 && $7 == 0' "$SCRATCH/cv_aa-the-sean/decisions.csv" | wc -l)
    [[ $skipped -gt 0 ]] || fail "aa-the-sean skipped no tracking tick"
    ! cmp -s "$SCRATCH/cv_aa-the-sean/trajectory.txt" "$SCRATCH/cap_aa-the-sean/trajectory.txt" \
      || fail "aa-the-sean: the cap changed nothing after $skipped skipped ticks"
    set +e
    msg=$("$BIN" run "$TWIN" --set tracking.prior_max_extrapolation_ms=-1 --out "$SCRATCH/cap_bad" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 ]] || fail "negative cap: exit $rc, expected 2"
    [[ $msg == *"prior_max_extrapolation_ms"* ]] || fail "negative cap: $msg"
    ;;
  print_config)
    # --print-config prints exactly the config.yaml a run with the same arguments writes, creates
    # nothing, and needs no --out; without either a run exits 2.
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    args=(run "$TWIN" --method aa-the-sean --seed 5 --quiet --duration 0.3 --set tracking.prior_max_extrapolation_ms=5)
    "$BIN" "${args[@]}" --out "$SCRATCH/pc_run" > "$SCRATCH/pc_run.log" 2>&1 || { cat "$SCRATCH/pc_run.log" >&2; fail "run"; }
    "$BIN" "${args[@]}" --print-config > "$SCRATCH/pc_print.yaml" || fail "--print-config exited non-zero"
    cmp "$SCRATCH/pc_print.yaml" "$SCRATCH/pc_run/config.yaml" || fail "--print-config differs from the run's config.yaml"
    grep -q "prior_max_extrapolation_ms: 5" "$SCRATCH/pc_print.yaml" || fail "--set not applied"
    "$BIN" run "$TWIN" --print-config --out "$SCRATCH/pc_none" > /dev/null || fail "--print-config with --out"
    [[ ! -e $SCRATCH/pc_none ]] || fail "--print-config created the output folder"
    set +e
    msg=$("$BIN" run "$TWIN" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 ]] || fail "run without --out: exit $rc, expected 2"
    [[ $msg == *"--out is required"* ]] || fail "run without --out: $msg"
    # --sean: a value outside both|map|track|none, or a method without a SEAN policy, exits 2 with
    # the option named and writes nothing.
    set +e
    msg=$("$BIN" run "$TWIN" --method aa-the-sean --sean maybe --out "$SCRATCH/pc_bad1" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 && $msg == *"--sean"*"both,map,track,none"* ]] || fail "--sean maybe: exit $rc, $msg"
    set +e
    msg=$("$BIN" run "$TWIN" --method esvo --sean map --out "$SCRATCH/pc_bad2" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 && $msg == *"--sean map has no effect"*"'esvo'"* ]] || fail "--sean with esvo: exit $rc, $msg"
    [[ ! -e $SCRATCH/pc_bad1 && ! -e $SCRATCH/pc_bad2 ]] || fail "a refused --sean created its output folder"
    # --seed: a negative or too large value exits 2 naming the option (CLI11 alone would wrap -3 to
    # 2^64 - 3 or saturate); the largest uint64 is a valid seed and is recorded as given.
    for bad in -3 18446744073709551616 1.5 7x; do
      set +e
      msg=$("$BIN" run "$TWIN" --seed "$bad" --out "$SCRATCH/pc_seed" 2>&1); rc=$?
      set -e
      [[ $rc -eq 2 && $msg == *"--seed"*"[0, 18446744073709551615]"* ]] || fail "run --seed $bad: exit $rc, $msg"
    done
    [[ ! -e $SCRATCH/pc_seed ]] || fail "a refused --seed created its output folder"
    "$BIN" run "$TWIN" --seed 18446744073709551615 --print-config | grep -q "seed: 18446744073709551615" ||
      fail "--seed 2^64-1 not recorded in the config"
    for bad in -5 9223372036854775808; do
      set +e
      msg=$("$BIN" simulate --preset demo --seed "$bad" --out "$SCRATCH/pc_sim" 2>&1); rc=$?
      set -e
      [[ $rc -eq 2 && $msg == *"--seed"*"[0, 9223372036854775807]"* ]] || fail "simulate --seed $bad: exit $rc, $msg"
    done
    [[ ! -e $SCRATCH/pc_sim ]] || fail "a refused simulate --seed created its output folder"
    # Numbers must be finite, and simulate --duration < 0 is an error (it used to mean "not given").
    for bad in "run $TWIN --duration nan" "run $TWIN --t-start inf" "simulate --preset demo --duration -5" \
               "simulate --preset demo --threads 0" "run $TWIN --set time_surface.decay_ms=inf"; do
      set +e
      msg=$("$BIN" $bad --out "$SCRATCH/pc_num" 2>&1); rc=$?
      set -e
      [[ $rc -eq 2 && $(grep -c "error:" <<< "$msg") -eq 1 ]] || fail "$bad: exit $rc, $msg"
    done
    [[ ! -e $SCRATCH/pc_num ]] || fail "a refused number created its output folder"
    # A calibration whose distortion throws every pixel out of the rectified image: the run warns
    # (one line naming the camera) instead of silently tracking nothing; a sound one does not warn.
    rm -rf "$SCRATCH/pc_badcal"
    cp -r "$TWIN" "$SCRATCH/pc_badcal"
    /usr/bin/python3 - "$SCRATCH/pc_badcal/calib/left.yaml" <<'PYEOF2'
import re, sys
p = sys.argv[1]
s = open(p).read()
i = s.index("distortion_coefficients:")
j = s.index("data: [", i) + len("data: [")
k = s.index(",", j)
open(p, "w").write(s[:j] + "1e30" + s[k:])
PYEOF2
    "$BIN" run "$SCRATCH/pc_badcal" --duration 0.2 --quiet --out "$SCRATCH/pc_badcal_out" > /dev/null 2> "$SCRATCH/pc_badcal.err" ||
      fail "run with the bad calibration failed: $(cat "$SCRATCH/pc_badcal.err")"
    grep -q "warning: .* maps only 0.0 % of the left sensor's pixels" "$SCRATCH/pc_badcal.err" ||
      fail "no rectification warning: $(cat "$SCRATCH/pc_badcal.err")"
    ! grep -q "of the right sensor" "$SCRATCH/pc_badcal.err" || fail "warned about the sound right camera"
    "$BIN" run "$TWIN" --duration 0.2 --quiet --out "$SCRATCH/pc_goodcal_out" > /dev/null 2> "$SCRATCH/pc_goodcal.err" ||
      fail "run on the twin"
    ! grep -q "warning" "$SCRATCH/pc_goodcal.err" || fail "a sound calibration warned: $(cat "$SCRATCH/pc_goodcal.err")"
    ;;
  option_bounds)
    # The largest allowed value of the options that size buffers, filters or loops runs to the
    # end (each of them one step beyond its bound used to crash or hang: presets_test's
    # SizeOptionsHaveSafeUpperBounds); exit 0 and a metrics.csv.
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    for case in "ts-the-sean time_surface.median_blur_kernel=31" "ts-the-sean mapping.sgm.block_size=51" \
                "ts-the-sean mapping.regularization_radius=64" "ts-the-sean trigger.sean.network.cell_px=4096" \
                "aa-the-sean mapping.aa_cells_x=1024" "aa-the-sean mapping.bm_step=1024" \
                "ts-the-sean mapping.virtual_view_step_ms=0.01" "ts-the-sean tracking.max_iterations=1000"; do
      read -r method kv <<< "$case"
      rm -rf "$SCRATCH/ob"
      "$BIN" run "$TWIN" --method "$method" --duration 0.2 --quiet --set "$kv" --out "$SCRATCH/ob" > "$SCRATCH/ob.log" 2>&1 ||
        { cat "$SCRATCH/ob.log" >&2; fail "$method --set $kv"; }
      [[ -f $SCRATCH/ob/metrics.csv ]] || fail "$method --set $kv: no metrics.csv"
    done
    # An SGM disparity count as wide as the rectified image leaves SGM no column to match (the
    # run used to end with 0 tracks and no hint): a config error naming the key and the width.
    set +e
    msg=$("$BIN" run "$TWIN" --method esvo --duration 0.2 --quiet --set mapping.sgm.num_disparities=1024 --out "$SCRATCH/ob" 2>&1); rc=$?
    set -e
    [[ $rc -eq 2 ]] || fail "num_disparities 1024: exit $rc, expected 2 ($msg)"
    grep -q "mapping.sgm.num_disparities = 1024: must be smaller than the rectified image width" <<< "$msg" ||
      fail "num_disparities 1024: unexpected message: $msg"
    [[ $(wc -l <<< "$msg") -eq 1 ]] || fail "num_disparities 1024: expected one line, got: $msg"
    ;;
  failed_run)
    # A run that fails (here: a truncated event file, found mid-run) leaves the results of an
    # earlier run in the same --out exactly as they were: no file changed, none added (config.yaml,
    # maps/ and their staging folder included).
    [[ -f $TWIN/twin.yaml ]] || fail "no twin (fixture pipeline_twin did not run)"
    out=$SCRATCH/fr_out
    rm -rf "$out" "$SCRATCH/fr_twin"
    "$BIN" run "$TWIN" --method esvo --quiet --duration 0.4 --out "$out" > /dev/null || fail "first run"
    tree_md5 "$out" > "$SCRATCH/fr_before.txt"
    cp -r "$TWIN" "$SCRATCH/fr_twin"
    size=$(stat -c %s "$SCRATCH/fr_twin/events_left.txt")
    truncate -s $((size / 3)) "$SCRATCH/fr_twin/events_left.txt"
    printf "1518" >> "$SCRATCH/fr_twin/events_left.txt"  # a broken last line wherever the cut fell
    set +e
    msg=$("$BIN" run "$SCRATCH/fr_twin" --method aa-the-sean --quiet --save-maps --out "$out" 2>&1); rc=$?
    set -e
    [[ $rc -eq 1 ]] || fail "run on the truncated twin: exit $rc, expected 1 ($msg)"
    [[ $(grep -c "error:" <<< "$msg") -eq 1 ]] || fail "expected one error line, got: $msg"
    tree_md5 "$out" > "$SCRATCH/fr_after.txt"
    diff "$SCRATCH/fr_before.txt" "$SCRATCH/fr_after.txt" || fail "the failed run changed the earlier results"
    [[ ! -e $out/maps && ! -e $out/maps.partial ]] || fail "the failed run left maps"
    rm -rf "$SCRATCH/fr_twin"
    ;;
  interrupt)
    # SIGTERM / SIGINT: the command unwinds, exits 130 with one "interrupted" line, publishes nothing
    # (simulate: an empty --out; run: an earlier run's results unchanged, no temporary file left).
    rm -rf "$SCRATCH/int_sim" "$SCRATCH/int_twin" "$SCRATCH/int_out"
    "$BIN" simulate --preset demo --duration 3 --out "$SCRATCH/int_sim" 2> "$SCRATCH/int_sim.err" &
    pid=$!
    sleep 1
    kill -TERM $pid
    set +e; wait $pid; rc=$?; set -e
    [[ $rc -eq 130 ]] || fail "interrupted simulate: exit $rc"
    grep -Eq "error: interrupted \(SIGTERM\) while (setting up|simulating) demo" "$SCRATCH/int_sim.err" || fail "simulate: $(tail -1 "$SCRATCH/int_sim.err")"
    [[ -z $(find "$SCRATCH/int_sim" -type f 2>/dev/null) ]] || fail "interrupted simulate left files: $(find "$SCRATCH/int_sim" -type f | head -3)"
    "$BIN" simulate --preset demo --duration 3 --clean --out "$SCRATCH/int_twin" > /dev/null 2>&1 || fail "simulate the 3 s twin"
    "$BIN" run "$SCRATCH/int_twin" --method esvo --duration 0.3 --quiet --out "$SCRATCH/int_out" > /dev/null || fail "first run"
    tree_md5 "$SCRATCH/int_out" > "$SCRATCH/int_before.txt"
    "$BIN" run "$SCRATCH/int_twin" --method aa-the-sean --save-maps --threads 1 --out "$SCRATCH/int_out" 2> "$SCRATCH/int_run.err" > /dev/null &
    pid=$!
    sleep 0.5  # the 3 s run takes >= 1 s here; the handler is installed after ~0.05 s
    kill -INT $pid
    set +e; wait $pid; rc=$?; set -e
    [[ $rc -eq 130 ]] || fail "interrupted run: exit $rc"
    grep -q "error: interrupted (SIGINT) at " "$SCRATCH/int_run.err" || fail "run: $(tail -1 "$SCRATCH/int_run.err")"
    tree_md5 "$SCRATCH/int_out" > "$SCRATCH/int_after.txt"
    diff "$SCRATCH/int_before.txt" "$SCRATCH/int_after.txt" || fail "the interrupted run changed the earlier results"
    rm -rf "$SCRATCH/int_sim" "$SCRATCH/int_twin"
    ;;
  *) fail "unknown mode $MODE" ;;
esac
