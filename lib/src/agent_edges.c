/*
 * agent_edges.c - phases 3 and 4 of the tick (agent_tick.h): the bearings,
 * then the single pass over the neighbours that computes every per-edge term.
 */
#include "agent_tick.h"

#include <math.h>

#include "adse/relyaw.h"

/* ------------------------------------------------------------------ bearings */

/*
 * Outlier gate (not in the paper, which assumes clean detections): a detection
 * b farther than the gate from the held bearing predicted to now with (7) is
 * not used, unless the last bearing_reacquire detections of that neighbour
 * were all refused (then the prediction is what is lost: after an occlusion,
 * say). The gate is sqrt(g^2 + (GATE_SIGMAS sigma_b)^2), g = bearing_gate_rad
 * for the prediction and sigma_b the stated noise (sfm.sigma_b): 0.03 rad
 * noise-free, 0.043 at 0.5 deg, 0.068 at 1 deg.
 * Why g = 0.03 rad: between two 50 Hz frames the prediction errs by
 * |u_ij| |chi-tilde| 20 ms, under 0.01 rad even with the start-up chi-tilde
 * of 0.3 1/m at 1.4 m/s. Why 3.5 sigma: the angle of a detection off the
 * truth exceeds x with probability exp(-x^2 / sigma_b^2) (sigma_b^2 / 2 per
 * axis), exp(-12.25) = 5e-6 at 3.5 sigma_b, 1.5e-5 with the prediction's own
 * ~0.3x error. A detection in a random direction falls within the gate with
 * probability (1 - cos gate) / 2: 0.02% / 0.05% / 0.12% (at 0.1 rad, the gate
 * before: 0.25%). What one that passes does: paper-1 with 5% outliers, seed
 * 1, an outlier inside 0.1 rad at t = 11.34 s took the scale error from
 * 0.02% to 18% and t_conv_s from 1.56 to 11.4 s; at 0.03 rad, t_conv_s
 * 1.562 s (clean 1.564 s).
 */
#define GATE_SIGMAS ADSE_R(3.5)
static bool gated(adse_agent_t *self, const adse_params_t *prm, adse_nbr_state_t *n, adse_vec3_t b, adse_real_t dt_s,
                  adse_real_t cos_gate)
{
    adse_vec3_t pred;
    if (!(prm->bearing_gate_rad > ADSE_R(0.0)) || !n->have_bearing) return false;
    if (!adse_v3_normalize(&pred, adse_v3_axpy(n->beta, dt_s, n->beta_rate), ADSE_R(0.5))) return false;
    if (adse_v3_dot(pred, b) >= cos_gate || n->gated_run >= prm->bearing_reacquire) {
        n->gated_run = 0u;
        return false;
    }
    n->gated_run++;
    self->counters.n_bearings_gated++;
    return true;
}

/*
 * Under stated noise (sigma_b > 0; not in the paper): the held bearing is a
 * filtered one. Between frames it is predicted with (7) and its variance grows
 * by beta_q (u_ij's error and chi's through (7)); a detection b is fused with
 * the Kalman gain g = var/(var + sigma_b^2). The innovation tests the
 * prediction: when |b - pred|^2 exceeds its expected 2 (var + sigma_b^2) (two
 * tangent axes), the variance is raised to match (covariance matching), so a
 * poor prediction (start-up chi, a manoeuvre) never holds the bearing back.
 * Why: (6) runs k_L = 100 on the bearings; fed the raw detections it passes
 * 0.5 deg of noise to the estimates (paper-1: e_L ~ 0.015, scale error spikes
 * over 1% to t = 20 s); fed these, ~0.3x the noise.
 */
/* Relative 1-sigma error of an estimate-based chi (a one-way edge: from the
 * pose estimates), in the prediction (7) of the filtered bearing. Why 1%: the
 * localized team's distances are that good (the target of t_scale_1pct_s);
 * paper-1 at 0.5 deg, 30 seeds: 0 gave one run over 1% at 20 s (lag of the
 * bearing on short one-way edges), 3% a t_scale_1pct_s median of 5.2 s, 1%
 * 2.1 s and every run under 1% at 20 s. */
