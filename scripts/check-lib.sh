#!/bin/sh
# lib/ purity gate: allowed includes only, no allocation/I/O/clock calls,
# no allocator symbols in either libadse.a, cppcheck and clang-tidy clean.
set -u
B=${1:-build}
fail=0
say() { printf '%s\n' "$*"; }

bad_inc=$(grep -rhoE '#include[[:space:]]*<[^>]+>' lib/include lib/src | sed 's/#include[[:space:]]*//' | sort -u \
          | grep -vE '^<(math|stdint|stdbool|stddef|string)\.h>$' || true)
if [ -n "$bad_inc" ]; then say "check-lib: lib/ includes headers outside <math.h> <stdint.h> <stdbool.h> <stddef.h> <string.h>:"; say "$bad_inc"; fail=1; fi

# code only: comments are stripped by the preprocessor first (-fpreprocessed keeps macros unexpanded)
bad_call=$(for f in lib/src/*.c lib/include/adse/*.h; do
    gcc -fpreprocessed -dD -E -P "$f" 2>/dev/null \
      | grep -nE '\b(malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|puts|fopen|time|clock|clock_gettime|gettimeofday|rand|srand|exit|abort)[[:space:]]*\(' \
      | sed "s|^|$f: |"
done)
if [ -n "$bad_call" ]; then say "check-lib: lib/ allocates, prints, reads a clock or exits:"; say "$bad_call"; fail=1; fi

bad_static=$(grep -rnE '^[[:space:]]*static[[:space:]]+([a-z_0-9]+[[:space:]]+)*[a-z_0-9]+[[:space:]]+[a-z_0-9\[\]]+[[:space:]]*(=|;)' lib/src | grep -v 'const' || true)
if [ -n "$bad_static" ]; then say "check-lib: mutable static data in lib/:"; say "$bad_static"; fail=1; fi

for a in "$B/host/libadse.a" "$B/m4f/libadse.a"; do
    nmtool=nm; case "$a" in *m4f*) nmtool=arm-none-eabi-nm;; esac
    syms=$($nmtool -u "$a" 2>/dev/null | awk '{print $NF}' | grep -E '^(malloc|calloc|realloc|free|_malloc_r|_free_r|_calloc_r|_realloc_r|printf|puts|fopen|time|clock_gettime)$' | sort -u || true)
    if [ -n "$syms" ]; then say "check-lib: $a references forbidden symbols: $syms"; fail=1; fi
    say "check-lib: $a: undefined symbols: $($nmtool -u "$a" | awk '{print $NF}' | sort -u | tr '\n' ' ')"
done

say "check-lib: cppcheck"
if ! cppcheck --quiet --error-exitcode=1 --enable=warning,performance,portability --std=c99 \
        --inline-suppr --suppress=missingIncludeSystem -Ilib/include lib/src; then
    say "check-lib: cppcheck found problems"; fail=1
fi

say "check-lib: clang-tidy"
ct=$(command -v clang-tidy || command -v clang-tidy-14 || true)
if [ -z "$ct" ]; then say "check-lib: clang-tidy not found"; fail=1; else
    for f in lib/src/*.c; do
        if ! "$ct" --quiet --warnings-as-errors='*' \
             --checks='-*,clang-analyzer-*,bugprone-*,-bugprone-easily-swappable-parameters,cert-flp30-c,cert-err34-c,misc-redundant-expression,readability-misleading-indentation' \
             "$f" -- -std=c99 -Ilib/include >"$B/clang-tidy.log" 2>&1; then
            cat "$B/clang-tidy.log"; say "check-lib: clang-tidy found problems in $f"; fail=1
        fi
    done
fi

[ "$fail" -eq 0 ] && say "check-lib: OK"
exit "$fail"
