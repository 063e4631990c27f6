/*
 * agent.c - one agent's tick as the paper's sequence of phases (adse/agent.h;
 * the phases are in the files agent_tick.h lists), and its initialisation.
 *
 * Everything the step reads is validated before anything is written, so a
 * rejected tick leaves the state byte-for-byte unchanged without copying it
 * (the state is several KiB; the firmware stack budget is 1.5 KiB).
 */
#include "agent_tick.h"

#include <math.h>
#include <string.h>

#include "rng.h"

/* ------------------------------------------------------------------ init */

/* Neighbour k of cfg: a valid id, not ours, not one of the k before it. */
static adse_status_t check_nbr(const adse_params_t *prm, const adse_agent_config_t *cfg, int k)
{
    const bool formation = (adse_motion_uses(prm->motion) & ADSE_MOTION_USES_FORMATION) != 0u;
    const adse_nbr_config_t *n = &cfg->nbr[k];
    int j;
    if ((int)n->id >= prm->n_agents || n->id == cfg->id) return ADSE_E_PARAM;
    for (j = 0; j < k; ++j) {
        if (cfg->nbr[j].id == n->id) return ADSE_E_PARAM;
    }
    if ((n->flags & (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) == 0u || (n->flags & ~3u) != 0u) return ADSE_E_PARAM;
    if (!adse_v3_isfinite(n->beta_des) || !adse_v3_isfinite(n->beta_des_in)) return ADSE_E_PARAM;
    if (formation) {
        /* the desired formation: a unit bearing for every edge we take part in */
        if ((n->flags & ADSE_NBR_SENSES) != 0u && adse_agent_check_bearing(n->beta_des, prm) != ADSE_OK) {
            return ADSE_E_PARAM;
        }
        if ((n->flags & ADSE_NBR_SENSED) != 0u && adse_agent_check_bearing(n->beta_des_in, prm) != ADSE_OK) {
            return ADSE_E_PARAM;
        }
    }
    return ADSE_OK;
}

static adse_status_t check_config(const adse_params_t *prm, const adse_agent_config_t *cfg)
{
    int k;
    if ((int)cfg->id >= prm->n_agents || cfg->n_nbrs > ADSE_MAX_NEIGHBORS) return ADSE_E_PARAM;
    if (!adse_v3_isfinite(cfg->pose0.p) || !isfinite(cfg->pose0.psi) || !adse_v3_isfinite(cfg->u0_b)) {
        return ADSE_E_PARAM;
    }
    for (k = 0; k < (int)cfg->n_nbrs; ++k) {
        if (check_nbr(prm, cfg, k) != ADSE_OK) return ADSE_E_PARAM;
    }
    return ADSE_OK;
}

adse_status_t adse_agent_init(adse_agent_t *self, const adse_params_t *prm, const adse_agent_config_t *cfg)
{
    adse_vec3_t dir;
    int k, c;
    ADSE_ASSERT(self != NULL && prm != NULL && cfg != NULL);
    if (adse_params_check(prm) != ADSE_OK || check_config(prm, cfg) != ADSE_OK) return ADSE_E_PARAM;

    memset(self, 0, sizeof *self);
    self->cfg = *cfg;
    self->cons_hold_max = (int32_t)adse_params_cons_hold_max(prm);
    self->pose = cfg->pose0;
    self->pose.psi = adse_wrap_pi(cfg->pose0.psi);
    self->motion.rng = cfg->seed ^ (0xA5E0000000000000ull | (uint64_t)cfg->id);
    for (k = 0; k < (int)cfg->n_nbrs; ++k) {
        adse_nbr_state_t *n = &self->nbr[k];
        n->reciprocal = (cfg->nbr[k].flags & (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) ==
                        (ADSE_NBR_SENSES | ADSE_NBR_SENSED);
        /* footnote 2: the lower id runs the observer of a reciprocal edge */
        n->owner = n->reciprocal && cfg->id < cfg->nbr[k].id;
        (void)adse_energy_init(&n->energy, prm->energy_window_us);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) adse_consensus_init(&self->cons[c], ADSE_R(0.0));
    self->lambda_pow_avg = ADSE_R(1.0); /* e^0: that channel runs in ln */
    /* the initial direction: given, else drawn from the agent's stream (always
     * drawn when not given, whatever the mode, so the stream does not depend on it) */
    if (!adse_v3_normalize(&dir, cfg->u0_b, ADSE_R(1e-6))) dir = adse_rng_unit(&self->motion.rng);
    adse_motion_start(prm->motion, &self->motion, prm, dir);
    self->last_frame_t_us = INT64_MIN;
    self->magic = AGENT_MAGIC;
    return ADSE_OK;
}

/* ------------------------------------------------------------------ the tick */

/* Phase 6: the localization filter (6). The pose published for this tick is
 * the estimate at t_us, with the rate computed from this tick's measurements;
 * the state then advances to the next tick (explicit Euler). Receivers
 * extrapolate it by its age. */
static void localize(adse_agent_t *self, const adse_params_t *prm, adse_tick_t *t)
{
    adse_loc_rate_t rate;
    adse_status_t st;
    t->pose_now = self->pose;
    st = adse_loc_step(&self->pose, &rate, &prm->loc, t->u_i, t->w_i, t->loc_out, t->n_out, t->loc_in, t->n_in,
                       t->loc_dist, t->n_dist, t->mv.dt_s);
    adse_tick_note(t, st, ADSE_W_CLAMPED, &self->counters.n_loc_substep_limited);
    adse_tick_note(t, st, ADSE_W_DEGENERATE, &self->counters.n_loc_degenerate);
    if (st >= 0) {
        self->p_dot = rate.p_dot;
        self->psi_dot = rate.psi_dot;
    }
}

/* The azimuth (own yaw frame) of the middle of the smallest arc that holds
 * the azimuths of the sensed neighbours: their held bearings, else (never
 * seen: out of view from the start) the direction of their estimates. 0 when
 * there is none. adse/agent.h, 'Field of view'. */
static adse_real_t view_centre(const adse_agent_t *self)
{
    adse_real_t az[ADSE_MAX_NEIGHBORS], gap = ADSE_R(-1.0), centre = ADSE_R(0.0);
    int n = 0, k, i;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        const adse_nbr_state_t *nb = &self->nbr[k];
        adse_real_t a;
        if ((self->cfg.nbr[k].flags & ADSE_NBR_SENSES) == 0u) continue;
        if (nb->have_bearing) {
            a = ADSE_ATAN2(nb->beta.y, nb->beta.x);
        } else if (nb->have_msg) {
            const adse_vec3_t d = adse_v3_sub(nb->msg.pose.p, self->pose.p);
            a = adse_wrap_pi(ADSE_ATAN2(d.y, d.x) - self->pose.psi);
        } else {
            continue;
        }
        for (i = n++; i > 0 && az[i - 1] > a; --i) az[i] = az[i - 1]; /* insertion: sorted */
        az[i] = a;
    }
    if (n <= 1) return n == 1 ? az[0] : ADSE_R(0.0);
    /* the largest gap between neighbouring azimuths (around the circle); the arc is the rest */
    for (i = 0; i < n; ++i) {
        const adse_real_t a = az[i], b = i + 1 < n ? az[i + 1] : az[0] + ADSE_R(2.0) * ADSE_PI;
        if (b - a > gap) {
            gap = b - a;
            centre = a + ADSE_R(0.5) * gap + ADSE_PI; /* opposite the middle of the gap */
        }
    }
    return adse_wrap_pi(centre);
}

/* Phase 7: the motion mode, then (a camera with a stated field of view) the
 * yaw toward the sensed neighbours (adse/agent.h, 'Field of view'). */
static void move(adse_agent_t *self, const adse_params_t *prm, adse_tick_t *t)
{
    const adse_status_t st = adse_motion_step(prm->motion, &self->motion, prm, &t->mv, &self->counters.motion);
    if (st != ADSE_OK) t->result = st;
    if (prm->camera_fov_rad > ADSE_R(0.0)) {
        adse_real_t a = view_centre(self);
        if (a > prm->camera_fov_rad) a = prm->camera_fov_rad;
        if (a < -prm->camera_fov_rad) a = -prm->camera_fov_rad;
        self->motion.w_cmd += prm->k_yaw_fov * a;
    }
}

/* A tick after a gap beyond max_dt_us: one nominal tick; the neighbours' held
 * messages (and with them their clock offsets) dropped. */
static void resume(adse_agent_t *self, const adse_params_t *prm, adse_tick_t *t)
{
    int k;
    t->dt_us = prm->tick_us;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) self->nbr[k].have_msg = false;
    self->counters.n_resumed++;
}

