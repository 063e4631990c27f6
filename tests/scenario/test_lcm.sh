#!/bin/sh
# One process per agent over LCM (issue 6): byte-identical results against the
# in-process bus, logs and offline replay, the link model, agents started
# elsewhere, failures (agent dies, never comes, has another configuration),
# usage errors, and hostile traffic under ASan+UBSan.
# Usage: test_lcm.sh BIN_DIR SAN_BIN_DIR
#   BIN_DIR: host_sim, adse_agent, adse_replay, adse_lcmlog2csv; SAN_BIN_DIR: the same
#   host_sim/adse_agent built with -fsanitize=address,undefined, and lcm_hostile.
# Every run uses its own udpm port with ttl=0 (multicast stays on this host).
set -u
. "$(dirname "$0")/../support/lcm_clean.sh" # world_clean
B=${1:?usage: test_lcm.sh BIN_DIR SAN_BIN_DIR}
S=${2:?usage: test_lcm.sh BIN_DIR SAN_BIN_DIR}
HS=$B/host_sim; AG=$B/adse_agent; RP=$B/adse_replay; L2C=$B/adse_lcmlog2csv
T=$(mktemp -d)
NS=adse-lcm-$$ # the logger round trip's own network namespace (where root)
. "$(dirname "$0")/../support/bg_cleanup.sh" # BG (pids of background processes), cleanup and the traps
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
# a URL of its own per run: port from this shell's pid and a counter
n_url=0
nu() { n_url=$((n_url + 1)); U="udpm://239.255.76.67:$((30000 + ($$ % 1000) * 30 + n_url))?ttl=0&recv_buf_size=4194304"; }
same() { # same FILE_A FILE_B WHAT
    if cmp -s "$1" "$2"; then ok "$3"; else ko "$3 ($(cmp "$1" "$2" 2>&1))"; fi
}
# summary.json equal except the wall clock
same_summary() {
    grep -vE '"(wall_s|rtf)"' "$1" > "$T/sa"; grep -vE '"(wall_s|rtf)"' "$2" > "$T/sb"
    same "$T/sa" "$T/sb" "$3"
}
no_agents_left() { # no_agents_left URL WHAT: no process has URL among its arguments (read from /proc),
    # within 10 s: a killed process leaves /proc when the kernel is done with it, not at a known time
    printf '%s\n' "$1" > "$T/pat"   # a pattern file: the grep below does not carry the URL itself
    w=0
    while :; do
        left=$(grep -alFf "$T/pat" /proc/[0-9]*/cmdline 2>/dev/null | sed 's|/proc/\([0-9]*\)/cmdline|\1|' | tr '\n' ' ')
        [ -z "$left" ] || [ $w -ge 200 ] && break
        sleep 0.05; w=$((w + 1))
    done
    if [ -n "$left" ]; then ko "$2: processes left running: $left"; else ok "$2: no agent left running"; fi
}
# expect CODE 'substring of stderr' CMD ARGS...
expect() {
    code=$1; want=$2; shift 2
    "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$code" ] && grep -qF -- "$want" "$T/err"; then ok "exit $got: $*"
    else ko "exit $got (want $code, stderr should contain '$want'): $*"; sed 's/^/     | /' "$T/err"; fi
}

# ---------------------------------------------------------------- byte-identical, 6 agent processes
"$HS" run --scenario paper-1 --out "$T/ref" > /dev/null || ko "in-process paper-1"
nu
"$HS" run --scenario paper-1 --transport lcm --lcm-url "$U" --out "$T/lcm" > "$T/lcm.out" 2> "$T/lcm.err" \
    || { ko "paper-1 --transport lcm"; cat "$T/lcm.err"; }
same "$T/ref/timeseries.csv" "$T/lcm/timeseries.csv" "paper-1 (20 s): --transport lcm timeseries.csv byte-identical to in-process"
same_summary "$T/ref/summary.json" "$T/lcm/summary.json" "paper-1: summary.json identical but for wall_s/rtf"
grep -h wall_s "$T/lcm/summary.json" | sed "s/^/     (over LCM) /"
if world_clean "$T/lcm.err"; then # tests/support/lcm_clean.sh: late duplicates of inputs sent again only
    ok "clean run: the world rejected nothing but late duplicates of inputs sent again ($WORLD_REJ of $WORLD_RESENT)"
