#!/bin/sh
# The fault table (issue 16): each fault injected, its expected and observed outcome, printed as
# one table. Small targeted cases; the long runs of the same faults are in test_lcm.sh (agents
# killed, hung, hostile traffic), test_lcm_auth.sh (signed runs under forgeries), test_outputs.sh
# (signals, planted links), test_camera.sh (occlusion, dropout) and tests/target (the loop's drop
# paths). Stream faults go through the firmware loop on the host (replay_host) over a recorded
# paper-1 stream of agent 0, changed by tests/target/fault_stream.c.
# No guessed times: a process is signalled once it is seen running (its progress line), every
# wait polls a condition. Needs root (network namespace, private mount namespace): CI runs as root.
# A fault the project cannot inject yet is listed as such and never counted as passed; an "open"
# row is a measured outcome that falls short of what it should be (not counted either way: said
# in the row, reported in the issue).
# Usage: test_faults.sh BIN_DIR SAN_BIN_DIR FW_DIR
#   BIN_DIR: host_sim, adse_agent; SAN_BIN_DIR: lcm_hostile; FW_DIR: host/replay_host, test/fault_stream
set -u
B=$(cd "${1:?usage: test_faults.sh BIN_DIR SAN_BIN_DIR FW_DIR}" && pwd)
S=$(cd "${2:?usage: test_faults.sh BIN_DIR SAN_BIN_DIR FW_DIR}" && pwd)
F=$(cd "${3:?usage: test_faults.sh BIN_DIR SAN_BIN_DIR FW_DIR}" && pwd)
HS=$B/host_sim; RH=$F/host/replay_host; FS=$F/test/fault_stream
T=$(mktemp -d)
NS=adse-faults-$$
. "$(dirname "$0")/../support/bg_cleanup.sh" # BG, cleanup and the traps
pass=0; fail=0; other=0
TAB=$T/table
# row FAULT HOW EXPECTED OBSERVED VERDICT (pass | FAIL | open | not injectable yet)
row() {
    case $5 in pass) pass=$((pass + 1)) ;; FAIL) fail=$((fail + 1)) ;; *) other=$((other + 1)) ;; esac
    printf '| %s | %s | %s | %s | %s |\n' "$1" "$2" "$3" "$4" "$5" >> "$TAB"
}
verdict() { if "$@"; then echo pass; else echo FAIL; fi; }
# (a verdict of several conditions is written out: "$(if A && B; then echo pass; else echo FAIL; fi)";
# "$(verdict A && B)" would judge A alone)
. "$(dirname "$0")/../support/wait.sh" # wait_for, has_line
# the pid of the process whose command line holds URL and "--id I" (children of a run we started)
agent_pid() {
    for c in /proc/[0-9]*/cmdline; do
        l=$( { tr '\0' ' ' < "$c"; } 2>/dev/null)
        if echo "$l" | grep -qF -- "--id $2 " && echo "$l" | grep -qF -- "$1"; then
            p=${c#/proc/}; echo "${p%/cmdline}"; return 0
        fi
    done
    return 1
}
no_agent_left() { ! grep -qalF -- "$1" /proc/[0-9]*/cmdline 2>/dev/null; }
empty_dir() { [ -z "$(ls -A "$1" 2>/dev/null)" ]; }
first() { head -n 1 "$1" | cut -c1-"${2:-140}"; }

# The LCM runs in a network namespace of this test's own (loopback, multicast routed on it)
ns_ok=0
if [ "$(id -u)" -eq 0 ] && ns_up; then ns_ok=1; fi
X() { if [ "$ns_ok" -eq 1 ]; then ip netns exec "$NS" "$@"; else "$@"; fi; }
# XB CMD... &: the same for a background job, exec'd so that $! is the command's own pid (signalled)
XB() { if [ "$ns_ok" -eq 1 ]; then exec ip netns exec "$NS" "$@"; else exec "$@"; fi; }

# ---------------------------------------------------------------- agents: killed, hung, rebooted
URL="udpm://239.255.76.67:$((40000 + $$ % 5000))?ttl=0&recv_buf_size=4194304"
# kill SIG AGENT WHAT: a long LCM run; once its progress line shows, agent AGENT gets SIG
signal_agent() {
    XB "$HS" run --scenario paper-1 --duration 600 --progress 0.02 --transport lcm --lcm-url "$URL" --agent-timeout 1 \
        --out "$T/$3" > /dev/null 2> "$T/$3.err" &
    RUN=$!
    BG="$BG $RUN"
    wait_for has_line "$T/$3.err" ' t = ' && wait_for agent_pid "$URL" "$2" > /dev/null
    ap=$(agent_pid "$URL" "$2")
    kill "-$1" "$ap"
    wait "$RUN"; rc=$?
    BG=$(echo "$BG" | sed "s/ $RUN\$//")
}
signal_agent KILL 3 killed
grep -qE "agent 3 \(pid $ap\) .*killed by signal 9" "$T/killed.err" && [ "$rc" -eq 1 ] && empty_dir "$T/killed" \
    && wait_for no_agent_left "$URL"; v=$(verdict [ $? -eq 0 ])
row "agent killed" "SIGKILL to agent 3 of a paper-1 LCM run once it is stepping" \
    "run ends, exit 1, names the agent, its pid and the signal; no output written; no agent left" \
    "exit $rc: $(grep -o 'agent 3 (pid [0-9]*)[^;]*' "$T/killed.err" | head -1 | cut -c1-90)" "$v"
signal_agent STOP 2 hung
grep -qF "no reply from agent(s) 2 within 1.0 s" "$T/hung.err" && [ "$rc" -eq 1 ] && empty_dir "$T/hung" \
    && wait_for no_agent_left "$URL"; v=$(verdict [ $? -eq 0 ])
row "agent hung" "SIGSTOP to agent 2 of a paper-1 LCM run, --agent-timeout 1" \
    "run ends after 1 s without its reply, exit 1, names the agent; the stopped agent killed and reaped" \
    "exit $rc: $(grep -o 'no reply from agent(s) [^;]*' "$T/hung.err" | head -1 | cut -c1-90)" "$v"

# ---------------------------------------------------------------- the firmware loop over a recorded stream
"$HS" run --scenario paper-1 --duration 4 --record-agent 0 --quiet --out "$T/rec" > /dev/null 2>&1
IN=$T/rec/replay_agent_0.adri
"$RH" "$IN" "$T/clean.adro" > "$T/clean.txt" || echo "replay_host of the clean stream failed" >> "$T/clean.txt"
# stream KIND FROM N: the faulty stream through the loop; $sum = the summary line
stream() {
    "$FS" apply "$IN" "$T/$1.adri" "$1" "$2" "$3" && "$RH" "$T/$1.adri" "$T/$1.adro" > "$T/$1.txt" 2>&1
    if [ "$1" = cut ]; then sum=$("$FS" summary "$T/$1.adro" 0 0 2>&1); else sum=$("$FS" summary "$T/$1.adro" "$2" "$3" 2>&1); fi
    field() { echo "$sum" | sed -n "s/.*$1.*/\\1/p"; }
    win_ok=$(field 'window \([0-9]*\) stepped'); win_ref=$(field 'stepped \([0-9]*\) refused (first')
    st=$(field 'first status -*[0-9]* \([A-Z_a-z-]*\))'); aft_ref=$(field 'after [0-9]* stepped \([0-9]*\) refused')
    resumed=$(field 'resumed at \(-*[0-9]*\)'); nonfin=$(field 'non-finite records \([0-9]*\)')
    dropped=$(sed -n 's/.*(dropped \([0-9]*\)).*/\1/p' "$T/$1.txt")
}
# refused_then_resumed N STATUS: every tick of the window refused with STATUS, stepping again right after
refused_then_resumed() { [ "$win_ref" = "$1" ] && [ "$st" = "$2" ] && [ "$aft_ref" = 0 ] && [ "$nonfin" = 0 ]; }
how_state="the loop over agent 0's recorded paper-1 stream (replay_host), ticks 1000-1009"
exp_state="those ticks refused (the agent unchanged, hover, nothing sent), the next one steps; outputs finite"
obs() { echo "$win_ref of $((win_ok + win_ref)) refused ($st), refused after: $aft_ref, non-finite: $nonfin"; }
stream nan-vel 1000 10
row "NaN sensor value (velocity)" "v_b.x = NaN: $how_state" "$exp_state (ADSE_E_VEL_NONFINITE)" "$(obs)" \
    "$(verdict refused_then_resumed 10 ADSE_E_VEL_NONFINITE)"
stream huge-vel 1000 10
row "huge sensor value (velocity)" "v_b.x = 1e30 m/s: $how_state" "$exp_state (ADSE_E_VEL_RANGE: max_speed_mps)" \
    "$(obs)" "$(verdict refused_then_resumed 10 ADSE_E_VEL_RANGE)"
stream nan-att 1000 10
row "NaN sensor value (attitude)" "roll = NaN: $how_state" "$exp_state (ADSE_E_STATE: the adapter refuses it)" \
    "$(obs)" "$(verdict refused_then_resumed 10 ADSE_E_STATE)"
stream nan-bearing 1000 10
row "NaN camera bearing" "one bearing component NaN in the frame of ticks 1000-1009 (one frame)" \
    "the tick with that frame refused, the next steps; finite" "$(obs)" \
    "$(verdict refused_then_resumed 1 ADSE_E_BEARING_NONFINITE)"
stream huge-bearing 1000 10
row "huge camera bearing" "one bearing component 1e30 in the frame of ticks 1000-1009" \
    "the tick with that frame refused (not unit), the next steps; finite" "$(obs)" \
    "$(verdict refused_then_resumed 1 ADSE_E_BEARING_NORM)"
stream camera-off 1000 500
row "camera outage" "no camera frame for 1 s (ticks 1000-1499)" \
    "no tick refused: the held bearings are propagated with (7); outputs finite" "$(obs)" \
    "$(verdict refused_then_resumed 0 ADSE_OK)"
stream radio-off 1000 500
row "radio outage (the loop)" "no frame received for 1 s (ticks 1000-1499)" \
    "no tick refused: neighbour data ages out (max_msg_age_us); outputs finite" "$(obs)" \
    "$(verdict refused_then_resumed 0 ADSE_OK)"
# the team's radio and a team agent's reboot, in time (the link model, host_sim/world/link.h): paper-1
# 12 s, agent 2 silent 2 s from t = 4 s / rebooted at 4 s (0.5 s down, its state lost); the team must
# re-converge without a restart: scale error below 1% for good before the end (t_scale_1pct_s)
team_fault() { # NAME LINK-JSON
    "$HS" show paper-1 | python3 -c 'import json,sys; d=json.load(sys.stdin); d["name"]=sys.argv[1]; d["duration_s"]=12.0
d["link"]=json.loads(sys.argv[2]); json.dump(d, sys.stdout)' "$1" "$2" > "$T/$1.json" &&
        "$HS" run --scenario-file "$T/$1.json" --out "$T/$1" --quiet > /dev/null 2> "$T/$1.err"; rc=$?
    tf=$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); L=s["link"]; t=s["t_scale_1pct_s"]
ok = t is not None and t < 12.0 and s["scale_err_final"] < 0.01 and L["outages"] + L["reboots"] == 1
print("%s %s %.4f %d %d" % ("ok" if ok else "no", "-" if t is None else "%.2f" % t, s["scale_err_final"], L["outages"], L["reboots"]))' \
        "$T/$1/summary.json" 2>/dev/null || echo "no - - - -")
}
team_fault outage '{"outages": [{"agent": 2, "from_s": 4.0, "duration_s": 2.0}]}'
set -- $tf
row "radio outage (team, in time)" "paper-1, agent 2 sends and receives nothing for 2 s from t = 4 s (link.outages)" \
    "the run goes on (exit 0); the team re-converges: scale error < 1% for good before the end, no restart" \
    "exit $rc; outages $4; scale error below 1% for good from t = $2 s (the outage ended at 6 s), final $3" \
    "$(if [ "$rc" -eq 0 ] && [ "$1" = ok ]; then echo pass; else echo FAIL; fi)"
