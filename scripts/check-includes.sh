#!/bin/sh
# Include-graph gate: the layer arrows of the target structure.
#   lib/       includes only lib/ and <math.h> <stdint.h> <stdbool.h> <stddef.h> <string.h>
#              <float.h> <limits.h>
#   codec/     includes neither host_sim/ nor firmware/
#   host_sim/  includes nothing from firmware/, firmware/ nothing from host_sim/
#   and nothing outside tests/ includes tests/.
# A quoted include is resolved as the compiler does first (the including file's directory);
# failing that, against every file of the tree whose path ends in the included name, which covers
# any -I directory the mk files may pass (stricter than the mk files: a name the includer's own
# component does not hold, held by a forbidden one, is a violation). Headers lcm-gen writes into
# build/ belong to the component holding their .lcm (package P; struct S -> P_S.h).
#   scripts/check-includes.sh [DIR]     check the tree at DIR (default: the repository)
#   scripts/check-includes.sh --self-test   plant violations in a copy and assert each is caught
#                                           (SELFTEST_VERBOSE=1: show what each plant reported)
set -u
ALLOWED_LIB_SYS='math.h stdint.h stdbool.h stddef.h string.h float.h limits.h'
COMPS='lib codec host_sim firmware tests'

# the headers lcm-gen writes, as "G component name" lines
gen_headers() {
    for l in $(find $COMPS -type f -name '*.lcm' 2>/dev/null | LC_ALL=C sort); do
        pkg=$(sed -n 's/^[[:space:]]*package[[:space:]]*\([A-Za-z0-9_]*\)[[:space:]]*;.*/\1/p' "$l" | head -n 1)
        for s in $(sed -n 's/^[[:space:]]*struct[[:space:]]*\([A-Za-z0-9_]*\).*/\1/p' "$l"); do
            echo "G ${l%%/*} ${pkg:+${pkg}_}$s.h"
        done
    done
}

# Input lines "F path" (every C file), "G component name" (generated headers), then
# "I path:line:#include ..." (every include); prints one line per violation.
RESOLVE='
function comp(p) { sub(/\/.*/, "", p); return p }
function norm(p,   n, i, k, s, o) { n = split(p, a, "/"); k = 0
    for (i = 1; i <= n; i++) { if (a[i] == "..") k--; else if (a[i] != "." && a[i] != "") s[++k] = a[i] }
    o = s[1]; for (i = 2; i <= k; i++) o = o "/" s[i]; return o }
