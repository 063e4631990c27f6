/*
 * agent.c - one agent's 500 Hz tick, composed from the modules (design.md
 * sect. 2-3). The contract is in adse/agent.h; this file explains the wiring.
 *
 * Everything the step reads is validated before anything is written, so a
 * rejected tick leaves the state byte-for-byte unchanged without copying it
 * (the state is several KiB; the firmware stack budget is 1.5 KiB).
 */
#include "adse/agent.h"

#include <math.h>
#include <string.h>

#include "adse/relyaw.h"

#define AGENT_MAGIC 0xAD5E0A61u
/* Time stamps are accepted in [0, 2^62] us (146,000 years): differences of two
 * accepted stamps can then never overflow int64_t, whatever arrives on the wire. */
#define T_MAX_US ((int64_t)1 << 62)

static bool t_ok(int64_t t_us) { return t_us >= 0 && t_us <= T_MAX_US; }

static bool formation_mode(adse_motion_t m)
{
    return m == ADSE_MOTION_FORMATION || m == ADSE_MOTION_FORMATION_ACTIVE;
}

static adse_status_t check_bearing(adse_vec3_t b, const adse_params_t *prm);

/* ------------------------------------------------------------------ params */

void adse_params_default(adse_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    memset(prm, 0, sizeof *prm);
    prm->n_agents = 6;
    prm->motion = ADSE_MOTION_ACTIVE;
    prm->tick_us = 2000;
    prm->max_dt_us = 100000;
    prm->max_msg_age_us = 100000;
    prm->bearing_norm_tol = ADSE_R(1e-3);
    prm->bearing_zero = ADSE_R(1e-3);
    prm->relyaw_min_xy = ADSE_R(0.05);
    prm->predict_bearings = true;
    prm->p = ADSE_R(-5.0);
    /* lambda^p spans floor^p .. (8 nu*)^p: with floor 1e-2 m^2/s^2 (200x below the
     * largest lambda at nu* = 0.25) that is 1e10 .. 1, within what the float
     * consensus states can average without their rounding swamping the small
     * values (a floor of 1e-6 left lambda-bar estimates wrong by 5-20x for
     * seconds after the start, when every lambda is 0). Below 1e-2 the edge is
     * unobservable for practical purposes anyway. */
    prm->lambda_floor = ADSE_R(1e-2);
    prm->energy_window_us = 1000000;
    /* (6): k_L = 100, k_d = 1 (Sect. V) */
    prm->loc.k_L = ADSE_R(100.0);
    prm->loc.k_d = ADSE_R(1.0);
    prm->loc.d_min = ADSE_R(0.1);
    prm->loc.max_substeps = 16;
    /* (8): alpha = 10, C = diag(2 sqrt(alpha lambda), 10, 10) (Sect. V) */
    prm->sfm.alpha = ADSE_R(10.0);
    prm->sfm.h = ADSE_R(10.0);
    prm->sfm.chi_min = ADSE_R(0.01);   /* 100 m: beyond any camera's range for these vehicles */
    prm->sfm.chi_max = ADSE_R(10.0);   /* 0.1 m: closer than two airframes can be */
    prm->sfm.lambda_floor = ADSE_R(1e-6);
    /* (12): k_nu = 10, nu* = 0.25, k_lambda = 15 (Sect. V) */
    prm->active.k_nu = ADSE_R(10.0);
    prm->active.nu_star = ADSE_R(0.25);
    prm->active.k_lambda = ADSE_R(15.0);
    /* [31]: fast enough to track lambda-bar over a few ticks of latency, inside
     * the Euler bounds of adse_consensus_params_check at 2 ms for degree <= 6. */
    prm->cons.gamma = ADSE_R(100.0);
    prm->cons.k_p = ADSE_R(10.0);
    prm->cons.k_i = ADSE_R(10.0);
    /* E and the sum (14) feed only the gate (16) and (15), whose time constant
     * is 1/k_w = 1 s: they need no fast start-up, and the estimates' disagreement
     * grows with gamma (consensus.h). Measured at the end of paper-4, where the
     * sum (14) nearly cancels: 1.8% at gamma 100, 0.7% at 20 (E: 2.3%, 0.4%). */
    prm->cons_outer = prm->cons;
    prm->cons_outer.gamma = ADSE_R(20.0);
    /* case 2: the direction decorrelates in ~1 s, slow enough that the
     * vehicles keep the commanded speed (measured mean 0.69 of 0.707 m/s) */
    prm->random_turn = ADSE_R(1.0);
    /* (13)-(16) (Sect. V) */
    prm->k_F = ADSE_R(4.0);
    prm->u_F_max = ADSE_R(2.0);
    prm->nullspace.k_w = ADSE_R(1.0);
    prm->nullspace.gamma = ADSE_R(0.05);
    prm->nullspace.k_lambda = ADSE_R(2.0);
    /* Not in the paper: the formation's rotation rate bound. Measured on the
     * 6-DOF vehicles (host_sim paper-4): with the bound at 1 rad/s (15) drives
     * w_lambda to it and the velocity loops' lag turns the rotation into a
     * bearing error (e_F up by 0.7, against 0.15 at 0.6 rad/s). */
    prm->nullspace.w_max = ADSE_R(0.6);
    prm->nullspace.w0 = ADSE_R(0.0);
    prm->E_lo = ADSE_R(1e-4);
    prm->E_hi = ADSE_R(1e-3);
}

