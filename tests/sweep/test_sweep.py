#!/usr/bin/python3
"""tools/sweep.py end to end, at a reduced size (2 s runs): the outputs of a study on a local
Dask cluster; the same study on a scheduler and two worker processes started here gives the same
table; a study stopped after some runs (--max-runs, or killed) and restarted runs only the rest.

  test_sweep.py HOST_SIM [-v]

Every wait polls with a deadline (no fixed sleeps), so the tests hold on a loaded machine.
"""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SWEEP = os.path.join(ROOT, "tools", "sweep.py")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import sweep_report  # noqa: E402
import sweep_spec  # noqa: E402

HOST_SIM = os.path.abspath(os.environ.get("HOST_SIM", os.path.join(ROOT, "build", "bin", "host_sim")))
PY = sys.executable
TIMING = ("wall_s", "rtf")  # the only columns that depend on the machine
DEADLINE_S = 300


def wait_for(what, cond, timeout=DEADLINE_S):
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError("timed out after %d s waiting for %s" % (timeout, what))
        time.sleep(0.02)


def write_spec(d, name, spec):
    path = os.path.join(d, name)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(spec, f)
    return path


STUDY = {
    "scenarios": [{"label": "active", "scenario": "paper-1"}, {"label": "random", "scenario": "paper-2"},
                  {"label": "bad", "scenario": "paper-1", "overrides": {"params": {"k_lambda": -1}}}],
    "seeds": [1, 2, 3],
    "overrides": {"randomize": {"p_hat0_sigma_m": 0.1}},
    "grid": {"params.k_lambda_w": [2.0]},
    "compare": [["active", "random"]],
}


def sweep(args, check_rc=None):
    p = subprocess.run([PY, SWEEP, "--host-sim", HOST_SIM, "--duration", "2"] + args,
                       capture_output=True, text=True)
    if check_rc is not None and p.returncode != check_rc:
        raise AssertionError("sweep.py %s: exit %d, expected %d\n%s" % (args, p.returncode, check_rc, p.stderr))
    return p


def read_table(path, drop=TIMING):
    with open(path, encoding="utf-8") as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if c not in drop]
    return [[r[i] for i in keep] for r in rows]


def done_runs(out):
    d = os.path.join(out, "runs")
    if not os.path.isdir(d):
        return {}
    return {n: os.stat(os.path.join(d, n, "summary.json")).st_mtime_ns for n in os.listdir(d)
            if os.path.exists(os.path.join(d, n, "summary.json"))}


class Cluster:
    """A Dask scheduler and two worker processes, started and stopped by the tests."""

    def __init__(self, d):
        self.d, self.procs = d, []
        sf = os.path.join(d, "scheduler.json")
        self.start("scheduler", ["distributed.cli.dask_scheduler", "--port", "0", "--no-dashboard",
                                 "--scheduler-file", sf])
        wait_for("the scheduler file", lambda: self._address(sf))
        self.address = self._address(sf)
        for i in range(2):
            self.start("worker%d" % i, ["distributed.cli.dask_worker", "--scheduler-file", sf, "--nworkers", "1",
                                        "--nthreads", "1", "--no-dashboard", "--local-directory",
                                        os.path.join(d, "w%d" % i)])
        from distributed import Client
        with Client(self.address, timeout="60s") as c:
            c.wait_for_workers(2, timeout=DEADLINE_S)

    @staticmethod
    def _address(sf):
        try:
            with open(sf, encoding="utf-8") as f:
                return json.load(f)["address"]
        except (OSError, ValueError, KeyError):
            return None

    def start(self, name, argv):
        log = open(os.path.join(self.d, name + ".log"), "w")
        self.procs.append(subprocess.Popen([PY, "-m"] + argv, stdout=log, stderr=subprocess.STDOUT))
        log.close()

    def stop(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=60)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