function forbidden(f, t) {
    if (f == t || f == "tests") return 0
    if (f == "lib" || t == "tests") return 1
    return (f == "codec" && (t == "host_sim" || t == "firmware")) || (f == "host_sim" && t == "firmware") ||
           (f == "firmware" && t == "host_sim")
}
# the components holding a file whose path ends in name, space-separated (own component first if any)
function cands(name,   i, L, l, c, out, seen) { while (name ~ /^\.\.?\//) sub(/^\.\.?\//, "", name)
    l = length(name); out = ""
    for (i = 1; i <= nf; i++) { L = length(file[i])
        if (file[i] == name || (L > l && substr(file[i], L - l + 1) == name && substr(file[i], L - l, 1) == "/")) {
            c = comp(file[i]); if (!(c in seen)) { seen[c] = 1; out = out " " c } } }
    if (name in gen) { c = gen[name]; if (!(c in seen)) out = out " " c }
    return out }
$1 == "F" { file[++nf] = $2; isfile[$2] = 1; next }
$1 == "G" { gen[$3] = $2; next }
$1 == "I" { rest = substr($0, 3); path = rest; sub(/:.*/, "", path); rest = substr(rest, length(path) + 2)
    line = rest; sub(/:.*/, "", line); text = substr(rest, length(line) + 2)
    if (!match(text, /[<"][^>"]+[>"]/)) next
    tok = substr(text, RSTART, RLENGTH); delim = substr(tok, 1, 1); name = substr(tok, 2, RLENGTH - 2)
    from = comp(path); dir = path; sub(/\/[^\/]*$/, "", dir); where = path ":" line ": " tok
    if (delim == "\"" && (norm(dir "/" name) in isfile)) { to = comp(norm(dir "/" name))
        if (forbidden(from, to)) print where " is " norm(dir "/" name) " (" from "/ must not include " to "/)"
        next }
    c = cands(name)
    if (c == "") { # not in the tree: a system or library header
        if (from == "lib" && index(" " allowed " ", " " name " ") == 0)
            { pretty = allowed; gsub(/ /, "> <", pretty); print where " is neither a lib/ header nor one of <" pretty ">" }
        else if (from == "lib" && delim == "\"") print where " is not in lib/ (write <" name ">)"
        next }
    if (index(c " ", " " from " ")) next
    n = split(c, cs, " "); bad = ""
    for (i = 1; i <= n; i++) if (forbidden(from, cs[i])) bad = bad " " cs[i] "/"
    if (bad != "") print where " resolves to" bad " (" from "/ must not include it)" }
'

# check_tree DIR: print every violation; exit 1 if any
check_tree() {
    (
        cd "$1" || exit 2
        files=$(find $COMPS -type f \( -name '*.c' -o -name '*.h' \) 2>/dev/null | LC_ALL=C sort)
        # shellcheck disable=SC2086
        out=$({ printf 'F %s\n' $files; gen_headers
                grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' $files /dev/null | sed 's/^/I /'; } |
              awk -v allowed="$ALLOWED_LIB_SYS" "$RESOLVE")
        if [ -n "$out" ]; then
            printf '%s\n' "$out" | sed 's/^/check-includes: /'
            echo "check-includes: $(printf '%s\n' "$out" | grep -c .) violation(s) of the layer arrows (scripts/check-includes.sh)"
            exit 1
        fi
        echo "check-includes: OK ($(printf '%s\n' "$files" | grep -c .) files)"
    )
}

# first_unique COMP OTHER: a header basename under COMP that OTHER does not also hold
first_unique() {
    for h in $(find "$1" -type f -name '*.h' | LC_ALL=C sort); do
        b=$(basename "$h")
        [ -z "$(find "$2" -name "$b" 2>/dev/null)" ] && { echo "$b"; return 0; }
    done
    return 1
}

self_test() {
    here=$(cd "$(dirname "$0")/.." && pwd)
    tmp=$(mktemp -d) || exit 2
    trap 'rm -rf "$tmp"' EXIT
    for d in $COMPS; do [ -d "$here/$d" ] && cp -R "$here/$d" "$tmp/"; done
    cd "$tmp" || exit 2
    mkdir -p codec/planted
    printf '/* planted by check-includes.sh --self-test */\n#include "adse/status.h"\n' > codec/planted/planted.c
    base=$(check_tree "$tmp")
    lib_c=$(find lib -name '*.c' | LC_ALL=C sort | head -n 1)
    lib_h=$(find lib -name '*.h' | LC_ALL=C sort | head -n 1)
    fw_c=$(find firmware -name '*.c' | LC_ALL=C sort | head -n 1)
    hs_c=$(find host_sim -name '*.c' | LC_ALL=C sort | head -n 1)
    fw_h=$(first_unique firmware host_sim) && hs_h=$(first_unique host_sim firmware) || {
        echo "check-includes: self-test: no header to plant"; exit 1; }
    gen_hs=$(gen_headers | awk '$2 == "host_sim" { print $3; exit }')
    fails=0; n=0
    # plant FILE LINE EXPECT: append LINE to FILE; EXPECT 1: a new violation at FILE, 0: none
    plant() {
        n=$((n + 1)); cp "$1" "$tmp/.saved"; printf '%s\n' "$2" >> "$1"
        got=$(check_tree "$tmp"); st=$?; [ -n "${SELFTEST_VERBOSE:-}" ] && printf "%s\n" "$got" | grep -F "$1:"
        new=$(printf '%s\n' "$got" | grep -F "check-includes: $1:" | grep -F "${2#\#include }")
        if [ "$3" -eq 1 ] && { [ "$st" -eq 0 ] || [ -z "$new" ]; }; then
            echo "check-includes: self-test FAILED: '$2' in $1 was not reported"; fails=$((fails + 1))
        elif [ "$3" -eq 0 ] && [ -n "$new" ]; then
            echo "check-includes: self-test FAILED: '$2' in $1 was reported: $new"; fails=$((fails + 1))
        fi
        cp "$tmp/.saved" "$1"
    }
    plant "$lib_c" '#include <stdio.h>' 1
    plant "$lib_c" "#include \"$fw_h\"" 1
    plant "$lib_h" "#include \"$hs_h\"" 1
    plant "$lib_c" '#include "../../tests/support/adse_test.h"' 1
    [ -n "$gen_hs" ] && plant "$lib_c" "#include \"$gen_hs\"" 1
    plant "$fw_c" "#include \"$hs_h\"" 1
    plant "$hs_c" "#include \"$fw_h\"" 1
    plant "$hs_c" "#include <$fw_h>" 1
    plant codec/planted/planted.c "#include \"$hs_h\"" 1
    plant codec/planted/planted.c "#include \"$fw_h\"" 1
    # allowed: must not be reported
    plant "$lib_c" '#include <float.h>' 0
    plant "$lib_c" '#include "adse/status.h"' 0
    plant "$hs_c" '#include "adse/agent.h"' 0
    plant "$hs_c" '#include <stdio.h>' 0
    plant codec/planted/planted.c '#include <stdio.h>' 0
    if [ "$(check_tree "$tmp")" != "$base" ]; then echo "check-includes: self-test FAILED: planting left a trace"; fails=$((fails + 1)); fi
    if [ "$fails" -ne 0 ]; then echo "check-includes: self-test: $fails of $n cases failed"; exit 1; fi
    echo "check-includes: self-test OK ($n planted includes: each violation caught, each allowed one passed)"
}

if [ "${1:-}" = "--self-test" ]; then self_test; exit $?; fi
check_tree "${1:-$(cd "$(dirname "$0")/.." && pwd)}"
