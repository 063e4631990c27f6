#!/bin/sh
# Delay robustness (issue 12; adse/agent.h 'Latency', 'Stale neighbours'): paper-1 with 20 ms of
# latency (10 ticks), 10 ms with 30% loss, 50 ms at a 50 Hz broadcast, and a 50 Hz broadcast
# with 20 +- 5 ms and 30% loss (scale error <= 1%: 0.30% measured, 5.3% with the observer stopped
# while a neighbour's data were past max_msg_age_us), and paper-4 at 20 ms, each with
# link_latency_us stated to match, converge (t_conv_s within 1.25x of the one-tick run, final
# scale error and e_L <= 2%; paper-4's scale error <= 1%), and no
# agent's yaw estimate oscillates: the high-frequency part of its error (the error less its 50 ms
# moving average), RMS over each 2.5 s window from t = 5 s, stays <= 1e-3 rad; and the step warns
# (ADSE_W_STALE, summary.json stale_ticks) when the data are older than the consensus's bound.
# The three paper-1 delay cases run again over 64-byte frames (link.frame_mtu 64), same bounds.
# Why 1e-3: measured at its largest agent, 1.0e-4 rad for the healthy 30%-loss run (the jumps of
# lost messages; 8.6e-6 without loss) and 1.2e-2 / 4.4e-2 rad for the 20 ms / 50 ms runs that
# oscillated at the camera's 50 Hz before the fix (neighbour estimates extrapolated with their
# total rate), so the bound sits a factor 10 from both.
# Usage: test_latency.sh HOST_SIM PYTHON
set -u
HS=${1:?usage: test_latency.sh HOST_SIM PYTHON}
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
d = json.load(open("%s/paper-1.json" % t))
# consensus_k_i halved at the 50 Hz broadcast, as the held-state check asks (test_broadcast.sh)
V = {"base": ({}, {}),
     "lat20": ({"latency_ticks": 10}, {"link_latency_us": 20000}),
     "lat10loss30": ({"latency_ticks": 5, "loss": 0.3}, {"link_latency_us": 10000}),
     "lat50bc50": ({"latency_s": 0.05}, {"link_latency_us": 50000, "broadcast_period_us": 20000,
                                        "consensus_k_i": 5.0, "consensus_k_i_outer": 5.0}),
     "bc50loss30": ({"latency_s": 0.02, "jitter_s": 0.005, "loss": 0.3},
                    {"link_latency_us": 20000, "broadcast_period_us": 20000,
                     "consensus_k_i": 5.0, "consensus_k_i_outer": 5.0})}
V.update({"p4base": ({}, {}), "p4lat20": ({"latency_ticks": 10}, {"link_latency_us": 20000})})
# the same delays over 64-byte radio frames (link.frame_mtu, codec/frame/adse_frame.h): a frame
# per broadcast carries the pose and some of the items, the rest wait for the next ones
for n in ("lat10loss30", "lat50bc50", "bc50loss30"):
    V["f64" + n] = (dict(V[n][0], frame_mtu=64), V[n][1])
for n, (link, params) in V.items():
    v = json.loads(json.dumps(d if not n.startswith("p4") else json.load(open("%s/paper-4.json" % t))))
    v["name"], v["log_every"] = n, 1
    if "latency_s" in link: v["link"].pop("latency_ticks")
    v["link"].update(link)
    v["params"].update(params)
    json.dump(v, open("%s/%s.json" % (t, n), "w"))
PYEOF
for v in base lat20 lat10loss30 lat50bc50 bc50loss30 p4base p4lat20 f64lat10loss30 f64lat50bc50 f64bc50loss30; do
    "$HS" run --scenario-file "$T/$v.json" --out "$T/$v" --quiet > /dev/null || ko "run $v"
done

