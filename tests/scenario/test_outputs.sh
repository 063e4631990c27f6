#!/bin/sh
# Outputs that cannot be lost or redirected (issue 16; host_sim/README.md, "Outputs"), for every
# program that writes: host_sim run, adse_replay, adse_lcmlog2csv. Each case below failed before
# (unique exclusive temporaries, the folder lock, checked names and paths, the signal cleanup, the
# --lcm-log checks and size warning); where it says "before:" it says how.
# No guessed times: a run is signalled once it is seen writing (its progress line, its temporary
# files), a lock is held by the test itself (flock(1)), and every wait polls a condition.
# Usage: test_outputs.sh BIN_DIR
set -u
B=$(cd "${1:?usage: test_outputs.sh BIN_DIR}" && pwd)
HS=$B/host_sim
RP=$B/adse_replay
L2C=$B/adse_lcmlog2csv
T=$(mktemp -d)
FIFO_PID=""
trap 'exec 3>&- 2>/dev/null; rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
# check 'what' CMD...: CMD exits 0
check() { what=$1; shift; if "$@"; then ok "$what"; else ko "$what"; fi; }
# expect CODE 'substring of stderr' CMD ARGS...
expect() {
    code=$1; want=$2; shift 2
    "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$code" ] && grep -qF -- "$want" "$T/err"; then ok "exit $got ($want)"
    else ko "exit $got (want $code, stderr should contain '$want'): $(echo "$*" | cut -c1-160)"; sed 's/^/     | /' "$T/err" | cut -c1-300 | head -5; fi
}
. "$(dirname "$0")/../support/wait.sh" # wait_for, has_line
has_tmp() { ls -A "$1" 2>/dev/null | grep -q '\.tmp$'; }
no_tmp() { ! has_tmp "$1"; }
same_files() { for f in timeseries.csv trajectories.csv summary.json; do cmp -s "$1/$f" "$2/$f" || return 1; done; }
U="udpm://239.255.76.67:$((55000 + $$ % 5000))?ttl=0&recv_buf_size=4194304"
agents_gone() { ! pgrep -f -- "--lcm-url $U" > /dev/null 2>&1; }
echo precious > "$T/victim"
victim_ok() { [ "$(cat "$T/victim")" = precious ]; }
# fifo_log: $T/fifo holds the first 60,000 bytes of the clean log and stays open for writing (fd 3):
# a program reading it stalls after them, its temporaries made; stalled DIR ERR CMD...: CMD runs in the
# background (pid P, stderr in ERR) until DIR holds a temporary file (fails if it never does)
fifo_log() { exec 3>&-; rm -f "$T/fifo"; mkfifo "$T/fifo"; exec 3<> "$T/fifo"; head -c 60000 "$T/clean.lcmlog" >&3; }
stalled() { d=$1; e=$2; shift 2; "$@" > /dev/null 2> "$e" & P=$!; wait_for has_tmp "$d"; }
# tmp_names DIR N: DIR holds N temporaries, each named in full: .NAME.<pid>.<16 hex>.tmp
tmp_names() {
    [ "$(ls -A "$1" | grep -c '\.tmp$')" -eq "$2" ] &&
        ! ls -A "$1" | grep '\.tmp$' | grep -qvE '^\.[a-z0-9_]+\.(csv|json|lcmlog)\.[0-9]+\.[0-9a-f]{16}\.tmp$'
}

# a log (0.2 s over LCM) for the programs that read one
"$HS" run --scenario paper-1 --duration 0.2 --transport lcm --lcm-url "$U" --lcm-log "$T/clean.lcmlog" --out "$T/cl" \
    > /dev/null 2>&1 || ko "the LCM run that records a log"

