#!/bin/sh
# LCM logs that lie (issue 16): adse_replay and adse_lcmlog2csv read logs with a
# bounded reader (host_sim/lcm/lcmlog.c) and check the integrity record that
# host_sim --lcm-log ends every log with. Every corrupt, cut, foreign or forged
# input exits 2 with its reason (file, offset, field) and leaves no output and
# no .tmp file; hostile channel names are quoted in events.csv (RFC 4180).
# The corrupt inputs are also read by the ASan+UBSan builds.
# Before this reader (liblcm 1.3.1's lcm_eventlog), the 2^31-1 data length
# segfaulted both programs and the flipped bit replayed with exit 0.
# Usage: test_logs.sh BIN_DIR SAN_BIN_DIR
set -u
B=${1:?usage: test_logs.sh BIN_DIR SAN_BIN_DIR}
S=${2:?usage: test_logs.sh BIN_DIR SAN_BIN_DIR}
HERE=$(dirname "$0")
ED="/usr/bin/python3 $HERE/lcmlog_edit.py"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
# expect CODE 'substring of stderr' CMD ARGS...
expect() {
    code=$1; want=$2; shift 2
    "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$code" ] && grep -qF -- "$want" "$T/err"; then ok "exit $got ($want): $*"
    else ko "exit $got (want $code, stderr should contain '$want'): $*"; sed 's/^/     | /' "$T/err"; fi
    if grep -qE 'ERROR: AddressSanitizer|runtime error' "$T/err"; then ko "sanitizer report: $*"; fi
}
# nothing_left DIR WHAT: DIR does not exist or is empty (no CSV, no .tmp)
nothing_left() {
    if [ -z "$(ls -A "$1" 2>/dev/null)" ]; then ok "$2: nothing written, no .tmp left"
    else ko "$2 left: $(ls -A "$1")"; fi
}
# bad LOG 'reason': both programs (and their sanitizer builds) refuse LOG with exit 2 and the reason
bad() {
    n_bad=$((${n_bad:-0} + 1))
    for bin in "$B" "$S"; do
        expect 2 "$2" "$bin/adse_replay" --log "$1" --scenario paper-1 --out "$T/rp$n_bad"
        nothing_left "$T/rp$n_bad" "adse_replay $(basename "$bin")"
        expect 2 "$2" "$bin/adse_lcmlog2csv" "$1" "$T/csv$n_bad"
        nothing_left "$T/csv$n_bad" "adse_lcmlog2csv $(basename "$bin")"
    done
}

# ---------------------------------------------------------------- a real log, 0.2 s
U="udpm://239.255.76.67:$((60000 + $$ % 5000))?ttl=0&recv_buf_size=4194304"
"$B/host_sim" run --scenario paper-1 --duration 0.2 --transport lcm --lcm-url "$U" --lcm-log "$T/run.lcmlog" \
    --out "$T/live" > /dev/null 2> "$T/live.err" || { ko "the LCM run that records the log"; cat "$T/live.err"; }
$ED events "$T/run.lcmlog" > "$T/events" || ko "the log is not a sequence of LCM events"
tail -1 "$T/events" | grep -q ' ADSE_LOG_DIGEST 32$' && ok "the log ends with its integrity record" \
    || ko "last event: $(tail -1 "$T/events")"
expect 0 "replay:" "$S/adse_replay" --log "$T/run.lcmlog" --scenario paper-1 --out "$T/rep"
cmp -s "$T/live/timeseries.csv" "$T/rep/timeseries.csv" && ok "replay (ASan+UBSan) of the good log: identical" \
    || ko "replay differs from the live run"
"$S/adse_lcmlog2csv" "$T/run.lcmlog" "$T/csv" 2> "$T/err" && [ ! -s "$T/err" ] && ok "lcmlog2csv of the good log: exit 0, silent" \
    || ko "lcmlog2csv of the good log: $(cat "$T/err")"
n_ev=$(($(wc -l < "$T/events") - 1)); n_csv=$(($(wc -l < "$T/csv/events.csv") - 1))
[ "$n_ev" -eq "$n_csv" ] && ok "events.csv: all $n_ev events, the record not among them" || ko "events.csv rows $n_csv, log events $n_ev"

# ---------------------------------------------------------------- lengths that lie
mid=$(($(wc -l < "$T/events") / 2))
$ED set32 "$T/run.lcmlog" "$T/huge.lcmlog" "$mid" datalen 0x7fffffff
bad "$T/huge.lcmlog" "data length 2147483647 (the most this reader takes is 1048576)"
$ED set32 "$T/run.lcmlog" "$T/huge0.lcmlog" 0 datalen 0xffffffff
bad "$T/huge0.lcmlog" "offset 24: data length 4294967295"
$ED set32 "$T/run.lcmlog" "$T/chan.lcmlog" "$mid" chanlen 257
bad "$T/chan.lcmlog" "channel length 257 (want 1 to 256)"
$ED set32 "$T/run.lcmlog" "$T/chan0.lcmlog" 3 chanlen 0
bad "$T/chan0.lcmlog" "channel length 0 (want 1 to 256)"