else ko "clean run rejections: $(grep '^lcm:' "$T/lcm.err")"; fi
no_agents_left "$U" "paper-1 over LCM"

# ---------------------------------------------------------------- log, replay, CSV, lcm-logplayer
"$HS" run --scenario paper-1 --duration 2 --out "$T/ref2" > /dev/null
nu
"$HS" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" --lcm-log "$T/run.lcmlog" --out "$T/lcm2" > /dev/null 2>&1 \
    || ko "--lcm-log run"
same "$T/ref2/timeseries.csv" "$T/lcm2/timeseries.csv" "paper-1 2 s with --lcm-log: identical to in-process"
[ -f "$T/run.lcmlog" ] && [ ! -f "$T/run.lcmlog.tmp" ] && ok "log written in place" || ko "log file missing or temporary left"
"$RP" --log "$T/run.lcmlog" --scenario paper-1 --out "$T/rep" > /dev/null 2> "$T/rep.err" || { ko "adse_replay"; cat "$T/rep.err"; }
same "$T/ref2/timeseries.csv" "$T/rep/timeseries.csv" "adse_replay on the recorded log: timeseries.csv byte-identical"
same_summary "$T/lcm2/summary.json" "$T/rep/summary.json" "adse_replay: summary.json identical but for wall_s/rtf"
"$RP" --log "$T/run.lcmlog" --scenario paper-1 --out "$T/rep2" > /dev/null 2>&1
same "$T/rep/timeseries.csv" "$T/rep2/timeseries.csv" "adse_replay twice: same bytes"
"$L2C" "$T/run.lcmlog" "$T/csv" || ko "adse_lcmlog2csv"
# distinct (tick, agent) of inputs and outputs: on a loaded machine the world sends an input again
# (no reply in time) and the log holds it and the agent's second reply too (seen: 6036 rows of each)
pairs() { tail -n +2 "$T/csv/$1.csv" | cut -d, -f2,4 | sort -u | wc -l; }
rows() { echo $(($(wc -l < "$T/csv/$1.csv") - 1)); }
n_out=$(pairs outputs); n_in=$(pairs inputs); n_w=$(rows world)
[ "$n_out" -eq 6006 ] && [ "$n_in" -eq 6006 ] && [ "$n_w" -eq 1001 ] &&
    ok "lcmlog2csv: 6006 outputs, 6006 inputs (each tick and agent; $(rows outputs) and $(rows inputs) rows), 1001 world states" \
    || ko "lcmlog2csv: distinct outputs $n_out inputs $n_in, world rows $n_w (want 6006 6006 1001)"
