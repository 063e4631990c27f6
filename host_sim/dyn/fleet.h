/*
 * host_sim/fleet.h - all vehicles of a run, integrated together with SUNDIALS CVODE.
 *
 * One CVODE instance (Adams-Moulton, fixed-point iteration) integrates the 17 N states of
 * N <= HS_FLEET_MAX quadrotors (quad.h layout, vehicle i at offset 17 i), each flown by its
 * autopilot (autopilot.h). Time is integer microseconds, starting at t_us = 0 with x0.
 *
 * Usage per control tick k (t_k -> t_k+1):
 *     for each i: hs_fleet_set_setpoint(f, i, u_b, w);      setpoint valid for [t_k, t_k+1]
 *     hs_fleet_advance(f, t_k+1_us);                         lands exactly on t_k+1
 *     hs_fleet_state(f, i) ...                                state at t_k+1
 *
 * Two ways of applying the setpoint, both never stepping across an input discontinuity:
 *   HS_FLEET_FOH (default): the autopilot runs in continuous time inside the ODE right-hand
 *     side; its setpoint is a first-order hold, ramping linearly over [t_k, t_k+1] from the
 *     setpoint of the previous interval to the new one (the setpoint before the first advance
 *     is u = 0, w = 0). The right-hand side is then continuous in t, so CVODE continues across
 *     ticks (stop time at each tick, no re-initialisation). The setpoint therefore takes
 *     effect with an average delay of half an interval.
 *   HS_FLEET_ZOH: the autopilot runs once per advance at t_k on the state at t_k; its rotor
 *     commands are held over the interval (zero-order hold, like a 500 Hz flight controller);
 *     CVODE is re-initialised at every tick because the commands jump.
 *
 * Quaternion norm: the right-hand side uses R(q/|q|) and q' = 1/2 q (x) omega plus a weak
 * radial term (quad.h), so the direction q/|q| evolves independently of |q|: the norm of
 * the integrated q is a gauge with no physical effect, and CVODE's error in it is harmless.
 * hs_fleet_state() returns the state with q divided by its norm (||q| - 1| <= ~4e-16). The
 * largest deviation of the integrated norm is reported in the stats; beyond
 * HS_FLEET_QNORM_REPROJECT (never reached in practice) the integrated q are normalised and
 * CVODE is re-initialised (counted as a projection). In ZOH mode, where CVODE restarts at
 * every tick anyway, the integrated q are normalised at every tick.
 *
 * Deterministic: the same inputs give bit-identical states. Not thread-safe per instance;
 * separate instances are independent. Memory is allocated only in hs_fleet_create.
 */
#ifndef HS_FLEET_H
#define HS_FLEET_H

#include <stddef.h>
#include <stdint.h>

#include "autopilot.h"
#include "quad.h"

#ifndef HS_FLEET_MAX
#ifdef ADSE_MAX_AGENTS /* the build's team size (make AGENTS=N passes it on the command line) */
#define HS_FLEET_MAX ADSE_MAX_AGENTS
#else
#define HS_FLEET_MAX 8
#endif
#endif
#define HS_FLEET_QNORM_REPROJECT 1e-3

typedef enum { HS_FLEET_FOH = 0, HS_FLEET_ZOH = 1 } hs_fleet_mode_t;

typedef struct hs_fleet hs_fleet_t;

typedef struct {
    long rhs_evals;       /* right-hand-side evaluations (each covers all N vehicles) */
    long steps;           /* CVODE internal steps */
    long err_test_fails;  /* CVODE local error test failures */
    long nls_fails;       /* fixed-point convergence failures */
    long reinits;         /* CVodeReInit calls (ZOH: one per tick; FOH: projections only) */
    long projections;     /* quaternion normalisations */
    long advances;        /* successful hs_fleet_advance calls that moved time */
    double qnorm_dev_max; /* FOH: largest ||q| - 1| of the integrated (not the returned) q */
} hs_fleet_stats_t;

/* n in 1..HS_FLEET_MAX; qp, ap copied; x0 has 17 n doubles (quaternions need not be
 * normalised: they are normalised here). rtol, atol > 0 (scalar CVODE tolerances; rotor
 * speeds are ~700 rad/s so rtol governs them). Returns NULL and a message in err on failure. */
hs_fleet_t *hs_fleet_create(int n, const hs_quad_params_t *qp, const hs_autopilot_params_t *ap, const double *x0,
                            double rtol, double atol, char *err, size_t errlen);
/* Same with an explicit setpoint mode (hs_fleet_create uses HS_FLEET_FOH). */
hs_fleet_t *hs_fleet_create_mode(int n, const hs_quad_params_t *qp, const hs_autopilot_params_t *ap, const double *x0,
                                 double rtol, double atol, hs_fleet_mode_t mode, char *err, size_t errlen);
void hs_fleet_destroy(hs_fleet_t *f); /* NULL is fine */

/* Setpoint of vehicle i for the next advance: yaw-frame velocity u_b [m/s], yaw rate w
 * [rad/s]. Ignored (returns) for i out of range. */
void hs_fleet_set_setpoint(hs_fleet_t *f, int i, const double u_b[3], double w_rad_s);

/* Integrate from the current time to exactly t_next_us. Returns 0 on success (also when
 * t_next_us equals the current time: nothing happens), HS_FLEET_EPAST when t_next_us is in
 * the past (nothing happens), or the (negative) CVODE flag on an integrator failure, after
 * which the fleet must be destroyed. */
#define HS_FLEET_EPAST (-1000)
int hs_fleet_advance(hs_fleet_t *f, int64_t t_next_us);

int64_t hs_fleet_time_us(const hs_fleet_t *f);
int hs_fleet_count(const hs_fleet_t *f);
/* 17 doubles of vehicle i at hs_fleet_time_us(); valid until the next advance. NULL for i
 * out of range. */
const double *hs_fleet_state(const hs_fleet_t *f, int i);
/* Rotor commands [rad/s] of vehicle i last applied (ZOH) or evaluated at the end of the
 * last interval (FOH). */
void hs_fleet_rotor_cmd(const hs_fleet_t *f, int i, double rotor_cmd[4]);
void hs_fleet_stats(const hs_fleet_t *f, hs_fleet_stats_t *st);

#endif /* HS_FLEET_H */
