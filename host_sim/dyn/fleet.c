/*
 * host_sim/fleet.c - CVODE integration of all vehicles. Contract in fleet.h.
 *
 * Why Adams + fixed point: with a 0.05 s motor lag and wrench loops of <= 64 rad/s the
 * closed loop is not stiff at the 2 ms tick; Adams with functional iteration needs no
 * Jacobian and about one or two right-hand sides per step (design.md sect. 7: BDF with a
 * dense Jacobian was ~25x slower).
 *
 * Why FOH is the default: with the setpoint ramped, the right-hand side is continuous in t,
 * so CVODE keeps its step size and order across ticks (~1.3 steps and ~1.5 RHS per 2 ms
 * tick); with ZOH every tick restarts the method at order 1 (~6 steps, ~15 RHS per tick).
 * bench_fleet, 6 vehicles, rtol = atol = 1e-6: FOH ~400x real time, ZOH ~135x.
 */
#include "fleet.h"
#include "nvec_kernels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

struct hs_fleet {
    int n;
    hs_fleet_mode_t mode;
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;

    SUNContext ctx;
    void *cvode;
    N_Vector y;
    SUNNonlinearSolver nls;

    int64_t t_us;
    /* the interval being integrated, [t0_s, t1_s], for the FOH ramp */
    double t0_s, t1_s;
    /* setpoints: sp_prev = value at t0 (end of the previous ramp), sp_next = at t1 */
    double u_prev[HS_FLEET_MAX][3], w_prev[HS_FLEET_MAX];
    double u_next[HS_FLEET_MAX][3], w_next[HS_FLEET_MAX];
    /* ZOH: rotor commands held over the interval (FOH computes them on demand) */
    double rotor_cmd[HS_FLEET_MAX][4];

    long n_rhs;
    long steps_done; /* steps of CVODE runs already ended by a re-initialisation */
    long etf_done, nls_done;
    long reinits, projections, advances;
    double qnorm_dev_max;

    double x_out[HS_QUAD_NX * HS_FLEET_MAX]; /* published state, unit quaternions */
};

static double us_to_s(int64_t t_us) { return (double)t_us * 1e-6; }

static int fleet_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    hs_fleet_t *f = (hs_fleet_t *)user;
    const double *x = N_VGetArrayPointer(y);
    double *xd = N_VGetArrayPointer(ydot);
    f->n_rhs++;
    if (f->mode == HS_FLEET_ZOH) {
        for (int i = 0; i < f->n; ++i) {
            hs_quad_rhs(&f->qp, x + HS_QUAD_NX * i, f->rotor_cmd[i], xd + HS_QUAD_NX * i);
        }
        return 0;
    }
    /* FOH: linear ramp over [t0, t1]; held outside (CVODE stays inside with the stop time,
     * the clamp only guards its round-off). */
    double a = (t - f->t0_s) / (f->t1_s - f->t0_s);
    a = a < 0.0 ? 0.0 : (a > 1.0 ? 1.0 : a);
    for (int i = 0; i < f->n; ++i) {
        double u[3], cmd[4];
        for (int k = 0; k < 3; ++k) { u[k] = f->u_prev[i][k] + a * (f->u_next[i][k] - f->u_prev[i][k]); }
        const double w = f->w_prev[i] + a * (f->w_next[i] - f->w_prev[i]);
        const double *xi = x + HS_QUAD_NX * i;
        hs_autopilot_rotor_cmd(&f->ap, &f->qp, xi, u, w, cmd);
        hs_quad_rhs(&f->qp, xi, cmd, xd + HS_QUAD_NX * i);
    }
    return 0;
}

/* Largest ||q_i| - 1| of the integrated state. */
static double qnorm_dev(const double *x, int n)
{
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
        const double *q = x + HS_QUAD_NX * i + HS_QUAD_Q;
        const double dev = fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0);
        worst = dev > worst ? dev : worst;
    }
    return worst;
}

static void normalise_quats(double *x, int n)
{
    for (int i = 0; i < n; ++i) {
        double *q = x + HS_QUAD_NX * i + HS_QUAD_Q;
        const double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        for (int k = 0; k < 4; ++k) { q[k] /= nq; }
    }
}

/* The state handed out: the integrated one with each q divided by its norm. */
static void publish(hs_fleet_t *f)
{
    const double *y = N_VGetArrayPointer(f->y);
    for (int k = 0; k < HS_QUAD_NX * f->n; ++k) { f->x_out[k] = y[k]; }
    normalise_quats(f->x_out, f->n);
}

/* Bank the counters of the current CVODE run (CVodeReInit zeroes them). */
static void bank_counters(hs_fleet_t *f)
{
    long v = 0;
    if (CVodeGetNumSteps(f->cvode, &v) == CV_SUCCESS) { f->steps_done += v; }
    if (CVodeGetNumErrTestFails(f->cvode, &v) == CV_SUCCESS) { f->etf_done += v; }
    if (CVodeGetNumNonlinSolvConvFails(f->cvode, &v) == CV_SUCCESS) { f->nls_done += v; }
}

