#!/usr/bin/python3
"""Checks a regenerated table set: every table is there, well formed, and consistent with runs.csv.

  check_tables.py RESULTS_DIR [--require-ops]

Recomputes what the tables must show from runs.csv and the run folders with its own (deliberately
simple) code, not with tsb.tables, and compares with the numbers printed in the Markdown tables:
  - runs.csv: every row with status ok has a metrics.csv in its run folder with the same numbers;
    every run folder with metrics.csv is an ok row;
  - Table I: ESVO / ESVO2 / TS-THE-SEAN / AA-THE-SEAN APE RMS and STD (mean over seeds) per sequence;
  - per-twin tests: means, change, Welch t-test p-values (t and df by the Welch-Satterthwaite formula
    here, p from the t distribution) and the verdict of every THE-SEAN / baseline pair;
  - Table II: APE/TTR/MTR per sequence of the four methods and the printed % change;
  - Table II-b: the event-count baselines;
  - Table III: per dataset the ablation rows (mean over sequences, then over seeds);
  - Table IV: time shares from the aa-the-sean runs' timing.csv, OPs per call from ops.csv;
  - LaTeX: environments and braces balance, each tabular row has as many cells as its column spec.
Exit 0 if all checks pass, 1 otherwise (each failure printed).
"""

import argparse
import csv
import math
import os
import re
import statistics
import sys

FILES = ["table1_accuracy", "table1s_per_twin_tests", "table2_trigger_rates", "table2b_event_count", "table3_ablation", "table4_operations"]
DATASET = {"rpg": "RPG", "mvsec": "MVSEC", "dsec": "DSEC"}
ABLATION = {("×", "×"): "aa-the-sean-sean-none", ("✓", "×"): "aa-the-sean-sean-map",
            ("×", "✓"): "aa-the-sean-sean-track", ("✓", "✓"): "aa-the-sean"}
# timing.csv stages and signs per Table IV module: the SEAN training step (sean_train) runs inside
# trigger_decide and belongs to SEAN BP.
STAGES = {"TS": [("ts_render", 1)], "AA": [("aa_render", 1)], "Tracking": [("tracking", 1)],
          "Mapping": [("mapping", 1), ("initialization", 1)],
          "SEAN fwd": [("trigger_decide", 1), ("sean_train", -1)], "SEAN BP": [("trigger_observe", 1), ("sean_train", 1)]}

failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL " + msg)


def parse_md_tables(path):
    """List of (header, rows) of the Markdown tables of a file; checks their shape."""
    tables, cur = [], None
    for ln, line in enumerate(open(path, encoding="utf-8"), 1):
        s = line.rstrip("\n")
        if s.startswith("|"):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", s.strip())[1:-1]]
            if cur is None:
                cur = {"header": cells, "rows": [], "sep": None, "line": ln}
            elif cur["sep"] is None:
                cur["sep"] = cells
                if len(cells) != len(cur["header"]) or not all(re.fullmatch(r":?-{3,}:?", c) for c in cells):
                    fail("%s:%d: bad separator row" % (path, ln))
            else:
                if len(cells) != len(cur["header"]):
                    fail("%s:%d: %d cells, header has %d" % (path, ln, len(cells), len(cur["header"])))
                cur["rows"].append(cells)
        elif cur is not None:
            tables.append((cur["header"], cur["rows"]))
            cur = None
    if cur is not None:
        tables.append((cur["header"], cur["rows"]))
    return tables


def check_tex(path):
    text = open(path, encoding="utf-8").read()
    stack = []
    for m in re.finditer(r"\\(begin|end)\{([^}]*)\}", text):
        if m.group(1) == "begin":
            stack.append(m.group(2))
        elif not stack or stack.pop() != m.group(2):
            fail("%s: \\end{%s} does not close the open environment" % (path, m.group(2)))
    if stack:
        fail("%s: unclosed environment(s) %s" % (path, stack))
    depth = 0
    for i, ch in enumerate(text):
        if ch in "{}" and (i == 0 or text[i - 1] != "\\"):
            depth += 1 if ch == "{" else -1
            if depth < 0:
                fail("%s: unbalanced '}' at offset %d" % (path, i))
                break
    if depth > 0:
        fail("%s: %d unclosed '{'" % (path, depth))
    for m in re.finditer(r"\\begin\{tabular\}\{([^}]*)\}(.*?)\\end\{tabular\}", text, re.S):
        ncol = len(re.findall(r"[lcr]", m.group(1)))
        body = m.group(2)
        for row in body.split("\\\\"):
            row = re.sub(r"\\(toprule|midrule|bottomrule)|\\cmidrule(\([a-z]*\))?\{[^}]*\}", "", row).strip()
            if not row:
                continue
            cells = 1 + len(re.findall(r"(?<!\\)&", row))
            spans = sum(int(k) - 1 for k in re.findall(r"\\multicolumn\{(\d+)\}", row))
            if cells + spans != ncol:
                fail("%s: tabular row with %d columns, spec has %d: %s" % (path, cells + spans, ncol, row[:80]))


