#!/bin/bash
# CPU share of SEAN in a whole run, from perf samples (CPU time, not wall): $1 twin, $2 method, $3 name, extra args
tw=$1; m=$2; n=$3; shift 3
perf record -F 499 -o /tmp/sean/perf_$n.data /tmp/sean/tsb_bin2 run $tw --method $m --seed 1 --quiet --out /tmp/sean/perf_$n "$@" > /dev/null 2>&1
perf report -i /tmp/sean/perf_$n.data --no-children --sort sym --stdio 2>/dev/null | grep -E "^ +[0-9]" > /tmp/sean/perf_$n.txt
awk -v n=$n '{p=$1; sub("%","",p); tot+=p; if ($0 ~ /Sean|SeanInputLayout|sean/) s+=p} END{printf "%s: SEAN %.2f %% of %.1f %% samples\n", n, s, tot}' /tmp/sean/perf_$n.txt
