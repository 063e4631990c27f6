/*
 * agent_rx.c - phase 1 and 2 of the tick (agent_tick.h): validation of the
 * whole input before anything is written, and the intake of the received
 * messages; adse_agent_offer_msg, the intake rule every adapter calls.
 */
#include "agent_tick.h"

#include <math.h>
#include <string.h>

/* Time stamps are accepted in [0, 2^62] us (146,000 years): differences of two
 * accepted stamps can then never overflow int64_t, whatever arrives on the wire. */
#define T_MAX_US ((int64_t)1 << 62)

static bool t_ok(int64_t t_us) { return t_us >= 0 && t_us <= T_MAX_US; }

/* |v| <= bound, on the squared norm (NaN fails). */
static bool within(adse_vec3_t v, adse_real_t bound) { return adse_v3_norm2(v) <= bound * bound; }

/*
 * Physical bounds on a finite message (not in the paper; found by fuzzing: a
 * neighbour's velocity of 1e20 m/s passed validation, and four ticks later the
 * receiver's estimate was 1e37 m and its command NaN). Bounded, on squared
 * norms (one compare per vector): the position, the measured velocity and yaw
 * rate, the estimate's rates, chi-hat (0, or within the team's [chi_min,
 * chi_max]: 1/chi becomes a distance) and the consensus states (their squares
 * summed below 1e36: six neighbours' sums stay far from the float range). The
 * bearing rates need no bound: the receiver renormalises what they move.
 * Cost on the M4F: about 100 instructions per message.
 */
static bool msg_in_range(const adse_msg_t *m, const adse_params_t *prm)
{
    const adse_real_t R = prm->max_est_rate;
    adse_real_t c2 = ADSE_R(0.0);
    int k;
    if (!within(m->pose.p, prm->max_pos_m) || !within(m->u_b, prm->max_speed_mps) || !within(m->p_dot, R)) return false;
    if (!(ADSE_FABS(m->w) <= prm->max_rate_rad_s) || !(ADSE_FABS(m->psi_dot) <= R)) return false;
    for (k = 0; k < (int)m->n_bearings; ++k) {
        const adse_real_t chi = m->chi_hat[k];
        if (chi != ADSE_R(0.0) && !(chi >= prm->sfm.chi_min && chi <= prm->sfm.chi_max)) return false;
    }
    for (k = 0; k < ADSE_CONS_CHANNELS; ++k) c2 += m->cons[k].x * m->cons[k].x + m->cons[k].z * m->cons[k].z;
    return c2 <= ADSE_R(1e36);
}

int adse_agent_slot(const adse_agent_t *self, adse_id_t id)
{
    int k;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        if (self->cfg.nbr[k].id == id) return k;
    }
    return -1;
}

/* Squared norms (no square root): | |b| - 1 | > tol  <=>  |b|^2 outside [(1 - tol)^2, (1 + tol)^2]. */
adse_status_t adse_agent_check_bearing(adse_vec3_t b, const adse_params_t *prm)
{
    const adse_real_t lo = ADSE_R(1.0) - prm->bearing_norm_tol, hi = ADSE_R(1.0) + prm->bearing_norm_tol;
    adse_real_t n2;
    if (!adse_v3_isfinite(b)) return ADSE_E_BEARING_NONFINITE;
    n2 = adse_v3_norm2(b);
    if (n2 <= prm->bearing_zero * prm->bearing_zero) return ADSE_E_BEARING_ZERO;
    if (!(n2 >= lo * lo && n2 <= hi * hi)) return ADSE_E_BEARING_NORM;
    return ADSE_OK;
}

