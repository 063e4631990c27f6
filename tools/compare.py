#!/usr/bin/python3
"""Compare the summary metrics of several host_sim runs.

usage: compare.py DIR1 DIR2 ... [--markdown FILE]

Prints a table (rows: metric, columns: run's scenario) of DIR/summary.json
values; then, for the built-in paper scenarios among the runs, the paper's own
numbers (Sect. V: t_conv case 1 4.162 s, case 2 6.788 s, case 3 never with a
0.0328 1/m residual, case 4 1.644 s) next to this run's; then the comparisons
the paper makes, for each pair present (active / its baseline):
  case 1 vs case 2 (paper-1, paper-2)   and   case 4 vs case 3 (paper-4, paper-3)
  t_conv ratio (baseline / active), lambda_bar_mean ratio (active / baseline),
  with the paper's ratio where it has one. null t_conv_s means "never" (+inf).
No ratio is printed between runs the paper does not compare.
With --markdown FILE the same content is also written as Markdown (written to a
temporary file and renamed, so FILE is never half-written).
Exit codes: 0 ok, 2 bad usage or a missing/malformed summary.json field.
"""

import argparse
import math
import os
import sys

sys.dont_write_bytecode = True  # keep tools/ free of __pycache__
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runio  # noqa: E402
from runio import RunError  # noqa: E402

# Fields every summary.json must carry (name -> allow null).
REQUIRED = (("t_conv_s", True), ("lambda_bar_mean", False))
# Preferred row order; any other numeric top-level field is appended after these.
ORDER = ("seed", "duration_s", "t_conv_s", "lambda_bar_mean", "lambda_min_mean", "e_L_final", "e_F_final",
         "lambda6B_min", "scale_err_final", "wall_s", "rtf")
SKIP = ("scenario", "chi_tilde_final")
# The paper's figures (Sect. V-A, V-B): t_conv [s] (inf: never) and the residual max|chi_tilde| [1/m].
PAPER = {"paper-1": ("case 1", 4.162, None), "paper-2": ("case 2", 6.788, None),
         "paper-3": ("case 3", math.inf, 0.0328), "paper-4": ("case 4", 1.644, None)}
# The pairs the paper compares: (active, baseline).
PAIRS = (("paper-1", "paper-2"), ("paper-4", "paper-3"))


class Run(object):
    def __init__(self, run_dir):
        self.dir = run_dir
        self.path = runio.summary_path(run_dir)
        s = runio.load_summary(run_dir)
        self.summary = s
        sc = s.get("scenario")
        if not isinstance(sc, str) or not sc:
            raise RunError("%s: field 'scenario' is %r, expected a non-empty string" % (self.path, sc))
        self.scenario = sc
        for key, nullable in REQUIRED:
            if key not in s:
                raise RunError("%s: field '%s' not found (expected a number%s)"
                               % (self.path, key, " or null" if nullable else ""))
            if s[key] is None and not nullable:
                raise RunError("%s: field '%s' is null, expected a number" % (self.path, key))
        self.values = {}
        for key, v in s.items():
            if key in SKIP:
                continue
            if isinstance(v, dict):
                # a group of metrics (e.g. consensus_err_final): one row per member, 'key.member';
                # a per-agent list in it (link.held_age_max_s) as its largest value, 'key.member (max)'
                for sub, x in v.items():
                    if isinstance(x, list):
                        if not all(runio.is_number(e) for e in x):
                            raise RunError("%s: field '%s.%s' is a list with a non-number, expected numbers"
                                           % (self.path, key, sub))
                        self.values["%s.%s (max)" % (key, sub)] = float(max(x)) if x else None
                        continue
                    if x is not None and not runio.is_number(x):
                        raise RunError("%s: field '%s.%s' is %s %r, expected a number or null"
                                       % (self.path, key, sub, type(x).__name__, x))
                    self.values[key + "." + sub] = runio.metric(s, key + "." + sub, self.path)
                continue
            if v is not None and not runio.is_number(v):
                raise RunError("%s: field '%s' is %s %r, expected a number or null"
                               % (self.path, key, type(v).__name__, v))
            self.values[key] = runio.metric(s, key, self.path)
        ct = s.get("chi_tilde_final", {})
        if ct is None:
            ct = {}
        if not isinstance(ct, dict):
            raise RunError("%s: field 'chi_tilde_final' is %s, expected an object {edge: number}"
                           % (self.path, type(ct).__name__))
        self.chi_tilde = {}
        for edge, v in ct.items():
            if not runio.is_number(v):
                raise RunError("%s: field 'chi_tilde_final.%s' is %s %r, expected a number"
                               % (self.path, edge, type(v).__name__, v))
            self.chi_tilde[edge] = float(v)


def fmt(key, v, raw=None):
    """Format one table cell; raw is the JSON value (ints stay ints)."""
    if v is None:
        return "n/a"
    if math.isinf(v) and key in runio.NULL_IS_INF:
        return "never"
    if isinstance(raw, int) and not isinstance(raw, bool):
        return "%d" % raw
    return "%.4g" % v


def ratio_text(num, den, what_num, what_den):
    """num / den with never(+inf)/zero awareness -> (text, value or None)."""
    if num is None or den is None:
        return "n/a (metric missing)", None
    if math.isinf(num) and math.isinf(den):
        return "n/a (neither %s nor %s converged)" % (what_num, what_den), None
    if math.isinf(num):
        return "inf (%s never converged)" % what_num, math.inf
    if math.isinf(den):
        return "0 (%s never converged)" % what_den, 0.0
    if den == 0.0:
        return ("n/a (both zero)", None) if num == 0.0 else ("inf (%s is zero)" % what_den, math.inf)
    r = num / den
    return "%.3f" % r, r