grep -q ',bad-' "$T/csv/events.csv" && ko "clean log has undecodable events" || ok "lcmlog2csv: every event of a clean log decodes"
head -1 "$T/csv/outputs.csv" | grep -q 'nbr5_psi_ij' && ok "outputs.csv carries the whole telemetry" || ko "outputs.csv header: $(head -c 300 "$T/csv/outputs.csv")"
# lcm-logplayer publishes the log again; lcm-logger records it: the same events, in order, byte for byte
# (Debian 1.3.1 lcm-logger rejects the short -l its help lists: --lcm-url=; -v -c: all but the integrity
# record, which the player plays too and which is not the new log's).
nu
"$HS" run --scenario paper-1 --duration 0.1 --transport lcm --lcm-url "$U" --lcm-log "$T/small.lcmlog" --out "$T/small" > /dev/null 2>&1
"$L2C" "$T/small.lcmlog" "$T/c1" > /dev/null 2>&1 || ko "lcmlog2csv of the small log"
tail -n +2 "$T/c1/events.csv" | cut -d, -f3- > "$T/e1"; n_ev=$(wc -l < "$T/e1")
# UDP may lose a datagram, so an attempt may miss events (each a drop, counted and listed) and is then
# tried again, at most 10 times; an event altered, reordered, duplicated or never played fails at once.
# Where the drops came from (lcm-logger and liblcm 1.3.1; the kernel counted no UDP receive error, so
# recv_buf_size is not the limit): liblcm queues at most 30 received messages per subscription
# (lcm.c: default_max_num_queued_messages) and drops the rest silently, and lcm-logger keeps that
# default: a logger not scheduled while ~31 events arrive loses them. Measured under a parallel
# make -j2 (load 8-11 on 2 cores), attempts with drops: 9 of 20 as this test was (-s 0.5; 1 to 176
# events each); with the probes below, 5 of 8 at -s 2 (nice -10), 6 of 8 at -s 1, 7 of 28 at -s 0.5
# (3 of 8 at nice -10), 0 of 8 at -s 0.2; the logger at SCHED_FIFO 1 (chrt, where allowed; it sleeps on its socket otherwise): 0 of 12 at
# -s 2 and 1, 2 of 40 at -s 0.5, 0 of 20 at -s 0.2 (this test: 4.4 s a play).
# - lcm-logger creates its file before it subscribes, and liblcm discards all but its self-test while
#   it starts: a probe event is played until the logger's file holds one, then the log.
# - lcm-logger flushes only when it writes an event (--flush-interval after the last flush): the
#   log's last events may wait unwritten; a tail probe is played until the file holds one, so every
#   event before it is written, then the logger is stopped (it drops its queue when stopped).
# In a namespace of its own where root, so no other run's traffic can reach the logger.
if [ "$(id -u)" -eq 0 ] && ns_up; then X="ip netns exec $NS"; where="namespace $NS"; else X=""; where="host namespace"; fi
if $X chrt -f 1 true 2> /dev/null; then RT="chrt -f 1"; else RT=""; fi
ED="/usr/bin/python3 $(dirname "$0")/lcmlog_edit.py"
$ED write "$T/ready.lcmlog" ADSE_PROBE_READY 00; $ED write "$T/tail.lcmlog" ADSE_PROBE_TAIL 00
# probe LOG CHANNEL: play LOG (one event on CHANNEL) until the logger's file holds CHANNEL (10 s at most)
probe() {
    n_pr=0
    while ! grep -qaF "$2" "$T/relog.lcmlog" 2> /dev/null; do
        [ $n_pr -lt 500 ] || return 1
        $X lcm-logplayer --lcm-url="$U" "$1" > /dev/null 2>&1; n_pr=$((n_pr + 1)); sleep 0.02
    done
}
# one attempt: the subseq line of lcmlog_edit.py; 0 complete, 3 drops only, other: a mismatch or no probe
roundtrip() {
    rm -f "$T/relog.lcmlog"
    $X $RT lcm-logger -q -f -v -c ADSE_LOG_DIGEST --flush-interval=10 --lcm-url="$U" "$T/relog.lcmlog" > "$T/lg.err" 2>&1 &
    LG=$!; BG="$BG $LG"
    if probe "$T/ready.lcmlog" ADSE_PROBE_READY; then
        $X lcm-logplayer -s 0.2 --lcm-url="$U" "$T/small.lcmlog" > /dev/null 2>&1 || echo "lcm-logplayer failed;"
        probe "$T/tail.lcmlog" ADSE_PROBE_TAIL || echo "no tail probe recorded in 10 s;"
    else echo "the logger recorded no probe in 10 s ($(head -c 200 "$T/lg.err"));"; fi
    kill -INT "$LG"; wait "$LG"; BG=$(echo "$BG" | sed "s/ $LG\$//")
    $ED subseq "$T/small.lcmlog" "$T/relog.lcmlog" ADSE_PROBE_READY ADSE_PROBE_TAIL
}
nu
echo "     round trip in the $where, lcm-logger ${RT:-at normal priority (no chrt)}"
att=0; drops=""; rt=3
while [ $att -lt 10 ] && [ $rt -eq 3 ]; do
    att=$((att + 1))
    roundtrip > "$T/rt.out"; rt=$?; line=$(cat "$T/rt.out")
    printf '     attempt %d: %s\n' $att "$(echo "$line" | tr '\n' ' ')"
    drops="$drops $(echo "$line" | sed -n 's/.* \([0-9]*\) dropped.*/\1/p;s/^complete.*/0/p' | tail -n 1)"
