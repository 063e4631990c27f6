#!/bin/sh
# Signed LCM (issue 16, host_sim/README.md 'Signed packets'): --key-file errors; a signed run
# byte-identical to an unsigned one; under a hostile sender with a wrong key (every kind of
# lcm_hostile, unsigned and signed, verbatim replays, flipped bits, other channels, unknown
# sender and key ids, valid next ticks and replies, forged aborts) the run ends, everything is
# rejected and counted, and timeseries.csv is byte-identical to the clean signed run; the
# signed log replays with the key and is refused without it. A forged abort that arrives once the
# run is over for the agents (every one reported DONE) is rejected and counted, unsigned or signed:
# exit 0, outputs byte-identical, every agent exits 0.
# Runs in a network namespace of its own (loopback only): no other test's multicast reaches it.
# Needs root (CI runs as root): without it, this test FAILS.
# Usage: test_lcm_auth.sh BIN_DIR SAN_BIN_DIR
set -u
B=${1:?usage: test_lcm_auth.sh BIN_DIR SAN_BIN_DIR}
S=${2:?usage: test_lcm_auth.sh BIN_DIR SAN_BIN_DIR}
HS=$B/host_sim; RP=$B/adse_replay; AG=$B/adse_agent
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
if [ "$(id -u)" -ne 0 ]; then
    ko "network namespaces need root (run make test as root, as CI does)"
    echo "lcm-auth: $pass passed, $fail failed"; exit 1
fi
T=$(mktemp -d)
NS=adse-auth-$$
. "$(dirname "$0")/../support/bg_cleanup.sh" # BG, cleanup and the traps
. "$(dirname "$0")/../support/lcm_clean.sh"  # world_clean
ns_up || { ko "setup of namespace $NS"; echo "lcm-auth: $pass passed, $fail failed"; exit 1; }
X() { ip netns exec "$NS" "$@"; }
U="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
same() { if cmp -s "$1" "$2"; then ok "$3"; else ko "$3 ($(cmp "$1" "$2" 2>&1))"; fi; }
expect() { # expect CODE 'substring of stderr' CMD ARGS...
    code=$1; want=$2; shift 2
    "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$code" ] && grep -qF -- "$want" "$T/err"; then ok "exit $got: $want"
    else ko "exit $got (want $code, stderr should contain '$want'): $*"; sed 's/^/     | /' "$T/err"; fi
}
. "$(dirname "$0")/../support/wait.sh" # wait_for, has_line

umask 077
head -c 16 /dev/urandom > "$T/key"; head -c 16 /dev/urandom > "$T/wrong"
od -An -tx1 -v "$T/key" | tr -d ' \n' > "$T/key.hex"; echo >> "$T/key.hex"

# ---------------------------------------------------------------- --key-file errors (exit 2, nothing run)
RUN="$HS run --scenario paper-1 --duration 1 --transport lcm --out $T/u"
head -c 15 /dev/urandom > "$T/short"
expect 2 "--key-file '$T/short': 15 byte(s); expected the 128-bit key as 16 raw bytes or 32 hex digits" $RUN --key-file "$T/short"
printf 'zz%030d\n' 0 > "$T/nothex"
expect 2 "--key-file '$T/nothex': 33 byte(s); expected" $RUN --key-file "$T/nothex"
cp "$T/key" "$T/open"; chmod 644 "$T/open"
expect 2 "--key-file '$T/open': mode 0644 lets others read it; expected 0600 or 0400" $RUN --key-file "$T/open"
expect 2 "--key-file '$T/missing': cannot open it (No such file or directory)" $RUN --key-file "$T/missing"
ln -s "$T/key" "$T/link"
expect 2 "--key-file '$T/link': cannot open it" $RUN --key-file "$T/link"
expect 2 "--key-file need --transport lcm" "$HS" run --scenario paper-1 --duration 1 --key-file "$T/key" --out "$T/u"
expect 2 "--key-file '$T/short'" "$AG" --id 0 --lcm-url "$U" --scenario paper-1 --key-file "$T/short"
[ -z "$(ls -A "$T/u" 2>/dev/null)" ] && ok "key errors: nothing written" || ko "key errors left: $(ls -A "$T/u")"

# ---------------------------------------------------------------- signing changes no result
X "$HS" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" --lcm-log "$T/p.lcmlog" --out "$T/plain" > /dev/null 2> "$T/plain.err" \
    || { ko "unsigned run"; cat "$T/plain.err"; }
