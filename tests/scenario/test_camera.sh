#!/bin/sh
# A real camera through host_sim (issue 11): outliers, detections of robots that
# are not neighbours, an occlusion, frame dropout, and the seeded randomisation.
# Usage: test_camera.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_camera.sh HOST_SIM PYTHON}
PY=${2:-/usr/bin/python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }

"$HS" show paper-1 > "$T/p1.json" || ko "show paper-1"
"$PY" - "$T" <<'PYEOF' || ko "writing the scenarios"
import json, sys
t = sys.argv[1]
base = json.load(open(t + "/p1.json"))
def variant(name, sensors=None, randomize=None, duration=None, params=None):
    d = json.loads(json.dumps(base))
    d["name"] = name
    # (show leaves out the parameters that follow the camera: host_sim/README.md)
    d["params"].update(params or {})
    if sensors: d.setdefault("sensors", {}).update(sensors)
    if randomize: d["randomize"] = randomize
    if duration: d["duration_s"] = duration
    json.dump(d, open("%s/%s.json" % (t, name), "w"))
variant("outliers", {"outlier_fraction": 0.05, "detect_all": True})
variant("occlusion", {"occlusions": [{"agent": 0, "target": 1, "from_s": 5.0, "duration_s": 2.0}]}, duration=12.0)
variant("dropout", {"frame_dropout": 0.2})
variant("rand", randomize={"p_hat0_sigma_m": 0.2, "psi_hat0_sigma_deg": 5.0}, duration=2.0)
variant("fov", {"fov_half_angle_deg": 60.0})
variant("fov_noyaw", {"fov_half_angle_deg": 60.0}, params={"k_yaw_fov": 0.0})
PYEOF

"$HS" run --scenario paper-1 --out "$T/clean" > /dev/null || ko "clean paper-1"
"$HS" run --scenario-file "$T/outliers.json" --out "$T/outliers" > /dev/null 2> "$T/err" || { ko "outliers: the run failed"; cat "$T/err"; }
"$HS" run --scenario-file "$T/occlusion.json" --out "$T/occlusion" > /dev/null || ko "occlusion: the run failed"
"$HS" run --scenario-file "$T/dropout.json" --out "$T/dropout" > /dev/null || ko "dropout: the run failed"
for s in 1 2; do "$HS" run --scenario-file "$T/rand.json" --seed $s --out "$T/rand$s" > /dev/null || ko "rand seed $s"; done
"$HS" run --scenario-file "$T/rand.json" --seed 1 --out "$T/rand1b" > /dev/null || ko "rand seed 1 again"
for v in fov fov_noyaw; do "$HS" run --scenario-file "$T/$v.json" --out "$T/$v" > /dev/null || ko "$v: the run failed"; done

"$PY" - "$T" <<'PYEOF' && ok "camera claims" || ko "camera claims"
import csv, json, sys
t = sys.argv[1]
S = lambda n: json.load(open("%s/%s/summary.json" % (t, n)))
R = lambda n: list(csv.DictReader(open("%s/%s/timeseries.csv" % (t, n))))
clean, out = S("clean"), S("outliers")
# 5% outliers and every other robot in view: the run completes (no rejected tick), the agents
# drop the other robots' detections by id and gate >= 99% of the outliers among their
# neighbours' detections (agent_edges.c: 0.02% of random directions pass the 0.03 rad gate),
# and the convergence time stays within 1.2x of the clean run (measured: 1.562 s, clean 1.564 s;
# at the 0.1 rad gate before, one outlier that passed at t = 11.34 s took the scale error to 18%
# and t_conv_s to 11.4 s)
assert out["bearings_unknown"] > 0, out["bearings_unknown"]
assert out["outliers_injected"] > 100, out["outliers_injected"]
assert out["bearings_gated"] >= 0.99 * out["outliers_injected"], (out["bearings_gated"], out["outliers_injected"])
assert out["t_conv_s"] is not None and out["t_conv_s"] <= 1.2 * clean["t_conv_s"], (out["t_conv_s"], clean["t_conv_s"])
print("     outliers: %d injected, %d gated, %d other-robot detections dropped; t_conv %.3f s (clean %.3f s)"
      % (out["outliers_injected"], out["bearings_gated"], out["bearings_unknown"], out["t_conv_s"], clean["t_conv_s"]))
# agent 1 out of agent 0's view for 2 s from t = 5 s: e_L never exceeds 2x its value in the
# second before the outage, and the bearing is reacquired (e_L back within that bound after it)
r = R("occlusion")
eL = lambda t0, t1: max(float(x["e_L"]) for x in r if t0 <= float(x["t_s"]) < t1)
before, during, after = eL(4.0, 5.0), eL(5.0, 7.0), eL(7.0, 12.0)
assert during <= 2.0 * before and after <= 2.0 * before, (before, during, after)
print("     occlusion: max e_L %.3g before, %.3g during, %.3g after" % (before, during, after))
# 20% of frames lost: still converges
d = S("dropout")
assert d["t_conv_s"] is not None and d["scale_err_final"] < 0.01, d
# the seed changes the experiment (the initial estimate), and only the seed
a, b, a2 = (open("%s/%s/timeseries.csv" % (t, n)).read() for n in ("rand1", "rand2", "rand1b"))
assert a == a2, "same seed, different bytes"
assert a != b, "seeds 1 and 2 gave the same run"
# a 60 deg half-angle field of view (3 of paper-1's 16 edges in view at t = 0): the yaw law toward
# the sensed neighbours (adse/agent.h, 'Field of view') localizes the team (measured: scale error
# 0.40%, e_L 4.6e-3); without it the team never localizes (26%, e_L 0.63)
f, f0 = S("fov"), S("fov_noyaw")
assert f["scale_err_final"] <= 0.01 and f["e_L_final"] <= 0.01, (f["scale_err_final"], f["e_L_final"])
assert f0["scale_err_final"] > 0.1, f0["scale_err_final"]
print("     field of view 60 deg: scale error %.4f, e_L %.2e (no yaw law: %.4f, %.2e)"
      % (f["scale_err_final"], f["e_L_final"], f0["scale_err_final"], f0["e_L_final"]))
PYEOF

echo "camera: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