# ---------------------------------------------------------------- a second run is refused (the folder's lock)
"$HS" run --scenario paper-1 --duration 0.2 --out "$T/c" > /dev/null 2>&1 || ko "reference run"
cp -r "$T/c" "$T/c_ref"
# before: both ran, sharing one temporary name: one exited 0 while the other's cleanup deleted its timeseries.csv
expect 2 "in use by another process" flock "$T/c/.adse.lock" "$HS" run --scenario paper-1 --duration 0.2 --out "$T/c"
check "a run refused by the lock changes nothing in the folder" same_files "$T/c" "$T/c_ref"
check "... and leaves no temporary file" no_tmp "$T/c"
"$HS" run --scenario paper-1 --duration 600 --progress 0.02 --out "$T/c" > /dev/null 2> "$T/long.err" &
LONG=$!
wait_for has_line "$T/long.err" ' t = ' || ko "the long run never started"
expect 2 "in use by the run of pid $LONG" "$HS" run --scenario paper-1 --duration 0.2 --out "$T/c"
# ---------------------------------------------------------------- SIGTERM / SIGINT mid-run
kill -TERM "$LONG"; wait "$LONG"; rc=$?
check "SIGTERM mid-run: exit 143 (got $rc)" [ "$rc" -eq 143 ]
check "SIGTERM: the earlier run's outputs in the folder untouched" same_files "$T/c" "$T/c_ref"
check "SIGTERM: no temporary file or lock left ($(ls -A "$T/c" | tr '\n' ' '))" \
    sh -c "[ \"\$(ls -A '$T/c' | tr '\n' ' ')\" = 'summary.json timeseries.csv trajectories.csv ' ]"
check "SIGTERM: the message says so" grep -q 'by SIGTERM: no output written' "$T/long.err"
# its own stderr file: waiting on the previous run's (which has a progress line already) would
# signal the new process before it installed its handlers, while it still ignores SIGINT as a
# background job of sh (seen once under load: exit 0 after the whole run)
"$HS" run --scenario paper-1 --duration 600 --progress 0.02 --record-agent 2 --out "$T/c" > /dev/null 2> "$T/long2.err" &
LONG=$!
wait_for has_line "$T/long2.err" ' t = ' || ko "the long run never started"
kill -INT "$LONG"; kill -INT "$LONG" 2> /dev/null; wait "$LONG"; rc=$?
check "SIGINT (twice) mid-run with --record-agent: exit 130 (got $rc), outputs untouched, nothing left" \
    sh -c "[ $rc -eq 130 ] && [ \"\$(ls -A '$T/c' | tr '\n' ' ')\" = 'summary.json timeseries.csv trajectories.csv ' ]"
check "SIGINT: the earlier outputs byte-identical" same_files "$T/c" "$T/c_ref"
# over LCM with a log: the agents are stopped too, no log and no temporary log left
"$HS" run --scenario paper-1 --duration 600 --progress 0.02 --transport lcm --lcm-url "$U" --lcm-log "$T/int.lcmlog" \
    --out "$T/lcmint" > /dev/null 2> "$T/lcm.err" &
LONG=$!
wait_for has_line "$T/lcm.err" ' t = ' || ko "the LCM run never started"
kill -TERM "$LONG"; wait "$LONG"; rc=$?
check "LCM run with --lcm-log, SIGTERM: exit 143 (got $rc), no log, no temporary file" \
    sh -c "[ $rc -eq 143 ] && [ -z \"\$(ls -A '$T/lcmint')\" ] && ! ls -A '$T' | grep -q 'int\\.lcmlog'"
check "LCM run, SIGTERM: its agents are gone" wait_for agents_gone

# ---------------------------------------------------------------- planted symbolic links
# before: the temporary names were fixed and opened through links: the link's target was overwritten
mkdir -p "$T/s" "$T/csv_s"
for n in .timeseries.csv.tmp .trajectories.csv.tmp .summary.json.tmp .replay_agent_0.adri.tmp; do
    ln -s "$T/victim" "$T/s/$n"
done
ln -s "$T/victim" "$T/s.lcmlog.tmp"
"$HS" run --scenario paper-1 --duration 0.2 --record-agent 0 --transport lcm --lcm-url "$U" --lcm-log "$T/s.lcmlog" \
    --out "$T/s" > /dev/null 2> "$T/s.err"; rc=$?
check "links planted at every temporary name a run used: exit 0 (got $rc), their target untouched" \
    sh -c "[ $rc -eq 0 ] && [ \"\$(cat '$T/victim')\" = precious ]"
check "... the outputs are regular files, the log too" \
    sh -c "[ -f '$T/s/timeseries.csv' ] && [ ! -L '$T/s/timeseries.csv' ] && [ -f '$T/s/replay_agent_0.adri' ] && [ -f '$T/s.lcmlog' ] && [ ! -L '$T/s.lcmlog' ]"
