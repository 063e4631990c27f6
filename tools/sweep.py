#!/usr/bin/python3
"""sweep.py: a Monte Carlo study of host_sim runs on Dask (tools/README.md, "sweep.py").

  sweep.py SPEC.json --out DIR [--scheduler tcp://HOST:8786] [--workers N] [--host-sim PATH]
           [--duration S] [--max-runs N] [--keep all|summary] [--dist F] [--cdf F] [--quiet]

Runs every (scenario, grid point, seed) of the spec into DIR/runs/<id>/ (id: a hash of the run's
resolved scenario JSON and seed), skipping runs already there, then writes DIR/results.csv,
DIR/stats.md, DIR/stats.json, DIR/dist.png and DIR/cdf.png. The workers run host_sim in a private
temporary folder and send the files back; only this process writes DIR, so a remote cluster needs
the host_sim binary on its workers but no shared file system.
Exit codes: 0 every run ok, 1 some run failed (all outputs are still written), 2 bad usage or spec.
"""

import argparse
import json
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_report  # noqa: E402
import sweep_spec  # noqa: E402

RUN_FILES = ("summary.json", "timeseries.csv", "trajectories.csv")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_one(host_sim, text, seed, keep):
    """On a worker: one host_sim run in a temporary folder; returns its exit code, the tail of its
    stderr and the bytes of its output files (all of them, or summary.json only)."""
    import os as _os
    import socket
    import subprocess as _sp
    import tempfile
    with tempfile.TemporaryDirectory(prefix="adse-sweep-") as d:
        sf = _os.path.join(d, "scenario.json")
        with open(sf, "w", encoding="utf-8") as f:
            f.write(text)
        out = _os.path.join(d, "out")
        cmd = [host_sim, "run", "--scenario-file", sf, "--seed", str(seed), "--out", out, "--quiet"]
        try:
            p = _sp.run(cmd, capture_output=True, text=True)
            rc, err = p.returncode, p.stderr
        except OSError as e:
            rc, err = -1, "%s: %s" % (host_sim, e.strerror)
        err = err.replace(d + _os.sep, "")  # the temporary folder's name would make errors differ
        files = {}
        if rc == 0:
            names = ("summary.json",) if keep == "summary" else RUN_FILES
            for n in names:
                path = _os.path.join(out, n)
                if _os.path.exists(path):
                    with open(path, "rb") as f:
                        files[n] = f.read()
        return {"rc": rc, "stderr": err[-4000:], "files": files, "host": socket.gethostname()}


def run_dir(out, run):
    return os.path.join(out, "runs", run["id"])


def is_done(out, run):
    """True when the run's folder holds its summary.json and the same resolved scenario."""
    d = run_dir(out, run)
    try:
        with open(os.path.join(d, "scenario.json"), encoding="utf-8") as f:
            if f.read() != run["text"]:
                return False
        with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
            return json.load(f).get("seed") == run["seed"]
    except (OSError, ValueError):
        return False


def store(out, run, res):
    """Write one run's folder atomically (a temporary folder, renamed): scenario.json, the files
    host_sim wrote, and failed.json with the exit code and error text when it failed."""
    final = run_dir(out, run)
    tmp = os.path.join(out, "runs", ".tmp-%s-%d" % (run["id"], os.getpid()))
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    with open(os.path.join(tmp, "scenario.json"), "w", encoding="utf-8") as f:
        f.write(run["text"])
    for n, data in res["files"].items():
        with open(os.path.join(tmp, n), "wb") as f:
            f.write(data)
    if res["rc"] != 0 or "summary.json" not in res["files"]:
        lines = [ln for ln in res["stderr"].strip().splitlines() if ln.strip()]
        err = lines[-1] if lines else "host_sim exited with code %d and no message" % res["rc"]
        with open(os.path.join(tmp, "failed.json"), "w", encoding="utf-8") as f:
            json.dump({"rc": res["rc"], "error": err, "stderr": res["stderr"], "host": res["host"]}, f, indent=1)
    shutil.rmtree(final, ignore_errors=True)
    os.replace(tmp, final)
    return "failed.json" not in os.listdir(final)


class Progress:
    """A one-line progress bar on stderr: redrawn in place on a terminal, else a line per 10%."""

    def __init__(self, total, quiet):
        self.total, self.quiet, self.t0 = total, quiet, time.monotonic()
        self.tty, self.last = sys.stderr.isatty(), -1

    def update(self, done, failed):
        if self.quiet or self.total == 0:
            return
        el = time.monotonic() - self.t0
        eta = el / done * (self.total - done) if done else 0.0
        n = 30 * done // self.total
        line = "sweep: [%s%s] %d/%d runs, %d failed, %.0f s, eta %.0f s" % (
            "#" * n, "." * (30 - n), done, self.total, failed, el, eta)
        if self.tty:
            sys.stderr.write("\r" + line + ("\n" if done == self.total else ""))
        elif 10 * done // self.total != self.last or done == self.total:
            self.last = 10 * done // self.total
            sys.stderr.write(line + "\n")
        sys.stderr.flush()


