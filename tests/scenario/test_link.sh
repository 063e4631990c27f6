#!/bin/sh
# The link model (issue 12; host_sim/README.md "Link model"): latency in time, jitter, bursts,
# the per-agent bandwidth budget, an outage and a reboot, all seeded; the defaults change nothing;
# the LCM transport carries the same model, reboots included (agent processes in a network
# namespace of the test's own: root, as CI runs), and adse_replay replays its log.
# Usage: test_link.sh HOST_SIM PYTHON [ADSE_AGENT]
set -u
HS=${1:?usage: test_link.sh HOST_SIM PYTHON [ADSE_AGENT]}
PY=${2:-/usr/bin/python3}
AGENT=${3:-$(dirname "$HS")/adse_agent}
RP=$(dirname "$AGENT")/adse_replay
T=$(mktemp -d)
NS=adse-link-$$
. "$(dirname "$0")/../support/bg_cleanup.sh" # cleanup on exit: the namespace and T
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
run() { # NAME [OPTIONS...]: run T/NAME.json into T/NAME
    n=$1; shift
    "$HS" run --scenario-file "$T/$n.json" --out "$T/$n" --quiet "$@" > /dev/null 2> "$T/$n.err" || { ko "$n: the run failed"; cat "$T/$n.err"; }
}
same() { cmp -s "$1" "$2" && ok "$3" || ko "$3"; }
nowall() { grep -vE '"(wall_s|rtf)"' "$1"; }

"$HS" show paper-1 > "$T/p1.json" || ko "show paper-1"
"$PY" - "$T" <<'PYEOF' || ko "writing the scenarios"
import json, sys
t = sys.argv[1]
base = json.load(open(t + "/p1.json"))
def variant(name, link, duration, params=None):
    d = json.loads(json.dumps(base))
    d["name"], d["link"], d["duration_s"] = name, link, duration
    d["params"].update(params or {})
    json.dump(d, open("%s/%s.json" % (t, name), "w"))
# every new key at its default: must be the first link model, byte for byte
variant("defaults", {"latency_ticks": 1, "loss": 0.0, "duplicate": 0.0, "jitter_s": 0, "burst_loss": 0,
                     "bandwidth_Bps": 0, "bandwidth_burst_B": 0, "outages": [], "reboots": []}, 20.0)
variant("mix", {"latency_s": 0.02, "jitter_s": 0.01, "loss": 0.2, "burst_loss": 3, "duplicate": 0.05,
                "bandwidth_Bps": 100000, "outages": [{"agent": 4, "from_s": 1.0, "duration_s": 0.5}]}, 3.0)
variant("bw4", {"bandwidth_Bps": 8000}, 4.0)
variant("bw2", {"bandwidth_Bps": 16000}, 4.0)
variant("lat10", {"latency_s": 0.0101}, 3.0)
# 50 ms stated to the agents (link_latency_us), as adse/agent.h 'Clocks' asks: unstated, the
# receivers take 50 ms old data for 2 ms old and paper-1 ends 3.5% off in scale (10.7% before the
# lambda^p consensus ran in ln; its t_conv_s of 1.45 s then was a brief dip of chi-tilde)
variant("lat50", {"latency_s": 0.05}, 3.0, {"link_latency_us": 50000})
variant("jit", {"latency_s": 0.02, "jitter_s": 0.01}, 3.0)
variant("burst", {"loss": 0.3, "burst_loss": 5}, 4.0)
outage = {"outages": [{"agent": 2, "from_s": 4.0, "duration_s": 2.0}]}
variant("outage", outage, 12.0)
variant("outage5", outage, 5.0)
variant("reboot", {"reboots": [{"agent": 2, "at_s": 4.0, "down_s": 0.5}]}, 12.0)
bad = {"both": {"latency_ticks": 2, "latency_s": 0.01}, "jitter": {"latency_s": 0.01, "jitter_s": 0.02},
       "burst": {"loss": 0.1, "burst_loss": 0.5}, "agent": {"outages": [{"agent": 9, "from_s": 1, "duration_s": 1}]},
       "rebootkey": {"reboots": [{"agent": 1, "at_s": 1, "down": 1}]}}