team_fault reboot '{"reboots": [{"agent": 2, "at_s": 4.0, "down_s": 0.5}]}'
set -- $tf
row "agent rebooted (team, in-process)" "paper-1, agent 2 re-initialised at t = 4 s after 0.5 s down (link.reboots)" \
    "the run goes on (exit 0); the team re-converges: scale error < 1% for good before the end, no restart" \
    "exit $rc; reboots $5; scale error below 1% for good from t = $2 s (rejoined at 4.5 s), final $3" \
    "$(if [ "$rc" -eq 0 ] && [ "$1" = ok ]; then echo pass; else echo FAIL; fi)"
stream drop-rx 1000 500
for k in rx-truncated rx-fingerprint rx-nan rx-huge; do
    stream $k 1000 500
    "$FS" same "$T/drop-rx.adro" "$T/$k.adro" > "$T/same.txt" 2>&1; same_rc=$?
    case $k in
    rx-truncated) what="corrupted frames (length)"; how="every received frame one byte short" ;;
    rx-fingerprint) what="corrupted frames (type)"; how="a fingerprint byte of every received frame flipped" ;;
    rx-huge) what="huge message values"; how="a velocity field of every received frame 1e20 m/s (finite: it passed validation and made the scale NaN, issue 16)" ;;
    *) what="corrupted frames (content)"; how="a velocity field of every received frame NaN" ;;
    esac
    row "$what" "$how, ticks 1000-1499" \
        "every one dropped and counted; outputs identical to those frames never arriving" \
        "dropped $dropped; $(first "$T/same.txt" 90)" "$(if [ "$same_rc" -eq 0 ] && [ "${dropped:-0}" -ge 1000 ]; then echo pass; else echo FAIL; fi)"
