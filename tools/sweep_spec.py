"""The study spec of tools/sweep.py: parse and check it, and resolve it into runs.

A run is (condition, seed); a condition is a scenario entry of the spec crossed with one point of
the parameter grid. Each run's scenario JSON is resolved here (the base scenario, the spec's
overrides, the entry's overrides, the grid point, --duration, the seed), and its id is a hash of
that JSON, so the same spec always gives the same ids and the same files.
"""

import copy
import hashlib
import itertools
import json
import os
import subprocess

SPEC_KEYS = ("scenarios", "seeds", "grid", "overrides", "compare", "description")
ENTRY_KEYS = ("label", "scenario", "file", "overrides")


class SpecError(Exception):
    """A malformed study spec: the message names the field and what was expected."""


def _need(cond, msg):
    if not cond:
        raise SpecError(msg)


def _check_keys(obj, allowed, where):
    _need(isinstance(obj, dict), "%s: expected an object" % where)
    bad = sorted(set(obj) - set(allowed))
    _need(not bad, "%s: unknown key '%s' (allowed: %s)" % (where, bad[0] if bad else "", ", ".join(allowed)))


def merge(base, over):
    """A deep copy of base with over merged in: objects recursively, anything else replaced."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def grid_path(key, base):
    """The path of a grid key in the scenario JSON: 'a.b' -> [a, b]; a bare key is a top-level
    field of the scenario if it has one (duration_s, log_every, ...), else an agent parameter."""
    if "." in key:
        return key.split(".")
    return [key] if key in base else ["params", key]


def _set_path(obj, path, value):
    for p in path[:-1]:
        obj = obj.setdefault(p, {})
        _need(isinstance(obj, dict), "grid key '%s': '%s' is not an object" % (".".join(path), p))
    obj[path[-1]] = value


def parse_seeds(seeds):
    """A list of integers, or {"start": S, "count": N} (S, S+1, ..., S+N-1)."""
    if isinstance(seeds, dict):
        _check_keys(seeds, ("start", "count"), "seeds")
        s, n = seeds.get("start", 1), seeds.get("count")
        _need(isinstance(s, int) and isinstance(n, int) and n > 0 and s >= 0,
              "seeds: expected {\"start\": integer >= 0, \"count\": integer > 0}")
        seeds = list(range(s, s + n))
    _need(isinstance(seeds, list) and seeds, "seeds: expected a non-empty list of integers or {start, count}")
    for s in seeds:
        _need(isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= 4294967295,
              "seeds: %r is not an integer in [0, 4294967295]" % (s,))
    _need(len(set(seeds)) == len(seeds), "seeds: a seed is listed twice")
    return seeds


def _entry(e, i, spec_dir):
    where = "scenarios[%d]" % i
    if isinstance(e, str):
        e = {"scenario": e}
    _check_keys(e, ENTRY_KEYS, where)
    _need(("scenario" in e) != ("file" in e), "%s: expected exactly one of 'scenario' (a built-in name) or 'file'" % where)
    src = e.get("scenario") or e.get("file")
    _need(isinstance(src, str) and src, "%s: 'scenario' / 'file' must be a non-empty string" % where)
    ov = e.get("overrides", {})
    _check_keys(ov, list(ov), where + ".overrides")
    label = e.get("label", os.path.splitext(os.path.basename(src))[0])
    _need(isinstance(label, str) and label and "," not in label, "%s: 'label' must be a non-empty string without ','" % where)
    path = None
    if "file" in e:
        path = src if os.path.isabs(src) else os.path.join(spec_dir, src)
    return {"label": label, "builtin": e.get("scenario"), "file": path, "overrides": ov}


def load_spec(path):
    """The checked spec as a dict: entries, seeds, grid (list of (key, values)), overrides, compare."""
    try:
        with open(path, encoding="utf-8") as f:
            raw = json.load(f)
    except OSError as e:
        raise SpecError("%s: %s" % (path, e.strerror))
    except ValueError as e:
        raise SpecError("%s: not valid JSON: %s" % (path, e))
    _check_keys(raw, SPEC_KEYS, path)
    _need("scenarios" in raw and "seeds" in raw, "%s: 'scenarios' and 'seeds' are required" % path)
    ents = raw["scenarios"]
    _need(isinstance(ents, list) and ents, "scenarios: expected a non-empty list")
    spec_dir = os.path.dirname(os.path.abspath(path))
    entries = [_entry(e, i, spec_dir) for i, e in enumerate(ents)]
    labels = [e["label"] for e in entries]
    _need(len(set(labels)) == len(labels), "scenarios: two entries have the same label (give each a 'label')")
    grid = raw.get("grid", {})
    _check_keys(grid, list(grid), "grid")
    for k, v in grid.items():
        _need(isinstance(v, list) and v, "grid.%s: expected a non-empty list of values" % k)
    overrides = raw.get("overrides", {})
    _check_keys(overrides, list(overrides), "overrides")
    compare = raw.get("compare", [])
    _need(isinstance(compare, list), "compare: expected a list of [A, B] label pairs")
    for c in compare:
        _need(isinstance(c, list) and len(c) == 2 and all(x in labels for x in c) and c[0] != c[1],
              "compare: %r is not a pair of two different scenario labels (labels: %s)" % (c, ", ".join(labels)))
    return {"entries": entries, "seeds": parse_seeds(raw["seeds"]), "grid": list(grid.items()),
            "overrides": overrides, "compare": compare}


def base_scenario(entry, host_sim, cache):
    """The entry's scenario JSON before overrides: 'host_sim show NAME' or the file."""
    if entry["file"]:
        try:
            with open(entry["file"], encoding="utf-8") as f:
                return json.load(f)
        except (OSError, ValueError) as e:
            raise SpecError("scenario file %s: %s" % (entry["file"], e))
    name = entry["builtin"]
    if name not in cache:
        try:
            p = subprocess.run([host_sim, "show", name], capture_output=True, text=True)
        except OSError as e:
            raise SpecError("%s: %s (give the path with --host-sim)" % (host_sim, e.strerror))
        if p.returncode != 0:
            raise SpecError("scenario '%s': %s" % (name, p.stderr.strip()))
        cache[name] = json.loads(p.stdout)
    return cache[name]