for k, v in bad.items(): variant("bad_" + k, v, 1.0)
PYEOF

# -- the defaults: the first link model's bytes
"$HS" run --scenario paper-1 --out "$T/ref" --quiet > /dev/null || ko "paper-1"
run defaults
same "$T/ref/timeseries.csv" "$T/defaults/timeseries.csv" "every new link key at its default: paper-1's timeseries.csv unchanged"
same "$T/ref/trajectories.csv" "$T/defaults/trajectories.csv" "every new link key at its default: paper-1's trajectories.csv unchanged"

# -- determinism: same seed same bytes, another seed other draws
run mix --seed 1; mv "$T/mix" "$T/mix1a"
run mix --seed 1; mv "$T/mix" "$T/mix1b"
run mix --seed 2; mv "$T/mix" "$T/mix2"
for f in timeseries.csv trajectories.csv; do same "$T/mix1a/$f" "$T/mix1b/$f" "every link effect at once, seed 1 twice: $f identical"; done
nowall "$T/mix1a/summary.json" > "$T/sa"; nowall "$T/mix1b/summary.json" > "$T/sb"
same "$T/sa" "$T/sb" "seed 1 twice: summary.json identical but for wall_s/rtf"
cmp -s "$T/mix1a/timeseries.csv" "$T/mix2/timeseries.csv" && ko "seed 2: the same timeseries as seed 1" || ok "seed 2: other link draws, another timeseries"

run bw4; run bw2; run lat10; run lat50; run jit; run burst; run outage; run outage5; run reboot
"$PY" - "$T" <<'PYEOF' && ok "link model claims" || ko "link model claims"
import csv, json, sys
t = sys.argv[1]
S = lambda n: json.load(open("%s/%s/summary.json" % (t, n)))
doc = lambda n: json.load(open("%s/%s.json" % (t, n)))
tick = doc("bw4")["tick_us"] * 1e-6
n_agents = len(doc("bw4")["agents"])
bad = []
def check(cond, what):
    print(("     " if cond else "     NOT: ") + what)
    if not cond: bad.append(what)

# bandwidth: a frame every tick of N bytes (N = bytes on the air / frames on the air), a budget of
# R bytes/s: the bucket passes R / (N f) of them, the rest are dropped (not queued)
for n in ("bw4", "bw2"):
    L, R = S(n)["link"], doc(n)["link"]["bandwidth_Bps"]
    on_air = L["frames_offered"] - L["frames_dropped_bandwidth"]
    N = L["bytes_sent"] / on_air
    want = 1.0 - R / (N / tick)
    got = L["frames_dropped_bandwidth"] / L["frames_offered"]
    check(abs(got - want) <= 0.002 and N == int(N),
          "%s: %d B/s, %d-byte frames at %.0f Hz: dropped %.4f of the frames (expected 1 - R/(N f) = %.4f)"
          % (n, R, N, 1 / tick, got, want))
    check(max(L["held_age_max_s"]) <= (N / R) + 2 * tick, "%s: neighbour data at most %.3f s old (a frame every N/R = %.3f s)"
          % (n, max(L["held_age_max_s"]), N / R))

# latency in time: delivered at the first tick at or after t + latency_s
for n in ("lat10", "lat50"):
    s, lat = S(n), doc(n)["link"]["latency_s"]
    a0, a1 = s["msg_age_min_us"] * 1e-6, s["msg_age_max_us"] * 1e-6
    lat_us, tick_us = round(lat * 1e6), doc(n)["tick_us"]
    check(lat_us <= s["msg_age_min_us"] <= s["msg_age_max_us"] < lat_us + tick_us and s["t_conv_s"] is not None,
          "%s: latency_s %.4f: message ages %.3f..%.3f s (within one tick), t_conv_s %s" % (n, lat, a0, a1, s["t_conv_s"]))
