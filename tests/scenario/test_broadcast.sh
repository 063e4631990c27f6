#!/bin/sh
# The broadcast decoupled from the tick (issue 12; adse/agent.h 'Broadcast'): paper-1 and paper-4
# with broadcast_period_us = 20 ms (50 Hz, a tenth of the 500 Hz tick) converge within 1.25x of
# the every-tick run's t_conv_s, send a tenth of the messages, and keep the team's lambda-bar
# consensus right (the integral terms on the held broadcast state, adse/consensus.h); the default
# period is the every-tick run byte for byte; over LCM processes (a network namespace of its own:
# root, as CI runs) the 50 Hz run is byte-identical to in-process; gains the held-state check
# refuses at the period (the default integral gains at 50 Hz, 40 ms with k_p 2) exit 2 before a run.
# Usage: test_broadcast.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_broadcast.sh HOST_SIM PYTHON}
PY=${2:-/usr/bin/python3}
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
T=$(mktemp -d)
. "$(dirname "$0")/../support/netns.sh" # ns_up
NS=adse-bc-$$
cleanup() { ip netns del "$NS" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

for s in paper-1 paper-4; do
    "$HS" show $s > "$T/$s.json" || ko "show $s"
    "$PY" - "$T" "$s" <<'PYEOF' || ko "writing the $s variants"
import json, sys
t, s = sys.argv[1], sys.argv[2]
d = json.load(open("%s/%s.json" % (t, s)))
# bc50: the integral gains halved, as the held-state check asks at 10 ticks for degree <= 6
# (adse/consensus.h); bc50def: the default gains at 50 Hz; bc40kp2: 40 ms with k_p 2 (the case
# that made the energy consensus non-finite before the check)
for name, period, dur, ki, kp in (("every", d["tick_us"], d["duration_s"], None, None),
                                  ("bc50", 20000, d["duration_s"], 5.0, None), ("bc50s", 20000, 3.0, 5.0, None),
                                  ("bc50def", 20000, 1.0, None, None), ("bc40kp2", 40000, 1.0, 5.0, 2.0)):
    v = json.loads(json.dumps(d))
    v["name"], v["duration_s"] = "%s-%s" % (s, name), dur
    v["params"]["broadcast_period_us"] = period
    if ki is not None: v["params"]["consensus_k_i"] = v["params"]["consensus_k_i_outer"] = ki
    if kp is not None: v["params"]["consensus_k_p"] = v["params"]["consensus_k_p_outer"] = kp
    json.dump(v, open("%s/%s-%s.json" % (t, s, name), "w"))
PYEOF
    "$HS" run --scenario $s --out "$T/$s" --quiet > /dev/null || ko "$s"
    for v in every bc50; do "$HS" run --scenario-file "$T/$s-$v.json" --out "$T/$s-$v" --quiet > /dev/null || ko "$s $v"; done
    for v in bc50def bc40kp2; do
        "$HS" run --scenario-file "$T/$s-$v.json" --out "$T/$s-$v" --quiet > /dev/null 2> "$T/err"; rc=$?
        if [ $rc -eq 2 ] && grep -q "consensus_k_i.*held broadcast_period_us" "$T/err" && [ ! -e "$T/$s-$v" ]; then
            ok "$s $v: refused before the run (exit 2): $(head -c 90 "$T/err")..."
        else
            ko "$s $v: exit $rc, expected 2 naming the consensus gains and the broadcast period: $(cat "$T/err")"
        fi
    done
    cmp -s "$T/$s/timeseries.csv" "$T/$s-every/timeseries.csv" && ok "$s: broadcast_period_us = tick_us: byte-identical to the default" ||
        ko "$s: an every-tick broadcast period changed the run"
done

"$PY" - "$T" <<'PYEOF' && ok "50 Hz broadcast: converges within 1.25x of the 500 Hz t_conv_s, a tenth of the messages, consensus right" || ko "50 Hz broadcast"
import json, sys
t = sys.argv[1]
S = lambda n: json.load(open("%s/%s/summary.json" % (t, n)))
bad = []
for s in ("paper-1", "paper-4"):
    a, b = S(s), S(s + "-bc50")
    ratio = b["msgs_sent"] / a["msgs_sent"]
    # measured (seed 1, k_i = k_i_outer = 5): paper-1 t_conv 1.480 s (1.422 every tick), scale error
    # 0.24%, e_L 3.0e-3, consensus error of lambda-bar 0.0090 (0.886 before the held-state terms: the
    # agents disagreed 0.35 to 2.0); paper-4 1.388 s (1.428 every tick), scale error 0.75%
    line = ("%s: t_conv %.3f s (every tick %.3f), messages %.3f of them, scale error %.4f, e_L %.2e, consensus %.4f"
            % (s, b["t_conv_s"] or -1, a["t_conv_s"], ratio, b["scale_err_final"], b["e_L_final"],
               b["consensus_err_final"]["lambda_bar"]))
    print("     " + line)
    if not (b["t_conv_s"] is not None and b["t_conv_s"] <= 1.25 * a["t_conv_s"]): bad.append(line)
    if not (abs(ratio - 0.1) < 0.002): bad.append(line + ": not a tenth of the messages")
    if not (b["scale_err_final"] <= 0.02): bad.append(line + ": scale error")
    if s == "paper-1" and not (b["consensus_err_final"]["lambda_bar"] <= 0.05): bad.append(line + ": consensus")
if bad: print("     NOT:", bad)
sys.exit(1 if bad else 0)
PYEOF

# the held-state check is safe on graphs that are not regular: against the full map of random graphs
"$PY" tools/consensus_hold.py validate --trials 150 > "$T/hold.txt" 2>&1 &&
    ok "held-state check against the full graph map: $(cat "$T/hold.txt")" ||
    ko "held-state check accepted an unstable case: $(cat "$T/hold.txt")"
# ADSE_W_STALE's bound (adse_params_cons_hold_max) takes hold + latency as one hold: against the
# full delayed map (300 cases in the closing note: 0 accepted and unstable)
"$PY" tools/consensus_hold.py validate-delay --trials 60 > "$T/hold_d.txt" 2>&1 &&
    ok "hold + latency as one hold, against the full delayed map: $(cat "$T/hold_d.txt")" ||
    ko "the age bound accepted an unstable delayed case: $(cat "$T/hold_d.txt")"

if [ "$(id -u)" -ne 0 ]; then
    ko "the LCM check needs a network namespace, so root (run make test as root, as CI does)"
else
    if ns_up; then
        "$HS" run --scenario-file "$T/paper-1-bc50s.json" --out "$T/in3" --quiet > /dev/null || ko "in-process 3 s"
        if ip netns exec "$NS" "$HS" run --scenario-file "$T/paper-1-bc50s.json" --transport lcm --out "$T/lcm3" --quiet > /dev/null 2> "$T/lcm.err"; then
            cmp -s "$T/in3/timeseries.csv" "$T/lcm3/timeseries.csv" && ok "50 Hz broadcast over LCM processes: byte-identical to in-process" ||
                ko "50 Hz broadcast over LCM processes: timeseries.csv differs from in-process"
        else
            ko "the LCM run failed: $(tail -n 3 "$T/lcm.err")"
        fi
    else
        ko "setting up the network namespace $NS"
    fi
fi
echo "broadcast: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