static bool pos_finite(adse_real_t x) { return isfinite(x) && x > ADSE_R(0.0); }

adse_status_t adse_params_check(const adse_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    if (prm->n_agents < 2 || prm->n_agents > ADSE_MAX_AGENTS) return ADSE_E_PARAM;
    if (prm->motion != ADSE_MOTION_HOLD && prm->motion != ADSE_MOTION_ACTIVE && prm->motion != ADSE_MOTION_RANDOM &&
        prm->motion != ADSE_MOTION_FORMATION && prm->motion != ADSE_MOTION_FORMATION_ACTIVE) {
        return ADSE_E_PARAM;
    }
    if (prm->tick_us <= 0 || prm->max_dt_us < prm->tick_us || prm->max_msg_age_us <= 0) return ADSE_E_PARAM;
    if (!pos_finite(prm->bearing_norm_tol) || prm->bearing_norm_tol >= ADSE_R(0.5)) return ADSE_E_PARAM;
    if (!pos_finite(prm->bearing_zero) || prm->bearing_zero >= ADSE_R(0.5)) return ADSE_E_PARAM;
    if (!pos_finite(prm->relyaw_min_xy) || prm->relyaw_min_xy >= ADSE_R(1.0)) return ADSE_E_PARAM;
    if (!isfinite(prm->p) || prm->p >= ADSE_R(0.0) || !pos_finite(prm->lambda_floor)) return ADSE_E_PARAM;
    /* the largest possible sum of floored powers must stay finite */
    if (!isfinite(ADSE_POW(prm->lambda_floor, prm->p) * (adse_real_t)(ADSE_MAX_AGENTS * ADSE_MAX_NEIGHBORS))) {
        return ADSE_E_PARAM;
    }
    if (prm->energy_window_us <= 0 || prm->energy_window_us > ADSE_ENERGY_WINDOW_MAX_US ||
        prm->energy_window_us % ADSE_ENERGY_BLOCKS != 0) {
        return ADSE_E_PARAM;
    }
    if (adse_loc_params_check(&prm->loc) != ADSE_OK) return ADSE_E_PARAM;
    if (adse_sfm_params_check(&prm->sfm) != ADSE_OK) return ADSE_E_PARAM;
    if (adse_active_params_check(&prm->active) != ADSE_OK) return ADSE_E_PARAM;
    if (adse_consensus_params_check(&prm->cons, (adse_real_t)prm->tick_us * ADSE_R(1e-6), ADSE_MAX_NEIGHBORS) !=
        ADSE_OK) {
        return ADSE_E_PARAM;
    }
    if (adse_consensus_params_check(&prm->cons_outer, (adse_real_t)prm->tick_us * ADSE_R(1e-6),
                                    ADSE_MAX_NEIGHBORS) != ADSE_OK) {
        return ADSE_E_PARAM;
    }
    if (!isfinite(prm->random_turn) || prm->random_turn < ADSE_R(0.0)) return ADSE_E_PARAM;
    if (!pos_finite(prm->k_F) || !pos_finite(prm->u_F_max) || adse_nullspace_params_check(&prm->nullspace) != ADSE_OK) return ADSE_E_PARAM;
    /* explicit Euler of (15) at the longest accepted tick */
    if (!(prm->nullspace.k_w * (adse_real_t)prm->max_dt_us * ADSE_R(1e-6) < ADSE_R(2.0))) return ADSE_E_PARAM;
    if (!isfinite(prm->E_lo) || prm->E_lo < ADSE_R(0.0) || !isfinite(prm->E_hi) || !(prm->E_hi > prm->E_lo)) {
        return ADSE_E_PARAM;
    }
    return ADSE_OK;
}

/* ------------------------------------------------------------------ rng */

/* splitmix64: the agent's own stream, so adding an agent changes no other's. */
static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in (0, 1). */
static adse_real_t rng_uniform(uint64_t *s)
{
    return ((adse_real_t)(rng_next(s) >> 40) + ADSE_R(0.5)) * ADSE_R(5.9604644775390625e-08); /* 2^-24 */
}

