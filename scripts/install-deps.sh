#!/bin/sh
# Install every Debian package adse needs to build, test and plot.
# Unattended as root; a non-root user is told the exact command.
# Usage: scripts/install-deps.sh [--check]   (--check: only report, exit 1 if missing)
set -eu

PKGS="make gcc libc6-dev pkg-config
libsundials-dev libsuitesparse-dev libcmocka-dev liblcm-dev liblcm-bin libglib2.0-dev libjansson-dev
gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm
cppcheck clang-tidy clang-format iproute2 procps util-linux libsodium-dev
clang-14 libfuzzer-14-dev libclang-rt-14-dev
python3 python3-numpy python3-matplotlib python3-dask python3-distributed"

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done

if [ -z "$missing" ]; then
    exit 0
fi

echo "adse: missing Debian packages:$missing" >&2
if [ "${1:-}" = "--check" ]; then
    exit 1
fi

if [ "$(id -u)" -ne 0 ]; then
    echo "adse: run as root:  apt-get update && apt-get install -y --no-install-recommends$missing" >&2
    exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# shellcheck disable=SC2086
apt-get install -y -q --no-install-recommends $missing
echo "adse: installed:$missing" >&2
