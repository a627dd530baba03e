#!/bin/bash
# One simulate process at a time, --threads 1, binary of c2797e1; then identity against /work/tw/full.
B=/work/bin_c2797e1
O=/work/tw/speed23
for p in dsec_zurich_city_04e dsec_zurich_city_04b rpg_box mvsec_indoor_flying1 dsec_zurich_city_04a dsec_zurich_city_04c dsec_zurich_city_04d; do
  rm -rf $O/$p
  /usr/bin/time -f "$p user %U sys %S wall %e maxrss_kb %M" -a -o $O/times_c2797e1.txt \
    $B simulate --preset $p --threads 1 --out $O/$p > $O/$p.log 2>&1
  date -u +"%F %T $p done" >> $O/times_c2797e1.txt
done
for p in dsec_zurich_city_04e dsec_zurich_city_04b rpg_box mvsec_indoor_flying1 dsec_zurich_city_04a dsec_zurich_city_04c dsec_zurich_city_04d; do
  ok=1
  for f in $(cd /work/tw/full/$p && find . -name "*.h5" -o -name "*.hdf5"); do
    h5diff -q /work/tw/full/$p/$f $O/$p/$f > /dev/null 2>&1 || { ok=0; echo "$p $f DIFFERS"; }
  done
  for f in $(cd /work/tw/full/$p && find . -name "*.txt"); do
    cmp -s /work/tw/full/$p/$f $O/$p/$f || { ok=0; echo "$p $f DIFFERS"; }
  done
  echo "$p identical=$ok"
done >> $O/identity_c2797e1.txt