/* Standard normal (Box-Muller, one of the pair). */
static adse_real_t rng_normal(uint64_t *s)
{
    const adse_real_t u1 = rng_uniform(s), u2 = rng_uniform(s);
    return ADSE_SQRT(ADSE_R(-2.0) * ADSE_LOG(u1)) * ADSE_COS(ADSE_R(2.0) * ADSE_PI * u2);
}

static adse_vec3_t rng_unit(uint64_t *s)
{
    adse_vec3_t v;
    do {
        /* one draw per statement: argument evaluation order is unspecified in
         * C, and host and target compilers do differ */
        const adse_real_t x = rng_normal(s);
        const adse_real_t y = rng_normal(s);
        const adse_real_t z = rng_normal(s);
        v = adse_v3(x, y, z);
    } while (!adse_v3_normalize(&v, v, ADSE_R(1e-3)));
    return v;
}

/* ------------------------------------------------------------------ init */

static int slot_of(const adse_agent_t *self, uint8_t id)
{
    int k;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        if (self->cfg.nbr[k].id == id) return k;
    }
    return -1;
}

adse_status_t adse_agent_init(adse_agent_t *self, const adse_params_t *prm, const adse_agent_config_t *cfg)
{
    int k, c;
    uint32_t seen = 0u;
    adse_status_t st;

    ADSE_ASSERT(self != NULL && prm != NULL && cfg != NULL);
    st = adse_params_check(prm);
    if (st != ADSE_OK) return st;
    if (cfg->id >= prm->n_agents || cfg->n_nbrs > ADSE_MAX_NEIGHBORS) return ADSE_E_PARAM;
    if (!adse_v3_isfinite(cfg->pose0.p) || !isfinite(cfg->pose0.psi) || !adse_v3_isfinite(cfg->u0_b)) {
        return ADSE_E_PARAM;
    }
    for (k = 0; k < (int)cfg->n_nbrs; ++k) {
        const adse_nbr_config_t *n = &cfg->nbr[k];
        if (n->id >= prm->n_agents || n->id == cfg->id || (seen & (1u << n->id)) != 0u) return ADSE_E_PARAM;
        if ((n->flags & (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) == 0u || (n->flags & ~3u) != 0u) return ADSE_E_PARAM;
        if (!adse_v3_isfinite(n->beta_des) || !adse_v3_isfinite(n->beta_des_in)) return ADSE_E_PARAM;
        if (formation_mode(prm->motion)) {
            /* the desired formation: a unit bearing for every edge we take part in */
            if ((n->flags & ADSE_NBR_SENSES) != 0u && check_bearing(n->beta_des, prm) != ADSE_OK) return ADSE_E_PARAM;
            if ((n->flags & ADSE_NBR_SENSED) != 0u && check_bearing(n->beta_des_in, prm) != ADSE_OK) return ADSE_E_PARAM;
        }
        seen |= 1u << n->id;
    }

    memset(self, 0, sizeof *self);
    self->cfg = *cfg;
    self->pose = cfg->pose0;
    self->pose.psi = adse_wrap_pi(cfg->pose0.psi);
    self->rng = cfg->seed ^ (0xA5E0000000000000ull | (uint64_t)cfg->id);
    for (k = 0; k < (int)cfg->n_nbrs; ++k) {
        adse_nbr_state_t *n = &self->nbr[k];
        n->reciprocal = (cfg->nbr[k].flags & (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) == (ADSE_NBR_SENSES | ADSE_NBR_SENSED);
        /* footnote 2: the lower id runs the observer of a reciprocal edge */
        n->owner = n->reciprocal && cfg->id < cfg->nbr[k].id;
        (void)adse_energy_init(&n->energy, prm->energy_window_us);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) adse_consensus_init(&self->cons[c], ADSE_R(0.0));

    /* Sect. IV-A: u_i(t0) random with |u|^2/2 = nu* unless given. */
    {
        const adse_real_t speed = ADSE_SQRT(ADSE_R(2.0) * prm->active.nu_star);
        adse_vec3_t dir;
        if (!adse_v3_normalize(&dir, cfg->u0_b, ADSE_R(1e-6))) dir = rng_unit(&self->rng);
        const bool moves = prm->motion == ADSE_MOTION_ACTIVE || prm->motion == ADSE_MOTION_RANDOM;
        self->u_cmd_b = moves ? adse_v3_scale(dir, speed) : adse_v3_zero();
    }
    self->w_lambda = prm->motion == ADSE_MOTION_FORMATION_ACTIVE ? prm->nullspace.w0 : ADSE_R(0.0);
    self->last_frame_t_us = INT64_MIN;
    self->magic = AGENT_MAGIC;
    return ADSE_OK;
}

/* ------------------------------------------------------------------ validation */

/* Squared norms (no square root): | |b| - 1 | > tol  <=>  |b|^2 outside [(1 - tol)^2, (1 + tol)^2]. */
static adse_status_t check_bearing(adse_vec3_t b, const adse_params_t *prm)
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
    k = slot_of(self, m->sender);
    if (k < 0) return ADSE_E_UNKNOWN_ID;
    if (!t_ok(m->t_us) || m->t_us > now_us) return ADSE_E_MSG_STALE;
    if (self->nbr[k].have_msg && m->t_us <= self->nbr[k].msg.t_us) return ADSE_E_MSG_STALE;
    return ADSE_OK;
}

static adse_status_t validate(const adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in)
{
    int k;
    uint32_t seen = 0u;

    if (self->magic != AGENT_MAGIC) return ADSE_E_STATE;
    if (!t_ok(in->t_us)) return ADSE_E_DT;
    if (self->started) {
        const int64_t dt_us = in->t_us - self->t_prev_us;
        if (dt_us <= 0 || dt_us > prm->max_dt_us) return ADSE_E_DT;
    }
    if (!adse_v3_isfinite(in->u_b) || !isfinite(in->w)) return ADSE_E_VEL_NONFINITE;
    if (in->has_frame) {
        if (in->n_bearings > ADSE_MAX_NEIGHBORS) return ADSE_E_COUNT;
        if (!t_ok(in->frame_t_us) || in->frame_t_us > in->t_us || in->frame_t_us <= self->last_frame_t_us ||
            in->t_us - in->frame_t_us > prm->max_dt_us) {
            return ADSE_E_FRAME_TIME;
        }
        for (k = 0; k < (int)in->n_bearings; ++k) {
            const adse_bearing_meas_t *b = &in->bearing[k];
            const int s = slot_of(self, b->id);
            adse_status_t st;
            if (s < 0 || (self->cfg.nbr[s].flags & ADSE_NBR_SENSES) == 0u) return ADSE_E_UNKNOWN_ID;
            if ((seen & (1u << b->id)) != 0u) return ADSE_E_DUPLICATE;
            seen |= 1u << b->id;
            st = check_bearing(b->beta, prm);
            if (st != ADSE_OK) return st;
        }
    }
    if (in->n_msgs > ADSE_MAX_NEIGHBORS) return ADSE_E_COUNT;
    seen = 0u;
    for (k = 0; k < (int)in->n_msgs; ++k) {
        const adse_msg_t *m = &in->msg[k];
        const adse_status_t st = adse_agent_check_msg(self, prm, m, in->t_us);
        if (st != ADSE_OK) return st;
        if ((seen & (1u << m->sender)) != 0u) return ADSE_E_DUPLICATE;
        seen |= 1u << m->sender;
    }
    return ADSE_OK;
}

/* ------------------------------------------------------------------ the tick */

/* Everything a neighbour's last message says, extrapolated to now. */
typedef struct {
    bool fresh;                 /* a message not older than max_msg_age_us */
    adse_real_t age_s;          /* its age [s] */
    adse_pose_t pose;
    adse_vec3_t u_b;
    adse_real_t w;
    bool has_beta_back;         /* the neighbour measures us */
    adse_vec3_t beta_back;      /* beta_ji, its yaw frame */
    adse_real_t chi_back;       /* chi_hat the neighbour estimates of our edge, 0 if none */
} nbr_view_t;

static void view_of(nbr_view_t *v, const adse_nbr_state_t *n, int64_t now_us, const adse_params_t *prm)
{
    adse_real_t age_s;
    memset(v, 0, sizeof *v);
    if (!n->have_msg || now_us - n->msg.t_us > prm->max_msg_age_us) return;
    v->fresh = true;
    /* Latency compensation: every quantity travels with its rate. */
    age_s = (adse_real_t)(now_us - n->msg.t_us) * ADSE_R(1e-6);
    v->age_s = age_s;
    v->pose.p = adse_v3_axpy(n->msg.pose.p, age_s, n->msg.p_dot);
    v->pose.psi = adse_wrap_pi(n->msg.pose.psi + age_s * n->msg.psi_dot);
    v->u_b = n->msg.u_b;
    v->w = n->msg.w;
    if (n->msg.has_back) {
        const adse_vec3_t b = adse_v3_axpy(n->msg.beta_back, age_s, n->msg.beta_back_rate);
        v->has_beta_back = adse_v3_normalize(&v->beta_back, b, ADSE_R(0.5));
        v->chi_back = n->msg.chi_back;
    }
}

/* Keep what the step reads of an accepted message m (from the neighbour, to us). */
static void keep_msg(adse_nbr_msg_t *s, const adse_msg_t *m, uint8_t my_id)
{
    int k, c;
    s->t_us = m->t_us;
    s->pose = m->pose;
    s->p_dot = m->p_dot;
    s->psi_dot = m->psi_dot;
    s->u_b = m->u_b;
    s->w = m->w;
    s->has_back = false;
    s->beta_back = adse_v3_zero();
    s->beta_back_rate = adse_v3_zero();
    s->chi_back = ADSE_R(0.0);
    for (k = 0; k < (int)m->n_bearings; ++k) {
        if (m->bearing_id[k] == my_id) {
            s->has_back = true;
            s->beta_back = m->bearing[k];
            s->beta_back_rate = m->bearing_rate[k];
            s->chi_back = m->chi_hat[k];
            break;
        }
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) s->cons[c] = m->cons[c];
}

/* Inverse distance to a neighbour: our observer, its observer, else the estimate. */
static adse_real_t chi_of(const adse_nbr_state_t *n, const nbr_view_t *v, adse_pose_t self, const adse_params_t *prm,
                          bool *metric)
{
    const adse_real_t d = adse_v3_norm(adse_v3_sub(v->pose.p, self.p));
    *metric = true;
    if (n->sfm_active) return n->sfm.chi_hat;
    if (v->chi_back > ADSE_R(0.0)) return v->chi_back;
    *metric = false;
    return ADSE_R(1.0) / (d > prm->loc.d_min ? d : prm->loc.d_min);
}

/* One consensus channel: our input, the states of the neighbours in fresh
 * (bit k: slot k's message is fresh, from the tick's pass). The first tick
 * starts the estimate at our own input ([31] is robust to any start). */
static void cons_channel_step(adse_agent_t *self, const adse_consensus_params_t *cp, int c, adse_real_t input,
                              uint32_t fresh, adse_consensus_t *cons_nbr, adse_real_t dt_s)
{
    int k, n_cons = 0;
    if (!self->started) adse_consensus_init(&self->cons[c], input);
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        if ((fresh & (1u << k)) != 0u) cons_nbr[n_cons++] = self->nbr[k].msg.cons[c];
    }
    adse_consensus_step(&self->cons[c], cp, input, cons_nbr, n_cons, dt_s);
}

