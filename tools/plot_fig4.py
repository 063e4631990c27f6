#!/usr/bin/python3
"""Plot the panels of Fig. 4 of Spica & Robuffo Giordano (IROS 2016) for two host_sim runs.

usage: plot_fig4.py --case3 DIR3 --case4 DIR4 --out FILE [--width IN] [--label3 TEXT] [--label4 TEXT]

Output format from the extension of --out (.png, .pdf, .svg), --width in inches (figstyle.py).

case 3 (formation control only, red) is drawn against case 4 (formation control plus
null-space observability maximization, blue), in a 2x3 grid like the paper:
  (a) observability index lambda_bar (solid) and smallest eigenvalue lambda_1 (dashed), log y;
      grey band: the interval where case 4's k_E_0 > 0.5
  (b) SfM error chi_tilde of every reciprocal edge, +-0.01 1/m threshold lines and a
      vertical dashed line at each case's t_conv_s (summary.json; null = never converged)
  (c) adaptive gain k_E (top) and common rotation command w_lambda (bottom): agent 0,
      with a thin band min..max over all agents
  (d) formation error e_F, log y
  (e) bearing localization error e_L, log y
  (f) smallest non-zero eigenvalue lambda_6^B of B_G^T B_G
Prints one line with the mean of lambda_bar over the rows of the k_E_0 > 0.5 interval
for both runs and their ratio (case 4 / case 3, about 25 in the paper).
Columns are selected by name. Required: t_s and lambda_bar in both runs, k_E_0 in
case 4, and the same t_s grid in both runs; a panel whose other columns are absent
from both runs is left empty with a warning. Exit codes: 0 ok, 2 bad usage, missing
folder/file, missing required column, different t_s grids or malformed data.
"""

import argparse
import math
import os
import re
import sys
import warnings

sys.dont_write_bytecode = True  # keep tools/ free of __pycache__
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runio  # noqa: E402
from runio import RunError  # noqa: E402
import plot_fig3 as fig3  # noqa: E402  (positive(), log_limits(), panel_chi())
import figstyle  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

PROG = "plot_fig4.py"
COLORS = ("tab:red", "tab:blue")  # case 3, case 4 (as in the paper)
K_E_ACTIVE = 0.5  # "the optimization is mostly active being k_E > 0.5" (Sect. V-B)
T_TOL = 1e-9  # s, two t_s values closer than this are the same instant
PAPER_T_CONV_4 = 1.644  # s, Sect. V-B (case 3 never converges)
AGENT_COL = re.compile(r"^(k_E|w_lambda)_(\d+)$")


def warn(msg):
    sys.stderr.write("%s: warning: %s\n" % (PROG, msg))


class Case(fig3.Case):
    """A run folder, as for Fig. 3, plus the per-agent columns of the formation runs."""

    def __init__(self, run_dir, label, n):
        fig3.Case.__init__(self, run_dir, label, n)
        self.csv = runio.timeseries_path(run_dir)

    def require(self, name, what):
        if name not in self.index:
            raise RunError("%s: column '%s' not found (expected %s; header has: %s)"
                           % (self.csv, name, what, ", ".join(self.cols[:8]) +
                              (", ..." if len(self.cols) > 8 else "")))

    def edges(self):
        """chitilde_I_J columns as [(edge, values)], in header order."""
        return [(c[len("chitilde_"):], self.data[:, k]) for k, c in enumerate(self.cols)
                if c.startswith("chitilde_")]

    def agents(self, name):
        """Per-agent columns NAME_<i> (k_E_0, k_E_1, ...) as a (rows x agents) array, or None."""
        ks = sorted((int(m.group(2)), k) for k, c in enumerate(self.cols)
                    for m in [AGENT_COL.match(c)] if m and m.group(1) == name)
        return self.data[:, [k for _, k in ks]] if ks else None


def check_grids(c3, c4):
    """Both runs must have the same t_s column, so the interval picks the same rows."""
    if len(c3.t) != len(c4.t):
        raise RunError("%s, %s: column 't_s' differs: %d vs %d rows (expected the same time grid in both runs)"
                       % (c3.csv, c4.csv, len(c3.t), len(c4.t)))
    bad = np.nonzero(~(np.abs(c3.t - c4.t) <= T_TOL * np.maximum(1.0, np.abs(c4.t))))[0]
    if bad.size:
        k = int(bad[0])
        raise RunError("%s, %s: column 't_s' differs at line %d: %r vs %r (expected the same time grid in both runs)"
                       % (c3.csv, c4.csv, k + 2, float(c3.t[k]), float(c4.t[k])))


