#!/usr/bin/python3
"""Plot the panels of Fig. 3 of Spica & Robuffo Giordano (IROS 2016) for two host_sim runs.

usage: plot_fig3.py --case1 DIR1 --case2 DIR2 --out FILE [--width IN] [--label1 TEXT] [--label2 TEXT]

case 1 (the active strategy, blue) is drawn against case 2 (random motion, red):
  (a) observability index lambda_bar (solid) and smallest eigenvalue lambda_1 (dashed), log y
  (b) SfM error chi_tilde of every reciprocal edge, +-0.01 1/m threshold lines and a
      vertical dashed line at each case's t_conv_s (summary.json; null = never converged)
  (c) bearing localization error e_L, log y
  (d) smallest non-zero eigenvalue lambda_6^B of B_G^T B_G
The four panels that mean something in Scenario I (no formation: e_F, k_E and w_lambda are
Fig. 4's, plot_fig4.py). Panel (b) also marks the paper's convergence times (dotted: case 1
4.162 s, case 2 6.788 s, Sect. V-A). Output format from the extension of --out (.png, .pdf,
.svg), --width 3.5 (one column) or 7 (a page) inches, 8 pt fonts (figstyle.py).
Columns are selected by name; a panel whose columns are absent from both runs is
skipped with a warning. Exit codes: 0 ok, 2 bad usage, missing folder/file,
missing t_s column, malformed data or no Fig. 3 panel drawable.
"""

import argparse
import math
import os
import sys

sys.dont_write_bytecode = True  # keep tools/ free of __pycache__
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runio  # noqa: E402
from runio import RunError  # noqa: E402

import figstyle  # noqa: E402
import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

COLORS = ("tab:blue", "tab:red")
CHI_THRESHOLD = 0.01  # 1/m, Sect. V-A
PAPER_T_CONV = (4.162, 6.788)  # s, Sect. V-A: case 1 (active), case 2 (random)


class Case(object):
    def __init__(self, run_dir, label, n):
        self.dir = run_dir
        self.summary = runio.load_summary(run_dir)
        self.cols, self.data = runio.load_timeseries(run_dir)
        self.index = {c: k for k, c in enumerate(self.cols)}
        if "t_s" not in self.index:
            raise RunError("%s: column 't_s' not found (expected the time column; header has: %s)"
                           % (runio.timeseries_path(run_dir), ", ".join(self.cols[:8]) +
                              (", ..." if len(self.cols) > 8 else "")))
        self.t = self.data[:, self.index["t_s"]]
        sc = self.summary.get("scenario")
        self.label = label if label else "case %d: %s" % (n, sc if isinstance(sc, str) else os.path.basename(
            os.path.normpath(run_dir)))
        if "t_conv_s" in self.summary:
            self.t_conv = runio.metric(self.summary, "t_conv_s", runio.summary_path(run_dir))
        else:
            self.t_conv = None
            warn("%s: field 't_conv_s' not found; no convergence line for %s"
                 % (runio.summary_path(run_dir), self.label))

    def col(self, name):
        k = self.index.get(name)
        return None if k is None else self.data[:, k]

    def family(self, name):
        """Columns called NAME or NAME_<suffix>, as [(suffix, values)]."""
        out = []
        for c in self.cols:
            if c == name:
                out.append(("", self.data[:, self.index[c]]))
            elif c.startswith(name + "_"):
                out.append((c[len(name) + 1:], self.data[:, self.index[c]]))
        return out


def warn(msg):
    sys.stderr.write("plot_fig3.py: warning: %s\n" % msg)


def positive(y):
    y = np.array(y, dtype=float)
    y[~(y > 0) | ~np.isfinite(y)] = np.nan
    return y