for n in .events.csv.tmp .inputs.csv.tmp .outputs.csv.tmp .world.csv.tmp; do ln -s "$T/victim" "$T/csv_s/$n"; done
"$L2C" "$T/s.lcmlog" "$T/csv_s" > /dev/null 2>&1; rc=$?
check "adse_lcmlog2csv with links at its temporary names: exit 0 (got $rc), target untouched" \
    sh -c "[ $rc -eq 0 ] && [ \"\$(cat '$T/victim')\" = precious ] && [ -s '$T/csv_s/events.csv' ]"
expect 2 "in use by another process" flock "$T/c/.adse.lock" "$L2C" "$T/clean.lcmlog" "$T/c"
expect 2 "in use by another process" flock "$T/c/.adse.lock" "$RP" --log "$T/clean.lcmlog" --scenario paper-1 --out "$T/c"
check "adse_lcmlog2csv and adse_replay refused by the lock: the folder unchanged" same_files "$T/c" "$T/c_ref"
check "... and no CSV of the log in it" [ ! -e "$T/c/events.csv" ]
mkdir -p "$T/lk"; ln -s "$T/victim" "$T/lk/.adse.lock"
expect 2 "a symbolic link is there" "$HS" run --scenario paper-1 --duration 0.2 --out "$T/lk"
check "a link at the lock's name: refused, its target untouched" victim_ok

# ---------------------------------------------------------------- names and paths
# before: the name went into out/NAME as is: "../../../../x" wrote outside out/
mkdir -p "$T/w/a/b"
for name in '../../../../x' 'a/b' '..' '.hidden' '-rf' 'sp ace'; do
    "$HS" show paper-1 | sed "s#\"name\": \"paper-1\"#\"name\": \"$name\"#" > "$T/w/a/b/bad.json"
    expect 2 "expected 1 to 63 of A-Z a-z 0-9 . _ -" sh -c "cd '$T/w/a/b' && exec '$HS' run --scenario-file bad.json --duration 0.2"
done
# adse_replay's default out/NAME too
"$HS" show paper-1 | sed 's#"name": "paper-1"#"name": "../../../../x"#' > "$T/w/a/b/bad.json"
expect 2 "expected 1 to 63 of A-Z a-z 0-9 . _ -" sh -c "cd '$T/w/a/b' && exec '$RP' --log '$T/clean.lcmlog' --scenario-file bad.json"
check "traversal names: nothing written outside out/ (no $T/x), nor in out/" \
    sh -c "[ ! -e '$T/x' ] && [ ! -e '$T/w/a/b/out' ]"