hs_fleet_t *hs_fleet_create(int n, const hs_quad_params_t *qp, const hs_autopilot_params_t *ap, const double *x0,
                            double rtol, double atol, char *err, size_t errlen)
{
    return hs_fleet_create_mode(n, qp, ap, x0, rtol, atol, HS_FLEET_FOH, err, errlen);
}

#define FAIL(...)                                                                                                      \
    do {                                                                                                               \
        if (err && errlen) { snprintf(err, errlen, __VA_ARGS__); }                                                     \
        hs_fleet_destroy(f);                                                                                           \
        return NULL;                                                                                                   \
    } while (0)

hs_fleet_t *hs_fleet_create_mode(int n, const hs_quad_params_t *qp, const hs_autopilot_params_t *ap, const double *x0,
                                 double rtol, double atol, hs_fleet_mode_t mode, char *err, size_t errlen)
{
    hs_fleet_t *f = NULL;
    if (n < 1 || n > HS_FLEET_MAX || !qp || !ap || !x0) {
        FAIL("hs_fleet_create: need 1 <= n <= %d and non-NULL params and x0", HS_FLEET_MAX);
    }
    if (!(rtol > 0.0) || !(atol > 0.0)) {
        FAIL("hs_fleet_create: tolerances must be > 0 (rtol %g, atol %g)", rtol, atol);
    }
    if (mode != HS_FLEET_FOH && mode != HS_FLEET_ZOH) { FAIL("hs_fleet_create: unknown mode %d", (int)mode); }
    f = calloc(1, sizeof *f);
    if (!f) { FAIL("hs_fleet_create: out of memory"); }
    f->n = n;
    f->mode = mode;
    f->qp = *qp;
    f->ap = *ap;

    if (SUNContext_Create(NULL, &f->ctx) != 0) {
        f->ctx = NULL;
        FAIL("SUNContext_Create failed");
    }
    f->y = N_VNew_Serial((sunindextype)(HS_QUAD_NX * n), f->ctx);
    if (!f->y) { FAIL("N_VNew_Serial failed"); }
    hs_nvec_install_kernels(f->y);
    double *y = N_VGetArrayPointer(f->y);
    for (int k = 0; k < HS_QUAD_NX * n; ++k) {
        if (!isfinite(x0[k])) { FAIL("hs_fleet_create: x0[%d] is not finite", k); }
        y[k] = x0[k];
    }
    for (int i = 0; i < n; ++i) {
        const double *q = x0 + HS_QUAD_NX * i + HS_QUAD_Q;
        if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0.0)) {
            FAIL("hs_fleet_create: quaternion of vehicle %d is zero", i);
        }
    }
    normalise_quats(y, n);

    f->cvode = CVodeCreate(CV_ADAMS, f->ctx);
    if (!f->cvode) { FAIL("CVodeCreate failed"); }
    int flag = CVodeInit(f->cvode, fleet_rhs, 0.0, f->y);
    if (flag == CV_SUCCESS) { flag = CVodeSetUserData(f->cvode, f); }
    if (flag == CV_SUCCESS) { flag = CVodeSStolerances(f->cvode, rtol, atol); }
    if (flag == CV_SUCCESS) {
        f->nls = SUNNonlinSol_FixedPoint(f->y, 0, f->ctx);
        flag = f->nls ? CVodeSetNonlinearSolver(f->cvode, f->nls) : CV_MEM_FAIL;
    }
    if (flag == CV_SUCCESS) { flag = CVodeSetMaxNumSteps(f->cvode, 100000); }
    if (flag != CV_SUCCESS) { FAIL("CVODE setup failed (flag %d)", flag); }
    publish(f);
    /* ZOH telemetry before the first advance: the hover setpoint's commands */
    for (int i = 0; i < n; ++i) {
        hs_autopilot_rotor_cmd(&f->ap, &f->qp, f->x_out + HS_QUAD_NX * i, f->u_next[i], 0.0, f->rotor_cmd[i]);
    }
    return f;
}

void hs_fleet_destroy(hs_fleet_t *f)
{
    if (!f) { return; }
    if (f->cvode) { CVodeFree(&f->cvode); }
    if (f->nls) { SUNNonlinSolFree(f->nls); }
    if (f->y) { N_VDestroy(f->y); }
    if (f->ctx) { SUNContext_Free(&f->ctx); }
    free(f);
}

void hs_fleet_set_setpoint(hs_fleet_t *f, int i, const double u_b[3], double w_rad_s)
{
    if (!f || i < 0 || i >= f->n || !u_b) { return; }
    for (int k = 0; k < 3; ++k) { f->u_next[i][k] = u_b[k]; }
    f->w_next[i] = w_rad_s;
}

