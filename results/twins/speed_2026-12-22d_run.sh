#!/bin/bash
# /work/bin_s22: Release build of a142030 (copy of build/apps/the_sean_bench)
cd /work/tw/speed27
for p in rpg_box mvsec_indoor_flying1 dsec_zurich_city_04b dsec_zurich_city_04e dsec_zurich_city_04a dsec_zurich_city_04c dsec_zurich_city_04d; do
  rm -rf $p
  /usr/bin/time -o $p.time -f "%U %S %e %M" /work/bin_s22 simulate --preset $p --threads 1 --out /work/tw/speed27/$p > $p.out 2> $p.err
  ev=$(grep -o "done  [0-9]* + [0-9]* events" $p.err | awk '{print $2+$4}')
  echo "$p events $ev user_s $(cut -d' ' -f1 $p.time) sys_s $(cut -d' ' -f2 $p.time) wall_s $(cut -d' ' -f3 $p.time) maxrss_kb $(cut -d' ' -f4 $p.time) $(date +%T)" >> times.txt
  rm -rf $p
done
echo done >> times.txt
