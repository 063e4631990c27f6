/*
 * metrics.c - the run's metrics and timeseries (see metrics.h).
 */
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "adse/rigidity.h"
#include "agents.h"
#include "dvec.h"

#define CHI_CONV_THRESHOLD 0.01   /* 1/m, Sect. V */
#define SCALE_CONV_THRESHOLD 0.01 /* t_scale_1pct_s: relative, every pair (issue 11) */

int hs_metrics_init(hs_metrics_t *mt, const hs_scenario_t *sc, FILE *csv, hs_result_t *res, char *err, size_t errlen)
{
    int i, e, s;
    memset(mt, 0, sizeof *mt);
    mt->sc = sc;
    mt->n = sc->n_agents;
    /* beta^d_ij of every sensing edge (the agents get theirs from hs_agent_config; e_F uses these) */
    for (e = 0; e < sc->n_edges && sc->has_formation; ++e) hs_beta_des(sc, e, mt->beta_des[e]);
    for (i = 0; i < mt->n; ++i) {
        adse_agent_config_t cfg;
        hs_agent_config(sc, i, &cfg);
        for (s = 0; s < (int)cfg.n_nbrs; ++s) {
            const int j = cfg.nbr[s].id;
            if (i < j && cfg.nbr[s].flags == (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) {
                mt->recip[mt->n_recip].i = (adse_id_t)i;
                mt->recip[mt->n_recip].j = (adse_id_t)j;
                mt->owner_slot[mt->n_recip] = s;
                mt->n_recip++;
            }
        }
    }
    mt->rig_work_len = ADSE_RIGIDITY_WORK_LEN(ADSE_MAX_AGENTS, HS_MAX_EDGES);
    mt->rig_work = malloc(mt->rig_work_len * sizeof *mt->rig_work);
    if (mt->rig_work == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    res->n_recip = mt->n_recip;
    for (i = 0; i < mt->n_recip; ++i)
        snprintf(res->edge_name[i], sizeof res->edge_name[i], "%d-%d", mt->recip[i].i, mt->recip[i].j);
    res->lambda6B_min = INFINITY;
    if (csv == NULL) return 0;
    fprintf(csv, "t_s");
    for (e = 0; e < mt->n_recip; ++e) {
        const int a = mt->recip[e].i, b = mt->recip[e].j;
        fprintf(csv, ",chi_%d_%d,chihat_%d_%d,chitilde_%d_%d,lambda_%d_%d", a, b, a, b, a, b, a, b);
    }
    fprintf(csv, ",lambda_bar,lambda_1,e_L,lambda6B,scale_err,e_F");
    fprintf(csv, ",lambda_bar_agents,E,bary_x,bary_y,bary_z,grad_w");
    for (i = 0; i < mt->n; ++i) {
        fprintf(csv,
                ",lambda_bar_est_%d,E_est_%d,bary_x_est_%d,bary_y_est_%d,bary_z_est_%d,grad_w_est_%d,k_E_%d,"
                "w_lambda_%d",
                i, i, i, i, i, i, i, i);
    }
    for (i = 0; i < mt->n; ++i) fprintf(csv, ",speed_%d", i);
    fprintf(csv, "\n");
    return 0;
}

void hs_metrics_free(hs_metrics_t *mt)
{
    free(mt->rig_work);
    mt->rig_work = NULL;
}

/* ------------------------------------------------------------------ per tick */

static void metrics_fast(const hs_metrics_t *w, const hs_tick_t *io, hs_metrics_tick_t *m)
{
    const double p = (double)w->sc->params.p;
    const hs_truth_t *tr = &io->truth;
    double sum = 0.0;
    int e;
    m->lambda_1 = INFINITY;
    for (e = 0; e < w->n_recip; ++e) {
        const int i = w->recip[e].i, j = w->recip[e].j;
        const adse_nbr_telemetry_t *t = &io->out[i].tel.nbr[w->owner_slot[e]];
        double d[3], dv[3], b, dn;
        int k;
        v3_sub(tr->p_w[j], tr->p_w[i], d);
        dn = v3_norm(d);
        v3_sub(tr->v_w[j], tr->v_w[i], dv);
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

/* The estimated relative position p_b - p_a (telemetry poses, shared frame). */
static void est_diff(const adse_pose_t *pa, const adse_pose_t *pb, double dh[3])
{
    dh[0] = (double)pb->p.x - (double)pa->p.x;
    dh[1] = (double)pb->p.y - (double)pa->p.y;
    dh[2] = (double)pb->p.z - (double)pa->p.z;
}

/* e_L (localization, bearings) and e_F (formation) over the sensing edges. */
static void metrics_bearings(const hs_metrics_t *w, const hs_tick_t *io, hs_metrics_tick_t *m)
{
    const hs_scenario_t *sc = w->sc;
    const hs_truth_t *tr = &io->truth;
    double e2 = 0.0, f2 = 0.0;
    int e, k;
    for (e = 0; e < sc->n_edges; ++e) {
        const int a = sc->edge[e].i, b = sc->edge[e].j;
        double dh[3], d[3], bh[3], bt[3], nh, nt;
        est_diff(&io->out[a].tel.pose, &io->out[b].tel.pose, dh);
        rotz_t((double)io->out[a].tel.pose.psi, dh, bh);
        v3_sub(tr->p_w[b], tr->p_w[a], d);
        rotz_t(tr->psi[a], d, bt);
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
}

/* The largest relative error of the estimated inter-agent distances, over all pairs. */
static double scale_error(const hs_metrics_t *w, const hs_tick_t *io)
{
    const hs_truth_t *tr = &io->truth;
    double serr = 0.0;
    int i, j;
    for (i = 0; i < w->n; ++i) {
        for (j = i + 1; j < w->n; ++j) {
            double dh[3], d[3], r;
            est_diff(&io->out[i].tel.pose, &io->out[j].tel.pose, dh);
            v3_sub(tr->p_w[j], tr->p_w[i], d);
            r = fabs(v3_norm(dh) / v3_norm(d) - 1.0);
            if (r > serr) serr = r;
        }
    }
    return serr;
}

/* lambda_6^B of the true framework (lib's dense eigen-solver). */
static double lambda6b(const hs_metrics_t *w, const hs_tick_t *io)
{
    const hs_scenario_t *sc = w->sc;
    const hs_truth_t *tr = &io->truth;
    int i;
    adse_vec3_t pv[ADSE_MAX_AGENTS];
    adse_real_t psv[ADSE_MAX_AGENTS];
    adse_rigidity_info_t info;
    for (i = 0; i < w->n; ++i) {
        pv[i] = to_v3(tr->p_w[i]);
        psv[i] = (adse_real_t)tr->psi[i];
    }
    if (adse_rigidity_analyze(&info, pv, psv, w->n, sc->edge, sc->n_edges, ADSE_R(1e-5), w->rig_work,
                              w->rig_work_len) >= 0)
        return (double)info.lambda6;
    return 0.0;
}

/* ------------------------------------------------------------------ consensus channels */

/* A consensus quantity of the network: the true value, or one agent's estimate. */
typedef struct {
    double lambda_bar; /* (sum of the agents' lambda^p shares)^(1/p) */
    double E;          /* sum of the E shares */
    double bary[3];    /* mean of the estimated positions */
    double grad_w;     /* the sum (14) */
} cons_vals_t;

/*
 * The one place that reads the telemetry's consensus channels: agent's shares
 * of the sums (lambda^p, E, estimated position, its term of (14)) and its
 * estimates (grad_w as the mean the channel carries).
 */
static void cons_read(const adse_agent_telemetry_t *tl, cons_vals_t *share, cons_vals_t *est)
{
    share->lambda_bar = (double)tl->share.lambda_pow;
    share->E = (double)tl->share.energy;
    share->bary[0] = (double)tl->share.bary.x;
    share->bary[1] = (double)tl->share.bary.y;
    share->bary[2] = (double)tl->share.bary.z;
    share->grad_w = (double)tl->share.grad_w;
    est->lambda_bar = (double)tl->lambda_bar;
    est->E = (double)tl->energy;
    est->bary[0] = (double)tl->est.bary.x;
    est->bary[1] = (double)tl->est.bary.y;
    est->bary[2] = (double)tl->est.bary.z;
    est->grad_w = (double)tl->est.grad_w;
}

/* True network values of the consensus channels: what every estimate tracks. */
static void cons_truth(const hs_metrics_t *w, const hs_tick_t *io, cons_vals_t *t)
{
    cons_vals_t s, sh, es;
    int i, k;
    memset(&s, 0, sizeof s);
    for (i = 0; i < w->n; ++i) {
        cons_read(&io->out[i].tel, &sh, &es);
        s.lambda_bar += sh.lambda_bar;
        s.E += sh.E;
        for (k = 0; k < 3; ++k) s.bary[k] += sh.bary[k];
        s.grad_w += sh.grad_w;
    }
    t->lambda_bar = s.lambda_bar > 0.0 ? pow(s.lambda_bar, 1.0 / (double)w->sc->params.p) : 0.0;
    t->E = s.E;
    for (k = 0; k < 3; ++k) t->bary[k] = s.bary[k] / w->n;
    t->grad_w = s.grad_w;
}

/* Agent i's estimates in the units of the true values. */
static void cons_est(const hs_metrics_t *w, const hs_tick_t *io, int i, cons_vals_t *t)
{
    cons_vals_t sh;
    cons_read(&io->out[i].tel, &sh, t);
    t->grad_w = t->grad_w * w->n;
}

static double rel_err(double est, double truth) { return fabs(est - truth) / fabs(truth); }

static void csv_row(const hs_metrics_t *w, const hs_tick_t *io, FILE *f, const hs_metrics_tick_t *m)
{
    cons_vals_t tr, es;
    int e, i;
    cons_truth(w, io, &tr);
    fprintf(f, "%.3f", (double)io->t_us * 1e-6);
    for (e = 0; e < w->n_recip; ++e) {
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g", m->chi[e], m->chi_hat[e], m->chi_hat[e] - m->chi[e], m->lambda[e]);
    }
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", m->lambda_bar, m->lambda_1, m->e_L, m->lambda6B, m->scale_err, m->e_F);
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", tr.lambda_bar, tr.E, tr.bary[0], tr.bary[1], tr.bary[2], tr.grad_w);
    for (i = 0; i < w->n; ++i) {
        cons_est(w, io, i, &es);
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", es.lambda_bar, es.E, es.bary[0], es.bary[1], es.bary[2],
                es.grad_w, (double)io->out[i].tel.k_E, (double)io->out[i].tel.w_lambda);
    }
    for (i = 0; i < w->n; ++i) fprintf(f, ",%.9g", (double)adse_v3_norm(io->in[i].u_b));
    fprintf(f, "\n");
}

/*
 * The all-pairs scale error of this tick, and t_scale_1pct_s: after an evaluation at
 * t_bad with error >= 1%, the next one below 1% (at t) sets it to t_bad + (t - t_bad),
 * which with scale_every = 1 is t_bad + tick, the tick-resolution definition.
 */
static void scale_tick(hs_metrics_t *mt, const hs_tick_t *io)
{
    hs_metrics_tick_t *m = &mt->m;
    m->scale_err = scale_error(mt, io);
    mt->scale_bad_at_end = !(m->scale_err < SCALE_CONV_THRESHOLD);
    if (mt->scale_bad_at_end) {
        mt->scale_bad_us = io->t_us;
        mt->scale_pending = true;
    } else if (mt->scale_pending) {
        mt->scale_last_bad_s = (double)mt->scale_bad_us * 1e-6 + (double)(io->t_us - mt->scale_bad_us) * 1e-6;
        mt->scale_pending = false;
    }
}

void hs_metrics_tick(hs_metrics_t *mt, const hs_tick_t *io, int64_t n_ticks, FILE *csv, hs_result_t *res)
{
    hs_metrics_tick_t *m = &mt->m;
    const hs_scenario_t *sc = mt->sc;
    const bool last = io->k == n_ticks, row = io->k % sc->log_every == 0 || last;
    bool bad = false;
    int e;
    metrics_fast(mt, io, m);
    mt->lam_sum += m->lambda_bar;
    mt->lmin_sum += m->lambda_1;
    for (e = 0; e < mt->n_recip; ++e) bad |= fabs(m->chi_hat[e] - m->chi[e]) >= CHI_CONV_THRESHOLD;
    if (bad) mt->last_bad_s = (double)io->t_us * 1e-6 + (double)sc->tick_us * 1e-6;
    mt->ever_bad_at_end = bad;
    if (row || io->k % sc->scale_every == 0) scale_tick(mt, io);
    if (last || io->k % sc->global_every == 0) {
        m->lambda6B = lambda6b(mt, io);
        if (m->lambda6B < res->lambda6B_min) res->lambda6B_min = m->lambda6B;
    }
    if (row) {
        metrics_bearings(mt, io, m);
        if (csv) csv_row(mt, io, csv, m);
    }
}

/* End-of-run agreement of the agents (design.md sect. 6, issue: within 1%). */
static void cons_agreement(const hs_metrics_t *w, const hs_tick_t *io, hs_result_t *res)
{
    cons_vals_t tr, es;
    int i;
    cons_truth(w, io, &tr);
    res->cons_err_lambda_bar = res->cons_err_E = res->cons_err_barycenter = res->cons_err_grad_w = 0.0;
    res->k_E_final_max = res->w_lambda_final_max = 0.0;
    for (i = 0; i < w->n; ++i) {
        double d[3];
        cons_est(w, io, i, &es);
        v3_sub(es.bary, tr.bary, d);
        res->cons_err_lambda_bar = fmax(res->cons_err_lambda_bar, rel_err(es.lambda_bar, tr.lambda_bar));
        res->cons_err_E = fmax(res->cons_err_E, rel_err(es.E, tr.E));
        res->cons_err_barycenter = fmax(res->cons_err_barycenter, v3_norm(d) / v3_norm(tr.bary));
        res->cons_err_grad_w = fmax(res->cons_err_grad_w, rel_err(es.grad_w, tr.grad_w));
        res->k_E_final_max = fmax(res->k_E_final_max, (double)io->out[i].tel.k_E);
        res->w_lambda_final_max = fmax(res->w_lambda_final_max, fabs((double)io->out[i].tel.w_lambda));
    }
}

void hs_metrics_finish(hs_metrics_t *mt, const hs_tick_t *io, int64_t n_ticks, hs_result_t *res)
{
    const hs_metrics_tick_t *m = &mt->m;
    int i;
    res->t_conv_s = mt->ever_bad_at_end ? -1.0 : mt->last_bad_s;
    res->t_scale_1pct_s = mt->scale_bad_at_end ? -1.0 : mt->scale_last_bad_s;
    res->n_bearings_gated = res->n_bearings_unknown = 0;
    for (i = 0; i < mt->n; ++i) {
        res->n_bearings_gated += io->out[i].tel.n_bearings_gated;
        res->n_bearings_unknown += io->out[i].tel.n_bearings_unknown;
    }
    res->lambda_bar_mean = mt->lam_sum / (double)(n_ticks + 1);
    res->lambda_min_mean = mt->lmin_sum / (double)(n_ticks + 1);
    res->e_L_final = m->e_L;
    res->e_F_final = m->e_F;
    cons_agreement(mt, io, res);
    res->scale_err_final = m->scale_err;
    for (i = 0; i < mt->n_recip; ++i) res->chi_tilde_final[i] = m->chi_hat[i] - m->chi[i];
}
