# Sourced by test_lcm.sh and test_lcm_auth.sh. world_clean ERR: 0 if the world of a clean LCM run
# (its stderr in ERR) rejected nothing but this: on a loaded machine the world may send a tick's input
# again (no reply within RESEND_MS), and the agent's second reply then arrives after the tick moved
# on: a stale-tick rejection, one per input sent again at most. Anything else is a defect.
# Sets REJ_SEEN ("N of M": packets rejected, inputs sent again) for the messages.
world_clean() {
    rej=$(sed -n 's/^lcm: world rejected \([0-9]*\) packet(s)\(.*\)$/\1 \2/p' "$1" | head -n 1)
    resent=$(sed -n 's/^lcm: world: [0-9]* duplicate replies, \([0-9]*\) inputs sent again.*/\1/p' "$1" | head -n 1)
    n_rej=${rej%% *}; kinds=$(echo "${rej#* }" | sed 's/ *stale-tick=[0-9]*//')
    REJ_SEEN="$n_rej of ${resent:-?}"
    [ "${n_rej:-x}" = 0 ] || { [ -n "$n_rej" ] && [ -z "$(echo "$kinds" | tr -d ' ')" ] && [ "$n_rej" -le "${resent:-0}" ]; }
}
