#!/usr/bin/python3
"""Unit tests of scripts/tsb (paper numbers, APE, sweep expansion and runner, tables, plots).

Run: /usr/bin/python3 tests/scripts/test_tsb.py  (ctest: scripts/tsb_unit). Needs ../shared beside
the checkout for the paper and the APE goldens (TSB_SHARED_DIR overrides). The run folders here are
hand-made in the documented formats (tests/scripts/fixtures.py); the binary is not used.
"""

import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import tempfile
import unittest
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts"))
sys.path.insert(0, HERE)

import fixtures  # noqa: E402
from tsb import catalog, merge, paper, sweep, tables, tum  # noqa: E402

SHARED = os.environ.get("TSB_SHARED_DIR", os.path.join(REPO, "..", "shared"))
PAPER_TEX = os.path.join(SHARED, "paper", "THE-SEAN.tex")
GOLDEN = os.path.join(SHARED, "data", "ape_golden")
PY = "/usr/bin/python3"


def tex_rows(label):
    """Data rows (lists of numbers as printed) of the paper's table with \\label{label}."""
    text = open(PAPER_TEX).read()
    end = text.index("\\label{%s}" % label)
    start = text.rfind("\\begin{tabular}", 0, end)
    body = text[start:end]
    rows = {}
    for line in body.split("\\\\"):
        cells = [c.strip() for c in line.split("&")]
        if len(cells) < 4:
            continue
        key = None
        for name in paper.SEQUENCES:
            if re.fullmatch(r"(\\multirow\{\d\}\{\*\}\{\w+\}\s*)?%s" % name, cells[1]) or cells[1] == name:
                key = name
        if key:
            rows[key] = re.findall(r"\d+(?:\.\d+)?|(?<![\w$])-(?![\w$])", "&".join(cells[2:]))
    return rows


