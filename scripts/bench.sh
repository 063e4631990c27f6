#!/bin/sh
# make bench: printed figures, not timed tests (CI machines are noisy).
#   - paper-1 real-time factor (6 agents, 20 s simulated, 500 Hz ticks, CVODE), best and median of 5
#   - the same over LCM: 6 adse_agent processes, lockstep on simulated time (best and median of 3)
#   - the fleet integration alone (bench_fleet)
#   - the agent step alone (bench_step: ns per agent-tick, median of 7) and the swarm per-N
#     table's place (issue 13; not measurable in this build, the line says why)
# (make bench runs bench-rigidity first, as a prerequisite.)
set -eu
HS=$1; BF=$2; BS=$3
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
echo "== bench: paper-1, 6 agents, 20 s simulated (in-process bus) =="
for k in 1 2 3 4 5; do
    "$HS" run --scenario paper-1 --out "$T/r$k" > /dev/null
    /usr/bin/python3 -c "import json,sys; s=json.load(open('$T/r$k/summary.json')); print('%.4f %.1f' % (s['wall_s'], s['rtf']))"
done > "$T/rtf"
sort -n "$T/rtf" | awk '{w[NR]=$1; r[NR]=$2} END {printf "paper-1: wall %.3f s (best) %.3f s (median) -> real-time factor %.0fx (best), %.0fx (median)\n", w[1], w[3], r[1], r[3]}' | tee "$T/inproc"
echo "== bench: paper-1, the same run over LCM (6 adse_agent processes, udpm ttl=0, lockstep) =="
for k in 1 2 3; do
    "$HS" run --scenario paper-1 --transport lcm --out "$T/l$k" > /dev/null 2>&1
    /usr/bin/python3 -c "import json,sys; s=json.load(open('$T/l$k/summary.json')); print('%.4f %.1f' % (s['wall_s'], s['rtf']))"
done > "$T/rtf_lcm"
cmp -s "$T/r1/timeseries.csv" "$T/l1/timeseries.csv" && same="byte-identical timeseries.csv" || same="timeseries.csv DIFFERS"
sort -n "$T/rtf_lcm" | awk -v same="$same" '{w[NR]=$1; r[NR]=$2} END {printf "paper-1 over LCM: wall %.3f s (best) %.3f s (median) -> real-time factor %.1fx (best), %.1fx (median); %s\n", w[1], w[2], r[1], r[2], same}'
awk '{print "paper-1 in-process (for comparison): real-time factor " $(NF-3) " (best)"}' "$T/inproc"
echo "== bench: fleet integration alone =="
"$BF"
echo "== bench: the agent step alone (no world, no bus) =="
"$BS"
