# Sourced: waits on a condition, never on a guessed time (the tests hold on a loaded machine).
# wait_for CMD...: poll until CMD succeeds, every 20 ms, at most 60 s (then 1).
wait_for() { _n=0; while ! "$@"; do _n=$((_n + 1)); [ $_n -gt 3000 ] && return 1; sleep 0.02; done; return 0; }
# has_line FILE PATTERN: FILE exists and has a line matching PATTERN (grep's basic regex).
has_line() { grep -q -- "$2" "$1" 2>/dev/null; }