# jitter: uniform in [latency - jitter, latency + jitter]; reordered deliveries, the library keeps the newest
s = S("jit"); L = s["link"]
check(0.010 <= s["msg_age_min_us"] * 1e-6 and L["max_delivered_age_s"] < 0.030 + tick and L["reordered"] > 0
      and s["msgs_rejected"] >= L["reordered"] and s["t_conv_s"] is not None,
      "jit: 20 +- 10 ms: ages %.3f..%.3f s, %d of %d deliveries reordered (%d rejected as older), t_conv_s %s"
      % (s["msg_age_min_us"] * 1e-6, L["max_delivered_age_s"], L["reordered"], L["delivered"], s["msgs_rejected"],
         s["t_conv_s"]))
# bursts: long-run loss 0.3 with a mean burst of 5 frames: neighbours' data up to several bursts old
L = S("burst")["link"]
check(abs(L["lost"] / L["sent"] - 0.3) < 0.03 and max(L["held_age_max_s"]) > 10 * tick,
      "burst: loss 0.3, mean burst 5: lost %.3f of the link frames, oldest neighbour data %.3f s"
      % (L["lost"] / L["sent"], max(L["held_age_max_s"])))

def recovery(n, t_end):
    """Scale error at the end, its peak after t_end - 2 s, and the time from t_end until it stays below 1%."""
    s = S(n)
    rows = list(csv.DictReader(open("%s/%s/timeseries.csv" % (t, n))))
    peak = max(float(r["scale_err"]) for r in rows if float(r["t_s"]) >= t_end - 2.0)
    t1 = s["t_scale_1pct_s"]
    return s, peak, (None if t1 is None else max(0.0, t1 - t_end))

# outage: agent 2 silent for 2 s from 4 s: its neighbours' data of it ages 1 s by t = 5 s, 2 s by the
# end of the outage, the others' data stay fresh; then the team re-converges
s, peak, rec = recovery("outage", 6.0)
L, L5 = s["link"], S("outage5")["link"]
others = max(a for i, a in enumerate(L["held_age_max_s"]) if i != 2)
check(abs(L5["held_age_max_s"][2] - 1.0) <= 2 * tick and abs(L["held_age_max_s"][2] - 2.0) <= 2 * tick
      and others <= 2 * tick and L["outages"] == 1 and L["frames_silenced"] == round(2.0 / tick) and L["lost_outage"] > 0,
      "outage: agent 2's data at its neighbours %.3f s old at t = 5 s, %.3f s at the end (others <= %.3f s); "
      "%d frames silenced, %d link frames to it lost" % (L5["held_age_max_s"][2], L["held_age_max_s"][2], others,
                                                        L["frames_silenced"], L["lost_outage"]))
check(s["scale_err_final"] <= 0.01 and rec is not None,
      "outage: scale error peak %.4f, final %.4f; recovery (end of outage -> scale error stays < 1%%) %s s"
      % (peak, s["scale_err_final"], "never" if rec is None else "%.3f" % rec))

# reboot: agent 2 down at 4 s for 0.5 s, then started again from its configuration's estimate
s, peak, rec = recovery("reboot", 4.5)
rows = list(csv.DictReader(open("%s/reboot/trajectories.csv" % t)))
p0 = doc("reboot")["agents"][2]["p_hat0"]
at = [r for r in rows if float(r["t_s"]) >= 4.5 - 1e-9][0]
before = [r for r in rows if float(r["t_s"]) < 4.5 - 1e-9][-1]
reset = all(abs(float(at[k]) - p0[c]) < 1e-5 for c, k in enumerate(("xh_2", "yh_2", "zh_2")))
moved = any(abs(float(before[k]) - p0[c]) > 0.1 for c, k in enumerate(("xh_2", "yh_2", "zh_2")))
check(reset and moved and s["link"]["reboots"] == 1 and peak > 0.01,
      "reboot: agent 2's estimate at t = %s s is its p_hat0 %s again (at %s s: %s, %s, %s); scale error peak %.3f"
      % (at["t_s"], p0, before["t_s"], before["xh_2"], before["yh_2"], before["zh_2"], peak))
check(s["scale_err_final"] <= 0.01 and rec is not None,
      "reboot: final scale error %.4f; recovery (rejoin -> scale error stays < 1%%) %s s"
      % (s["scale_err_final"], "never" if rec is None else "%.3f" % rec))
