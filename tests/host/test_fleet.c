/*
 * tests/host/test_fleet.c - CVODE integration of the fleet: equilibria, analytic solutions,
 * quaternion norm, exact tick times, determinism, argument checks.
 *
 * Tolerance argument used below: CVODE keeps each step's local error within
 * rtol |y| + atol (weighted RMS over all components, so each component within sqrt(17 n)
 * of that). For the non-contracting free-fall dynamics the global error is at most the sum
 * of local errors, so after n_steps it is bounded by n_steps sqrt(17 n) (rtol |y|max + atol),
 * computed from the run's own statistics.
 */
#include "adse_test.h"

#include <string.h>

#include "autopilot.h"
#include "fleet.h"
#include "quad.h"

#define TICK_US 2000

static void hover_state(const hs_quad_params_t *qp, double x[HS_QUAD_NX], double px)
{
    memset(x, 0, sizeof(double) * HS_QUAD_NX);
    x[0] = px;
    x[2] = 1.0;
    x[HS_QUAD_Q] = 1.0;
    const double w_h = hs_quad_hover_rotor_speed(qp);
    for (int r = 0; r < 4; ++r) { x[HS_QUAD_ROTOR_W + r] = w_h; }
}

static void defaults(hs_quad_params_t *qp, hs_autopilot_params_t *ap)
{
    hs_quad_params_default(qp);
    hs_autopilot_params_for(ap, qp);
}

static void test_hover_stays_put_10s(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    for (int mode = 0; mode < 2; ++mode) {
        double x0[2 * HS_QUAD_NX];
        hover_state(&qp, x0, 0.0);
        hover_state(&qp, x0 + HS_QUAD_NX, 3.0);
        char err[128];
        hs_fleet_t *f = hs_fleet_create_mode(2, &qp, &ap, x0, 1e-6, 1e-6, (hs_fleet_mode_t)mode, err, sizeof err);
        assert_non_null(f);
        const double zero[3] = {0.0, 0.0, 0.0};
        for (int64_t t = TICK_US; t <= 10000000; t += TICK_US) {
            hs_fleet_set_setpoint(f, 0, zero, 0.0);
            hs_fleet_set_setpoint(f, 1, zero, 0.0);
            assert_int_equal(hs_fleet_advance(f, t), 0);
        }
        /* The hover rotor speed makes every derivative zero up to the rounding of
         * k_f w^2 - m g / 4 (~1e-15 N); integrated twice over 10 s that is < 1e-12 m. */
        for (int i = 0; i < 2; ++i) {
            const double *x = hs_fleet_state(f, i);
            for (int k = 0; k < HS_QUAD_NX; ++k) {
                ADSE_ASSERT_NEAR(x[k], x0[HS_QUAD_NX * i + k], 1e-9 * (k >= HS_QUAD_ROTOR_W ? 700.0 : 1.0));
            }
        }
        hs_fleet_destroy(f);
    }
}