done
if [ $rt -eq 0 ]; then ok "lcm-logplayer plays the log, lcm-logger records the same $n_ev events in order, byte-identical (attempt $att; drops per attempt:$drops)"
elif [ $rt -eq 3 ]; then ko "lcm-logger never recorded the whole log in 10 attempts (drops per attempt:$drops)"
else ko "lcm-logger's log is not the played one (attempt $att, no retry): $line"; fi
"$L2C" --unverified "$T/relog.lcmlog" "$T/c2" > /dev/null 2>&1 && tail -n +2 "$T/c2/events.csv" | cut -d, -f3- | grep -v '^ADSE_PROBE_' > "$T/e2"
same "$T/e1" "$T/e2" "adse_lcmlog2csv --unverified reads lcm-logger's log: the $n_ev events decoded as the original's"

# ---------------------------------------------------------------- link model: loss, latency, duplication
"$HS" show paper-1 | sed -e 's/"latency_ticks": 1/"latency_ticks": 2/' -e 's/"loss": 0.0/"loss": 0.1/' \
    -e 's/"duplicate": 0.0/"duplicate": 0.05/' > "$T/lossy.json"
grep -q '"loss": 0.1' "$T/lossy.json" && grep -q '"latency_ticks": 2' "$T/lossy.json" && grep -q '"duplicate": 0.05' "$T/lossy.json" \
    || ko "could not make the lossy scenario (format changed?)"
"$HS" run --scenario-file "$T/lossy.json" --duration 4 --out "$T/lossy_ref" > /dev/null
nu
"$HS" run --scenario-file "$T/lossy.json" --duration 4 --transport lcm --lcm-url "$U" --out "$T/lossy_lcm" > /dev/null 2>&1 \
    || ko "lossy run over LCM"
same "$T/lossy_ref/timeseries.csv" "$T/lossy_lcm/timeseries.csv" "10% loss, 5% duplication, 2 ticks latency: LCM identical to in-process"
same_summary "$T/lossy_ref/summary.json" "$T/lossy_lcm/summary.json" "lossy: same link counters (lost, duplicated, rejected, ages)"
/usr/bin/python3 - "$T/lossy_lcm/summary.json" <<'PYEOF' && ok "lossy: messages lost, duplicated, 4 ms old" || ko "lossy link counters"
import json, sys
s = json.load(open(sys.argv[1]))
print("     msgs_sent %d lost %d duplicated %d rejected %d age %d..%d us" % (s["msgs_sent"], s["msgs_lost"], s["msgs_duplicated"],
      s["msgs_rejected"], s["msg_age_min_us"], s["msg_age_max_us"]))
sys.exit(0 if s["msgs_lost"] > 0 and s["msgs_duplicated"] > 0 and s["msg_age_min_us"] == 4000 else 1)
PYEOF

# paper-1 with 10% loss and 2 ticks of latency (no duplication): chi-tilde converges over LCM,
# and the team stays localized (measured e_L_final 0.0056, scale_err_final 0.0065; 2.4 and 2.8
# before the distance term was bounded by the data's age, adse/localize.h)
"$HS" show paper-1 | sed -e 's/"latency_ticks": 1/"latency_ticks": 2/' -e 's/"loss": 0.0/"loss": 0.1/' > "$T/loss10.json"
nu
"$HS" run --scenario-file "$T/loss10.json" --transport lcm --lcm-url "$U" --out "$T/loss10" > /dev/null 2>&1 \
    || ko "10% loss + 2 ticks latency run over LCM"
/usr/bin/python3 - "$T/loss10/summary.json" "$T/lcm/summary.json" <<'PYEOF' && ok "10% loss + 2 ticks latency: converges (t_conv_s <= 4.162, e_L and scale_err <= 0.05)" || ko "lossy convergence"
import json, sys
s, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print("     t_conv_s: %s with 10%% loss + 2 ticks latency, %s loss-free (20 s; e_L_final %.3g vs %.3g)" % (s["t_conv_s"], c["t_conv_s"], s["e_L_final"], c["e_L_final"]))
sys.exit(0 if s["t_conv_s"] is not None and s["t_conv_s"] <= 4.162 and s["e_L_final"] <= 0.05
         and s["scale_err_final"] <= 0.05 else 1)