def scenario_text(scn):
    """The canonical text of a resolved scenario: sorted keys, shortest round-trip floats."""
    return json.dumps(scn, sort_keys=True, indent=1) + "\n"


def run_id(text, seed):
    return hashlib.sha256(("%s\nseed=%d\n" % (text, seed)).encode()).hexdigest()[:16]


def condition_name(label, point):
    if not point:
        return label
    return label + " " + " ".join("%s=%s" % (k.split(".")[-1], json.dumps(v)) for k, v in point)


def resolve(spec, host_sim, duration=None):
    """Every run of the study, in a stable order (entry, grid point, seed): a list of dicts with
    id, label, condition, point [(key, value)], seed and text (the scenario JSON)."""
    cache, runs = {}, []
    keys = [k for k, _ in spec["grid"]]
    points = [list(zip(keys, vals)) for vals in itertools.product(*[v for _, v in spec["grid"]])]
    for e in spec["entries"]:
        base = merge(merge(base_scenario(e, host_sim, cache), spec["overrides"]), e["overrides"])
        for point in points:
            scn = copy.deepcopy(base)
            for k, v in point:
                _set_path(scn, grid_path(k, base), v)
            if duration is not None:
                scn["duration_s"] = duration
            for seed in spec["seeds"]:
                scn["seed"] = seed
                text = scenario_text(scn)
                runs.append({"id": run_id(text, seed), "label": e["label"], "point": point,
                             "condition": condition_name(e["label"], point), "seed": seed, "text": text})
    ids = [r["id"] for r in runs]
    _need(len(set(ids)) == len(ids), "two runs resolve to the same scenario and seed (duplicate entries?)")
    return runs
