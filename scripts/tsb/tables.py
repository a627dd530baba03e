"""runs.csv (+ each run's ops.csv and timing.csv) -> the paper's Tables I-IV, Markdown and LaTeX.

Every table shows our numbers and, beside them, the paper's (tsb.paper, verbatim). Aggregation:
  - per sequence and variant: mean over seeds; with more than one seed "mean±std" (sample std,
    ddof=1). A metric that is empty in metrics.csv (no APE: too few associated poses) is left out of
    the mean and the cell is marked "*" with the number of seeds it covers;
  - % change (Table II) = 100 (x_THE-SEAN - x_baseline) / x_baseline of the seed means, printed as
    the paper does (down arrow = decrease, "= 0%" when it rounds to 0);
  - Table III per dataset: per seed the mean over the dataset's sequences, then mean±std over seeds;
  - Table IV: the aa-the-sean runs; OPs per call = sum ops_total / sum calls over runs (ops.csv),
    proportion = share of the per-call sum; time share = share of the modules' total_ms in
    timing.csv (stages in TIMING_STAGES).
"""

import math
import os
import sys

import numpy as np

from . import catalog, paper
from .csvio import read_ops, read_rows, read_timing, write_text

# timing.csv stages that make up each Table IV module, with their signs: the SEAN training step
# runs inside trigger_decide (its sub-stage sean_train in timing.csv), so its time moves
# from the forward to the back-propagation module. Calls per module: the calls of the first stage
# group in TIMING_CALLS with a stage present (SEAN BP: the training steps; trigger_observe for runs
# without sean_train).
TIMING_STAGES = {"ts": [("ts_render", 1)], "aa": [("aa_render", 1)], "tracking": [("tracking", 1)],
                 "mapping": [("mapping", 1), ("initialization", 1)],
                 "sean_forward": [("trigger_decide", 1), ("sean_train", -1)],
                 "sean_backprop": [("trigger_observe", 1), ("sean_train", 1)]}
TIMING_CALLS = {"ts": [["ts_render"]], "aa": [["aa_render"]], "tracking": [["tracking"]],
                "mapping": [["mapping", "initialization"]], "sean_forward": [["trigger_decide"]],
                "sean_backprop": [["sean_train"], ["trigger_observe"]]}
TABLE_FILES = {"table1": "table1_accuracy", "table1s": "table1s_per_twin_tests", "table2": "table2_trigger_rates",
               "table2b": "table2b_event_count", "table3": "table3_ablation", "table4": "table4_operations"}
# Per-twin comparison (table1s): "worse" = APE RMS mean above (1 + WORSE_MARGIN) x the baseline's, the
# per-twin condition of the SEAN issue; a test is called significant at p < ALPHA.
WORSE_MARGIN = 0.10
ALPHA = 0.05
EVENT_COUNT_PAIRS = [("esvo", "ts-event-count"), ("esvo2", "aa-event-count")]
EVENT_COUNT_HEADERS = {"esvo": "ESVO", "ts-event-count": "TS-EVENT-COUNT", "esvo2": "ESVO2 w/o IMU",
                       "aa-event-count": "AA-EVENT-COUNT"}
METRIC_KEYS = {"ape": "ape_rms_cm", "std": "ape_std_cm", "ttr": "ttr_pct", "mtr": "mtr_pct"}


def warn(msg):
    print("tables: " + msg, file=sys.stderr)


class Stat:
    def __init__(self, values, total):
        v = [x for x in values if x is not None and math.isfinite(x)]
        self.values = v
        self.n = len(v)
        self.total = total
        self.mean = float(np.mean(v)) if v else math.nan
        self.std = float(np.std(v, ddof=1)) if len(v) > 1 else math.nan


class Runs:
    """The ok rows of runs.csv, indexed by (sequence, variant)."""

    def __init__(self, runs_csv):
        self.path = runs_csv
        self.base = os.path.dirname(os.path.abspath(runs_csv))
        self.rows = read_rows(runs_csv, ["job_id", "sequence", "variant", "seed", "status", "run_dir"] +
                              list(METRIC_KEYS.values()))
        self.ok = [r for r in self.rows if r["status"] == "ok"]
        self.by = {}
        for r in self.ok:
            self.by.setdefault((r["sequence"], r["variant"]), []).append(r)
        cat = catalog.load_sequences()
        present = {r["sequence"] for r in self.ok}
        self.sequences = [s for s in cat if s in present] + sorted(present - set(cat))
        self.info = {}
        for s in self.sequences:
            c = cat.get(s, {})
            row = next(r for r in self.ok if r["sequence"] == s)
            ds = c.get("dataset") or row.get("dataset") or ""
            self.info[s] = {"paper_name": c.get("paper_name") or row.get("paper_name") or s,
                            "dataset": catalog.DATASET_LABEL.get(ds, ds.upper() if ds else "other")}
        self.seeds = sorted({int(r["seed"]) for r in self.ok})

    def stat(self, seq, variant, key):
        """Stat over the seeds; its total is the set's number of seeds when the pair ran at all (so a
        seed that failed or did not finish is flagged like one without APE)."""
        rows = self.by.get((seq, variant), [])
        col = METRIC_KEYS.get(key, key)
        return Stat([float(r[col]) if r[col] != "" else math.nan for r in rows],
                    max(len(rows), len(self.seeds)) if rows else 0)

    def seed_value(self, seq, variant, key, seed):
        col = METRIC_KEYS.get(key, key)
        for r in self.by.get((seq, variant), []):
            if int(r["seed"]) == seed and r[col] != "":
                return float(r[col])
        return math.nan

    def run_dirs(self, variant):
        return [os.path.join(self.base, r["run_dir"]) for r in self.ok if r["variant"] == variant]

    def paper_name(self, seq):
        return self.info[seq]["paper_name"]

    def dataset(self, seq):
        return self.info[seq]["dataset"]

    def groups(self):
        """[(dataset label, [sequences])] in paper order."""
        out = []
        for s in self.sequences:
            d = self.dataset(s)
            if out and out[-1][0] == d:
                out[-1][1].append(s)
            else:
                out.append((d, [s]))
        return out


