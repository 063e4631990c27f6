#!/bin/sh
# The estimator under a real camera (issue 11): the claims of tools/noise_mc.py at a reduced seed
# count (the full study: python3 tools/noise_mc.py HOST_SIM --seeds 30; host_sim/README.md, "Noise").
# Usage: test_noise.sh HOST_SIM PYTHON [SEEDS]
set -u
HS=${1:?usage: test_noise.sh HOST_SIM PYTHON [SEEDS]}
PY=${2:-/usr/bin/python3}
exec "$PY" "$(dirname "$0")/../../tools/noise_mc.py" "$HS" --seeds "${3:-6}" --check