class PaperNumbers(unittest.TestCase):
    """tsb.paper against the paper's LaTeX source, cell by cell."""

    @unittest.skipUnless(os.path.exists(PAPER_TEX), "paper source not found at %s" % PAPER_TEX)
    def test_table1_matches_tex(self):
        rows = tex_rows("tab:accuracy comparison")
        self.assertEqual(sorted(rows), sorted(paper.SEQUENCES))
        for seq, got in rows.items():
            want = [v for m in paper.TABLE1_METHODS for v in paper.TABLE1[seq][m]]
            self.assertEqual(got, want, seq)

    @unittest.skipUnless(os.path.exists(PAPER_TEX), "paper source not found at %s" % PAPER_TEX)
    def test_table2_matches_tex(self):
        rows = tex_rows("tab:MTR TTR")
        self.assertEqual(sorted(rows), sorted(paper.SEQUENCES))
        for seq, got in rows.items():
            want = []
            for base, the in paper.TABLE2_PAIRS:
                want += [paper.TABLE2[seq][base][k] for k in ("ape", "ttr", "mtr")]
                for k in ("ape", "ttr", "mtr"):
                    v, ch = paper.TABLE2[seq][the][k]
                    want += [v, ch.lstrip("=+-")]
            self.assertEqual(got, want, seq)

    @unittest.skipUnless(os.path.exists(PAPER_TEX), "paper source not found at %s" % PAPER_TEX)
    def test_table2_arrows_match_tex(self):
        text = open(PAPER_TEX).read()
        body = text[text.index("\\label{tab:accuracy comparison}"):text.index("\\label{tab:MTR TTR}")]
        arrows = re.findall(r"\((==|\$\\(downarrow|uparrow))", body)
        signs = ["=" if a[0] == "==" else ("-" if a[1] == "downarrow" else "+") for a in arrows]
        want = [paper.TABLE2[s][t][k][1][0] if paper.TABLE2[s][t][k][1][0] in "=+" else "-"
                for s in paper.SEQUENCES for _, t in paper.TABLE2_PAIRS for k in ("ape", "ttr", "mtr")]
        self.assertEqual(signs, want)

    @unittest.skipUnless(os.path.exists(PAPER_TEX), "paper source not found at %s" % PAPER_TEX)
    def test_tables3_4_match_tex(self):
        text = open(PAPER_TEX).read()
        body = text[text.rfind("\\begin{tabular}", 0, text.index("\\label{tab:ablation}")):
                    text.index("\\label{tab:ablation}")]
        nums = re.findall(r"&\s*(\d+(?:\.\d+)?)\s*(?=&|\\\\)", body)
        want = [v for ds in ("RPG", "DSEC") for sc in ("none", "map", "track", "both") for v in paper.TABLE3[ds][sc]]
        self.assertEqual(nums, want)
        body = text[text.rfind("\\begin{tabular}", 0, text.index("\\label{tab:cost}")):text.index("\\label{tab:cost}")]
        ops = re.findall(r"(\d+)M", body)
        self.assertEqual(ops, [paper.TABLE4_OPS_M[m] for m in ("ts", "aa", "tracking", "mapping", "sean_backprop",
                                                                  "sum")])
        prop = re.findall(r"(\d+(?:\.\d+)?)\\%", body)
        self.assertEqual(prop, [paper.TABLE4_PROPORTION[m] for m in ("ts", "aa", "tracking", "mapping",
                                                                        "sean_backprop", "sum")])

    def test_table4_sum_and_proportions_are_the_papers(self):
        ops = {k: float(v) for k, v in paper.TABLE4_OPS_M.items()}
        self.assertEqual(sum(v for k, v in ops.items() if k != "sum"), ops["sum"])
        for k in ("ts", "aa", "tracking", "mapping", "sean_backprop"):
            self.assertAlmostEqual(100 * ops[k] / ops["sum"], float(paper.TABLE4_PROPORTION[k]), delta=0.06)

    def test_change_formula_reproduces_papers_printed_changes(self):
        """Our % change of the paper's own values gives the paper's printed change (within the
        rounding of the printed values) for all but the cells listed."""
        off = []
        for s in paper.SEQUENCES:
            for base, the in paper.TABLE2_PAIRS:
                for k in ("ape", "ttr", "mtr"):
                    v, printed = paper.TABLE2[s][the][k]
                    p = tables.pct_change(float(v), float(paper.TABLE2[s][base][k]))
                    if abs(p - paper.change_value(printed)) > 1.6:
                        off.append((s, the, k, round(p, 1), printed))
        # Cells where the paper's printed change does not follow from its own printed values.
        self.assertLessEqual(len(off), 3, off)

    def test_ablation_rpg_none_is_mean_of_esvo2_rpg(self):
        rpg = [float(paper.TABLE2[s]["esvo2"]["ape"]) for s in ("box", "monitor", "bin", "desk")]
        self.assertAlmostEqual(np.mean(rpg), float(paper.TABLE3["RPG"]["none"][0]), delta=0.006)


class Formatting(unittest.TestCase):
    def test_fmt_change(self):
        self.assertEqual(tables.fmt_change(-20.4), "↓20%")
        self.assertEqual(tables.fmt_change(1.94), "↑1.9%")
        self.assertEqual(tables.fmt_change(-9.7), "↓9.7%")
        self.assertEqual(tables.fmt_change(0.02), "= 0%")
        self.assertEqual(tables.fmt_change(math.nan), "n/a")
        self.assertEqual(tables.fmt_change(-41.2, tex=True), "$\\downarrow 41\\%$")
        self.assertEqual(tables.fmt_paper_change("=0"), "= 0%")
        self.assertEqual(tables.fmt_paper_change("+2"), "↑2%")

    def test_fmt_stat(self):
        self.assertEqual(tables.fmt_stat(tables.Stat([4.0], 1)), "4.0")
        self.assertEqual(tables.fmt_stat(tables.Stat([4.0, 5.0, 6.0], 3)), "5.0±1.0")
        self.assertEqual(tables.fmt_stat(tables.Stat([4.0, math.nan], 2)), "4.0* (1/2)")
        self.assertEqual(tables.fmt_stat(tables.Stat([math.nan], 1)), "n/a")
        self.assertEqual(tables.fmt_stat(tables.Stat([], 0)), "–")