# ----------------------------------------------------------------------------- formatting


def fmt_num(x, decimals=1):
    return "n/a" if x is None or not math.isfinite(x) else "%.*f" % (decimals, x)


def fmt_stat(st, decimals=1, tex=False):
    if st.total == 0:
        return "–" if not tex else "--"
    if st.n == 0:
        return "n/a"
    s = "%.*f" % (decimals, st.mean)
    if st.n > 1:
        s += ("$\\pm$" if tex else "±") + "%.*f" % (decimals, st.std)
    if st.n < st.total:
        s += ("$^{*}$" if tex else "*") + ("\\,(%d/%d)" if tex else " (%d/%d)") % (st.n, st.total)
    return s


def pct_change(x, base):
    if x is None or base is None or not (math.isfinite(x) and math.isfinite(base)) or base == 0:
        return math.nan
    return 100.0 * (x - base) / base


def fmt_change(p, tex=False):
    """The paper's change notation from a signed percent (e.g. -20.4 -> down arrow 20%)."""
    if p is None or not math.isfinite(p):
        return "n/a"
    mag = abs(p)
    r = "%.0f" % mag if mag >= 9.95 else "%.1f" % mag
    if float(r) == 0:
        return "$= 0\\%$" if tex else "= 0%"
    if tex:
        return "$\\%s %s\\%%$" % ("downarrow" if p < 0 else "uparrow", r)
    return "%s%s%%" % ("↓" if p < 0 else "↑", r)


def fmt_paper_change(printed, tex=False):
    v = paper.change_value(printed)
    if printed.startswith("="):
        return "$= 0\\%$" if tex else "= 0%"
    mag = printed.lstrip("+-")
    if tex:
        return "$\\%s %s\\%%$" % ("downarrow" if v < 0 else "uparrow", mag)
    return "%s%s%%" % ("↓" if v < 0 else "↑", mag)


def md_table(header, rows, align=None):
    n = len(header)
    for r in rows:
        if len(r) != n:
            raise ValueError("markdown row with %d cells, header has %d" % (len(r), n))
    align = align or ["l"] * 2 + ["r"] * (n - 2)
    sep = {"l": ":---", "r": "---:", "c": ":---:"}
    esc = lambda c: str(c).replace("|", "\\|")
    lines = ["| " + " | ".join(esc(h) for h in header) + " |",
             "|" + "|".join(sep[a] for a in align) + "|"]
    lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def tex_escape(s):
    return str(s).replace("_", "\\_").replace("%", "\\%").replace("&", "\\&").replace("#", "\\#")


def tex_table(caption, label, colspec, head_lines, body_blocks, notes, star=True):
    env = "table*" if star else "table"
    out = ["\\begin{%s}[t]" % env, "\\centering", "\\caption{%s}" % caption, "\\label{%s}" % label,
           "\\renewcommand\\arraystretch{1.15}", "\\resizebox{\\textwidth}{!}{%",
           "\\begin{tabular}{%s}" % colspec, "\\toprule"]
    out += head_lines
    for i, block in enumerate(body_blocks):
        out.append("\\midrule")
        out += block
    out += ["\\bottomrule", "\\end{tabular}}"]
    if notes:
        out.append("\\\\[2pt]{\\footnotesize " + " ".join(notes) + "}")
    out += ["\\end{%s}" % env, ""]
    return "\n".join(out)


def tex_row(cells):
    return " & ".join(cells) + " \\\\"


# ----------------------------------------------------------------------------- Table I