adse_status_t adse_agent_step(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in,
                              adse_agent_output_t *out)
{
    adse_status_t st, result = ADSE_OK;
    adse_real_t dt_s, lambda_pow_sum = ADSE_R(0.0), energy_sum = ADSE_R(0.0), lambda_bar;
    adse_vec3_t u_i, grad = adse_v3_zero();
    adse_real_t w_i;
    int64_t dt_us;
    int k, c, n_out = 0, n_in = 0, n_dist = 0;
    uint32_t fresh = 0u;                 /* bit k: neighbour slot k's message is fresh */
    nbr_view_t v_buf;
    const nbr_view_t *v = &v_buf;
    adse_vec3_t u_ij[ADSE_MAX_NEIGHBORS];
    adse_loc_bearing_t loc_out[ADSE_MAX_NEIGHBORS], loc_in[ADSE_MAX_NEIGHBORS];
    adse_loc_dist_t loc_dist[ADSE_MAX_NEIGHBORS];
    adse_consensus_t cons_nbr[ADSE_MAX_NEIGHBORS];
    adse_real_t cons_in[ADSE_CONS_CHANNELS];
    adse_loc_rate_t loc_rate;
    adse_pose_t pose_now;
    const bool formation = formation_mode(prm->motion);
    adse_vec3_t u_F = adse_v3_zero(), r_i = adse_v3_zero();
    adse_real_t w_F = ADSE_R(0.0);

    ADSE_ASSERT(self != NULL && prm != NULL && in != NULL && out != NULL);
    st = validate(self, prm, in);
    if (st != ADSE_OK) return st;

    /* ---- from here on the input is known good: update ---- */
    dt_us = self->started ? in->t_us - self->t_prev_us : prm->tick_us;
    dt_s = (adse_real_t)dt_us * ADSE_R(1e-6);
    u_i = in->u_b;
    w_i = in->w;

    for (k = 0; k < (int)in->n_msgs; ++k) {
        adse_nbr_state_t *n = &self->nbr[slot_of(self, in->msg[k].sender)];
        keep_msg(&n->msg, &in->msg[k], self->cfg.id);
        n->have_msg = true;
        self->counters.n_msgs++;
    }
    /* ---- bearings: the frame if one arrived, else the held bearing propagated with (7) ---- */
    if (in->has_frame) {
        const adse_real_t late_s = (adse_real_t)(in->t_us - in->frame_t_us) * ADSE_R(1e-6);
        for (k = 0; k < (int)in->n_bearings; ++k) {
            adse_nbr_state_t *n = &self->nbr[slot_of(self, in->bearing[k].id)];
            adse_vec3_t b = in->bearing[k].beta;
            if (prm->predict_bearings && n->have_bearing) b = adse_v3_axpy(b, late_s, n->beta_rate);
            if (!adse_v3_normalize(&n->beta, b, ADSE_R(0.5))) n->beta = in->bearing[k].beta;
            n->have_bearing = true;
            n->frame_t_us = in->frame_t_us;
        }
        self->last_frame_t_us = in->frame_t_us;
        self->counters.n_frames++;
    }
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        adse_nbr_state_t *n = &self->nbr[k];
        bool in_frame = false;
        int b;
        if (!n->have_bearing || !prm->predict_bearings) continue;
        for (b = 0; in->has_frame && b < (int)in->n_bearings; ++b) in_frame |= in->bearing[b].id == self->cfg.nbr[k].id;
        if (!in_frame) {
            adse_vec3_t p = adse_v3_axpy(n->beta, dt_s, n->beta_rate);
            (void)adse_v3_normalize(&n->beta, p, ADSE_R(0.5));
        }
    }

    /* ---- per neighbour: relative yaw, u_ij, SfM (8) + energy (10), lambda (11),
     *      the held bearing's rate (7) and this neighbour's terms of (6) ----
     * One pass, one view (message extrapolated to now) at a time: holding the
     * views of all neighbours would not fit the tick's 1.5 KiB stack budget. */
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        adse_nbr_state_t *n = &self->nbr[k];
        adse_real_t psi_ij, chi;
        bool metric;
        const adse_nbr_config_t *nc = &self->cfg.nbr[k];
        view_of(&v_buf, n, in->t_us, prm);
        if (n->have_msg && !v->fresh) self->counters.n_msgs_ignored++;
        if (v->fresh) fresh |= 1u << k;
        psi_ij = v->pose.psi - self->pose.psi; /* estimate-based fallback */

        if (n->reciprocal && n->have_bearing && v->fresh && v->has_beta_back) {
            st = adse_relyaw(&n->psi_ij, n->beta, v->beta_back, prm->relyaw_min_xy);
            if (st == ADSE_OK) {
                n->psi_valid = true;
            } else if (n->psi_valid) {
                /* Sect. III-C: undefined with a bearing along +-z. Not guessed:
                 * the last measured value is propagated with the measured yaw
                 * rates, psi_ij' = w_j - w_i, until the geometry allows again. */
                n->psi_ij = adse_wrap_pi(n->psi_ij + dt_s * (v->w - w_i));
                self->counters.n_relyaw_degenerate++;
                result = ADSE_W_DEGENERATE;
            } else {
                self->counters.n_relyaw_degenerate++;
                result = ADSE_W_DEGENERATE;
            }
        } else {
            n->psi_valid = false;
        }
        if (n->psi_valid) psi_ij = n->psi_ij;
        u_ij[k] = adse_v3_sub(adse_v3_rotz(psi_ij, v->u_b), u_i);

        if (n->owner && n->psi_valid) {
            if (!n->sfm_active) {
                /* Sect. V: chi_hat(t0) comes from q_hat(t0) */
                const adse_real_t d0 = adse_v3_norm(adse_v3_sub(v->pose.p, self->pose.p));
                adse_sfm_init(&n->sfm, &prm->sfm, n->beta, ADSE_R(1.0) / (d0 > prm->loc.d_min ? d0 : prm->loc.d_min));
                n->sfm_active = true;
            }
            st = adse_sfm_step(&n->sfm, &prm->sfm, n->beta, u_ij[k], w_i, dt_s);
            if (st == ADSE_W_DEGENERATE) { self->counters.n_sfm_degenerate++; result = st; }
            if (st == ADSE_W_CLAMPED) { self->counters.n_chi_clamped++; result = st; }
            adse_energy_push(&n->energy, adse_v3_norm2(n->sfm.xi), dt_us);
            energy_sum += adse_energy_value(&n->energy);
        }
        if (n->reciprocal && n->psi_valid) {
            n->lambda = adse_observ_lambda(n->beta, u_ij[k]);
            if (n->owner) lambda_pow_sum += adse_observ_pow(n->lambda, prm->p, prm->lambda_floor, NULL);
        }

        /* rate of the held bearing for the next ticks, (7) */
        chi = chi_of(n, v, self->pose, prm, &metric);
        if (n->have_bearing) {
            n->beta_rate = adse_v3_add(adse_v3_neg(adse_v3_scale(adse_v3_skew_e3(n->beta), w_i)),
                                       adse_v3_scale(adse_v3_project(n->beta, u_ij[k]), chi));
        }

        /* this neighbour's terms of (6) and of the formation law */
        if (!v->fresh) continue;
        if (formation) {
            /* distances from our own estimate (Sect. IV-B) */
            const adse_real_t d_hat = adse_v3_norm(adse_v3_sub(v->pose.p, self->pose.p));
            const adse_real_t chi_F = ADSE_R(1.0) / (d_hat > prm->loc.d_min ? d_hat : prm->loc.d_min);
            if ((nc->flags & ADSE_NBR_SENSES) != 0u && n->have_bearing) {
                adse_formation_add_out(&u_F, &w_F, n->beta, nc->beta_des, chi_F, prm->k_F);
            }
            if ((nc->flags & ADSE_NBR_SENSED) != 0u && v->has_beta_back) {
                adse_formation_add_in(&u_F, v->beta_back, nc->beta_des_in, chi_F, psi_ij, prm->k_F);
            }
        }
        if ((nc->flags & ADSE_NBR_SENSES) != 0u && n->have_bearing) {
            loc_out[n_out].nbr = v->pose;
            loc_out[n_out].beta_meas = n->beta;
            n_out++;
        }
        if ((nc->flags & ADSE_NBR_SENSED) != 0u && v->has_beta_back) {
            loc_in[n_in].nbr = v->pose;
            loc_in[n_in].beta_meas = v->beta_back;
            n_in++;
        }
        if (n->reciprocal && metric) {
            loc_dist[n_dist].p_nbr = v->pose.p;
            loc_dist[n_dist].d = ADSE_R(1.0) / chi;
            loc_dist[n_dist].age_s = v->age_s;
            n_dist++;
        }
    }

    /* ---- dynamic average consensus [31] on the global quantities (Fig. 1) ----
     * First the channels whose inputs are known now (lambda^p, barycenter, E);
     * then, from their estimates, this agent's share of (14) and its channel. */
    cons_in[ADSE_CONS_LAMBDA_POW] = lambda_pow_sum;
    cons_in[ADSE_CONS_BARY_X] = self->pose.p.x;
    cons_in[ADSE_CONS_BARY_Y] = self->pose.p.y;
    cons_in[ADSE_CONS_BARY_Z] = self->pose.p.z;
    cons_in[ADSE_CONS_GRAD_W] = ADSE_R(0.0);
    cons_in[ADSE_CONS_ENERGY] = energy_sum;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        if (c == ADSE_CONS_GRAD_W) continue;
        cons_channel_step(self, c == ADSE_CONS_ENERGY ? &prm->cons_outer : &prm->cons, c, cons_in[c], fresh, cons_nbr,
                          dt_s);
    }
    /* N times the average of the owners' sums is sum_edges lambda^p. The average
     * is at least our own share, which keeps a transient undershoot of the
     * estimate from making lambda-bar undefined. */
    {
        adse_real_t avg = self->cons[ADSE_CONS_LAMBDA_POW].x;
        const adse_real_t own = lambda_pow_sum / (adse_real_t)prm->n_agents;
        if (!(avg > own)) avg = own;
        lambda_bar = adse_observ_lambda_bar(avg * (adse_real_t)prm->n_agents, prm->p);
    }
    /* (d lambda-bar / d u_i)^T over all our reciprocal edges, our frame: for (12), (14) */
    if (prm->motion == ADSE_MOTION_ACTIVE || prm->motion == ADSE_MOTION_FORMATION_ACTIVE) {
        for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
            const adse_nbr_state_t *n = &self->nbr[k];
            bool capped = false;
            if (!n->reciprocal || !n->psi_valid) continue;
            grad = adse_v3_add(grad, adse_observ_grad_edge(n->beta, u_ij[k], lambda_bar, prm->p, prm->lambda_floor,
                                                           &capped));
            if (capped) self->counters.n_grad_capped++;
        }
    }
    if (prm->motion == ADSE_MOTION_FORMATION_ACTIVE) {
        /* (13)-(14): our share of d lambda-bar / d w_lambda along the rotation
         * about the estimated barycenter (all in the shared estimate frame) */
        const adse_vec3_t p_bar = adse_v3(self->cons[ADSE_CONS_BARY_X].x, self->cons[ADSE_CONS_BARY_Y].x,
                                          self->cons[ADSE_CONS_BARY_Z].x);
        r_i = adse_nullspace_dir(self->pose.psi, self->pose.p, p_bar);
        cons_in[ADSE_CONS_GRAD_W] = adse_v3_dot(grad, r_i);
    }
    cons_channel_step(self, &prm->cons_outer, ADSE_CONS_GRAD_W, cons_in[ADSE_CONS_GRAD_W], fresh, cons_nbr, dt_s);

    /* ---- localization filter (6) ---- */
    /* The pose published for this tick is the estimate at in->t_us, with the rate
     * computed from this tick's measurements; the state then advances to the
     * next tick (explicit Euler). Receivers extrapolate it by its age. */
    pose_now = self->pose;
    st = adse_loc_step(&self->pose, &loc_rate, &prm->loc, u_i, w_i, loc_out, n_out, loc_in, n_in, loc_dist, n_dist,
                       dt_s);
    if (st == ADSE_W_CLAMPED) { self->counters.n_loc_substep_limited++; result = st; }
    if (st == ADSE_W_DEGENERATE) { self->counters.n_loc_degenerate++; result = st; }
    if (st >= 0) {
        self->p_dot = loc_rate.p_dot;
        self->psi_dot = loc_rate.psi_dot;
    }

    /* ---- motion ---- */
    self->w_cmd = ADSE_R(0.0);
    if (formation && adse_formation_saturate(&u_F, &w_F, prm->u_F_max)) self->counters.n_formation_saturated++;
    switch (prm->motion) {
    case ADSE_MOTION_ACTIVE:
        st = adse_active_step(&self->u_cmd_b, self->u_cmd_b, grad, &prm->active, dt_s);
        if (st != ADSE_OK) { self->counters.n_speed_degenerate++; result = st; }
        break;
    case ADSE_MOTION_RANDOM: {
        /* case 2: a random walk of the direction at the same constant speed */
        const adse_real_t speed = ADSE_SQRT(ADSE_R(2.0) * prm->active.nu_star);
        const adse_real_t s = prm->random_turn * ADSE_SQRT(dt_s);
        adse_vec3_t d = adse_v3_axpy(self->u_cmd_b, s * speed, rng_unit(&self->rng));
        if (adse_v3_normalize(&d, d, ADSE_R(1e-6))) self->u_cmd_b = adse_v3_scale(d, speed);
        break;
    }
    case ADSE_MOTION_FORMATION_ACTIVE: {
        /* (16) on the estimated E (a sum of non-negative shares: at least ours),
         * (15) on the estimated sum (14), then (13) */
        const adse_real_t n_ag = (adse_real_t)prm->n_agents;
        adse_real_t e_avg = self->cons[ADSE_CONS_ENERGY].x;
        bool clamped = false;
        if (!(e_avg > energy_sum / n_ag)) e_avg = energy_sum / n_ag;
        self->k_E = adse_k_E(e_avg * n_ag, prm->E_lo, prm->E_hi);
        self->w_lambda = adse_wlambda_step(self->w_lambda, self->cons[ADSE_CONS_GRAD_W].x * n_ag, lambda_bar,
                                           self->k_E, &prm->nullspace, dt_s, &clamped);
        if (clamped) { self->counters.n_wlambda_clamped++; result = ADSE_W_CLAMPED; }
        self->u_cmd_b = adse_v3_axpy(u_F, self->w_lambda, r_i);
        self->w_cmd = w_F + self->w_lambda;
        break;
    }
    case ADSE_MOTION_FORMATION:
        self->u_cmd_b = u_F;
        self->w_cmd = w_F;
        break;
    case ADSE_MOTION_HOLD:
    default:
        self->u_cmd_b = adse_v3_zero();
        break;
    }

    /* ---- bookkeeping, outgoing message, telemetry ---- */
    self->t_prev_us = in->t_us;
    self->started = true;
    self->seq++;
    self->counters.n_ticks++;

    memset(out, 0, sizeof *out);
    out->u_cmd_b = self->u_cmd_b;
    out->w_cmd = self->w_cmd;
    {
        adse_msg_t *m = &out->msg;
        adse_agent_telemetry_t *t = &out->tel;
        m->sender = self->cfg.id;
        m->seq = self->seq;
        m->t_us = in->t_us;
        m->pose = pose_now;
        m->p_dot = self->p_dot;
        m->psi_dot = self->psi_dot;
        m->u_b = u_i;
        m->w = w_i;
        for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
            const adse_nbr_state_t *n = &self->nbr[k];
            adse_nbr_telemetry_t *nt = &t->nbr[k];
            if (n->have_bearing) {
                const int b = (int)m->n_bearings++;
                m->bearing_id[b] = self->cfg.nbr[k].id;
                m->bearing[b] = n->beta;
                m->bearing_rate[b] = n->beta_rate;
                m->chi_hat[b] = n->sfm_active ? n->sfm.chi_hat : ADSE_R(0.0);
            }
            nt->id = self->cfg.nbr[k].id;
            nt->owned = n->owner;
            nt->sfm_active = n->sfm_active;
            nt->chi_hat = n->sfm_active ? n->sfm.chi_hat : ADSE_R(0.0);
            nt->lambda = n->lambda;
            nt->energy = n->owner ? adse_energy_value(&n->energy) : ADSE_R(0.0);
            nt->psi_ij = n->psi_ij;
        }
        for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
            m->cons[c] = self->cons[c];
            t->cons[c] = self->cons[c].x;
            t->cons_in[c] = cons_in[c];
        }
        t->u_F_b = u_F;
        t->w_F = w_F;
        t->n_nbrs = self->cfg.n_nbrs;
        t->pose = pose_now;
        t->p_dot = self->p_dot;
        t->psi_dot = self->psi_dot;
        t->lambda_bar = lambda_bar;
        t->energy = self->cons[ADSE_CONS_ENERGY].x * (adse_real_t)prm->n_agents;
        t->k_E = self->k_E;
        t->w_lambda = self->w_lambda;
    }
    return result;
}
