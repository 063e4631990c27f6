#!/usr/bin/env python3
"""Every parameter at the ends of its documented range (issue 16: "ranges that are accepted
actually run, or are narrowed").

    param_sweep.py HOST_SIM [--duration S] [--scenario NAME] [--only KEY,...] [--jobs N]

For each row of lib's parameter table (`host_sim params`) and each of host_sim's own ranged
scenario keys (link, sensors, randomize, integrator, frame_us, log_every: EXTRA), one run of
the scenario (default paper-1) at the row's min and one at its max, every other value at its
default. A run passes when either
  - the load refuses it (exit 2) and the message names the field ("params.KEY" or the key), or
  - it runs to the end (exit 0) and every number in summary.json and timeseries.csv is finite.
Anything else fails: exit 1 mid-run, a refusal that names no field (for a cross-field condition:
whose relation does not name this row), a documented end refused as outside the documented
range, a NaN/Inf output (other than those of the default run: e_F without a formation), a crash.
Closes with 'N passed, N failed'; exit 0 when nothing failed, 1 otherwise, 2 on bad usage.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile

# rows a scenario sets with its own top-level fields, not in "params"
SCENARIO_LEVEL = {"n_agents": "n_agents", "motion": "motion", "tick_us": "tick_us"}
MOTIONS = ["hold", "active", "random", "formation", "formation-active"]
# host_sim's own ranges that are not rows of the table: (section, key, min, max)
EXTRA = [("link", "latency_ticks", 1, 50), ("link", "loss", 0.0, 0.99), ("link", "duplicate", 0.0, 0.99),
         ("sensors", "bearing_noise_deg", 0.0, 10.0), ("sensors", "velocity_noise_mps", 0.0, 1.0),
         ("sensors", "fov_half_angle_deg", 0.0, 180.0), ("sensors", "outlier_fraction", 0.0, 0.5),
         ("sensors", "frame_dropout", 0.0, 0.9), ("randomize", "p_hat0_sigma_m", 0.0, 10.0),
         ("randomize", "psi_hat0_sigma_deg", 0.0, 180.0), ("integrator", "rtol", 1e-12, 1e-2),
         ("integrator", "atol", 1e-14, 1e-2), ("", "frame_us", 100, 1000000), ("", "log_every", 1, 100000)]


def rows(hs):
    """(key, min, max, default text) of every row, from `host_sim params`."""
    out = subprocess.run([hs, "params"], check=True, capture_output=True, text=True).stdout
    res = []
    for line in out.splitlines():
        f = line.split()
        lo, hi = f[3].strip("[,"), f[4].strip("]")
        res.append((f[0], float(lo), float(hi), f[2]))
    return res


def scenario_with(base, key, value):
    """The base scenario with one value changed; None when it cannot be expressed."""
    d = json.loads(json.dumps(base))
    if key in SCENARIO_LEVEL or key in ("frame_us", "log_every"):
        if key == "motion":
            d["motion"] = MOTIONS[int(value)]
        elif key == "n_agents":
            d["n_agents"] = int(value)  # disagrees with the agents list: the load must say so
        else:
            d[key] = int(value)
    elif "." in key:  # a host_sim section's key
        sec, k = key.split(".", 1)
        d.setdefault(sec, {})[k] = int(value) if float(value).is_integer() else value
    else:
        d.setdefault("params", {})[key] = value
    return d


def jsonable(v, default_text):
    """The value as JSON writes it: integers as integers, booleans as booleans."""
    if default_text in ("true", "false"):
        return bool(v)
    if float(v).is_integer() and abs(v) < 2**53:
        return int(v)
    return v


def nonfinite(folder):
    """{name: first non-finite value} over summary.json's numbers and timeseries.csv's columns."""
    bad = {}

    def walk(o, path):
        if isinstance(o, dict):
            for k, v in o.items():
                walk(v, path + "." + k)
        elif isinstance(o, list):
            for i, v in enumerate(o):
                walk(v, "%s[%d]" % (path, i))
        elif isinstance(o, float) and not math.isfinite(o):
            bad.setdefault("summary" + path, repr(o))
    with open(os.path.join(folder, "summary.json")) as f:
        walk(json.load(f, parse_constant=float), "")
    with open(os.path.join(folder, "timeseries.csv")) as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                try:
                    x = float(v)
                except (TypeError, ValueError):
                    continue
                if not math.isfinite(x):
                    bad.setdefault(k, "%s at t = %s" % (v, r.get("t_s")))
    return bad


def one(hs, tmp, base, key, end, value, duration, allowed):
    """(passed, line) of one run; allowed: outputs that are not finite in the default run (e_F
    without a formation)."""
    name = "%s-%s" % (key.replace(".", "_"), end)
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as f:
        json.dump(scenario_with(base, key, value), f)
    out = os.path.join(tmp, name)
    p = subprocess.run([hs, "run", "--scenario-file", path, "--duration", str(duration), "--quiet", "--out", out],
                       capture_output=True, text=True)
    err = " ".join(p.stderr.split())
    what = "%-24s %-3s = %-10g" % (key, end, value)
    short = key.split(".")[-1]
    if p.returncode == 2:
        # a documented end refused as outside the documented range itself contradicts the table
        # (before: the float rounding of 0.1 or 1e-7 put 9 rows' min outside their own range)
        m = re.search(r"field 'params\.%s': value \S+ is outside \[([^,\]]+), ([^\]]+)\]" % re.escape(key), err)
        if m and abs(float(m.group(1 if end == "min" else 2)) - value) <= 1e-9 * max(1.0, abs(value)):
            return False, "FAIL %s the documented %s is refused as outside the documented range: %s" % (
                what, end, err.split(": field ", 1)[-1][:150])
        # the field itself, or (a cross-field condition) another field with a relation naming this one
        if "field '" in err and re.search(r"(?<![A-Za-z0-9_])%s(?![A-Za-z0-9_])" % re.escape(short), err):
            return True, "ok   %s rejected at load, field named: %s" % (what, err.split(": field ", 1)[-1][:150])
        return False, "FAIL %s rejected at load without naming the field: %s" % (what, err[:200])
    if p.returncode != 0:
        return False, "FAIL %s exit %d mid-run: %s" % (what, p.returncode, err[:200])
    bad = {k: v for k, v in nonfinite(out).items() if k not in allowed}
    if bad:
        return False, "FAIL %s ran, but non-finite outputs: %s" % (what, "; ".join(
            "%s %s" % kv for kv in sorted(bad.items())[:4]))
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f, parse_constant=float)
    return True, "ok   %s runs %g s, outputs finite (e_L_final %.3g, scale_err_final %.3g)" % (
        what, duration, s.get("e_L_final", float("nan")), s.get("scale_err_final", float("nan")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("host_sim")
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--scenario", default="paper-1")
    ap.add_argument("--only", default="", help="comma-separated keys")
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args()
    base = json.loads(subprocess.run([a.host_sim, "show", a.scenario], check=True, capture_output=True,
                                     text=True).stdout)
    cases = []
    for key, lo, hi, default_text in rows(a.host_sim):
        cases.append((key, "min", jsonable(lo, default_text)))
        cases.append((key, "max", jsonable(hi, default_text)))
    for sec, k, lo, hi in EXTRA:
        key = "%s.%s" % (sec, k) if sec else k
        cases.append((key, "min", lo))
        cases.append((key, "max", hi))
    if a.only:
        want = set(a.only.split(","))
        cases = [c for c in cases if c[0] in want]
        if not cases:
            print("param_sweep: --only %s matches no row" % a.only, file=sys.stderr)
            return 2
    npass = nfail = 0
    with tempfile.TemporaryDirectory() as tmp:
        ref = os.path.join(tmp, "default")
        subprocess.run([a.host_sim, "run", "--scenario", a.scenario, "--duration", str(a.duration), "--quiet",
                        "--out", ref], check=True, capture_output=True)
        allowed = set(nonfinite(ref))
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
            futs = [ex.submit(one, a.host_sim, tmp, base, k, end, v, a.duration, allowed) for k, end, v in cases]
            for fu in futs:
                ok, line = fu.result()
                print(line)
                npass += ok
                nfail += not ok
    print("param-sweep: %d passed, %d failed" % (npass, nfail))
    return 0 if nfail == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