def table1(runs):
    methods = paper.TABLE1_METHODS
    header = ["Dataset", "Seq.", ""] + ["%s %s" % (paper.TABLE1_HEADERS[m], k) for m in methods
                                        for k in ("RMS", "STD")]
    md_rows, blocks, values = [], [], {}
    for ds, seqs in runs.groups():
        block = []
        for i, s in enumerate(seqs):
            pn = runs.paper_name(s)
            pp = paper.TABLE1.get(pn)
            ours, ours_tex, pap, pap_tex = [], [], [], []
            for m in methods:
                for j, k in enumerate(("ape", "std")):
                    if m == "es-ptam":
                        v = pp["es-ptam"][j] if pp else "-"
                        ours.append(v + "†" if v != "-" else "-")
                        ours_tex.append(v + "$^\\dagger$" if v != "-" else "--")
                    else:
                        st = runs.stat(s, m, k)
                        values[(s, m, k)] = st
                        ours.append(fmt_stat(st))
                        ours_tex.append(fmt_stat(st, tex=True))
                    pv = pp[m][j] if pp else "-"
                    pap.append(pv)
                    pap_tex.append(pv if pv != "-" else "--")
            md_rows.append([ds if i == 0 else "", pn, "ours"] + ours)
            md_rows.append(["", "", "paper"] + pap)
            dcell = "\\multirow{%d}{*}{%s}" % (2 * len(seqs), ds) if i == 0 else ""
            block.append(tex_row([dcell, "\\multirow{2}{*}{%s}" % pn, "ours"] + ours_tex))
            block.append(tex_row(["", "", "\\textit{paper}"] + ["\\textit{%s}" % c for c in pap_tex]))
        blocks.append(block)
    notes_md = ["APE [cm] (SE(3)-aligned, evo-exact) of T_world_left; \"ours\" = this benchmark, "
                "\"paper\" = THE-SEAN's Table I as printed.",
                "† ES-PTAM is not run here: its column holds the paper's published numbers in both rows.",
                "With several seeds: mean±std (sample std) over seeds; * (n/K) = a value for only n of the K "
                "seeds (the others failed, did not finish, or had too few associated poses for an APE)."]
    md = ("### Table I: APE [cm] of THE-SEAN and stereo event VO baselines\n\n" + md_table(header, md_rows)
          + "\n" + "\n".join("- " + n for n in notes_md) + "\n")
    head = [tex_row(["\\multirow{2}{*}{Dataset}", "\\multirow{2}{*}{Seq.}", ""] +
                    ["\\multicolumn{2}{c}{%s}" % paper.TABLE1_HEADERS[m] for m in methods]),
            " ".join("\\cmidrule(lr){%d-%d}" % (4 + 2 * i, 5 + 2 * i) for i in range(len(methods))),
            tex_row(["", "", ""] + ["RMS", "STD"] * len(methods))]
    tex = tex_table("APE [cm] of THE-SEAN and stereo event VO baselines (ours vs.\\ the paper's Table I).",
                    "tab:tsb-accuracy", "lll" + "cc" * 3 + "|" + "cc" * 2, head, blocks,
                    ["$^\\dagger$ES-PTAM: the paper's published numbers (not run here).",
                     "\\textit{paper}: THE-SEAN's Table I as printed.", "$^{*}$(n/K): a value for only n of the K seeds."])
    return md, tex, values


# ----------------------------------------------------------------------------- per-twin tests


def welch(a, b, alternative="two-sided"):
    """Welch's unequal-variance t-test of mean(a) vs mean(b) (scipy.stats.ttest_ind, equal_var=False):
    (t, df, p); p is NaN with fewer than 2 values per side or zero variance on both sides."""
    from scipy import stats
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return math.nan, math.nan, math.nan
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    if va + vb == 0.0:
        return math.nan, math.nan, math.nan
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    r = stats.ttest_ind(a, b, equal_var=False, alternative=alternative)
    return float(r.statistic), float(df), float(r.pvalue)


def fmt_p(p):
    if not math.isfinite(p):
        return "n/a"
    return "<0.001" if p < 0.001 else "%.3f" % p


def per_twin_tests(runs, pairs=None):
    """[(baseline, method, seq, base Stat, method Stat, change %, p two-sided, p worse, verdict)] for the
    sequences where both ran. p two-sided: Welch test of equal APE means; p worse: one-sided Welch test
    of H1 mean(method) > (1 + WORSE_MARGIN) mean(baseline) (baseline seeds scaled by 1 + margin)."""
    out = []
    for b, m in pairs or paper.TABLE2_PAIRS:
        for s in runs.sequences:
            sb, sm = runs.stat(s, b, "ape"), runs.stat(s, m, "ape")
            if sb.n == 0 or sm.n == 0:
                continue
            ch = pct_change(sm.mean, sb.mean)
            _, _, p2 = welch(sm.values, sb.values)
            _, _, pw = welch(sm.values, [(1.0 + WORSE_MARGIN) * x for x in sb.values], alternative="greater")
            worse = math.isfinite(ch) and ch > 100.0 * WORSE_MARGIN
            if worse:
                verdict = "worse > %d %%, %s" % (round(100 * WORSE_MARGIN),
                                                 "significant" if pw < ALPHA else "not significant")
            elif math.isfinite(ch) and ch < 0 and p2 < ALPHA:
                verdict = "better, significant"
            elif math.isfinite(ch) and ch < 0:
                verdict = "better, not significant"
            else:
                verdict = "within %d %%" % round(100 * WORSE_MARGIN)
            out.append((b, m, s, sb, sm, ch, p2, pw, verdict))
    return out