def active_interval(c3, c4):
    """Row range [i0, i1] from the first to the last row where case 4's k_E_0 > 0.5, or None.

    Returns (i0, i1, means, ratio) with means = (case 4, case 3) over rows i0..i1.
    """
    k_e = c4.col("k_E_0")
    on = np.nonzero(k_e > K_E_ACTIVE)[0]
    if on.size == 0:
        return None
    i0, i1 = int(on[0]), int(on[-1])
    off = int(np.count_nonzero(~(k_e[i0:i1 + 1] > K_E_ACTIVE)))
    if off:
        warn("%s: k_E_0 is <= %g in %d of the %d rows between t = %g and %g s; they are included in the interval"
             % (c4.csv, K_E_ACTIVE, off, i1 - i0 + 1, c4.t[i0], c4.t[i1]))
    means = []
    for c in (c4, c3):
        y = c.col("lambda_bar")[i0:i1 + 1]
        bad = np.nonzero(~np.isfinite(y))[0]
        if bad.size:
            raise RunError("%s: line %d, column 'lambda_bar': %r inside the k_E_0 > %g interval "
                           "(expected a finite number)" % (c.csv, i0 + int(bad[0]) + 2, float(y[bad[0]]),
                                                           K_E_ACTIVE))
        means.append(float(np.mean(y)))
    if means[1] != 0.0:
        ratio = means[0] / means[1]
    else:
        ratio = math.nan if means[0] == 0.0 else math.copysign(math.inf, means[0])
    return i0, i1, means, ratio


def ratio_line(c4, interval):
    if interval is None:
        return ("lambda_bar mean while k_E > %g (case 4): n/a (case 4's k_E_0 never exceeds %g)"
                % (K_E_ACTIVE, K_E_ACTIVE))
    i0, i1, (m4, m3), ratio = interval
    return ("lambda_bar mean while k_E > %g (case 4, t in [%.6g, %.6g] s): case 4 %.12g, case 3 %.12g, ratio %.12g"
            % (K_E_ACTIVE, c4.t[i0], c4.t[i1], m4, m3, ratio))


def empty_panel(ax, title, names):
    ax.set_title(title)
    ax.text(0.5, 0.5, "no column %s in either run" % " / ".join(names), ha="center", va="center",
            transform=ax.transAxes, fontsize=9, color="0.4")
    ax.tick_params(bottom=False, left=False, labelbottom=False, labelleft=False)
    warn("panel skipped: no column %s in either run" % " / ".join(names))
    return False


def panel_lambda(ax, cases, c4, interval):
    arrays = []
    if interval is not None:
        i0, i1, _, ratio = interval
        ax.axvspan(c4.t[i0], c4.t[i1], color="0.88", lw=0, zorder=0,
                   label=r"case 4 $k_E > %g$: t in [%g, %g] s, mean $\bar\lambda$ ratio %.3g"
                         % (K_E_ACTIVE, c4.t[i0], c4.t[i1], ratio))
    for c, color in zip(cases, COLORS):
        y = fig3.positive(c.col("lambda_bar"))
        ax.plot(c.t, y, color=color, lw=1.3, ls="-", label=r"%s: $\bar\lambda$" % c.label)
        arrays.append(y)
        l1 = c.col("lambda_1")
        if l1 is not None:
            y = fig3.positive(l1)
            ax.plot(c.t, y, color=color, lw=1.0, ls="--", label=r"%s: $\lambda_1$" % c.label)
            arrays.append(y)
    ax.set_yscale("log")
    fig3.log_limits(ax, arrays)
    ax.set_title(r"(a) observability index $\bar\lambda$ (solid), smallest eigenvalue $\lambda_1$ (dashed)")
    ax.set_ylabel(r"$\bar\lambda$, $\lambda_1$  [m$^2$/s$^2$]")
    return True


def panel_chi(ax, cases):
    drawn, names = fig3.panel_chi(ax, cases, COLORS, paper=False)
    if not drawn:
        return empty_panel(ax, r"(b) SfM estimation error $\tilde\chi = \hat\chi - \chi$", names)
    ax.axvline(PAPER_T_CONV_4, color=COLORS[1], ls=":", lw=1.0, label="paper case 4: %.3f s (case 3: never)"
               % PAPER_T_CONV_4)
    return True


