/*
 * world.c - the host_sim scheduler, sensors, bus and metrics (see world.h).
 */
#include "world.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adse/agent.h"
#include "adse/rigidity.h"
#include "adse_msg_lcm.h"
#include "agents.h"
#include "autopilot.h"
#include "fleet.h"
#include "lcm_conv.h"
#include "quad.h"
#include "replay.h"
#include "replay_write.h"
#include "rng.h"
#include "rx.h"
#include "transport.h"

#define CHI_CONV_THRESHOLD 0.01 /* 1/m, Sect. V */
#define BUS_SLOTS 64            /* in-flight messages per receiver (latency <= 50 ticks, duplication) */

/* ------------------------------------------------------------------ small 3D helpers (double, world side) */

static void v3_sub(const double *a, const double *b, double *o) { o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2]; }
static double v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double v3_norm(const double *a) { return sqrt(v3_dot(a, a)); }
/* o = R^T a (R row-major) */
static void mat_tmul(const double *R, const double *a, double *o)
{
    int i;
    for (i = 0; i < 3; ++i) o[i] = R[0 + i] * a[0] + R[3 + i] * a[1] + R[6 + i] * a[2];
}
/* o = Rz(psi)^T a */
static void rotz_t(double psi, const double *a, double *o)
{
    const double c = cos(psi), s = sin(psi);
    o[0] = c * a[0] + s * a[1];
    o[1] = -s * a[0] + c * a[1];
    o[2] = a[2];
}
static adse_vec3_t to_v3(const double *a) { return adse_v3((adse_real_t)a[0], (adse_real_t)a[1], (adse_real_t)a[2]); }

/* Rotate unit b by a random angle ~ N(0, sigma) about a random axis orthogonal to it. */
static void perturb_bearing(double *b, double sigma, rng_t *r)
{
    double a[3], ax[3], n, ang, c, s, k;
    int i;
    if (sigma <= 0.0) return;
    a[0] = rng_normal(r); a[1] = rng_normal(r); a[2] = rng_normal(r);
    k = v3_dot(a, b);
    for (i = 0; i < 3; ++i) ax[i] = a[i] - k * b[i];
    n = v3_norm(ax);
    if (n < 1e-12) return;
    for (i = 0; i < 3; ++i) ax[i] /= n;
    ang = sigma * rng_normal(r);
    c = cos(ang); s = sin(ang);
    /* rotation of b about ax (ax orthogonal to b): b cos + (ax x b) sin */
    {
        const double cr[3] = { ax[1] * b[2] - ax[2] * b[1], ax[2] * b[0] - ax[0] * b[2], ax[0] * b[1] - ax[1] * b[0] };
        for (i = 0; i < 3; ++i) b[i] = b[i] * c + cr[i] * s;
    }
}

/* ------------------------------------------------------------------ bus */

typedef struct {
    int64_t deliver_us;
    uint8_t from;
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
} bus_msg_t;

typedef struct {
    bus_msg_t slot[BUS_SLOTS];
    int n;
} inbox_t;

/* ------------------------------------------------------------------ run */

typedef struct {
    const hs_scenario_t *sc;
    int n;
    adse_agent_t agent[ADSE_MAX_AGENTS];
    adse_agent_input_t in[ADSE_MAX_AGENTS];
    adse_agent_output_t out[ADSE_MAX_AGENTS];
    inbox_t inbox[ADSE_MAX_AGENTS];
    uint32_t comm[ADSE_MAX_AGENTS];      /* bit j: i and j communicate */
    rng_t sensor_rng[ADSE_MAX_AGENTS];
    rng_t link_rng[ADSE_MAX_AGENTS][ADSE_MAX_AGENTS];
    int n_recip;
    adse_edge_t recip[HS_MAX_EDGES];     /* i < j */
    int owner_slot[HS_MAX_EDGES];        /* slot of j in agent i's telemetry */
    double beta_des[HS_MAX_EDGES][3];    /* desired bearing of each sensing edge, i's yaw frame */
    /* truth at the current tick */
    double p_w[ADSE_MAX_AGENTS][3], v_w[ADSE_MAX_AGENTS][3], R[ADSE_MAX_AGENTS][9], psi[ADSE_MAX_AGENTS];
    adse_real_t *rig_work;
    size_t rig_work_len;
    int rec_agent;                       /* agent whose inputs are recorded, -1: none */
    adse_replay_in_t rec;                /* its record of the current tick */
    /* the wire messages due to each agent this tick (what the bus hands over, either transport) */
    uint8_t rx[ADSE_MAX_AGENTS][HS_RX_MAX][ADSE_MSG_WIRE_SIZE];
    int n_rx[ADSE_MAX_AGENTS];
    hs_rx_stats_t rx_st[ADSE_MAX_AGENTS];
    adse_status_t status[ADSE_MAX_AGENTS];
    uint64_t digest[ADSE_MAX_AGENTS];    /* hs_agent_digest per agent (LCM: agents must match) */
    hs_lcm_world_t *lcm;                 /* LCM transport, NULL: in-process */
} world_t;

