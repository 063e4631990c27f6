/*
 * rx.c - per-tick message intake of one agent (see rx.h).
 */
#include "rx.h"

static void note_age(hs_rx_stats_t *st, long long age)
{
    if (st->n_delivered == 0 || age < st->age_min_us) st->age_min_us = age;
    if (st->n_delivered == 0 || age > st->age_max_us) st->age_max_us = age;
}

/* One wire message: the whole message (LCM), or a frame (link.frame_mtu; always shorter). */
static bool decode(const adse_agent_t *agent, adse_msg_t *m, const uint8_t *bytes, size_t len)
{
    int32_t from;
    if (len == ADSE_MSG_WIRE_SIZE) return adse_msg_decode(m, bytes, len) == ADSE_WIRE_OK;
    from = adse_frame_sender(bytes, len);
    return from >= 0 && from <= UINT8_MAX &&
           adse_frame_decode(m, bytes, len, adse_agent_held_t_us(agent, (uint8_t)from)) == ADSE_FRAME_OK;
}

void hs_rx_filter(const adse_agent_t *agent, const adse_params_t *prm, int64_t t_us,
                  const uint8_t (*bytes)[ADSE_MSG_WIRE_SIZE], const uint16_t *len, int n, adse_agent_input_t *in,
                  hs_rx_stats_t *st, const hs_clocks_t *clk, int self, int64_t world_us)
{
    const int64_t now_w = hs_clock_world(clk, self, t_us, world_us);
    int k;
    in->n_msgs = 0;
    for (k = 0; k < n; ++k) {
        /* decoded in place into the next free slot: adse_agent_offer_msg keeps
         * it there, or the newest per sender, or nothing */
        adse_msg_t spare;
        adse_msg_t *m = in->n_msgs < ADSE_MAX_NEIGHBORS ? &in->msg[in->n_msgs] : &spare;
        if (!decode(agent, m, bytes[k], len[k]) || adse_agent_offer_msg(agent, prm, in, m, t_us) != ADSE_OK) {
            st->n_rejected++;
            continue;
        }
        note_age(st, (long long)(now_w - hs_clock_world(clk, m->sender, m->t_us, now_w)));
        st->n_delivered++;
    }
}

void hs_rx_stats_add(hs_rx_stats_t *acc, const hs_rx_stats_t *st)
{
    if (st->n_delivered > 0) {
        if (acc->n_delivered == 0 || st->age_min_us < acc->age_min_us) acc->age_min_us = st->age_min_us;
        if (acc->n_delivered == 0 || st->age_max_us > acc->age_max_us) acc->age_max_us = st->age_max_us;
    }
    acc->n_delivered += st->n_delivered;
    acc->n_rejected += st->n_rejected;
}
