# Sourced by the scenario scripts that start background processes in a network namespace of their
# own (test_faults.sh, test_lcm_auth.sh, test_lcm.sh). Before sourcing: T (the temporary folder), NS (the
# namespace's name). BG holds the background pids; on exit they are stopped and reaped, the
# namespace removed and T deleted; INT/TERM/HUP exit 1 through the same cleanup. ns_up (netns.sh) makes the
# namespace NS (root only) with its loopback up and multicast routed on it: 0 if it did (test_faults.sh,
# test_lcm.sh).
BG=""
cleanup() {
    for p in $BG; do kill "$p" 2>/dev/null; done
    for p in $BG; do wait "$p" 2>/dev/null; done
    ip netns del "$NS" 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
. "$(dirname "$0")/../support/netns.sh" # ns_up
