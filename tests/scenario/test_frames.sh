#!/bin/sh
# Radio frames (issue 12; link.frame_mtu, codec/frame/adse_frame.h, adse/agent.h 'Frames'):
#  - paper-1 and paper-4 at a 50 Hz broadcast of 64-byte frames converge, t_conv_s within 1.25x
#    of the issue's 500 Hz figures (1.422 s, 1.566 s), final scale error <= 1%;
#  - no frame on the air is longer than the MTU, and the radio carries <= 32 kbit/s per agent;
#  - a bandwidth budget under the frames' rate drops frames as the token bucket says;
#  - one agent silent for 2 s, and one rebooted: the team is back under 1% scale error;
#  - frame_mtu out of range (below 44 B, the header and one bearing, or over 65535): exit 2, the
#    field named; 44 runs.
# (The delay cases over frames: test_latency.sh; field-1, which flies 64-byte frames, in-process
# = LCM = adse_replay: test_link.sh; its firmware replay: make test-target.)
# Usage: test_frames.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_frames.sh HOST_SIM PYTHON}
PY=${2:-/usr/bin/python3}
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
trap 'exit 1' INT TERM HUP

"$HS" show paper-1 > "$T/paper-1.json" || ko "show paper-1"
"$HS" show paper-4 > "$T/paper-4.json" || ko "show paper-4"
"$PY" - "$T" <<'PYEOF' || ko "writing the variants"
import json, sys
t = sys.argv[1]
# consensus_k_i halved at the 50 Hz broadcast, as the held-state check asks (test_broadcast.sh)
bc50 = {"broadcast_period_us": 20000, "consensus_k_i": 5.0, "consensus_k_i_outer": 5.0}
def variant(name, base, link, params=None, duration=None):
    d = json.load(open("%s/%s.json" % (t, base)))
    d["name"] = name
    d["link"].update(link)
    d["params"].update(params or {})
    if duration: d["duration_s"] = duration
    json.dump(d, open("%s/%s.json" % (t, name), "w"))
variant("p1", "paper-1", {"frame_mtu": 64}, bc50)
variant("p4", "paper-4", {"frame_mtu": 64}, bc50)
variant("bw", "paper-1", {"frame_mtu": 64, "bandwidth_Bps": 2000}, bc50, 6.0)
variant("outage", "paper-1", {"frame_mtu": 64, "outages": [{"agent": 2, "from_s": 4.0, "duration_s": 2.0}]}, bc50, 12.0)
variant("reboot", "paper-1", {"frame_mtu": 64, "reboots": [{"agent": 2, "at_s": 4.0, "down_s": 0.5}]}, bc50, 12.0)
for n, m in (("small", 43), ("huge", 70000)): variant("bad_" + n, "paper-1", {"frame_mtu": m}, None, 1.0)
variant("least", "paper-1", {"frame_mtu": 44}, None, 1.0)
# 50 ms of latency at 50 Hz: paper-4's 3 frames per message make items 50 + 3 x 20 = 110 ms old
variant("stale", "paper-4", {"frame_mtu": 64, "latency_s": 0.05}, dict(bc50, link_latency_us=50000), 0.5)
d = json.load(open("%s/stale.json" % t)); d["link"].pop("latency_ticks", None); json.dump(d, open("%s/stale.json" % t, "w"))
PYEOF
for v in p1 p4 bw outage reboot; do
    "$HS" run --scenario-file "$T/$v.json" --out "$T/$v" --quiet > /dev/null 2> "$T/$v.err" || { ko "run $v"; cat "$T/$v.err"; }
done