done
stream rx-replayed 1000 500
"$FS" same "$T/clean.adro" "$T/rx-replayed.adro" > "$T/same.txt" 2>&1; same_rc=$?
row "replayed frames (the loop)" "after every frame of ticks 1000-1499, the same sender's frame of 25 ticks before, verbatim" \
    "every replay refused as stale and counted; outputs identical to the clean stream" \
    "dropped $dropped; $(first "$T/same.txt" 90)" "$(if [ "$same_rc" -eq 0 ] && [ "${dropped:-0}" -ge 1000 ]; then echo pass; else echo FAIL; fi)"
stream clock-stall 1000 1
row "clock jump (stall)" "t_us of tick 1000 repeats tick 999's" "that tick refused (ADSE_E_DT), the next steps" "$(obs)" \
    "$(verdict refused_then_resumed 1 ADSE_E_DT)"
stream clock-back 1000 1
back_ok() { [ "$st" = ADSE_E_DT ] && [ "$resumed" = 1500 ] && [ "$nonfin" = 0 ]; }
row "clock jump (back 1 s)" "the loop's clock (tick, state, exposure) 1 s back from tick 1000 on" \
    "ticks refused (ADSE_E_DT) until the clock passes the last step's time, 500 ticks later; then steps" \
    "$(obs); resumed at tick $resumed" "$(verdict back_ok)"