#define CHI_EST_REL ADSE_R(0.01)
#define FUSE_NIS_MAX ADSE_R(2.0)
#define FUSE_NIS_FADE ADSE_R(0.1)
static void fuse(adse_nbr_state_t *n, const adse_params_t *prm, adse_vec3_t b, adse_real_t dt_s)
{
    const adse_real_t vb = ADSE_R(0.5) * prm->sfm.sigma_b * prm->sfm.sigma_b; /* per axis */
    adse_vec3_t pred, r;
    adse_real_t var = n->beta_var + dt_s * n->beta_q, nis, g;
    if (!adse_v3_normalize(&pred, adse_v3_axpy(n->beta, dt_s, n->beta_rate), ADSE_R(0.5))) pred = n->beta;
    r = adse_v3_sub(b, pred);
    nis = adse_v3_norm2(r) / (ADSE_R(2.0) * (var + vb));
    n->nis_avg += FUSE_NIS_FADE * (nis - n->nis_avg);
    if (n->nis_avg > FUSE_NIS_MAX) var = n->nis_avg * (var + vb) - vb;
    g = var / (var + vb);
    if (!adse_v3_normalize(&n->beta, adse_v3_axpy(pred, g, r), ADSE_R(0.5))) n->beta = b;
    n->beta_var = (ADSE_R(1.0) - g) * var;
}

/* The frame's bearings: a late frame (exposure before this tick) is advanced
 * by its lateness with the held bearing's rate (7). Detections of robots that
 * are not sensed neighbours are dropped and counted; outliers are gated. */
static uint32_t take_frame(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in, adse_real_t dt_s)
{
    const adse_real_t late_s = (adse_real_t)(in->t_us - in->frame_t_us) * ADSE_R(1e-6);
    const adse_real_t g = prm->bearing_gate_rad, gn = GATE_SIGMAS * prm->sfm.sigma_b;
    const adse_real_t cos_gate = g > ADSE_R(0.0) ? ADSE_COS(gn > ADSE_R(0.0) ? ADSE_SQRT(g * g + gn * gn) : g)
                                                 : ADSE_R(1.0);
    uint32_t taken = 0u; /* bit s: slot s's bearing came from this frame */
    int k;
    for (k = 0; k < (int)in->n_bearings; ++k) {
        const int s = adse_agent_slot(self, in->bearing[k].id);
        adse_nbr_state_t *n;
        adse_vec3_t b = in->bearing[k].beta;
        if (s < 0 || (self->cfg.nbr[s].flags & ADSE_NBR_SENSES) == 0u) {
            self->counters.n_bearings_unknown++;
            continue;
        }
        n = &self->nbr[s];
        if (prm->predict_bearings && n->have_bearing) b = adse_v3_axpy(b, late_s, n->beta_rate);
        if (gated(self, prm, n, in->bearing[k].beta, dt_s, cos_gate)) continue;
        if (!adse_v3_normalize(&b, b, ADSE_R(0.5))) b = in->bearing[k].beta;
        if (prm->sfm.sigma_b > ADSE_R(0.0) && n->have_bearing) {
            fuse(n, prm, b, dt_s);
        } else {
            n->beta = b;
            n->beta_var = ADSE_R(0.5) * prm->sfm.sigma_b * prm->sfm.sigma_b;
        }
        n->beta_meas = b;
        n->have_bearing = true;
        n->frame_t_us = in->frame_t_us;
        taken |= 1u << s;
    }
    self->last_frame_t_us = in->frame_t_us;
    self->counters.n_frames++;
    return taken;
}

