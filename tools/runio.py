"""Shared helpers for the adse tools: load and validate host_sim run folders.

A run folder (written by `host_sim run --out DIR`) holds
  DIR/summary.json   scalar metrics of the run
  DIR/timeseries.csv one row per logged instant, columns selected by name

Every loading problem raises RunError with a message naming the file, the
field and what was expected; the command-line tools turn it into exit code 2.
Only the Python 3 standard library and numpy are used here.
"""

import csv
import json
import math
import os
import subprocess

import numpy as np

EXIT_OK = 0
EXIT_FAIL = 1
EXIT_USAGE = 2

# Metrics whose JSON null means "the event never happened" (+infinity).
NULL_IS_INF = ("t_conv_s",)


class RunError(Exception):
    """A run folder, file or field is missing or malformed."""


def run_summary(host_sim, out, args, what):
    """Run `host_sim run ARGS --out OUT --quiet` and return OUT/summary.json as a dict.

    A failed run ends the calling study: SystemExit with `what` (e.g. "noise_mc: paper-1 seed 3"),
    the exit code and host_sim's stderr.
    """
    r = subprocess.run([host_sim, "run"] + list(args) + ["--out", out, "--quiet"], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("%s failed (exit %d): %s" % (what, r.returncode, r.stderr.strip()))
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def never(x):
    """A time that may be null (never happened) as a number: +inf for null."""
    return math.inf if x is None else x


def summary_path(run_dir):
    return os.path.join(run_dir, "summary.json")


def timeseries_path(run_dir):
    return os.path.join(run_dir, "timeseries.csv")


def _check_dir(run_dir):
    if not os.path.isdir(run_dir):
        raise RunError("%s: run folder not found (expected a folder written by 'host_sim run --out DIR')"
                       % run_dir)


def load_summary(run_dir):
    """Return the parsed summary.json of run_dir as a dict (RunError if absent or not a JSON object)."""
    _check_dir(run_dir)
    path = summary_path(run_dir)
    if not os.path.isfile(path):
        raise RunError("%s: file not found (expected the run's summary.json)" % path)
    try:
        with open(path, "r", encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise RunError("%s: cannot read: %s" % (path, e))
    except ValueError as e:
        raise RunError("%s: not valid JSON: %s" % (path, e))
    if not isinstance(data, dict):
        raise RunError("%s: top level is %s, expected a JSON object" % (path, type(data).__name__))
    return data


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _lookup(summary, key, path):
    """summary[key], or summary[a][b] for a dotted key 'a.b' (e.g. 'chi_tilde_final.0-1')."""
    if key in summary:
        return summary[key]
    head, dot, tail = key.partition(".")
    if dot and isinstance(summary.get(head), dict):
        if tail in summary[head]:
            return summary[head][tail]
        raise RunError("%s: field '%s' not found (expected a numeric field; '%s' has: %s)"
                       % (path, key, head, ", ".join(sorted(summary[head])) or "nothing"))
    raise RunError("%s: field '%s' not found (expected a numeric field; present: %s)"
                   % (path, key, ", ".join(sorted(summary)) or "nothing"))


def metric(summary, key, path="summary.json"):
    """Numeric value of summary[key] as float.

    Returns +inf for a null NULL_IS_INF field (t_conv_s: never converged) and
    None for any other null (metric not applicable to this run).
    Raises RunError if the field is absent or not a number/null.
    """
    v = _lookup(summary, key, path)
    if v is None:
        return math.inf if key in NULL_IS_INF else None
    if not is_number(v):
        raise RunError("%s: field '%s' is %s %r, expected a number or null"
                       % (path, key, type(v).__name__, v))
    return float(v)


def load_timeseries(run_dir):
    """Return (columns, data): list of column names and a float array (rows x columns).

    RunError if the file is absent, empty, has duplicate/empty column names,
    ragged rows or non-numeric cells (nan/inf are accepted).
    """
    _check_dir(run_dir)
    return load_csv(timeseries_path(run_dir), "timeseries.csv")


def load_trajectories(run_dir):
    """(columns, data) of the run's trajectories.csv (host_sim/README.md), checked as load_timeseries."""
    _check_dir(run_dir)
    return load_csv(os.path.join(run_dir, "trajectories.csv"), "trajectories.csv")


def load_csv(path, what):
    """(columns, data) of a host_sim CSV file (what: its name in messages)."""
    if not os.path.isfile(path):
        raise RunError("%s: file not found (expected the run's %s)" % (path, what))
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise RunError("%s: cannot read: %s" % (path, e))
    if not rows:
        raise RunError("%s: empty file, expected a header line of column names" % path)
    cols = [c.strip() for c in rows[0]]
    if any(c == "" for c in cols):
        raise RunError("%s: header has an empty column name" % path)
    seen = set()
    for c in cols:
        if c in seen:
            raise RunError("%s: column '%s' appears twice in the header" % (path, c))
        seen.add(c)
    body = [r for r in rows[1:] if r and any(x.strip() for x in r)]
    if not body:
        raise RunError("%s: no data rows after the header" % path)
    data = np.empty((len(body), len(cols)), dtype=float)
    for n, r in enumerate(body):
        if len(r) != len(cols):
            raise RunError("%s: line %d has %d fields, expected %d (one per header column)"
                           % (path, n + 2, len(r), len(cols)))
        for k, x in enumerate(r):
            try:
                data[n, k] = float(x)
            except ValueError:
                raise RunError("%s: line %d, column '%s': %r is not a number" % (path, n + 2, cols[k], x))
    return cols, data


def atomic_write_text(path, text):
    """Write text to path via a temporary file in the same folder and a rename."""
    d = os.path.dirname(os.path.abspath(path))
    tmp = os.path.join(d, ".%s.tmp%d" % (os.path.basename(path), os.getpid()))
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
