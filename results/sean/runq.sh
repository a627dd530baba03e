#!/bin/bash
# Sequential run queue: each line of $1 = "twin method seed tag [--set k=v ...]"; outputs in results/sean/tune2/<tag>__<twin>__s<seed>
B=${TSB_BIN:-/work/main/build-sean/apps/the_sean_bench}
OUT=${OUT:-/work/main/results/sean/tune2}
while read -r twin method seed tag rest; do
  [ -z "$twin" ] && continue; [[ "$twin" == \#* ]] && continue
  d=$OUT/${method}-${tag}__$(basename $twin)__s$seed
  [ -f $d/metrics.csv ] && continue
  /usr/bin/time -f "%U %S %e" -o /tmp/sean_time.txt $B run $twin --method $method --seed $seed --quiet --out $d $rest > $d.log 2>&1
  echo "$method-$tag $(basename $twin) s$seed $(tail -1 $d/metrics.csv | cut -d, -f3,5,6,10) cpu $(cat /tmp/sean_time.txt)"
done < $1
