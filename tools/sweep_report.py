"""The outputs of tools/sweep.py, built from the run folders alone: results.csv, stats.md,
stats.json, dist.png and cdf.png. A null t_conv_s / t_scale_1pct_s is "never" (+infinity)."""

import csv
import io
import json
import math
import os

import numpy as np

import figstyle
import runio

METRICS = ("t_scale_1pct_s", "t_conv_s")
NEVER = math.inf


def flatten(obj, prefix=""):
    out = {}
    for k, v in obj.items():
        if isinstance(v, dict):
            out.update(flatten(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def collect(out, runs, spec):
    """One row per run of the study (in the study's order): ok, failed (with the error) or missing."""
    rows = []
    for r in runs:
        d = os.path.join(out, "runs", r["id"])
        row = {"run_id": r["id"], "condition": r["condition"], "scenario": r["label"], "seed": r["seed"]}
        row.update({k: v for k, v in r["point"]})
        summ = _read_json(os.path.join(d, "summary.json"))
        fail = _read_json(os.path.join(d, "failed.json"))
        if summ is not None and summ.get("seed") == r["seed"]:
            row.update(status="ok", error="")
            summ = flatten(summ)
            summ["scenario_name"] = summ.pop("scenario", None)
            summ.pop("seed", None)
            row.update(summ)
        elif fail is not None:
            row.update(status="failed", error=fail.get("error", "?"))
        else:
            row.update(status="missing", error="not run yet")
        rows.append(row)
    return rows


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def table_text(rows, spec):
    cols = ["run_id", "condition", "scenario", "seed"] + [k for k, _ in spec["grid"]] + ["status", "error"]
    for row in rows:
        cols += [k for k in row if k not in cols]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for row in rows:
        w.writerow([_cell(row.get(c)) for c in cols])
    return buf.getvalue()


def t_value(row, key):
    v = row.get(key)
    return NEVER if v is None else float(v)


def quantile(sorted_vals, q):
    """Linear-interpolated quantile of sorted values that may end in +inf ("never")."""
    pos = (len(sorted_vals) - 1) * q
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(sorted_vals) - 1)
    a, b = sorted_vals[lo], sorted_vals[hi]
    if pos == lo or a == b:
        return a
    if math.isinf(b):
        return NEVER
    return a + (b - a) * (pos - lo)


def metric_stats(vals):
    v = sorted(vals)
    if not v:
        return {"n": 0, "never": 0, "median": None, "q1": None, "q3": None, "iqr": None}
    q1, med, q3 = quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75)
    return {"n": len(v), "never": sum(1 for x in v if math.isinf(x)), "median": med, "q1": q1, "q3": q3,
            "iqr": q3 - q1 if not math.isinf(q3) else NEVER}


def conditions(rows):
    names = []
    for r in rows:
        if r["condition"] not in names:
            names.append(r["condition"])
    return names


def condition_stats(rows):
    out = []
    for c in conditions(rows):
        rs = [r for r in rows if r["condition"] == c]
        ok = [r for r in rs if r["status"] == "ok"]
        st = {"condition": c, "runs": len(rs), "ok": len(ok),
              "failed": sum(1 for r in rs if r["status"] == "failed"),
              "missing": sum(1 for r in rs if r["status"] == "missing")}
        for m in METRICS:
            st[m] = metric_stats([t_value(r, m) for r in ok])
        out.append(st)
    return out


def _key(row):
    return (t_value(row, "t_scale_1pct_s"), t_value(row, "t_conv_s"))


def pair_stats(rows, spec):
    """For each compared pair [A, B] and grid point: on the seeds where both ran ok, the fraction
    where A converges before B (t_scale_1pct_s first, then t_conv_s; never = +inf)."""
    out = []
    gkeys = [k for k, _ in spec["grid"]]
    for a, b in spec["compare"]:
        points = []
        for r in rows:
            p = tuple(r[k] for k in gkeys)
            if r["scenario"] == a and p not in points:
                points.append(p)
        for p in points:
            def sel(lab):
                return {r["seed"]: r for r in rows if r["scenario"] == lab and tuple(r[k] for k in gkeys) == p
                        and r["status"] == "ok"}
            ra, rb = sel(a), sel(b)
            seeds = [s for s in ra if s in rb]
            wins = sum(1 for s in seeds if _key(ra[s]) < _key(rb[s]))
            losses = sum(1 for s in seeds if _key(ra[s]) > _key(rb[s]))
            out.append({"a": a, "b": b, "point": dict(zip(gkeys, p)), "seeds": len(seeds), "wins": wins,
                        "losses": losses, "ties": len(seeds) - wins - losses,
                        "win_rate": wins / len(seeds) if seeds else None})
    return out


def _num(v):
    if v is None:
        return "n/a"
    return "never" if math.isinf(v) else "%.4g" % v


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_jsonable(x) for x in v]
    if isinstance(v, float) and math.isinf(v):
        return "never"
    return v