PYEOF

# ---------------------------------------------------------------- agents started elsewhere
nu
AP=""
for i in 0 1 2 3 4 5; do "$AG" --id $i --lcm-url "$U" --scenario paper-1 --seed 1 --wait 20 & AP="$AP $!"; done
BG="$BG $AP"
"$HS" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" --wait-agents --out "$T/wait" > /dev/null 2> "$T/wait.err" \
    || { ko "--wait-agents run"; cat "$T/wait.err"; }
same "$T/ref2/timeseries.csv" "$T/wait/timeseries.csv" "--wait-agents with 6 agents started by hand: identical"
rcs=""; for p in $AP; do wait "$p"; rcs="$rcs$?"; done
[ "$rcs" = "000000" ] && ok "the 6 agents exited 0 after STOP" || ko "agent exit codes: $rcs"
no_agents_left "$U" "--wait-agents"
# an agent with another seed is refused, clearly, and exits 2
nu
AP=""
for i in 0 1 2 3 4; do "$AG" --id $i --lcm-url "$U" --scenario paper-1 --seed 1 --wait 20 2>/dev/null & AP="$AP $!"; done
"$AG" --id 5 --lcm-url "$U" --scenario paper-1 --seed 7 --wait 20 2> "$T/a5.err" & A5=$!
BG="$BG $AP $A5"
expect 1 "agent 5 runs another configuration" "$HS" run --scenario paper-1 --duration 1 --transport lcm --lcm-url "$U" --wait-agents --out "$T/mm"
wait "$A5"; a5=$?
[ "$a5" -eq 2 ] && grep -q "another configuration" "$T/a5.err" && ok "mismatched agent: exit 2 with a message" || ko "mismatched agent: exit $a5: $(cat "$T/a5.err")"
[ ! -e "$T/mm/timeseries.csv" ] && ok "refused run: nothing written" || ko "refused run left outputs"
# nobody comes
nu
expect 1 "no READY from agent(s) 0, 1, 2, 3, 4, 5" "$HS" run --scenario paper-1 --duration 1 --transport lcm --lcm-url "$U" --wait-agents --agent-timeout 1 --lcm-log "$T/none.lcmlog" --out "$T/none"
[ -z "$(ls -A "$T/none" 2>/dev/null)" ] && [ -s "$T/none.lcmlog" ] && [ ! -e "$T/none.lcmlog.tmp" ] && grep -qF "its LCM log is kept for inspection: $T/none.lcmlog" "$T/err" \
    && ok "timeout: no output; the failed run's LCM log kept where it was asked, and said so" || ko "timeout: files $(ls -A "$T/none" "$T"/none.lcmlog* 2>&1); $(cat "$T/err")"
# let the hand-started agents of the refused run go
for p in $AP; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done

# ---------------------------------------------------------------- an agent dies
cat > "$T/dying_agent" <<AGENT_EOF
#!/bin/sh
# agent 3 is killed 0.3 s after it starts; the others are the real thing
case " \$* " in *" --id 3 "*) (sleep 0.3; kill -9 \$\$) & ;; esac
exec $AG "\$@"
AGENT_EOF
chmod +x "$T/dying_agent"
nu
expect 1 "agent 3 (pid" "$HS" run --scenario paper-1 --transport lcm --lcm-url "$U" --agent-bin "$T/dying_agent" --lcm-log "$T/dead.lcmlog" --out "$T/dead"
grep -q "killed by signal 9" "$T/err" && ok "the error says how it died" || ko "error: $(cat "$T/err")"
[ -z "$(ls -A "$T/dead" 2>/dev/null)" ] && [ ! -e "$T/dead.lcmlog.tmp" ] && [ -s "$T/dead.lcmlog" ] && grep -qF "LCM log is kept for inspection: $T/dead.lcmlog" "$T/err" \
    && ok "dead agent: no output half-written, the LCM log kept and named" || ko "dead agent: files $(ls -A "$T/dead" "$T"/dead.lcmlog* 2>&1)"
