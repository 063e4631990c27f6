#!/bin/sh
# paper-1 across two network namespaces joined by a veth pair (issue 6):
# the world and agents 0-2 in one, agents 3-5 in the other, LCM over udpm://
# multicast with ttl=1; timeseries.csv must be byte-identical to the
# in-process run. Needs root (CI runs as root): without it, this test FAILS.
#
# No multicast leaves the namespaces: both ends of the veth pair are inside
# them, neither namespace has any other interface than its loopback, and
# ttl=1 keeps the packets off any router; a listener in the host's own
# namespace on the same group and port checks that it hears nothing.
# Usage: test_netns.sh BIN_DIR
set -u
B=${1:?usage: test_netns.sh BIN_DIR}
HS=$B/host_sim; AG=$B/adse_agent
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $*"; }
ko() { fail=$((fail + 1)); echo "FAIL $*"; }
if [ "$(id -u)" -ne 0 ]; then
    ko "network namespaces need root (run make test as root, as CI does)"
    echo "netns: $pass passed, $fail failed"; exit 1
fi
T=$(mktemp -d)
NA=adse-a-$$; NB=adse-b-$$; VA=adsea$$; VB=adseb$$
BG=""
cleanup() {
    for p in $BG; do kill "$p" 2>/dev/null; done
    for p in $BG; do wait "$p" 2>/dev/null; done
    ip netns del "$NA" 2>/dev/null; ip netns del "$NB" 2>/dev/null
    ip link del "$VA" 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
run() { "$@" || { ko "setup: $*"; echo "netns: $pass passed, $fail failed"; exit 1; }; }

run ip netns add "$NA"
run ip netns add "$NB"
run ip link add "$VA" type veth peer name "$VB"
run ip link set "$VA" netns "$NA"
run ip link set "$VB" netns "$NB"
run ip -n "$NA" addr add 10.213.0.1/24 dev "$VA"
run ip -n "$NB" addr add 10.213.0.2/24 dev "$VB"
for n in "$NA:$VA" "$NB:$VB"; do
    ns=${n%%:*}; dev=${n#*:}
    run ip -n "$ns" link set lo up
    run ip -n "$ns" link set "$dev" multicast on up
    run ip -n "$ns" route add 224.0.0.0/4 dev "$dev"
done
ok "namespaces $NA, $NB joined by $VA-$VB, multicast routed on the veth"
ip -n "$NA" -o link | grep -qv -e "lo:" -e "$VA@" && ko "$NA has other interfaces" || ok "$NA holds only lo and $VA"
ip -n "$NB" -o link | grep -qv -e "lo:" -e "$VB@" && ko "$NB has other interfaces" || ok "$NB holds only lo and $VB"

PORT=$((27000 + $$ % 2000))
U="udpm://239.255.76.67:$PORT?ttl=1&recv_buf_size=4194304"
# a listener in the host namespace on the same group and port
lcm-logger -q -f --lcm-url="udpm://239.255.76.67:$PORT?ttl=0" "$T/host_side.lcmlog" > /dev/null 2>&1 & LG=$!; BG="$BG $LG"

"$HS" run --scenario paper-1 --out "$T/ref" > /dev/null || ko "in-process paper-1"
AP=""
for i in 3 4 5; do ip netns exec "$NB" "$AG" --id $i --lcm-url "$U" --scenario paper-1 --seed 1 --wait 30 & AP="$AP $!"; done
for i in 0 1 2; do ip netns exec "$NA" "$AG" --id $i --lcm-url "$U" --scenario paper-1 --seed 1 --wait 30 & AP="$AP $!"; done
BG="$BG $AP"
ip netns exec "$NA" "$HS" run --scenario paper-1 --transport lcm --lcm-url "$U" --wait-agents --agent-timeout 10 \
    --out "$T/ns" > "$T/ns.out" 2> "$T/ns.err" && ok "paper-1 (20 s): world + agents 0-2 in $NA, agents 3-5 in $NB" \
    || { ko "netns run"; cat "$T/ns.err"; }
cat "$T/ns.out"
if cmp -s "$T/ref/timeseries.csv" "$T/ns/timeseries.csv"; then ok "timeseries.csv byte-identical to the in-process run"
else ko "timeseries.csv differs: $(cmp "$T/ref/timeseries.csv" "$T/ns/timeseries.csv" 2>&1)"; fi
rcs=""; for p in $AP; do wait "$p"; rcs="$rcs$?"; done
[ "$rcs" = "000000" ] && ok "all 6 agents exited 0 after STOP" || ko "agent exit codes (3,4,5,0,1,2): $rcs"
BG=$LG
kill -INT "$LG"; wait "$LG" 2>/dev/null; BG=""
if [ -s "$T/host_side.lcmlog" ]; then ko "the host namespace heard $(wc -c < "$T/host_side.lcmlog") bytes of the run"
else ok "a listener in the host namespace on the same group and port heard nothing"; fi

ip netns del "$NA"; ip netns del "$NB"
ip netns list | grep -q -e "$NA" -e "$NB" && ko "namespaces still there" || ok "namespaces removed"
ip link show "$VA" > /dev/null 2>&1 && ko "veth still there" || ok "veth pair gone"
echo "netns: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