def table1s(runs):
    rows = per_twin_tests(runs)
    header = ["Method", "vs", "Dataset", "Seq.", "baseline APE", "method APE", "change", "p (equal means)",
              "p (worse > %d %%)" % round(100 * WORSE_MARGIN), "verdict"]
    def tex_text(s):  # tex_escape plus the comparison signs as math
        return tex_escape(s).replace("<", "$<$").replace(">", "$>$")

    md_rows, tex_rows = [], []
    for b, m, s, sb, sm, ch, p2, pw, verdict in rows:
        cells = [paper.TABLE2_HEADERS.get(m, m), paper.TABLE2_HEADERS.get(b, b), runs.dataset(s), runs.paper_name(s),
                 fmt_stat(sb), fmt_stat(sm), fmt_change(ch), fmt_p(p2), fmt_p(pw), verdict]
        md_rows.append(cells)
        tex_rows.append(tex_row(cells[:4] + [fmt_stat(sb, tex=True), fmt_stat(sm, tex=True), fmt_change(ch, tex=True),
                                             tex_text(fmt_p(p2)), tex_text(fmt_p(pw)), tex_text(verdict)]))
    counts = {}
    for b, m, s, sb, sm, ch, p2, pw, verdict in rows:
        c = counts.setdefault(m, {"twins": 0, "worse": 0, "worse_sig": 0, "better_sig": 0})
        c["twins"] += 1
        c["worse"] += verdict.startswith("worse")
        c["worse_sig"] += verdict.startswith("worse") and verdict.endswith(", significant")
        c["better_sig"] += verdict == "better, significant"
    summary = ["%s: %d twins, %d worse by > %d %% (%d of them significant at p < %.2f), %d significantly better"
               % (paper.TABLE2_HEADERS.get(m, m), c["twins"], c["worse"], round(100 * WORSE_MARGIN), c["worse_sig"],
                  ALPHA, c["better_sig"]) for m, c in counts.items()]
    notes = ["APE RMS [cm], mean±std over seeds; change = 100 (method - baseline) / baseline of the seed means.",
             "p (equal means): two-sided Welch t-test (unequal variances) of the seeds' APE; p (worse > %d %%): "
             "one-sided Welch t-test of H1: mean(method) > %.2f x mean(baseline) (baseline seeds scaled)."
             % (round(100 * WORSE_MARGIN), 1.0 + WORSE_MARGIN),
             "Significant = p < %.2f. With 3 seeds the tests are weak: a \"not significant\" worse twin may still "
             "be worse; n/a = fewer than 2 seeds with an APE, or no spread on either side." % ALPHA]
    md = ("### Per-twin tests: THE-SEAN against its baseline, APE over seeds\n\n" + md_table(header, md_rows) + "\n"
          + "\n".join("- " + n for n in summary + notes) + "\n")
    tex = tex_table("Per-twin APE of THE-SEAN against its fixed-rate baseline, with Welch t-tests over seeds.",
                    "tab:tsb-per-twin-tests", "llll" + "c" * 6, [tex_row([tex_text(h) for h in header])], [tex_rows],
                    [tex_escape(n) for n in summary], star=True)
    return md, tex, rows


# ----------------------------------------------------------------------------- Table II


def _pair_cells(runs, s, pairs, paper_row, tex):
    """Cells of one sequence for [(baseline, ours)] pairs; returns (ours cells, paper cells, changes)."""
    ours, pap, changes = [], [], {}
    pn = runs.paper_name(s)
    for base, the in pairs:
        for k in ("ape", "ttr", "mtr"):
            st = runs.stat(s, base, k)
            ours.append(fmt_stat(st, tex=tex))
            if paper_row is not None:
                pap.append(paper_row.get(base, {}).get(k, "-") if paper_row else "-")
        for k in ("ape", "ttr", "mtr"):
            st = runs.stat(s, the, k)
            p = pct_change(st.mean, runs.stat(s, base, k).mean)
            changes[(the, k)] = p
            cell = fmt_stat(st, tex=tex)
            ours.append(cell if cell in ("–", "--", "n/a") else "%s (%s)" % (cell, fmt_change(p, tex)))
            if paper_row is not None:
                pv = paper_row.get(the, {}).get(k) if paper_row else None
                pap.append("%s (%s)" % (pv[0], fmt_paper_change(pv[1], tex)) if pv else "-")
    return ours, pap, changes


