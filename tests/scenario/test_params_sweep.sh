#!/bin/sh
# Ranges that are accepted actually run (issue 16): every parameter row (and host_sim's ranged keys)
# at its min and at its max, one at a time, either refused at load with the field named or run to
# the end with finite outputs (tools/param_sweep.py, at a reduced duration); and the defects the
# issue measured: k_L at its maximum converged to a scale error of 30 (now: the exchange bound of
# (6)), h >= 1200 exited 1 mid-run (now refused: h * tick_us < 2), link.latency_ticks 17..50
# overflowed the bus (now held), nine documented minimums were refused as outside their own range
# (float rounding), max_speed_mps / max_rate_rad_s below the commanded motion rejected every input.
# Usage: test_params_sweep.sh HOST_SIM PYTHON [DURATION_S]
set -u
HS=${1:?usage: test_params_sweep.sh HOST_SIM PYTHON [DURATION_S]}
PY=${2:-/usr/bin/python3}
D=${3:-0.2}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
here=$(dirname "$0")

"$PY" "$here/../../tools/param_sweep.py" "$HS" --duration "$D" --jobs 2 > "$T/sweep.txt"; rc=$?
cat "$T/sweep.txt"
line=$(tail -n 1 "$T/sweep.txt")
np=$(echo "$line" | sed -n 's/^param-sweep: \([0-9]*\) passed, \([0-9]*\) failed$/\1/p')
nf=$(echo "$line" | sed -n 's/^param-sweep: \([0-9]*\) passed, \([0-9]*\) failed$/\2/p')
if [ "$rc" -eq 0 ] && [ "${nf:-1}" -eq 0 ] && [ "${np:-0}" -ge 120 ]; then ok "sweep: $np row ends, none failed"
else ko "sweep: exit $rc, $line"; fi

# k_L at its maximum (1e4): converges, scale error below 1% after 4 s (before: 30 after 20 s)
"$HS" show paper-1 | "$PY" -c "
import json, sys; d = json.load(sys.stdin); d['params']['k_L'] = 1e4; json.dump(d, open('$T/kl.json', 'w'))"
"$HS" run --scenario-file "$T/kl.json" --duration 4 --quiet --out "$T/kl" > /dev/null 2> "$T/kl.err" || { ko "k_L = 1e4 run"; cat "$T/kl.err"; }
"$PY" - "$T/kl/summary.json" <<'PYEOF' && ok "k_L = 1e4: converges, scale error < 1% at 4 s" || ko "k_L = 1e4 scale error"
import json, sys
s = json.load(open(sys.argv[1]))
print("     k_L = 1e4: t_conv_s %s, scale_err_final %.3g, e_L_final %.3g" % (s["t_conv_s"], s["scale_err_final"], s["e_L_final"]))
sys.exit(0 if s["t_conv_s"] is not None and s["scale_err_final"] < 0.01 else 1)
PYEOF

# h just below the Euler limit at 2 ms runs; at it, the load names h and the relation
for h in 999 1000; do
    "$HS" show paper-1 | "$PY" -c "
import json, sys; d = json.load(sys.stdin); d['params']['h'] = $h; json.dump(d, open('$T/h$h.json', 'w'))"
done
"$HS" run --scenario-file "$T/h999.json" --duration 1 --quiet --out "$T/h999" > /dev/null 2> "$T/h.err" && ok "h = 999 (h dt = 1.998) runs" \
    || { ko "h = 999"; cat "$T/h.err"; }
"$HS" run --scenario-file "$T/h1000.json" --duration 1 --quiet --out "$T/h1000" > /dev/null 2> "$T/h.err"; rc=$?
[ "$rc" -eq 2 ] && grep -qF "field 'params.h': value 1000 is rejected: h * tick_us must stay below 2" "$T/h.err" \
    && ok "h = 1000: refused at load, field and relation named" || { ko "h = 1000: exit $rc"; cat "$T/h.err"; }

echo "params-sweep: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
