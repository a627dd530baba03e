#!/bin/bash
# Independent SEAN tuning twins (2026-12-15): trajectory segments OUTSIDE every reported evaluation
# window (MVSEC, DSEC) and scene/texture/noise seeds different from the reported twins (seed 1).
# RPG GT files are whole windows, so the RPG tuning twins share trajectory with the reported ones
# but not scene, textures or noise.
B=/work/bin_dc4f4ff/the_sean_bench
set -e
g() { n=$1; shift; [ -f $n/twin.yaml ] || /usr/bin/time -f "$n %U+%S CPU s %e wall %M KB" $B simulate --out $n --threads 1 "$@" 2>&1 | grep -v "^\[" | tail -2; }
g rpg_box_s101      --preset rpg_box --seed 101 --start 4 --duration 8
g rpg_monitor_s102  --preset rpg_monitor --seed 102 --start 8 --duration 8
g mvsec1_post_s103  --preset mvsec_indoor_flying1 --seed 103 --start 27 --duration 10
g mvsec3_post_s104  --preset mvsec_indoor_flying3 --seed 104 --start 26 --duration 10
g dsec_a_post_s105  --preset dsec_zurich_city_04a --seed 105 --start 33.2 --duration 6
g dsec_e_post_s106  --preset dsec_zurich_city_04e --seed 106 --start 32 --duration 6
