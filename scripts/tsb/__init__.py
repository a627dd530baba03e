"""Batch tooling of the_sean_bench: sweeps (local and Slurm), merging, the paper's tables, plots.

Debian's /usr/bin/python3 with python3-numpy, python3-yaml and python3-matplotlib only.
Modules:
  paper    -- the numbers THE-SEAN prints (Tables I-IV), copied verbatim
  catalog  -- the paper's sequences (from configs/sequences) and the method variants we run
  tum      -- TUM trajectories, evo-exact association, Umeyama SE(3) alignment, APE
  csvio    -- the CSV files `the_sean_bench run` writes
  sweep    -- sweep specs -> job lists -> local (GNU parallel / xargs -P) or Slurm execution
  merge    -- run folders -> runs.csv
  tables   -- runs.csv (+ ops.csv, timing.csv) -> Tables I-IV in Markdown and LaTeX, and their checks
  plots    -- trajectories, APE over time, trigger rates vs speed, trigger rasters
"""