static int reinit(hs_fleet_t *f, double t_s)
{
    bank_counters(f);
    f->reinits++;
    return CVodeReInit(f->cvode, t_s, f->y);
}

int hs_fleet_advance(hs_fleet_t *f, int64_t t_next_us)
{
    if (t_next_us < f->t_us) { return HS_FLEET_EPAST; }
    if (t_next_us == f->t_us) { return 0; }
    const double t0 = us_to_s(f->t_us), t1 = us_to_s(t_next_us);
    double *y = N_VGetArrayPointer(f->y);
    int flag;
    f->t0_s = t0;
    f->t1_s = t1;
    if (f->mode == HS_FLEET_ZOH) {
        /* The commands jump at t0: restart the method there, with the last step size as the
         * first one (CVODE's own initial-step estimate costs several RHS evaluations). */
        double h = 0.0;
        if (f->advances > 0 && CVodeGetCurrentStep(f->cvode, &h) != CV_SUCCESS) { h = 0.0; }
        for (int i = 0; i < f->n; ++i) {
            hs_autopilot_rotor_cmd(&f->ap, &f->qp, y + HS_QUAD_NX * i, f->u_next[i], f->w_next[i], f->rotor_cmd[i]);
        }
        if (f->advances > 0) {
            normalise_quats(y, f->n); /* free here: CVODE restarts anyway */
            f->projections++;
            flag = reinit(f, t0);
            if (flag != CV_SUCCESS) { return flag; }
        }
        h = h < t1 - t0 ? h : t1 - t0;
        flag = CVodeSetInitStep(f->cvode, h);
        if (flag != CV_SUCCESS) { return flag; }
    }
    flag = CVodeSetStopTime(f->cvode, t1);
    if (flag != CV_SUCCESS) { return flag; }
    double t_ret = t0;
    flag = CVode(f->cvode, t1, f->y, &t_ret, CV_NORMAL);
    if (flag < 0) { return flag; }
    if (t_ret != t1) { return CV_ILL_INPUT; /* cannot happen with a stop time; never report a wrong time */ }
    f->t_us = t_next_us;
    f->advances++;
    if (f->mode == HS_FLEET_FOH) {
        for (int i = 0; i < f->n; ++i) {
            for (int k = 0; k < 3; ++k) { f->u_prev[i][k] = f->u_next[i][k]; }
            f->w_prev[i] = f->w_next[i];
        }
        /* The norm of the integrated q is a gauge (fleet.h); only a gross drift, which the
         * radial term of quad.c prevents, would be worth a restart. */
        const double dev = qnorm_dev(y, f->n);
        f->qnorm_dev_max = dev > f->qnorm_dev_max ? dev : f->qnorm_dev_max;
        if (dev > HS_FLEET_QNORM_REPROJECT) {
            normalise_quats(y, f->n);
            f->projections++;
            flag = reinit(f, t1);
            if (flag != CV_SUCCESS) { return flag; }
        }
    }
    publish(f);
    return 0;
}

int64_t hs_fleet_time_us(const hs_fleet_t *f) { return f->t_us; }
int hs_fleet_count(const hs_fleet_t *f) { return f->n; }

const double *hs_fleet_state(const hs_fleet_t *f, int i)
{
    if (!f || i < 0 || i >= f->n) { return NULL; }
    return f->x_out + HS_QUAD_NX * i;
}

void hs_fleet_rotor_cmd(const hs_fleet_t *f, int i, double rotor_cmd[4])
{
    if (!f || i < 0 || i >= f->n) { return; }
    if (f->mode == HS_FLEET_FOH) {
        /* the continuous autopilot at the end of the last interval, computed on demand */
        hs_autopilot_rotor_cmd(&f->ap, &f->qp, f->x_out + HS_QUAD_NX * i, f->u_prev[i], f->w_prev[i], rotor_cmd);
        return;
    }
    for (int k = 0; k < 4; ++k) { rotor_cmd[k] = f->rotor_cmd[i][k]; }
}

void hs_fleet_stats(const hs_fleet_t *f, hs_fleet_stats_t *st)
{
    long v = 0;
    memset(st, 0, sizeof *st);
    st->rhs_evals = f->n_rhs;
    st->steps = f->steps_done + (CVodeGetNumSteps(f->cvode, &v) == CV_SUCCESS ? v : 0);
    v = 0;
    st->err_test_fails = f->etf_done + (CVodeGetNumErrTestFails(f->cvode, &v) == CV_SUCCESS ? v : 0);
    v = 0;
    st->nls_fails = f->nls_done + (CVodeGetNumNonlinSolvConvFails(f->cvode, &v) == CV_SUCCESS ? v : 0);
    st->reinits = f->reinits;
    st->projections = f->projections;
    st->advances = f->advances;
    st->qnorm_dev_max = f->qnorm_dev_max;
}