def panel_agents(ax, cases, name, title, ylabel, threshold=None):
    """Agent 0's NAME_0 as a line, plus a thin min..max band over all agents NAME_<i>."""
    if not any(c.agents(name) is not None for c in cases):
        return empty_panel(ax, title, ("%s_0" % name,))
    for c, color in zip(cases, COLORS):
        y0, all_agents = c.col(name + "_0"), c.agents(name)
        if all_agents is not None and all_agents.shape[1] > 1:
            with np.errstate(invalid="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-nan rows give nan, not a warning
                lo, hi = np.nanmin(all_agents, axis=1), np.nanmax(all_agents, axis=1)
        else:
            lo = hi = None
        if lo is not None and np.any(hi > lo):  # no band (nor legend entry) when all agents agree
            ax.fill_between(c.t, lo, hi, color=color, alpha=0.18, lw=0,
                            label="%s: min..max over %d agents" % (c.label, all_agents.shape[1]))
        if y0 is not None:
            ax.plot(c.t, y0, color=color, lw=1.2, label="%s: agent 0" % c.label)
    if threshold is not None:
        ax.axhline(threshold, color="0.3", lw=0.8, ls=":", label="%s = %g" % (name, threshold))
    ax.set_title(title)
    ax.set_ylabel(ylabel)
    return True


def panel_simple(ax, cases, name, title, ylabel, log):
    arrays = []
    for c, color in zip(cases, COLORS):
        y = c.col(name)
        if y is None:
            continue
        y = fig3.positive(y) if log else y
        ax.plot(c.t, y, color=color, lw=1.2, label=c.label)
        arrays.append(y)
    if not arrays:
        return empty_panel(ax, title, (name,))
    if log:
        ax.set_yscale("log")
        fig3.log_limits(ax, arrays, decades=8.0)
    ax.set_title(title)
    ax.set_ylabel(ylabel)
    return True


def build_figure(c3, c4, interval, width):
    cases = (c3, c4)
    fig = plt.figure(figsize=(width, 0.55 * width + 0.5))
    gs = fig.add_gridspec(2, 3)
    gs_c = gs[0, 2].subgridspec(2, 1, hspace=0.06)
    ax_a, ax_b = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])
    ax_ck = fig.add_subplot(gs_c[0])
    ax_cw = fig.add_subplot(gs_c[1])  # same x limits as ax_ck (set below), not shared: empty panels clear ticks
    ax_d, ax_e, ax_f = (fig.add_subplot(gs[1, k]) for k in range(3))
    drawn = [
        (ax_a, panel_lambda(ax_a, cases, c4, interval)),
        (ax_b, panel_chi(ax_b, cases)),
        (ax_ck, panel_agents(ax_ck, cases, "k_E", r"(c) adaptive gain $k_E$ (top), rotation command "
                                                  r"$w_{\bar\lambda}$ (bottom)", r"$k_E$  [-]", K_E_ACTIVE)),
        (ax_cw, panel_agents(ax_cw, cases, "w_lambda", "", r"$w_{\bar\lambda}$  [rad/s]")),
        (ax_d, panel_simple(ax_d, cases, "e_F", r"(d) formation (bearing) error $e_F$", r"$\|e_F\|$  [-]", True)),
        (ax_e, panel_simple(ax_e, cases, "e_L", r"(e) bearing localization error $e_L$", r"$\|e_L\|$  [-]", True)),
        (ax_f, panel_simple(ax_f, cases, "lambda6B",
                            r"(f) smallest non-zero eigenvalue $\lambda_6^B$ of $B_G^T B_G$",
                            r"$\lambda_6^B$  [-]", False)),
    ]
    t0, t1 = float(np.nanmin(c4.t)), float(np.nanmax(c4.t))  # same grid in both runs
    for ax, ok in drawn:
        if not ok:
            continue
        if ax is not ax_ck:
            ax.set_xlabel("time t  [s]")
        else:
            ax.tick_params(labelbottom=False)
        ax.grid(True, which="major", alpha=0.35)
        ax.legend(fontsize=5.0 if width < 5 else 5.5, loc="best", framealpha=0.85)
        if t1 > t0:
            ax.set_xlim(t0, t1)
    fig.suptitle("Fig. 4: %s (red) vs %s (blue)" % (c3.label, c4.label))
    fig.tight_layout()
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot Fig. 4 panels for two host_sim runs.")
    ap.add_argument("--case3", required=True, metavar="DIR", help="run folder of case 3 (formation only, red)")
    ap.add_argument("--case4", required=True, metavar="DIR",
                    help="run folder of case 4 (formation + active perception, blue)")
    figstyle.add_args(ap, "fig4.png")
    ap.add_argument("--label3", help="legend label of case 3 (default: 'case 3: SCENARIO')")
    ap.add_argument("--label4", help="legend label of case 4 (default: 'case 4: SCENARIO')")
    args = ap.parse_args(argv)
    bad = figstyle.check_args(args)
    if bad:
        sys.stderr.write("%s: error: %s\n" % (PROG, bad))
        return runio.EXIT_USAGE
    try:
        c3, c4 = Case(args.case3, args.label3, 3), Case(args.case4, args.label4, 4)
        for c in (c3, c4):
            c.require("lambda_bar", "the observability index")
        c4.require("k_E_0", "agent 0's adaptive gain k_E, which sets the lambda_bar interval")
        check_grids(c3, c4)
        interval = active_interval(c3, c4)
    except RunError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return runio.EXIT_USAGE
    if interval is None:
        warn("%s: k_E_0 never exceeds %g; no interval to average lambda_bar over" % (c4.csv, K_E_ACTIVE))
    fig = build_figure(c3, c4, interval, args.width)
    try:
        figstyle.save(fig, args.out)
    except (OSError, ValueError) as e:
        sys.stderr.write("%s: error: %s: cannot write the figure: %s\n" % (PROG, args.out, e))
        return runio.EXIT_USAGE
    print(ratio_line(c4, interval))
    print("wrote %s" % args.out)
    return runio.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
