#!/usr/bin/python3
"""Check summary.json metrics of host_sim runs against thresholds (for scenario tests).

usage: check_metrics.py [DIR] [--max KEY=VALUE ...] [--min KEY=VALUE ...]
                        [--ratio-min DIR_A:DIR_B:KEY=VALUE ...] [--ratio-max DIR_A:DIR_B:KEY=VALUE ...]

  --max KEY=V          DIR's KEY <= V
  --min KEY=V          DIR's KEY >= V
  --ratio-min A:B:KEY=V  A's KEY / B's KEY >= V
  --ratio-max A:B:KEY=V  A's KEY / B's KEY <= V
Bounds are inclusive. KEY is a summary.json field, or 'chi_tilde_final.EDGE'
for one edge of an object field. A null t_conv_s (never converged) counts as
+infinity; any other null metric fails its check. inf/inf and 0/0 ratios are
undefined and fail.
Prints one PASS/FAIL line per check with the measured value.
Exit codes: 0 all checks pass, 1 some check failed, 2 bad usage or a
missing/malformed run folder, file or field.
"""

import argparse
import math
import os
import sys

sys.dont_write_bytecode = True  # keep tools/ free of __pycache__
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runio  # noqa: E402
from runio import RunError  # noqa: E402


class UsageError(Exception):
    pass


def parse_bound(spec, opt):
    key, eq, val = spec.rpartition("=")
    key = key.strip()
    if not eq or not key:
        raise UsageError("%s %r: expected KEY=VALUE, e.g. %s t_conv_s=4.162" % (opt, spec, opt))
    try:
        v = float(val)
    except ValueError:
        raise UsageError("%s %r: threshold %r is not a number" % (opt, spec, val))
    if math.isnan(v):
        raise UsageError("%s %r: threshold must not be nan" % (opt, spec))
    return key, v


def parse_ratio(spec, opt):
    head, v = parse_bound(spec, opt)
    parts = head.rsplit(":", 2)
    if len(parts) != 3 or not all(p.strip() for p in parts):
        raise UsageError("%s %r: expected DIR_A:DIR_B:KEY=VALUE, e.g. %s out/paper-1:out/paper-2:lambda_bar_mean=8"
                         % (opt, spec, opt))
    return parts[0], parts[1], parts[2].strip(), v


def fmt(x):
    if x is None:
        return "null"
    if math.isinf(x):
        return "+inf" if x > 0 else "-inf"
    return "%.6g" % x


class _Ordered(argparse.Action):
    """Collect every check option into namespace.checks, in command-line order."""

    def __call__(self, parser, ns, value, option_string=None):
        if getattr(ns, "checks", None) is None:
            ns.checks = []
        ns.checks.append((self.dest, value))


def main(argv=None):
    ap = argparse.ArgumentParser(description="Check host_sim run metrics against thresholds.")
    ap.add_argument("dir", nargs="?", metavar="DIR", help="run folder for --max/--min checks")
    ap.add_argument("--max", dest="max", action=_Ordered, metavar="KEY=VALUE", help="require KEY <= VALUE")
    ap.add_argument("--min", dest="min", action=_Ordered, metavar="KEY=VALUE", help="require KEY >= VALUE")
    ap.add_argument("--ratio-min", dest="ratio-min", action=_Ordered, metavar="DIR_A:DIR_B:KEY=VALUE",
                    help="require A.KEY / B.KEY >= VALUE")
    ap.add_argument("--ratio-max", dest="ratio-max", action=_Ordered, metavar="DIR_A:DIR_B:KEY=VALUE",
                    help="require A.KEY / B.KEY <= VALUE")
    ap.set_defaults(checks=None)
    args = ap.parse_args(argv)

    # Parse every check and load every run before printing anything.
    try:
        checks = []  # (kind, dirs, key, threshold)
        for kind, spec in args.checks or []:
            if kind in ("max", "min"):
                if not args.dir:
                    raise UsageError("--%s needs a run folder DIR as first argument" % kind)
                checks.append((kind, (args.dir,)) + parse_bound(spec, "--" + kind))
            else:
                a, b, key, v = parse_ratio(spec, "--" + kind)
                checks.append((kind, (a, b), key, v))
        if not checks:
            raise UsageError("no checks given (use --max, --min, --ratio-min or --ratio-max)")
    except UsageError as e:
        ap.print_usage(sys.stderr)
        sys.stderr.write("check_metrics.py: error: %s\n" % e)
        return runio.EXIT_USAGE

    try:
        cache = {}
        results = []
        for kind, dirs, key, thr in checks:
            vals = []
            for d in dirs:
                if d not in cache:
                    cache[d] = runio.load_summary(d)
                vals.append(runio.metric(cache[d], key, runio.summary_path(d)))
            results.append((kind, dirs, key, thr, vals))
    except RunError as e:
        sys.stderr.write("check_metrics.py: error: %s\n" % e)
        return runio.EXIT_USAGE

    n_fail = 0
    for kind, dirs, key, thr, vals in results:
        note = ""
        if kind in ("max", "min"):
            x = vals[0]
            what = "%s %s %s" % (key, "<=" if kind == "max" else ">=", fmt(thr))
            where = dirs[0]
            measured = fmt(x)
            if x is None:
                ok, note = False, " (metric is null: not available in this run)"
            elif math.isnan(x):
                ok = False
            else:
                ok = x <= thr if kind == "max" else x >= thr
        else:
            a, b = vals
            what = "%s ratio %s %s" % (key, ">=" if kind == "ratio-min" else "<=", fmt(thr))
            where = "%s / %s" % dirs
            x = None
            if a is None or b is None:
                note = " (metric is null in %s)" % (dirs[0] if a is None else dirs[1])
            elif math.isinf(a) and math.isinf(b):
                note = " (undefined: inf / inf)"
            elif b == 0.0:
                if a == 0.0:
                    note = " (undefined: 0 / 0)"
                else:
                    x = math.copysign(math.inf, a)
            else:
                x = a / b
            measured = "%s (%s / %s)" % (fmt(x) if x is not None else "undefined", fmt(a), fmt(b))
            ok = x is not None and not math.isnan(x) and (x >= thr if kind == "ratio-min" else x <= thr)
        if not ok:
            n_fail += 1
        print("%s  %s: measured %s%s  [%s]" % ("PASS" if ok else "FAIL", what, measured, note, where))
    print("%d check%s, %d passed, %d failed" % (len(results), "" if len(results) == 1 else "s",
                                               len(results) - n_fail, n_fail))
    return runio.EXIT_FAIL if n_fail else runio.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