def table2(runs):
    pairs = paper.TABLE2_PAIRS
    header = ["Dataset", "Seq.", ""] + ["%s %s" % (paper.TABLE2_HEADERS[m], k) for b, t in pairs for m in (b, t)
                                        for k in ("APE", "TTR", "MTR")]
    md_rows, blocks, all_changes, paper_changes = [], [], {}, {}
    for ds, seqs in runs.groups():
        block = []
        for i, s in enumerate(seqs):
            pn = runs.paper_name(s)
            prow = paper.TABLE2.get(pn, {})
            ours, pap, ch = _pair_cells(runs, s, pairs, prow, tex=False)
            ours_t, pap_t, _ = _pair_cells(runs, s, pairs, prow, tex=True)
            for key, p in ch.items():
                all_changes.setdefault(key, []).append(p)
                pv = prow.get(key[0], {}).get(key[1]) if prow else None
                if pv is not None:
                    paper_changes.setdefault(key, []).append(paper.change_value(pv[1]))
            md_rows.append([ds if i == 0 else "", pn, "ours"] + ours)
            md_rows.append(["", "", "paper"] + pap)
            dcell = "\\multirow{%d}{*}{%s}" % (2 * len(seqs), ds) if i == 0 else ""
            block.append(tex_row([dcell, "\\multirow{2}{*}{%s}" % pn, "ours"] + ours_t))
            block.append(tex_row(["", "", "\\textit{paper}"] +
                                 ["\\textit{%s}" % ("--" if c == "-" else c) for c in pap_t]))
        blocks.append(block)
    # Mean change row: ours over the sequences run; the paper's over the same sequences.
    mean_ours, mean_pap, mean_ours_t, mean_pap_t = [], [], [], []
    for b, t in pairs:
        mean_ours += ["", "", ""]
        mean_pap += ["", "", ""]
        mean_ours_t += ["", "", ""]
        mean_pap_t += ["", "", ""]
        for k in ("ape", "ttr", "mtr"):
            v = [x for x in all_changes.get((t, k), []) if math.isfinite(x)]
            m = float(np.mean(v)) if v else math.nan
            mean_ours.append(fmt_change(m))
            mean_ours_t.append(fmt_change(m, tex=True))
            pv = paper_changes.get((t, k), [])
            pm = float(np.mean(pv)) if pv else math.nan
            mean_pap.append(fmt_change(pm))
            mean_pap_t.append(fmt_change(pm, tex=True))
    md_rows.append(["mean", "change", "ours"] + mean_ours)
    md_rows.append(["", "", "paper"] + mean_pap)
    blocks.append([tex_row(["\\multirow{2}{*}{Mean}", "\\multirow{2}{*}{change}", "ours"] + mean_ours_t),
                   tex_row(["", "", "\\textit{paper}"] + mean_pap_t)])
    tm = paper.TABLE2_TEXT_MEAN_CHANGE
    notes_md = ["APE RMS [cm], TTR and MTR [%] (tracking / mapping triggers per 10 ms decision tick); THE-SEAN "
                "cells carry the change against their baseline (TS-THE-SEAN vs ESVO, AA-THE-SEAN vs ESVO2 w/o "
                "IMU) as the paper prints it; \"paper\" = THE-SEAN's Table II as printed.",
                "Mean change: mean of the per-sequence changes over the sequences of this table (paper row: of the "
                "paper's printed changes over the same sequences). The paper's text gives, over all 12 sequences: "
                "TS-THE-SEAN TTR %s%%, MTR %s%%; AA-THE-SEAN TTR %s%%, MTR %s%%."
                % (tm["ts-the-sean"]["ttr"], tm["ts-the-sean"]["mtr"], tm["aa-the-sean"]["ttr"],
                   tm["aa-the-sean"]["mtr"]),
                "With several seeds: mean±std over seeds; the change is that of the seed means."]
    md = ("### Table II: trigger rates of THE-SEAN against the fixed-rate baselines\n\n" + md_table(header, md_rows)
          + "\n" + "\n".join("- " + n for n in notes_md) + "\n")
    head = [tex_row(["\\multirow{2}{*}{Dataset}", "\\multirow{2}{*}{Seq.}", ""] +
                    ["\\multicolumn{3}{c}{%s}" % paper.TABLE2_HEADERS[m] for b, t in pairs for m in (b, t)]),
            " ".join("\\cmidrule(lr){%d-%d}" % (4 + 3 * i, 6 + 3 * i) for i in range(4)),
            tex_row(["", "", ""] + ["APE", "TTR", "MTR"] * 4)]
    tex = tex_table("Trigger rates of THE-SEAN against the fixed-rate baselines (ours vs.\\ the paper's Table II).",
                    "tab:tsb-trigger-rates", "lll" + "ccc" * 2 + "|" + "ccc" * 2, head, blocks,
                    ["APE RMS [cm], TTR and MTR [\\%]; change against the baseline as the paper prints it.",
                     "\\textit{paper}: THE-SEAN's Table II as printed."])
    return md, tex, all_changes


def table2b(runs):
    """Non-learning adaptive baseline (event-count triggers; not in the paper), Table II layout."""
    pairs = EVENT_COUNT_PAIRS
    header = ["Dataset", "Seq."] + ["%s %s" % (EVENT_COUNT_HEADERS[m], k) for b, t in pairs for m in (b, t)
                                    for k in ("APE", "TTR", "MTR")]
    md_rows, blocks = [], []
    for ds, seqs in runs.groups():
        block = []
        for i, s in enumerate(seqs):
            ours, _, _ = _pair_cells(runs, s, pairs, None, tex=False)
            ours_t, _, _ = _pair_cells(runs, s, pairs, None, tex=True)
            md_rows.append([ds if i == 0 else "", runs.paper_name(s)] + ours)
            dcell = "\\multirow{%d}{*}{%s}" % (len(seqs), ds) if i == 0 else ""
            block.append(tex_row([dcell, runs.paper_name(s)] + ours_t))
        blocks.append(block)
    md = ("### Table II-b: non-learning adaptive baseline (event-count triggers, not in the paper)\n\n"
          + md_table(header, md_rows) + "\n- Same layout as Table II; the event-count policies trigger tracking and "
          "mapping once enough events arrived since their last trigger. The paper has no such column.\n")
    head = [tex_row(["\\multirow{2}{*}{Dataset}", "\\multirow{2}{*}{Seq.}"] +
                    ["\\multicolumn{3}{c}{%s}" % EVENT_COUNT_HEADERS[m] for b, t in pairs for m in (b, t)]),
            " ".join("\\cmidrule(lr){%d-%d}" % (3 + 3 * i, 5 + 3 * i) for i in range(4)),
            tex_row(["", ""] + ["APE", "TTR", "MTR"] * 4)]
    tex = tex_table("Non-learning adaptive baseline: event-count triggers (not in the paper).",
                    "tab:tsb-event-count", "ll" + "ccc" * 2 + "|" + "ccc" * 2, head, blocks,
                    ["APE RMS [cm], TTR and MTR [\\%]; change against the fixed-rate baseline."])
    return md, tex