/* Free fall: rotors held at zero by a zero speed limit (the autopilot's commands clip). */
static void free_fall(double c_drag, int mode)
{
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    qp.w_max_rad_s = 0.0;
    qp.c_drag_Ns_m = c_drag;
    double x0[HS_QUAD_NX] = {0};
    const double p0[3] = {1.0, -2.0, 50.0}, v0[3] = {0.5, -0.3, 2.0};
    for (int k = 0; k < 3; ++k) {
        x0[k] = p0[k];
        x0[3 + k] = v0[k];
    }
    x0[HS_QUAD_Q] = 1.0;
    const double rtol = 1e-9, atol = 1e-9;
    char err[128];
    hs_fleet_t *f = hs_fleet_create_mode(1, &qp, &ap, x0, rtol, atol, (hs_fleet_mode_t)mode, err, sizeof err);
    assert_non_null(f);
    const double zero[3] = {0.0, 0.0, 0.0};
    const double g = qp.g_m_s2, m = qp.mass_kg;
    double worst_p = 0.0, worst_v = 0.0;
    for (int64_t t_us = TICK_US; t_us <= 3000000; t_us += TICK_US) {
        hs_fleet_set_setpoint(f, 0, zero, 0.0);
        assert_int_equal(hs_fleet_advance(f, t_us), 0);
        const double t = (double)t_us * 1e-6;
        const double *x = hs_fleet_state(f, 0);
        for (int k = 0; k < 3; ++k) {
            const double gk = k == 2 ? g : 0.0;
            double p, v;
            if (c_drag == 0.0) {
                p = p0[k] + v0[k] * t - 0.5 * gk * t * t;
                v = v0[k] - gk * t;
            } else {
                /* m v' = -m g e3 - c v: v = v_inf + (v0 - v_inf) e^{-c t / m}, v_inf = -m g / c */
                const double tau = m / c_drag, v_inf = -gk * tau;
                const double e = exp(-t / tau);
                v = v_inf + (v0[k] - v_inf) * e;
                p = p0[k] + v_inf * t + (v0[k] - v_inf) * tau * (1.0 - e);
            }
            worst_p = fmax(worst_p, fabs(x[k] - p));
            worst_v = fmax(worst_v, fabs(x[3 + k] - v));
        }
        assert_true(x[2] < p0[2] + 1.0); /* it falls */
    }
    hs_fleet_stats_t st;
    hs_fleet_stats(f, &st);
    /* |y| <= 60 (position 50 m, speed <= 30 m/s); see the header comment */
    const double bound = (double)st.steps * sqrt(17.0) * (rtol * 60.0 + atol);
    printf("[ fall     ] c_drag %.1f %s: max |p - exact| %.2e m, |v - exact| %.2e m/s, %ld steps, bound %.2e\n", c_drag,
           mode == HS_FLEET_FOH ? "FOH" : "ZOH", worst_p, worst_v, st.steps, bound);
    ADSE_ASSERT_NEAR(worst_p, 0.0, bound);
    ADSE_ASSERT_NEAR(worst_v, 0.0, bound);
    hs_fleet_destroy(f);
}

static void test_free_fall_no_drag(void **state)
{
    (void)state;
    free_fall(0.0, HS_FLEET_FOH);
    free_fall(0.0, HS_FLEET_ZOH);
}

static void test_free_fall_with_drag(void **state)
{
    (void)state;
    free_fall(1.0, HS_FLEET_FOH);
    free_fall(1.0, HS_FLEET_ZOH);
}

/* Aggressive changing setpoints: |u| up to 2 m/s, yaw rates up to 2 rad/s, jumps. */
static void aggressive_setpoint(adse_test_rng_t *rng, int64_t t_us, double u[3], double *w)
{
    const double t = (double)t_us * 1e-6;
    u[0] = 1.5 * sin(2.1 * t) + 0.3 * adse_test_rng_range(rng, -1.0, 1.0);
    u[1] = 1.5 * cos(1.7 * t);
    u[2] = 0.8 * sin(0.9 * t);
    *w = 2.0 * sin(1.3 * t) + ((t_us / 500000) % 2 == 0 ? 0.5 : -0.5);
}

static void test_quaternion_norm_long_aggressive_flight(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    for (int mode = 0; mode < 2; ++mode) {
        adse_test_rng_t rng = adse_test_rng_seeded("aggressive flight", 21);
        double x0[HS_QUAD_NX];
        hover_state(&qp, x0, 0.0);
        char err[128];
        hs_fleet_t *f = hs_fleet_create_mode(1, &qp, &ap, x0, 1e-6, 1e-6, (hs_fleet_mode_t)mode, err, sizeof err);
        assert_non_null(f);
        double worst = 0.0, tilt_max = 0.0, rate_max = 0.0;
        for (int64_t t = TICK_US; t <= 120000000; t += TICK_US) {
            double u[3], w;
            aggressive_setpoint(&rng, t, u, &w);
            hs_fleet_set_setpoint(f, 0, u, w);
            assert_int_equal(hs_fleet_advance(f, t), 0);
            const double *x = hs_fleet_state(f, 0);
            const double *q = &x[HS_QUAD_Q];
            const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            worst = fmax(worst, fabs(n - 1.0));
            double R[9];
            hs_quat_to_rot(q, R);
            tilt_max = fmax(tilt_max, acos(R[8]));
            rate_max = fmax(rate_max, fabs(x[HS_QUAD_OMEGA_B]) + fabs(x[HS_QUAD_OMEGA_B + 1]));
        }
        hs_fleet_stats_t st;
        hs_fleet_stats(f, &st);
        printf("[ qnorm    ] %s 120 s: max ||q| - 1| returned %.2e, integrated %.2e, projections %ld, "
               "max tilt %.2f rad, max |p|+|q| %.2f rad/s\n",
               mode == HS_FLEET_FOH ? "FOH" : "ZOH", worst, st.qnorm_dev_max, st.projections, tilt_max, rate_max);
        ADSE_ASSERT_NEAR(worst, 0.0, 1e-9);
        /* the flight is aggressive: it uses most of the tilt limit */
        assert_true(tilt_max > 0.3);
        if (mode == HS_FLEET_FOH) {
            /* the integrated norm drifts at the solver tolerance; the radial term holds it */
            ADSE_ASSERT_NEAR(st.qnorm_dev_max, 0.0, 1e-4);
            assert_int_equal(st.projections, 0);
        }
        hs_fleet_destroy(f);
    }
}