void adse_agent_take_bearings(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in,
                              adse_tick_t *t)
{
    const uint32_t taken = in->has_frame ? take_frame(self, prm, in, t->mv.dt_s) : 0u;
    int k;
    t->taken = taken;
    /* the others: the held bearing propagated with (7) */
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        adse_nbr_state_t *n = &self->nbr[k];
        if (!n->have_bearing || !prm->predict_bearings || (taken & (1u << k)) != 0u) continue;
        {
            const adse_vec3_t p = adse_v3_axpy(n->beta, t->mv.dt_s, n->beta_rate);
            (void)adse_v3_normalize(&n->beta, p, ADSE_R(0.5));
            n->beta_var += t->mv.dt_s * n->beta_q;
        }
    }
}

/* ------------------------------------------------------------------ the pass */

/* Everything a neighbour's last message says, extrapolated to now. */
typedef struct {
    bool held;         /* a message at all: what the observer (8) runs on ('Stale neighbours') */
    bool fresh;        /* a message not older than max_msg_age_us: the couplings use it */
    int64_t age_us;    /* its age [us] */
    adse_real_t age_s; /* its age [s] */
    adse_pose_t pose;
    adse_vec3_t u_b;   /* its velocity as sent (its yaw frame) */
    adse_vec3_t u_now; /* the same advanced over the age with its acceleration ('Latency') */
    adse_real_t w;
    bool has_beta_back;    /* the neighbour measures us */
    bool back_old;         /* it does, but its bearing of us is past max_msg_age_us ('Frames') */
    adse_vec3_t beta_back; /* beta_ji, its yaw frame */
    adse_real_t chi_back;  /* chi_hat the neighbour estimates of our edge, 0 if none */
} nbr_view_t;

static void view_of(nbr_view_t *v, const adse_nbr_state_t *n, int64_t now_us, const adse_params_t *prm)
{
    adse_real_t age_s;
    v->has_beta_back = false;
    v->back_old = false;
    v->beta_back = adse_v3_zero();
    v->chi_back = ADSE_R(0.0);
    /* the age from our clock only (adse/agent.h, 'Clocks') */
    const int64_t age_us = now_us - (n->msg.t_us + n->off_us) + prm->link_latency_us;
    v->held = n->have_msg;
    v->fresh = n->have_msg && age_us <= prm->max_msg_age_us;
    v->age_us = age_us;
    if (!v->held) {
        v->age_s = ADSE_R(0.0);
        v->pose.p = adse_v3_zero();
        v->pose.psi = ADSE_R(0.0);
        v->u_b = v->u_now = adse_v3_zero();
        v->w = ADSE_R(0.0);
        return;
    }
    /* Latency compensation (adse/agent.h, 'Latency'): the estimate travels
     * with the sender's motion Rz(psi_hat) u_b, w (the feed-forward of (6),
     * which the message's p_dot / psi_dot carry), not with its total rate: the
     * correction part decays within 1 / (k_L s) (10 ms on a 1 m edge), and
     * continued over an age longer than that it overshoots, which this
     * agent's own correction then doubles (paper-1 at 20 ms latency diverged
     * at 18 s). */
    age_s = (adse_real_t)(age_us < 0 ? 0 : age_us) * ADSE_R(1e-6);
    v->age_s = age_s;
    v->pose.p = adse_v3_axpy(n->msg.pose.p, age_s, n->msg.p_dot);
    v->pose.psi = adse_wrap_pi(n->msg.pose.psi + age_s * n->msg.psi_dot);
    v->u_b = n->msg.u_b;
    /* the acceleration no further than max_msg_age_us ('Stale neighbours') */
    v->u_now = adse_v3_axpy(n->msg.u_b, v->fresh ? age_s : (adse_real_t)prm->max_msg_age_us * ADSE_R(1e-6),
                            n->msg.u_dot);
    v->w = n->msg.w;
    /* a back bearing from an earlier frame than the pose ('Frames') ages from
     * its own frame, and is dropped past max_msg_age_us; one as old as the
     * held message is as good as the rest of it ('Stale neighbours') */
    if (n->msg.has_back && (n->msg.back_lag_us == 0u || age_us + (int64_t)n->msg.back_lag_us <= prm->max_msg_age_us)) {
        const int64_t back_us = age_us + (int64_t)n->msg.back_lag_us;
        const adse_real_t back_s = (adse_real_t)(back_us < 0 ? 0 : back_us) * ADSE_R(1e-6);
        const adse_vec3_t b = adse_v3_axpy(n->msg.beta_back, back_s, n->msg.beta_back_rate);
        v->has_beta_back = adse_v3_normalize(&v->beta_back, b, ADSE_R(0.5));
        v->chi_back = n->msg.chi_back;
    } else {
        v->back_old = n->msg.has_back;
    }
}

