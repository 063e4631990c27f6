#!/usr/bin/python3
"""The LCM types with the LCM ecosystem's own tools: lcm-gen's C, Python and Java targets accept
them, and a recorded log of a run (host_sim run --transport lcm --lcm-log) decodes with the
lcm-gen'd Python classes and agrees with the run's trajectories.csv.

Debian 12 packages no Python lcm module (python3-lcm does not exist), so the log is read by the
small reader below, of the documented LCM log format (lcm-proj.github.io, "Log file format": per
event a sync word 0xEDA1DA01, event number and timestamp int64, channel and data lengths int32,
the channel, the data; big-endian), and each event is decoded by the generated class's decode(),
which also checks the type's fingerprint.

usage: test_pydecode.py BIN_DIR LCM_FILE...
"""

import csv
import importlib
import os
import shutil
import struct
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True
SYNC = 0xEDA1DA01
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print("ok   " + name)
    else:
        failed += 1
        print("FAIL %s %s" % (name, detail))


def read_log(path):
    """[(channel, data bytes)] of an LCM log file."""
    out = []
    with open(path, "rb") as f:
        while True:
            head = f.read(28)
            if len(head) < 28:
                return out
            sync, _, _, clen, dlen = struct.unpack(">IqqII", head)
            if sync != SYNC:
                raise ValueError("%s: bad sync word 0x%08x at offset %d" % (path, sync, f.tell() - 28))
            out.append((f.read(clen).decode("ascii"), f.read(dlen)))


def main():
    bindir, types = sys.argv[1], sys.argv[2:]
    tmp = tempfile.mkdtemp(prefix="adse_pydecode_")
    try:
        for flag, what in (("-c", "C"), ("-p", "Python"), ("-j", "Java")):
            d = os.path.join(tmp, what)
            os.makedirs(d)
            args = ["lcm-gen", flag] + (["--c-cpath", d, "--c-hpath", d] if flag == "-c" else
                                        ["--ppath", d] if flag == "-p" else ["--jpath", d]) + types
            r = subprocess.run(args, capture_output=True, text=True)
            check("lcm-gen %s (%s) accepts the types" % (flag, what), r.returncode == 0, r.stderr)
        py = os.path.join(tmp, "Python")
        for f in sorted(os.listdir(os.path.join(py, "adse"))):
            if f.endswith(".py"):
                try:
                    compile(open(os.path.join(py, "adse", f)).read(), f, "exec")
                except SyntaxError as e:
                    check("generated Python adse/%s compiles" % f, False, str(e))
        sys.path.insert(0, py)
        adse = {n: getattr(importlib.import_module("adse." + n), n)
                for n in ("sim_ctrl", "agent_status", "tick_input", "tick_output", "world_state")}
        log, out = os.path.join(tmp, "run.lcmlog"), os.path.join(tmp, "run")
        r = subprocess.run([os.path.join(bindir, "host_sim"), "run", "--scenario", "paper-1", "--duration", "0.2",
                            "--quiet", "--transport", "lcm", "--lcm-log", log, "--out", out],
                           capture_output=True, text=True)
        check("an LCM run with --lcm-log", r.returncode == 0, r.stderr)
        kinds = {"ADSE_CTRL": "sim_ctrl", "ADSE_STATUS_": "agent_status", "ADSE_IN_": "tick_input",
                 "ADSE_OUT_": "tick_output", "ADSE_WORLD": "world_state"}
        counts, bad, world, outs = {}, [], {}, {}
        for ch, data in read_log(log):
            kind = next((k for p, k in kinds.items() if ch == p or (p.endswith("_") and ch.startswith(p))), None)
            if ch == "LCM_SELF_TEST":
                continue  # liblcm's own probe on udpm URLs, not an adse channel
            if ch == "ADSE_LOG_DIGEST":
                continue  # the log's integrity record (host_sim/README.md, "Log format"), not an LCM type
            try:
                m = adse[kind].decode(data)
            except (KeyError, ValueError, struct.error) as e:
                bad.append("%s: %s" % (ch, e))
                continue
            counts[kind] = counts.get(kind, 0) + 1
            if kind == "world_state":
                world[m.tick] = m
            elif kind == "tick_output":
                outs[(m.tick, m.agent_id)] = m
        check("every event of the log decodes with the lcm-gen'd Python types (%d events)" % sum(counts.values()),
              not bad and len(counts) == 5, "; ".join(bad[:3]) + " counts %s" % counts)
        check("one ADSE_WORLD per tick (101 ticks)", counts.get("world_state") == 101, str(counts))
        with open(os.path.join(out, "trajectories.csv")) as f:
            rows = list(csv.DictReader(f))
        worst = 0.0
        for row in rows:
            k = int(round(float(row["t_s"]) / 0.002))
            for i in range(6):
                w, o = world[k], outs[(k, i)]
                for a, col in enumerate("xyz"):
                    worst = max(worst, abs(w.p_w[i][a] - float(row["%s_%d" % (col, i)])),
                                abs(o.tel.pose[a] - float(row["%sh_%d" % (col, i)])))
        check("the decoded true and estimated positions are the run's trajectories.csv (%d rows, worst %.2g m)"
              % (len(rows), worst), len(rows) == 5 and worst < 1e-6)
        lam = [n.lambda_ij for m in outs.values() for n in m.tel.nbr[:m.tel.n_nbrs]]
        check("nbr_telemetry.lambda_ij (renamed from 'lambda', a Python keyword) decodes",
              any(x > 0 for x in lam), str(lam[:5]))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("pydecode: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
