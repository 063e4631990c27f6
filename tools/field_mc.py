#!/usr/bin/env python3
"""field_mc.py - field-1 (issue 12) over seeds: the active team against the same with random motion.
  python3 tools/field_mc.py build/bin/host_sim [--seeds 30] [--jobs 2] [--markdown FILE] [--check]
field-1 is paper-1's team with a real camera and radio (host_sim list; host_sim/cli/builtins.c):
0.5 deg noise, 5% outliers, every robot in view, a 60 deg half-angle field of view, a 50 Hz
broadcast with 20 +- 5 ms and 30% loss, own clocks, a randomised start. field-1-random is the same
with paper-2's random motion. Per seed: t_scale_1pct_s (never: inf), the final scale error, e_L.
The issue's claims, printed as ok / FAIL: final scale error <= 2% in >= 90% of the seeds, and
active reaches 1% before random in >= 90%. --check exits 1 when a claim fails.
"""
import argparse
import concurrent.futures as cf
import json
import math
import os
import statistics
import sys
import tempfile

sys.dont_write_bytecode = True  # keep tools/ free of __pycache__
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runio  # noqa: E402
from runio import never  # noqa: E402


def run(hs, tmp, name, seed):
    out = os.path.join(tmp, "%s-%d" % (name, seed))
    return runio.run_summary(hs, out, ["--scenario", name, "--seed", str(seed)], "field_mc: %s seed %d" % (name, seed))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("host_sim")
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--markdown")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    if a.seeds < 1:
        ap.error("--seeds must be at least 1")
    seeds = list(range(1, a.seeds + 1))
    with tempfile.TemporaryDirectory() as tmp, cf.ThreadPoolExecutor(max(1, a.jobs)) as ex:
        futs = {(n, s): ex.submit(run, a.host_sim, tmp, n, s) for n in ("field-1", "field-1-random") for s in seeds}
        R = {k: f.result() for k, f in futs.items()}
    act = [R[("field-1", s)] for s in seeds]
    rnd = [R[("field-1-random", s)] for s in seeds]
    first = sum(1 for x, y in zip(act, rnd) if never(x["t_scale_1pct_s"]) < never(y["t_scale_1pct_s"]))
    lines = ["## field-1, %d seeds" % len(seeds), "",
             "| case | median t_scale_1pct_s | never 1% | median final scale err | final <= 2% | max final scale err "
             "| median e_L_final |", "|---|---|---|---|---|---|---|"]
    for name, rs in (("field-1 (active)", act), ("field-1-random", rnd)):
        t1 = statistics.median(never(r["t_scale_1pct_s"]) for r in rs)
        lines.append("| %s | %s | %d | %.4f | %d | %.4f | %.2e |" % (
            name, "never" if math.isinf(t1) else "%.2f" % t1, sum(1 for r in rs if r["t_scale_1pct_s"] is None),
            statistics.median(r["scale_err_final"] for r in rs), sum(1 for r in rs if r["scale_err_final"] <= 0.02),
            max(r["scale_err_final"] for r in rs), statistics.median(r["e_L_final"] for r in rs)))
    lines += ["", "active reaches 1%% first in %d of %d seeds (ties of never count as not first)" % (first, len(seeds)),
              ""]
    claims = [("final scale error <= 2% in >= 90% of the seeds",
               sum(1 for r in act if r["scale_err_final"] <= 0.02) >= math.ceil(0.9 * len(seeds))),
              ("active reaches 1% first in >= 90% of the seeds", first >= math.ceil(0.9 * len(seeds)))]
    lines += ["- %s %s" % ("ok  " if good else "FAIL", what) for what, good in claims]
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)
    return 1 if a.check and not all(g for _, g in claims) else 0


if __name__ == "__main__":
    sys.exit(main())
