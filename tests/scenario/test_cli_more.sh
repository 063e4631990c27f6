# test_cli_more.sh - sourced by test_cli.sh (its HS, T, expect, pass, fail):
# version, run --help, show, the status line, progress, interrupts, make run.

# check NAME CONDITION...: one test from a shell condition
check() {
    name=$1; shift
    if "$@"; then pass=$((pass + 1)); echo "ok   $name"; else fail=$((fail + 1)); echo "FAIL $name"; fi
}
BIN=$(dirname "$HS")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
VER=$(sed -n 's/^VERSION := //p' "$ROOT/Makefile")

# --version on every program, the Makefile's VERSION
for p in host_sim adse_agent adse_replay adse_lcmlog2csv bench_fleet; do
    check "$p --version prints '$p $VER'" test "$("$BIN/$p" --version 2>&1)" = "$p $VER"
done
check "host_sim run --version" test "$("$HS" run --version 2>&1)" = "host_sim $VER"

# run --help: exit 0, the options of run on stdout
"$HS" run --help > "$T/rhelp" 2>&1; rc=$?
check "run --help exits 0 and lists --quiet, --progress, --transport" \
    sh -c "[ $rc -eq 0 ] && grep -q -- '--quiet' '$T/rhelp' && grep -q -- '--progress S' '$T/rhelp' && grep -q -- '--transport' '$T/rhelp'"

# show: shortest round-trip numbers, every parameter with its value, and it runs as the built-in does
check "show: no long decimal expansions (0.1, not 0.10000000000000001)" \
    sh -c "! grep -Eq '[0-9]\.[0-9]{8,}|e\+' '$T/good.json'"
# (but the two that follow the camera, equal to it here: host_sim/README.md, "Scenario documents")
"$HS" params | awk '{print $1}' | grep -vx -e n_agents -e motion -e tick_us \
    -e bearing_sigma_rad -e camera_fov_half_angle_rad > "$T/keys"
missing=$(/usr/bin/python3 -c "
import json; d=json.load(open('$T/good.json'))['params']
print(' '.join(k for k in open('$T/keys').read().split() if k not in d))")
check "show lists every parameter with its value (missing: ${missing:-none})" test -z "$missing"
"$HS" show paper-4 > "$T/p4.json"
"$HS" run --scenario paper-4 --duration 0.3 --quiet --out "$T/s1" > /dev/null 2>&1
"$HS" run --scenario-file "$T/p4.json" --duration 0.3 --quiet --out "$T/s2" > /dev/null 2>&1
check "show paper-4, run as a file: the same timeseries and trajectories as the built-in" \
    sh -c "cmp -s '$T/s1/timeseries.csv' '$T/s2/timeseries.csv' && cmp -s '$T/s1/trajectories.csv' '$T/s2/trajectories.csv'"

# the status line: "never" without a number
check "status line says 't_conv_s never,' (no 'never 0.000')" \
    sh -c "grep -q 't_conv_s never,' '$T/o3.out' && ! grep -q 'never 0' '$T/o3.out'"

# progress: plain lines off a terminal (--progress S), none with --quiet, one redrawn line on a terminal
"$HS" run --scenario paper-1 --duration 1 --progress 0.01 --out "$T/p1" > "$T/p1.out" 2> "$T/p1.err"
check "progress lines on stderr, stdout only the result line" \
    sh -c "grep -q 'host_sim: paper-1 t = .* / 1.0 s' '$T/p1.err' && [ \$(wc -l < '$T/p1.out') -eq 1 ]"
"$HS" run --scenario paper-1 --duration 1 --progress 0.01 --quiet --out "$T/p2" > /dev/null 2> "$T/p2.err"
check "--quiet: nothing on stderr" test ! -s "$T/p2.err"
if command -v script > /dev/null 2>&1; then
    script -qec "'$HS' run --scenario paper-1 --duration 1 --progress 0.01 --out '$T/p3'" /dev/null > "$T/p3.tty" 2>&1
    check "on a terminal: the line is redrawn in place (CR, erase to end of line)" \
        sh -c "grep -q \"\$(printf '\\r')host_sim: paper-1 t = \" '$T/p3.tty' && grep -q \"\$(printf '\\033')\\[K\" '$T/p3.tty'"
fi

# SIGTERM / SIGINT: no partial or hidden temporary file, a message, 128 + signal
interrupt() {
    sig=$1; code=$2; d="$T/int_$sig"
    "$HS" run --scenario paper-1 --duration 600 --progress 0.02 --out "$d" > /dev/null 2> "$d.err" &
    pid=$!
    n=0
    while ! grep -q ' t = ' "$d.err" 2>/dev/null && [ $n -lt 200000 ]; do n=$((n + 1)); done
    kill -"$sig" "$pid"; wait "$pid"; rc=$?
    check "SIG$sig mid-run: exit $code (got $rc), '$(tail -n 1 "$d.err" | cut -c1-60)...', nothing left in the folder" \
        sh -c "[ $rc -eq $code ] && grep -q 'by SIG$sig: no output written, its temporary files in $d removed' '$d.err' && [ -z \"\$(ls -A '$d')\" ]"
}
interrupt TERM 143
interrupt INT 130

# make run builds every program the READMEs tell you to run
if [ -f "$ROOT/Makefile" ]; then
    deps=$(make -C "$ROOT" -pn run 2>/dev/null | sed -n 's/^run: //p' | head -n 1)
    for b in $(grep -oh 'build/bin/[a-z_0-9]*' "$ROOT"/README.md "$ROOT"/*/README.md | sort -u); do
        check "make run builds $b" sh -c "echo ' $deps ' | grep -q ' $b '"
    done
fi