# ----------------------------------------------------------------------------- Table III


def dataset_stat(runs, seqs, variant, key):
    """Per seed the mean over the dataset's sequences, then a Stat over seeds."""
    per_seed = []
    for seed in runs.seeds:
        v = [runs.seed_value(s, variant, key, seed) for s in seqs]
        v = [x for x in v if math.isfinite(x)]
        if v:
            per_seed.append(float(np.mean(v)))
    present = any(runs.by.get((s, variant)) for s in seqs)
    return Stat(per_seed, len(per_seed) if present else 0)


def table3(runs):
    header = ["Dataset", "Mapping SEAN", "Tracking SEAN", "APE", "APE (paper)", "TTR", "TTR (paper)", "MTR",
              "MTR (paper)"]
    md_rows, blocks, values = [], [], {}
    mark = {True: "✓", False: "×"}
    tmark = {True: "\\checkmark", False: "$\\times$"}
    for ds, seqs in runs.groups():
        block = []
        pp = paper.TABLE3.get(ds)
        for i, scope in enumerate(paper.TABLE3_SCOPES):
            variant = catalog.ABLATION_VARIANT[scope]
            m_on, t_on = paper.TABLE3_SWITCHES[scope]
            cells, cells_t = [], []
            for j, k in enumerate(("ape", "ttr", "mtr")):
                st = dataset_stat(runs, seqs, variant, k)
                values[(ds, scope, k)] = st
                pv = pp[scope][j] if pp else "-"
                cells += [fmt_stat(st, decimals=2), pv]
                cells_t += [fmt_stat(st, decimals=2, tex=True), "\\textit{%s}" % (pv if pv != "-" else "--")]
            md_rows.append([ds if i == 0 else "", mark[m_on], mark[t_on]] + cells)
            dcell = "\\multirow{4}{*}{%s (%d)}" % (ds, len(seqs)) if i == 0 else ""
            block.append(tex_row([dcell, tmark[m_on], tmark[t_on]] + cells_t))
        blocks.append(block)
    notes = ["AA-THE-SEAN with the mapping / tracking SEAN on (✓) or replaced by the fixed-rate trigger (×) "
             "(`the_sean_bench run --method aa-the-sean --sean none|map|track|both`; \"both\" is the aa-the-sean "
             "run of Tables I-II).",
             "Per dataset: mean over its sequences run here (%s); with several seeds mean±std over seeds of that "
             "mean. APE RMS [cm], TTR and MTR [%%]. \"(paper)\" = THE-SEAN's Table III as printed (RPG and DSEC "
             "only)." % ", ".join("%s: %s" % (d, " ".join(runs.paper_name(s) for s in ss)) for d, ss in runs.groups())]
    md = ("### Table III: ablation of the mapping and tracking SEAN (AA-THE-SEAN)\n\n" + md_table(
        header, md_rows, ["l", "c", "c"] + ["r"] * 6) + "\n" + "\n".join("- " + n for n in notes) + "\n")
    head = [tex_row(["Dataset", "Mapping SEAN", "Tracking SEAN", "APE", "\\textit{paper}", "TTR", "\\textit{paper}",
                     "MTR", "\\textit{paper}"])]
    tex = tex_table("Ablation of the mapping and tracking SEAN in AA-THE-SEAN (ours vs.\\ the paper's Table III).",
                    "tab:tsb-ablation", "l|c|c|cc|cc|cc", head, blocks,
                    ["Dataset rows: mean over the sequences run (their number in brackets).",
                     "APE RMS [cm], TTR and MTR [\\%]."], star=False)
    return md, tex, values


# ----------------------------------------------------------------------------- Table IV


def fmt_ops_m(x):
    if x is None or not math.isfinite(x):
        return "n/a"
    m = x / 1e6
    return "%.0fM" % m if m >= 10 else ("%.1fM" % m if m >= 1 else "%.2fM" % m)