adse_status_t adse_agent_step(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in,
                              adse_agent_output_t *out)
{
    adse_tick_t t;
    adse_status_t st;
    bool resumed, send;

    ADSE_ASSERT(self != NULL && prm != NULL && in != NULL && out != NULL);
    st = adse_agent_validate_input(self, prm, in); /* 1. reject => nothing changed */
    if (st != ADSE_OK) return st;

    /* the scratch's sums and counts start at zero; its arrays are written before they are read */
    t.uses = adse_motion_uses(prm->motion);
    t.fresh = 0u;
    t.stale = false;
    t.result = ADSE_OK;
    t.lambda_pow_sum = ADSE_R(0.0);
    t.energy_sum = ADSE_R(0.0);
    t.n_out = t.n_in = t.n_dist = 0;
    t.dt_us = self->started ? in->t_us - self->t_prev_us : prm->tick_us;
    resumed = t.dt_us > prm->max_dt_us;
    if (resumed) resume(self, prm, &t); /* adse/agent.h, 'Time gaps' */
    t.mv.dt_s = (adse_real_t)t.dt_us * ADSE_R(1e-6);
    t.mv.u_F = adse_v3_zero();
    t.mv.w_F = ADSE_R(0.0);
    t.u_i = in->u_b;
    t.w_i = in->w;

    adse_agent_intake(self, prm, in);            /* 2. messages */
    adse_agent_take_bearings(self, prm, in, &t); /* 3. frame or (7) */
    adse_agent_edges(self, prm, in->t_us, &t);   /* 4. per neighbour: (7)-(11), terms of (6) */
    adse_agent_global(self, prm, &t);            /* 5. consensus [31], lambda-bar, (14) */
    localize(self, prm, &t);                     /* 6. (6) */
    move(self, prm, &t);                         /* 7. (12) / random / formation / (13)-(16) */

    send = !self->started || in->t_us - self->t_sent_us >= prm->broadcast_period_us - prm->tick_us / 2;
    self->t_prev_us = in->t_us;
    self->started = true;
    self->seq++;
    self->counters.n_ticks++;
    adse_agent_emit(self, prm, &t, in->t_us, out); /* 8. message, telemetry */
    out->send = send;
    if (send) { /* what the neighbours will hold of us: adse/agent.h, 'Broadcast' */
        memcpy(self->cons_sent, self->cons, sizeof self->cons);
        self->t_sent_us = in->t_us;
    }
    if (t.stale) self->counters.n_stale++;
    /* the resume first: its warning names the others' cause; then the link's, before the numerical ones */
    if (resumed) return ADSE_W_RESUMED;
    return t.stale ? ADSE_W_STALE : t.result;
}
