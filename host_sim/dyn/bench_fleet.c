/*
 * host_sim/bench_fleet.c - wall-clock cost of integrating the fleet.
 *
 *   bench_fleet [T_s] [rtol] [atol] [foh|zoh|both]
 *
 * Six default quadrotors at hover, 500 Hz ticks, each flying a changing setpoint for T_s
 * simulated seconds (default 20): smooth sinusoids in u_b (|u| up to ~0.5 m/s) and w,
 * updated at every tick, plus a step of 0.25 m/s every 1.5 s (staggered per vehicle). Runs
 * both setpoint modes (FOH, the default, and ZOH) and prints, per mode, the real-time factor
 * (simulated s / wall s), the integration wall time per simulated second, and RHS
 * evaluations and CVODE steps per tick. Wall time is the best of REPEATS runs.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fleet.h"

#define N_VEH 6
#define TICK_US 2000
#define REPEATS 3 /* the best of three: the machine is shared */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void setpoint(int i, int64_t t_us, double u_b[3], double *w)
{
    const double t = (double)t_us * 1e-6;
    const double ph = 0.7 * (double)i;
    const int64_t step_us = 1500000;
    const int64_t k = (t_us + (int64_t)i * 250000) / step_us;
    const double step = (k % 2 == 0) ? 0.25 : -0.25;
    u_b[0] = 0.25 * sin(1.3 * t + ph) + step;
    u_b[1] = 0.25 * cos(0.9 * t + 2.0 * ph);
    u_b[2] = 0.15 * sin(0.5 * t + ph);
    *w = 0.4 * sin(0.8 * t + ph);
}

/* One run of T_us with the setpoints above; 0 on success. */
static int fly(hs_fleet_t *f, int64_t T_us)
{
    for (int64_t t = 0; t < T_us; t += TICK_US) {
        for (int i = 0; i < N_VEH; ++i) {
            double u[3], w;
            setpoint(i, t, u, &w);
            hs_fleet_set_setpoint(f, i, u, w);
        }
        const int rc = hs_fleet_advance(f, t + TICK_US);
        if (rc != 0) {
            fprintf(stderr, "bench_fleet: advance failed at t = %lld us (%d)\n", (long long)t, rc);
            return 1;
        }
    }
    return 0;
}

static int run(hs_fleet_mode_t mode, double T_s, double rtol, double atol)
{
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    hs_quad_params_default(&qp);
    hs_autopilot_params_for(&ap, &qp);
    double x0[HS_QUAD_NX * N_VEH] = {0};
    const double w_h = hs_quad_hover_rotor_speed(&qp);
    for (int i = 0; i < N_VEH; ++i) {
        double *x = x0 + HS_QUAD_NX * i;
        x[0] = 2.0 * (double)i;
        x[2] = 2.0;
        x[HS_QUAD_Q] = 1.0;
        for (int r = 0; r < 4; ++r) { x[HS_QUAD_ROTOR_W + r] = w_h; }
    }
    char err[200];
    hs_fleet_t *f = hs_fleet_create_mode(N_VEH, &qp, &ap, x0, rtol, atol, mode, err, sizeof err);
    if (!f) {
        fprintf(stderr, "bench_fleet: %s\n", err);
        return 1;
    }
    const int64_t T_us = (int64_t)(T_s * 1e6);
    double wall = 1e300;
    hs_fleet_stats_t st;
    for (int rep = 0; rep < REPEATS; ++rep) {
        if (rep > 0) {
            hs_fleet_destroy(f);
            f = hs_fleet_create_mode(N_VEH, &qp, &ap, x0, rtol, atol, mode, err, sizeof err);
            if (!f) {
                fprintf(stderr, "bench_fleet: %s\n", err);
                return 1;
            }
        }
        const double w0 = now_s();
        if (fly(f, T_us) != 0) {
            hs_fleet_destroy(f);
            return 1;
        }
        const double w1 = now_s() - w0;
        wall = w1 < wall ? w1 : wall;
    }
    hs_fleet_stats(f, &st);
    const double ticks = (double)T_us / (double)TICK_US; /* whole ticks: T_us is a multiple of TICK_US */
    /* tracking check so that a broken controller cannot look fast */
    double u_b[3];
    hs_quad_u_b(hs_fleet_state(f, 0), u_b);
    printf("%s: %d vehicles, %.1f s simulated, rtol %.0e atol %.0e: wall %.3f s, RTF %.0f, "
           "%.2f ms wall per simulated s, %.2f RHS/tick, %.2f steps/tick, %ld err-test fails, "
           "%ld reinits (final u_b[0] of vehicle 0: %.3f m/s)\n",
           mode == HS_FLEET_FOH ? "FOH (default)" : "ZOH          ", N_VEH, T_s, rtol, atol, wall, T_s / wall,
           1e3 * wall / T_s, (double)st.rhs_evals / ticks, (double)st.steps / ticks, st.err_test_fails, st.reinits,
           u_b[0]);
    hs_fleet_destroy(f);
    return 0;
}

/* s as a whole finite number > 0 */
static bool positive(const char *s, double *out)
{
    char *end;
    const double v = strtod(s, &end);
    if (end == s || *end != '\0' || !(v > 0.0) || !isfinite(v)) return false;
    *out = v;
    return true;
}

int main(int argc, char **argv)
{
    double T_s = 20.0, rtol = 1e-6, atol = 1e-6;
    if (argc == 2 && strcmp(argv[1], "--version") == 0) {
        printf("bench_fleet %s\n", ADSE_VERSION);
        return 0;
    }
    if ((argc > 1 && !positive(argv[1], &T_s)) || (argc > 2 && !positive(argv[2], &rtol)) ||
        (argc > 3 && !positive(argv[3], &atol))) {
        fprintf(stderr, "usage: bench_fleet [T_s > 0] [rtol > 0] [atol > 0] [foh|zoh|both]\n");
        return 2;
    }
    const char *which = argc > 4 ? argv[4] : "both";
    int rc = 0;
    if (strcmp(which, "zoh") != 0) { rc |= run(HS_FLEET_FOH, T_s, rtol, atol); }
    if (strcmp(which, "foh") != 0) { rc |= run(HS_FLEET_ZOH, T_s, rtol, atol); }
    return rc;
}
