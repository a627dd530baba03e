#!/usr/bin/python3
"""Share of maps forced by trigger.sean.max_idle_ticks_map: a map decided right after >= K idle
decision ticks (K = the rule's limit) while initialised. Usage: forced.py K RUN_DIR...  Prints per
variant (run folder name without __s<seed>) maps, forced maps and their share."""
import collections, csv, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "scripts"))
from tsb.plots import forced_maps  # noqa: E402

k = int(sys.argv[1])
tot = collections.defaultdict(lambda: [0, 0])
for d in sys.argv[2:]:
    var = os.path.basename(d.rstrip("/")).rsplit("__s", 1)[0].split("__", 1)[1]
    rows = list(csv.DictReader(open(os.path.join(d, "decisions.csv"))))
    init, a_map = [r["initialized"] for r in rows], [r["a_map"] for r in rows]
    tot[var][0] += sum(1 for i, a in zip(init, a_map) if i == "1" and a == "1")
    tot[var][1] += sum(forced_maps(init, a_map, k))
for v, (m, f) in sorted(tot.items()):
    print("%-24s maps %6d  forced %5d  (%.1f %%)" % (v, m, f, 100.0 * f / max(m, 1)))
