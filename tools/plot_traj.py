#!/usr/bin/python3
"""The team's motion in one host_sim run: top view (x-y) and side view (x-z), true against estimated.

usage: plot_traj.py RUN_DIR [--scenario FILE.json] [--out FILE] [--width IN]

RUN_DIR/trajectories.csv (host_sim/README.md): true poses in the world frame W, each agent's
estimate in the team's common estimate frame. That frame is W only up to a translation and a
yaw, so at every row the estimates are aligned to the truth by the least-squares yaw and
translation (no scale: the scale is what the team estimates, and its error stays visible).
Drawn per agent: the true path (solid), the aligned estimate (dashed), start (o), end (square),
the yaw at the end (true: solid arrow, estimated: dashed); the bearing graph at the final true
positions (edges of --scenario FILE, e.g. `host_sim show paper-1`; without it the reciprocal
edges of summary.json). Exit codes: 0 ok, 2 bad usage or input.
"""

import argparse
import json
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runio  # noqa: E402
from runio import RunError  # noqa: E402
import figstyle  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def poses(cols, data):
    """True and estimated poses: arrays (rows x agents x 4) of x, y, z, psi."""
    idx = {c: k for k, c in enumerate(cols)}
    n = 0
    while "x_%d" % n in idx:
        n += 1
    if n < 2:
        raise RunError("trajectories.csv: expected columns x_0, y_0, z_0, psi_0, ... for at least 2 agents")
    def take(fmt):
        try:
            return np.stack([data[:, [idx[f % i] for f in fmt]] for i in range(n)], axis=1)
        except KeyError as e:
            raise RunError("trajectories.csv: column %s not found" % e)
    return (data[:, idx["t_s"]], take(("x_%d", "y_%d", "z_%d", "psi_%d")),
            take(("xh_%d", "yh_%d", "zh_%d", "psih_%d")))


def align(true, est):
    """est rotated about z and translated onto true, per row (least squares, no scale)."""
    out = est.copy()
    for k in range(true.shape[0]):
        p, q = true[k, :, :3], est[k, :, :3]
        pc, qc = p - p.mean(axis=0), q - q.mean(axis=0)
        # the yaw th maximising sum p_xy . R(th) q_xy
        s = np.sum(qc[:, 0] * pc[:, 1] - qc[:, 1] * pc[:, 0])
        c = np.sum(qc[:, 0] * pc[:, 0] + qc[:, 1] * pc[:, 1])
        th = np.arctan2(s, c)
        R = np.array([[np.cos(th), -np.sin(th), 0.0], [np.sin(th), np.cos(th), 0.0], [0.0, 0.0, 1.0]])
        out[k, :, :3] = (qc @ R.T) + p.mean(axis=0)
        out[k, :, 3] = est[k, :, 3] + th
    return out


def graph_edges(run_dir, scenario):
    """(edges as (i, j) pairs, True if directed sensing edges, False if only the reciprocal ones)."""
    if scenario:
        try:
            with open(scenario, encoding="utf-8") as f:
                return [tuple(e) for e in json.load(f)["edges"]], True
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise RunError("%s: cannot read the scenario's edges: %s" % (scenario, e))
    chi = runio.load_summary(run_dir).get("chi_tilde_final", {})
    return [tuple(int(x) for x in k.split("-")) for k in chi], False


def draw_view(ax, true, est, edges, axes_ij, names):
    a, b = axes_ij
    n = true.shape[1]
    drawn = set()
    for (i, j) in edges:
        if (j, i) in drawn or i >= n or j >= n:
            continue
        drawn.add((i, j))
        recip = (j, i) in edges
        ax.plot(true[-1, [i, j], a], true[-1, [i, j], b], color="0.55", lw=0.9 if recip else 0.5,
                ls="-" if recip else ":", zorder=1)
    for i in range(n):
        col = "C%d" % i
        ax.plot(true[:, i, a], true[:, i, b], color=col, lw=1.1, label="agent %d" % i if a == 0 and b == 1 else None)
        ax.plot(est[:, i, a], est[:, i, b], color=col, lw=0.9, ls="--")
        ax.plot(true[0, i, a], true[0, i, b], "o", color=col, ms=3.5, mfc="white")
        ax.plot(true[-1, i, a], true[-1, i, b], "s", color=col, ms=3.5)
        if b == 1:  # yaw arrows in the top view
            for p, ls in ((true[-1, i], "-"), (est[-1, i], "--")):
                ax.annotate("", xy=(p[0] + 0.45 * np.cos(p[3]), p[1] + 0.45 * np.sin(p[3])), xytext=(p[0], p[1]),
                            arrowprops=dict(arrowstyle="->", color=col, lw=0.8, ls=ls))
    ax.set_xlabel("%s  [m]" % names[a])
    ax.set_ylabel("%s  [m]" % names[b])
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)


