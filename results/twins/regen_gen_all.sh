#!/bin/bash
# Regenerates all 12 full-length twins with the simulator of 67cf0dc (/work/lead5 build) to measure
# the full-set time of issue 4; sequential, --threads 2 each, as /work/tw/full/gen_all.sh did.
B=/work/lead5/build/apps/the_sean_bench
for p in rpg_box rpg_monitor rpg_bin rpg_desk mvsec_indoor_flying1 mvsec_indoor_flying2 mvsec_indoor_flying3 \
         dsec_zurich_city_04a dsec_zurich_city_04b dsec_zurich_city_04c dsec_zurich_city_04d dsec_zurich_city_04e; do
  rm -rf /work/tw/regen/$p
  /usr/bin/time -f "$p wall %e user %U sys %S maxrss_kb %M" $B simulate --preset $p --out /work/tw/regen/$p --threads 2 2>&1 | grep -v "^\[" | tail -1 >> /work/tw/regen/times.txt
  uptime >> /work/tw/regen/load.txt
done
echo done >> /work/tw/regen/times.txt
