B=/work/ci-check/build/apps/the_sean_bench
for s in rpg_monitor rpg_desk; do
  for o in none map-poses track-init; do
    if [ $o = none ]; then $B run /work/tw/full/$s --method esvo --seed 0 --threads 1 --quiet --out ${s}_$o > ${s}_$o.log 2>&1
    else $B run /work/tw/full/$s --method esvo --seed 0 --threads 1 --quiet --oracle $o --out ${s}_$o > ${s}_$o.log 2>&1; fi
  done
done
