#!/bin/sh
# in-netns.sh CMD [ARGS...]: run CMD in a network namespace of its own (loopback up, multicast
# routed on it) and remove the namespace afterwards, whatever CMD's outcome; CMD's exit status is
# this script's. The LCM tests' multicast then never leaves it or meets another run's packets
# (the standards: a networked test runs in a namespace it creates itself). Tests that make
# namespaces of their own still can (named namespaces live in /run/netns, not in this one).
# Needs root (CI runs as root); as another user CMD runs in the current namespace, and a line on
# stderr says so.
set -u
[ $# -ge 1 ] || { echo "usage: in-netns.sh CMD [ARGS...]" >&2; exit 2; }
if [ "$(id -u)" -ne 0 ]; then
    echo "in-netns.sh: not root: $1 runs in the current network namespace" >&2
    exec "$@"
fi
NS=adse-t-$$
. "$(dirname "$0")/../tests/support/netns.sh" # ns_up
cleanup() { ip netns del "$NS" 2>/dev/null; }
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
ns_up || { echo "in-netns.sh: could not set up namespace $NS" >&2; exit 1; }
ip netns exec "$NS" "$@"
