B=/work/ci-check/build/apps/the_sean_bench
for s in dsec_zurich_city_04e dsec_zurich_city_04a dsec_zurich_city_04d dsec_zurich_city_04c; do
  $B run /work/tw/full/$s --method esvo --seed 0 --threads 2 --quiet --oracle map-poses --out ${s}_map-poses > ${s}_map-poses.log 2>&1
done