def log_limits(ax, arrays, decades=6.0):
    """Keep a log axis readable: at most `decades` below the largest value."""
    vals = np.concatenate([a[np.isfinite(a) & (a > 0)] for a in arrays] or [np.array([])])
    if vals.size == 0:
        return
    top = float(vals.max())
    bottom = max(float(vals.min()), top * 10.0 ** (-decades))
    ax.set_ylim(10.0 ** math.floor(math.log10(bottom)), 10.0 ** math.ceil(math.log10(top) + 1e-9))


def panel_lambda(ax, cases):
    drawn, arrays = False, []
    for c, color in zip(cases, COLORS):
        lb, l1 = c.col("lambda_bar"), c.col("lambda_1")
        if lb is not None:
            y = positive(lb)
            ax.plot(c.t, y, color=color, lw=1.3, ls="-", label=r"%s: $\bar\lambda$" % c.label)
            arrays.append(y)
            drawn = True
        if l1 is not None:
            y = positive(l1)
            ax.plot(c.t, y, color=color, lw=1.0, ls="--", label=r"%s: $\lambda_1$" % c.label)
            arrays.append(y)
            drawn = True
    if drawn:
        ax.set_yscale("log")
        log_limits(ax, arrays)
        ax.set_title(r"(a) observability $\bar\lambda$ (solid), $\lambda_1$ (dashed)")
        ax.set_ylabel(r"$\bar\lambda$, $\lambda_1$  [m$^2$/s$^2$]")
    return drawn, ("lambda_bar", "lambda_1")


def panel_chi(ax, cases, colors=COLORS, paper=True):
    drawn = False
    amax = 0.0
    for c, color in zip(cases, colors):
        fam = c.family("chitilde")
        for n, (edge, y) in enumerate(fam):
            ax.plot(c.t, y, color=color, lw=0.9, alpha=0.85,
                    label=(r"%s: $\tilde\chi_{ij}$ (%d edges)" % (c.label, len(fam))) if n == 0 else None)
            fin = y[np.isfinite(y)]
            if fin.size:
                amax = max(amax, float(np.abs(fin).max()))
            drawn = True
    if not drawn:
        return False, ("chitilde_*",)
    ax.axhline(CHI_THRESHOLD, color="0.3", lw=0.8, ls=":")
    ax.axhline(-CHI_THRESHOLD, color="0.3", lw=0.8, ls=":", label=r"$\pm$%g 1/m" % CHI_THRESHOLD)
    for c, color in zip(cases, colors):
        if c.t_conv is None:
            continue
        if math.isinf(c.t_conv):
            ax.plot([], [], color=color, ls="--", lw=1.2, label="%s: never below threshold" % c.label)
        else:
            ax.axvline(c.t_conv, color=color, ls="--", lw=1.2,
                       label=r"%s: $t_{conv}$ = %.3f s" % (c.label, c.t_conv))
    if paper:
        for t_p, color, n in zip(PAPER_T_CONV, colors, (1, 2)):
            ax.axvline(t_p, color=color, ls=":", lw=1.0, label=r"paper case %d: %.3f s" % (n, t_p))
    # symlog: linear inside +-1e-3, logarithmic outside, so both the initial
    # error (~0.5 1/m) and the 0.01 1/m threshold band are readable.
    ax.set_yscale("symlog", linthresh=1e-3, linscale=0.5)
    if amax > 0:
        top = 10.0 ** math.ceil(math.log10(max(amax, 2 * CHI_THRESHOLD)) + 1e-9)
        ax.set_ylim(-top, top)
    ax.set_title(r"(b) SfM error $\tilde\chi = \hat\chi - \chi$")
    ax.set_ylabel(r"$\tilde\chi_{ij}$  [1/m]  (symlog)")
    return True, ("chitilde_*",)