def build(run_dir, scenario, width):
    cols, data = runio.load_trajectories(run_dir)
    t, true, est = poses(cols, data)
    est = align(true, est)
    edges, directed = graph_edges(run_dir, scenario)
    name = runio.load_summary(run_dir).get("scenario", os.path.basename(os.path.normpath(run_dir)))
    fig, axes = plt.subplots(1, 2, figsize=(width, 0.5 * width + (1.0 if width < 5.0 else 0.6)))
    draw_view(axes[0], true, est, edges, (0, 1), "xyz")
    draw_view(axes[1], true, est, edges, (0, 2), "xyz")
    axes[0].set_title("top view (x-y)")
    axes[1].set_title("side view (x-z)")
    from matplotlib.lines import Line2D
    narrow = width < 5.0
    keys = [Line2D([], [], color="k", lw=1.1, label="true"),
            Line2D([], [], color="k", ls="--", lw=0.9, label="estimate (aligned)"),
            Line2D([], [], color="0.55", lw=0.9, label="graph at t = %.0f s%s" % (t[-1], "" if directed else
                                                                                   " (reciprocal)"))]
    h, _ = axes[0].get_legend_handles_labels()
    ncol = 3 if narrow else 5
    fig.legend(handles=keys + h, loc="lower center", ncol=ncol, frameon=False, columnspacing=1.0)
    rows = -(-(len(keys) + len(h)) // ncol)
    fig.suptitle("%s: %.0f s, o start, square end" % (name, t[-1]))
    fig.tight_layout(rect=(0, (0.075 if narrow else 0.05) * rows + 0.02, 1, 1))
    return fig


def animate(run_dir, scenario, width, path, max_frames=120, fps=10):
    """A GIF of the team from above: true positions (filled), aligned estimates (hollow), the
    graph, trails of the last seconds. At most max_frames frames, evenly over the run."""
    from matplotlib import animation
    cols, data = runio.load_trajectories(run_dir)
    t, true, est = poses(cols, data)
    est = align(true, est)
    edges, _ = graph_edges(run_dir, scenario)
    n = true.shape[1]
    idx = np.unique(np.linspace(0, len(t) - 1, min(max_frames, len(t))).round().astype(int))
    fig, ax = plt.subplots(figsize=(width, width))
    pts = np.concatenate([true[:, :, :2].reshape(-1, 2), est[:, :, :2].reshape(-1, 2)])
    lo, hi = pts.min(axis=0) - 0.5, pts.max(axis=0) + 0.5
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("x  [m]")
    ax.set_ylabel("y  [m]")
    links = [ax.plot([], [], color="0.6", lw=0.7, zorder=1)[0] for _ in edges]
    trails = [ax.plot([], [], color="C%d" % i, lw=0.8)[0] for i in range(n)]
    now_t = [ax.plot([], [], "o", color="C%d" % i, ms=6)[0] for i in range(n)]
    now_e = [ax.plot([], [], "o", color="C%d" % i, ms=9, mfc="none")[0] for i in range(n)]
    title = ax.set_title("")

    def frame(k):
        r = idx[k]
        first = int(np.searchsorted(t, t[r] - 3.0, side="left"))  # the trail: the last 3 s
        for (i, j), ln in zip(edges, links):
            ln.set_data(true[r, [i, j], 0], true[r, [i, j], 1])
        for i in range(n):
            trails[i].set_data(true[first:r + 1, i, 0], true[first:r + 1, i, 1])
            now_t[i].set_data([true[r, i, 0]], [true[r, i, 1]])
            now_e[i].set_data([est[r, i, 0]], [est[r, i, 1]])
        title.set_text("t = %.2f s (filled: true, ring: estimate)" % t[r])
        return links + trails + now_t + now_e + [title]

    anim = animation.FuncAnimation(fig, frame, frames=len(idx), blit=False)
    anim.save(path, writer=animation.PillowWriter(fps=fps))
    plt.close(fig)
    return len(idx)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Trajectory figure of one host_sim run.")
    ap.add_argument("run_dir", metavar="RUN_DIR")
    ap.add_argument("--scenario", metavar="FILE.json", help="the run's scenario document (its edges)")
    figstyle.add_args(ap, "trajectories.png")
    ap.add_argument("--gif", metavar="FILE.gif", help="also an animation of the team from above (GIF)")
    ap.add_argument("--gif-frames", type=int, default=120, metavar="N", help="most frames of the GIF (default 120)")
    args = ap.parse_args(argv)
    if args.gif is not None and (not args.gif.endswith(".gif") or args.gif_frames < 2):
        sys.stderr.write("plot_traj.py: error: --gif wants a FILE.gif and --gif-frames >= 2\n")
        return runio.EXIT_USAGE
    bad = figstyle.check_args(args)
    if bad:
        sys.stderr.write("plot_traj.py: error: %s\n" % bad)
        return runio.EXIT_USAGE
    try:
        fig = build(args.run_dir, args.scenario, args.width)
    except RunError as e:
        sys.stderr.write("plot_traj.py: error: %s\n" % e)
        return runio.EXIT_USAGE
    try:
        figstyle.save(fig, args.out)
    except (OSError, ValueError) as e:
        sys.stderr.write("plot_traj.py: error: %s: cannot write: %s\n" % (args.out, e))
        return runio.EXIT_USAGE
    print("wrote %s" % args.out)
    if args.gif is not None:
        try:
            k = animate(args.run_dir, args.scenario, min(args.width, 5.0), args.gif, args.gif_frames)
        except (OSError, ValueError) as e:
            sys.stderr.write("plot_traj.py: error: %s: cannot write: %s\n" % (args.gif, e))
            return runio.EXIT_USAGE
        print("wrote %s (%d frames)" % (args.gif, k))
    return runio.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