stream clock-fwd 1000 1
row "clock jump (forward 10 s)" "the loop's clock 10 s ahead from tick 1000 on" \
    "the jump stepped as a resume (ADSE_W_RESUMED: one nominal tick, neighbour data dropped, adse/agent.h), every later tick steps; finite" \
    "$(obs); resumed at tick $resumed" "$(verdict refused_then_resumed 0 ADSE_W_RESUMED)"
# a parameter beyond its range in the stream's header (issue 16: nu_star 3e38 gave NaN commands from tick 0)
"$FS" apply "$IN" "$T/bad-param.adri" bad-param 0 0 && "$RH" "$T/bad-param.adri" "$T/bad-param.adro" > "$T/bp.txt" 2>&1
rc=$?
row "huge parameter (stream header)" "the recorded stream's nu_star set to 3e38" \
    "the loop refuses to start (exit 2), naming the parameter and its range; nothing stepped, no output" \
    "exit $rc: $(first "$T/bp.txt" 110)" \
    "$(if [ "$rc" -eq 2 ] && grep -q "parameter nu_star is out of its range" "$T/bp.txt" && [ ! -e "$T/bad-param.adro" ]; then echo pass; else echo FAIL; fi)"
stream cut 1000 0
reboot_ok() { [ "$aft_ref" = 0 ] && [ "$resumed" = 0 ] && [ "$nonfin" = 0 ]; }
row "agent rebooted (the loop)" "the loop initialised at tick 1000 of the stream (its state lost)" \
    "steps from its first tick (dt = tick_us), none refused; outputs finite" \
    "$(echo "$sum" | sed 's/ before 0 stepped 0 refused; window 0 stepped 0 refused (first status 1 -);//' | cut -c1-110)" \
    "$(verdict reboot_ok)"

