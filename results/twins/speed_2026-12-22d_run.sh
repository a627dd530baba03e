#!/bin/bash
# speed_2026-12-22c_run.sh with /work/bin_s22 (Release build of a142030) into /work/tw/speed27
# (one full twin at a time, --threads 1; output speed_2026-12-22d_times.txt = /work/tw/speed27/times.txt).
mkdir -p /work/tw/speed27
sed -e 's#/work/tw/speed26#/work/tw/speed27#g' -e 's#/work/bin_pf1#/work/bin_s22#' "$(dirname "$0")/speed_2026-12-22c_run.sh" | bash