class SpecTest(unittest.TestCase):
    """The spec and the statistics, without running anything."""

    def test_bad_specs_exit_2_with_the_field(self):
        with tempfile.TemporaryDirectory() as d:
            cases = [({"scenarios": ["paper-1"], "seeds": [1], "grids": {}}, "unknown key 'grids' (allowed: scenarios, seeds"),
                     ({"scenarios": ["paper-1"], "seeds": [1, 1]}, "seeds: a seed is listed twice"),
                     ({"scenarios": ["paper-1"], "seeds": [1], "compare": [["paper-1", "x"]]}, "labels: paper-1"),
                     ({"scenarios": ["nope"], "seeds": [1]}, "scenario 'nope'"),
                     ({"seeds": [1]}, "'scenarios' and 'seeds' are required")]
            for spec, msg in cases:
                p = sweep([write_spec(d, "s.json", spec), "--out", os.path.join(d, "o")])
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertIn(msg, p.stderr)

    def test_unreachable_scheduler_exits_2(self):
        with tempfile.TemporaryDirectory() as d:
            p = sweep([write_spec(d, "s.json", {"scenarios": ["paper-1"], "seeds": [1]}), "--out", os.path.join(d, "o"),
                       "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "2s"])
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("cannot reach the Dask scheduler tcp://127.0.0.1:1", p.stderr)

    def test_resolve_crosses_the_grid_and_ids_are_stable(self):
        with tempfile.TemporaryDirectory() as d:
            scn = os.path.join(d, "base.json")
            with open(scn, "w", encoding="utf-8") as f:
                json.dump({"name": "x", "duration_s": 20.0, "params": {"k_lambda": 15.0}}, f)
            spec = sweep_spec.load_spec(write_spec(d, "s.json", {
                "scenarios": [{"file": "base.json", "overrides": {"sensors": {"bearing_noise_deg": 0.5}}}],
                "seeds": {"start": 7, "count": 2}, "grid": {"k_lambda": [1, 2], "duration_s": [3]}}))
            runs = sweep_spec.resolve(spec, HOST_SIM)
            self.assertEqual(len(runs), 4)
            self.assertEqual([r["seed"] for r in runs], [7, 8, 7, 8])
            scn0 = json.loads(runs[2]["text"])
            self.assertEqual((scn0["params"]["k_lambda"], scn0["duration_s"], scn0["seed"]), (2, 3, 7))
            self.assertEqual(scn0["sensors"], {"bearing_noise_deg": 0.5})
            self.assertEqual(runs[0]["condition"], "base k_lambda=1 duration_s=3")
            self.assertEqual([r["id"] for r in runs], [r["id"] for r in sweep_spec.resolve(spec, HOST_SIM)])
            self.assertEqual(len({r["id"] for r in runs}), 4)

    def test_stats_count_never_as_infinity(self):
        rows = [{"condition": "A", "scenario": "A", "seed": s, "status": "ok", "t_conv_s": t, "t_scale_1pct_s": u}
                for s, t, u in ((1, 1.0, 2.0), (2, 2.0, None), (3, 3.0, None), (4, None, None))]
        rows += [{"condition": "B", "scenario": "B", "seed": s, "status": "ok", "t_conv_s": t, "t_scale_1pct_s": u}
                 for s, t, u in ((1, 1.5, 3.0), (2, 1.0, None), (3, 3.0, None), (4, 4.0, 4.0))]
        rows.append({"condition": "B", "scenario": "B", "seed": 5, "status": "failed"})
        cs = sweep_report.condition_stats(rows)
        self.assertEqual(cs[0]["t_conv_s"]["median"], 2.5)
        self.assertEqual(cs[0]["t_conv_s"]["never"], 1)
        self.assertEqual(cs[0]["t_conv_s"]["q1"], 1.75)
        self.assertEqual(cs[0]["t_conv_s"]["q3"], float("inf"))
        self.assertEqual(cs[0]["t_scale_1pct_s"]["median"], float("inf"))
        self.assertEqual((cs[1]["runs"], cs[1]["ok"], cs[1]["failed"]), (5, 4, 1))
        ps = sweep_report.pair_stats(rows, {"grid": [], "compare": [["A", "B"]]})
        # seed 1: 2 < 3 (A); 2: never = never, 2 > 1 (B); 3: tie; 4: never > 4 (B)
        self.assertEqual((ps[0]["seeds"], ps[0]["wins"], ps[0]["losses"], ps[0]["ties"]), (4, 1, 2, 1))
        self.assertEqual(ps[0]["win_rate"], 0.25)


class StudyTest(unittest.TestCase):
    """Real runs: a local cluster, a started cluster, and interrupted studies."""

    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="adse-test-sweep-")
        cls.spec = write_spec(cls.d, "study.json", STUDY)
        cls.local = os.path.join(cls.d, "local")
        cls.local_run = sweep([cls.spec, "--out", cls.local, "--workers", "2",
                               "--cdf", os.path.join(cls.local, "cdf.pdf")], check_rc=1)
        cls.cluster = Cluster(cls.d)

    @classmethod
    def tearDownClass(cls):
        cls.cluster.stop()
        shutil.rmtree(cls.d, ignore_errors=True)

    def test_local_study_writes_table_stats_plots(self):
        for n, magic in (("results.csv", b"run_id,"), ("stats.md", b"# Study"), ("stats.json", b"{"),
                         ("dist.png", b"\x89PNG"), ("cdf.pdf", b"%PDF")):
            with open(os.path.join(self.local, n), "rb") as f:
                self.assertEqual(f.read(len(magic)), magic, n)
        with open(os.path.join(self.local, "results.csv"), encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 9)
        for col in ("scenario", "seed", "params.k_lambda_w", "status", "error", "t_conv_s", "t_scale_1pct_s",
                    "scale_err_final", "consensus_err_final.lambda_bar", "chi_tilde_final.0-1"):
            self.assertIn(col, rows[0])
        ok = [r for r in rows if r["status"] == "ok"]
        self.assertEqual(sorted((r["scenario"], r["seed"]) for r in ok),
                         [(s, str(k)) for s in ("active", "random") for k in (1, 2, 3)])
        self.assertTrue(all(r["duration_s"] == "2.0" and r["params.k_lambda_w"] == "2.0" for r in ok))
        bad = [r for r in rows if r["scenario"] == "bad"]
        self.assertEqual([r["status"] for r in bad], ["failed"] * 3)
        self.assertIn("'params.k_lambda': value -1 is outside [0, 1000]", bad[0]["error"])
        self.assertIn("sweep: failed: bad", self.local_run.stderr)
        for r in ok:  # each row is the run's own summary.json
            with open(os.path.join(self.local, "runs", r["run_id"], "summary.json"), encoding="utf-8") as f:
                s = json.load(f)
            self.assertEqual((s["seed"], repr(s["scale_err_final"])), (int(r["seed"]), r["scale_err_final"]))
        with open(os.path.join(self.local, "stats.json"), encoding="utf-8") as f:
            st = json.load(f)
        self.assertEqual([(c["condition"], c["ok"], c["failed"]) for c in st["conditions"]],
                         [("active k_lambda_w=2.0", 3, 0), ("random k_lambda_w=2.0", 3, 0), ("bad k_lambda_w=2.0", 0, 3)])
        self.assertEqual(st["pairs"][0]["seeds"], 3)
        with open(os.path.join(self.local, "stats.md"), encoding="utf-8") as f:
            self.assertIn("| active | random |", f.read())
        self.assertIn("runs, 0 failed", self.local_run.stderr)  # the progress bar

    def test_cluster_study_gives_the_same_table_and_files(self):
        out = os.path.join(self.d, "cluster")
        sweep([self.spec, "--out", out, "--scheduler", self.cluster.address], check_rc=1)
        self.assertEqual(read_table(os.path.join(out, "results.csv")),
                         read_table(os.path.join(self.local, "results.csv")))
        ids = sorted(done_runs(self.local))
        self.assertEqual(sorted(done_runs(out)), ids)
        for i in ids:
            for n in ("scenario.json", "timeseries.csv", "trajectories.csv"):
                with open(os.path.join(out, "runs", i, n), "rb") as a, \
                        open(os.path.join(self.local, "runs", i, n), "rb") as b:
                    self.assertEqual(a.read(), b.read(), "runs/%s/%s" % (i, n))

    def test_max_runs_then_restart_runs_only_the_missing(self):
        out = os.path.join(self.d, "resume")
        p = sweep([self.spec, "--out", out, "--scheduler", self.cluster.address, "--max-runs", "4"], check_rc=0)
        self.assertIn("9 runs in the study, 0 already done, 4 to run", p.stderr)
        with open(os.path.join(out, "results.csv"), encoding="utf-8") as f:
            st = [r["status"] for r in csv.DictReader(f)]
        self.assertEqual((st.count("ok"), st.count("missing")), (4, 5))
        first = done_runs(out)
        p = sweep([self.spec, "--out", out, "--scheduler", self.cluster.address], check_rc=1)
        self.assertIn("9 runs in the study, 4 already done, 5 to run", p.stderr)
        after = done_runs(out)
        self.assertEqual({k: after[k] for k in first}, first)  # not rewritten
        self.assertEqual(len(after), 6)
        p = sweep([self.spec, "--out", out, "--scheduler", self.cluster.address], check_rc=1)
        self.assertIn("9 runs in the study, 6 already done, 3 to run", p.stderr)  # failed runs are retried
        self.assertEqual(done_runs(out), after)

    def test_killed_study_restarts_with_the_missing_runs(self):
        out = os.path.join(self.d, "killed")
        spec = write_spec(self.d, "long.json", {"scenarios": ["paper-1"], "seeds": {"start": 1, "count": 24}})
        argv = [PY, SWEEP, spec, "--out", out, "--host-sim", HOST_SIM, "--duration", "4",
                "--scheduler", self.cluster.address, "--keep", "summary"]
        p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_for("3 finished runs", lambda: len(done_runs(out)) >= 3)
        finally:
            p.send_signal(signal.SIGKILL)
            p.wait()
        before = done_runs(out)
        self.assertLess(len(before), 24, "the study finished before it was killed")
        r = subprocess.run(argv, capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("24 runs in the study, %d already done, %d to run" % (len(before), 24 - len(before)), r.stderr)
        after = done_runs(out)
        self.assertEqual(len(after), 24)
        self.assertEqual({k: after[k] for k in before}, before)
        self.assertEqual([n for n in os.listdir(os.path.join(out, "runs")) if n.startswith(".")], [])
        self.assertEqual(sorted(os.listdir(os.path.join(out, "runs", min(after)))), ["scenario.json", "summary.json"])


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        HOST_SIM = os.path.abspath(sys.argv.pop(1))
    unittest.main()