# ---------------------------------------------------------------- forged, replayed, tampered packets (signed LCM)
if [ "$ns_ok" -eq 1 ]; then
    U="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
    (umask 077; head -c 16 /dev/urandom > "$T/key"; head -c 16 /dev/urandom > "$T/wrong")
    X "$HS" run --scenario paper-1 --duration 1 --transport lcm --lcm-url "$U" --key-file "$T/key" --quiet --out "$T/signed" \
        > /dev/null 2>&1
    X "$S/lcm_hostile" --lcm-url "$U" --max 60 --wrong-key-file "$T/wrong" > "$T/hostile.out" 2>&1 & HP=$!
    BG="$BG $HP"
    wait_for has_line "$T/hostile.out" "hostile: listening"
    X "$HS" run --scenario paper-1 --duration 1 --transport lcm --lcm-url "$U" --key-file "$T/key" --quiet --out "$T/hostile" \
        > /dev/null 2> "$T/hostile.err"; hrc=$?
    wait "$HP"
    n_sent=$(sed -n 's/^hostile: sent \([0-9]*\) .*/\1/p' "$T/hostile.out" | awk '{s+=$1} END {print s+0}')
    w_rej=$(sed -n 's/^lcm: world rejected \([0-9]*\) packet(s).*/\1/p' "$T/hostile.err")
    a_rej=$(sed -n 's/^lcm: agent [0-9] rejected \([0-9]*\) packet(s).*/\1/p' "$T/hostile.err" | awk '{s+=$1} END {print s+0}')
    cmp -s "$T/signed/timeseries.csv" "$T/hostile/timeseries.csv"; same_rc=$?
    row "forged, replayed, tampered packets (LCM)" \
        "lcm_hostile with a wrong key during a signed 1 s paper-1 LCM run (unsigned, bad-tag, verbatim replays, flipped bits, forged aborts)" \
        "the run ends normally; rejections counted by the world and the agents (each of the 30 kinds: test_lcm_auth.sh); timeseries.csv byte-identical to the clean signed run" \
        "exit $hrc; $n_sent sent; rejected by the world $w_rej, by the agents $a_rej; timeseries $([ $same_rc -eq 0 ] && echo identical || echo DIFFERS)" \
        "$(if [ "$hrc" -eq 0 ] && [ "$same_rc" -eq 0 ] && [ "${w_rej:-0}" -gt 0 ] && [ "$a_rej" -gt 0 ]; then echo pass; else echo FAIL; fi)"
    # a board that reboots mid-run: link.reboots over LCM (its state reset by its agent process)
    "$HS" show paper-1 | python3 -c 'import json,sys; d=json.load(sys.stdin); d["duration_s"]=8.0; d["link"]["reboots"]=[{"agent": 2, "at_s": 2.0, "down_s": 0.5}]; json.dump(d, sys.stdout)' > "$T/reboot.json"
    "$HS" run --scenario-file "$T/reboot.json" --quiet --out "$T/reb_in" > /dev/null 2>&1
    X "$HS" run --scenario-file "$T/reboot.json" --transport lcm --lcm-url "$U" --quiet --out "$T/reb_lcm" > /dev/null 2> "$T/reb.err"; rrc=$?
    cmp -s "$T/reb_in/trajectories.csv" "$T/reb_lcm/trajectories.csv"; rsame=$?
    rsum=$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print("reboots %d, scale error %.4f at 8 s" % (s["link"]["reboots"], s["scale_err_final"]))' "$T/reb_lcm/summary.json" 2>/dev/null)
    row "agent rebooted (team, LCM)" "link.reboots: agent 2 of a paper-1 LCM run down at 2 s for 0.5 s, then its state re-initialised by its process" \
        "the run goes on; the agent rejoins from its initial estimate; the team re-converges (scale error <= 1%); trajectories.csv byte-identical to in-process" \
        "exit $rrc; ${rsum:-no summary}; trajectories $([ $rsame -eq 0 ] && echo identical || echo DIFFERS)" \
        "$(if [ "$rrc" -eq 0 ] && [ "$rsame" -eq 0 ] && echo "$rsum" | grep -q "reboots 1," && python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["scale_err_final"] <= 0.01 else 1)' "$T/reb_lcm/summary.json"; then echo pass; else echo FAIL; fi)"
else
    row "forged, replayed, tampered packets (LCM)" "lcm_hostile in a network namespace" "-" \
        "could not set up a network namespace (needs root)" FAIL
fi