static int build_agents(world_t *w, char *err, size_t errlen)
{
    const hs_scenario_t *sc = w->sc;
    int i, e;
    /* beta^d_ij of every sensing edge (the agents get theirs from hs_agent_config; e_F uses these) */
    for (e = 0; e < sc->n_edges && sc->has_formation; ++e) hs_beta_des(sc, e, w->beta_des[e]);
    w->n_recip = 0;
    for (i = 0; i < w->n; ++i) {
        adse_agent_config_t cfg;
        adse_status_t st;
        int j, s;
        hs_agent_config(sc, i, &cfg);
        w->digest[i] = hs_agent_digest(&sc->params, &cfg);
        for (s = 0; s < (int)cfg.n_nbrs; ++s) {
            j = cfg.nbr[s].id;
            w->comm[i] |= 1u << j;
            if (i < j && cfg.nbr[s].flags == (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) {
                w->recip[w->n_recip].i = (uint8_t)i;
                w->recip[w->n_recip].j = (uint8_t)j;
                w->owner_slot[w->n_recip] = s;
                w->n_recip++;
            }
        }
        st = adse_agent_init(&w->agent[i], &sc->params, &cfg);
        if (st != ADSE_OK) {
            snprintf(err, errlen, "scenario %s: agent %d: adse_agent_init: %s", sc->name, i, adse_status_str(st));
            return -1;
        }
        w->sensor_rng[i] = rng_stream(sc->seed, 1, (uint64_t)i, 0);
        for (j = 0; j < w->n; ++j) w->link_rng[i][j] = rng_stream(sc->seed, 2, (uint64_t)i, (uint64_t)j);
    }
    return 0;
}

static void read_truth(world_t *w, const hs_fleet_t *fleet)
{
    int i, k;
    for (i = 0; i < w->n; ++i) {
        const double *x = hs_fleet_state(fleet, i);
        for (k = 0; k < 3; ++k) {
            w->p_w[i][k] = x[HS_QUAD_P_W + k];
            w->v_w[i][k] = x[HS_QUAD_V_W + k];
        }
        hs_quat_to_rot(x + HS_QUAD_Q, w->R[i]);
        w->psi[i] = hs_quat_yaw(x + HS_QUAD_Q);
    }
}

/* Roll and pitch of R_w_b = Rz(yaw) Ry(pitch) Rx(roll) (row-major). */
static void attitude(const double *R, float *roll_rad, float *pitch_rad)
{
    *roll_rad = (float)atan2(R[7], R[8]);
    *pitch_rad = (float)-asin(fmax(-1.0, fmin(1.0, R[6])));
}

/*
 * Own-motion sensing as a flight controller has it (body-frame velocity + noise,
 * attitude, body rates), turned into the input by the shared adapter
 * (adse_sensor.h, the firmware loop's). -1 when the attitude is beyond its range.
 */
static int sense_motion(world_t *w, const hs_fleet_t *fleet, int i, int64_t t_us, adse_agent_input_t *in)
{
    const double *x = hs_fleet_state(fleet, i);
    adse_sensor_state_t st;
    double v_b[3];
    int k;
    mat_tmul(w->R[i], w->v_w[i], v_b);
    for (k = 0; k < 3 && w->sc->velocity_noise_mps > 0.0; ++k) v_b[k] += w->sc->velocity_noise_mps * rng_normal(&w->sensor_rng[i]);
    st.t_us = t_us;
    for (k = 0; k < 3; ++k) {
        st.v_b[k] = (float)v_b[k];
        st.rate_b[k] = (float)x[HS_QUAD_OMEGA_B + k];
    }
    attitude(w->R[i], &st.roll_rad, &st.pitch_rad);
    st.yaw_rad = (float)w->psi[i];
    if (i == w->rec_agent) w->rec.state = st;
    return adse_sensor_state_to_input(in, &st) == ADSE_SENSOR_OK ? 0 : -1;
}

/* Camera: bearings in the body frame, de-rotated with the attitude by the shared adapter (2). */
static void sense_camera(world_t *w, int i, int64_t t_us, adse_agent_input_t *in)
{
    const hs_scenario_t *sc = w->sc;
    adse_sensor_frame_t f;
    int e;
    f.t_us = t_us;
    attitude(w->R[i], &f.roll_rad, &f.pitch_rad);
    f.n = 0;
    for (e = 0; e < sc->n_edges; ++e) {
        double d[3], b_body[3], n;
        int k;
        if (sc->edge[e].i != i) continue;
        v3_sub(w->p_w[sc->edge[e].j], w->p_w[i], d);
        n = v3_norm(d);
        for (k = 0; k < 3; ++k) d[k] /= n;
        mat_tmul(w->R[i], d, b_body);
        /* optional field of view: a cone about the body x axis */
        if (sc->fov_half_angle_rad > 0.0 && acos(fmax(-1.0, fmin(1.0, b_body[0]))) > sc->fov_half_angle_rad) continue;
        perturb_bearing(b_body, sc->bearing_noise_rad, &w->sensor_rng[i]);
        f.b[f.n].id = sc->edge[e].j;
        for (k = 0; k < 3; ++k) f.b[f.n].beta_b[k] = (float)b_body[k];
        f.n++;
    }
    if (i == w->rec_agent) w->rec.frame = f; /* the recording holds what the camera measured */
    (void)adse_sensor_frame_to_input(in, &f); /* refused (attitude): no frame, as on the vehicle */
}

/* res's message counters += st (the in-process bus and the LCM replies count alike) */
static void add_rx_stats(hs_result_t *res, const hs_rx_stats_t *st)
{
    hs_rx_stats_t acc;
    acc.n_delivered = res->n_msgs_delivered;
    acc.n_rejected = res->n_msgs_rejected;
    acc.age_min_us = res->msg_age_min_us;
    acc.age_max_us = res->msg_age_max_us;
    hs_rx_stats_add(&acc, st);
    res->n_msgs_delivered = acc.n_delivered;
    res->n_msgs_rejected = acc.n_rejected;
    res->msg_age_min_us = acc.age_min_us;
    res->msg_age_max_us = acc.age_max_us;
}

/*
 * Hand agent i what is due at t: the wire messages in delivery order into
 * w->rx[i] (the LCM transport carries exactly these); in-process they are
 * judged here against the agent's state (hs_rx_filter, as the agent process
 * does), the newest per sender kept, the rest counted.
 */
static int deliver(world_t *w, int i, int64_t t_us, adse_agent_input_t *in, hs_result_t *res, char *err, size_t errlen)
{
    inbox_t *box = &w->inbox[i];
    int k, m = 0;
    w->n_rx[i] = 0;
    for (k = 0; k < box->n; ++k) {
        bus_msg_t *b = &box->slot[k];
        if (b->deliver_us > t_us) {
            box->slot[m++] = *b;
            continue;
        }
        if (i == w->rec_agent) (void)adse_replay_in_add_rx(&w->rec, b->bytes, sizeof b->bytes);
        if (w->n_rx[i] >= HS_RX_MAX) {
            snprintf(err, errlen, "bus: more than %d messages due to agent %d at t = %.3f s", HS_RX_MAX, i, (double)t_us * 1e-6);
            return -1;
        }
        memcpy(w->rx[i][w->n_rx[i]++], b->bytes, sizeof b->bytes);
    }
    box->n = m;
    if (w->lcm == NULL) {
        hs_rx_stats_t st;
        memset(&st, 0, sizeof st);
        hs_rx_filter(&w->agent[i], &w->sc->params, t_us, (const uint8_t(*)[ADSE_MSG_WIRE_SIZE])w->rx[i], w->n_rx[i], in, &st);
        add_rx_stats(res, &st);
    }
    return 0;
}

/* The recorded agent's tick as its HAL would have seen it: state and frame come from the sensing. */
static void record_tick(world_t *w)
{
    w->rec.state_valid = true;
    w->rec.has_frame = w->in[w->rec_agent].has_frame;
}

static int send_all(world_t *w, int i, int64_t t_us, hs_result_t *res, char *err, size_t errlen)
{
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
    int j;
    const hs_link_t *lk = &w->sc->link;
    if (adse_msg_encode(bytes, sizeof bytes, &w->out[i].msg) != ADSE_MSG_WIRE_SIZE) {
        snprintf(err, errlen, "agent %d: message encoding failed", i);
        return -1;
    }
    for (j = 0; j < w->n; ++j) {
        int copies = 1, c;
        rng_t *r = &w->link_rng[i][j];
        if ((w->comm[i] & (1u << j)) == 0u) continue;
        res->n_msgs_sent++;
        /* the link model draws its numbers whether or not they act, so loss
         * and duplication settings do not shift each other's streams */
        {
            const double u_loss = rng_uniform(r), u_dup = rng_uniform(r);
            if (u_loss < lk->loss) { res->n_msgs_lost++; continue; }
            if (u_dup < lk->duplicate) { copies = 2; res->n_msgs_duplicated++; }
        }
        for (c = 0; c < copies; ++c) {
            inbox_t *box = &w->inbox[j];
            if (box->n >= BUS_SLOTS) {
                snprintf(err, errlen, "bus: inbox of agent %d overflowed (latency too long?)", j);
                return -1;
            }
            box->slot[box->n].deliver_us = t_us + (int64_t)lk->latency_ticks * w->sc->tick_us;
            box->slot[box->n].from = (uint8_t)i;
            memcpy(box->slot[box->n].bytes, bytes, sizeof bytes);
            box->n++;
        }
    }
    return 0;
}

/*
 * Every agent's step of tick k, in id order: here (in-process), in the agent
 * processes (LCM), or from a recorded log (replay). out[i] and status[i] on
 * return.
 */
static int step_agents(world_t *w, const hs_run_opts_t *opt, int64_t k, int64_t t_us, hs_result_t *res, char *err,
                       size_t errlen)
{
    int i;
    if (w->lcm != NULL) {
        if (hs_lcm_world_tick(w->lcm, k, w->in, (const uint8_t(*)[HS_RX_MAX][ADSE_MSG_WIRE_SIZE])w->rx, w->n_rx, w->out,
                              w->rx_st, w->status, err, errlen) != 0)
            return -1;
        for (i = 0; i < w->n; ++i) add_rx_stats(res, &w->rx_st[i]);
    } else if (opt->replay != NULL) {
        if (hs_replay_tick(opt->replay, k, w->in, w->out, w->rx_st, w->status, err, errlen) != 0) return -1;
        for (i = 0; i < w->n; ++i) add_rx_stats(res, &w->rx_st[i]);
    } else {
        for (i = 0; i < w->n; ++i) w->status[i] = adse_agent_step(&w->agent[i], &w->sc->params, &w->in[i], &w->out[i]);
    }
    for (i = 0; i < w->n; ++i) {
        const char *why = NULL;
        if (w->status[i] < 0) {
            snprintf(err, errlen, "t = %.3f s: agent %d rejected its input: %s", (double)t_us * 1e-6, i,
                     adse_status_str(w->status[i]));
            return -1;
        }
        /* the same check as on an LCM reply: both transports stop at the same tick */
        if (hs_output_finite(&w->out[i], &why) != 0) {
            snprintf(err, errlen, "t = %.3f s: agent %d's output: %s (adse_agent_step promises finite state)",
                     (double)t_us * 1e-6, i, why);
            return -1;
        }
        if (w->status[i] > 0) res->n_warn_ticks++;
    }
    return 0;
}

/* ------------------------------------------------------------------ metrics */

typedef struct {
    double chi[HS_MAX_EDGES], chi_hat[HS_MAX_EDGES], lambda[HS_MAX_EDGES];
    double lambda_bar, lambda_1;
    double e_L, lambda6B, scale_err, e_F;
} metrics_t;

static void metrics_fast(world_t *w, metrics_t *m)
{
    const double p = (double)w->sc->params.p;
    double sum = 0.0;
    int e;
    m->lambda_1 = INFINITY;
    for (e = 0; e < w->n_recip; ++e) {
        const int i = w->recip[e].i, j = w->recip[e].j;
        const adse_nbr_telemetry_t *t = &w->out[i].tel.nbr[w->owner_slot[e]];
        double d[3], dv[3], b, dn;
        int k;
        v3_sub(w->p_w[j], w->p_w[i], d);
        dn = v3_norm(d);
        v3_sub(w->v_w[j], w->v_w[i], dv);
        m->chi[e] = 1.0 / dn;
        m->chi_hat[e] = t->sfm_active ? (double)t->chi_hat : 0.0;
        /* lambda_ij = |P (v_j - v_i)|^2: rotation invariant, so in W */
        b = v3_dot(dv, d) / dn;
        m->lambda[e] = 0.0;
        for (k = 0; k < 3; ++k) {
            const double pk = dv[k] - b * d[k] / dn;
            m->lambda[e] += pk * pk;
        }
        sum += pow(fmax(m->lambda[e], 1e-12), p);
        if (m->lambda[e] < m->lambda_1) m->lambda_1 = m->lambda[e];
    }
    m->lambda_bar = w->n_recip > 0 ? pow(sum, 1.0 / p) : 0.0;
}

static void metrics_slow(world_t *w, metrics_t *m)
{
    const hs_scenario_t *sc = w->sc;
    double e2 = 0.0, f2 = 0.0, serr = 0.0;
    int e, i, j, k;
    adse_vec3_t pv[ADSE_MAX_AGENTS];
    adse_real_t psv[ADSE_MAX_AGENTS];
    adse_rigidity_info_t info;
    for (e = 0; e < sc->n_edges; ++e) {
        const int a = sc->edge[e].i, b = sc->edge[e].j;
        const adse_pose_t *pa = &w->out[a].tel.pose, *pb = &w->out[b].tel.pose;
        double dh[3], d[3], bh[3], bt[3], nh, nt;
        dh[0] = (double)pb->p.x - (double)pa->p.x;
        dh[1] = (double)pb->p.y - (double)pa->p.y;
        dh[2] = (double)pb->p.z - (double)pa->p.z;
        rotz_t((double)pa->psi, dh, bh);
        v3_sub(w->p_w[b], w->p_w[a], d);
        rotz_t(w->psi[a], d, bt);
        nh = v3_norm(bh);
        nt = v3_norm(bt);
        for (k = 0; k < 3; ++k) {
            const double x = bh[k] / nh - bt[k] / nt;
            e2 += x * x;
            if (sc->has_formation) {
                const double f = bt[k] / nt - w->beta_des[e][k];
                f2 += f * f;
            }
        }
    }
    m->e_L = sqrt(e2);
    m->e_F = sc->has_formation ? sqrt(f2) : (double)NAN;
    for (i = 0; i < w->n; ++i) {
        for (j = i + 1; j < w->n; ++j) {
            const adse_pose_t *pa = &w->out[i].tel.pose, *pb = &w->out[j].tel.pose;
            double dh[3], d[3], r;
            dh[0] = (double)pb->p.x - (double)pa->p.x;
            dh[1] = (double)pb->p.y - (double)pa->p.y;
            dh[2] = (double)pb->p.z - (double)pa->p.z;
            v3_sub(w->p_w[j], w->p_w[i], d);
            r = fabs(v3_norm(dh) / v3_norm(d) - 1.0);
            if (r > serr) serr = r;
        }
    }
    m->scale_err = serr;
    for (i = 0; i < w->n; ++i) {
        pv[i] = to_v3(w->p_w[i]);
        psv[i] = (adse_real_t)w->psi[i];
    }
    if (adse_rigidity_analyze(&info, pv, psv, w->n, sc->edge, sc->n_edges, ADSE_R(1e-5), w->rig_work,
                              w->rig_work_len) >= 0) {
        m->lambda6B = (double)info.lambda6;
    } else {
        m->lambda6B = 0.0;
    }
}

/* True network values of the consensus channels: what every estimate tracks. */
typedef struct {
    double lambda_bar;        /* (sum of the agents' lambda^p shares)^(1/p) */
    double E;                 /* sum of the E shares */
    double bary[3];           /* mean of the estimated positions */
    double grad_w;            /* the sum (14) */
} cons_truth_t;

static void cons_truth(const world_t *w, cons_truth_t *t)
{
    double lp = 0.0, e = 0.0, b[3] = { 0.0, 0.0, 0.0 }, g = 0.0;
    int i;
    for (i = 0; i < w->n; ++i) {
        const adse_agent_globals_t *sh = &w->out[i].tel.share;
        lp += (double)sh->lambda_pow;
        b[0] += (double)sh->bary.x;
        b[1] += (double)sh->bary.y;
        b[2] += (double)sh->bary.z;
        g += (double)sh->grad_w;
        e += (double)sh->energy;
    }
    t->lambda_bar = lp > 0.0 ? pow(lp, 1.0 / (double)w->sc->params.p) : 0.0;
    t->E = e;
    t->bary[0] = b[0] / w->n;
    t->bary[1] = b[1] / w->n;
    t->bary[2] = b[2] / w->n;
    t->grad_w = g;
}

/* Agent i's estimates in the units of cons_truth_t. */
static void cons_est(const world_t *w, int i, cons_truth_t *t)
{
    const adse_agent_telemetry_t *tl = &w->out[i].tel;
    t->lambda_bar = (double)tl->lambda_bar;
    t->E = (double)tl->energy;
    t->bary[0] = (double)tl->est.bary.x;
    t->bary[1] = (double)tl->est.bary.y;
    t->bary[2] = (double)tl->est.bary.z;
    t->grad_w = (double)tl->est.grad_w * w->n;
}

static double rel_err(double est, double truth) { return fabs(est - truth) / fabs(truth); }

static void csv_header(world_t *w, FILE *f)
{
    int e, i;
    fprintf(f, "t_s");
    for (e = 0; e < w->n_recip; ++e) {
        const int a = w->recip[e].i, b = w->recip[e].j;
        fprintf(f, ",chi_%d_%d,chihat_%d_%d,chitilde_%d_%d,lambda_%d_%d", a, b, a, b, a, b, a, b);
    }
    fprintf(f, ",lambda_bar,lambda_1,e_L,lambda6B,scale_err,e_F");
    fprintf(f, ",lambda_bar_agents,E,bary_x,bary_y,bary_z,grad_w");
    for (i = 0; i < w->n; ++i) {
        fprintf(f, ",lambda_bar_est_%d,E_est_%d,bary_x_est_%d,bary_y_est_%d,bary_z_est_%d,grad_w_est_%d,k_E_%d,"
                "w_lambda_%d", i, i, i, i, i, i, i, i);
    }
    for (i = 0; i < w->n; ++i) fprintf(f, ",speed_%d", i);
    fprintf(f, "\n");
}

static void csv_row(world_t *w, FILE *f, int64_t t_us, const metrics_t *m)
{
    cons_truth_t tr, es;
    int e, i;
    cons_truth(w, &tr);
    fprintf(f, "%.3f", (double)t_us * 1e-6);
    for (e = 0; e < w->n_recip; ++e) {
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g", m->chi[e], m->chi_hat[e], m->chi_hat[e] - m->chi[e], m->lambda[e]);
    }
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", m->lambda_bar, m->lambda_1, m->e_L, m->lambda6B, m->scale_err, m->e_F);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", tr.lambda_bar, tr.E, tr.bary[0], tr.bary[1], tr.bary[2], tr.grad_w);
    for (i = 0; i < w->n; ++i) {
        cons_est(w, i, &es);
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", es.lambda_bar, es.E, es.bary[0], es.bary[1], es.bary[2],
                es.grad_w, (double)w->out[i].tel.k_E, (double)w->out[i].tel.w_lambda);
    }
    for (i = 0; i < w->n; ++i) fprintf(f, ",%.9g", (double)adse_v3_norm(w->in[i].u_b));
    fprintf(f, "\n");
}