"$HS" show paper-1 | sed 's#"name": "paper-1"#"name": "my_run-2.b"#' > "$T/w/good.json"
(cd "$T/w" && "$HS" run --scenario-file good.json --duration 0.2 > /dev/null 2>&1)
check "a safe name: out/my_run-2.b" [ -s "$T/w/out/my_run-2.b/timeseries.csv" ]
# before: an --out of ~4,090 characters ran (adse_lcmlog2csv: exit 0, files named "worl", "even"...)
# (long: 3,840 to 4,040 characters, a folder; of_len N: a path of N characters in it, not made)
long="$T/L"; while [ ${#long} -lt 3840 ]; do long="$long/$(printf '%0200d' 0)"; done
mkdir -p "$long"
of_len() { printf '%s/%0*d' "$long" $(($1 - ${#long} - 1)) 0; }
# none_made PATH...: none of them exists, and no file anywhere under $T/L (no truncated name)
none_made() { for p in "$@"; do [ ! -e "$p" ] || return 1; done; [ -z "$(find "$T/L" -type f)" ]; }
deep=$(of_len 4090)
expect 2 "the most is" "$HS" run --scenario paper-1 --duration 0.2 --out "$deep"
check "overlong --out: nothing created" none_made "$deep"
expect 2 "the most is" "$L2C" "$T/clean.lcmlog" "$deep"
check "adse_lcmlog2csv, overlong DIR: no file (no truncated name)" none_made "$deep"
expect 2 "the most is" "$RP" --log "$T/clean.lcmlog" --scenario paper-1 --out "$deep"
check "adse_replay, overlong --out: nothing created (no truncated name)" none_made "$deep"
check "... refused before the log is read (no 'events read')" sh -c "! grep -q 'events read' '$T/err'"
# the final names fit but not their temporaries beside them (DIR/.NAME.<pid>.<16 hex>.tmp, 30 characters
# more): a path of DIR/NAME may have 4,063 (PATH_MAX - 1 - 32). Before: these ran, exit 0, and their
# temporaries were cut short (".timeseries.csv.", ".trajectories.cs", ".events.csv.", ".x.lcmlog.7480.2")
expect 2 "the most is 4063" "$HS" run --scenario paper-1 --duration 0.2 --out "$(of_len 4047)"
expect 2 "the most is 4063" "$RP" --log "$T/clean.lcmlog" --scenario paper-1 --out "$(of_len 4047)"
expect 2 "the most is 4063" "$L2C" "$T/clean.lcmlog" "$(of_len 4052)"
expect 2 "the most is 4063" "$HS" run --scenario paper-1 --duration 0.2 --transport lcm --lcm-url "$U" \
    --lcm-log "$(of_len 4064)" --out "$T/lg"
check "... the --lcm-log refused before the run (no agent started, no --out made)" \
    sh -c "! grep -q 'lcm: world' '$T/err' && [ ! -e '$T/lg' ]"
check "paths 1 character too long for their temporaries: nothing created" none_made "$(of_len 4047)" "$(of_len 4052)" "$(of_len 4064)"
# the longest accepted: DIR of 4,046 (DIR/trajectories.csv: 4,063) and 4,051 for adse_lcmlog2csv
# (DIR/outputs.csv), an --lcm-log of 4,063: run, their temporaries named in full
fifo_log
stalled "$(of_len 4046)" "$T/rp_l.err" "$RP" --log "$T/fifo" --scenario paper-1 --out "$(of_len 4046)" || ko "adse_replay at 4,046 never started"
check "adse_replay, the longest --out (4,046 characters): 3 temporaries named in full" tmp_names "$(of_len 4046)" 3
kill -INT "$P"; wait "$P"; rc=$?
check "... SIGINT: exit 130 (got $rc), nothing left" sh -c "[ $rc -eq 130 ] && [ -z \"\$(ls -A '$(of_len 4046)')\" ]"
fifo_log
stalled "$(of_len 4051)" "$T/l2c_l.err" "$L2C" --unverified "$T/fifo" "$(of_len 4051)" || ko "adse_lcmlog2csv at 4,051 never started"
check "adse_lcmlog2csv, the longest DIR (4,051 characters): 4 temporaries named in full" tmp_names "$(of_len 4051)" 4
kill -TERM "$P"; wait "$P"; rc=$?
check "... SIGTERM: exit 143 (got $rc), the folder it made removed" sh -c "[ $rc -eq 143 ] && [ ! -e '$(of_len 4051)' ]"
exec 3>&-
lg="$(of_len 4056).lcmlog" # 4,063 characters
no_log_l() { ! ls -A "$long" | grep -q 'lcmlog'; }
"$HS" run --scenario paper-1 --duration 600 --progress 0.02 --transport lcm --lcm-url "$U" --lcm-log "$lg" \
    --out "$T/lg" > /dev/null 2> "$T/lg.err" &
LONG=$!
wait_for has_line "$T/lg.err" ' t = ' || ko "the LCM run with the longest --lcm-log never started"
check "the longest --lcm-log (4,063 characters): its temporary named in full" tmp_names "$long" 1
kill -TERM "$LONG"; wait "$LONG"; rc=$?
check "... SIGTERM: exit 143 (got $rc)" [ "$rc" -eq 143 ]
check "... no log, no temporary left" no_log_l
expect 2 "NAME_MAX" "$HS" run --scenario paper-1 --duration 0.2 --out "$T/$(printf '%0256d' 0)"
expect 2 "less room for the temporary name" "$HS" run --scenario paper-1 --duration 0.2 --transport lcm \
    --lcm-url "$U" --lcm-log "$T/$(printf '%0240d' 0)" --out "$T/nm"

# ---------------------------------------------------------------- every output path checked before the run
# before: an --lcm-log naming a folder failed after the whole run and discarded its results
expect 2 "is a folder, expected a file name" "$HS" run --scenario paper-1 --duration 20 --transport lcm --lcm-url "$U" \
    --lcm-log "$T/c" --out "$T/ld"
check "--lcm-log a folder: refused before the run (no agent started, no output, no folder made)" \
    sh -c "! grep -q 'lcm: world' '$T/err' && [ ! -e '$T/ld' ]"
expect 2 "does not exist" "$HS" run --scenario paper-1 --duration 0.2 --transport lcm --lcm-url "$U" \
    --lcm-log "$T/nowhere/x.lcmlog" --out "$T/ld"
expect 2 "not a folder" "$HS" run --scenario paper-1 --duration 0.2 --out "$T/victim"
check "--out a file: the file untouched" victim_ok
expect 2 "not a folder" "$L2C" "$T/clean.lcmlog" "$T/victim"
# ... before the log is read through: over a FIFO that stalls after 60,000 bytes, a bad output folder
# is refused at once (timeout: a bound if it waited for the rest, 124)
fifo_log
expect 2 "--out '$T/victim': not a folder" timeout 30 "$RP" --log "$T/fifo" --scenario paper-1 --out "$T/victim"
expect 2 "'$T/victim': not a folder" timeout 30 "$L2C" --unverified "$T/fifo" "$T/victim"
exec 3>&-
check "... the file given as the folder untouched" victim_ok

# ---------------------------------------------------------------- the size warning, before the log is written
# before: a 3,600 s LCM run would write ~52 GB of log without a word
"$HS" run --scenario paper-1 --duration 3600 --progress 0.02 --transport lcm --lcm-url "$U" --lcm-log "$T/big.lcmlog" \
    --out "$T/big" > /dev/null 2> "$T/big.err" &
LONG=$!
wait_for has_line "$T/big.err" ' t = ' || ko "the 3600 s LCM run never started"
kill -TERM "$LONG"; wait "$LONG"
sed -n 's/^host_sim: warning: //p' "$T/big.err" | sed 's/^/     /'
gib=$(sed -n 's/.*will be about \([0-9.]*\) GiB.*/\1/p' "$T/big.err")
check "3600 s over LCM: a warning with the projected size (${gib:-none} GiB, want 45 to 55) before the run" \
    sh -c "[ -n '$gib' ] && awk 'BEGIN { exit !($gib >= 45 && $gib <= 55) }'"
check "... no log left of the interrupted run" sh -c "! ls -A '$T' | grep -q 'big\\.lcmlog'"
"$HS" run --scenario paper-1 --duration 0.2 --transport lcm --lcm-url "$U" --lcm-log "$T/w.lcmlog" --lcm-log-warn 1 \
    --out "$T/wl" > /dev/null 2> "$T/w.err"
proj=$(sed -n 's/.*MiB (\([0-9]*\) bytes.*/\1/p' "$T/w.err"); real=$(wc -c < "$T/w.lcmlog")
# the projection leaves out what a loaded machine adds: inputs the world sent again (no reply in
# time) and the late duplicate replies, each at most one tick input (< 5000 B: 14 messages of 299 B)
extra=$(sed -n 's/^lcm: world: \([0-9]*\) duplicate replies, \([0-9]*\) inputs sent again.*/\1 \2/p' "$T/w.err" | awk '{print $1 + $2}')
check "--lcm-log-warn 1: warned; projected ${proj:-?} bytes, written $real (within 2% + ${extra:-?} resent events)" \
    sh -c "[ -n '$proj' ] && [ -n '$extra' ] && awk 'BEGIN { d = $proj - $real; if (d < 0) d = -d; exit !(d <= 0.02 * $real + 5000 * $extra) }'"
# (before: any "warning" matched, and the unsigned-packets warning of every unsigned LCM run is one)
check "a 0.2 s log under the default 1 GiB: no size warning" sh -c "! grep -q 'will be about' '$T/s.err'"

# ---------------------------------------------------------------- two runs given one --lcm-log
# before: every run's log went to NAME.tmp, opened with truncation: two runs given one --lcm-log
# wrote into one file, and the one that ended last found its temporary renamed away. Now each run
# has its own (.NAME.PID.RANDOM.tmp, created exclusively), renamed into place as it ends. What a user
# can rely on, whichever run ends first: NAME is then one run's whole log (adse_lcmlog2csv verifies
# it, with the event count that run reported; a run that succeeded replays from it to its own
# timeseries.csv), no temporary is left, and each run exits 0 with its outputs, or non-zero with its
# error and no output. Each run has an LCM URL of its own. To be sure the two overlap, run A is held
# with its temporary log open (--wait-agents: until agents started by hand say READY) while run B
# runs from start to end; then A ends (its agents come), is interrupted, or fails. Last, both at once.
LG="$T/lg"; mkdir -p "$LG"; SAME="$LG/same.lcmlog"
UA="udpm://239.255.76.67:$((50000 + $$ % 5000))?ttl=0&recv_buf_size=4194304"
UB="udpm://239.255.76.67:$((45000 + $$ % 5000))?ttl=0&recv_buf_size=4194304"
only_log() { [ "$(ls -A "$LG")" = same.lcmlog ]; }
# log_of NAME: $SAME is the whole log of run NAME (its stderr $T/NAME.err, its --out $T/NAME)
log_of() {
    rm -rf "$T/lc" "$T/lr"
    "$L2C" "$SAME" "$T/lc" > /dev/null 2>&1 || return 1
    ev=$(sed -n 's/^lcm: world: .*, \([0-9]*\) events logged$/\1/p' "$T/$1.err")
    [ "$(($(wc -l < "$T/lc/events.csv") - 1))" = "${ev:-none}" ] || return 1
    [ ! -e "$T/$1/timeseries.csv" ] && return 0
    "$RP" --log "$SAME" --scenario paper-1 --out "$T/lr" > /dev/null 2>&1 && cmp -s "$T/lr/timeseries.csv" "$T/$1/timeseries.csv"
}
# run_ends NAME RC: exit 0 and its outputs (no temporary), or its error and nothing in its folder
run_ends() {
    if [ "$2" -eq 0 ]; then [ -s "$T/$1/timeseries.csv" ] && no_tmp "$T/$1"
    else grep -q '^host_sim: ' "$T/$1.err" && [ -z "$(ls -A "$T/$1" 2>/dev/null)" ]; fi
}
# settled 'what' A RC_A B RC_B: the guarantee above
settled() {
    who=""; if log_of "$2"; then who=$2; elif log_of "$4"; then who=$4; fi
    if [ -n "$who" ] && only_log && run_ends "$2" "$3" && run_ends "$4" "$5"; then
        ok "$1: exit $3 and $5; same.lcmlog is run $who's whole log ($ev events, verified), no temporary left"
    else
        ko "$1: exit $3 and $5; same.lcmlog is ${who:-no run}'s log; in its folder: $(ls -A "$LG" | tr '\n' ' ')"
        grep -hE '^host_sim: (paper-1: |the run failed)' "$T/$2.err" "$T/$4.err" | sed 's/^/     | /'
    fi
}
lrun() { # (lrun NAME DURATION URL [OPTION...]): host_sim run over LCM with --lcm-log $SAME, in a subshell it replaces
    n=$1; d=$2; u=$3; shift 3
    exec "$HS" run --scenario paper-1 --duration "$d" --transport lcm --lcm-url "$u" --lcm-log "$SAME" --out "$T/$n" "$@" > /dev/null 2> "$T/$n.err"
}
hold() { # hold NAME: run NAME (0.4 s on UA) started, waiting for its agents, once its temporary log exists
    (lrun "$1" 0.4 "$UA" --wait-agents --agent-timeout 60) &
    HELD=$! # host_sim's pid
    wait_for has_tmp "$LG" || ko "run $1 never created its temporary log"
}
agents() { # agents SEED: the held run's 6 agents, agent 5 with SEED (1: the run's); their exit codes in ARC
    AP=""; for i in 0 1 2 3 4 5; do
        "$B/adse_agent" --id $i --lcm-url "$UA" --scenario paper-1 --seed "$([ $i = 5 ] && echo "$1" || echo 1)" --wait 30 2> /dev/null &
        AP="$AP $!"
    done
}
agents_end() { ARC=""; for p in $AP; do wait "$p" 2> /dev/null; ARC="$ARC$?"; done; }
hold a1
(lrun b1 0.6 "$UB"); rb=$?
if [ $rb -eq 0 ] && log_of b1 && has_tmp "$LG"; then ok "run B (0.6 s) from start to end while run A (0.4 s) holds its temporary log: exit 0, B's whole log in place, A's temporary there still"
else ko "run B while A holds its temporary log: exit $rb; in the log's folder: $(ls -A "$LG" | tr '\n' ' ')"; fi
agents 1; wait "$HELD"; ra=$?; agents_end
# (B exited 0 with its log in place; A, ending later, replaces it: nothing locks an --lcm-log)
settled "then A's agents come (they exit $ARC) and A ends last" a1 "$ra" b1 "$rb"
# (A a long run of its own agents here, interrupted once it steps; a signal during the wait for READY:
# test_faults.sh)
(lrun a2 600 "$UA" --progress 0.02) & HELD=$!
wait_for has_tmp "$LG" || ko "run a2 never created its temporary log"
(lrun b2 0.6 "$UB"); rb=$?
wait_for has_line "$T/a2.err" ' t = ' || ko "run a2 never stepped"
kill -TERM "$HELD"; wait "$HELD"; ra=$?
check "A (600 s) running while B ran from start to end, then interrupted: exit 143 (got $ra)" [ "$ra" -eq 143 ]
settled "A running while B ran, then A interrupted" a2 "$ra" b2 "$rb"
hold a3
(lrun b3 0.6 "$UB"); rb=$?
agents 7; wait "$HELD"; ra=$?
for p in $AP; do kill "$p" 2> /dev/null; done; agents_end # (those the world's abort did not reach wait for a HELLO)
check "A with a mismatched agent: exit 1 (got $ra), the error names it, the log said kept for inspection" \
    sh -c "[ $ra -eq 1 ] && grep -q 'agent 5 runs another configuration' '$T/a3.err' && grep -qF 'its LCM log is kept for inspection: $SAME' '$T/a3.err'"
# a failed run's log never replaces a file (before: A's 31-38 events replaced B's whole log)
kept=$(sed -n 's/^host_sim: the run failed; its LCM log is kept for inspection: //p' "$T/a3.err")
if [ "$kept" = "$SAME.failed-$HELD" ] && log_of b3 && "$L2C" "$kept" "$T/kept_csv" > /dev/null 2> "$T/kept.err"; then
    ok "A failed after B placed its log: B's whole log stays at same.lcmlog, A's beside it (same.lcmlog.failed-PID, verified)"
else
    ko "A failed after B placed its log: kept at '${kept:-nowhere}'; same.lcmlog $(log_of b3 && echo is || echo is not) B's log; $(head -c 200 "$T/kept.err")"
fi
rm -f "$kept"
settled "A held while B ran, then A fails" a3 "$ra" b3 "$rb"
for k in 1 2; do # the shorter run on UA, then on UB
    (lrun c$k "0.$((2 + 2 * k))" "$UA") & PA=$!
    (lrun d$k "0.$((8 - 2 * k))" "$UB"); rd=$?
    wait "$PA"; rc=$?
    settled "both started at once (0.$((2 + 2 * k)) s and 0.$((8 - 2 * k)) s)" c$k "$rc" d$k "$rd"
done

# ---------------------------------------------------------------- interrupted while reading a log (a FIFO that stalls)
# before: adse_lcmlog2csv had no handler (its .tmp files stayed), adse_replay took the interrupted
# read for a cut log (exit 2)
fifo_log
stalled "$T/csv_i" "$T/l2c.err" "$L2C" --unverified "$T/fifo" "$T/csv_i" || ko "adse_lcmlog2csv never started writing"
kill -TERM "$P"; wait "$P"; rc=$?
check "adse_lcmlog2csv, SIGTERM mid-log: exit 143 (got $rc), no .tmp, the folder it made removed" \
    sh -c "[ $rc -eq 143 ] && [ ! -e '$T/csv_i' ]"
fifo_log
stalled "$T/rp_i" "$T/rp.err" "$RP" --log "$T/fifo" --scenario paper-1 --out "$T/rp_i" || ko "adse_replay never created its outputs"
kill -INT "$P"; wait "$P"; rc=$?
check "adse_replay, SIGINT while it reads the log: exit 130 (got $rc), no .tmp, no lock" \
    sh -c "[ $rc -eq 130 ] && [ -z \"\$(ls -A '$T/rp_i')\" ]"
exec 3>&-

echo "outputs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