static void test_advance_lands_on_integer_ticks(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    double x0[HS_QUAD_NX];
    hover_state(&qp, x0, 0.0);
    char err[128];
    hs_fleet_t *f = hs_fleet_create(1, &qp, &ap, x0, 1e-6, 1e-6, err, sizeof err);
    assert_non_null(f);
    adse_test_rng_t rng = adse_test_rng_seeded("ticks", 22);
    int64_t t = 0;
    for (int k = 0; k < 3000; ++k) {
        /* irregular intervals of 1 us .. 5 ms */
        t += 1 + (int64_t)(adse_test_rng_uniform(&rng) * 5000.0);
        const double u[3] = {0.3, 0.0, 0.0};
        hs_fleet_set_setpoint(f, 0, u, 0.2);
        assert_int_equal(hs_fleet_advance(f, t), 0); /* fails if CVODE did not return at t */
        assert_true(hs_fleet_time_us(f) == t);
    }
    /* same time: nothing happens; the past: refused, nothing happens */
    double before[HS_QUAD_NX];
    memcpy(before, hs_fleet_state(f, 0), sizeof before);
    assert_int_equal(hs_fleet_advance(f, t), 0);
    assert_int_equal(hs_fleet_advance(f, t - 1), HS_FLEET_EPAST);
    assert_true(hs_fleet_time_us(f) == t);
    assert_memory_equal(before, hs_fleet_state(f, 0), sizeof before);
    hs_fleet_destroy(f);
}

