#!/bin/sh
# Paper-level outcomes of Sect. V-A through host_sim (issue "host_sim ... Scenario I").
# Usage: test_paper.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_paper.sh HOST_SIM PYTHON}
PY=${2:-/usr/bin/python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }

"$HS" run --scenario paper-1 --out "$T/p1" || ko "paper-1 run"
"$HS" run --scenario paper-2 --out "$T/p2" || ko "paper-2 run"

# Paper figures: case 1 converges by 4.162 s, ends correctly scaled, lambda-bar
# far above case 2's (the paper: about 10x; asserted: 8x, the issue's bound).
"$PY" - "$T/p1/summary.json" "$T/p2/summary.json" <<'PYEOF' && ok "paper-1/paper-2 metrics" || ko "paper-1/paper-2 metrics"
import json, sys
p1 = json.load(open(sys.argv[1])); p2 = json.load(open(sys.argv[2]))
checks = [
    ("paper-1 t_conv_s <= 4.162", p1["t_conv_s"] is not None and p1["t_conv_s"] <= 4.162, p1["t_conv_s"]),
    ("paper-1 scale_err_final <= 0.01", p1["scale_err_final"] <= 0.01, p1["scale_err_final"]),
    ("paper-1 e_L_final <= 1e-3", p1["e_L_final"] <= 1e-3, p1["e_L_final"]),
    ("paper-1 lambda6B_min > 0", p1["lambda6B_min"] > 0, p1["lambda6B_min"]),
    ("paper-2 t_conv_s null or >= 1.5x paper-1's", p2["t_conv_s"] is None or p2["t_conv_s"] >= 1.5 * p1["t_conv_s"],
     p2["t_conv_s"]),
    # random motion spreads the team to 16 m; before the bound of the distance
    # term (adse/localize.h) the filter diverged there (e_L 2.48 at the end).
    # Measured with the bound: 0.0068.
    ("paper-2 stays localized: e_L_final <= 0.05", p2["e_L_final"] <= 0.05, p2["e_L_final"]),
    ("lambda_bar_mean ratio >= 8", p1["lambda_bar_mean"] >= 8 * p2["lambda_bar_mean"], p1["lambda_bar_mean"] / p2["lambda_bar_mean"]),
    ("frames: 50 per simulated second", p1["frames"] == 50 * round(p1["duration_s"]) + 1, p1["frames"]),
    ("message latency exactly one tick", p1["msg_age_min_us"] == 2000 and p1["msg_age_max_us"] == 2000,
     (p1["msg_age_min_us"], p1["msg_age_max_us"])),
    ("no message rejected in a clean run", p1["msgs_rejected"] == 0, p1["msgs_rejected"]),
]
bad = 0
for name, good, val in checks:
    print(("  pass " if good else "  FAIL ") + name + ": " + repr(val))
    bad += not good
sys.exit(1 if bad else 0)
PYEOF

# Case 2 converges later than case 1 on the default seed (above) and on
# average: per seed the ratio varies with the random motion (measured, seeds
# 1-8: 1.1x to 5.3x), so over 8 seeds the mean must keep the 1.5x (measured 2.41x).
for s in 1 2 3 4 5 6 7 8; do
    "$HS" run --scenario paper-1 --seed $s --out "$T/s1_$s" > /dev/null || ko "paper-1 seed $s"
    "$HS" run --scenario paper-2 --seed $s --out "$T/s2_$s" > /dev/null || ko "paper-2 seed $s"
done
"$PY" - "$T" <<'PYEOF' && ok "paper-2 converges >= 1.5x later than paper-1 (mean of 8 seeds)" || ko "paper-2 vs paper-1 convergence"
import json, sys, math
t = sys.argv[1]
def tc(d):
    v = json.load(open(d + "/summary.json"))["t_conv_s"]
    return math.inf if v is None else v
a = [tc("%s/s1_%d" % (t, s)) for s in range(1, 9)]
b = [tc("%s/s2_%d" % (t, s)) for s in range(1, 9)]
print("  paper-1 t_conv_s:", a)
print("  paper-2 t_conv_s:", b)
ma, mb = sum(a) / len(a), sum(b) / len(b)
print("  mean %.3f vs %.3f: ratio %.2f" % (ma, mb, mb / ma))
sys.exit(0 if mb >= 1.5 * ma and max(a) <= 4.162 else 1)
PYEOF

# Determinism: same seed, byte-identical timeseries; another seed differs.
"$HS" run --scenario paper-1 --out "$T/p1b" > /dev/null
cmp -s "$T/p1/timeseries.csv" "$T/p1b/timeseries.csv" && ok "same seed: identical timeseries.csv" || ko "same seed differs"
"$HS" run --scenario paper-1 --seed 2 --out "$T/p1c" > /dev/null
cmp -s "$T/p1/timeseries.csv" "$T/p1c/timeseries.csv" && ko "another seed gave identical output" || ok "another seed: different timeseries.csv"

# make run's comparison table over real host_sim summaries (every field they carry; a per-agent list
# in one, link.held_age_max_s, once stopped it with exit 2)
"$HS" run --scenario field-1 --duration 2 --out "$T/f1" > /dev/null || ko "field-1 run"
if "$PY" "$(dirname "$0")/../../tools/compare.py" "$T/p1" "$T/p2" "$T/f1" --markdown "$T/cmp.md" > /dev/null 2> "$T/cmp.err" &&
    grep -q '^| metric | paper-1 | paper-2 | field-1 |' "$T/cmp.md" && grep -q 'link.held_age_max_s (max)' "$T/cmp.md"; then
    ok "compare.py on paper-1, paper-2, field-1: comparison.md written"
else
    ko "compare.py on real summaries: $(cat "$T/cmp.err")"
fi

# tools/field_mc.py over one seed: both runs, the table and the issue's two claims (ok or FAIL each;
# 30 seeds in host_sim/README.md, "field-1")
if "$PY" "$(dirname "$0")/../../tools/field_mc.py" "$HS" --seeds 1 > "$T/fmc" 2> "$T/fmc.err" &&
    grep -q '^| field-1 (active) |' "$T/fmc" && grep -q '^| field-1-random |' "$T/fmc" &&
    grep -q 'active reaches 1% first in [01] of 1 seeds' "$T/fmc" && [ "$(grep -c -e '^- ok ' -e '^- FAIL ' "$T/fmc")" -eq 2 ]; then
    ok "field_mc.py --seeds 1: the table and both claims"
else
    ko "field_mc.py --seeds 1: $(cat "$T/fmc.err") $(tail -3 "$T/fmc")"
fi

echo "paper: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