def make_client(args):
    from dask.distributed import Client, LocalCluster
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout=args.connect_timeout), None
        except (OSError, ValueError) as e:  # asyncio / distributed timeouts are OSErrors
            print("sweep.py: error: cannot reach the Dask scheduler %s: %s" % (args.scheduler, e), file=sys.stderr)
            sys.exit(2)
    n = args.workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def execute(args, todo):
    """Run the missing runs on Dask, storing each as it finishes. Returns (ok, failed) counts."""
    from dask.distributed import as_completed
    client, cluster = make_client(args)
    bar, ok, failed = Progress(len(todo), args.quiet), 0, 0
    try:
        futs = {}
        for r in todo:
            f = client.submit(run_one, args.host_sim, r["text"], r["seed"], args.keep,
                              key="adse-run-" + r["id"], pure=False)
            futs[f] = r
        bar.update(0, 0)
        for f in as_completed(futs):
            try:
                res = f.result()
            except Exception as e:  # a worker lost or the task raised: a failed run, not a lost one
                res = {"rc": -1, "stderr": "dask: %s: %s" % (type(e).__name__, e), "files": {}, "host": "?"}
            if store(args.out, futs[f], res):
                ok += 1
            else:
                failed += 1
            bar.update(ok + failed, failed)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return ok, failed


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="sweep.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="the study spec (JSON; tools/README.md)")
    ap.add_argument("--out", required=True, metavar="DIR", help="the study folder (created if missing)")
    ap.add_argument("--scheduler", metavar="URL", help="a running Dask scheduler, e.g. tcp://HOST:8786 "
                    "(default: a local cluster of --workers processes)")
    ap.add_argument("--workers", type=int, metavar="N", help="local cluster size (default: all cores)")
    ap.add_argument("--host-sim", default=os.path.join(ROOT, "build", "bin", "host_sim"), metavar="PATH",
                    help="the host_sim binary, as the workers see it (default: build/bin/host_sim)")
    ap.add_argument("--duration", type=float, metavar="S", help="override every run's duration_s")
    ap.add_argument("--max-runs", type=int, metavar="N", help="run at most N of the missing runs, then report")
    ap.add_argument("--keep", choices=("all", "summary"), default="all",
                    help="files kept per run: all (default) or summary.json only")
    ap.add_argument("--connect-timeout", default="30s", metavar="T", help="for --scheduler (default 30s)")
    ap.add_argument("--dist", metavar="FILE", help="the distribution plot (default DIR/dist.png; "
                    "the format from the extension: .png, .pdf, .svg)")
    ap.add_argument("--cdf", metavar="FILE", help="the CDF plot (default DIR/cdf.png)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        ap.error("--workers %d: expected at least 1" % args.workers)
    if args.max_runs is not None and args.max_runs < 0:
        ap.error("--max-runs %d: expected 0 or more" % args.max_runs)
    if args.duration is not None and not (0 < args.duration <= 3600):
        ap.error("--duration %g: expected seconds in (0, 3600]" % args.duration)
    args.dist = args.dist or os.path.join(args.out, "dist.png")
    args.cdf = args.cdf or os.path.join(args.out, "cdf.png")
    for opt, f in (("--dist", args.dist), ("--cdf", args.cdf)):
        if os.path.splitext(f)[1].lower() not in sweep_report.figstyle.FORMATS:
            ap.error("%s %s: unknown extension (expected .png, .pdf or .svg)" % (opt, f))
    args.host_sim = os.path.abspath(args.host_sim)
    return args


def main(argv):
    args = parse_args(argv)
    try:
        spec = sweep_spec.load_spec(args.spec)
        runs = sweep_spec.resolve(spec, args.host_sim, args.duration)
    except sweep_spec.SpecError as e:
        print("sweep.py: error: %s" % e, file=sys.stderr)
        return 2
    runs_dir = os.path.join(args.out, "runs")
    os.makedirs(runs_dir, exist_ok=True)
    for n in os.listdir(runs_dir):  # left by a sweep that was killed while storing a run
        if n.startswith(".tmp-"):
            shutil.rmtree(os.path.join(runs_dir, n), ignore_errors=True)
    todo = [r for r in runs if not is_done(args.out, r)]
    skipped = len(runs) - len(todo)
    if args.max_runs is not None:
        todo = todo[:args.max_runs]
    print("sweep: %d runs in the study, %d already done, %d to run" % (len(runs), skipped, len(todo)),
          file=sys.stderr)
    t0 = time.monotonic()
    if todo:
        execute(args, todo)
    wall = time.monotonic() - t0
    rows = sweep_report.collect(args.out, runs, spec)
    sweep_report.write_all(args.out, rows, spec, (args.dist, args.cdf))
    n = {s: sum(1 for r in rows if r["status"] == s) for s in ("ok", "failed", "missing")}
    print("sweep: ran %d in %.1f s; study: %d ok, %d failed, %d missing -> %s/results.csv, stats.md, %s, %s"
          % (len(todo), wall, n["ok"], n["failed"], n["missing"], args.out, args.dist, args.cdf), file=sys.stderr)
    failed = [r for r in rows if r["status"] == "failed"]
    for r in failed[:10]:
        print("sweep: failed: %s seed %d (runs/%s): %s" % (r["condition"], r["seed"], r["run_id"], r["error"]),
              file=sys.stderr)
    if len(failed) > 10:
        print("sweep: ... and %d more failed runs (results.csv, column error)" % (len(failed) - 10), file=sys.stderr)
    return 1 if n["failed"] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
