#!/usr/bin/python3
"""Plots of one `the_sean_bench run` folder, or of a whole table set.

  plot_run.py RUN_DIR [--out DIR] [--gt FILE] [--window S]
      RUN_DIR/plots/{trajectory,ape_time,rates_speed,raster}.{png,svg}: the estimate SE(3)-aligned to
      the ground truth (Umeyama, as evo; paper Fig. 5a/b), APE over time, MTR/TTR in a sliding window
      against the camera speed from the ground truth (Fig. 5c), the trigger raster.
      Ground truth: RUN_DIR/groundtruth.txt, else job.yaml's gt, else the twin's groundtruth.txt.
  plot_run.py --set RESULTS_DIR [--window S]
      RESULTS_DIR/plots/<sequence>/...: the same per sequence for all methods of the set (runs.csv).
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from tsb import plots  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", nargs="?")
    ap.add_argument("--set", dest="set_dir", help="a table set folder (with runs.csv)")
    ap.add_argument("--out", help="output folder (default RUN_DIR/plots)")
    ap.add_argument("--gt", help="ground truth TUM file (T_world_left)")
    ap.add_argument("--window", type=float, default=1.0, help="sliding window of TTR/MTR [s] (default 1)")
    a = ap.parse_args()
    try:
        if a.set_dir:
            files = plots.plot_set(a.set_dir, a.out, a.window)
        elif a.run_dir:
            if not os.path.isfile(os.path.join(a.run_dir, "decisions.csv")):
                print("plot_run.py: %s has no decisions.csv (not a finished run folder)" % a.run_dir, file=sys.stderr)
                return 2
            r = plots.RunData(a.run_dir, gt_path=a.gt)
            out = a.out or os.path.join(a.run_dir, "plots")
            title = "%s on %s" % (r.label, r.job.get("sequence", os.path.basename(os.path.abspath(a.run_dir))))
            files = []
            files += plots.plot_trajectories([r], os.path.join(out, "trajectory"), title)
            files += plots.plot_ape_time([r], os.path.join(out, "ape_time"), title)
            files += plots.plot_rates_speed([r], os.path.join(out, "rates_speed"), title, a.window)
            files += plots.plot_raster([r], os.path.join(out, "raster"), title)
            for n in r.notes:
                print("plot_run.py: note: %s" % n, file=sys.stderr)
        else:
            ap.error("give RUN_DIR or --set RESULTS_DIR")
    except (OSError, ValueError) as e:
        print("plot_run.py: error: %s" % e, file=sys.stderr)
        return 2
    where = a.out or (os.path.join(a.set_dir, "plots") if a.set_dir else os.path.join(a.run_dir, "plots"))
    print("wrote %d files to %s" % (len(files), where))
    return 0


if __name__ == "__main__":
    sys.exit(main())
