#!/bin/sh
# Per-agent clocks (issue 12; adse/agent.h 'Clocks', host_sim/world/clock.h): paper-1 with every
# agent's clock offset (up to +-1 s) and drifting (up to +-200 ppm), against the shared clock, per
# seed; deterministic; and over LCM processes (in a network namespace of its own: needs root, as
# CI runs) byte-identical to in-process.
# Usage: test_clocks.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_clocks.sh HOST_SIM PYTHON}
PY=${2:-/usr/bin/python3}
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
T=$(mktemp -d)
. "$(dirname "$0")/../support/netns.sh" # ns_up
NS=adse-clk-$$
cleanup() { ip netns del "$NS" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

"$HS" show paper-1 > "$T/p1.json" || ko "show paper-1"
"$PY" - "$T" <<'PYEOF' || ko "writing the scenarios"
import json, sys
t = sys.argv[1]
d = json.load(open(t + "/p1.json"))
d["name"] = "clocks"
d["clocks"] = {"offset_s": 1.0, "drift_ppm": 200.0}
json.dump(d, open(t + "/clk.json", "w"))
r = json.loads(json.dumps(d))
r["name"] = "clocks-reboot"
r.setdefault("link", {})["reboots"] = [{"agent": 2, "at_s": 4.0, "down_s": 0.5}]
r["duration_s"] = 12.0
json.dump(r, open(t + "/reboot.json", "w"))
d["duration_s"] = 3.0
json.dump(d, open(t + "/clk3.json", "w"))
PYEOF
for s in 1 2 3; do
    "$HS" run --scenario paper-1 --seed $s --out "$T/shared$s" > /dev/null || ko "paper-1 seed $s"
    "$HS" run --scenario-file "$T/clk.json" --seed $s --out "$T/clk$s" > /dev/null || ko "clocks seed $s"
done
"$HS" run --scenario-file "$T/clk.json" --seed 1 --out "$T/clk1b" > /dev/null || ko "clocks seed 1 again"
"$HS" run --scenario-file "$T/reboot.json" --out "$T/reboot" > /dev/null || ko "clocks with a reboot"
"$PY" - "$T" <<'PYEOF' && ok "a rebooted agent's clock restarts; its messages are taken again, the team re-converges" || ko "reboot with per-agent clocks"
import csv, json, sys
t = sys.argv[1]
s = json.load(open(t + "/reboot/summary.json"))
rows = list(csv.DictReader(open(t + "/reboot/timeseries.csv")))
# the restarted sender's first message is older by its clock than the held one: accepted because
# the held one is older than max_msg_age_us by the receiver's clock (adse/agent.h, 'Clocks')
assert s["link"]["reboots"] == 1 and s["msgs_rejected"] == 0, (s["link"], s["msgs_rejected"])
peak = max(float(r["scale_err"]) for r in rows if float(r["t_s"]) > 4.0)
last_bad = max(float(r["t_s"]) for r in rows if float(r["scale_err"]) > 0.01)
# measured: peak 2.07 (agent 2 restarts from its p_hat0), back under 1% for good 1.85 s after it
# rejoins at 4.5 s (1.90 s on one shared clock), 0.08% at 12 s
assert peak > 0.5, peak
assert last_bad - 4.5 < 5.0 and s["scale_err_final"] <= 0.01, (last_bad, s["scale_err_final"])
print("recovery %.2f s after the rejoin, final scale error %.4f" % (last_bad - 4.5, s["scale_err_final"]))
PYEOF
"$PY" - "$T" <<'PYEOF' && ok "per-agent clocks: t_conv_s within 5% of the shared clock, ages one tick" || ko "per-agent clocks"
import json, sys
t = sys.argv[1]
for s in (1, 2, 3):
    a = json.load(open("%s/shared%d/summary.json" % (t, s)))
    b = json.load(open("%s/clk%d/summary.json" % (t, s)))
    # measured: 1.422 / 1.424, 1.68 / 1.68, 1.546 / 1.544 s (the drift moves each agent's ticks
    # by up to 0.4 us per 2 ms tick against the others: the age estimate rounds to 1 us)
    assert b["t_conv_s"] is not None and abs(b["t_conv_s"] - a["t_conv_s"]) <= 0.05 * a["t_conv_s"], (s, a["t_conv_s"], b["t_conv_s"])
    assert b["scale_err_final"] <= 0.01, (s, b["scale_err_final"])
    # message ages in world time: the one-tick link, to the rounding of the clock mapping
    assert 1999 <= b["msg_age_min_us"] <= b["msg_age_max_us"] <= 2001, (b["msg_age_min_us"], b["msg_age_max_us"])
    assert b["msgs_rejected"] == 0, b["msgs_rejected"]
assert open(t + "/clk1/timeseries.csv").read() == open(t + "/clk1b/timeseries.csv").read(), "same seed, different bytes"
assert open(t + "/clk1/timeseries.csv").read() != open(t + "/shared1/timeseries.csv").read(), "the clocks changed nothing"
PYEOF

if [ "$(id -u)" -ne 0 ]; then
    ko "the LCM check needs a network namespace, so root (run make test as root, as CI does)"
else
    if ns_up; then
        "$HS" run --scenario-file "$T/clk3.json" --out "$T/in3" > /dev/null || ko "in-process 3 s"
        if ip netns exec "$NS" "$HS" run --scenario-file "$T/clk3.json" --transport lcm --out "$T/lcm3" --quiet > /dev/null 2> "$T/lcm.err"; then
            cmp -s "$T/in3/timeseries.csv" "$T/lcm3/timeseries.csv" && ok "over LCM processes, per-agent clocks: byte-identical to in-process" ||
                ko "over LCM processes: timeseries.csv differs from in-process"
        else
            ko "the LCM run failed: $(tail -n 3 "$T/lcm.err")"
        fi
    else
        ko "setting up the network namespace $NS"
    fi
fi
echo "clocks: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
