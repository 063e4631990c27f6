/* team.c - the kinematic team harness of the unit tests (team.h). */
#include "adse_test.h"

#include <string.h>

#include "adse/status.h"
#include "team.h"

void adse_team_flow(double p[3], double *psi, const double u[3], double w, double tau)
{
    const double half = 0.5 * w * tau;
    const double kk = half == 0.0 ? tau : 2.0 * sin(half) / w;
    const double a = *psi + half, c = cos(a), s = sin(a);
    p[0] += kk * (c * u[0] - s * u[1]);
    p[1] += kk * (s * u[0] + c * u[1]);
    p[2] += tau * u[2];
    *psi += w * tau;
}

void adse_team_flow_euler(double p[3], double *psi, const double u[3], double w, double tau)
{
    const double c = cos(*psi), s = sin(*psi);
    p[0] += tau * (c * u[0] - s * u[1]);
    p[1] += tau * (s * u[0] + c * u[1]);
    p[2] += tau * u[2];
    *psi += tau * w;
}

double adse_team_dist(const double a[3], const double b[3])
{
    const double d0 = b[0] - a[0], d1 = b[1] - a[1], d2 = b[2] - a[2];
    return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

void adse_team_bearing(double b[3], const double p_i[3], double psi_i, const double p_j[3])
{
    const double dx = p_j[0] - p_i[0], dy = p_j[1] - p_i[1], dz = p_j[2] - p_i[2];
    const double n = sqrt(dx * dx + dy * dy + dz * dz), c = cos(psi_i), s = sin(psi_i);
    b[0] = (c * dx + s * dy) / n;
    b[1] = (-s * dx + c * dy) / n;
    b[2] = dz / n;
}

adse_vec3_t adse_team_v3(const double a[3]) { return adse_v3((adse_real_t)a[0], (adse_real_t)a[1], (adse_real_t)a[2]); }

/* int_0^tau Rz(psi + w s) ds = k Rz(psi + w tau/2) on the xy block, k = 2 sin(w tau/2)/w
 * (midpoint form: no cancellation for small tau). */
void adse_team_flow_r(adse_vec3_t *p, adse_real_t *psi, adse_vec3_t u, adse_real_t w, adse_real_t tau)
{
    const adse_real_t half = ADSE_R(0.5) * w * tau;
    const adse_real_t k = (half == ADSE_R(0.0)) ? tau : ADSE_R(2.0) * ADSE_SIN(half) / w;
    const adse_vec3_t d = adse_v3_rotz(*psi + half, adse_v3(u.x, u.y, ADSE_R(0.0)));
    *p = adse_v3_add(*p, adse_v3(k * d.x, k * d.y, tau * u.z));
    *psi += w * tau;
}

adse_vec3_t adse_team_bearing_r(adse_vec3_t p_i, adse_real_t psi_i, adse_vec3_t p_j)
{
    const adse_vec3_t d = adse_v3_sub(p_j, p_i);
    return adse_v3_rotz(-psi_i, adse_v3_scale(d, ADSE_R(1.0) / adse_v3_norm(d)));
}

void adse_team_true_bearing(const adse_team_t *f, int i, int j, double b[3])
{
    adse_team_bearing(b, f->p[i], f->psi[i], f->p[j]);
}

/* world-frame velocity of agent i */
static void world_vel(const adse_team_t *f, int i, double v[3])
{
    v[0] = cos(f->psi[i]) * f->u[i][0] - sin(f->psi[i]) * f->u[i][1];
    v[1] = sin(f->psi[i]) * f->u[i][0] + cos(f->psi[i]) * f->u[i][1];
    v[2] = f->u[i][2];
}

double adse_team_true_lambda_bar(const adse_team_t *f)
{
    double sum = 0.0;
    int i, j;
    for (i = 0; i < f->n; ++i) {
        for (j = i + 1; j < f->n; ++j) {
            double vi[3], vj[3], rel[3], b[3], d, dot, lam = 0.0;
            int a;
            if (f->flags[i][j] != (ADSE_NBR_SENSES | ADSE_NBR_SENSED)) continue;
            world_vel(f, i, vi);
            world_vel(f, j, vj);
            d = adse_team_dist(f->p[i], f->p[j]);
            dot = 0.0;
            for (a = 0; a < 3; ++a) {
                rel[a] = vj[a] - vi[a];
                b[a] = (f->p[j][a] - f->p[i][a]) / d;
                dot += b[a] * rel[a];
            }
            for (a = 0; a < 3; ++a) lam += (rel[a] - dot * b[a]) * (rel[a] - dot * b[a]);
            sum += pow(fmax(lam, 1e-12), (double)f->prm.p);
        }
    }
    return pow(sum, 1.0 / (double)f->prm.p);
}

static void set_vel(adse_team_t *f, int i, adse_vec3_t u)
{
    f->u[i][0] = (double)u.x;
    f->u[i][1] = (double)u.y;
    f->u[i][2] = (double)u.z;
}

void adse_team_setup(adse_team_t *f, const adse_params_t *prm, int n, const double *p, const double *psi,
                     const adse_team_edge_t *edges, int n_edges, const double *p_hat0, const double *psi_hat0)
{
    int i, j, e;
    assert_true(n >= 1 && n <= ADSE_TEAM_MAX);
    memset(f, 0, sizeof *f);
    f->prm = *prm;
    f->prm.n_agents = (uint8_t)n;
    f->n = n;
    for (e = 0; e < n_edges; ++e) {
        f->flags[edges[e].i][edges[e].j] |= ADSE_NBR_SENSES;
        f->flags[edges[e].j][edges[e].i] |= ADSE_NBR_SENSED;
    }
    for (i = 0; i < n; ++i) {
        adse_agent_config_t cfg;
        memset(&cfg, 0, sizeof cfg);
        cfg.id = (uint8_t)i;
        for (j = 0; j < n; ++j) {
            if (f->flags[i][j] == 0u) continue;
            cfg.nbr[cfg.n_nbrs].id = (uint8_t)j;
            cfg.nbr[cfg.n_nbrs].flags = f->flags[i][j];
            cfg.n_nbrs++;
        }
        cfg.pose0.p = adse_team_v3(&p_hat0[3 * i]);
        cfg.pose0.psi = (adse_real_t)psi_hat0[i];
        cfg.seed = 0x5EED0000u + (uint64_t)i;
        assert_int_equal(adse_agent_init(&f->ag[i], &f->prm, &cfg), ADSE_OK);
        memcpy(f->p[i], &p[3 * i], sizeof f->p[i]);
        f->psi[i] = psi[i];
        set_vel(f, i, f->ag[i].motion.u_cmd_b);
        f->w[i] = 0.0;
    }
    f->t_us = ADSE_TEAM_T0_US;
}

void adse_team_input(const adse_team_t *f, int i, adse_agent_input_t *in)
{
    int j;
    memset(in, 0, sizeof *in);
    in->t_us = f->t_us;
    in->u_b = adse_team_v3(f->u[i]);
    in->w = (adse_real_t)f->w[i];
    if (f->k % ADSE_TEAM_FRAME_EVERY == 0) {
        in->has_frame = true;
        in->frame_t_us = f->t_us;
        for (j = 0; j < f->n; ++j) {
            double b[3];
            if ((f->flags[i][j] & ADSE_NBR_SENSES) == 0u) continue;
            adse_team_true_bearing(f, i, j, b);
            in->bearing[in->n_bearings].id = (uint8_t)j;
            in->bearing[in->n_bearings].beta = adse_team_v3(b);
            in->n_bearings++;
        }
    }
    if (f->have_out) {
        for (j = 0; j < f->n; ++j) {
            if (f->flags[i][j] != 0u) in->msg[in->n_msgs++] = f->out[j].msg;
        }
    }
}

void adse_team_tick(adse_team_t *f)
{
    const double speed = sqrt(2.0 * (double)f->prm.active.nu_star);
    const double dt = (double)ADSE_TEAM_TICK_US * 1e-6;
    int i;
    for (i = 0; i < f->n; ++i) {
        adse_status_t st;
        adse_team_input(f, i, &f->in);
        st = adse_agent_step(&f->ag[i], &f->prm, &f->in, &f->nout[i]);
        if (st < 0) fail_msg("tick %ld agent %d: %s", f->k, i, adse_status_str(st));
        if (f->prm.motion != ADSE_MOTION_HOLD) {
            const double dev = fabs((double)adse_v3_norm(f->nout[i].u_cmd_b) / speed - 1.0);
            if (dev > f->speed_dev_max) f->speed_dev_max = dev;
        }
    }
    f->lbar_sum += adse_team_true_lambda_bar(f);
    f->lbar_n++;
    for (i = 0; i < f->n; ++i) adse_team_flow(f->p[i], &f->psi[i], f->u[i], f->w[i], dt);
    memcpy(f->out, f->nout, sizeof f->out);
    f->have_out = true;
    if (!f->fixed_vel) {
        for (i = 0; i < f->n; ++i) {
            set_vel(f, i, f->out[i].u_cmd_b);
            f->w[i] = (double)f->out[i].w_cmd;
        }
    }
    f->k++;
    f->t_us += ADSE_TEAM_TICK_US;
}

adse_team_t *adse_team_new(void)
{
    adse_team_t *f = (adse_team_t *)calloc(1, sizeof *f);
    assert_non_null(f);
    return f;
}
