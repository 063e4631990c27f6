#!/bin/sh
# The .lcm message types carry only primitives and fixed-size arrays (design.md
# sect. 4): no `string`, no variable-length array (a dimension that is a field
# name instead of an integer literal). Debian's liblcm 1.3.1 decoders trust
# lengths read off the wire for those.
# Usage: check-lcm-types.sh FILE.lcm...   (exit 1 naming the file, line and field)
#        check-lcm-types.sh --self-test   (the check must catch both on a bad sample)
set -u
check() {
    bad=0
    for f in "$@"; do
        # strip // and /* */ comments, keep line numbers
        out=$(sed -e 's|//.*||' "$f" | awk '
            { line = $0
              while (incomment || index(line, "/*")) {
                  if (incomment) { e = index(line, "*/"); if (!e) { line = ""; break } line = substr(line, e + 2); incomment = 0 }
                  else { s = index(line, "/*"); pre = substr(line, 1, s - 1); rest = substr(line, s + 2); e = index(rest, "*/")
                         if (e) line = pre substr(rest, e + 2); else { line = pre; incomment = 1 } }
              }
              if (line ~ /(^|[^A-Za-z0-9_])string([^A-Za-z0-9_]|$)/) printf "%d: string field: %s\n", NR, line
              tmp = line
              while (match(tmp, /\[[^]]*\]/)) {
                  dim = substr(tmp, RSTART + 1, RLENGTH - 2); gsub(/[ \t]/, "", dim)
                  if (dim !~ /^[0-9]+$/) printf "%d: variable-length array [%s]: %s\n", NR, dim, line
                  tmp = substr(tmp, RSTART + RLENGTH)
              }
            }')
        if [ -n "$out" ]; then
            echo "$out" | sed "s|^|check-lcm-types: $f:|"
            bad=1
        fi
    done
    return $bad
}
if [ "${1:-}" = "--self-test" ]; then
    t=$(mktemp); trap 'rm -f "$t"' EXIT
    printf 'package x;\nstruct s {\n  int8_t n; // string in a comment is fine\n  /* [n] too */ double a[3][4];\n  string name;\n  double v[n];\n}\n' > "$t"
    res=$(check "$t"); rc=$?
    if [ $rc -ne 0 ] && echo "$res" | grep -q ":5: string field" && echo "$res" | grep -q ":6: variable-length array \[n\]" \
        && [ "$(echo "$res" | wc -l)" -eq 2 ]; then
        echo "check-lcm-types: self-test OK (a string and a [n] array are caught, comments and fixed arrays pass)"
        exit 0
    fi
    echo "check-lcm-types: self-test FAILED:"; echo "$res"; exit 1
fi
[ $# -gt 0 ] || { echo "usage: check-lcm-types.sh FILE.lcm... | --self-test" >&2; exit 2; }
if check "$@"; then echo "check-lcm-types: OK ($# files: no strings, no variable-length arrays)"; exit 0; fi
exit 1
