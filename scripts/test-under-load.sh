#!/bin/sh
# Run the test suite (or named make targets) N times in a row while K CPU hogs keep every core busy.
#   scripts/test-under-load.sh [-n ROUNDS] [-k HOGS] [-l LOGDIR] [TARGET...]
#     -n ROUNDS  how many times to run the targets (default 5)
#     -k HOGS    CPU hogs running for the whole time (default: the number of cores)
#     -l LOGDIR  where each round's output goes (default build/under-load)
#     TARGET...  make targets of one round (default: test), e.g. test-scenario test-lcm
# The hogs are `stress-ng --cpu K` when stress-ng is installed, else K busy shell loops. They are
# started before the first round, any that died is started again before the next round (and said),
# and they are stopped (by their process ids) on exit, Ctrl-C or SIGTERM.
# Prints one line per round (pass/fail, the suite's "adse: N passed, N failed" line, seconds) and
# the totals; exits 0 only if every round passed. Run it from the repository's root.
set -u
rounds=5
hogs=$(nproc 2>/dev/null || echo 2)
logdir=build/under-load
usage() { sed -n '2,12s/^# \{0,1\}//p' "$0" >&2; exit 2; }
while getopts n:k:l:h opt; do
    case $opt in
    n) rounds=$OPTARG ;;
    k) hogs=$OPTARG ;;
    l) logdir=$OPTARG ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
case "$rounds$hogs" in *[!0-9]*) echo "test-under-load: -n and -k take whole numbers" >&2; exit 2 ;; esac
[ "$rounds" -ge 1 ] || { echo "test-under-load: -n must be at least 1" >&2; exit 2; }
[ -f Makefile ] || { echo "test-under-load: run it from the repository's root (no Makefile here)" >&2; exit 2; }
[ $# -gt 0 ] || set -- test
mkdir -p "$logdir" || exit 2

pids=""
stop_hogs() {
    for p in $pids; do kill "$p" 2>/dev/null; done
    for p in $pids; do wait "$p" 2>/dev/null; done
    pids=""
}
trap 'stop_hogs' EXIT
trap 'stop_hogs; trap - EXIT; exit 130' INT
trap 'stop_hogs; trap - EXIT; exit 143' TERM

# start_hogs: the hogs that are not running (all at first; before each round, any that died:
# counted in $restarts, a round is only "under load" if its hogs ran)
restarts=0
start_hogs() {
    alive=""
    for p in $pids; do if kill -0 "$p" 2>/dev/null; then alive="$alive $p"; else restarts=$((restarts + 1)); fi; done
    pids=$alive
    if [ "$stress" = 1 ]; then
        [ -n "$pids" ] || { stress-ng --cpu "$hogs" --quiet & pids=$!; }
        return
    fi
    set -- $pids
    i=$#
    while [ "$i" -lt "$hogs" ]; do
        sh -c 'while :; do :; done' & pids="$pids $!"
        i=$((i + 1))
    done
}
stress=0
if [ "$hogs" -eq 0 ]; then kind="no hogs"
elif command -v stress-ng > /dev/null 2>&1; then stress=1; kind="stress-ng --cpu $hogs"
else kind="$hogs busy shell loop(s)"; fi
[ "$hogs" -eq 0 ] || start_hogs
echo "test-under-load: $rounds round(s) of 'make $*' under $kind; logs in $logdir/"

passed=0; failed=0; r=1
while [ "$r" -le "$rounds" ]; do
    log=$logdir/round-$r.log
    before=$restarts
    [ "$hogs" -eq 0 ] || start_hogs
    [ "$restarts" -eq "$before" ] || echo "  (before round $r: $((restarts - before)) hog(s) had died and were started again)"
    t0=$(date +%s)
    if make "$@" > "$log" 2>&1; then st=0; else st=$?; fi
    dt=$(($(date +%s) - t0))
    line=$(grep -E '^adse: [0-9]+ passed, [0-9]+ failed' "$log" | tail -n 1)
    [ -n "$line" ] || line="(no summary line)"
    if [ "$st" -eq 0 ]; then
        passed=$((passed + 1)); verdict=pass
    else
        failed=$((failed + 1)); verdict="FAIL (exit $st)"
    fi
    echo "round $r/$rounds: $verdict  $line  ${dt} s  load average $(cut -d' ' -f1-3 /proc/loadavg)  $log"
    if [ "$st" -ne 0 ]; then
        # the failing cases: run-tests.sh prints each group's failures in its summary table
        grep -E '^  .* [1-9][0-9]* failed$' "$log" | sed 's/^/    /'
    fi
    r=$((r + 1))
done
stop_hogs
echo "test-under-load: $passed of $rounds round(s) passed, $failed failed (under $kind; $restarts hog restart(s))"
[ "$failed" -eq 0 ]
