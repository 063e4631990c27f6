#!/usr/bin/python3
"""Self-test of the adse tools (compare.py, check_metrics.py, plot_fig3.py, plot_fig4.py).

Builds tiny synthetic run folders in a temporary directory and runs each tool
as a subprocess. Usage: /usr/bin/python3 tools/test_tools.py [-v]
Exit code non-zero if any test fails.
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
COMPARE = os.path.join(HERE, "compare.py")
CHECK = os.path.join(HERE, "check_metrics.py")
PLOT = os.path.join(HERE, "plot_fig3.py")
PLOT4 = os.path.join(HERE, "plot_fig4.py")
TRAJ = os.path.join(HERE, "plot_traj.py")


def summary(**kw):
    s = {
        "scenario": "paper-1", "seed": 1, "duration_s": 2.0, "t_conv_s": 2.0,
        "lambda_bar_mean": 1.0, "lambda_min_mean": 1.2, "e_L_final": 1e-4, "e_F_final": None,
        "lambda6B_min": 0.002, "scale_err_final": 1e-4, "wall_s": 0.1, "rtf": 20.0,
        "chi_tilde_final": {"0-1": -1e-5, "1-2": 2e-5}, "frames": 11, "msgs_sent": 100,
        "msgs_lost": 0, "warning_ticks": 0,
    }
    s.update(kw)
    return s


def timeseries(n=50, drop=(), scale=1.0):
    edges = ("0_1", "1_2")
    cols = ["t_s"]
    for e in edges:
        cols += ["chi_" + e, "chihat_" + e, "chitilde_" + e, "lambda_" + e]
    cols += ["lambda_bar", "lambda_1", "lambda_bar_est_0", "E_est_0", "e_L", "lambda6B", "scale_err",
             "speed_0", "speed_1", "speed_2"]
    lines = []
    for k in range(n):
        t = 0.04 * k
        row = {"t_s": t}
        for m, e in enumerate(edges):
            chi = 0.5 - 0.1 * m
            err = -chi * (0.2 ** (t * scale))
            row.update({"chi_" + e: chi, "chihat_" + e: chi + err, "chitilde_" + e: err,
                        "lambda_" + e: scale * (0.1 + t)})
        row.update({"lambda_bar": scale * (0.08 + t) if k else 0.0, "lambda_1": scale * (0.1 + t),
                    "lambda_bar_est_0": 0.0, "E_est_0": 0.0, "e_L": 0.5 * 0.3 ** t, "lambda6B": 0.01 + 0.001 * t,
                    "scale_err": 0.1, "speed_0": 0.7, "speed_1": 0.7, "speed_2": 0.7})
        lines.append(row)
    keep = [c for c in cols if c not in drop]
    out = [",".join(keep)]
    for row in lines:
        out.append(",".join("%.9g" % row[c] for c in keep))
    return "\n".join(out) + "\n"


def timeseries4(n=40, dt=0.05, drop=(), k_e=None, lambda_bar=None, agents=3):
    """A formation run (case 3/4 layout): per-agent k_E_i / w_lambda_i, e_F, E; row k at t = k*dt.

    k_e(k) and lambda_bar(k) give agent 0's k_E and the true lambda_bar of row k.
    """
    k_e = k_e or (lambda k: 0.0)
    lambda_bar = lambda_bar or (lambda k: 0.01 * (k + 1))
    edges = ["%d_%d" % (i, i + 1) for i in range(agents - 1)]
    cols = ["t_s"]
    for e in edges:
        cols += ["chi_" + e, "chihat_" + e, "chitilde_" + e, "lambda_" + e]
    cols += ["lambda_bar", "lambda_1", "e_L", "lambda6B", "scale_err", "e_F", "E"]
    for i in range(agents):
        cols += ["lambda_bar_est_%d" % i, "E_est_%d" % i, "k_E_%d" % i, "w_lambda_%d" % i]
    out = [",".join(c for c in cols if c not in drop)]
    for k in range(n):
        t = dt * k
        row = {"t_s": t, "lambda_bar": lambda_bar(k), "lambda_1": 1.1 * lambda_bar(k), "e_L": 0.5 * 0.3 ** t,
               "lambda6B": 0.03 + 0.001 * t, "scale_err": 0.1, "e_F": 0.7 * 0.5 ** t, "E": 1e-3 * 0.5 ** t}
        for m, e in enumerate(edges):
            chi = 0.5 - 0.05 * m
            err = -chi * (0.1 ** t)
            row.update({"chi_" + e: chi, "chihat_" + e: chi + err, "chitilde_" + e: err, "lambda_" + e: 0.1})
        for i in range(agents):
            row.update({"lambda_bar_est_%d" % i: lambda_bar(k), "E_est_%d" % i: row["E"],
                        "k_E_%d" % i: k_e(k) * (1.0 - 0.05 * i), "w_lambda_%d" % i: 0.6 * k_e(k) * (1.0 + 0.1 * i)})
        out.append(",".join("%.12g" % row[c] for c in cols if c not in drop))
    return "\n".join(out) + "\n"


def run(script, *args):
    p = subprocess.run([sys.executable, script] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, env=dict(os.environ, MPLBACKEND="Agg"))
    return p.returncode, p.stdout, p.stderr


class ToolTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="adse_tools_test_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def make_run(self, name, summ=None, csv=None, raw_summary=None):
        d = os.path.join(self.tmp, name)
        os.makedirs(d)
        if raw_summary is not None:
            with open(os.path.join(d, "summary.json"), "w") as f:
                f.write(raw_summary)
        elif summ is not None:
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump(summ, f)
        if csv is not None:
            with open(os.path.join(d, "timeseries.csv"), "w") as f:
                f.write(csv)
        return d


class CompareTest(ToolTest):
    def test_ratios_and_markdown(self):
        a = self.make_run("a", summary(t_conv_s=2.0, lambda_bar_mean=1.0))
        b = self.make_run("b", summary(scenario="paper-2", t_conv_s=3.0, lambda_bar_mean=0.125))
        md = os.path.join(self.tmp, "cmp.md")
        rc, out, err = run(COMPARE, a, b, "--markdown", md)
        self.assertEqual(rc, 0, err)
        self.assertIn("paper-1", out)
        self.assertIn("paper-2", out)
        self.assertRegex(out, r"case 1 vs case 2: t_conv ratio \(paper-2 / paper-1\)\s*:\s+1\.500  1\.631")
        self.assertRegex(out, r"case 1 vs case 2: lambda_bar_mean ratio \(paper-1 / paper-2\)\s*:\s+8\.000")
        with open(md) as f:
            text = f.read()
        self.assertIn("| metric | paper-1 | paper-2 |", text)
        self.assertIn("| t_conv_s | 2 | 3 |", text)
        self.assertIn("| case 1 (paper-1): t_conv_s | 2 | 4.162 |", text)
        self.assertIn("| case 2 (paper-2): t_conv_s | 3 | 6.788 |", text)
        self.assertIn("| case 1 vs case 2: t_conv ratio (paper-2 / paper-1) | 1.500 | 1.631 |", text)
        self.assertIn("| case 1 vs case 2: lambda_bar_mean ratio (paper-1 / paper-2) | 8.000 | - |", text)
        self.assertEqual([x for x in os.listdir(self.tmp) if x.startswith(".")], [])  # no temp file left

    def test_paper_pairs_only(self):
        runs = [self.make_run("r%d" % n, summary(scenario="paper-%d" % n, t_conv_s=None if n == 3 else float(n),
                                                 chi_tilde_final={"0-1": 0.05, "1-2": -0.2} if n == 3 else
                                                 {"0-1": 1e-5}))
                for n in (1, 2, 3, 4)]
        rc, out, err = run(COMPARE, *runs)
        self.assertEqual(rc, 0, err)
        self.assertRegex(out, r"case 3 \(paper-3\): t_conv_s\s*:\s+never  never")
        self.assertRegex(out, r"case 3 \(paper-3\): max abs chi_tilde_final \[1/m\]\s*:\s+0\.2  0\.0328")
        self.assertRegex(out, r"case 4 \(paper-4\): t_conv_s\s*:\s+4  1\.644")
        self.assertRegex(out, r"case 4 vs case 3: t_conv ratio \(paper-3 / paper-4\)\s*: inf \(paper-3 never")
        self.assertRegex(out, r"case 4 vs case 3: lambda_bar_mean ratio \(paper-4 / paper-3\)")
        # the paper compares 1 with 2 and 4 with 3, nothing else
        self.assertNotIn("paper-3 / paper-1", out)
        self.assertNotIn("paper-1 / paper-3", out)
        self.assertEqual(len(re.findall(r" vs case ", out)), 4)

    def test_per_agent_list_in_a_group(self):
        # host_sim's summary.json carries link.held_age_max_s, one value per agent: shown as its max
        a = self.make_run("a", summary(link={"sent": 10, "held_age_max_s": [0.002, 0.16, 0.004]}))
        rc, out, err = run(COMPARE, a)
        self.assertEqual(rc, 0, err)
        self.assertRegex(out, r"link\.held_age_max_s \(max\)\s+0\.16")
        self.assertRegex(out, r"link\.sent\s+10")
        b = self.make_run("b", summary(link={"held_age_max_s": [0.1, "x"]}))
        rc, out, err = run(COMPARE, b)
        self.assertEqual(rc, 2)
        self.assertIn("link.held_age_max_s", err)

    def test_other_scenarios_no_ratios(self):
        a = self.make_run("a", summary(scenario="mine"))
        b = self.make_run("b", summary(scenario="theirs", t_conv_s=None))
        rc, out, err = run(COMPARE, a, b)
        self.assertEqual(rc, 0, err)
        self.assertRegex(out, r"t_conv_s\s+2\s+never")
        self.assertNotIn("ratio (", out)
        self.assertNotIn("paper", out)

    def test_duplicate_scenarios_get_distinct_columns(self):
        a = self.make_run("a", summary())
        b = self.make_run("b", summary(seed=2))
        rc, out, err = run(COMPARE, a, b)
        self.assertEqual(rc, 0, err)
        self.assertIn("paper-1 (%s)" % a, out)
        self.assertIn("paper-1 (%s)" % b, out)

    def test_missing_summary_exit2_and_nothing_written(self):
        a = self.make_run("a", summary())
        b = self.make_run("b", None)
        md = os.path.join(self.tmp, "cmp.md")
        with open(md, "w") as f:
            f.write("old\n")
        rc, out, err = run(COMPARE, a, b, "--markdown", md)
        self.assertEqual(rc, 2)
        self.assertIn(os.path.join(b, "summary.json"), err)
        self.assertIn("not found", err)
        self.assertEqual(out, "")
        with open(md) as f:
            self.assertEqual(f.read(), "old\n")

    def test_missing_folder_exit2(self):
        rc, _, err = run(COMPARE, os.path.join(self.tmp, "nope"))
        self.assertEqual(rc, 2)
        self.assertIn("run folder not found", err)

    def test_malformed_fields_exit2(self):
        a = self.make_run("a", summary())
        cases = [
            ("b", summary(lambda_bar_mean="fast"), "'lambda_bar_mean'", "expected a number"),
            ("c", summary(lambda_bar_mean=None), "'lambda_bar_mean'", "expected a number"),
            ("d", {k: v for k, v in summary().items() if k != "t_conv_s"}, "'t_conv_s'", "not found"),
            ("e", summary(chi_tilde_final={"0-1": "x"}), "chi_tilde_final.0-1", "expected a number"),
            ("f", summary(scenario=3), "'scenario'", "expected a non-empty string"),
        ]
        for name, s, field, what in cases:
            d = self.make_run(name, s)
            rc, out, err = run(COMPARE, a, d)
            self.assertEqual(rc, 2, name)
            self.assertIn(os.path.join(d, "summary.json"), err)
            self.assertIn(field, err)
            self.assertIn(what, err)
        d = self.make_run("g", raw_summary="{not json")
        rc, _, err = run(COMPARE, d)
        self.assertEqual(rc, 2)
        self.assertIn("not valid JSON", err)


class CheckMetricsTest(ToolTest):
    def test_pass_and_fail(self):
        a = self.make_run("a", summary(t_conv_s=2.0, e_L_final=5e-4))
        rc, out, err = run(CHECK, a, "--max", "t_conv_s=4.162", "--min", "lambda6B_min=0",
                           "--max", "e_L_final=1e-3")
        self.assertEqual(rc, 0, out + err)
        self.assertEqual(out.count("PASS"), 3)
        self.assertIn("measured 2", out)
        rc, out, err = run(CHECK, a, "--max", "t_conv_s=1.5", "--max", "e_L_final=1e-3")
        self.assertEqual(rc, 1)
        self.assertRegex(out, r"FAIL\s+t_conv_s <= 1.5: measured 2\b")
        self.assertRegex(out, r"PASS\s+e_L_final <= 0.001")
        self.assertIn("2 checks, 1 passed, 1 failed", out)

    def test_dotted_key(self):
        a = self.make_run("a", summary())
        rc, out, _ = run(CHECK, a, "--max", "chi_tilde_final.1-2=1e-5")
        self.assertEqual(rc, 1)
        self.assertIn("measured 2e-05", out)

    def test_null_t_conv_is_infinity(self):
        a = self.make_run("a", summary(t_conv_s=None))
        rc, out, _ = run(CHECK, a, "--max", "t_conv_s=100")
        self.assertEqual(rc, 1)
        self.assertIn("measured +inf", out)
        rc, out, _ = run(CHECK, a, "--min", "t_conv_s=100")
        self.assertEqual(rc, 0, out)

    def test_other_null_fails(self):
        a = self.make_run("a", summary(e_F_final=None))
        rc, out, _ = run(CHECK, a, "--max", "e_F_final=1")
        self.assertEqual(rc, 1)
        self.assertIn("null", out)

    def test_ratios(self):
        a = self.make_run("a", summary(lambda_bar_mean=1.0, t_conv_s=2.0))
        b = self.make_run("b", summary(lambda_bar_mean=0.1, t_conv_s=None))
        rc, out, _ = run(CHECK, "--ratio-min", "%s:%s:lambda_bar_mean=8" % (a, b))
        self.assertEqual(rc, 0, out)
        self.assertRegex(out, r"PASS\s+lambda_bar_mean ratio >= 8: measured 10 ")
        rc, out, _ = run(CHECK, "--ratio-min", "%s:%s:lambda_bar_mean=12" % (a, b))
        self.assertEqual(rc, 1)
        self.assertIn("FAIL", out)
        # b never converged: b/a = +inf passes a min, a/b = 0 fails a min
        rc, out, _ = run(CHECK, "--ratio-min", "%s:%s:t_conv_s=1.5" % (b, a))
        self.assertEqual(rc, 0, out)
        self.assertIn("measured +inf", out)
        rc, out, _ = run(CHECK, "--ratio-min", "%s:%s:t_conv_s=0.5" % (a, b))
        self.assertEqual(rc, 1)
        rc, out, _ = run(CHECK, "--ratio-max", "%s:%s:t_conv_s=1" % (b, b))
        self.assertEqual(rc, 1)
        self.assertIn("undefined", out)

    def test_usage_and_input_errors_exit2(self):
        a = self.make_run("a", summary())
        for args, what in [
            ((a,), "no checks given"),
            ((a, "--max", "t_conv_s"), "expected KEY=VALUE"),
            ((a, "--max", "t_conv_s=abc"), "is not a number"),
            (("--max", "t_conv_s=1"), "needs a run folder"),
            (("--ratio-min", "%s:t_conv_s=1" % a), "expected DIR_A:DIR_B:KEY=VALUE"),
            ((a, "--max", "no_such_field=1"), "field 'no_such_field' not found"),
            ((os.path.join(self.tmp, "nope"), "--max", "t_conv_s=1"), "run folder not found"),
            ((self.make_run("b", summary(rtf="x")), "--max", "rtf=1"), "expected a number or null"),
        ]:
            rc, out, err = run(CHECK, *args)
            self.assertEqual(rc, 2, args)
            self.assertIn(what, err, args)
            self.assertNotIn("PASS", out)


class PlotTest(ToolTest):
    def test_png_written_deterministic(self):
        a = self.make_run("a", summary(), timeseries())
        b = self.make_run("b", summary(scenario="paper-2", t_conv_s=None), timeseries(scale=0.3))
        png1 = os.path.join(self.tmp, "f1.png")
        png2 = os.path.join(self.tmp, "f2.png")
        for png in (png1, png2):
            rc, out, err = run(PLOT, "--case1", a, "--case2", b, "--out", png, "--label1", "active")
            self.assertEqual(rc, 0, err)
        with open(png1, "rb") as f:
            data = f.read()
        self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n")
        self.assertGreater(len(data), 10000)
        with open(png2, "rb") as f:
            self.assertEqual(f.read(), data, "same inputs must give the same PNG bytes")

    def test_format_from_extension_and_width(self):
        a = self.make_run("a", summary(), timeseries())
        b = self.make_run("b", summary(scenario="paper-2"), timeseries(scale=0.3))
        for ext, magic in ((".pdf", b"%PDF"), (".svg", b"<?xml")):
            f = os.path.join(self.tmp, "f" + ext)
            rc, out, err = run(PLOT, "--case1", a, "--case2", b, "--out", f, "--width", "3.5")
            self.assertEqual(rc, 0, err)
            with open(f, "rb") as fh:
                self.assertEqual(fh.read(len(magic)), magic, ext)
        with open(os.path.join(self.tmp, "f.svg")) as fh:
            svg = fh.read()
        m = re.search(r'<svg[^>]* width="([0-9.]+)pt"', svg)
        self.assertAlmostEqual(float(m.group(1)), 3.5 * 72, delta=0.5)  # 3.5 in wide
        self.assertIn("paper case 1: 4.162 s", svg)  # the paper's convergence times are drawn
        for title in ("(a)", "(b)", "(c)", "(d)"):
            self.assertIn(title, svg)
        for absent in ("(e)", "w_lambda", "observability weight"):
            self.assertNotIn(absent, svg)  # Scenario I: no formation panels
        rc, _, err = run(PLOT, "--case1", a, "--case2", b, "--out", os.path.join(self.tmp, "f.jpeg"))
        self.assertEqual(rc, 2)
        self.assertIn("unknown extension '.jpeg' (expected .png, .pdf or .svg)", err)
        rc, _, err = run(PLOT, "--case1", a, "--case2", b, "--out", os.path.join(self.tmp, "g.png"), "--width", "40")
        self.assertEqual(rc, 2)
        self.assertIn("--width 40: expected inches in [2, 12]", err)

    def test_optional_column_missing_skips_panel(self):
        a = self.make_run("a", summary(), timeseries(drop=("lambda6B",)))
        b = self.make_run("b", summary(), timeseries(drop=("lambda6B",)))
        png = os.path.join(self.tmp, "f.png")
        rc, _, err = run(PLOT, "--case1", a, "--case2", b, "--out", png)
        self.assertEqual(rc, 0, err)
        self.assertIn("panel skipped", err)
        self.assertIn("lambda6B", err)
        self.assertTrue(os.path.isfile(png))

    def test_missing_folder_or_column_exit2(self):
        a = self.make_run("a", summary(), timeseries())
        png = os.path.join(self.tmp, "f.png")
        rc, _, err = run(PLOT, "--case1", a, "--case2", os.path.join(self.tmp, "nope"), "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn("run folder not found", err)
        b = self.make_run("b", summary(), timeseries(drop=("t_s",)))
        rc, _, err = run(PLOT, "--case1", a, "--case2", b, "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn("column 't_s' not found", err)
        self.assertIn(os.path.join(b, "timeseries.csv"), err)
        c = self.make_run("c", summary(), "t_s,speed_0\n0,1\n0.1,1\n")
        rc, _, err = run(PLOT, "--case1", c, "--case2", c, "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn("none of the Fig. 3 columns", err)
        d = self.make_run("d", summary(), "t_s,e_L\n0,1\n0.1\n")
        rc, _, err = run(PLOT, "--case1", a, "--case2", d, "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn("line 3 has 1 fields, expected 2", err)
        self.assertFalse(os.path.exists(png))


def trajectories(n=40):
    cols = ["t_s"] + ["%s_%d" % (c, i) for i in range(3) for c in ("x", "y", "z", "psi")] + \
        ["%s_%d" % (c, i) for i in range(3) for c in ("xh", "yh", "zh", "psih")]
    out = [",".join(cols)]
    for k in range(n):
        t = 0.1 * k
        true = [[i + 0.1 * t, 0.5 * i - 0.05 * t, 1.0 + 0.1 * i, 0.1 * i] for i in range(3)]
        # the estimate: the truth turned by 0.3 rad, shifted by (5, -2, 0.5), converging in shape
        est = []
        for i, (x, y, z, psi) in enumerate(true):
            e = 0.5 * 0.5 ** t
            est.append([math.cos(0.3) * x - math.sin(0.3) * y + 5.0 + e, math.sin(0.3) * x + math.cos(0.3) * y - 2.0,
                        z + 0.5, psi + 0.3])
        out.append(",".join("%.9g" % v for v in [t] + sum(true, []) + sum(est, [])))
    return "\n".join(out) + "\n"


class PlotTrajTest(ToolTest):
    def test_figure_and_alignment(self):
        d = self.make_run("a", summary(scenario="hold", chi_tilde_final={"0-1": 0.0, "1-2": 0.0}), timeseries())
        with open(os.path.join(d, "trajectories.csv"), "w") as f:
            f.write(trajectories())
        sc = os.path.join(self.tmp, "sc.json")
        with open(sc, "w") as f:
            json.dump({"edges": [[0, 1], [1, 0], [1, 2], [2, 1], [0, 2]]}, f)
        for args in ((), ("--scenario", sc)):
            out = os.path.join(self.tmp, "t%d.svg" % len(args))
            rc, o, err = run(TRAJ, d, "--out", out, "--width", "3.5", *args)
            self.assertEqual(rc, 0, err)
            with open(out) as f:
                svg = f.read()
            self.assertIn("top view", svg)
            self.assertIn("side view", svg)
            self.assertIn("reciprocal" if not args else "graph at t = 4 s", svg)
        sys.path.insert(0, HERE)
        import plot_traj
        import runio
        cols, data = runio.load_trajectories(d)
        _, true, est = plot_traj.poses(cols, data)
        al = plot_traj.align(true, est)
        # once the shape error has died out, the aligned estimate is the truth (yaw and translation removed)
        self.assertLess(float(abs(al[-1] - true[-1]).max()), 1e-3)
        # the animation: a GIF of at most --gif-frames frames
        gif = os.path.join(self.tmp, "team.gif")
        rc, o, err = run(TRAJ, d, "--out", os.path.join(self.tmp, "t.png"), "--gif", gif, "--gif-frames", "6")
        self.assertEqual(rc, 0, err)
        with open(gif, "rb") as f:
            self.assertEqual(f.read(6), b"GIF89a")
        from PIL import Image
        with Image.open(gif) as im:
            self.assertTrue(2 <= im.n_frames <= 6, im.n_frames)
        rc, _, err = run(TRAJ, d, "--out", os.path.join(self.tmp, "t.png"), "--gif", os.path.join(self.tmp, "x.mp4"))
        self.assertEqual(rc, 2)
        self.assertIn("--gif wants a FILE.gif", err)
        rc, _, err = run(TRAJ, self.make_run("b", summary(), timeseries()), "--out", os.path.join(self.tmp, "x.png"))
        self.assertEqual(rc, 2)
        self.assertIn("trajectories.csv: file not found", err)


RATIO_RE = re.compile(r"^lambda_bar mean while k_E > 0\.5 \(case 4, t in \[(\S+), (\S+)\] s\): "
                      r"case 4 (\S+), case 3 (\S+), ratio (\S+)$", re.M)


class PlotFig4Test(ToolTest):
    # case 4: k_E_0 > 0.5 on rows 3..7 (row 2 is exactly 0.5: not active), t = 0.15 .. 0.35 s
    ACTIVE = staticmethod(lambda k: {2: 0.5, 3: 0.9, 4: 1.0, 5: 0.8, 6: 0.7, 7: 0.51, 8: 0.5}.get(k, 0.1))

    def pair(self, csv3=None, csv4=None, summ3=None, summ4=None):
        c3 = self.make_run("c3", summ3 or summary(scenario="paper-3", t_conv_s=None),
                           csv3 if csv3 is not None else timeseries4(lambda_bar=lambda k: 0.25 + 0.01 * k))
        c4 = self.make_run("c4", summ4 or summary(scenario="paper-4", t_conv_s=1.5),
                           csv4 if csv4 is not None else timeseries4(k_e=self.ACTIVE,
                                                                     lambda_bar=lambda k: 2.0 + k))
        return c3, c4

    def ratio(self, out):
        m = RATIO_RE.search(out)
        self.assertIsNotNone(m, out)
        return [float(x) for x in m.groups()]

    def test_png_and_ratio(self):
        c3, c4 = self.pair()
        png = os.path.join(self.tmp, "f.png")
        rc, out, err = run(PLOT4, "--case3", c3, "--case4", c4, "--out", png, "--label4", "active")
        self.assertEqual(rc, 0, err)
        self.assertEqual(err, "")
        a, b, m4, m3, ratio = self.ratio(out)
        self.assertAlmostEqual(a, 0.15, delta=1e-12)
        self.assertAlmostEqual(b, 0.35, delta=1e-12)
        self.assertAlmostEqual(m4, 7.0, delta=1e-9)    # mean of 2 + k over k = 3..7
        self.assertAlmostEqual(m3, 0.30, delta=1e-9)   # mean of 0.25 + 0.01 k over k = 3..7
        self.assertAlmostEqual(ratio, 7.0 / 0.3, delta=1e-9)
        self.assertEqual(len(out.splitlines()), 2, out)
        self.assertIn("wrote %s" % png, out)
        with open(png, "rb") as f:
            data = f.read()
        self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n")
        self.assertGreater(len(data), 10000)
        self.assertEqual([x for x in os.listdir(self.tmp) if x.startswith(".")], [])  # no temp file left

    def test_interval_spans_first_to_last_active_row(self):
        # k_E_0 dips to 0.2 at row 5: the interval is still rows 3..7 (with a warning)
        c3, c4 = self.pair(csv4=timeseries4(k_e=lambda k: 0.2 if k == 5 else self.ACTIVE(k),
                                            lambda_bar=lambda k: 2.0 + k))
        png = os.path.join(self.tmp, "f.png")
        rc, out, err = run(PLOT4, "--case3", c3, "--case4", c4, "--out", png)
        self.assertEqual(rc, 0, err)
        self.assertIn("1 of the 5 rows", err)
        a, b, m4, m3, ratio = self.ratio(out)
        self.assertEqual((a, b), (0.15, 0.35))
        self.assertAlmostEqual(ratio, 7.0 / 0.3, delta=1e-9)

    def test_never_active_and_case3_without_agent_columns(self):
        agent_cols = tuple("%s_%d" % (n, i) for n in ("k_E", "w_lambda") for i in range(3))
        c3, c4 = self.pair(csv3=timeseries4(drop=agent_cols + ("e_F",)), csv4=timeseries4(drop=("e_F",)))
        png = os.path.join(self.tmp, "f.png")
        rc, out, err = run(PLOT4, "--case3", c3, "--case4", c4, "--out", png)
        self.assertEqual(rc, 0, err)
        self.assertIn("lambda_bar mean while k_E > 0.5 (case 4): n/a (case 4's k_E_0 never exceeds 0.5)", out)
        self.assertIn("k_E_0 never exceeds 0.5", err)
        self.assertIn("panel skipped: no column e_F in either run", err)
        self.assertTrue(os.path.isfile(png))

    def test_deterministic(self):
        c3, c4 = self.pair()
        pngs = [os.path.join(self.tmp, "f%d.png" % k) for k in (1, 2)]
        for png in pngs:
            rc, _, err = run(PLOT4, "--case3", c3, "--case4", c4, "--out", png)
            self.assertEqual(rc, 0, err)
        with open(pngs[0], "rb") as f1, open(pngs[1], "rb") as f2:
            self.assertEqual(f1.read(), f2.read(), "same inputs must give the same PNG bytes")

    def test_bad_inputs_exit2(self):
        png = os.path.join(self.tmp, "f.png")
        good3 = timeseries4(lambda_bar=lambda k: 0.25 + 0.01 * k)
        good4 = timeseries4(k_e=self.ACTIVE, lambda_bar=lambda k: 2.0 + k)
        for name, csv3, csv4, where, what in [
            ("no_k_E_0", good3, timeseries4(k_e=self.ACTIVE, drop=("k_E_0",)), "c4", "column 'k_E_0' not found"),
            ("no_lambda_bar3", timeseries4(drop=("lambda_bar",)), good4, "c3", "column 'lambda_bar' not found"),
            ("no_lambda_bar4", good3, timeseries4(k_e=self.ACTIVE, drop=("lambda_bar",)), "c4",
             "column 'lambda_bar' not found"),
            ("no_t_s", timeseries4(drop=("t_s",)), good4, "c3", "column 't_s' not found"),
            ("rows", timeseries4(n=39), good4, "c3", "column 't_s' differs: 39 vs 40 rows"),
            ("step", timeseries4(dt=0.04), good4, "c3", "column 't_s' differs at line 3: 0.04 vs 0.05"),
            ("ragged", "t_s,lambda_bar\n0,1\n0.1\n", good4, "c3", "line 3 has 1 fields, expected 2"),
        ]:
            d = os.path.join(self.tmp, name)
            os.makedirs(d)
            self.tmp, saved = d, self.tmp
            try:
                c3, c4 = self.pair(csv3=csv3, csv4=csv4)
            finally:
                self.tmp = saved
            rc, out, err = run(PLOT4, "--case3", c3, "--case4", c4, "--out", png)
            self.assertEqual(rc, 2, name)
            self.assertIn(os.path.join(d, where, "timeseries.csv"), err, name)
            self.assertIn(what, err, name)
            self.assertEqual(out, "", name)
            self.assertFalse(os.path.exists(png), name)
        c3, c4 = self.pair()
        rc, out, err = run(PLOT4, "--case3", c3, "--case4", os.path.join(self.tmp, "nope"), "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn(os.path.join(self.tmp, "nope") + ": run folder not found", err)
        os.unlink(os.path.join(c3, "summary.json"))
        rc, _, err = run(PLOT4, "--case3", c3, "--case4", c4, "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn(os.path.join(c3, "summary.json") + ": file not found", err)
        rc, _, err = run(PLOT4, "--case3", c4, "--out", png)
        self.assertEqual(rc, 2)
        self.assertIn("--case4", err)
        self.assertFalse(os.path.exists(png))


if __name__ == "__main__":
    unittest.main()