adse_status_t adse_agent_check_msg(const adse_agent_t *self, const adse_params_t *prm, const adse_msg_t *m,
                                   int64_t now_us)
{
    adse_status_t st;
    int k;
    ADSE_ASSERT(self != NULL && prm != NULL && m != NULL);
    if (self->magic != AGENT_MAGIC) return ADSE_E_STATE;
    st = adse_msg_validate(m, (int)prm->n_agents, prm->bearing_norm_tol);
    if (st != ADSE_OK) return st;
    if (!msg_in_range(m, prm)) return ADSE_E_MSG_RANGE;
    k = adse_agent_slot(self, m->sender);
    if (k < 0) return ADSE_E_UNKNOWN_ID;
    if (!t_ok(m->t_us)) return ADSE_E_MSG_STALE;
    /* ordered by the sender's clock; a held message taken in long ago (our
     * clock) means the sender rebooted (adse/agent.h, 'Clocks') */
    if (self->nbr[k].have_msg && m->t_us <= self->nbr[k].msg.t_us &&
        !(now_us - self->nbr[k].rx_us > prm->max_msg_age_us)) {
        return ADSE_E_MSG_STALE;
    }
    return ADSE_OK;
}

/* Two frames of one sender in one batch (adse/agent.h, 'Frames'): the newer
 * one, *dst, takes the channels and bearings it lacks from the older one,
 * kept as if sent with it (an error of the two frames' spacing, at most the
 * link's jitter since both arrived in the same tick). */
static void merge_items(adse_msg_t *dst, const adse_msg_t *src)
{
    int c, k, j;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        const uint8_t bit = (uint8_t)(1u << c);
        if ((dst->cons_absent & bit) != 0u && (src->cons_absent & bit) == 0u) {
            dst->cons[c] = src->cons[c];
            dst->cons_absent = (uint8_t)(dst->cons_absent & ~bit);
        }
    }
    if ((dst->flags & ADSE_MSG_PARTIAL) == 0u) return; /* it has them all */
    for (k = 0; k < (int)src->n_bearings && dst->n_bearings < ADSE_MAX_NEIGHBORS; ++k) {
        for (j = 0; j < (int)dst->n_bearings && dst->bearing_id[j] != src->bearing_id[k]; ++j) {}
        if (j < (int)dst->n_bearings) continue;
        dst->bearing_id[j] = src->bearing_id[k];
        dst->bearing[j] = src->bearing[k];
        dst->bearing_rate[j] = src->bearing_rate[k];
        dst->chi_hat[j] = src->chi_hat[k];
        dst->n_bearings++;
    }
}

int64_t adse_agent_held_t_us(const adse_agent_t *self, adse_id_t id)
{
    const int k = adse_agent_slot(self, id);
    ADSE_ASSERT(self != NULL);
    return k >= 0 && self->nbr[k].have_msg ? self->nbr[k].msg.t_us : 0;
}

adse_status_t adse_agent_offer_msg(const adse_agent_t *self, const adse_params_t *prm, adse_agent_input_t *in,
                                   const adse_msg_t *m, int64_t now_us)
{
    int j;
    const adse_status_t st = adse_agent_check_msg(self, prm, m, now_us);
    ADSE_ASSERT(in != NULL && in->n_msgs <= ADSE_MAX_NEIGHBORS);
    if (st != ADSE_OK) return st;
    for (j = 0; j < (int)in->n_msgs; ++j) {
        if (in->msg[j].sender == m->sender) {
            /* a duplicate or an older one in the same batch: keep the newest, with
             * the items only the other one carries ('Frames') */
            if (m->t_us > in->msg[j].t_us) {
                const adse_msg_t older = in->msg[j];
                in->msg[j] = *m;
                merge_items(&in->msg[j], &older);
            } else {
                merge_items(&in->msg[j], m);
            }
            return ADSE_E_DUPLICATE;
        }
    }
    if (in->n_msgs >= ADSE_MAX_NEIGHBORS) return ADSE_E_COUNT; /* unreachable: senders are distinct neighbours */
    if (m != &in->msg[in->n_msgs]) in->msg[in->n_msgs] = *m;
    in->n_msgs++;
    return ADSE_OK;
}