def panel_simple(ax, cases, name, title, ylabel, log):
    drawn, arrays = False, []
    for c, color in zip(cases, COLORS):
        fam = c.family(name) if name in ("k_E", "w_lambda") else (
            [("", c.col(name))] if c.col(name) is not None else [])
        for n, (suffix, y) in enumerate(fam):
            y = positive(y) if log else y
            lab = c.label + (" (%s)" % suffix if suffix and len(fam) > 1 and n == 0 else "")
            ax.plot(c.t, y, color=color, lw=1.2, alpha=1.0 if len(fam) == 1 else 0.8,
                    label=lab if n == 0 else None)
            arrays.append(y)
            drawn = True
    if drawn:
        if log:
            ax.set_yscale("log")
            log_limits(ax, arrays, decades=8.0)
        ax.set_title(title)
        ax.set_ylabel(ylabel)
    return drawn, (name,)


PANELS = (
    ("a", lambda ax, cs: panel_lambda(ax, cs)),
    ("b", lambda ax, cs: panel_chi(ax, cs)),
    ("c", lambda ax, cs: panel_simple(ax, cs, "e_L", r"(c) bearing localization error $e_L$",
                                      r"$\|e_L\|$  [-]", True)),
    ("d", lambda ax, cs: panel_simple(ax, cs, "lambda6B",
                                      r"(d) rigidity eigenvalue $\lambda_6^B$ of $B_G^T B_G$",
                                      r"$\lambda_6^B$  [-]", False)),
)
def build_figure(cases, width):
    fig, axes = plt.subplots(2, 2, figsize=(width, 0.62 * width + 0.6), squeeze=False)
    flat = list(axes.ravel())
    n_fig3 = 0
    for (_, fn), ax in zip(PANELS, flat):
        ok, names = fn(ax, cases)
        if ok:
            n_fig3 += 1
            ax.set_xlabel("time t  [s]")
            ax.grid(True, which="major", alpha=0.35)
            ax.legend(loc="best", framealpha=0.85, fontsize=5.5 if width < 5 else 6.5)
            ts = np.concatenate([c.t for c in cases])
            ax.set_xlim(float(np.nanmin(ts)), float(np.nanmax(ts)))
        else:
            ax.set_axis_off()
            ax.text(0.5, 0.5, "no column %s" % " / ".join(names), ha="center", va="center", transform=ax.transAxes)
            warn("panel skipped: no column %s in either run" % " / ".join(names))
    fig.suptitle("Fig. 3: %s (blue) vs %s (red)" % (cases[0].label, cases[1].label))
    fig.tight_layout()
    return fig, n_fig3


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot Fig. 3 panels for two host_sim runs.")
    ap.add_argument("--case1", required=True, metavar="DIR", help="run folder of case 1 (active, blue)")
    ap.add_argument("--case2", required=True, metavar="DIR", help="run folder of case 2 (random, red)")
    figstyle.add_args(ap, "fig3.png")
    ap.add_argument("--label1", help="legend label of case 1 (default: 'case 1: SCENARIO')")
    ap.add_argument("--label2", help="legend label of case 2 (default: 'case 2: SCENARIO')")
    args = ap.parse_args(argv)
    bad = figstyle.check_args(args)
    if bad:
        sys.stderr.write("plot_fig3.py: error: %s\n" % bad)
        return runio.EXIT_USAGE
    try:
        cases = [Case(args.case1, args.label1, 1), Case(args.case2, args.label2, 2)]
    except RunError as e:
        sys.stderr.write("plot_fig3.py: error: %s\n" % e)
        return runio.EXIT_USAGE
    fig, n_fig3 = build_figure(cases, args.width)
    if n_fig3 == 0:
        plt.close(fig)
        sys.stderr.write("plot_fig3.py: error: %s, %s: none of the Fig. 3 columns (lambda_bar, lambda_1, "
                         "chitilde_*, e_L, lambda6B) found\n" % (runio.timeseries_path(args.case1),
                                                               runio.timeseries_path(args.case2)))
        return runio.EXIT_USAGE
    try:
        figstyle.save(fig, args.out)
    except (OSError, ValueError) as e:
        sys.stderr.write("plot_fig3.py: error: %s: cannot write the figure: %s\n" % (args.out, e))
        return runio.EXIT_USAGE
    print("wrote %s" % args.out)
    return runio.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