grep -q "warning: LCM packets unsigned (no --key-file)" "$T/plain.err" && ok "an unsigned run says so" || ko "no warning: $(cat "$T/plain.err")"
X "$HS" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" --key-file "$T/key.hex" --out "$T/signed" \
    > /dev/null 2> "$T/signed.err" || { ko "signed run"; cat "$T/signed.err"; }
same "$T/plain/timeseries.csv" "$T/signed/timeseries.csv" "signed run (hex key file): timeseries.csv byte-identical to the unsigned run"
grep -vE '"(wall_s|rtf)"' "$T/plain/summary.json" > "$T/sa"; grep -vE '"(wall_s|rtf)"' "$T/signed/summary.json" > "$T/sb"
same "$T/sa" "$T/sb" "signed run: summary.json identical but for wall_s/rtf"
# nothing rejected but late duplicates of inputs the world sent again (tests/support/lcm_clean.sh)
world_clean "$T/signed.err" && [ "$(grep -c '^lcm: agent [0-5] rejected 0 packet(s)' "$T/signed.err")" -eq 6 ] \
    && ok "clean signed run: nothing rejected (but $WORLD_REJ late duplicates of $WORLD_RESENT inputs sent again)" ||
    ko "clean signed run rejections: $(grep '^lcm:' "$T/signed.err")"

# ---------------------------------------------------------------- hostile sender with a wrong key, ASan+UBSan
X "$S/lcm_hostile" --lcm-url "$U" --max 120 --wrong-key-file "$T/wrong" > "$T/hostile.out" 2>&1 & HP=$!; BG="$BG $HP"
wait_for has_line "$T/hostile.out" "hostile: listening"
X "$S/host_sim" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" --key-file "$T/key" --lcm-log "$T/h.lcmlog" \
    --out "$T/hostile" > /dev/null 2> "$T/hostile.err"; hrc=$?
wait "$HP"; hp=$?
[ "$hrc" -eq 0 ] && ok "signed run under hostile traffic (ASan+UBSan) succeeds" || { ko "hostile run exit $hrc"; cat "$T/hostile.err"; }
[ "$hp" -eq 0 ] && ok "the hostile sender ran to the run's end" || { ko "hostile sender exit $hp"; cat "$T/hostile.out"; }
grep -qE 'ERROR: AddressSanitizer|runtime error' "$T/hostile.err" "$T/hostile.out" && ko "sanitizer report" || ok "no sanitizer report"
same "$T/signed/timeseries.csv" "$T/hostile/timeseries.csv" "forged, replayed and tampered frames do not change timeseries.csv"
/usr/bin/python3 - "$T/hostile.err" "$T/hostile.out" <<'PYEOF' && ok "every kind sent, and rejected and counted by the world and every agent" || ko "hostile counts"
import re, sys
w, agents, sent = {}, {}, {}
resent = 0
for line in open(sys.argv[1]):
    r = re.match(r"lcm: world: \d+ duplicate replies, (\d+) inputs sent again", line)
    if r: resent = int(r.group(1))
    m = re.match(r"lcm: (world|agent \d+) rejected (\d+) packet\(s\)(.*)", line)
    if not m: continue
    d = w if m.group(1) == "world" else agents.setdefault(m.group(1), {})
    for k, v in re.findall(r"([a-z-]+)=(\d+)", m.group(3)): d[k] = d.get(k, 0) + int(v)
for line in open(sys.argv[2]):
    m = re.match(r"hostile: sent (\d+) (\S+)$", line)
    if m: sent[m.group(2)] = int(m.group(1))
print("     sent:", sum(sent.values()), "packets,", len(sent), "kinds; signed-wrong-key-abort:", sent.get("signed-wrong-key-abort"))
print("     world:", w)
miss = [k for k, v in sent.items() if v == 0]
if len(sent) != 30: miss.append(("kinds", len(sent)))
miss += [("world", k) for k in ["unsigned", "bad-tag", "replayed"] if w.get(k, 0) == 0]
if len(agents) != 6: miss.append(("agents reporting", len(agents)))
for name, d in sorted(agents.items()):
    print("     %s:" % name, d)
    miss += [(name, k) for k in ["unsigned", "bad-tag", "replayed", "unknown-sender", "unknown-key"] if d.get(k, 0) == 0]
    # nothing forged gets past the envelope: no reason a decoded packet is rejected for
    miss += [(name, "decoded " + k) for k in ["size", "fingerprint", "foreign-run", "future-tick", "rejected-input", "bad-ctrl"] if d.get(k, 0)]