sys.exit(1 if bad else 0)
PYEOF

# -- bad input: exit 2, the field named
for k in both:latency_s jitter:jitter_s burst:burst_loss agent:outages rebootkey:reboots; do
    n=${k%%:*}; f=${k#*:}
    "$HS" run --scenario-file "$T/bad_$n.json" --out "$T/bad_$n" > /dev/null 2> "$T/bad.err"; rc=$?
    [ $rc -eq 2 ] && grep -q "link.*$f" "$T/bad.err" && ok "bad link ($n): exit 2, $(head -c 150 "$T/bad.err")" || ko "bad link ($n): rc $rc: $(cat "$T/bad.err")"
done

# -- over LCM: the same link model in the world, the same bytes. A reboot: the world sends the
# agent no input while it is down, its process re-initialises it at the first tick after
# (host_sim/lcm/node.h), as the in-process runner does; adse_replay replays the run's log.
if [ ! -x "$AGENT" ] || [ ! -x "$RP" ]; then
    ko "no $AGENT or $RP: the LCM cases did not run"
elif ! ns_up; then
    ko "setting up the network namespace $NS (root?): the LCM cases did not run"
else
    run_ns() { n=$1; shift; ip netns exec "$NS" "$HS" run --scenario-file "$T/$n.json" --quiet --transport lcm --agent-bin "$AGENT" "$@" > /dev/null 2> "$T/$n-lcm.err" || { ko "$n over LCM: the run failed"; cat "$T/$n-lcm.err"; }; }
    run_ns mix --seed 1 --out "$T/mixl"
    for f in timeseries.csv trajectories.csv; do same "$T/mix1a/$f" "$T/mixl/$f" "every link effect at once over LCM: $f as in-process"; done
    nowall "$T/mixl/summary.json" > "$T/sl"
    same "$T/sa" "$T/sl" "over LCM: summary.json (link counters included) as in-process"
    run_ns reboot --out "$T/rl" --lcm-log "$T/rl.lcmlog"
    for f in timeseries.csv trajectories.csv; do same "$T/reboot/$f" "$T/rl/$f" "a reboot over LCM: $f as in-process"; done
    nowall "$T/reboot/summary.json" > "$T/sri"; nowall "$T/rl/summary.json" > "$T/srl"
    same "$T/sri" "$T/srl" "a reboot over LCM: summary.json (\"reboots\": 1) as in-process"
    "$RP" --log "$T/rl.lcmlog" --scenario-file "$T/reboot.json" --out "$T/rr" > /dev/null 2> "$T/rr.err" || { ko "adse_replay of the reboot's log"; cat "$T/rr.err"; }
    same "$T/reboot/timeseries.csv" "$T/rr/timeseries.csv" "adse_replay of the reboot run's LCM log: timeseries.csv as in-process"
    # field-1 (camera and radio at once: noise, outliers, field of view, 50 Hz, loss, own clocks),
    # 4 s: in-process, over LCM and replayed from the LCM log, the same bytes
    "$HS" show field-1 | "$PY" -c 'import json, sys; d = json.load(sys.stdin); d["duration_s"] = 4.0; json.dump(d, sys.stdout)' > "$T/field.json" || ko "show field-1"
    "$HS" run --scenario-file "$T/field.json" --out "$T/field" --quiet > /dev/null 2> "$T/field.err" || { ko "field-1 in-process"; cat "$T/field.err"; }
    run_ns field --out "$T/fieldl" --lcm-log "$T/field.lcmlog"
    for f in timeseries.csv trajectories.csv; do same "$T/field/$f" "$T/fieldl/$f" "field-1 over LCM: $f as in-process"; done
    "$RP" --log "$T/field.lcmlog" --scenario-file "$T/field.json" --out "$T/fieldr" > /dev/null 2> "$T/fr.err" || { ko "adse_replay of field-1's log"; cat "$T/fr.err"; }
    same "$T/field/timeseries.csv" "$T/fieldr/timeseries.csv" "adse_replay of field-1's LCM log: timeseries.csv as in-process"
fi

echo "link: $pass passed, $fail failed"
[ $fail -eq 0 ]
