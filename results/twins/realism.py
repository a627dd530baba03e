#!/usr/bin/python3
"""Realism table of generated digital twins (results/twins/realism.md).

Usage: realism.py TWIN_ROOT [--bench BIN] [--checks] [--only P1,P2,...]
Reads TWIN_ROOT/<preset>/twin.yaml (the simulator's own statistics), TWIN_ROOT/<preset>.err
(/usr/bin/time line "TIME <preset> wall_s=.. user_s=.. sys_s=.."), the folder size, and with
--checks runs `the_sean_bench info` (event counts as read back by the readers) and
`the_sean_bench eval --align none` of groundtruth.txt against the source trajectory.
Prints markdown tables on stdout.
"""
import os, re, subprocess, sys
import yaml

PRESETS = ["rpg_box", "rpg_monitor", "rpg_bin", "rpg_desk", "mvsec_indoor_flying1", "mvsec_indoor_flying2",
           "mvsec_indoor_flying3", "dsec_zurich_city_04a", "dsec_zurich_city_04b", "dsec_zurich_city_04c",
           "dsec_zurich_city_04d", "dsec_zurich_city_04e"]


def load_stats(path):
    # twin.yaml is large (the scene); parse only the top-level keys we need.
    with open(path) as f:
        text = f.read()
    keep = {}
    for key in ("stats", "simulated", "source", "preset"):
        m = re.search(r"^%s:.*?(?=^\S)" % key, text + "\nend: 0\n", re.M | re.S)
        if m:
            keep.update(yaml.safe_load(m.group(0)))
    return keep


def du(path):
    total = 0
    for r, _, files in os.walk(path):
        for f in files:
            total += os.path.getsize(os.path.join(r, f))
    return total


def main():
    root = sys.argv[1]
    bench = "/work/tw/full/bin/the_sean_bench"
    if "--bench" in sys.argv:
        bench = sys.argv[sys.argv.index("--bench") + 1]
    checks = "--checks" in sys.argv
    only = PRESETS
    if "--only" in sys.argv:
        only = sys.argv[sys.argv.index("--only") + 1].split(",")
    rows, chk = [], []
    for p in [q for q in PRESETS if q in only]:
        d = os.path.join(root, p)
        y = os.path.join(d, "twin.yaml")
        if not os.path.exists(y):
            rows.append("| %s | (not generated) |" % p)
            continue
        s = load_stats(y)
        st = s["stats"]
        dur = float(s["simulated"]["t_end_s"]) - float(s["simulated"]["t_begin_s"])
        tm = {}
        err = os.path.join(root, p + ".err")
        if os.path.exists(err):
            for line in open(err):
                if line.startswith("TIME "):
                    tm = dict(kv.split("=") for kv in line.split()[2:])
        ev = st["left"]["events"] + st["right"]["events"]
        cpu = float(tm.get("user_s", "nan")) + float(tm.get("sys_s", "nan"))
        cams = []
        for c in ("left", "right"):
            r = st[c]["events_per_10ms"]
            cams.append("%d / %d / %d" % (r["median"], r["p95"], r["max"]))
        dp = st["disparity_px"]
        rows.append("| %s | %.2f | %s | %s | %.2f / %.2f | %.1f .. %.1f (p01 %.1f, p99 %.1f) | %.1f M | %.0f MB | %s / %.0f | %.2f |" % (
            p, dur, cams[0], cams[1], st["left"]["mean_rate_evs"] * 1e-6, st["right"]["mean_rate_evs"] * 1e-6,
            dp["min"], dp["max"], dp["p01"], dp["p99"], ev * 1e-6, du(d) * 1e-6, tm.get("wall_s", "?"), cpu,
            ev * 1e-6 / cpu if cpu == cpu else float("nan")))
        if checks:
            info = subprocess.run([bench, "info", d], capture_output=True, text=True).stdout
            got = [int(x) for x in re.findall(r"^(?:left|right)\s+(\d+) events", info, re.M)]
            src = s["source"]["trajectory"]
            ev_out = subprocess.run([bench, "eval", "--ref", os.path.join(d, "groundtruth.txt"), "--est", src,
                                     "--align", "none", "--json"], capture_output=True, text=True).stdout.strip()
            chk.append("| %s | %s | %s | %s | %s |" % (
                p, "%d / %d" % (st["left"]["events"], st["right"]["events"]),
                " / ".join(map(str, got)), "yes" if got == [st["left"]["events"], st["right"]["events"]] else "NO",
                ev_out))
    print("| twin | duration s | left per 10 ms median / p95 / max | right per 10 ms median / p95 / max | "
          "mean Mev/s left / right | GT disparity px (rectified left) | events (both) | disk | wall s / CPU s | "
          "M events per CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    if checks:
        print()
        print("| twin | events written (twin.yaml) | events read back (`info`) | equal | `eval --align none` vs source |")
        print("|---|---|---|---|---|")
        print("\n".join(chk))


if __name__ == "__main__":
    main()
