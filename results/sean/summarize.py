#!/usr/bin/python3
"""Tables of results/sean/README.md from sweep folders (runs/<id>/{job.yaml,metrics.csv,timing.csv,decisions.csv}).

  summarize.py DIR[=SUFFIX] [...]     Markdown to stdout; SUFFIX is appended to the SEAN variants' names

Per sequence and variant: mean +- sample std over seeds of APE RMS [cm], TTR [%], MTR [%]; the %
change of the means against the variant's fixed-rate baseline (ts-* vs esvo, aa-* vs esvo2); the
SEAN time share = (trigger_decide + trigger_observe) / wall time of the run (timing.csv; both under
the same machine load), and the mean epsilon of the map agent over the run (decisions.csv).
"""
import csv, glob, math, os, sys
import yaml


def mean_std(xs):
    xs = [x for x in xs if x is not None and not math.isnan(x)]
    if not xs:
        return float("nan"), float("nan"), 0
    m = sum(xs) / len(xs)
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, s, len(xs)


def load(dirs):
    rows = []
    for arg in dirs:
        d, _, suffix = arg.partition("=")
        for run in sorted(glob.glob(os.path.join(d, "runs", "*"))):
            mpath = os.path.join(run, "metrics.csv")
            if not os.path.exists(mpath):
                continue
            job = yaml.safe_load(open(os.path.join(run, "job.yaml")))
            m = next(csv.DictReader(open(mpath)))
            t = {r["stage"]: float(r["total_ms"]) for r in csv.DictReader(open(os.path.join(run, "timing.csv")))}
            sean_ms = t.get("trigger_decide", 0.0) + t.get("trigger_observe", 0.0)
            eps = []
            with open(os.path.join(run, "decisions.csv")) as fh:
                for r in csv.DictReader(fh):
                    if r.get("eps_map"):
                        eps.append(float(r["eps_map"]))
            var = job["variant"]
            if suffix and "sean" in var:
                var += suffix
            rows.append(dict(seq=job["sequence"], var=var, seed=job["seed"],
                             ape=float(m["ape_rms_cm"]) if m["ape_rms_cm"] else float("nan"),
                             ttr=float(m["ttr_pct"]), mtr=float(m["mtr_pct"]),
                             share=100.0 * sean_ms / (1000.0 * float(m["wall_s"])),
                             eps=sum(eps) / len(eps) if eps else float("nan")))
    return rows


def baseline(var):
    return "esvo2" if var.startswith("aa-") or var == "esvo2" else "esvo"


def main():
    rows = load(sys.argv[1:])
    seqs = sorted({r["seq"] for r in rows})
    order = ["esvo", "ts-the-sean", "ts-event-count", "esvo2", "aa-the-sean", "aa-the-sean-map",
             "aa-the-sean-track", "aa-the-sean-none", "aa-event-count"]
    base = lambda v: v.split(" ")[0]
    vars_ = sorted({r["var"] for r in rows}, key=lambda v: (order.index(base(v)) if base(v) in order else 99, v))
    print("| sequence | method | n | APE RMS [cm] | dAPE | TTR [%] | dTTR | MTR [%] | dMTR | SEAN time share [%] | mean eps_map |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    avg = {}
    for s in seqs:
        stat = {}
        for v in vars_:
            rs = [r for r in rows if r["seq"] == s and r["var"] == v]
            if rs:
                stat[v] = {k: mean_std([r[k] for r in rs]) for k in ("ape", "ttr", "mtr", "share", "eps")}
        for v in vars_:
            if v not in stat:
                continue
            st = stat[v]
            b = stat.get(baseline(v))
            def ch(k):
                if b is None or v == baseline(v) or not b[k][0]:
                    return ""
                c = 100.0 * (st[k][0] - b[k][0]) / b[k][0]
                avg.setdefault(v, {}).setdefault(k, []).append(c)
                return f"{c:+.1f} %"
            f = lambda k, p=2: f"{st[k][0]:.{p}f} ± {st[k][1]:.{p}f}"
            eps = "" if math.isnan(st["eps"][0]) else f"{st['eps'][0]:.2f}"
            share = "" if v in ("esvo", "esvo2") or "event-count" in v else f"{st['share'][0]:.2f}"
            print(f"| {s} | {v} | {st['ape'][2]} | {f('ape')} | {ch('ape')} | {f('ttr', 1)} | {ch('ttr')} | "
                  f"{f('mtr', 1)} | {ch('mtr')} | {share} | {eps} |")
    print()
    print("| method | vs | mean dAPE | mean dTTR | mean dMTR | sequences |")
    print("|---|---|---|---|---|---|")
    for v, d in avg.items():
        n = len(d.get("ttr", []))
        g = lambda k: f"{sum(d[k]) / len(d[k]):+.1f} %" if d.get(k) else ""
        print(f"| {v} | {baseline(v)} | {g('ape')} | {g('ttr')} | {g('mtr')} | {n} |")


if __name__ == "__main__":
    main()
