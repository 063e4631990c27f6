/*
 * three_agents.c - the smallest program against the installed adse library:
 * three agents, every pair sensing each other, flying the active strategy (12)
 * of Spica & Robuffo Giordano (IROS 2016) in an ideal kinematic world (p' =
 * Rz(psi) u, psi' = w), true bearings at 50 Hz, every message delivered one
 * tick after it was sent. It prints each agent's estimate of the scale
 * (chi_hat = 1/distance, on the edges it owns) against the truth.
 *
 *   cc three_agents.c $(pkg-config --cflags --libs adse) -lm -o three_agents
 *
 * Exit: 0 when every owned edge's |chi_hat - chi| is below 0.01 1/m (the
 * paper's threshold) after 10 s, 1 otherwise or if a step rejects its input.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <adse/agent.h>

#define N 3
#define TICK_US 2000
#define FRAME_EVERY 10 /* ticks: 50 Hz camera */

static const double P0[N][3] = {{0.0, 0.0, 1.0}, {2.0, 0.4, 1.3}, {1.4, 2.2, 0.7}};
static const double PSI0[N] = {0.0, 0.6, -1.0};

static adse_vec3_t v3(double x, double y, double z)
{
    adse_vec3_t v;
    v.x = (adse_real_t)x;
    v.y = (adse_real_t)y;
    v.z = (adse_real_t)z;
    return v;
}

/* j's true bearing from i, in i's yaw frame: Rz(psi_i)^T (p_j - p_i) / |p_j - p_i| */
static adse_vec3_t bearing(double p[N][3], const double psi[N], int i, int j)
{
    const double dx = p[j][0] - p[i][0], dy = p[j][1] - p[i][1], dz = p[j][2] - p[i][2];
    const double d = sqrt(dx * dx + dy * dy + dz * dz), c = cos(psi[i]), s = sin(psi[i]);
    return v3((c * dx + s * dy) / d, (-s * dx + c * dy) / d, dz / d);
}

static void configure(adse_agent_config_t *cfg, int i)
{
    int j;
    memset(cfg, 0, sizeof *cfg);
    cfg->id = (uint8_t)i;
    for (j = 0; j < N; ++j) {
        if (j == i) continue;
        cfg->nbr[cfg->n_nbrs].id = (uint8_t)j;
        cfg->nbr[cfg->n_nbrs].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
        cfg->n_nbrs++;
    }
    /* the initial estimate: the true shape, 1.5 times too large, turned by 0.2 rad */
    cfg->pose0.p = v3(1.5 * P0[i][0], 1.5 * P0[i][1], 1.5 * P0[i][2]);
    cfg->pose0.psi = (adse_real_t)(PSI0[i] + 0.2);
    cfg->seed = 1u + (uint64_t)i;
}

/* agent i's input of tick k: its own velocity, the frame's bearings, last tick's messages */
static void input(adse_agent_input_t *in, long k, int i, double p[N][3], const double psi[N],
                  double u[N][3], const double w[N], const adse_agent_output_t out[N])
{
    int j;
    memset(in, 0, sizeof *in);
    in->t_us = 1000000 + (int64_t)k * TICK_US;
    in->u_b = v3(u[i][0], u[i][1], u[i][2]);
    in->w = (adse_real_t)w[i];
    if (k % FRAME_EVERY == 0) {
        in->has_frame = true;
        in->frame_t_us = in->t_us;
    }
    for (j = 0; j < N; ++j) {
        if (j == i) continue;
        if (in->has_frame) {
            in->bearing[in->n_bearings].id = (uint8_t)j;
            in->bearing[in->n_bearings++].beta = bearing(p, psi, i, j);
        }
        if (k > 0) in->msg[in->n_msgs++] = out[j].msg;
    }
}

static int report(const adse_agent_output_t out[N], double p[N][3])
{
    int i, s, ok = 1;
    for (i = 0; i < N; ++i) {
        for (s = 0; s < out[i].tel.n_nbrs; ++s) {
            const adse_nbr_telemetry_t *nb = &out[i].tel.nbr[s];
            const int j = nb->id;
            const double dx = p[j][0] - p[i][0], dy = p[j][1] - p[i][1], dz = p[j][2] - p[i][2];
            const double chi = 1.0 / sqrt(dx * dx + dy * dy + dz * dz);
            if (!nb->owned) continue;
            printf("edge %d-%d: chi_hat %.5f 1/m, true %.5f 1/m, error %+.2e\n", i, j, (double)nb->chi_hat, chi,
                   (double)nb->chi_hat - chi);
            ok &= fabs((double)nb->chi_hat - chi) < 0.01;
        }
    }
    return ok;
}

int main(void)
{
    static adse_agent_t ag[N];
    adse_agent_output_t out[N], nout[N];
    adse_agent_input_t in;
    adse_params_t prm;
    double p[N][3], psi[N], u[N][3] = {{0}}, w[N] = {0};
    const double dt = TICK_US * 1e-6;
    long k;
    int i;
    adse_params_default(&prm);
    prm.n_agents = N;
    prm.tick_us = TICK_US;
    prm.motion = ADSE_MOTION_ACTIVE;
    memcpy(p, P0, sizeof p);
    memcpy(psi, PSI0, sizeof psi);
    for (i = 0; i < N; ++i) {
        adse_agent_config_t cfg;
        configure(&cfg, i);
        if (adse_agent_init(&ag[i], &prm, &cfg) != ADSE_OK) return 1;
    }
    for (k = 0; k <= 5000; ++k) { /* 10 s */
        for (i = 0; i < N; ++i) {
            adse_status_t st;
            input(&in, k, i, p, psi, u, w, out);
            st = adse_agent_step(&ag[i], &prm, &in, &nout[i]);
            if (st < 0) {
                fprintf(stderr, "tick %ld, agent %d: %s\n", k, i, adse_status_str(st));
                return 1;
            }
        }
        for (i = 0; i < N; ++i) { /* the world moves on: p' = Rz(psi) u, psi' = w (Euler) */
            const double c = cos(psi[i]), s = sin(psi[i]);
            p[i][0] += dt * (c * u[i][0] - s * u[i][1]);
            p[i][1] += dt * (s * u[i][0] + c * u[i][1]);
            p[i][2] += dt * u[i][2];
            psi[i] += dt * w[i];
            u[i][0] = (double)nout[i].u_cmd_b.x;
            u[i][1] = (double)nout[i].u_cmd_b.y;
            u[i][2] = (double)nout[i].u_cmd_b.z;
            w[i] = (double)nout[i].w_cmd;
        }
        memcpy(out, nout, sizeof out);
    }
    return report(out, p) ? 0 : 1;
}
