#!/bin/sh
# On-target test driver (make test-target): one input stream through a QEMU
# image (mps2-an386, or the stm32f405 replay image on netduinoplus2) and through
# the host replay runner, then compare_replay.
#   run_replay.sh "QEMU CMD" IMAGE.elf REPLAY_HOST MAKE_STREAM COMPARE WORKDIR [STREAM]
# Without STREAM a synthetic stream is generated with MAKE_STREAM.
set -u
qemu=$1; elf=$2; rhost=$3; mks=$4; cmp=$5; dir=$6; stream=${7:-}
mkdir -p "$dir"
fail() { echo "target_replay: $*"; echo "0 passed, 1 failed"; exit 1; }
if [ -n "$stream" ]; then
    in=$stream; kind=recorded
else
    in=$dir/in.adri; kind=synthetic
    "$mks" "$in" || fail "make_stream failed"
fi
rm -f "$dir/target.adro" "$dir/host.adro"
# -icount: deterministic and fast (idle time is skipped with sleep=off).
timeout 600 $qemu -icount shift=0,sleep=off -kernel "$elf" -append "$in $dir/target.adro" > "$dir/qemu.txt" 2>&1
rc=$?
cat "$dir/qemu.txt"
[ $rc -eq 0 ] || fail "QEMU image exited with $rc"
# The board's time base: SysTick must count at the board's nominal rate per virtual
# nanosecond (= instruction under -icount shift=0), within 0.1 %. This also proves
# that the console works (the figures come through it).
cal=$(sed -n 's/^adse-fw: calib_counts_per_400000_insn \([0-9]*\).*/\1/p' "$dir/qemu.txt")
exp=$(sed -n 's/^adse-fw: calib_expected \([0-9]*\).*/\1/p' "$dir/qemu.txt")
[ -n "$cal" ] && [ -n "$exp" ] || fail "$dir/qemu.txt: no calib_counts_per_400000_insn / calib_expected line (console?)"
[ $((cal > exp ? cal - exp : exp - cal)) -le $((exp / 1000)) ] ||
    fail "$dir/qemu.txt: SysTick counted $cal per 400000 instructions, expected $exp (the board's clock rate)"
"$rhost" "$in" "$dir/host.adro" || fail "replay_host failed"
if [ "$kind" = synthetic ]; then
    exec "$cmp" "$dir/target.adro" "$dir/host.adro" "$in" synthetic
else
    exec "$cmp" "$dir/target.adro" "$dir/host.adro" "$in"
fi