def first_number(cell):
    m = re.match(r"\s*(-?\d+(?:\.\d+)?)", cell)
    return float(m.group(1)) if m else None


def change_of(cell):
    """Signed percent of a '(↓20%)' / '(↑2%)' / '(= 0%)' suffix."""
    m = re.search(r"\((↓|↑|= )\s*([\d.]+)%\)", cell)
    if not m:
        return None
    v = float(m.group(2))
    return -v if m.group(1) == "↓" else v


def close(printed, value, decimals):
    return abs(printed - value) <= 0.5 * 10 ** (-decimals) + 1e-6


def mean(v):
    v = [x for x in v if x is not None and math.isfinite(x)]
    return sum(v) / len(v) if v else math.nan


def welch_p(a, b, one_sided):
    """p of Welch's t-test of mean(a) vs mean(b) (one-sided: H1 mean(a) > mean(b)), NaN if undefined."""
    from scipy import stats
    if len(a) < 2 or len(b) < 2:
        return math.nan
    va, vb = statistics.variance(a) / len(a), statistics.variance(b) / len(b)
    if va + vb == 0:
        return math.nan
    t = (statistics.fmean(a) - statistics.fmean(b)) / math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return float(stats.t.sf(t, df)) if one_sided else float(2 * stats.t.sf(abs(t), df))


