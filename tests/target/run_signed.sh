#!/bin/sh
# Signed replays (make test-target): the firmware loop with message
# authentication on (replay_hal.h, adse_replay_hal_auth) against the same
# stream unsigned, on the host replay runner and on a QEMU image.
#   run_signed.sh "QEMU CMD" IMAGE.elf REPLAY_HOST FAULT_STREAM WORKDIR STREAM
# Checks:
#   - signed == unsigned: the output streams byte-identical, and the frames the
#     loop sent (verified and stripped by the replay HAL) the same bytes (digest)
#     when they are whole messages; radio frames (ADSE_LOOP_FRAME_MTU) within the
#     MTU both ways (signed, the envelope inside it: other items per frame); no
#     frame rejected, none sent unverifiable
#   - faults of the signed link in records [FROM, FROM + N): each kind dropped
#     and counted under its reason, one count per frame of the window, and the
#     run's outputs equal to the unsigned run without those frames (fault_stream
#     drop-rx), or to the clean run when nothing may be lost (replay, reboot)
#   - a neighbour that reboots into the same session is rejected from then on
#     (why adse_hal_boot_session exists)
#   - the same tamper fault counted alike under QEMU
# Prints "N passed, N failed" and the cmocka-style totals scripts/run-tests.sh reads.
set -u
qemu=$1; elf=$2; rh=$3; fs=$4; dir=$5; in=$6
FROM=1000; N=10
mkdir -p "$dir"
pass=0; failn=0
ok() { pass=$((pass + 1)); echo "ok: $*"; }
bad() { failn=$((failn + 1)); echo "FAIL: $*"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
# field NAME FILE: the value after "NAME " on the replay_host signing line
field() { sed -n "s/^replay_host: signing .* $1 \([0-9a-f]*\).*/\1/p" "$2"; }
sig() { sed -n 's/^replay_host: signing \([01]\).*/\1/p' "$1"; }
rx() { sed -n 's/^replay_host: .* rx \([0-9]*\) .*/\1/p' "$1"; }
host() { # host NAME [AUTH]
    "$rh" "$in" "$dir/$1.adro" ${2:+"$2"} > "$dir/$1.txt" 2>&1 || { cat "$dir/$1.txt"; return 1; }
}
fw() { sed -n "s/^adse-fw: $1 \([0-9]*\)\$/\1/p" "$2"; }
target() { # target NAME [AUTH]
    timeout 600 $qemu -icount shift=0,sleep=off -kernel "$elf" -append "$in $dir/$1.adro ${2:-}" > "$dir/$1.txt" 2>&1 ||
        { cat "$dir/$1.txt"; return 1; }
}

# ---- signed == unsigned, host
if host u && host s signed; then
    check "host: unsigned replay has signing off" '[ "$(sig "$dir/u.txt")" = 0 ]'
    check "host: signed replay has signing on" '[ "$(sig "$dir/s.txt")" = 1 ]'
    check "host: signed output stream byte-identical to unsigned" 'cmp "$dir/u.adro" "$dir/s.adro"'
    mtu=$(field frame-mtu "$dir/s.txt")
    if [ "${mtu:-0}" = 0 ]; then # whole messages: the envelope around the same bytes
        check "host: frames sent, verified and stripped, equal to the unsigned frames (digest)" \
            '[ -n "$(field tx-digest "$dir/s.txt")" ] && [ "$(field tx-digest "$dir/s.txt")" = "$(field tx-digest "$dir/u.txt")" ]'
    else # radio frames (ADSE_LOOP_FRAME_MTU): the envelope inside the MTU, so fewer items per frame
        check "host: every frame on the air within the $mtu-byte MTU, signed ($(field tx-max "$dir/s.txt") B) and unsigned ($(field tx-max "$dir/u.txt") B)" \
            '[ "$(field tx-max "$dir/s.txt")" -le "$mtu" ] && [ "$(field tx-max "$dir/u.txt")" -le "$mtu" ] && [ "$(field tx-max "$dir/s.txt")" -gt 17 ]'
    fi
    check "host: every frame sent verified ($(field tx-verified "$dir/s.txt")), none bad" \
        '[ "$(field tx-bad "$dir/s.txt")" = 0 ] && [ "$(field tx-verified "$dir/s.txt")" -gt 0 ]'
    for r in unsigned bad-tag replayed unknown; do
        check "host: clean signed run rejects no frame as $r" '[ "$(field $r "$dir/s.txt")" = 0 ]'
    done
else
    bad "replay_host failed on $in"
fi

# ---- faults of the signed link, host
"$fs" apply "$in" "$dir/drop.adri" drop-rx $FROM $N > /dev/null || bad "fault_stream apply drop-rx failed"
"$rh" "$dir/drop.adri" "$dir/drop.adro" > "$dir/drop.txt" 2>&1 || bad "replay_host failed on the drop-rx stream"
win=$(($(rx "$dir/u.txt") - $(rx "$dir/drop.txt")))
check "the window [$FROM, $((FROM + N))) holds frames ($win)" '[ "$win" -gt 0 ]'
for spec in tamper:bad-tag:drop forged:bad-tag:drop unsigned:unsigned:drop sender:unknown:drop replay:replayed:u \
    reboot:none:u; do
    kind=${spec%%:*}; rest=${spec#*:}; reason=${rest%%:*}; ref=${rest#*:}
    if ! host "f-$kind" "signed:$kind:$FROM:$N"; then bad "replay_host signed:$kind failed"; continue; fi
    want=$win; [ "$reason" = none ] && want=0
    for r in unsigned bad-tag replayed unknown; do
        n=$(field $r "$dir/f-$kind.txt"); w=0; [ "$r" = "$reason" ] && w=$want
        check "host $kind: $n frames rejected as $r, expected $w" '[ "$n" = "$w" ]'
    done
    check "host $kind: outputs equal to the unsigned run's $ref (but the loop counters)" \
        '"$fs" same "$dir/$ref.adro" "$dir/f-$kind.adro" > /dev/null'
done
check "host tamper: the outputs differ from the clean run (the check can fail)" \
    '! "$fs" same "$dir/u.adro" "$dir/f-tamper.adro" > /dev/null 2>&1'
if host f-same "signed:reboot-same:$FROM:$N"; then
    n=$(field replayed "$dir/f-same.txt")
    check "host reboot-same: every frame from $FROM on rejected as replayed ($n of $(($(rx "$dir/u.txt") / 2)) or more)" \
        '[ "$n" -ge $(($(rx "$dir/u.txt") / 2 - win)) ]'
else
    bad "replay_host signed:reboot-same failed"
fi

# ---- QEMU: signed == unsigned, and one fault
if target tu && target ts signed && target tt "signed:tamper:$FROM:$N"; then
    check "QEMU: signing off unsigned, on signed" '[ "$(fw signing "$dir/tu.txt")" = 0 ] && [ "$(fw signing "$dir/ts.txt")" = 1 ]'
    check "QEMU: signed output stream byte-identical to unsigned" 'cmp "$dir/tu.adro" "$dir/ts.adro"'
    if [ "${mtu:-0}" = 0 ]; then
        check "QEMU: frames sent, verified and stripped, equal to the unsigned frames (digest)" \
            '[ -n "$(fw tx_digest "$dir/ts.txt")" ] && [ "$(fw tx_digest "$dir/ts.txt")" = "$(fw tx_digest "$dir/tu.txt")" ]'
    else
        check "QEMU: every frame on the air within the $mtu-byte MTU, signed ($(fw tx_max "$dir/ts.txt") B) and unsigned ($(fw tx_max "$dir/tu.txt") B)" \
            '[ "$(fw tx_max "$dir/ts.txt")" -le "$mtu" ] && [ "$(fw tx_max "$dir/tu.txt")" -le "$mtu" ] && [ "$(fw tx_max "$dir/ts.txt")" -gt 17 ]'
    fi
    check "QEMU: none sent unverifiable, none received rejected" \
        '[ "$(fw tx_bad "$dir/ts.txt")$(fw rx_unsigned "$dir/ts.txt")$(fw rx_bad_tag "$dir/ts.txt")$(fw rx_replayed "$dir/ts.txt")$(fw rx_unknown "$dir/ts.txt")" = 00000 ]'
    check "QEMU tamper: $(fw rx_bad_tag "$dir/tt.txt") frames rejected as bad-tag, expected $win" \
        '[ "$(fw rx_bad_tag "$dir/tt.txt")" = "$win" ]'
    check "QEMU tamper: the run's outputs differ from the clean signed run's" '! cmp -s "$dir/ts.adro" "$dir/tt.adro"'
else
    bad "QEMU image failed (see $dir/t*.txt)"
fi
echo "$pass passed, $failn failed"
# the lines scripts/run-tests.sh counts (cmocka's)
echo "[  PASSED  ] $pass test(s)."
[ "$failn" -eq 0 ] || echo "[  FAILED  ] $failn test(s), listed below:"
[ "$failn" -eq 0 ]
