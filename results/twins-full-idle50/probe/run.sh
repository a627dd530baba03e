#!/bin/bash
# Optional SEAN safety rule (off in the presets): force a mapping after 50 idle ticks (500 ms,
# 10x the fixed-rate map interval; not tuned). 04a twin, seed 0, same binary as the sweep.
B=/work/lead2/build/apps/the_sean_bench
T=/work/tw/full/dsec_zurich_city_04a
cd "$(dirname "$0")"
for m in aa-the-sean ts-the-sean; do
  $B run $T --method $m --seed 0 --threads 1 --quiet --set trigger.sean.max_idle_ticks_map=50 --out 04a_${m}_idle50 > 04a_${m}_idle50.log 2>&1
done