# ---------------------------------------------------------------- disk full, interrupted run
# a 64 KiB tmpfs in a private mount namespace: the run's outputs do not fit
full() { # full ARGS...: host_sim run ARGS, $T/full the full file system; what it holds after: $T/full.ls
    X unshare -m sh -c 'mount -t tmpfs -o size=64k adse-full "$0" || exit 99; "$@"; rc=$?; (cd "$0" && find . -mindepth 1) > "$0.ls"; exit $rc' \
        "$T/full" "$HS" run --scenario paper-1 --quiet "$@" > /dev/null 2> "$T/full.err"
}
left() { tr '\n' ' ' < "$T/full.ls"; }
mkdir -p "$T/full"
if [ "$(id -u)" -eq 0 ]; then
    full --duration 2 --out "$T/full/run"; rc=$?
    row "disk full (outputs)" "--out on a 64 KiB tmpfs (private mount namespace)" \
        "exit 1 naming the file and the error; no partial or temporary file" \
        "exit $rc: $(sed 's|.*/\([^/]*\)|\1|' "$T/full.err" | first /dev/stdin 90); left on the full disk: $(left)" \
        "$(if [ "$rc" -eq 1 ] && grep -q 'No space left on device' "$T/full.err" && [ "$(left)" = "./run " ]; then echo pass; else echo FAIL; fi)"
    full --duration 1 --transport lcm --lcm-log "$T/full/run.lcmlog" --lcm-url "$URL" --out "$T/logrun"; rc=$?
    row "disk full (LCM log)" "--lcm-log on a 64 KiB tmpfs, outputs elsewhere" \
        "exit 1 naming the error (before: no reason given); no output written; the agents stopped" \
        "exit $rc: $(sed 's|/tmp/[^ ]*/||g' "$T/full.err" | grep -vE '^lcm:|warning:' | first /dev/stdin 90); outputs: $(ls -A "$T/logrun" 2>/dev/null | wc -l) file(s); left on the full disk: $(left)" \
        "$(if [ "$rc" -eq 1 ] && grep -qF 'writing the LCM log failed (No space left on device)' "$T/full.err" && empty_dir "$T/logrun" && wait_for no_agent_left "$URL"; then echo pass; else echo FAIL; fi)"
else
    row "disk full" "a tmpfs in a private mount namespace" "-" "needs root" FAIL
fi
# interrupted: SIGTERM / SIGINT once the run is seen stepping
for sig in TERM INT; do
    "$HS" run --scenario paper-1 --duration 600 --progress 0.02 --out "$T/int$sig" > /dev/null 2> "$T/int$sig.err" &
    RUN=$!
    wait_for has_line "$T/int$sig.err" ' t = '
    kill -$sig "$RUN"; wait "$RUN"; rc=$?
    want=$([ $sig = TERM ] && echo 143 || echo 130)
    row "interrupted run (SIG$sig)" "SIG$sig to a paper-1 run once it is stepping" \
        "exit $want; no output and no temporary file left (the folder empty)" \
        "exit $rc; folder: $(ls -A "$T/int$sig" 2>/dev/null | wc -l) file(s); $(grep -o 'by SIG[A-Z]*: .*' "$T/int$sig.err" | head -1 | cut -c1-60)" \
        "$(if [ "$rc" -eq "$want" ] && empty_dir "$T/int$sig"; then echo pass; else echo FAIL; fi)"
done
# interrupted while the LCM world waits for its agents (before: the signal waited for --agent-timeout)
XB "$HS" run --scenario paper-1 --transport lcm --wait-agents --agent-timeout 120 --lcm-url "$URL" --out "$T/intw" \
    > /dev/null 2> "$T/intw.err" &
RUN=$!
wait_for has_line "$T/intw.err" 'waiting for 6 agents'
t0=$(date +%s); kill -TERM "$RUN"; wait "$RUN"; rc=$?; dt=$(($(date +%s) - t0))
row "interrupted run (SIGTERM, LCM, waiting for agents)" "SIGTERM while --wait-agents waits for READY (--agent-timeout 120)" \
    "exit 143 at once (not after the 120 s timeout); no output, no temporary file" \
    "exit $rc after ${dt} s; folder: $(ls -A "$T/intw" 2>/dev/null | wc -l) file(s); $(grep -o 'by SIG[A-Z]*: .*' "$T/intw.err" | head -1 | cut -c1-50)" \
    "$(if [ "$rc" -eq 143 ] && [ "$dt" -lt 60 ] && empty_dir "$T/intw"; then echo pass; else echo FAIL; fi)"

echo "== fault table (issue 16)"
echo "| fault | how injected | expected outcome | observed | verdict |"
echo "|---|---|---|---|---|"
cat "$TAB"
echo "($other row(s) neither passed nor failed: not injectable yet, or open)"
echo "faults: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