static adse_status_t validate_frame(const adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in)
{
    uint32_t seen = 0u;
    int k;
    if (in->n_bearings > ADSE_MAX_NEIGHBORS) return ADSE_E_COUNT;
    if (!t_ok(in->frame_t_us) || in->frame_t_us > in->t_us || in->frame_t_us <= self->last_frame_t_us ||
        in->t_us - in->frame_t_us > prm->max_dt_us) {
        return ADSE_E_FRAME_TIME;
    }
    for (k = 0; k < (int)in->n_bearings; ++k) {
        const adse_bearing_meas_t *b = &in->bearing[k];
        const int s = adse_agent_slot(self, b->id);
        adse_status_t st;
        /* a robot that is not a sensed neighbour: dropped (and counted) by the step */
        if (s < 0 || (self->cfg.nbr[s].flags & ADSE_NBR_SENSES) == 0u) continue;
        if ((seen & (1u << s)) != 0u) return ADSE_E_DUPLICATE; /* seen: by neighbour slot */
        seen |= 1u << s;
        st = adse_agent_check_bearing(b->beta, prm);
        if (st != ADSE_OK) return st;
    }
    return ADSE_OK;
}

adse_status_t adse_agent_validate_input(const adse_agent_t *self, const adse_params_t *prm,
                                        const adse_agent_input_t *in)
{
    int k;
    uint32_t seen = 0u;

    if (self->magic != AGENT_MAGIC) return ADSE_E_STATE;
    if (!t_ok(in->t_us)) return ADSE_E_DT;
    if (self->started) {
        const int64_t dt_us = in->t_us - self->t_prev_us;
        if (dt_us <= 0) return ADSE_E_DT; /* beyond max_dt_us: a resume (adse_agent_step) */
    }
    if (!adse_v3_isfinite(in->u_b) || !isfinite(in->w)) return ADSE_E_VEL_NONFINITE;
    if (!within(in->u_b, prm->max_speed_mps) || !(ADSE_FABS(in->w) <= prm->max_rate_rad_s)) return ADSE_E_VEL_RANGE;
    if (in->has_frame) {
        const adse_status_t st = validate_frame(self, prm, in);
        if (st != ADSE_OK) return st;
    }
    if (in->n_msgs > ADSE_MAX_NEIGHBORS) return ADSE_E_COUNT;
    for (k = 0; k < (int)in->n_msgs; ++k) {
        const adse_msg_t *m = &in->msg[k];
        const adse_status_t st = adse_agent_check_msg(self, prm, m, in->t_us);
        int s;
        if (st != ADSE_OK) return st;
        s = adse_agent_slot(self, m->sender); /* >= 0: adse_agent_check_msg found it */
        if ((seen & (1u << s)) != 0u) return ADSE_E_DUPLICATE;
        seen |= 1u << s;
    }
    return ADSE_OK;
}

/* An item's lag once the held message moves on by dt_us (0: a new run, the item is gone). */
static uint32_t lag_after(uint32_t lag, uint64_t dt_us)
{
    if (dt_us == 0u || lag == ADSE_LAG_NEVER || dt_us >= (uint64_t)(ADSE_LAG_NEVER - lag)) return ADSE_LAG_NEVER;
    return lag + (uint32_t)dt_us;
}

/* Keep what the step reads of an accepted message m (from the neighbour, to
 * us), merged with what it holds when m carries only some items (adse/msg.h,
 * adse/agent.h 'Frames'): an item m does not carry stays, one message older
 * each time; a new run of the sender (first message, or a reboot: m not newer
 * than the held one) drops them. */