static void test_one_long_advance_equals_many_ticks(void **state)
{
    (void)state;
    /* With a constant setpoint the FOH ramp is flat, so splitting an interval changes only
     * where CVODE stops, not the ODE: the states agree to the integration tolerance. */
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    double x0[HS_QUAD_NX];
    hover_state(&qp, x0, 0.0);
    char err[128];
    const double u[3] = {0.5, -0.2, 0.1};
    hs_fleet_t *a = hs_fleet_create(1, &qp, &ap, x0, 1e-10, 1e-12, err, sizeof err);
    hs_fleet_t *b = hs_fleet_create(1, &qp, &ap, x0, 1e-10, 1e-12, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    /* first interval: both ramp from 0 to u over the same 2 ms */
    hs_fleet_set_setpoint(a, 0, u, 0.3);
    hs_fleet_set_setpoint(b, 0, u, 0.3);
    assert_int_equal(hs_fleet_advance(a, TICK_US), 0);
    assert_int_equal(hs_fleet_advance(b, TICK_US), 0);
    assert_int_equal(hs_fleet_advance(a, 1000000), 0);
    for (int64_t t = 2 * TICK_US; t <= 1000000; t += TICK_US) {
        hs_fleet_set_setpoint(b, 0, u, 0.3);
        assert_int_equal(hs_fleet_advance(b, t), 0);
    }
    const double *xa = hs_fleet_state(a, 0), *xb = hs_fleet_state(b, 0);
    for (int k = 0; k < HS_QUAD_NX; ++k) {
        /* ~500 steps x local tolerance 1e-10 |y| (rotor speeds ~700 rad/s) */
        ADSE_ASSERT_NEAR(xa[k], xb[k], 1e-6 * (k >= HS_QUAD_ROTOR_W ? 700.0 : 1.0));
    }
    hs_fleet_destroy(a);
    hs_fleet_destroy(b);
}

static void run_for_determinism(hs_fleet_mode_t mode, double out[3 * HS_QUAD_NX])
{
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    double x0[3 * HS_QUAD_NX];
    for (int i = 0; i < 3; ++i) { hover_state(&qp, x0 + HS_QUAD_NX * i, 2.0 * (double)i); }
    char err[128];
    hs_fleet_t *f = hs_fleet_create_mode(3, &qp, &ap, x0, 1e-6, 1e-6, mode, err, sizeof err);
    assert_non_null(f);
    adse_test_rng_t rng = adse_test_rng_seeded("determinism", 23);
    for (int64_t t = TICK_US; t <= 2000000; t += TICK_US) {
        for (int i = 0; i < 3; ++i) {
            double u[3], w;
            aggressive_setpoint(&rng, t + 100000 * i, u, &w);
            hs_fleet_set_setpoint(f, i, u, w);
        }
        assert_int_equal(hs_fleet_advance(f, t), 0);
    }
    for (int i = 0; i < 3; ++i) { memcpy(out + HS_QUAD_NX * i, hs_fleet_state(f, i), sizeof(double) * HS_QUAD_NX); }
    hs_fleet_destroy(f);
}

static void test_determinism(void **state)
{
    (void)state;
    for (int mode = 0; mode < 2; ++mode) {
        double a[3 * HS_QUAD_NX], b[3 * HS_QUAD_NX];
        run_for_determinism((hs_fleet_mode_t)mode, a);
        run_for_determinism((hs_fleet_mode_t)mode, b);
        assert_memory_equal(a, b, sizeof a);
        /* and the run did something */
        assert_true(fabs(a[0]) > 1e-3);
    }
}

static void test_create_rejects_bad_arguments(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    defaults(&qp, &ap);
    double x0[(HS_FLEET_MAX + 1) * HS_QUAD_NX];
    for (int i = 0; i <= HS_FLEET_MAX; ++i) { hover_state(&qp, x0 + HS_QUAD_NX * i, (double)i); }
    char err[128];
    err[0] = '\0';
    assert_null(hs_fleet_create(0, &qp, &ap, x0, 1e-6, 1e-6, err, sizeof err));
    assert_true(strlen(err) > 0);
    assert_null(hs_fleet_create(HS_FLEET_MAX + 1, &qp, &ap, x0, 1e-6, 1e-6, err, sizeof err));
    assert_null(hs_fleet_create(1, &qp, &ap, x0, 0.0, 1e-6, err, sizeof err));
    assert_null(hs_fleet_create(1, &qp, &ap, x0, 1e-6, -1.0, err, sizeof err));
    assert_null(hs_fleet_create(1, NULL, &ap, x0, 1e-6, 1e-6, err, sizeof err));
    x0[HS_QUAD_Q] = 0.0;
    assert_null(hs_fleet_create(1, &qp, &ap, x0, 1e-6, 1e-6, err, sizeof err));
    x0[HS_QUAD_Q] = NAN;
    assert_null(hs_fleet_create(1, &qp, &ap, x0, 1e-6, 1e-6, err, sizeof err));
    x0[HS_QUAD_Q] = 2.0; /* non-unit: accepted and normalised */
    hs_fleet_t *f = hs_fleet_create(HS_FLEET_MAX, &qp, &ap, x0, 1e-6, 1e-6, err, sizeof err);
    assert_non_null(f);
    ADSE_ASSERT_NEAR(hs_fleet_state(f, 0)[HS_QUAD_Q], 1.0, 1e-15);
    assert_null(hs_fleet_state(f, HS_FLEET_MAX));
    assert_null(hs_fleet_state(f, -1));
    assert_int_equal(hs_fleet_count(f), HS_FLEET_MAX);
    double cmd[4];
    hs_fleet_rotor_cmd(f, 0, cmd);
    ADSE_ASSERT_REL(cmd[0], hs_quad_hover_rotor_speed(&qp), 1e-9);
    hs_fleet_destroy(f);
    hs_fleet_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hover_stays_put_10s),
        cmocka_unit_test(test_free_fall_no_drag),
        cmocka_unit_test(test_free_fall_with_drag),
        cmocka_unit_test(test_quaternion_norm_long_aggressive_flight),
        cmocka_unit_test(test_advance_lands_on_integer_ticks),
        cmocka_unit_test(test_one_long_advance_equals_many_ticks),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_create_rejects_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