class PerTwinTests(unittest.TestCase):
    """tables.welch / per_twin_tests against hand-computed Welch statistics and known verdicts."""

    def test_welch_statistic_and_df_by_hand(self):
        # a, b: means 2.1 / 1.1, sample variances 0.01 each, 3 values: se^2 = 0.01/3 + 0.01/3,
        # t = 1 / sqrt(0.02/3) = 12.247, Welch df = (0.02/3)^2 / (2 (0.01/3)^2 / 2) = 4.
        t, df, p = tables.welch([2.0, 2.1, 2.2], [1.0, 1.1, 1.2])
        self.assertAlmostEqual(t, 1.0 / math.sqrt(0.02 / 3.0), places=9)
        self.assertAlmostEqual(df, 4.0, places=9)
        # Two-sided p for t = 12.25 with 4 dof lies between the tabulated 0.001 (t = 8.610) and
        # 0.0001 (t = 15.544) critical values.
        self.assertTrue(1e-4 < p < 1e-3, p)
        _, _, p1 = tables.welch([2.0, 2.1, 2.2], [1.0, 1.1, 1.2], alternative="greater")
        self.assertAlmostEqual(p1, p / 2.0, places=12)
        _, _, pl = tables.welch([1.0, 1.1, 1.2], [2.0, 2.1, 2.2], alternative="greater")
        self.assertAlmostEqual(pl, 1.0 - p / 2.0, places=12)
        # Unequal variances and sizes: df from the Welch-Satterthwaite formula.
        a, b = [1.0, 2.0, 4.0, 7.0], [3.0, 3.5]
        va, vb = np.var(a, ddof=1) / 4, np.var(b, ddof=1) / 2
        t, df, _ = tables.welch(a, b)
        self.assertAlmostEqual(t, (np.mean(a) - np.mean(b)) / math.sqrt(va + vb), places=12)
        self.assertAlmostEqual(df, (va + vb) ** 2 / (va ** 2 / 3 + vb ** 2 / 1), places=12)
        for degenerate in (([1.0], [1.0, 2.0]), ([1.0, 1.0], [2.0, 2.0])):
            self.assertTrue(all(math.isnan(x) for x in tables.welch(*degenerate)), degenerate)

    def test_verdicts(self):
        tmp = tempfile.mkdtemp(prefix="tsb_pertwin_")
        self.addCleanup(shutil.rmtree, tmp, True)
        path = os.path.join(tmp, "runs.csv")
        cols = ["job_id", "sequence", "variant", "seed", "status", "run_dir", "ape_rms_cm", "ape_std_cm", "ttr_pct",
                "mtr_pct", "dataset", "paper_name"]
        ape = {("rpg_box", "esvo"): [1.0, 1.1, 1.2], ("rpg_box", "ts-the-sean"): [2.0, 2.1, 2.2],   # worse, clear
               ("rpg_bin", "esvo"): [1.0, 1.1, 1.2], ("rpg_bin", "ts-the-sean"): [0.6, 2.2, 1.2],   # +21 %, noisy
               ("rpg_desk", "esvo"): [1.0, 1.1, 1.2], ("rpg_desk", "ts-the-sean"): [0.5, 0.55, 0.6],  # better
               ("rpg_monitor", "esvo"): [1.0, 1.1, 1.2], ("rpg_monitor", "ts-the-sean"): [1.1, 1.15, 1.2]}
        rows = []
        for (seq, var), vals in ape.items():
            for k, v in enumerate(vals):
                rows.append(["%s__%s__s%d" % (seq, var, k), seq, var, str(k), "ok", "runs/x", repr(v), "0.1", "99",
                             "20", "rpg", seq[4:]])
        with open(path, "w") as f:
            f.write(",".join(cols) + "\n" + "".join(",".join(r) + "\n" for r in rows))
        got = {s: v for b, m, s, *_, v in tables.per_twin_tests(tables.Runs(path), [("esvo", "ts-the-sean")])}
        self.assertEqual(got["rpg_box"], "worse > 10 %, significant")
        self.assertEqual(got["rpg_bin"], "worse > 10 %, not significant")
        self.assertEqual(got["rpg_desk"], "better, significant")
        self.assertEqual(got["rpg_monitor"], "within 10 %")
        md, tex, _ = tables.table1s(tables.Runs(path))
        self.assertIn("TS-THE-SEAN: 4 twins, 2 worse by > 10 % (1 of them significant at p < 0.05), "
                      "1 significantly better", md)
        self.assertIn("\\label{tab:tsb-per-twin-tests}", tex)