def table4_data(runs, variant="aa-the-sean"):
    dirs = runs.run_dirs(variant)
    mods = paper.TABLE4_MODULES
    ops_calls = {m: 0.0 for m in mods}
    ops_total = {m: 0.0 for m in mods}
    time_ms = {m: 0.0 for m in mods}
    time_calls = {m: 0.0 for m in mods}
    n_ops = 0
    missing_ops = []
    for d in dirs:
        ops = read_ops(os.path.join(d, "ops.csv"))
        if ops is None:
            missing_ops.append(d)
        else:
            n_ops += 1
            for m in mods:
                if m in ops:
                    ops_calls[m] += ops[m]["calls"]
                    ops_total[m] += ops[m]["ops_total"]
        tpath = os.path.join(d, "timing.csv")
        if os.path.exists(tpath):
            tim = read_timing(tpath)
            for m in mods:
                for stage, sign in TIMING_STAGES[m]:
                    if stage in tim:
                        time_ms[m] += sign * tim[stage]["total_ms"]
                for group in TIMING_CALLS[m]:
                    present = [st for st in group if st in tim]
                    if present:
                        time_calls[m] += sum(tim[st]["calls"] for st in present)
                        break
    per_call = {m: (ops_total[m] / ops_calls[m] if ops_calls[m] > 0 else (0.0 if n_ops else math.nan))
                for m in mods}
    ops_sum = sum(per_call.values()) if n_ops else math.nan
    t_sum = sum(time_ms.values())
    return {"runs": len(dirs), "runs_with_ops": n_ops, "missing_ops": missing_ops, "ops_per_call": per_call,
            "ops_calls": ops_calls, "ops_sum": ops_sum,
            "ops_share": {m: (100.0 * per_call[m] / ops_sum if n_ops and ops_sum > 0 else math.nan) for m in mods},
            "time_ms": time_ms, "time_calls": time_calls, "time_sum_ms": t_sum,
            "time_share": {m: (100.0 * time_ms[m] / t_sum if t_sum > 0 else math.nan) for m in mods},
            "ms_per_call": {m: (time_ms[m] / time_calls[m] if time_calls[m] > 0 else math.nan) for m in mods}}


def table4(runs):
    d = table4_data(runs)
    mods = paper.TABLE4_MODULES
    header = ["", "TS", "AA", "Tracking", "Mapping", "SEAN fwd", "SEAN BP", "SUM"]
    pct = lambda x: fmt_num(x, 1) + "%" if math.isfinite(x) else "n/a"
    rows = [
        ["OPs per call (ours)"] + [fmt_ops_m(d["ops_per_call"][m]) for m in mods] + [fmt_ops_m(d["ops_sum"])],
        ["Proportion (ours)"] + [pct(d["ops_share"][m]) for m in mods] +
        ["100.0%" if d["runs_with_ops"] else "n/a"],
        ["OPs (paper)"] + [paper.TABLE4_OPS_M[m] + "M" if m in paper.TABLE4_OPS_M else "-" for m in mods] +
        [paper.TABLE4_OPS_M["sum"] + "M"],
        ["Proportion (paper)"] + [paper.TABLE4_PROPORTION[m] + "%" if m in paper.TABLE4_PROPORTION else "-"
                                  for m in mods] + [paper.TABLE4_PROPORTION["sum"] + "%"],
        ["Time share (ours, measured)"] + [pct(d["time_share"][m]) for m in mods] +
        ["100.0%" if d["time_sum_ms"] > 0 else "n/a"],
        ["Time per call [ms] (ours)"] + [fmt_num(d["ms_per_call"][m], 3) for m in mods] + [""],
        ["Calls (ours, all runs)"] + ["%d" % d["time_calls"][m] for m in mods] + [""],
    ]
    notes = ["Operations counted by `the_sean_bench run` (ops.csv, per module) over the %d AA-THE-SEAN run(s) of "
             "this set: OPs per call = total OPs / calls; proportion = share of the per-call sum (as the paper's "
             "SUM, which has no SEAN forward column; ours includes it)." % d["runs"],
             "Time share: share of the modules' wall time in timing.csv (TS = ts_render, AA = aa_render, Tracking "
             "= tracking, Mapping = mapping + initialization, SEAN fwd = trigger_decide minus sean_train, SEAN BP = "
             "sean_train (the training steps, which run inside the decision) + trigger_observe (reward and replay); "
             "time per call of SEAN BP is per training step); event reading and updates are not in the sum.",
             "\"(paper)\" = THE-SEAN's Table IV as printed."]
    if not d["runs"]:
        notes.insert(0, "**No AA-THE-SEAN run in this set: nothing to count.**")
    if d["runs"] and d["missing_ops"]:
        msg = ("ops.csv missing in %d of %d AA-THE-SEAN run(s) (this the_sean_bench does not count operations "
               "yet): OPs rows %s" % (len(d["missing_ops"]), d["runs"],
                                     "are n/a" if not d["runs_with_ops"] else "cover only the others"))
        notes.insert(0, "**" + msg + ".**")
        warn(msg)
    md = ("### Table IV: operations and proportions per module of AA-THE-SEAN\n\n" +
          md_table(header, rows, ["l"] + ["r"] * 7) + "\n" + "\n".join("- " + n for n in notes) + "\n")
    tex_rows = []
    for r in rows:
        cells = [tex_escape(r[0])] + [tex_escape(c) for c in r[1:]]
        if "(paper)" in r[0]:
            cells = ["\\textit{%s}" % c for c in cells]
        tex_rows.append(tex_row(cells))
    head = [tex_row(["\\multirow{2}{*}{Module}", "\\multicolumn{4}{c|}{ESVO2 w/o IMU}",
                     "\\multicolumn{2}{c|}{\\textbf{SEAN}}", "AA-THE-SEAN"]),
            "\\cmidrule(lr){2-5} \\cmidrule(lr){6-7} \\cmidrule(lr){8-8}",
            tex_row(["", "TS", "AA", "Tracking", "Mapping", "fwd", "\\textbf{BP}", "SUM"])]
    tex_notes = ["OPs per call from ops.csv, time share from timing.csv (AA-THE-SEAN runs);",
                 "\\textit{paper}: THE-SEAN's Table IV as printed."]
    if d["runs"] and d["missing_ops"]:
        tex_notes.insert(0, tex_escape(msg) + ".")
    tex = tex_table("Operations and proportions per module of AA-THE-SEAN (ours vs.\\ the paper's Table IV).",
                    "tab:tsb-operations", "l|cccc|cc|c", head, [tex_rows], tex_notes, star=False)
    return md, tex, d


