#!/bin/sh
# Run test binaries, tally them, and print one closing line.
#   run-tests.sh GROUP BIN...   run each binary (cmocka or any program: exit 0 = pass)
#   run-tests.sh summary [RC]   print the totals of every group run so far; RC, make's
#       exit status: non-zero with no failed test means something that is no test
#       (a build) failed, and the summary says so and fails
#   run-tests.sh cmd NAME -- COMMAND ARGS...   run one command as a test; its
#       counts come from a closing 'N passed, N failed' line, else its exit code
# Results accumulate in build/test-results (one line per binary).
set -u
R=${ADSE_TEST_RESULTS:-build/test-results}
mkdir -p "$(dirname "$R")"
if [ "${1:-}" = "summary" ]; then
    [ -f "$R" ] || { echo "no tests were run" >&2; exit 1; }
    p=$(awk '{p+=$2} END {print p+0}' "$R"); f=$(awk '{f+=$3} END {print f+0}' "$R")
    echo "== test summary (by test case) =="
    awk '{printf "  %-60s %4d passed %4d failed\n", $1, $2, $3}' "$R"
    rc=${2:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        echo "adse: $p passed, $f failed; make failed outside the tests (a build error: grep the log for '***')"
    else
        echo "adse: $p passed, $f failed"
    fi
    rm -f "$R"
    [ "$f" -eq 0 ] && [ "$p" -gt 0 ] && [ "$rc" -eq 0 ]
    exit $?
fi
if [ "${1:-}" = "cmd" ]; then
    name=$2; shift 3
    log=build/$(echo "$name" | tr '/ ' '__').log
    echo "== [$name] $*"
    if "$@" >"$log" 2>&1; then st=0; else st=$?; fi
    cat "$log"
    line=$(grep -E '[0-9]+ passed, [0-9]+ failed' "$log" | tail -n 1)
    # python unittest: "Ran N tests" + "OK" / "FAILED (failures=F, errors=E)"
    if [ -z "$line" ] && grep -qE '^Ran [0-9]+ test' "$log"; then
        np=$(sed -n 's/^Ran \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
        nf=$(grep -oE '(failures|errors)=[0-9]+' "$log" | awk -F= '{s+=$2} END {print s+0}')
        np=$((np - nf))
    elif [ -n "$line" ]; then
        np=$(echo "$line" | sed 's/.*\b\([0-9][0-9]*\) passed.*/\1/')
        nf=$(echo "$line" | sed 's/.* \([0-9][0-9]*\) failed.*/\1/')
    else
        if [ "$st" -eq 0 ]; then np=1; nf=0; else np=0; nf=1; fi
    fi
    if [ "$st" -ne 0 ] && [ "$nf" -eq 0 ]; then nf=1; fi
    echo "$name $np $nf" >> "$R"
    exit "$st"
fi
group=$1; shift
rc=0
for bin in "$@"; do
    log=$bin.log
    echo "== [$group] $bin"
    if "$bin" >"$log" 2>&1; then st=0; else st=$?; fi
    cat "$log"
    # cmocka prints "[  PASSED  ] N test(s)." and "[  FAILED  ] N test(s), listed below:"
    np=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
    nf=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
    [ -n "$np" ] || { if [ "$st" -eq 0 ]; then np=1; else np=0; fi; }
    [ -n "$nf" ] || { if [ "$st" -eq 0 ]; then nf=0; else nf=1; fi; }
    if [ "$st" -ne 0 ] && [ "$nf" -eq 0 ]; then nf=1; fi
    echo "$bin $np $nf" >> "$R"
    [ "$st" -eq 0 ] || rc=1
done
exit $rc