/* 1 / max(|p_hat_j - p_hat_i|, d_min): the inverse distance of our estimate. */
static adse_real_t chi_estimate(const nbr_view_t *v, adse_pose_t self, const adse_params_t *prm)
{
    const adse_real_t d = adse_v3_norm(adse_v3_sub(v->pose.p, self.p));
    return ADSE_R(1.0) / (d > prm->loc.d_min ? d : prm->loc.d_min);
}

/* Inverse distance to a neighbour: our observer, its observer, else the estimate. */
static adse_real_t chi_of(const adse_nbr_state_t *n, const nbr_view_t *v, adse_pose_t self, const adse_params_t *prm,
                          bool *metric)
{
    *metric = true;
    if (n->sfm_active) return n->sfm.chi_hat;
    if (v->chi_back > ADSE_R(0.0)) return v->chi_back;
    *metric = false;
    return chi_estimate(v, self, prm);
}

/* psi_ij' = w_j - w_i: the last value carried on with the measured yaw rates. */
static void carry_yaw(adse_nbr_state_t *n, const nbr_view_t *v, const adse_tick_t *t)
{
    if (n->psi_valid) n->psi_ij = adse_wrap_pi(n->psi_ij + t->mv.dt_s * (v->w - t->w_i));
}

/* Relative yaw psi_ij on a reciprocal edge from (beta_ij, beta_ji) (Sect. III-C). */
static void relative_yaw(adse_agent_t *self, const adse_params_t *prm, adse_nbr_state_t *n, const nbr_view_t *v,
                         adse_tick_t *t)
{
    if (n->reciprocal && n->have_bearing && v->held && (!v->fresh || v->back_old)) {
        /* stale, or only its bearing of us is ('Frames'): carried, not recomputed from an old
         * beta_ji ('Stale neighbours') */
        carry_yaw(n, v, t);
        return;
    }
    if (!(n->reciprocal && n->have_bearing && v->fresh && v->has_beta_back)) {
        n->psi_valid = false;
        return;
    }
    if (adse_relyaw(&n->psi_ij, n->beta, v->beta_back, prm->relyaw_min_xy) == ADSE_OK) {
        n->psi_valid = true;
        return;
    }
    /* Undefined with a bearing along +-z. Not guessed: the last measured value
     * is carried on until the geometry allows again. */
    carry_yaw(n, v, t);
    self->counters.n_relyaw_degenerate++;
    t->result = ADSE_W_DEGENERATE;
}

/*
 * The edge's share of E for the gate (16). Not in the paper: E (10) sees
 * chi-tilde only once the observer's (xi_v, chi-tilde) loop of (17), of
 * bandwidth sqrt(alpha lambda), has responded, so an edge that has not yet
 * been excited reads as converged (E ~ 0) and (16) stops the very motion that
 * would excite it: paper-4 from w_lambda(0) = 0 took 2.73 s, from 0.1 never
 * converged. Until int sqrt(alpha lambda) dt reaches ADSE_ENERGY_SETTLE (the
 * loop's transient down to e^-5) the edge counts as E_hi: not converged.
 */
static adse_real_t edge_energy(adse_nbr_state_t *n, const adse_params_t *prm, adse_real_t dt_s)
{
    const adse_real_t e = adse_energy_value(&n->energy);
    if (n->settle < ADSE_ENERGY_SETTLE) {
        n->settle += dt_s * ADSE_SQRT(prm->sfm.alpha * n->sfm.lambda);
        return e > prm->E_hi ? e : prm->E_hi;
    }
    return e;
}

