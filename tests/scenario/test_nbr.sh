#!/bin/sh
# A build of other maxima runs teams the default build refuses (issue 13): a complete graph
# on 8 agents (7 neighbours each) in the 32-neighbour build converges, and the default build
# refuses it naming the limit; a random team of 15 (k-nearest, k = 3) converges, active motion
# before random (teams beyond 8 need the lambda^p channel's sub-steps: adse/consensus.h,
# 'Team size').
# Usage: test_nbr.sh DEFAULT_HOST_SIM WIDE_HOST_SIM
set -u
HS=$1
WIDE=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT INT TERM
fail=0
cat > "$T/k8.json" <<'JSON'
{"name": "complete-8", "description": "complete graph on 8 agents", "motion": "active", "duration_s": 6.0,
 "seed": 1, "generate": {"n_agents": 8, "layout": {"kind": "sphere", "radius_m": 2.0, "center_m": [0, 0, 2]},
 "graph": {"kind": "complete"}}}
JSON
# the default build: exit 2, the message names the limit and the way out
if "$HS" run --scenario-file "$T/k8.json" --out "$T/d" --quiet 2> "$T/err"; then
    echo "test_nbr: FAIL the default build ran a 7-neighbour team"; fail=1
elif ! grep -q "at most 6 (ADSE_MAX_NEIGHBORS" "$T/err" || ! grep -q "make NBR=7" "$T/err"; then
    echo "test_nbr: FAIL the refusal does not name the limit: $(cat "$T/err")"; fail=1
else
    echo "test_nbr: ok   default build refuses complete-8: $(cat "$T/err")"
fi
# the wide build: converges (the paper's |chi-tilde| < 0.01 and the shape within 1%)
if ! "$WIDE" run --scenario-file "$T/k8.json" --out "$T/w" --quiet > "$T/out" 2>&1; then
    echo "test_nbr: FAIL wide build: $(cat "$T/out")"; fail=1
else
    /usr/bin/python3 - "$T/w/summary.json" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
ok = s["t_conv_s"] is not None and s["scale_err_final"] <= 0.01 and s["e_L_final"] <= 1e-2
print("test_nbr: %s complete-8 in the 32-neighbour build: t_conv_s %s, scale_err_final %.4g, e_L_final %.3g"
      % ("ok  " if ok else "FAIL", s["t_conv_s"], s["scale_err_final"], s["e_L_final"]))
sys.exit(0 if ok else 1)
PY
fi
# a random team of 15: active (law (12)) and random motion, seed 1
for m in active random; do
    cat > "$T/g15$m.json" <<JSON
{"name": "random-15-$m", "description": "15 agents, random layout, 3-nearest graph", "motion": "$m",
 "duration_s": 20.0, "seed": 1, "generate": {"n_agents": 15, "layout": {"kind": "random", "box_m": [6, 6, 3],
 "min_sep_m": 1.2, "center_m": [0, 0, 2]}, "graph": {"kind": "knn", "k": 3}}}
JSON
    "$WIDE" run --scenario-file "$T/g15$m.json" --out "$T/g15$m" --quiet > "$T/out" 2>&1 ||
        { echo "test_nbr: FAIL random-15-$m: $(cat "$T/out")"; fail=1; }
done
[ -f "$T/g15active/summary.json" ] && [ -f "$T/g15random/summary.json" ] &&
/usr/bin/python3 - "$T/g15active/summary.json" "$T/g15random/summary.json" <<'PY' || fail=1
import json, sys
a, r = (json.load(open(p)) for p in sys.argv[1:3])
inf = float("inf")
ta, tr = a["t_conv_s"] or inf, r["t_conv_s"] or inf
ok = ta < inf and a["scale_err_final"] <= 0.01 and ta < tr
print("test_nbr: %s random team of 15: active t_conv_s %s, scale_err_final %.4g; random t_conv_s %s, %.4g"
      % ("ok  " if ok else "FAIL", a["t_conv_s"], a["scale_err_final"], r["t_conv_s"], r["scale_err_final"]))
sys.exit(0 if ok else 1)
PY
exit $fail
