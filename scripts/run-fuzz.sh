#!/bin/sh
# Run the libFuzzer targets (mk/fuzz.mk): for each, replay its committed corpus
# tests/fuzz/corpus/<t>/ (every input must pass), then fuzz it SECONDS from that
# corpus. New inputs go to FUZZ_DIR/corpus/<t>/ (the committed corpus is never
# written), a crashing input to FUZZ_DIR/crash-<t>-*. Prints the executions per
# target and closes with 'fuzz: N passed, N failed'.
#   scripts/run-fuzz.sh FUZZ_DIR SECONDS TARGET...
set -u
D=${1:?usage: run-fuzz.sh FUZZ_DIR SECONDS TARGET...}; SECS=${2:?}; shift 2
pass=0; fail=0
for t in "$@"; do
    bin=$D/bin/fuzz_$t; seeds=tests/fuzz/corpus/$t; work=$D/corpus/$t; log=$D/fuzz_$t.log
    mkdir -p "$work"
    n_seeds=$(find "$seeds" -type f 2>/dev/null | wc -l)
    if "$bin" -runs=0 "$seeds" > "$log.replay" 2>&1; then pass=$((pass + 1)); echo "ok   $t: the $n_seeds committed inputs replay"
    else fail=$((fail + 1)); echo "FAIL $t: replaying the committed corpus"; tail -30 "$log.replay"; fi
    # inputs that once broke a contract (tests/fuzz/known/<t>-*): regressions
    for k in tests/fuzz/known/"$t"-*; do
        [ -f "$k" ] || continue
        if "$bin" "$k" > "$log.known" 2>&1; then pass=$((pass + 1)); echo "ok   $t: $(basename "$k") holds"
        else fail=$((fail + 1)); echo "FAIL $t: $(basename "$k")"; tail -20 "$log.known"; fi
    done
    # FUZZ_RUNS (environment): that many executions instead of SECONDS (the full run, tests/fuzz/README.md)
    if [ -n "${FUZZ_RUNS:-}" ]; then limit="-runs=$FUZZ_RUNS"; how="$FUZZ_RUNS runs"; else limit="-max_total_time=$SECS"; how="$SECS s"; fi
    if "$bin" "$limit" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="$D/crash-$t-" "$work" "$seeds" > "$log" 2>&1; then st=ok; else st=FAIL; fi
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    if [ "$st" = ok ]; then pass=$((pass + 1)); echo "ok   $t: $how, ${execs:-?} executions (${rate:-?}/s), no crash"
    else fail=$((fail + 1)); echo "FAIL $t: crash or sanitizer report after ${execs:-?} executions (input: $D/crash-$t-*)"
        grep -E 'ERROR|runtime error|contract broken|SUMMARY|^    #[0-9]' "$log" | head -30; fi
done
echo "fuzz: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