"$PY" - "$T" > "$T/verdicts" <<'PYEOF' || ko "the checks did not run to the end"
import csv, json, math, sys
t = sys.argv[1]
base = json.load(open("%s/base/summary.json" % t))
def yaw_hf(run):
    """Largest (over agents and 2.5 s windows from t = 5 s) RMS of the yaw error less its 50 ms average."""
    rows = list(csv.reader(open("%s/%s/trajectories.csv" % (t, run))))
    h, rows = rows[0], [[float(x) for x in r] for r in rows[1:]]
    ts = [r[0] for r in rows]
    worst = 0.0
    for a in range(6):
        ih, it = h.index("psih_%d" % a), h.index("psi_%d" % a)
        e, prev = [], None
        for r in rows:  # the error, unwrapped
            x = math.remainder(r[ih] - r[it], 2 * math.pi)
            if prev is not None: x = prev + math.remainder(x - prev, 2 * math.pi)
            e.append(x); prev = x
        half = 12  # 25 samples of 2 ms
        for w0 in (5.0, 7.5, 10.0, 12.5, 15.0, 17.5):
            idx = [k for k in range(half, len(e) - half) if w0 <= ts[k] < w0 + 2.5]
            if not idx: continue
            hp = [e[k] - sum(e[k - half:k + half + 1]) / (2 * half + 1) for k in idx]
            worst = max(worst, math.sqrt(sum(x * x for x in hp) / len(hp)))
    return worst
p4base = json.load(open("%s/p4base/summary.json" % t))
# paper-4 at 20 ms: the observer (8) with the neighbour's velocity of now ('Latency'); with it as
# sent the gate (16) closed at 1.5% and t_conv_s was never reached; measured 0.02%, 1.434 s
for v, what, b, scale_max in (("lat20", "paper-1, 20 ms latency", base, 0.02),
                              ("lat10loss30", "paper-1, 10 ms latency, 30% loss", base, 0.02),
                              ("lat50bc50", "paper-1, 50 ms latency, 50 Hz broadcast", base, 0.02),
                              ("bc50loss30", "paper-1, 50 Hz broadcast, 20 +- 5 ms, 30% loss", base, 0.01),
                              ("p4lat20", "paper-4, 20 ms latency", p4base, 0.01),
                              ("f64lat10loss30", "paper-1, 64 B frames, 10 ms latency, 30% loss", base, 0.02),
                              ("f64lat50bc50", "paper-1, 64 B frames at 50 Hz, 50 ms latency", base, 0.02),
                              ("f64bc50loss30", "paper-1, 64 B frames at 50 Hz, 20 +- 5 ms, 30% loss", base, 0.01)):
    s = json.load(open("%s/%s/summary.json" % (t, v)))
    hf = yaw_hf(v)
    line = ("%s: t_conv %s s (one tick %.3f), scale error %.4f, e_L %.2e, yaw HF rms %.1e rad"
            % (what, s["t_conv_s"], b["t_conv_s"], s["scale_err_final"], s["e_L_final"], hf))
    good = (s["t_conv_s"] is not None and s["t_conv_s"] <= 1.25 * b["t_conv_s"] and
            s["scale_err_final"] <= scale_max and s["e_L_final"] <= 0.02 and hf <= 1e-3)
    print(("ok   " if good else "FAIL ") + line)
# the lambda^p consensus under loss and at a 50 Hz broadcast (adse/consensus.h, 'Log channel'):
# the agents' lambda-bar within 5% of the network's at the end; measured 0.0009 / 0.0051 (on
# lambda^p itself 0.59 / 2.6: the start-up residue frozen in float)
for v in ("lat10loss30", "bc50loss30", "f64bc50loss30"):
    c = json.load(open("%s/%s/summary.json" % (t, v)))["consensus_err_final"]["lambda_bar"]
    print(("ok   " if c <= 0.05 else "FAIL ") + "%s: lambda-bar consensus error %.4f" % (v, c))
# the warning (ADSE_W_STALE): the default consensus gains are checked up to 4 ticks of age
# (adse_params_cons_hold_max), so every agent-tick at 20 ms uses data past the bound; none at one tick
lat = json.load(open("%s/lat20/summary.json" % t))
good = base["stale_ticks"] == 0 and lat["stale_ticks"] >= 0.99 * 6 * 10000
print(("ok   " if good else "FAIL ") + "ADSE_W_STALE: stale_ticks %d at one tick, %d of 60000 agent-ticks at 20 ms"
      % (base["stale_ticks"], lat["stale_ticks"]))
PYEOF
cat "$T/verdicts"
pass=$((pass + $(grep -c '^ok ' "$T/verdicts"))); fail=$((fail + $(grep -c '^FAIL ' "$T/verdicts")))
[ "$(grep -c '' "$T/verdicts")" -eq 12 ] || ko "expected 12 verdicts"
echo "test_latency: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