/* SfM observer (8) and innovation energy (10) on an owned edge. */
static void observe_edge(adse_agent_t *self, const adse_params_t *prm, int k, const nbr_view_t *v, adse_vec3_t u_ij,
                         adse_tick_t *t)
{
    adse_nbr_state_t *n = &self->nbr[k];
    const bool noisy = prm->sfm.sigma_b > ADSE_R(0.0); /* adse/sfm.h, "Under noise" */
    adse_status_t st;
    if (!n->sfm_active) {
        /* Sect. V: chi_hat(t0) comes from q_hat(t0) */
        if (noisy)
            adse_sfm_kf_init(&n->sfm, &prm->sfm, n->beta, chi_estimate(v, self->pose, prm));
        else
            adse_sfm_init(&n->sfm, &prm->sfm, n->beta, chi_estimate(v, self->pose, prm));
        n->sfm_active = true;
    }
    if (noisy) {
        st = adse_sfm_kf_predict(&n->sfm, &prm->sfm, n->beta, u_ij, t->w_i, t->mv.dt_s);
        if ((t->taken & (1u << k)) != 0u) {
            const adse_status_t su = adse_sfm_kf_update(&n->sfm, &prm->sfm, n->beta_meas);
            if (su != ADSE_OK) st = su;
        }
    } else {
        st = adse_sfm_step(&n->sfm, &prm->sfm, n->beta, u_ij, t->w_i, t->mv.dt_s);
    }
    adse_tick_note(t, st, ADSE_W_DEGENERATE, &self->counters.n_sfm_degenerate);
    adse_tick_note(t, st, ADSE_W_CLAMPED, &self->counters.n_chi_clamped);
    adse_energy_push(&n->energy, adse_v3_norm2(n->sfm.xi), t->dt_us);
    t->energy_sum += edge_energy(n, prm, t->mv.dt_s);
}

/* This neighbour's terms of (6) and of the formation law (fresh data only). */
static void add_terms(const adse_agent_t *self, const adse_params_t *prm, int k, const nbr_view_t *v,
                      adse_real_t psi_ij, adse_real_t chi, bool metric, adse_tick_t *t)
{
    const adse_nbr_state_t *n = &self->nbr[k];
    const adse_nbr_config_t *nc = &self->cfg.nbr[k];
    const bool senses = (nc->flags & ADSE_NBR_SENSES) != 0u && n->have_bearing;
    const bool sensed = (nc->flags & ADSE_NBR_SENSED) != 0u && v->has_beta_back;
    if ((t->uses & ADSE_MOTION_USES_FORMATION) != 0u) {
        /* distances from our own estimate (Sect. IV-B) */
        const adse_real_t chi_F = chi_estimate(v, self->pose, prm);
        if (senses) adse_formation_add_out(&t->mv.u_F, &t->mv.w_F, n->beta, nc->beta_des, chi_F, prm->k_F);
        if (sensed) adse_formation_add_in(&t->mv.u_F, v->beta_back, nc->beta_des_in, chi_F, psi_ij, prm->k_F);
    }
    if (senses) {
        t->loc_out[t->n_out].nbr = v->pose;
        t->loc_out[t->n_out].beta_meas = n->beta;
        t->loc_out[t->n_out].age_s = v->age_s;
        t->n_out++;
    }
    if (sensed) {
        t->loc_in[t->n_in].nbr = v->pose;
        t->loc_in[t->n_in].beta_meas = v->beta_back;
        t->loc_in[t->n_in].age_s = v->age_s;
        t->n_in++;
    }
    if (n->reciprocal && metric) {
        t->loc_dist[t->n_dist].p_nbr = v->pose.p;
        t->loc_dist[t->n_dist].d = ADSE_R(1.0) / chi;
        t->loc_dist[t->n_dist].age_s = v->age_s;
        t->n_dist++;
    }
}

/* One neighbour: relative yaw, u_ij, SfM (8) + energy (10), lambda (11), the
 * held bearing's rate (7), its terms of (6) and of the formation law. */
