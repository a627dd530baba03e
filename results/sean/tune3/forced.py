#!/usr/bin/python3
"""Share of maps forced by trigger.sean.max_idle_ticks_map: a map decided right after >= K idle
decision ticks (K = the rule's limit) while initialised. Usage: forced.py K RUN_DIR...  Prints per
variant (run folder name without __s<seed>) maps, forced maps and their share."""
import collections, csv, os, sys

k = int(sys.argv[1])
tot = collections.defaultdict(lambda: [0, 0])
for d in sys.argv[2:]:
    idle = 0
    var = os.path.basename(d.rstrip("/")).rsplit("__s", 1)[0].split("__", 1)[1]
    for r in csv.DictReader(open(os.path.join(d, "decisions.csv"))):
        if r["initialized"] != "1":
            idle = 0
            continue
        if r["a_map"] == "1":
            tot[var][0] += 1
            if idle >= k:
                tot[var][1] += 1
            idle = 0
        else:
            idle += 1
for v, (m, f) in sorted(tot.items()):
    print("%-24s maps %6d  forced %5d  (%.1f %%)" % (v, m, f, 100.0 * f / max(m, 1)))