# ---------------------------------------------------------------- cut short
size=$(wc -c < "$T/run.lcmlog")
$ED cut "$T/run.lcmlog" "$T/cut.lcmlog" $((size / 2))
bad "$T/cut.lcmlog" "a log cut short"
$ED cut "$T/run.lcmlog" "$T/cut_hdr.lcmlog" 20
bad "$T/cut_hdr.lcmlog" "offset 0: the file ends inside the event header (20 of 28 bytes)"
$ED strip "$T/run.lcmlog" "$T/norec.lcmlog"
bad "$T/norec.lcmlog" "the file ends without its integrity record (ADSE_LOG_DIGEST)"
# ... which --unverified accepts (a log of lcm-logger has no record), as the same CSV
expect 0 "no integrity record (ADSE_LOG_DIGEST): not verified" "$B/adse_lcmlog2csv" --unverified "$T/norec.lcmlog" "$T/unv"
cmp -s "$T/csv/events.csv" "$T/unv/events.csv" && cmp -s "$T/csv/outputs.csv" "$T/unv/outputs.csv" \
    && ok "--unverified: the same CSV files" || ko "--unverified CSV differs"

# ---------------------------------------------------------------- not logs at all
: > "$T/empty.lcmlog"
bad "$T/empty.lcmlog" "offset 0: empty file: not an LCM log"
"$B/host_sim" show paper-1 > "$T/scenario.json"
bad "$T/scenario.json" "offset 0: sync word 7b0a2020, want eda1da01 (not an LCM log)"
bad "$B/host_sim" "offset 0: sync word 7f454c46, want eda1da01 (not an LCM log)"
bad "$T" "read error"
expect 2 "cannot open it" "$B/adse_lcmlog2csv" "$T/missing.lcmlog" "$T/u"
nothing_left "$T/u" "missing log"

# ---------------------------------------------------------------- flipped bits: detected, not replayed
# an input's payload (a bearing or a message), an event number, a timestamp
in_at=$(awk '$2 == "ADSE_IN_3" { print $1; exit }' "$T/events")
$ED flip "$T/run.lcmlog" "$T/flip_data.lcmlog" $((in_at + 28 + 9 + 200)) 3
bad "$T/flip_data.lcmlog" "the log was changed after it was written"
$ED flip "$T/run.lcmlog" "$T/flip_num.lcmlog" $((in_at + 11)) 0
bad "$T/flip_num.lcmlog" "the log was changed after it was written"
$ED flip "$T/run.lcmlog" "$T/flip_time.lcmlog" $((in_at + 19)) 7
bad "$T/flip_time.lcmlog" "the log was changed after it was written"
rec_at=$(tail -1 "$T/events" | cut -d' ' -f1)
$ED flip "$T/run.lcmlog" "$T/flip_rec.lcmlog" $((size - 1)) 0
bad "$T/flip_rec.lcmlog" "offset $rec_at: integrity record: "
cat "$T/run.lcmlog" "$T/run.lcmlog" > "$T/twice.lcmlog"
bad "$T/twice.lcmlog" "data after the integrity record (it must end the file)"
{ cat "$T/run.lcmlog"; printf 'x'; } > "$T/trail.lcmlog"
bad "$T/trail.lcmlog" "data after the integrity record"

# ---------------------------------------------------------------- hostile channel names
$ED write "$T/names.lcmlog" 'a,b' 00 'q"uote"' 0101 'line\nbreak' '' 'cr\rx' 02 'plain' 03
"$S/adse_lcmlog2csv" "$T/names.lcmlog" "$T/names" 2> "$T/err" && ok "hostile channel names: exit 0" \
    || { ko "hostile channel names: exit $?"; cat "$T/err"; }
/usr/bin/python3 - "$T/names/events.csv" <<'PYEOF' && ok "events.csv quotes them (RFC 4180): 5 fields a row, names exact" \
    || ko "events.csv does not quote hostile channel names"
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
want = ["a,b", 'q"uote"', "line\nbreak", "cr\rx", "plain"]
got = [r[2] for r in rows[1:]]
print("     channels read back:", got)
sys.exit(0 if rows[0][2] == "channel" and all(len(r) == 5 for r in rows) and got == want else 1)
PYEOF
$ED write "$T/nul.lcmlog" 'bad\x00name' 00
bad "$T/nul.lcmlog" "offset 28: a NUL byte in the channel name"
# a record that is not the log's own (a packet posing as one, mid-file)
$ED write "$T/rec_only.lcmlog"
$ED strip "$T/names.lcmlog" "$T/names_body.lcmlog"
cat "$T/names_body.lcmlog" "$T/rec_only.lcmlog" > "$T/forged.lcmlog"
bad "$T/forged.lcmlog" "integrity record: 0 events, 0 bytes"

echo "logs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