static void edge(adse_agent_t *self, const adse_params_t *prm, int k, int64_t now_us, adse_tick_t *t)
{
    adse_nbr_state_t *n = &self->nbr[k];
    nbr_view_t v;
    adse_real_t psi_ij, chi, c_ij, s_ij;
    bool metric;
    view_of(&v, n, now_us, prm);
    if (n->have_msg && !v.fresh) self->counters.n_msgs_ignored++;
    if (v.fresh) {
        /* each channel's state ages from its own frame ('Frames'); the oldest one
         * used is what the consensus's age bound is about: older than
         * cons_hold_max ticks, i.e. more than that many ticks when rounded up */
        int64_t oldest = v.age_us;
        int c;
        t->fresh |= 1u << k;
        t->cons_skip[k] = 0u;
        for (c = 0; n->msg.cons_lagging != 0u && c < ADSE_CONS_CHANNELS; ++c) {
            const int64_t age = v.age_us + (int64_t)n->msg.cons_lag_us[c];
            if ((n->msg.cons_lagging & (1u << c)) == 0u) continue;
            if (n->msg.cons_lag_us[c] == ADSE_LAG_NEVER || age > prm->max_msg_age_us)
                t->cons_skip[k] = (uint8_t)(t->cons_skip[k] | (1u << c));
            else if (age > oldest)
                oldest = age;
        }
        if (oldest > (int64_t)self->cons_hold_max * prm->tick_us) t->stale = true;
    }
    relative_yaw(self, prm, n, &v, t);
    psi_ij = n->psi_valid ? n->psi_ij : v.pose.psi - self->pose.psi; /* estimate-based fallback */
    adse_sincos(psi_ij, &s_ij, &c_ij);
    t->u_ij[k] = adse_v3_sub(adse_v3_rotz_cs(c_ij, s_ij, v.u_b), t->u_i);

    /* the observer (8) pairs the bearing and our velocity of now with the
     * neighbour's velocity of now (adse/agent.h, 'Latency'); lambda (11) and
     * (7) take it as sent */
    if (n->owner && n->psi_valid) {
        observe_edge(self, prm, k, &v, adse_v3_sub(adse_v3_rotz_cs(c_ij, s_ij, v.u_now), t->u_i), t);
    }
    if (n->reciprocal && n->psi_valid) {
        n->lambda = adse_observ_lambda(n->beta, t->u_ij[k]);
        if (n->owner) t->lambda_pow_sum += adse_observ_pow(n->lambda, prm->p, prm->lambda_floor, NULL);
    }
    /* rate of the held bearing for the next ticks, (7) */
    chi = chi_of(n, &v, self->pose, prm, &metric);
    if (n->have_bearing) {
        const adse_vec3_t pu = adse_v3_project(n->beta, t->u_ij[k]);
        n->beta_rate = adse_v3_add(adse_v3_neg(adse_v3_scale(adse_v3_skew_e3(n->beta), t->w_i)),
                                   adse_v3_scale(pu, chi));
        if (prm->sfm.sigma_b > ADSE_R(0.0)) {
            /* chi's variance: our observer's, else (the neighbour's observer,
             * whose variance is not sent, or our estimate) CHI_EST_REL */
            const adse_real_t rel = CHI_EST_REL * chi;
            const adse_real_t var_chi = n->sfm_active ? n->sfm.P[3][3] : rel * rel;
            n->beta_q = chi * chi * prm->sfm.sigma_u * prm->sfm.sigma_u + adse_v3_norm2(pu) * var_chi;
        }
    }
    if (v.fresh) add_terms(self, prm, k, &v, psi_ij, chi, metric, t);
}

/* One view (message extrapolated to now) at a time: holding the views of all
 * neighbours would not fit the tick's stack budget. */
void adse_agent_edges(adse_agent_t *self, const adse_params_t *prm, int64_t now_us, adse_tick_t *t)
{
    int k;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) edge(self, prm, k, now_us, t);
}
