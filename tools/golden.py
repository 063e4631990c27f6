#!/usr/bin/env python3
"""Golden CSVs: a few seconds of paper-1..4, key columns, decimated (tests/golden/README.md).

    golden.py RUN_DIR                   the golden text of a run folder, on stdout
    golden.py --check HOST_SIM [--golden-dir DIR]
                                        run paper-1..4 for DURATION_S, compare with DIR/paper-N.csv
    golden.py --update HOST_SIM [--golden-dir DIR]
                                        run them and rewrite DIR/paper-N.csv

The values are host_sim's text, unparsed: the comparison is exact, and host_sim's output is
deterministic (same build, scenario and seed: byte-identical timeseries.csv). --check prints
each difference (row time, column, golden and new value) and closes with 'N passed, N failed'.
Exit codes: 0 same, 1 a difference (or a comparison that could not fail), 2 bad usage or input.
"""
import argparse
import csv
import io
import os
import subprocess
import sys
import tempfile

SCENARIOS = ("paper-1", "paper-2", "paper-3", "paper-4")
DURATION_S = "3"
EVERY = 5  # keep every 5th logged row: 0.25 s at the default 50 ms log period
GOLDEN_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "tests", "golden")
# key columns, by name or as a family NAME_*: time, SfM estimate and error per reciprocal edge,
# localization and scale errors, observability index, formation error, (16) and (15) per agent
COLUMNS = ("t_s", "chihat_*", "chitilde_*", "e_L", "scale_err", "lambda_bar", "e_F", "k_E_*", "w_lambda_*")


class GoldenError(Exception):
    """A run folder or golden file is missing or malformed."""


def pick(header):
    """Indices of the key columns in header, in COLUMNS order; every entry must match."""
    idx = []
    for want in COLUMNS:
        if want.endswith("_*"):
            hit = [k for k, h in enumerate(header) if h.startswith(want[:-1]) and h[len(want) - 1:].replace("_", "").isdigit()]
        else:
            hit = [k for k, h in enumerate(header) if h == want]
        if not hit:
            raise GoldenError(f"timeseries.csv has no column {want!r}")
        idx += hit
    return idx


def extract(timeseries_text, name="timeseries.csv"):
    """The golden text: key columns of every EVERY-th row (the first row included)."""
    rows = list(csv.reader(io.StringIO(timeseries_text)))
    if len(rows) < 2:
        raise GoldenError(f"{name}: no data rows")
    idx = pick(rows[0])
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    for r, row in enumerate(rows):
        if r == 0 or (r - 1) % EVERY == 0:
            if len(row) != len(rows[0]):
                raise GoldenError(f"{name}: row {r + 1} has {len(row)} fields, the header {len(rows[0])}")
            w.writerow([row[k] for k in idx])
    return out.getvalue()


def extract_dir(run_dir):
    path = os.path.join(run_dir, "timeseries.csv")
    try:
        with open(path, encoding="utf-8") as fh:
            return extract(fh.read(), path)
    except OSError as e:
        raise GoldenError(f"{path}: {e.strerror}") from e


def differences(golden, got):
    """Human-readable differences between two golden texts ([] when identical)."""
    if golden == got:
        return []
    g, n = list(csv.reader(io.StringIO(golden))), list(csv.reader(io.StringIO(got)))
    if not g or not n or g[0] != n[0]:
        return [f"columns differ: golden {g[0] if g else []}, new {n[0] if n else []}"]
    out = []
    for r in range(1, max(len(g), len(n))):
        if r >= len(g) or r >= len(n):
            out.append(f"row {r}: present in only one of golden ({len(g) - 1} rows) and new ({len(n) - 1} rows)")
            break
        for k, col in enumerate(g[0]):
            a, b = g[r][k] if k < len(g[r]) else "", n[r][k] if k < len(n[r]) else ""
            if a != b:
                out.append(f"t_s {g[r][0]}: {col}: golden {a}, new {b}")
    return out or ["texts differ (line endings or quoting)"]


def run(host_sim, scenario, out_dir):
    cmd = [host_sim, "run", "--scenario", scenario, "--duration", DURATION_S, "--out", out_dir]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False)
    if p.returncode != 0:
        raise GoldenError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stdout.strip()}")
    return extract_dir(out_dir)


def plant(text):
    """text with one value changed in its last digit (to show the comparison can fail)."""
    lines = text.split("\n")
    fields = lines[-2].split(",")
    v = fields[1]
    fields[1] = v[:-1] + ("1" if v[-1] != "1" else "2")
    lines[-2] = ",".join(fields)
    return "\n".join(lines)


def check(host_sim, golden_dir, tmp):
    passed = failed = 0
    for sc in SCENARIOS:
        path = os.path.relpath(os.path.join(golden_dir, sc + ".csv"))
        try:
            with open(path, encoding="utf-8") as fh:
                golden = fh.read()
        except OSError as e:
            raise GoldenError(f"{path}: {e.strerror} (tools/golden.py --update HOST_SIM writes it)") from e
        got = run(host_sim, sc, os.path.join(tmp, sc))
        diff = differences(golden, got)
        if not differences(plant(golden), golden):
            print(f"FAIL {sc}: a changed value in the golden text was not detected")
            failed += 1
        elif diff:
            print(f"FAIL {sc}: {len(diff)} value(s) differ from {path}:")
            for d in diff[:20]:
                print("  " + d)
            if len(diff) > 20:
                print(f"  ... and {len(diff) - 20} more")
            failed += 1
        else:
            print(f"ok   {sc}: {golden.count(chr(10)) - 1} rows x {golden.split(chr(10))[0].count(',') + 1} columns as golden")
            passed += 1
    if failed:
        print("intended change? tools/golden.py --update HOST_SIM, and say why in the commit (tests/golden/README.md)")
    print(f"golden: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


def update(host_sim, golden_dir, tmp):
    os.makedirs(golden_dir, exist_ok=True)
    for sc in SCENARIOS:
        text = run(host_sim, sc, os.path.join(tmp, sc))
        path = os.path.relpath(os.path.join(golden_dir, sc + ".csv"))
        old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
        state = "new" if old is None else ("unchanged" if old == text else f"{len(differences(old, text))} value(s) changed")
        print(f"{path}: {state}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("run_dir", nargs="?", help="a host_sim run folder")
    g.add_argument("--check", metavar="HOST_SIM")
    g.add_argument("--update", metavar="HOST_SIM")
    ap.add_argument("--golden-dir", default=os.path.normpath(GOLDEN_DIR))
    a = ap.parse_args()
    try:
        if a.run_dir:
            sys.stdout.write(extract_dir(a.run_dir))
            return 0
        with tempfile.TemporaryDirectory() as tmp:
            if a.check:
                return check(a.check, a.golden_dir, tmp)
            return update(a.update, a.golden_dir, tmp)
    except GoldenError as e:
        print(f"golden.py: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
