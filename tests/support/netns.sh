# Sourced: ns_up [NAME] makes the network namespace NAME (default: $NS; root only) with its
# loopback up and multicast routed on it, for LCM's udpm: 0 if it did. The caller removes it
# (ip netns del) when it ends: bg_cleanup.sh's cleanup, or its own trap.
ns_up() {
    _ns=${1:-$NS}
    ip netns add "$_ns" 2>/dev/null && ip -n "$_ns" link set lo up && ip -n "$_ns" link set lo multicast on &&
        ip -n "$_ns" route add 224.0.0.0/4 dev lo
}