# ----------------------------------------------------------------------------- all


def build_all(runs_csv, out_dir, preamble=""):
    """Writes the tables (Markdown + LaTeX, one file each and all together); returns the file paths."""
    runs = Runs(runs_csv)
    if not runs.ok:
        raise ValueError("%s: no finished runs (status ok)" % runs_csv)
    os.makedirs(out_dir, exist_ok=True)
    parts = {}
    parts["table1"] = table1(runs)[:2]
    parts["table1s"] = table1s(runs)[:2]
    parts["table2"] = table2(runs)[:2]
    parts["table2b"] = table2b(runs)
    parts["table3"] = table3(runs)[:2]
    parts["table4"] = table4(runs)[:2]
    files = []
    for key, (md, tex) in parts.items():
        for ext, text in (("md", md), ("tex", tex)):
            p = os.path.join(out_dir, "%s.%s" % (TABLE_FILES[key], ext))
            write_text(p, text)
            files.append(p)
    n_fail = len([r for r in runs.rows if r["status"] != "ok"])
    head = ("# THE-SEAN tables regenerated by the_sean_bench\n\n%s"
            "%d finished runs (%d sequences, seeds %s)%s; from `%s`.\n\n"
            % (preamble, len(runs.ok), len(runs.sequences), ",".join(map(str, runs.seeds)),
               "; %d unfinished/failed runs left out" % n_fail if n_fail else "", os.path.basename(runs_csv)))
    write_text(os.path.join(out_dir, "tables.md"), head + "\n".join(md for md, _ in parts.values()))
    doc = ["\\documentclass{article}", "\\usepackage[margin=1.5cm,landscape]{geometry}", "\\usepackage{booktabs}",
           "\\usepackage{multirow}", "\\usepackage{amssymb}", "\\usepackage{graphicx}", "\\begin{document}"]
    doc += [tex for _, tex in parts.values()] + ["\\end{document}", ""]
    write_text(os.path.join(out_dir, "tables.tex"), "\n".join(doc))
    files += [os.path.join(out_dir, "tables.md"), os.path.join(out_dir, "tables.tex")]
    return files


def summary_text(runs_csv):
    """A small plain-text Table II of whatever runs.csv holds (any sequence, e.g. the demo twin):
    APE RMS/STD, TTR, MTR per variant, THE-SEAN and event-count variants with their % change against
    the fixed-rate baseline of the same estimator."""
    runs = Runs(runs_csv)
    base_of = {"ts-the-sean": "esvo", "ts-event-count": "esvo", "aa-the-sean": "esvo2", "aa-event-count": "esvo2",
               "aa-the-sean-sean-none": "esvo2", "aa-the-sean-sean-map": "esvo2", "aa-the-sean-sean-track": "esvo2"}
    variants = sorted({r["variant"] for r in runs.ok},
                      key=lambda v: list(catalog.VARIANTS).index(v) if v in catalog.VARIANTS else 99)
    lines = []
    for s in runs.sequences:
        lines.append("%s (%d seed%s)" % (s, len(runs.seeds), "" if len(runs.seeds) == 1 else "s"))
        lines.append("  %-24s %16s %16s %20s %20s" % ("method", "APE RMS [cm]", "APE STD [cm]", "TTR [%]", "MTR [%]"))
        for v in variants:
            if not runs.by.get((s, v)):
                continue
            cells = []
            for k in ("ape", "std", "ttr", "mtr"):
                st = runs.stat(s, v, k)
                c = fmt_stat(st)
                b = base_of.get(v)
                if b and k != "std" and runs.by.get((s, b)) and c not in ("n/a", "–"):
                    c += " (%s)" % fmt_change(pct_change(st.mean, runs.stat(s, b, k).mean))
                cells.append(c)
            lines.append("  %-24s %16s %16s %20s %20s" % tuple([v] + cells))
    return "\n".join(lines) + "\n"