def stats_md(cstats, pstats):
    lines = ["# Study statistics", "",
             "Times in s over the runs that finished; never = did not converge in the run (counted as +inf).",
             "t_scale_1pct_s: scale error below 1 %; t_conv_s: every |chi-tilde| below 0.01 1/m.", "",
             "| condition | runs | ok | failed | missing | t_scale_1pct median [IQR] | never | t_conv median [IQR] | never |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in cstats:
        cells = [s["condition"], str(s["runs"]), str(s["ok"]), str(s["failed"]), str(s["missing"])]
        for m in METRICS:
            ms = s[m]
            cells += ["%s [%s, %s]" % (_num(ms["median"]), _num(ms["q1"]), _num(ms["q3"])), str(ms["never"])]
        lines.append("| " + " | ".join(cells) + " |")
    if pstats:
        lines += ["", "## Compared pairs", "",
                  "A wins on a seed when it reaches 1 % scale error first (then: t_conv_s first).", "",
                  "| A | B | grid point | seeds | A first | B first | ties | win rate of A |",
                  "|---|---|---|---|---|---|---|---|"]
        for p in pstats:
            pt = " ".join("%s=%s" % (k, json.dumps(v)) for k, v in p["point"].items()) or "-"
            wr = "n/a" if p["win_rate"] is None else "%.3f" % p["win_rate"]
            lines.append("| %s | %s | %s | %d | %d | %d | %d | %s |" % (
                p["a"], p["b"], pt, p["seeds"], p["wins"], p["losses"], p["ties"], wr))
    return "\n".join(lines) + "\n"


def _finite(rows, cond, m):
    return [t_value(r, m) for r in rows if r["condition"] == cond and r["status"] == "ok"]


def _box(vals, never_y):
    """Box-plot statistics of times where never (+inf) sits at never_y: the same median and
    quartiles as stats.md."""
    st = metric_stats(vals)
    fin = [x for x in vals if not math.isinf(x)] or [never_y]

    def y(v):
        return never_y if math.isinf(v) else v
    return {"med": y(st["median"]), "q1": y(st["q1"]), "q3": y(st["q3"]), "whislo": min(fin),
            "whishi": never_y if st["never"] else max(fin)}


def plot_dist(rows, path, width=7.0):
    """Per condition: box (median, quartiles, never counted as +inf) and points of each time;
    the runs that never converged are drawn on a "never" line above the axis' times."""
    conds = conditions(rows)
    fig, axes = figstyle.plt.subplots(1, len(METRICS), figsize=(width, 0.45 * width), squeeze=False)
    rng = np.random.default_rng(0)
    for ax, m in zip(axes[0], METRICS):
        vals = [_finite(rows, c, m) for c in conds]
        fin = [x for v in vals for x in v if not math.isinf(x)]
        never_y = max(fin or [1.0]) * 1.1
        keep = [i for i, v in enumerate(vals) if v]
        ax.bxp([_box(vals[i], never_y) for i in keep], positions=keep, widths=0.5, showfliers=False)
        for i in keep:
            ys = [never_y if math.isinf(x) else x for x in vals[i]]
            ax.plot(i + rng.uniform(-0.15, 0.15, len(ys)), ys, ".", ms=2.5, alpha=0.6, color="C%d" % (i % 10))
            nev = sum(1 for x in vals[i] if math.isinf(x))
            if nev:
                ax.text(i + 0.3, never_y, "%d" % nev, ha="left", va="center", fontsize=7, color="C3")
        ax.axhline(never_y, color="0.6", lw=0.5, ls=":")
        ticks = [t for t in ax.get_yticks() if 0 <= t < never_y * 0.95]
        ax.set_yticks(ticks + [never_y])
        ax.set_yticklabels(["%g" % t for t in ticks] + ["never"])
        ax.set_xticks(range(len(conds)))
        ax.set_xticklabels(conds, rotation=20 if len(conds) > 2 else 0, ha="right" if len(conds) > 2 else "center")
        ax.set_xlim(-0.6, len(conds) - 0.4)
        ax.set_ylim(0, never_y * 1.06)
        ax.set_ylabel("%s [s]" % m)
        ax.grid(True, axis="y", alpha=0.4)
    fig.tight_layout()
    figstyle.save(fig, path)
    figstyle.plt.close(fig)


def plot_cdf(rows, path, width=7.0):
    conds = conditions(rows)
    fig, axes = figstyle.plt.subplots(1, len(METRICS), figsize=(width, 0.42 * width), squeeze=False)
    tmax = max([float(r.get("duration_s") or 0) for r in rows if r["status"] == "ok"] or [1.0])
    for ax, m in zip(axes[0], METRICS):
        for i, c in enumerate(conds):
            v = sorted(_finite(rows, c, m))
            if not v:
                continue
            f = [x for x in v if not math.isinf(x)]
            xs = [0.0] + f + [tmax]
            ys = [0.0] + [(k + 1) / len(v) for k in range(len(f))] + [len(f) / len(v)]
            ax.step(xs, ys, where="post", color="C%d" % (i % 10), label="%s (n=%d)" % (c, len(v)))
        ax.set_xlim(0, tmax)
        ax.set_ylim(0, 1.02)
        ax.set_xlabel("%s [s]" % m)
        ax.set_ylabel("fraction of runs converged")
        ax.grid(True, alpha=0.4)
        ax.legend(loc="center right")
    fig.tight_layout()
    figstyle.save(fig, path)
    figstyle.plt.close(fig)


def write_all(out, rows, spec, plots):
    runio.atomic_write_text(os.path.join(out, "results.csv"), table_text(rows, spec))
    cs, ps = condition_stats(rows), pair_stats(rows, spec)
    runio.atomic_write_text(os.path.join(out, "stats.md"), stats_md(cs, ps))
    runio.atomic_write_text(os.path.join(out, "stats.json"),
                            json.dumps(_jsonable({"conditions": cs, "pairs": ps}), indent=1) + "\n")
    plot_dist(rows, plots[0])
    plot_cdf(rows, plots[1])