"$PY" - "$T" > "$T/verdicts" <<'PYEOF' || ko "the checks did not run to the end"
import csv, json, sys
t = sys.argv[1]
S = lambda n: json.load(open("%s/%s/summary.json" % (t, n)))
doc = lambda n: json.load(open("%s/%s.json" % (t, n)))
def verdict(good, line): print(("ok   " if good else "FAIL ") + line)
for n, what, ref in (("p1", "paper-1", 1.422), ("p4", "paper-4", 1.566)):
    s, d = S(n), doc(n)
    L = s["link"]
    on_air = L["frames_offered"] - L["frames_dropped_bandwidth"] - L["frames_silenced"]
    per_agent_Bps = L["bytes_sent"] / len(d["agents"]) / d["duration_s"]
    verdict(s["t_conv_s"] is not None and s["t_conv_s"] <= 1.25 * ref and s["scale_err_final"] <= 0.01,
            "%s, 64 B frames at 50 Hz: t_conv %s s (<= 1.25 x %.3f), final scale error %.4f"
            % (what, s["t_conv_s"], ref, s["scale_err_final"]))
    verdict(on_air > 0 and L["bytes_sent"] <= 64 * on_air and per_agent_Bps * 8 <= 32000,
            "%s: %d frames, %.1f B each on average (<= 64), %.1f kbit/s per agent (<= 32)"
            % (what, on_air, L["bytes_sent"] / max(on_air, 1), per_agent_Bps * 8e-3))
# a budget of 2000 B/s against 64 B frames at 50 Hz (3200 B/s): the bucket passes 2000 / 3200
L = S("bw")["link"]
got = L["frames_dropped_bandwidth"] / L["frames_offered"]
verdict(abs(got - (1 - 2000 / 3200)) <= 0.01,
        "bandwidth 2000 B/s, 64 B frames at 50 Hz: dropped %.4f of the frames (expected 1 - 2000/3200 = 0.375)" % got)
def recovery(n, t_end):
    s = S(n)
    rows = list(csv.DictReader(open("%s/%s/timeseries.csv" % (t, n))))
    peak = max(float(r["scale_err"]) for r in rows if float(r["t_s"]) >= t_end - 2.0)
    t1 = s["t_scale_1pct_s"]
    return s, peak, (None if t1 is None else max(0.0, t1 - t_end))
for n, t_end, what in (("outage", 6.0, "agent 2 silent 2 s from 4 s"), ("reboot", 4.5, "agent 2 rebooted at 4 s, 0.5 s down")):
    s, peak, rec = recovery(n, t_end)
    verdict(s["scale_err_final"] <= 0.01 and rec is not None,
            "64 B frames, %s: scale error peak %.4f, final %.4f, back under 1%% %s s after" %
            (what, peak, s["scale_err_final"], "never" if rec is None else "%.3f" % rec))
PYEOF
cat "$T/verdicts"
pass=$((pass + $(grep -c '^ok ' "$T/verdicts"))); fail=$((fail + $(grep -c '^FAIL ' "$T/verdicts")))
[ "$(grep -c '' "$T/verdicts")" -eq 7 ] || ko "expected 7 verdicts"

"$HS" run --scenario-file "$T/least.json" --out "$T/least" --quiet > /dev/null 2> "$T/least.err" && ok "frame_mtu 44 (header, state and one bearing): runs" || ko "frame_mtu 44: $(cat "$T/least.err")"
for n in small huge; do
    "$HS" run --scenario-file "$T/bad_$n.json" --out "$T/bad_$n" > /dev/null 2> "$T/bad.err"; rc=$?
    [ $rc -eq 2 ] && grep -q "link.frame_mtu" "$T/bad.err" && ok "frame_mtu ($n): exit 2, $(head -c 160 "$T/bad.err")" || ko "frame_mtu ($n): rc $rc: $(cat "$T/bad.err")"
done
# the load-time warning: items older than max_msg_age_us by construction (scenario_link.c)
"$HS" run --scenario-file "$T/stale.json" --out "$T/stale" --quiet > /dev/null 2> "$T/stale.err" || ko "run stale: $(cat "$T/stale.err")"
grep -q "warning: .*3 frames of 64 B.*up to 110 ms old, over max_msg_age_us 100 ms" "$T/stale.err" &&
    ok "items older than max_msg_age_us warned at load: $(head -c 200 "$T/stale.err")" || ko "no age warning: $(cat "$T/stale.err")"
for v in p1 p4; do
    grep -q "max_msg_age_us" "$T/$v.err" && ko "$v warned: $(cat "$T/$v.err")" || ok "$v (no latency): no age warning"
done
echo "test_frames: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
