#!/usr/bin/python3
"""results/twins-r4/runs.csv: the round-4 presets (results/sean/tune4: AA cell_px 32, TS unchanged)
next to their fixed-rate baselines.

  esvo, esvo2              <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean              <- ts/ (ts-the-sean-final: the twins-final preset, rerun with this binary)
  aa-the-sean              <- aa/ (aa-the-sean-r4: cell_px 32), seeds 0-2
  aa-the-sean-sean-map/track <- ablation/ (seed 0, cell_px 32)
  (aa16/: the twins-final AA preset (cell_px 16) rerun with this binary, for the cost comparison;
   not in runs.csv)
  aa-the-sean-sean-none    <- the esvo2 rows (`--method aa-the-sean --sean none` gives a trajectory
                              byte-identical to esvo2's: checked on rpg_desk seed 0)

run_dir is rewritten relative to this folder, so `scripts/sweep.py tables|plots results/twins-r4`
read every run's ops.csv / timing.csv / decisions.csv where it is.
Usage: /usr/bin/python3 -B results/twins-r4/combine.py
"""
import csv
import os

here = os.path.dirname(os.path.abspath(__file__))
sources = [("../twins-full-head", {"esvo": "esvo", "esvo2": "esvo2"}),
           ("../twins-full-cd", {"esvo": "esvo", "esvo2": "esvo2"}),
           ("ts", {"ts-the-sean-final": "ts-the-sean"}),
           ("aa", {"aa-the-sean-r4": "aa-the-sean"}),
           ("ablation", {"aa-the-sean-r4-sean-map": "aa-the-sean-sean-map",
                         "aa-the-sean-r4-sean-track": "aa-the-sean-sean-track"})]
rows, header = [], None
for sub, rename in sources:
    with open(os.path.join(here, sub, "runs.csv")) as f:
        r = csv.DictReader(f)
        header = header or r.fieldnames
        for row in r:
            if row["variant"] not in rename:
                continue
            row = dict(row)
            row["variant"] = rename[row["variant"]]
            row["run_dir"] = os.path.join(sub, row["run_dir"])
            row["job_id"] = "%s__%s__s%s" % (row["sequence"], row["variant"], row["seed"])
            rows.append(row)
            if row["variant"] == "esvo2":
                alias = dict(row, variant="aa-the-sean-sean-none", method="aa-the-sean", sean="none")
                alias["job_id"] = "%s__%s__s%s" % (row["sequence"], alias["variant"], row["seed"])
                rows.append(alias)
with open(os.path.join(here, "runs.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=header)
    w.writeheader()
    w.writerows(rows)
print("%d rows -> %s" % (len(rows), os.path.join(here, "runs.csv")))