static void keep_msg(adse_nbr_msg_t *s, const adse_msg_t *m, adse_id_t my_id, bool held)
{
    const uint64_t dt_us = held && m->t_us > s->t_us ? (uint64_t)(m->t_us - s->t_us) : 0u;
    int k, c;
    bool back = false;
    s->t_us = m->t_us;
    s->pose = m->pose;
    s->p_dot = m->p_dot;
    s->psi_dot = m->psi_dot;
    s->u_b = m->u_b;
    s->w = m->w;
    for (k = 0; k < (int)m->n_bearings && !back; ++k) {
        if (m->bearing_id[k] == my_id) {
            back = true;
            s->has_back = true;
            s->back_lag_us = 0u;
            s->beta_back = m->bearing[k];
            s->beta_back_rate = m->bearing_rate[k];
            s->chi_back = m->chi_hat[k];
        }
    }
    if (!back) s->back_lag_us = (m->flags & ADSE_MSG_PARTIAL) != 0u ? lag_after(s->back_lag_us, dt_us) : ADSE_LAG_NEVER;
    if (s->back_lag_us == ADSE_LAG_NEVER) {
        s->has_back = false;
        s->beta_back = adse_v3_zero();
        s->beta_back_rate = adse_v3_zero();
        s->chi_back = ADSE_R(0.0);
    }
    if (m->cons_absent == 0u) { /* every channel: the whole message's path */
        for (c = 0; c < ADSE_CONS_CHANNELS; ++c) s->cons[c] = m->cons[c];
        if (s->cons_lagging != 0u) memset(s->cons_lag_us, 0, sizeof s->cons_lag_us);
        s->cons_lagging = 0u;
        return;
    }
    s->cons_lagging = 0u;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        if ((m->cons_absent & (1u << c)) == 0u) {
            s->cons[c] = m->cons[c];
            s->cons_lag_us[c] = 0u;
            continue;
        }
        s->cons_lag_us[c] = lag_after(s->cons_lag_us[c], dt_us);
        s->cons_lagging = (uint8_t)(s->cons_lagging | (1u << c));
        if (s->cons_lag_us[c] == ADSE_LAG_NEVER) adse_consensus_init(&s->cons[c], ADSE_R(0.0));
    }
}

/* The neighbour's acceleration (adse/agent.h, 'Latency'): the difference of
 * its last two velocities over their send times, smoothed with a time constant
 * of ADSE_NBR_RATE_TAU_US; 0 for a new sender or after a gap (a reboot, or
 * more than max_msg_age_us between the two). Before keep_msg. */
static void track_rates(adse_nbr_state_t *n, const adse_params_t *prm, const adse_msg_t *m)
{
    const int64_t gap = m->t_us - n->msg.t_us;
    if (n->have_msg && gap > 0 && gap <= prm->max_msg_age_us) {
        const adse_real_t g = (adse_real_t)gap, a = g / (g + (adse_real_t)ADSE_NBR_RATE_TAU_US), inv = ADSE_R(1e6) / g;
        const adse_vec3_t raw = adse_v3_scale(adse_v3_sub(m->u_b, n->msg.u_b), inv);
        n->msg.u_dot = adse_v3_axpy(n->msg.u_dot, a, adse_v3_sub(raw, n->msg.u_dot));
    } else {
        n->msg.u_dot = adse_v3_zero();
    }
}

/* The minimum-delay clock-offset estimate (adse/agent.h, 'Clocks'): a new
 * sender (or a rebooted one: its message is older than the held one) starts
 * it; otherwise it drifts up by the drift bound since the last message and
 * drops to the new difference when that is smaller. */
static void track_offset(adse_nbr_state_t *n, const adse_params_t *prm, const adse_msg_t *m, int64_t now_us)
{
    const int64_t d = now_us - m->t_us;
    if (n->have_msg && m->t_us > n->msg.t_us) {
        const adse_real_t up = prm->clock_drift_ppm * ADSE_R(1e-6) * (adse_real_t)(now_us - n->rx_us);
        int64_t up_us = (int64_t)up, off;
        if ((adse_real_t)up_us < up) ++up_us; /* rounded up: a bound */
        off = n->off_us + up_us;
        n->off_us = d < off ? d : off;
    } else {
        n->off_us = d;
    }
    n->rx_us = now_us;
}

void adse_agent_intake(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in)
{
    int k;
    for (k = 0; k < (int)in->n_msgs; ++k) {
        adse_nbr_state_t *n = &self->nbr[adse_agent_slot(self, in->msg[k].sender)];
        track_rates(n, prm, &in->msg[k]);
        track_offset(n, prm, &in->msg[k], in->t_us);
        keep_msg(&n->msg, &in->msg[k], self->cfg.id, n->have_msg);
        n->have_msg = true;
        self->counters.n_msgs++;
    }
}