miss += [("world", "decoded " + k) for k in ["size", "fingerprint", "foreign-run", "wrong-id", "future-tick", "non-finite", "bad-msg"] if w.get(k, 0)]
# a loaded machine: the world sends a tick's input again when no reply came in time, and the
# agent's second reply then arrives after the tick moved on (stale-tick; test_lcm.sh allows the same)
if w.get("stale-tick", 0) > resent: miss.append(("world", "decoded stale-tick %d > %d inputs sent again" % (w["stale-tick"], resent)))
if miss: print("     missing or unexpected:", miss)
sys.exit(1 if miss else 0)
PYEOF
# the signed log: replayed with the key, identical; without it, refused
"$RP" --log "$T/h.lcmlog" --scenario paper-1 --key-file "$T/key" --out "$T/hrep" > /dev/null 2> "$T/hrep.err" || { ko "replay of the signed hostile log"; cat "$T/hrep.err"; }
same "$T/signed/timeseries.csv" "$T/hrep/timeseries.csv" "adse_replay --key-file of the signed hostile log: identical"
expect 2 "its packets are signed (lcm_auth.h): give the run's --key-file" "$RP" --log "$T/h.lcmlog" --scenario paper-1 --out "$T/u2"
"$RP" --log "$T/h.lcmlog" --scenario paper-1 --key-file "$T/wrong" --out "$T/u3" > /dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && [ ! -e "$T/u3/timeseries.csv" ] && ok "replay with the wrong key: exit 2, nothing written" || ko "replay with the wrong key: exit $rc"

# the signed log as CSV files: with the key, the same rows as the unsigned run's log (the hostile
# sender's packets listed in events.csv by why they were rejected, in no other file); without the key,
# or a key for an unsigned log, refused
L2C=$B/adse_lcmlog2csv
"$L2C" "$T/p.lcmlog" "$T/pcsv" 2> "$T/pcsv.err" || { ko "adse_lcmlog2csv of the unsigned log"; cat "$T/pcsv.err"; }
"$L2C" --key-file "$T/key" "$T/h.lcmlog" "$T/hcsv" 2> "$T/hcsv.err" || { ko "adse_lcmlog2csv --key-file of the signed log"; cat "$T/hcsv.err"; }
/usr/bin/python3 - "$T/pcsv" "$T/hcsv" <<'PYEOF' && ok "adse_lcmlog2csv --key-file of the signed hostile log: the unsigned run's inputs, outputs and world rows; forgeries listed as rejected" || ko "adse_lcmlog2csv of the signed log"
import csv, sys, collections
def rows(d, f):
    # run_id differs between runs; a tick's packet sent again under load is the same row twice
    out = {}
    for r in csv.DictReader(open("%s/%s" % (d, f))):
        r.pop("run_id"); out[(r["tick"], r.get("agent", ""))] = r
    return out
bad = []
for f in ["inputs.csv", "outputs.csv", "world.csv"]:
    a, b = rows(sys.argv[1], f), rows(sys.argv[2], f)
    if not a or a != b:
        diff = sorted(set(a) ^ set(b))[:4] + [k for k in a if k in b and a[k] != b[k]][:4]
        bad.append("%s: %d rows vs %d, first differences %s" % (f, len(a), len(b), diff))
ev = collections.Counter(r["decoded_as"] for r in csv.DictReader(open(sys.argv[2] + "/events.csv")))
rej = sum(ev[k] for k in ["unsigned", "bad-tag", "replayed", "unknown-sender", "unknown-key"])
print("     signed log: %d events, %d rejected (%s)" % (sum(ev.values()), rej, dict(ev)))
if rej == 0: bad.append("no rejected packet listed")
if bad: print("     ", bad)
sys.exit(1 if bad else 0)
PYEOF
expect 2 "its packets are signed (lcm_auth.h): give the run's --key-file" "$L2C" "$T/h.lcmlog" "$T/u4"
expect 2 "is not signed: --key-file is for a signed log" "$L2C" --key-file "$T/key" "$T/p.lcmlog" "$T/u5"
[ ! -e "$T/u4" ] && [ ! -e "$T/u5" ] && ok "adse_lcmlog2csv refusals: nothing written" || ko "adse_lcmlog2csv refusals left files"

