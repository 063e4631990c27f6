/*
 * team.h - the kinematic team harness of the unit tests: agents of model (1),
 * p' = Rz(psi) u, psi' = w (u in the agent's own yaw frame), with true
 * bearings (2), all in double, independent of lib's math.
 *
 *  - truth helpers: the exact flow of (1) over a tick with constant (u, w),
 *    its Euler step, distances and true yaw-frame bearings;
 *    adse_team_flow_r / adse_team_bearing_r: the same in adse_real_t, for
 *    the tests that integrate in the library's real type;
 *  - adse_team_t: n agents running adse_agent_step in closed loop. Each
 *    agent gets the true yaw-frame bearings at 50 Hz (every
 *    ADSE_TEAM_FRAME_EVERY-th 2 ms tick) and its own exact velocity, and every
 *    message is delivered one tick after it was sent. The velocity applied
 *    over [t_k, t_k+1] is the command returned at tick k-1 (one tick of
 *    actuation delay), so the u_b an agent is given at tick k is exactly its
 *    velocity over the following tick (unless fixed_vel: the test's own).
 *
 * Link tests/support/team.c with the test (the Makefile does, for every unit test).
 */
#ifndef ADSE_TEAM_H
#define ADSE_TEAM_H

#include <stdbool.h>
#include <stdint.h>

#include "adse/agent.h"
#include "adse/linalg.h"

#define ADSE_TEAM_MAX ADSE_MAX_AGENTS
#define ADSE_TEAM_TICK_US INT64_C(2000)
#define ADSE_TEAM_FRAME_EVERY 10
#define ADSE_TEAM_T0_US INT64_C(1000000)

/* ---- truth, double */

/* Exact flow of model (1) with constant (u, w) over tau (midpoint form). */
void adse_team_flow(double p[3], double *psi, const double u[3], double w, double tau);
/* One explicit Euler step of model (1) over tau. */
void adse_team_flow_euler(double p[3], double *psi, const double u[3], double w, double tau);
double adse_team_dist(const double a[3], const double b[3]);
/* (2): the true beta_ij of j seen from (p_i, psi_i), in i's yaw frame. */
void adse_team_bearing(double b[3], const double p_i[3], double psi_i, const double p_j[3]);
adse_vec3_t adse_team_v3(const double a[3]);

/* ---- truth, adse_real_t */

/* Exact flow of model (1) with constant (u, w) over tau (tau may be < 0), in adse_real_t. */
void adse_team_flow_r(adse_vec3_t *p, adse_real_t *psi, adse_vec3_t u, adse_real_t w, adse_real_t tau);
/* (2) in adse_real_t: beta_ij = Rz(psi_i)^T p_ij / d_ij. */
adse_vec3_t adse_team_bearing_r(adse_vec3_t p_i, adse_real_t psi_i, adse_vec3_t p_j);

/* ---- closed-loop team of adse_agent_t */

typedef struct {
    int i, j;
} adse_team_edge_t;

typedef struct {
    adse_params_t prm;
    int n;
    uint8_t flags[ADSE_TEAM_MAX][ADSE_TEAM_MAX]; /* ADSE_NBR_* of j as seen by i */
    adse_agent_t ag[ADSE_TEAM_MAX];
    adse_agent_output_t out[ADSE_TEAM_MAX];  /* last outputs: the messages delivered next tick */
    adse_agent_output_t nout[ADSE_TEAM_MAX]; /* scratch */
    adse_agent_input_t in;                   /* scratch */
    bool have_out;
    bool fixed_vel;                                 /* velocities are the test's, not the commands */
    double p[ADSE_TEAM_MAX][3], psi[ADSE_TEAM_MAX]; /* truth */
    double u[ADSE_TEAM_MAX][3], w[ADSE_TEAM_MAX];   /* velocity over the next tick (own yaw frame) */
    long k;
    int64_t t_us;
    /* statistics */
    double lbar_sum; /* sum over ticks of the true lambda-bar */
    long lbar_n;
    double speed_dev_max; /* max | |u_cmd| / sqrt(2 nu*) - 1 | */
} adse_team_t;

/* A zeroed team on the heap (it is large); free() it. */
adse_team_t *adse_team_new(void);
/*
 * Team of n agents: truth (p[3n], psi[n]), directed sensing edges, initial
 * estimates (p_hat0[3n], psi_hat0[n]). Every agent's neighbour list is ascending.
 * Every adse_agent_init must succeed (cmocka failure otherwise).
 */
void adse_team_setup(adse_team_t *f, const adse_params_t *prm, int n, const double *p, const double *psi,
                     const adse_team_edge_t *edges, int n_edges, const double *p_hat0, const double *psi_hat0);
/* Agent i's input for the current tick. */
void adse_team_input(const adse_team_t *f, int i, adse_agent_input_t *in);
/* One tick of the whole team; every step must complete (status >= 0). */
void adse_team_tick(adse_team_t *f);
/* (2): true beta_ij in i's yaw frame. */
void adse_team_true_bearing(const adse_team_t *f, int i, int j, double b[3]);
/* True lambda-bar (11) over the reciprocal edges, from true relative velocities and bearings. */
double adse_team_true_lambda_bar(const adse_team_t *f);

#endif
