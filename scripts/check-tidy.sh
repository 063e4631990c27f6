#!/bin/sh
# clang-tidy over the host and firmware code (lib/ has its own, stricter run in check-lib.sh).
#   scripts/check-tidy.sh [--cross] NAME "COMPILER FLAGS" FILE...
# Every warning is an error; headers under host_sim/, firmware/, codec/ are checked as included. --cross: parse as the Cortex-M4F build does (arm-none-eabi target,
# newlib's headers from the cross gcc's search path). The flags come from the mk files
# (mk/check.mk: the -D/-I of each component's CFLAGS), so a file is parsed as it is built.
set -u
cross=0
[ "${1:-}" = "--cross" ] && { cross=1; shift; }
name=$1; flags=$2; shift 2
B=${B:-build}
ct=$(command -v clang-tidy || command -v clang-tidy-14 || true)
[ -n "$ct" ] || { echo "check-tidy: clang-tidy not found (scripts/install-deps.sh installs it)" >&2; exit 1; }

# lib's set (check-lib.sh) less bugprone-implicit-widening-of-multiplication-result, which flags
# every `base + i * stride` of small int indices (15 hits in host_sim, none a bug).
# Reserved identifiers allowed: the POSIX feature-test macro and the linker-script symbols of
# firmware/boards/common/cm4.ld.inc that the startup code declares.
checks='-*,clang-analyzer-*,bugprone-*,-bugprone-easily-swappable-parameters,-bugprone-implicit-widening-of-multiplication-result,cert-flp30-c,cert-err34-c,misc-redundant-expression,readability-misleading-indentation'
allowed='_POSIX_C_SOURCE;__stack_top;__stack_bottom;__data_load;__data_start;__data_end;__bss_start;__bss_end'
config="{Checks: '$checks', WarningsAsErrors: '*', HeaderFilterRegex: '(host_sim|firmware|codec)/', CheckOptions: [{key: bugprone-reserved-identifier.AllowedIdentifiers, value: '$allowed'}]}"

extra=""
if [ "$cross" -eq 1 ]; then
    newlib=$(echo | arm-none-eabi-gcc -xc -E -v - 2>&1 | sed -n '/^#include </,/^End/p' | grep 'arm-none-eabi/include$' | tail -n 1)
    [ -n "$newlib" ] || { echo "check-tidy: cannot find newlib's include directory (arm-none-eabi-gcc -v)" >&2; exit 1; }
    extra="--target=arm-none-eabi -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -isystem $(echo $newlib)"
fi

mkdir -p "$B"
log="$B/clang-tidy-$name.log"
fail=0; n=0
for f in "$@"; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    if ! "$ct" --quiet --config="$config" "$f" -- -std=c99 $extra $flags >"$log" 2>&1; then
        grep -vE '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' "$log"
        echo "check-tidy: $name: clang-tidy found problems in $f"; fail=1
    fi
done
[ "$fail" -eq 0 ] && echo "check-tidy: $name: OK ($n files)"
exit "$fail"