def check_per_twin(path, val, by_paper, seqs):
    tabs = parse_md_tables(path)
    if len(tabs) != 1:
        fail("%s: %d tables, want 1" % (path, len(tabs)))
        return
    hdr, rws = tabs[0]
    names = {"TS-THE-SEAN": "ts-the-sean", "AA-THE-SEAN": "aa-the-sean", "ESVO": "esvo", "ESVO2 w/o IMU": "esvo2"}
    want_rows = set()
    for m, b in (("ts-the-sean", "esvo"), ("aa-the-sean", "esvo2")):
        for s in seqs:
            if [x for x in val(s, m, "ape_rms_cm") if math.isfinite(x)] and \
                    [x for x in val(s, b, "ape_rms_cm") if math.isfinite(x)]:
                want_rows.add((m, s))
    got_rows = set()
    for row in rws:
        m, b, seq = names.get(row[0]), names.get(row[1]), by_paper.get(row[3])
        if m is None or b is None or seq is None:
            fail("per-twin tests: unknown row %s" % row[:4])
            continue
        got_rows.add((m, seq))
        vm = [x for x in val(seq, m, "ape_rms_cm") if math.isfinite(x)]
        vb = [x for x in val(seq, b, "ape_rms_cm") if math.isfinite(x)]
        if not vm or not vb:
            fail("per-twin tests %s %s: row without APE on both sides" % (row[0], row[3]))
            continue
        mm, mb = statistics.fmean(vm), statistics.fmean(vb)
        for ci, want in ((4, mb), (5, mm)):
            if first_number(row[ci]) is None or not close(first_number(row[ci]), want, 1):
                fail("per-twin tests %s %s: cell %s, runs.csv mean %.3f" % (row[0], row[3], row[ci], want))
        ch = 100 * (mm - mb) / mb
        c = change_of("(" + row[6] + ")")
        if c is None or abs(c - ch) > (0.5 if abs(ch) >= 9.95 else 0.05) + 1e-6:
            fail("per-twin tests %s %s: change %s, expected %.2f%%" % (row[0], row[3], row[6], ch))
        p2 = welch_p(vm, vb, False)
        pw = welch_p(vm, [1.1 * x for x in vb], True)
        for ci, p in ((7, p2), (8, pw)):
            cell = row[ci]
            if math.isnan(p):
                ok_cell = cell == "n/a"
            elif cell == "<0.001":
                ok_cell = p < 0.001
            else:
                try:
                    ok_cell = abs(float(cell) - p) <= 0.0005 + 1e-9
                except ValueError:
                    ok_cell = False
            if not ok_cell:
                fail("per-twin tests %s %s: p cell %s, expected %.4f" % (row[0], row[3], cell, p))
        if ch > 10:
            verdict = "worse > 10 %%, %s" % ("significant" if pw < 0.05 else "not significant")
        elif ch < 0:
            verdict = "better, %s" % ("significant" if p2 < 0.05 else "not significant")
        else:
            verdict = "within 10 %"
        if row[9] != verdict:
            fail("per-twin tests %s %s: verdict '%s', expected '%s'" % (row[0], row[3], row[9], verdict))
    if got_rows != want_rows:
        fail("per-twin tests: rows %s missing, %s extra" % (sorted(want_rows - got_rows), sorted(got_rows - want_rows)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--require-ops", action="store_true", help="fail when ops.csv is missing (Table IV OPs n/a)")
    a = ap.parse_args()
    res = a.results
    tdir = os.path.join(res, "tables")
    for f in FILES:
        for ext in ("md", "tex"):
            p = os.path.join(tdir, "%s.%s" % (f, ext))
            if not os.path.isfile(p) or os.path.getsize(p) == 0:
                fail("missing or empty %s" % p)
    for f in ("tables.md", "tables.tex"):
        if not os.path.isfile(os.path.join(tdir, f)):
            fail("missing %s" % os.path.join(tdir, f))
    if failures:
        return 1

    # runs.csv against the run folders.
    rows = list(csv.DictReader(open(os.path.join(res, "runs.csv"))))
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        fail("runs.csv has no ok rows")
        return 1
    for r in ok:
        mp = os.path.join(res, r["run_dir"], "metrics.csv")
        if not os.path.isfile(mp):
            fail("%s: status ok but no %s" % (r["job_id"], mp))
            continue
        m = list(csv.DictReader(open(mp)))[0]
        for k in ("ape_rms_cm", "ape_std_cm", "ttr_pct", "mtr_pct", "decisions", "tracks", "maps", "wall_s"):
            if m[k] != r[k]:
                fail("%s: runs.csv %s=%s but metrics.csv has %s" % (r["job_id"], k, r[k], m[k]))
    ok_dirs = {os.path.normpath(os.path.join(res, r["run_dir"])) for r in ok}
    rd = os.path.join(res, "runs")
    for d in sorted(os.listdir(rd)):
        p = os.path.normpath(os.path.join(rd, d))
        if os.path.isfile(os.path.join(p, "metrics.csv")) and p not in ok_dirs:
            fail("%s has metrics.csv but is not an ok row of runs.csv" % p)

    def val(seq, variant, col):
        return [float(r[col]) if r[col] != "" else math.nan for r in ok if r["sequence"] == seq and r["variant"] == variant]

    paper_name = {r["sequence"]: r["paper_name"] or r["sequence"] for r in ok}
    by_paper = {v: k for k, v in paper_name.items()}
    seqs = sorted(paper_name)
    seeds = sorted({int(r["seed"]) for r in ok})

    # Table I.
    (h1, r1), = parse_md_tables(os.path.join(tdir, "table1_accuracy.md"))
    seen = set()
    for row in r1:
        if row[2] != "ours":
            continue
        seq = by_paper.get(row[1])
        if seq is None:
            fail("Table I: row %s is no sequence of runs.csv" % row[1])
            continue
        seen.add(seq)
        for ci, name in enumerate(h1):
            m = re.match(r"(ESVO|ESVO2 w/o IMU|TS-THE-SEAN|AA-THE-SEAN) (RMS|STD)$", name)
            if not m:
                continue
            variant = {"ESVO": "esvo", "ESVO2 w/o IMU": "esvo2", "TS-THE-SEAN": "ts-the-sean",
                       "AA-THE-SEAN": "aa-the-sean"}[m.group(1)]
            col = "ape_rms_cm" if m.group(2) == "RMS" else "ape_std_cm"
            want = mean(val(seq, variant, col))
            got = first_number(row[ci])
            if not val(seq, variant, col):
                if row[ci] not in ("–", "-"):
                    fail("Table I %s %s: no runs but cell '%s'" % (row[1], name, row[ci]))
            elif math.isnan(want):
                if row[ci] != "n/a":
                    fail("Table I %s %s: no APE in any seed but cell '%s'" % (row[1], name, row[ci]))
            elif got is None or not close(got, want, 1):
                fail("Table I %s %s: table %s, runs.csv mean %.3f" % (row[1], name, row[ci], want))
        ep = row[h1.index("ES-PTAM RMS")] if "ES-PTAM RMS" in h1 else ""
        if ep != "-" and not ep.endswith("†"):
            fail("Table I %s: ES-PTAM cell '%s' is not marked as the paper's published number" % (row[1], ep))
    if seen != set(seqs):
        fail("Table I: sequences %s missing" % sorted(set(seqs) - seen))
    if "ES-PTAM RMS" not in h1:
        fail("Table I: no ES-PTAM column")

    # Per-twin tests.
    check_per_twin(os.path.join(tdir, "table1s_per_twin_tests.md"), val, by_paper, seqs)

    # Table II and II-b.
    def check_pairs(path, pairs, label):
        tabs = parse_md_tables(path)
        if not tabs:
            fail("%s: no table" % path)
            return
        hdr, rws = tabs[0]
        seen2 = set()
        for row in rws:
            if "ours" in row[:3] or label == "II-b":
                seq = by_paper.get(row[1])
                if seq is None:
                    if row[0] != "mean":
                        fail("Table %s: row %s is no sequence of runs.csv" % (label, row[1]))
                    continue
                if label != "II-b" and row[2] != "ours":
                    continue
                seen2.add(seq)
                for ci, name in enumerate(hdr):
                    m = re.match(r"(.+) (APE|TTR|MTR)$", name)
                    if not m or m.group(1) not in pairs:
                        continue
                    variant = pairs[m.group(1)]
                    col = {"APE": "ape_rms_cm", "TTR": "ttr_pct", "MTR": "mtr_pct"}[m.group(2)]
                    v = val(seq, variant, col)
                    want = mean(v)
                    got = first_number(row[ci])
                    if not v:
                        continue
                    if math.isnan(want):
                        if not row[ci].startswith("n/a"):
                            fail("Table %s %s %s: expected n/a, got %s" % (label, row[1], name, row[ci]))
                        continue
                    if got is None or not close(got, want, 1):
                        fail("Table %s %s %s: table %s, runs.csv mean %.3f" % (label, row[1], name, row[ci], want))
                    base = BASELINE.get(variant)
                    if base:
                        b = mean(val(seq, base, col))
                        ch = change_of(row[ci])
                        if math.isfinite(b) and b != 0:
                            p = 100 * (want - b) / b
                            if ch is None or abs(ch - p) > (0.5 if abs(p) >= 9.95 else 0.05) + 1e-6:
                                fail("Table %s %s %s: change %s, expected %.2f%%" % (label, row[1], name, row[ci], p))
        if seen2 != set(seqs):
            fail("Table %s: sequences %s missing" % (label, sorted(set(seqs) - seen2)))

    BASELINE = {"ts-the-sean": "esvo", "aa-the-sean": "esvo2", "ts-event-count": "esvo", "aa-event-count": "esvo2"}
    check_pairs(os.path.join(tdir, "table2_trigger_rates.md"),
                {"ESVO": "esvo", "TS-THE-SEAN": "ts-the-sean", "ESVO2 w/o IMU": "esvo2", "AA-THE-SEAN": "aa-the-sean"},
                "II")
    check_pairs(os.path.join(tdir, "table2b_event_count.md"),
                {"ESVO": "esvo", "TS-EVENT-COUNT": "ts-event-count", "ESVO2 w/o IMU": "esvo2",
                 "AA-EVENT-COUNT": "aa-event-count"}, "II-b")

    # Table III.
    (h3, r3), = parse_md_tables(os.path.join(tdir, "table3_ablation.md"))
    ds_of = {r["sequence"]: DATASET.get(r["dataset"], r["dataset"].upper() if r["dataset"] else "other") for r in ok}
    cur = None
    seen3 = set()
    for row in r3:
        cur = row[0] or cur
        variant = ABLATION.get((row[1], row[2]))
        if variant is None:
            fail("Table III: bad switch cells %s %s" % (row[1], row[2]))
            continue
        seen3.add((cur, variant))
        dseqs = [s for s in seqs if ds_of[s] == cur]
        for col, name in (("ape_rms_cm", "APE"), ("ttr_pct", "TTR"), ("mtr_pct", "MTR")):
            per_seed = []
            for sd in seeds:
                v = [float(r[col]) for r in ok if r["sequence"] in dseqs and r["variant"] == variant and
                     int(r["seed"]) == sd and r[col] != ""]
                if v:
                    per_seed.append(sum(v) / len(v))
            ci = h3.index(name)
            got = first_number(row[ci])
            if not per_seed:
                if got is not None:
                    fail("Table III %s %s %s: no runs but %s" % (cur, variant, name, row[ci]))
                continue
            want = sum(per_seed) / len(per_seed)
            if got is None or not close(got, want, 2):
                fail("Table III %s %s %s: table %s, runs.csv %.4f" % (cur, variant, name, row[ci], want))
            if len(per_seed) > 1:
                sd_want = statistics.stdev(per_seed)
                m = re.search(r"±(\d+(?:\.\d+)?)", row[ci])
                if not m or not close(float(m.group(1)), sd_want, 2):
                    fail("Table III %s %s %s: std in %s, expected %.4f" % (cur, variant, name, row[ci], sd_want))
    for ds in set(ds_of.values()):
        for v in ABLATION.values():
            if (ds, v) not in seen3:
                fail("Table III: no row for %s %s" % (ds, v))

    # Table IV.
    (h4, r4), = parse_md_tables(os.path.join(tdir, "table4_operations.md"))
    rowmap = {row[0]: row for row in r4}
    aa = [os.path.join(res, r["run_dir"]) for r in ok if r["variant"] == "aa-the-sean"]
    tot = {k: 0.0 for k in STAGES}
    for d in aa:
        tp = os.path.join(d, "timing.csv")
        if not os.path.exists(tp):
            continue
        for t in csv.DictReader(open(tp)):
            for k, st in STAGES.items():
                for stage, sign in st:
                    if t["stage"] == stage:
                        tot[k] += sign * float(t["total_ms"])
    s = sum(tot.values())
    tr = rowmap.get("Time share (ours, measured)")
    if tr is None:
        fail("Table IV: no time share row")
    elif s > 0:
        for k in STAGES:
            got = first_number(tr[h4.index(k)])
            if got is None or not close(got, 100 * tot[k] / s, 1):
                fail("Table IV time share %s: table %s, timing.csv %.2f%%" % (k, tr[h4.index(k)], 100 * tot[k] / s))
    have_ops = [d for d in aa if os.path.exists(os.path.join(d, "ops.csv"))]
    orow = rowmap.get("OPs per call (ours)")
    if orow is None:
        fail("Table IV: no OPs row")
    elif have_ops:
        calls = {k: 0.0 for k in STAGES}
        ops = {k: 0.0 for k in STAGES}
        key = {"ts": "TS", "aa": "AA", "tracking": "Tracking", "mapping": "Mapping", "sean_forward": "SEAN fwd",
               "sean_backprop": "SEAN BP"}
        for d in have_ops:
            for o in csv.DictReader(open(os.path.join(d, "ops.csv"))):
                if o["module"] in key:
                    calls[key[o["module"]]] += float(o["calls"])
                    ops[key[o["module"]]] += float(o["ops_total"])
        per = {k: ops[k] / calls[k] if calls[k] else 0.0 for k in STAGES}
        tot_ops = sum(per.values())
        prow = rowmap.get("Proportion (ours)")
        for k in STAGES:
            cell = orow[h4.index(k)]
            got = first_number(cell)
            want = per[k] / 1e6
            dec = 0 if want >= 10 else (1 if want >= 1 else 2)
            if got is None or not close(got, want, dec):
                fail("Table IV OPs %s: table %s, ops.csv %.3fM" % (k, cell, want))
            if prow and tot_ops > 0:
                g = first_number(prow[h4.index(k)])
                if g is None or not close(g, 100 * per[k] / tot_ops, 1):
                    fail("Table IV proportion %s: table %s, ops.csv %.2f%%" % (k, prow[h4.index(k)],
                                                                             100 * per[k] / tot_ops))
    else:
        if a.require_ops:
            fail("Table IV: no ops.csv in the aa-the-sean runs (--require-ops)")
        if any(c != "n/a" for c in orow[1:]):
            fail("Table IV: no ops.csv anywhere but OPs cells %s" % orow[1:])
        md = open(os.path.join(tdir, "table4_operations.md"), encoding="utf-8").read()
        if aa and "ops.csv missing" not in md:
            fail("Table IV: ops.csv missing but the table does not say so")
    if rowmap.get("OPs (paper)", [None, ""])[1] != "39M":
        fail("Table IV: paper row does not show the paper's TS 39M")

    for f in FILES:
        check_tex(os.path.join(tdir, f + ".tex"))
    check_tex(os.path.join(tdir, "tables.tex"))
    n_md = len(parse_md_tables(os.path.join(tdir, "tables.md")))
    if n_md != len(FILES):
        fail("tables.md has %d tables, want %d" % (n_md, len(FILES)))
    if failures:
        print("check_tables: %d failure(s)" % len(failures))
        return 1
    print("check_tables: ok (%d runs, %d sequences, %d seed(s); %d tables, Markdown + LaTeX)" % (
        len(ok), len(seqs), len(seeds), len(FILES)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
