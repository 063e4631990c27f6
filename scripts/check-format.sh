#!/bin/sh
# Format gate: every project C source and header must be as .clang-format says.
#   scripts/check-format.sh            check; list the files that differ; exit 1 if any
#   scripts/check-format.sh --fix      reformat them in place (clang-format -i)
# Project C: lib/ codec/ host_sim/ firmware/ tests/ (generated code lives in build/, never here).
set -u
cd "$(dirname "$0")/.." || exit 2
cf=$(command -v clang-format || command -v clang-format-14 || true)
if [ -z "$cf" ]; then echo "check-format: clang-format not found (scripts/install-deps.sh installs it)" >&2; exit 1; fi
dirs=""
for d in lib codec host_sim firmware tests; do [ -d "$d" ] && dirs="$dirs $d"; done
# shellcheck disable=SC2086
files=$(find $dirs -type f \( -name '*.c' -o -name '*.h' \) | LC_ALL=C sort)
n=$(printf '%s\n' "$files" | grep -c .)
if [ "${1:-}" = "--fix" ]; then
    # shellcheck disable=SC2086
    "$cf" -i --style=file $files; echo "check-format: reformatted $n files"; exit 0
fi
bad=""; nbad=0
for f in $files; do
    if ! "$cf" --dry-run --Werror --style=file "$f" >/dev/null 2>&1; then
        bad="$bad $f"; nbad=$((nbad + 1))
    fi
done
if [ "$nbad" -ne 0 ]; then
    echo "check-format: $nbad of $n files differ from .clang-format ($cf --dry-run --Werror FILE shows where;"
    echo "check-format: scripts/check-format.sh --fix reformats them):"
    for f in $bad; do echo "  $f"; done
    exit 1
fi
echo "check-format: OK ($n files)"
