# Sourced by the LCM scenario scripts (test_lcm.sh, test_lcm_auth.sh): what a clean run may reject.
# A clean run rejects nothing, except this: on a loaded machine the world may send a tick's input
# again (no reply within RESEND_MS), and the agent's second reply then arrives after the tick moved
# on: a stale-tick rejection, one per input sent again at most. Anything else is a defect.
# world_clean ERR: status 0 when the world's rejections in ERR (host_sim's stderr) are only those;
# sets WORLD_REJ (packets rejected) and WORLD_RESENT (inputs sent again) for the caller's message.
world_clean() {
    wc_rej=$(sed -n 's/^lcm: world rejected \([0-9]*\) packet(s)\(.*\)$/\1 \2/p' "$1" | head -1)
    WORLD_RESENT=$(sed -n 's/^lcm: world: [0-9]* duplicate replies, \([0-9]*\) inputs sent again.*/\1/p' "$1" | head -1)
    WORLD_REJ=${wc_rej%% *}
    wc_kinds=$(echo "${wc_rej#* }" | sed 's/ *stale-tick=[0-9]*//')
    [ "${WORLD_REJ:-x}" = 0 ] && return 0
    [ -n "$WORLD_REJ" ] && [ -z "$(echo "$wc_kinds" | tr -d ' ')" ] && [ "$WORLD_REJ" -le "${WORLD_RESENT:-0}" ]
}