# ---------------------------------------------------------------- a forged abort after the run ended
# Issue 16: "one forged abort packet kills a run, even after it finished" (before: an agent took
# STOP with last tick -1 after its DONE, exited 1, and the world failed the finished run with
# "agent N did not exit cleanly after STOP"; now agent_proc.c honours it only before DONE).
# lcm_hostile --late-abort sends one abort valid in every field (this run's id, ADSE_CTRL) once every
# agent has reported DONE on ADSE_STATUS_<i>; the agents linger to answer a repeated STOP and count
# it as they leave (their own "adse_agent I: rejected" line; at least one must have seen it, or
# nothing was tried). Unsigned run: bad-ctrl (decoded, not a STOP of this run where it is); signed
# run: unsigned and bad-tag (the wrong key), before anything is decoded.
late_abort() { # late_abort NAME CLEAN_RUN_DIR 'what each agent rejected' [KEY WRONG_KEY]: the run signed with KEY
    la=$1; lref=$2; lwhy=$3; lkey=${4:-}; lwrong=${5:-}
    X "$S/lcm_hostile" --lcm-url "$U" --max 60 --late-abort ${lwrong:+--wrong-key-file "$lwrong"} > "$T/$la.hout" 2>&1 & HP=$!; BG="$BG $HP"
    wait_for has_line "$T/$la.hout" "hostile: listening"
    X "$HS" run --scenario paper-1 --duration 2 --transport lcm --lcm-url "$U" ${lkey:+--key-file "$lkey"} --lcm-log "$T/$la.lcmlog" \
        --out "$T/$la" > /dev/null 2> "$T/$la.err"; lrc=$?
    wait "$HP"; hp=$?
    sed -n 's/^hostile: late abort: /     /p' "$T/$la.hout"
    [ "$lrc" -eq 0 ] && [ "$hp" -eq 0 ] && ! grep -qE "aborted the run|did not exit cleanly" "$T/$la.err" \
        && ok "$la: a forged abort after every agent's DONE: exit 0, every agent exited 0" \
        || { ko "$la: run exit $lrc, hostile sender exit $hp"; grep -vE '^(lcm: agent|adse_agent)' "$T/$la.err" | sed 's/^/     | /'; cat "$T/$la.hout"; }
    same "$lref/timeseries.csv" "$T/$la/timeseries.csv" "$la: timeseries.csv byte-identical to the clean run"
    grep -vE '"(wall_s|rtf)"' "$lref/summary.json" > "$T/sa"; grep -vE '"(wall_s|rtf)"' "$T/$la/summary.json" > "$T/sb" 2>/dev/null
    same "$T/sa" "$T/sb" "$la: summary.json identical but for wall_s/rtf"
    grep -E "^adse_agent [0-5]: rejected " "$T/$la.err" > "$T/$la.rej"
    seen=$(grep -cF "rejected $lwhy in " "$T/$la.rej") # (0 packet(s): an agent that answered a repeated input, left first)
    other=$(grep -vF "rejected $lwhy in " "$T/$la.rej" | grep -vcF "rejected 0 packet(s) in ")
    [ "$seen" -ge 1 ] && [ "$other" -eq 0 ] && ok "$la: the late abort rejected and counted ('$lwhy') by $seen of 6 agents, nothing else rejected" \
        || { ko "$la: agents counting '$lwhy': $seen, other rejections: $other"; grep -E '^adse_agent' "$T/$la.err" | sed 's/^/     | /'; }
    "$RP" --log "$T/$la.lcmlog" --scenario paper-1 ${lkey:+--key-file "$lkey"} --out "$T/$la.rep" > /dev/null 2> "$T/$la.rep.err" \
        || { ko "$la: adse_replay of its log"; cat "$T/$la.rep.err"; }
    same "$lref/timeseries.csv" "$T/$la.rep/timeseries.csv" "$la: adse_replay of its log (the forged abort in it): identical"
}
late_abort late-unsigned "$T/plain" "1 packet(s) bad-ctrl=1"
late_abort late-signed "$T/signed" "2 packet(s) unsigned=1 bad-tag=1" "$T/key" "$T/wrong"

echo "lcm-auth: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
