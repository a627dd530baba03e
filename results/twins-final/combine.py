#!/usr/bin/python3
"""results/twins-final/runs.csv: the final-preset THE-SEAN runs next to their fixed-rate baselines.

  esvo, esvo2              <- ../twins-full-head (10 twins) and ../twins-full-cd (04c, 04d), seeds 0-2
  ts-the-sean, aa-the-sean <- ts/ and aa/ (variants ts-the-sean-final / aa-the-sean-final), seeds 0-2
  aa-the-sean-sean-map/track <- ablation/ (seed 0)
  aa-the-sean-sean-none    <- the esvo2 rows (`--method aa-the-sean --sean none` gives a trajectory
                              byte-identical to esvo2's: checked on rpg_desk seed 0)

run_dir is rewritten relative to this folder, so `scripts/sweep.py tables|plots results/twins-final`
read every run's ops.csv / timing.csv / decisions.csv where it is.
Usage: /usr/bin/python3 -B results/twins-final/combine.py
"""
import csv
import os

here = os.path.dirname(os.path.abspath(__file__))
sources = [("../twins-full-head", {"esvo": "esvo", "esvo2": "esvo2"}),
           ("../twins-full-cd", {"esvo": "esvo", "esvo2": "esvo2"}),
           ("ts", {"ts-the-sean-final": "ts-the-sean"}),
           ("aa", {"aa-the-sean-final": "aa-the-sean"}),
           ("ablation", {"aa-the-sean-sean-map": "aa-the-sean-sean-map",
                         "aa-the-sean-sean-track": "aa-the-sean-sean-track"})]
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