"$L2C" "$T/dead.lcmlog" "$T/dead_csv" > /dev/null 2>&1 && [ -s "$T/dead_csv/events.csv" ] && ok "the failed run's log reads (adse_lcmlog2csv)" || ko "the kept log does not read"
no_agents_left "$U" "dead agent"
nu
# every agent fails at once: which one the world notices first is not determined (no assertion on order)
expect 1 "exited with status 1" "$HS" run --scenario paper-1 --duration 1 --transport lcm --lcm-url "$U" --agent-bin /bin/false --out "$T/false"
grep -qE "agent [0-5] \(pid [0-9]+\) exited with status 1" "$T/err" && ok "the error names an agent and its pid" || ko "error: $(cat "$T/err")"

# an agent hangs (stopped once the run is seen stepping: its progress line; before, a guessed 0.3 s
# after the agent started, which on a loaded machine came before its READY and gave "no READY"):
# the tick times out, the children are killed and reaped
nu
printf '%s\n' "$U" > "$T/pat"
"$HS" run --scenario paper-1 --duration 600 --progress 0.02 --transport lcm --lcm-url "$U" --agent-timeout 1 \
    --out "$T/hang" > /dev/null 2> "$T/err" &
HR=$!; BG="$BG $HR"
a2=""; w=0
while [ -z "$a2" ] && [ $w -lt 3000 ]; do
    if grep -q ' t = ' "$T/err" 2>/dev/null; then
        a2=$(grep -alFf "$T/pat" /proc/[0-9]*/cmdline 2>/dev/null | while read -r c; do
            tr '\0' ' ' < "$c" 2>/dev/null | grep -qF -- "--id 2 " && { p=${c#/proc/}; echo "${p%/cmdline}"; }; done | head -n 1)
    fi
    [ -n "$a2" ] || { sleep 0.02; w=$((w + 1)); }
done
[ -n "$a2" ] && kill -STOP "$a2"
wait "$HR"; got=$?
if [ "$got" -eq 1 ] && grep -qF "no reply from agent(s) 2 within 1.0 s" "$T/err"; then ok "exit 1: agent 2 stopped mid-run: no reply within 1.0 s"
else ko "hung agent: exit $got (want 1, 'no reply from agent(s) 2 within 1.0 s'; agent pid '${a2:-not found}')"; sed 's/^/     | /' "$T/err" | tail -5; fi
no_agents_left "$U" "hung agent"

# ---------------------------------------------------------------- usage and input errors (exit 2)
expect 2 "--transport 'tcp': expected inproc or lcm" "$HS" run --scenario paper-1 --transport tcp --out "$T/u"
expect 2 "need --transport lcm" "$HS" run --scenario paper-1 --lcm-url "$U" --out "$T/u"
expect 2 "at most one of --spawn-agents and --wait-agents" "$HS" run --scenario paper-1 --transport lcm --spawn-agents --wait-agents --out "$T/u"
expect 2 "--lcm-url 'bogus://x': LCM could not open it" "$HS" run --scenario paper-1 --transport lcm --lcm-url bogus://x --out "$T/u"
expect 2 "--agent-timeout '0'" "$HS" run --scenario paper-1 --transport lcm --agent-timeout 0 --out "$T/u"
expect 2 "needs --id I, --lcm-url URL" "$AG" --lcm-url "$U"
expect 2 "--id '9': expected an agent id in [0, 7]" "$AG" --id 9 --lcm-url "$U" --scenario paper-1
expect 2 "agent id 6: scenario paper-1 has agents 0 to 5" "$AG" --id 6 --lcm-url "$U" --scenario paper-1
expect 2 "unknown built-in scenario" "$AG" --id 1 --lcm-url "$U" --scenario paper-9
nu
expect 1 "no world said HELLO" "$AG" --id 1 --lcm-url "$U" --scenario paper-1 --wait 0.3
expect 2 "needs --log FILE" "$RP" --scenario paper-1 --out "$T/u"
expect 2 "--log: $T/missing.lcmlog: cannot open it" "$RP" --log "$T/missing.lcmlog" --scenario paper-1 --out "$T/u"
expect 2 "agent 0 of the logged run had another configuration" "$RP" --log "$T/run.lcmlog" --scenario paper-1 --seed 3 --out "$T/u"
expect 2 "offset 0: empty file: not an LCM log" "$RP" --log /dev/null --scenario paper-1 --out "$T/u"
/usr/bin/python3 "$(dirname "$0")/lcmlog_edit.py" write "$T/nohello.lcmlog" ADSE_WORLD 00
expect 2 "no run in it" "$RP" --log "$T/nohello.lcmlog" --scenario paper-1 --out "$T/u"
head -c 3000000 "$T/run.lcmlog" > "$T/cut.lcmlog"
expect 2 "a log cut short" "$RP" --log "$T/cut.lcmlog" --scenario paper-1 --out "$T/u"
expect 2 "not for a replay" "$RP" --log "$T/run.lcmlog" --scenario paper-1 --transport lcm --out "$T/u"
[ -z "$(ls -A "$T/u" 2>/dev/null)" ] && ok "usage errors: nothing written" || ko "usage errors left: $(ls -A "$T/u")"

# ---------------------------------------------------------------- hostile traffic, ASan+UBSan
nu
"$S/lcm_hostile" --lcm-url "$U" --max 120 > "$T/hostile.out" 2>&1 & HP=$!; BG="$BG $HP"
sleep 0.3
"$S/host_sim" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" --lcm-log "$T/hostile.lcmlog" --out "$T/hostile" \
    > /dev/null 2> "$T/hostile.err"; hrc=$?
wait "$HP"; hp=$?
tail -1 "$T/hostile.out"; grep '^lcm:' "$T/hostile.err" | sed 's/^/     /'
[ "$hrc" -eq 0 ] && ok "run under hostile traffic (ASan+UBSan world and agents) succeeds" || { ko "hostile run exit $hrc"; cat "$T/hostile.err"; }
[ "$hp" -eq 0 ] && ok "the hostile sender ran to the run's end" || ko "hostile sender exit $hp"
grep -qE 'ERROR: AddressSanitizer|runtime error' "$T/hostile.err" "$T/hostile.out" && ko "sanitizer report" || ok "no sanitizer report"
same "$T/ref2/timeseries.csv" "$T/hostile/timeseries.csv" "hostile traffic does not change timeseries.csv"
/usr/bin/python3 - "$T/hostile.err" <<'PYEOF' && ok "every kind of hostile packet rejected and counted, by the world and by every agent" || ko "rejection counts"
import re, sys
w, agents = {}, {}
for line in open(sys.argv[1]):
    m = re.match(r"lcm: (world|agent \d+) rejected (\d+) packet\(s\)(.*)", line)
    if not m: continue
    d = w if m.group(1) == "world" else agents.setdefault(m.group(1), {})
    for k, v in re.findall(r"([a-z-]+)=(\d+)", m.group(3)): d[k] = d.get(k, 0) + int(v)
need_w = ["size", "fingerprint", "foreign-run", "wrong-id", "stale-tick", "non-finite", "bad-msg"]
need_a = ["size", "fingerprint", "foreign-run", "wrong-id", "stale-tick", "future-tick", "bad-field", "rejected-input", "bad-ctrl"]
print("     world:", w)
miss = [("world", k) for k in need_w if w.get(k, 0) == 0]
if len(agents) != 6: miss.append(("agents reporting", len(agents)))
for name, d in sorted(agents.items()):
    print("     %s:" % name, d)
    miss += [(name, k) for k in need_a if d.get(k, 0) == 0]
if miss: print("     never counted:", miss)
sys.exit(1 if miss else 0)
PYEOF
"$RP" --log "$T/hostile.lcmlog" --scenario paper-1 --out "$T/hrep" > /dev/null 2> "$T/hrep.err" || { ko "replay of the hostile log"; cat "$T/hrep.err"; }
same "$T/ref2/timeseries.csv" "$T/hrep/timeseries.csv" "adse_replay of the hostile log (hostile packets included): identical"
no_agents_left "$U" "hostile run"

echo "lcm: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