def build(runs):
    """Return (header, rows, derived) where rows are [metric, v1, v2, ...] lists of strings."""
    labels = [r.scenario for r in runs]
    if len(set(labels)) != len(labels):
        labels = ["%s (%s)" % (r.scenario, r.dir) for r in runs]
    keys = [k for k in ORDER if any(k in r.values for r in runs)]
    for r in runs:
        for k in r.values:
            if k not in keys:
                keys.append(k)
    rows = []
    for k in keys:
        rows.append([k] + [fmt(k, r.values[k], r.summary.get(k)) if k in r.values else "-" for r in runs])
    edges = []
    for r in runs:
        for e in r.chi_tilde:
            if e not in edges:
                edges.append(e)
    if edges:
        rows.append(["max|chi_tilde_final|"] +
                    ["%.4g" % max(abs(x) for x in r.chi_tilde.values()) if r.chi_tilde else "-" for r in runs])
        for e in edges:
            rows.append(["chi_tilde_final[%s]" % e] +
                        ["%.4g" % r.chi_tilde[e] if e in r.chi_tilde else "-" for r in runs])
    return ["metric"] + labels, rows, paper_rows(runs) + pair_rows(runs)


def max_chi(run):
    return max(abs(x) for x in run.chi_tilde.values()) if run.chi_tilde else None


def paper_rows(runs):
    """(what, this run, the paper) for each built-in paper scenario among the runs."""
    out = []
    for r in runs:
        if r.scenario not in PAPER:
            continue
        case, t_p, chi_p = PAPER[r.scenario]
        out.append(("%s (%s): t_conv_s" % (case, r.scenario), fmt("t_conv_s", r.values.get("t_conv_s")),
                    fmt("t_conv_s", t_p)))
        if chi_p is not None:
            m = max_chi(r)
            out.append(("%s (%s): max abs chi_tilde_final [1/m]" % (case, r.scenario),
                        "-" if m is None else "%.4g" % m, "%.4g" % chi_p))
    return out


def pair_rows(runs):
    """The paper's comparisons, for each of its pairs whose two runs are both given."""
    by = {}
    for r in runs:
        by.setdefault(r.scenario, r)
    out = []
    for act, base in PAIRS:
        if act not in by or base not in by:
            continue
        a, b = by[act], by[base]
        ca, cb = PAPER[act][0], PAPER[base][0]
        t, _ = ratio_text(b.values.get("t_conv_s"), a.values.get("t_conv_s"), base, act)
        tp, _ = ratio_text(PAPER[base][1], PAPER[act][1], cb, ca)
        out.append(("%s vs %s: t_conv ratio (%s / %s)" % (ca, cb, base, act), t, tp))
        t, _ = ratio_text(a.values.get("lambda_bar_mean"), b.values.get("lambda_bar_mean"), act, base)
        out.append(("%s vs %s: lambda_bar_mean ratio (%s / %s)" % (ca, cb, act, base), t, "-"))
    return out




def render_text(header, rows, derived):
    table = [header] + rows
    w = [max(len(row[c]) for row in table) for c in range(len(header))]
    lines = []
    for n, row in enumerate(table):
        cells = [row[0].ljust(w[0])] + [row[c].rjust(w[c]) for c in range(1, len(row))]
        lines.append("  ".join(cells).rstrip())
        if n == 0:
            lines.append("  ".join("-" * x for x in w))
    if derived:
        lines.append("")
        wd = max(len(a) for a, _, _ in derived)
        w1 = max(len(b) for _, b, _ in derived)
        lines.append("%s  %s  %s" % ("against the paper".ljust(wd), "this run".rjust(w1), "paper"))
        for a, b, c in derived:
            lines.append("%s: %s  %s" % (a.ljust(wd), b.rjust(w1), c))
    return "\n".join(lines) + "\n"


def md_cell(s):
    return s.replace("|", "\\|")


def render_markdown(header, rows, derived, dirs):
    out = ["# adse run comparison", ""]
    out.append("Runs: " + ", ".join("`%s`" % d for d in dirs))
    out.append("")
    out.append("| " + " | ".join(md_cell(h) for h in header) + " |")
    out.append("|" + "|".join(["---"] + ["---:"] * (len(header) - 1)) + "|")
    for row in rows:
        out.append("| " + " | ".join(md_cell(c) for c in row) + " |")
    if derived:
        out.append("")
        out.append("## Against the paper (Spica & Robuffo Giordano, IROS 2016, Sect. V)")
        out.append("")
        out.append("| | this run | paper |")
        out.append("|---|---:|---:|")
        for a, b, c in derived:
            out.append("| %s | %s | %s |" % (md_cell(a), md_cell(b), md_cell(c)))
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description="Compare summary.json metrics of host_sim runs.")
    ap.add_argument("dirs", nargs="+", metavar="DIR", help="run folders (host_sim run --out DIR)")
    ap.add_argument("--markdown", metavar="FILE", help="also write the comparison as a Markdown file")
    args = ap.parse_args(argv)
    try:
        runs = [Run(d) for d in args.dirs]
    except RunError as e:
        sys.stderr.write("compare.py: error: %s\n" % e)
        return runio.EXIT_USAGE
    header, rows, derived = build(runs)
    text = render_text(header, rows, derived)
    if args.markdown:
        try:
            runio.atomic_write_text(args.markdown, render_markdown(header, rows, derived, args.dirs))
        except OSError as e:
            sys.stderr.write("compare.py: error: %s: cannot write the Markdown file: %s\n" % (args.markdown, e))
            return runio.EXIT_USAGE
    sys.stdout.write(text)
    return runio.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