class Ape(unittest.TestCase):
    @unittest.skipUnless(os.path.isdir(GOLDEN), "APE goldens not found at %s" % GOLDEN)
    def test_evo_goldens(self):
        for g in ("rpg_bin", "dsec_zc04a"):
            d = os.path.join(GOLDEN, g)
            ref = tum.read_tum(os.path.join(d, "groundtruth.txt"))
            est = tum.read_tum(os.path.join(d, "estimate.txt"))
            j = json.load(open(os.path.join(d, "evo_ape.json")))
            for align in ("none", "se3", "sim3", "origin"):
                a = tum.ape(ref, est, align, j["t_max_diff_s"])
                self.assertEqual(a.pairs, int(j[align]["pairs"]), (g, align))
                for k in ("rmse", "mean", "median", "std", "min", "max"):
                    self.assertAlmostEqual(getattr(a, k), j[align][k], delta=1e-9, msg=(g, align, k))

    def test_umeyama_recovers_a_known_transform(self):
        rng = np.random.default_rng(3)
        x = rng.normal(size=(50, 3))
        q = rng.normal(size=4)
        r = tum.quat_to_rot((q / np.linalg.norm(q))[None])[0]
        t = np.array([1.0, -2.0, 0.5])
        y = x @ r.T + t
        r2, t2, c = tum.umeyama(x, y)
        np.testing.assert_allclose(r2, r, atol=1e-10)
        np.testing.assert_allclose(t2, t, atol=1e-10)
        self.assertEqual(c, 1.0)
        _, _, c3 = tum.umeyama(x, 2.5 * y, with_scale=True)
        self.assertAlmostEqual(c3, 2.5, places=10)

    def test_association_uses_the_shorter_trajectory_and_max_diff(self):
        ref_t = np.arange(0, 1, 0.005)
        est_t = np.array([0.1, 0.2021, 0.35, 2.0])
        i_ref, i_est = tum.associate(ref_t, est_t, 0.01)
        self.assertEqual(list(i_est), [0, 1, 2])
        self.assertEqual(list(np.round(ref_t[i_ref], 3)), [0.1, 0.2, 0.35])


class Sweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="tsb_sweep_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def spec(self, **kw):
        s = {"name": "t", "out": os.path.join(self.tmp, "out"), "binary": "/opt/tsb",
             "sequences": [{"name": "rpg_box", "path": "/tw/rpg_box"},
                           {"name": "rpg_bin", "sequence_config": "rpg_bin", "data_root": "/data"}],
             "methods": ["esvo", {"name": "aa-none", "method": "aa-the-sean", "sean": "none"}],
             "grid": {"mapping.bm_zncc_threshold": [0.1, 0.2]}, "seeds": 2, "sets": {"tracking.max_iterations": 5},
             "t_end": 3}
        s.update(kw)
        return s

    def test_expand_product_ids_and_commands(self):
        jobs, out = sweep.expand(self.spec())
        self.assertEqual(len(jobs), 2 * 2 * 2 * 2)
        self.assertEqual(len({j["id"] for j in jobs}), len(jobs))
        j = next(j for j in jobs if j["variant"] == "aa-none" and j["sequence"] == "rpg_bin" and j["seed"] == 1
                 and j["params"]["mapping.bm_zncc_threshold"] == 0.2)
        self.assertEqual(j["id"], "rpg_bin__aa-none__mapping.bm_zncc_threshold=0.2__s1")
        c = j["command"]
        self.assertEqual(c[:2], ["/opt/tsb", "run"])
        for a, b in (("--method", "aa-the-sean"), ("--sean", "none"), ("--seed", "1"), ("--sequence-config", "rpg_bin"),
                     ("--data-root", "/data"), ("--t-end", "3"), ("--out", j["out_dir"])):
            self.assertEqual(c[c.index(a) + 1], b)
        sets = [c[i + 1] for i, x in enumerate(c) if x == "--set"]
        self.assertEqual(sets, ["tracking.max_iterations=5", "mapping.bm_zncc_threshold=0.2"])
        self.assertEqual(j["gt"], "/data/rpg/bin/groundtruth.txt")
        k = next(j for j in jobs if j["sequence"] == "rpg_box")
        self.assertEqual(k["command"][2], "/tw/rpg_box")
        self.assertEqual(k["gt"], "/tw/rpg_box/groundtruth.txt")

    def test_write_jobs_tsv_and_job_yaml(self):
        spec = self.spec()
        jobs, out = sweep.expand(spec)
        tsv = sweep.write_jobs(jobs, out, spec)
        back = sweep.read_jobs_tsv(tsv)
        self.assertEqual([b["index"] for b in back], list(range(1, len(jobs) + 1)))
        self.assertEqual([b["command"] for b in back], [j["command"] for j in jobs])
        job = merge.read_job(jobs[3]["out_dir"])
        self.assertEqual(job["id"], jobs[3]["id"])
        self.assertEqual(job["seed"], jobs[3]["seed"])
        self.assertEqual(job["params"], jobs[3]["params"])

    def test_bad_specs_are_errors(self):
        with self.assertRaisesRegex(sweep.SpecError, "unknown key"):
            sweep.expand(self.spec(sequences=[{"name": "a", "path": "/x", "paht": 1}]))
        with self.assertRaisesRegex(sweep.SpecError, "exactly one of path"):
            sweep.expand(self.spec(sequences=[{"name": "a"}]))
        with self.assertRaisesRegex(sweep.SpecError, "sean must be"):
            sweep.expand(self.spec(methods=[{"method": "aa-the-sean", "sean": "all"}]))
        with self.assertRaisesRegex(sweep.SpecError, "duplicate job id"):
            sweep.expand(self.spec(methods=["esvo", "esvo"]))

    def _tsv(self, commands):
        out = os.path.join(self.tmp, "s")
        os.makedirs(out, exist_ok=True)
        jobs = []
        with open(os.path.join(out, "jobs.tsv"), "w") as fh:
            for i, c in enumerate(commands, 1):
                d = os.path.join(out, "runs", "j%d" % i)
                fh.write("%d\tj%d\t%s\t%s\n" % (i, i, d, c.replace("DIR", shlex.quote(d))))
                jobs.append({"index": i, "id": "j%d" % i, "out_dir": d})
        return os.path.join(out, "jobs.tsv"), jobs

    def test_run_job_skips_finished_and_reports_failures(self):
        tsv, jobs = self._tsv(["echo hi > DIR/metrics.csv", "true", "echo boom >&2; exit 4"])
        rj = sweep.RUN_JOB
        r = subprocess.run(["bash", rj, tsv, "1"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("done  j1", r.stdout)
        r = subprocess.run(["bash", rj, tsv, "1"], capture_output=True, text=True)
        self.assertIn("skip  j1 (finished)", r.stdout)
        r = subprocess.run(["bash", rj, tsv, "2"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 3)
        self.assertIn("no metrics.csv", open(os.path.join(jobs[1]["out_dir"], "log.txt")).read())
        r = subprocess.run(["bash", rj, tsv, "3"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 4)
        self.assertIn("boom", r.stdout)
        self.assertIn("exit_code: 4", open(os.path.join(jobs[2]["out_dir"], "status")).read())
        r = subprocess.run(["bash", rj, tsv, "9"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)

    def test_run_local_runners_resume(self):
        for runner in ("xargs", "serial") + (("parallel",) if shutil.which("parallel") else ()):
            shutil.rmtree(os.path.join(self.tmp, "s"), ignore_errors=True)
            tsv, jobs = self._tsv(["echo x > DIR/metrics.csv"] * 4 + ["exit 1"])
            logs = []
            rc, summ = sweep.run_local(tsv, jobs, 2, runner, log=logs.append)
            self.assertEqual(rc, 1, (runner, logs))
            self.assertEqual(summ["finished"], 4)
            self.assertTrue(any("j5" in ln for ln in logs), logs)
            logs = []
            rc, summ = sweep.run_local(tsv, jobs, 2, runner, log=logs.append)
            self.assertEqual(summ["skipped"], 4, (runner, logs))
            self.assertEqual(summ["ran"], 1)

    def test_slurm_script(self):
        spec = self.spec()
        jobs, out = sweep.expand(spec)
        tsv = sweep.write_jobs(jobs, out, spec)
        for j in jobs[:3] + jobs[5:6]:
            open(os.path.join(j["out_dir"], "metrics.csv"), "w").write("x\n")
        text = sweep.slurm_script(tsv, jobs, "tsb-t", partition="short", time_limit="00:10:00", max_parallel=4)
        self.assertIn("#SBATCH --array=4-5,7-16%4\n", text)
        self.assertIn("#SBATCH --partition=short", text)
        self.assertIn("#SBATCH --time=00:10:00", text)
        self.assertIn('%s %s "$SLURM_ARRAY_TASK_ID"' % (sweep.RUN_JOB, tsv), text)
        self.assertIn("#SBATCH --array=1-16\n", sweep.slurm_script(tsv, jobs, only_pending=False))
        self.assertTrue(os.path.isdir(os.path.join(out, "slurm")))


class TablesAndPlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tsb_tables_")
        cls.jobs, cls.out = fixtures.make_table_set(cls.tmp, missing=("rpg_bin__esvo__s1",),
                                                    no_ape=("rpg_box__esvo2__s1",))
        cls.rows = merge.merge(cls.out)
        cls.files = tables.build_all(os.path.join(cls.out, "runs.csv"), os.path.join(cls.out, "tables"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check(self, out=None):
        return subprocess.run([PY, os.path.join(HERE, "check_tables.py"), out or self.out], capture_output=True,
                              text=True)

    def test_merge_statuses_and_variant_from_job_yaml(self):
        self.assertEqual(len(self.rows), 3 * len(catalog.VARIANTS) * 2)
        st = {r["job_id"]: r["status"] for r in self.rows}
        self.assertEqual(st["rpg_bin__esvo__s1"], "missing")
        self.assertEqual(sum(s == "ok" for s in st.values()), len(self.rows) - 1)
        r = next(r for r in self.rows if r["job_id"] == "rpg_box__aa-the-sean-sean-map__s0")
        self.assertEqual((r["variant"], r["method"], r["sean"], r["run_method"]),
                         ("aa-the-sean-sean-map", "aa-the-sean", "map", "aa-the-sean"))

    def test_checker_accepts_the_generated_tables(self):
        r = self.check()
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_table_values(self):
        md = open(os.path.join(self.out, "tables", "table1_accuracy.md"), encoding="utf-8").read()
        self.assertIn("| RPG | box | ours |", md)
        self.assertIn("4.1† | 2.1† |", md)          # ES-PTAM box as published
        self.assertIn("* (1/2)", md)                # rpg_box esvo2 seed 1 has no APE
        row = next(r for r in self.rows if r["job_id"] == "rpg_bin__esvo__s0")
        self.assertIn("| 2.6† |", md)
        self.assertRegex(md, r"\| bin \| ours \| %.1f\* \(1/2\) \|" % float(row["ape_rms_cm"]))
        t4 = open(os.path.join(self.out, "tables", "table4_operations.md"), encoding="utf-8").read()
        self.assertIn("| OPs per call (ours) | 39M | 63M | 1800M | 2600M | 5.0M | 69M | 4576M |", t4)
        self.assertIn("| OPs (paper) | 39M | 63M | 1800M | 2600M | - | 69M | 4571M |", t4)

    def test_checker_detects_a_wrong_cell(self):
        bad = os.path.join(self.tmp, "bad")
        shutil.copytree(self.out, bad, symlinks=True)
        # runs.csv holds relative run folders: keep them resolvable from the copy.
        p = os.path.join(bad, "tables", "table2_trigger_rates.md")
        md = open(p, encoding="utf-8").read()
        m = re.search(r"\| box \| ours \| [^|]+ \| ([\d.]+)", md)
        wrong = "%.1f" % (float(m.group(1)) - 3)
        md = md[:m.start(1)] + wrong + md[m.end(1):]
        open(p, "w", encoding="utf-8").write(md)
        r = self.check(bad)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("Table II box ESVO TTR", r.stdout)
        # A broken LaTeX row and a missing table are caught too.
        p = os.path.join(bad, "tables", "table3_ablation.tex")
        tex = open(p).read().replace(" & \\textit{2.98}", "", 1)
        open(p, "w").write(tex)
        os.remove(os.path.join(bad, "tables", "table4_operations.md"))
        r = self.check(bad)
        self.assertIn("missing or empty", r.stdout)

    def test_checker_detects_a_wrong_per_twin_cell(self):
        for what in ("verdict", "p"):
            bad = os.path.join(self.tmp, "bad_pt_" + what)
            shutil.copytree(self.out, bad, symlinks=True)
            p = os.path.join(bad, "tables", "table1s_per_twin_tests.md")
            md = open(p, encoding="utf-8").read()
            rows = [ln for ln in md.splitlines() if ln.startswith("| TS-THE-SEAN |")]
            self.assertTrue(rows)
            cells = rows[0].split(" | ")
            if what == "verdict":
                cells[-1] = ("within 10 % |" if not cells[-1].startswith("within") else "better, significant |")
            else:
                cells[7] = "0.999" if cells[7] != "0.999" else "0.001"
            md = md.replace(rows[0], " | ".join(cells), 1)
            open(p, "w", encoding="utf-8").write(md)
            r = self.check(bad)
            self.assertEqual(r.returncode, 1, r.stdout)
            self.assertIn("per-twin tests TS-THE-SEAN", r.stdout)

    def test_missing_ops_is_reported(self):
        tmp = tempfile.mkdtemp(prefix="tsb_noops_")
        try:
            _, out = fixtures.make_table_set(tmp, sequences=("rpg_box",), seeds=(0,), with_ops=False)
            merge.merge(out)
            tables.build_all(os.path.join(out, "runs.csv"), os.path.join(out, "tables"))
            t4 = open(os.path.join(out, "tables", "table4_operations.md"), encoding="utf-8").read()
            self.assertIn("ops.csv missing in 1 of 1 AA-THE-SEAN run(s)", t4)
            self.assertIn("| OPs per call (ours) | n/a | n/a |", t4)
            self.assertEqual(self.check(out).returncode, 0)
            r = subprocess.run([PY, os.path.join(HERE, "check_tables.py"), out, "--require-ops"], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 1)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_plots(self):
        from tsb import plots
        files = plots.plot_set(self.out, log=lambda m: None, sequences=["rpg_box"])
        names = {os.path.relpath(f, os.path.join(self.out, "plots")) for f in files}
        self.assertEqual(len(files), 8)
        for s in ("rpg_box",):
            for p in ("trajectories", "ape_time", "rates_speed", "raster"):
                for ext in ("png", "svg"):
                    self.assertIn("%s/%s.%s" % (s, p, ext), names)
        for f in files:
            self.assertGreater(os.path.getsize(f), 1000, f)
        run = os.path.join(self.out, "runs", "rpg_box__aa-the-sean__s0")
        r = subprocess.run([PY, os.path.join(REPO, "scripts", "plot_run.py"), run], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        for p in ("trajectory", "ape_time", "rates_speed", "raster"):
            self.assertTrue(os.path.getsize(os.path.join(run, "plots", p + ".png")) > 1000)
        # The plotted APE is the one of metrics.csv (both evo-exact on the same files).
        rd = plots.RunData(run)
        m = next(r for r in self.rows if r["job_id"] == "rpg_box__aa-the-sean__s0")
        self.assertAlmostEqual(100 * rd.ape.rmse, float(m["ape_rms_cm"]), delta=1e-3)

    def test_rate_correlations_follow_the_event_activity_not_the_speed(self):
        # Known truth: maps on every tick whose N_e is high (N_e a square wave of period 4 s), the
        # camera speed a sine of period 7.3 s independent of it; tracking on every tick.
        from tsb import plots
        t = 100.0 + np.arange(2000) * 0.01
        ne = np.where(np.sin(2 * np.pi * t / 4.0) > 0, 9000.0, 1000.0)
        dec = {"t": t, "n_e": ne, "mapped": (ne > 5000).astype(float), "tracked": np.ones_like(t),
               "initialized": np.ones_like(t)}
        gt_t = 99.0 + np.arange(2300) * 0.01
        x = np.cumsum(1.5 + np.sin(2 * np.pi * gt_t / 7.3)) * 0.01  # speed 1.5 + sin [m/s] along x
        gt_p = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=1)
        # yaw rate high exactly where N_e is: w = 0.8 rad/s there, 0.1 elsewhere
        yaw = np.cumsum(np.interp(gt_t, t, np.where(ne > 5000, 0.8, 0.1))) * 0.01
        gt_q = np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2), np.cos(yaw / 2)], axis=1)
        c = plots.rate_correlations(dec, (gt_t, gt_p, gt_q), window_s=1.0)
        self.assertGreater(c["angular_ne"], 0.9)
        self.assertGreater(c["ne_mtr"], 0.99)
        self.assertLess(abs(c["speed_mtr"]), 0.2)
        self.assertLess(abs(c["speed_ne"]), 0.2)
        self.assertTrue(np.isnan(c["ne_ttr"]))  # constant TTR
        # Speed equal to the activity: both correlations are high.
        v = np.interp(gt_t, t, np.where(ne > 5000, 2.0, 0.5))
        gt_p2 = np.stack([np.cumsum(v) * 0.01, np.zeros_like(v), np.zeros_like(v)], axis=1)
        c2 = plots.rate_correlations(dec, (gt_t, gt_p2, gt_q), window_s=1.0)
        self.assertGreater(c2["speed_ne"], 0.9)
        self.assertGreater(c2["speed_mtr"], 0.9)
        # skip_s drops the first ticks: with everything but the last 0.5 s dropped, too few remain.
        c3 = plots.rate_correlations(dec, (gt_t, gt_p, gt_q), window_s=1.0, skip_s=19.98)
        self.assertTrue(np.isnan(c3["ne_mtr"]))

    def test_gt_speeds_of_sparse_ground_truth(self):
        # 10 Hz ground truth (DSEC) at 5 m/s and 0.2 rad/s: a 0.2 s window alone would give 0.
        from tsb import plots
        t = 100.0 + np.arange(100) * 0.1
        p = np.stack([5.0 * t, np.zeros_like(t), np.zeros_like(t)], axis=1)
        q = np.stack([np.zeros_like(t), np.zeros_like(t), np.sin(0.1 * t), np.cos(0.1 * t)], axis=1)
        v, w = plots.gt_speeds((t, p, q), window_s=0.2)
        self.assertAlmostEqual(float(np.median(v)), 5.0, places=6)
        self.assertAlmostEqual(float(np.median(w)), 0.2, places=6)

    def test_angular_speed_of_a_known_rotation(self):
        from tsb import tum
        t = np.arange(500) * 0.01
        ang = 0.3 * t  # 0.3 rad/s about the axis (1, 2, 2) / 3
        ax = np.array([1.0, 2.0, 2.0]) / 3.0
        q = np.concatenate([np.outer(np.sin(ang / 2), ax), np.cos(ang / 2)[:, None]], axis=1)
        w = tum.angular_speed(t, q, window_s=0.2)
        self.assertAlmostEqual(float(np.median(w)), 0.3, places=6)
        self.assertAlmostEqual(float(w[0]), 0.3, places=6)  # one-sided window at the ends

    def test_sliding_rate(self):
        from tsb import plots
        t = np.arange(1, 401) * 0.01
        x = (np.arange(400) % 5 == 0).astype(float)
        r = plots.sliding_rate(t, x, 1.0)
        self.assertAlmostEqual(float(np.median(r[60:340])), 20.0, delta=1.0)


if __name__ == "__main__":
    warnings.simplefilter("ignore", ResourceWarning)
    unittest.main(verbosity=2, warnings="ignore")
