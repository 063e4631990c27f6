#!/bin/sh
# Paper-level outcomes of Sect. V-B through host_sim: paper-3 (formation control
# only) against paper-4 (formation + null-space active perception (13)-(16)).
# Usage: test_formation.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_formation.sh HOST_SIM PYTHON}
PY=${2:-/usr/bin/python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }

"$HS" run --scenario paper-3 --out "$T/p3" || ko "paper-3 run"
"$HS" run --scenario paper-4 --out "$T/p4" || ko "paper-4 run"

"$PY" - "$T/p3" "$T/p4" <<'PYEOF' && ok "paper-3/paper-4 claims" || ko "paper-3/paper-4 claims"
import csv, json, sys
d3, d4 = sys.argv[1], sys.argv[2]
s3 = json.load(open(d3 + "/summary.json")); s4 = json.load(open(d4 + "/summary.json"))
r3 = list(csv.DictReader(open(d3 + "/timeseries.csv"))); r4 = list(csv.DictReader(open(d4 + "/timeseries.csv")))
n = len(r4)
assert len(r3) == n and all(a["t_s"] == b["t_s"] for a, b in zip(r3, r4)), "time grids differ"
f = lambda r, c: float(r[c])
# lambda-bar (true) averaged over the rows where paper-4's optimisation is on (k_E > 0.5), same rows in both
on = [k for k in range(n) if f(r4[k], "k_E_0") > 0.5]
lb4 = sum(f(r4[k], "lambda_bar") for k in on) / max(1, len(on))
lb3 = sum(f(r3[k], "lambda_bar") for k in on) / max(1, len(on))
# e_F of paper-4 against paper-3, at every logged instant. Bound 0.25 (measured
# 0.150 at t ~ 1.3 s, while the rotation runs at 0.6 rad/s): the null-space
# motion is exact only for kinematic agents with a metric estimate; the 6-DOF
# velocity loops lag the rotating command and the estimate is 1.7x too large
# for the first second. A third of e_F(0) = 0.70, and nothing at the end.
ef_excess = max(f(b, "e_F") - f(a, "e_F") for a, b in zip(r3, r4))
agents = [k.split("_")[-1] for k in r4[0] if k.startswith("k_E_")]
# agreement at the end: each agent's estimate of each global quantity against
# its true network value (the mean of the agents' inputs; host_sim/README.md)
last = r4[-1]
def rel(est, true):
    return abs(est - true) / abs(true)
err = {
    "lambda_bar": max(rel(f(last, "lambda_bar_est_" + i), f(last, "lambda_bar_agents")) for i in agents),
    "barycenter": max(max(abs(f(last, "bary_%s_est_%s" % (c, i)) - f(last, "bary_" + c)) for c in "xyz") /
                      max(abs(f(last, "bary_" + c)) for c in "xyz") for i in agents),
    "E": max(rel(f(last, "E_est_" + i), f(last, "E")) for i in agents),
    "grad_w": max(rel(f(last, "grad_w_est_" + i), f(last, "grad_w")) for i in agents),
}
# For E and the sum (14) the claim is the error against the scale at which they
# act (E_lo for the gate (16); the largest |sum (14)| while k_E > 0.5 for (15)):
# both end near zero (E at its float noise floor, ~1e-7 of E_lo; the sum (14)
# nearly cancels), so their relative errors measure the consensus's tracking of
# a vanishing signal, not what the gate and (15) see. Reported beside it: the
# relative errors, measured at the end 0.41% / 0.70% with w_lambda(0) = 0.6,
# 1.06% / 1.80% since paper-4 starts at 0 (adse/formation.h); the scaled ones
# 5e-10 / 1.6e-7.
E_lo = 1e-4
gw_scale = max(abs(f(r4[k], "grad_w")) for k in on) if on else 1.0
err_scaled = {
    "E": max(abs(f(last, "E_est_" + i) - f(last, "E")) / max(abs(f(last, "E")), E_lo) for i in agents),
    "grad_w": max(abs(f(last, "grad_w_est_" + i) - f(last, "grad_w")) / max(abs(f(last, "grad_w")), gw_scale)
                  for i in agents),
}
t3, t4 = s3["t_conv_s"], s4["t_conv_s"]
checks = [
    ("paper-4 t_conv_s <= 1.644", t4 is not None and t4 <= 1.644, t4),
    ("paper-3 t_conv_s null or >= 3x paper-4's", t3 is None or (t4 is not None and t3 >= 3 * t4), t3),
    ("k_E > 0.5 somewhere in paper-4", len(on) > 0, len(on)),
    ("lambda-bar while k_E > 0.5: paper-4 >= 10x paper-3", lb4 >= 10 * lb3, (lb4, lb3, lb4 / lb3 if lb3 else None)),
    ("paper-3 e_F_final <= 1e-2", s3["e_F_final"] <= 1e-2, s3["e_F_final"]),
    ("paper-4 e_F_final <= 1e-2", s4["e_F_final"] <= 1e-2, s4["e_F_final"]),
    ("paper-4 e_F <= paper-3 e_F + 0.25 at all times", ef_excess <= 0.25, ef_excess),
    ("paper-4 k_E < 0.05 at the end", s4["k_E_final_max"] < 0.05, s4["k_E_final_max"]),
    ("paper-4 |w_lambda| < 1e-3 rad/s at the end", s4["w_lambda_final_max"] < 1e-3, s4["w_lambda_final_max"]),
    ("paper-4 scale_err_final <= 0.01", s4["scale_err_final"] <= 0.01, s4["scale_err_final"]),
    ("agents agree on lambda-bar within 1%", err["lambda_bar"] <= 0.01, err["lambda_bar"]),
    ("agents agree on the barycenter within 1%", err["barycenter"] <= 0.01, err["barycenter"]),
    ("agents agree on E within 1% of E_lo", err_scaled["E"] <= 0.01, (err_scaled["E"], "relative:", err["E"])),
    ("agents agree on the sum (14) within 1% of its scale", err_scaled["grad_w"] <= 0.01,
     (err_scaled["grad_w"], "relative:", err["grad_w"])),
    ("summary.json agrees with the CSV", abs(s4["consensus_err_final"]["lambda_bar"] - err["lambda_bar"]) <= 1e-6,
     s4["consensus_err_final"]),
]
bad = 0
for name, good, val in checks:
    print(("  pass " if good else "  FAIL ") + name + ": " + repr(val))
    bad += not good
sys.exit(1 if bad else 0)
PYEOF

"$HS" run --scenario paper-4 --out "$T/p4b" > /dev/null
cmp -s "$T/p4/timeseries.csv" "$T/p4b/timeseries.csv" && ok "paper-4 deterministic" || ko "paper-4 differs between runs"

# a formation scenario without its desired formation is an input error
"$HS" show paper-4 | "$PY" -c 'import json,sys; d=json.load(sys.stdin); del d["formation"]; json.dump(d,open(sys.argv[1],"w"))' "$T/nf.json"
"$HS" run --scenario-file "$T/nf.json" --out "$T/nf" > "$T/nf.err" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "formation" "$T/nf.err" && [ ! -e "$T/nf/summary.json" ] && ok "missing formation: exit 2, named" || ko "missing formation: rc $rc: $(cat "$T/nf.err")"

echo "formation: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