/* End-of-run agreement of the agents (design.md sect. 6, issue: within 1%). */
static void cons_agreement(const world_t *w, hs_result_t *res)
{
    cons_truth_t tr, es;
    int i;
    cons_truth(w, &tr);
    res->cons_err_lambda_bar = res->cons_err_E = res->cons_err_barycenter = res->cons_err_grad_w = 0.0;
    res->k_E_final_max = res->w_lambda_final_max = 0.0;
    for (i = 0; i < w->n; ++i) {
        double d[3];
        cons_est(w, i, &es);
        v3_sub(es.bary, tr.bary, d);
        res->cons_err_lambda_bar = fmax(res->cons_err_lambda_bar, rel_err(es.lambda_bar, tr.lambda_bar));
        res->cons_err_E = fmax(res->cons_err_E, rel_err(es.E, tr.E));
        res->cons_err_barycenter = fmax(res->cons_err_barycenter, v3_norm(d) / v3_norm(tr.bary));
        res->cons_err_grad_w = fmax(res->cons_err_grad_w, rel_err(es.grad_w, tr.grad_w));
        res->k_E_final_max = fmax(res->k_E_final_max, (double)w->out[i].tel.k_E);
        res->w_lambda_final_max = fmax(res->w_lambda_final_max, fabs((double)w->out[i].tel.w_lambda));
    }
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int hs_world_run(const hs_scenario_t *sc, const hs_run_opts_t *opt, hs_result_t *res, char *err, size_t errlen)
{
    world_t *w = calloc(1, sizeof *w);
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    hs_fleet_t *fleet = NULL;
    double x0[ADSE_MAX_AGENTS * HS_QUAD_NX];
    const double duration_s = opt->duration_s > 0.0 ? opt->duration_s : sc->duration_s;
    const int64_t n_ticks = opt->replay != NULL ? hs_replay_n_ticks(opt->replay)
                                                : (int64_t)llround(duration_s * 1e6 / (double)sc->tick_us);
    int64_t k;
    double t0, last_bad_s = 0.0, lam_sum = 0.0, lmin_sum = 0.0;
    bool ever_bad_at_end = false;
    metrics_t m;
    adse_replay_writer_t writer;
    bool writer_open = false;
    int i, rc = -1;

    memset(res, 0, sizeof *res);
    memset(&m, 0, sizeof m);
    if (w == NULL) { snprintf(err, errlen, "out of memory"); return -1; }
    w->sc = sc;
    w->n = sc->n_agents;
    w->rig_work_len = ADSE_RIGIDITY_WORK_LEN(ADSE_MAX_AGENTS, HS_MAX_EDGES);
    w->rig_work = malloc(w->rig_work_len * sizeof *w->rig_work);
    if (w->rig_work == NULL) { snprintf(err, errlen, "out of memory"); goto done; }
    if (build_agents(w, err, errlen) != 0) goto done;
    w->rec_agent = -1;
    if (opt->lcm != NULL) {
        w->lcm = opt->lcm;
        if (hs_lcm_world_start(w->lcm, w->n, w->digest, (double)sc->params.bearing_norm_tol, sc->tick_us, n_ticks, err,
                               errlen) != 0)
            goto done;
    }
    if (opt->record_path != NULL) {
        if (adse_replay_writer_open(&writer, opt->record_path, &sc->params, &w->agent[opt->record_agent].cfg) != 0) {
            snprintf(err, errlen, "cannot write the replay recording %s", opt->record_path);
            goto done;
        }
        writer_open = true;
        w->rec_agent = opt->record_agent;
    }

    hs_quad_params_default(&qp);
    hs_autopilot_params_default(&ap);
    memset(x0, 0, sizeof x0);
    for (i = 0; i < w->n; ++i) {
        double *x = x0 + i * HS_QUAD_NX;
        const double h = hs_quad_hover_rotor_speed(&qp);
        int r;
        memcpy(x + HS_QUAD_P_W, sc->agent[i].p_w, sizeof(double) * 3);
        x[HS_QUAD_Q + 0] = cos(sc->agent[i].psi_rad / 2.0);
        x[HS_QUAD_Q + 3] = sin(sc->agent[i].psi_rad / 2.0);
        for (r = 0; r < 4; ++r) x[HS_QUAD_ROTOR_W + r] = h;
    }
    if (opt->replay == NULL) { /* a replay takes the true states from its log */
        fleet = hs_fleet_create(w->n, &qp, &ap, x0, sc->rtol, sc->atol, err, errlen);
        if (fleet == NULL) goto done;
    }

    res->n_recip = w->n_recip;
    for (i = 0; i < w->n_recip; ++i) snprintf(res->edge_name[i], sizeof res->edge_name[i], "%d-%d", w->recip[i].i, w->recip[i].j);
    res->lambda6B_min = INFINITY;
    if (opt->csv) csv_header(w, opt->csv);

    t0 = wall_now();
    for (k = 0; k <= n_ticks; ++k) {
        const int64_t t_us = k * sc->tick_us;
        const bool frame = t_us % sc->frame_us == 0;
        bool bad = false;
        int e;

        if (fleet != NULL) read_truth(w, fleet);
        if (w->rec_agent >= 0) adse_replay_in_clear(&w->rec, t_us);
        for (i = 0; i < w->n && fleet != NULL; ++i) {
            adse_agent_input_t *in = &w->in[i];
            in->t_us = t_us;
            if (sense_motion(w, fleet, i, t_us, in) != 0) {
                snprintf(err, errlen, "t = %.3f s: agent %d: attitude beyond the sensor adapter's range (|pitch| >= %.0f deg)",
                         (double)t_us * 1e-6, i, (double)ADSE_SENSOR_PITCH_MAX_RAD * 180.0 / 3.14159265358979);
                goto done;
            }
            in->has_frame = false;
            in->n_bearings = 0;
            if (frame) sense_camera(w, i, t_us, in);
            if (deliver(w, i, t_us, in, res, err, errlen) != 0) goto done;
        }
        if (frame) res->n_frames++;
        if (w->rec_agent >= 0 && fleet != NULL) {
            record_tick(w);
            if (adse_replay_writer_tick(&writer, &w->rec) != 0) {
                snprintf(err, errlen, "writing the replay recording failed");
                goto done;
            }
        }
        if (step_agents(w, opt, k, t_us, res, err, errlen) != 0) goto done;
        if (opt->replay != NULL) {
            unsigned long long c[3];
            if (hs_replay_state(opt->replay, k, w->p_w, w->v_w, w->R, w->psi, c, err, errlen) != 0) goto done;
            res->n_msgs_sent = c[0];
            res->n_msgs_lost = c[1];
            res->n_msgs_duplicated = c[2];
        }
        for (i = 0; i < w->n && fleet != NULL; ++i) {
            double u[3];
            if (send_all(w, i, t_us, res, err, errlen) != 0) goto done;
            u[0] = (double)w->out[i].u_cmd_b.x;
            u[1] = (double)w->out[i].u_cmd_b.y;
            u[2] = (double)w->out[i].u_cmd_b.z;
            hs_fleet_set_setpoint(fleet, i, u, (double)w->out[i].w_cmd);
        }
        if (w->lcm != NULL &&
            hs_lcm_world_state(w->lcm, k, t_us, w->n, (const double(*)[3])w->p_w, (const double(*)[3])w->v_w,
                               (const double(*)[9])w->R, w->psi, res->n_msgs_sent, res->n_msgs_lost,
                               res->n_msgs_duplicated) != 0) {
            snprintf(err, errlen, "LCM publish of ADSE_WORLD failed");
            goto done;
        }

        metrics_fast(w, &m);
        lam_sum += m.lambda_bar;
        lmin_sum += m.lambda_1;
        for (e = 0; e < w->n_recip; ++e) bad |= fabs(m.chi_hat[e] - m.chi[e]) >= CHI_CONV_THRESHOLD;
        if (bad) last_bad_s = (double)t_us * 1e-6 + (double)sc->tick_us * 1e-6;
        ever_bad_at_end = bad;
        if (k % sc->log_every == 0 || k == n_ticks) {
            metrics_slow(w, &m);
            if (m.lambda6B < res->lambda6B_min) res->lambda6B_min = m.lambda6B;
            if (opt->csv) csv_row(w, opt->csv, t_us, &m);
        }
        if (k == n_ticks) break;
        if (fleet != NULL && hs_fleet_advance(fleet, t_us + sc->tick_us) != 0) {
            snprintf(err, errlen, "t = %.3f s: CVODE failed to integrate the fleet", (double)t_us * 1e-6);
            goto done;
        }
    }
    res->wall_s = wall_now() - t0;
    res->sim_s = (double)n_ticks * (double)sc->tick_us * 1e-6;
    res->rtf = res->wall_s > 0.0 ? res->sim_s / res->wall_s : 0.0;
    res->t_conv_s = ever_bad_at_end ? -1.0 : last_bad_s;
    res->lambda_bar_mean = lam_sum / (double)(n_ticks + 1);
    res->lambda_min_mean = lmin_sum / (double)(n_ticks + 1);
    res->e_L_final = m.e_L;
    res->e_F_final = m.e_F;
    cons_agreement(w, res);
    res->scale_err_final = m.scale_err;
    for (i = 0; i < w->n_recip; ++i) res->chi_tilde_final[i] = m.chi_hat[i] - m.chi[i];
    res->rhs_evals = 0;
    rc = 0;
done:
    if (writer_open && adse_replay_writer_close(&writer) != 0 && rc == 0) {
        snprintf(err, errlen, "writing the replay recording %s failed", opt->record_path);
        rc = -1;
    }
    if (fleet) hs_fleet_destroy(fleet);
    free(w->rig_work);
    free(w);
    return rc;
}
