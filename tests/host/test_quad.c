/*
 * tests/host/test_quad.c - quadrotor model helpers and closed-loop autopilot behaviour.
 *
 * Closed-loop tests fly one vehicle through the fleet (CVODE, FOH mode, rtol 1e-8, atol
 * 1e-10), whose integration error is orders of magnitude below the tolerances asserted here
 * (test_fleet.c bounds it), so the bounds below are about the controller, not the solver.
 */
#include "adse_test.h"

#include <string.h>

#include "autopilot.h"
#include "fleet.h"
#include "quad.h"

#define TICK_US 2000
#define PI_D 3.14159265358979323846

static void hover_state(const hs_quad_params_t *qp, double x[HS_QUAD_NX])
{
    memset(x, 0, sizeof(double) * HS_QUAD_NX);
    x[2] = 1.0;
    x[HS_QUAD_Q] = 1.0;
    const double w_h = hs_quad_hover_rotor_speed(qp);
    for (int r = 0; r < 4; ++r) { x[HS_QUAD_ROTOR_W + r] = w_h; }
}

static void random_quat(adse_test_rng_t *rng, double q[4])
{
    double n = 0.0;
    for (int k = 0; k < 4; ++k) {
        q[k] = adse_test_rng_normal(rng);
        n += q[k] * q[k];
    }
    n = sqrt(n);
    for (int k = 0; k < 4; ++k) { q[k] /= n; }
}

/* ---- model and helpers ---- */

static void test_rotation_orthonormal_and_axes(void **state)
{
    (void)state;
    adse_test_rng_t rng = adse_test_rng_seeded("rotation", 11);
    for (int trial = 0; trial < 200; ++trial) {
        double q[4], R[9];
        random_quat(&rng, q);
        hs_quat_to_rot(q, R);
        for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b) {
                double d = 0.0;
                for (int k = 0; k < 3; ++k) { d += R[3 * k + a] * R[3 * k + b]; }
                ADSE_ASSERT_NEAR(d, a == b ? 1.0 : 0.0, 1e-14);
            }
        }
        const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                           R[2] * (R[3] * R[7] - R[4] * R[6]);
        ADSE_ASSERT_NEAR(det, 1.0, 1e-14);
    }
    /* yaw of 90 deg about z maps body x to world y */
    const double s = sqrt(0.5);
    const double qz[4] = {s, 0.0, 0.0, s};
    double R[9];
    hs_quat_to_rot(qz, R);
    ADSE_ASSERT_NEAR(R[3], 1.0, 1e-15); /* R21 */
    ADSE_ASSERT_NEAR(R[0], 0.0, 1e-15);
    ADSE_ASSERT_NEAR(hs_quat_yaw(qz), (PI_D / 2.0), 1e-15);
    /* a non-unit quaternion describes the same rotation */
    const double q2[4] = {2.0 * s, 0.0, 0.0, 2.0 * s};
    ADSE_ASSERT_NEAR(hs_quat_yaw(q2), (PI_D / 2.0), 1e-15);
}

static void test_yaw_rate_matches_finite_difference(void **state)
{
    (void)state;
    adse_test_rng_t rng = adse_test_rng_seeded("yaw rate", 12);
    for (int trial = 0; trial < 200; ++trial) {
        double x[HS_QUAD_NX] = {0}, xd[HS_QUAD_NX], cmd[4] = {0};
        hs_quad_params_t qp;
        hs_quad_params_default(&qp);
        random_quat(&rng, &x[HS_QUAD_Q]);
        double R[9];
        hs_quat_to_rot(&x[HS_QUAD_Q], R);
        if (R[0] * R[0] + R[3] * R[3] < 0.05) {
            continue; /* near the pitch singularity the check is ill-conditioned */
        }
        for (int k = 0; k < 3; ++k) { x[HS_QUAD_OMEGA_B + k] = adse_test_rng_range(&rng, -2.0, 2.0); }
        hs_quad_rhs(&qp, x, cmd, xd);
        /* central difference of psi along q' (the radial term is zero at |q| = 1) */
        const double h = 1e-6;
        double qp_[4], qm_[4];
        for (int k = 0; k < 4; ++k) {
            qp_[k] = x[HS_QUAD_Q + k] + h * xd[HS_QUAD_Q + k];
            qm_[k] = x[HS_QUAD_Q + k] - h * xd[HS_QUAD_Q + k];
        }
        double dpsi = hs_quat_yaw(qp_) - hs_quat_yaw(qm_);
        dpsi = atan2(sin(dpsi), cos(dpsi));
        const double fd = dpsi / (2.0 * h);
        /* O(h^2 |psi'''|) truncation plus 1e-16/h rounding: 1e-6 absolute is generous */
        ADSE_ASSERT_NEAR(hs_quad_yaw_rate(&x[HS_QUAD_Q], &x[HS_QUAD_OMEGA_B]), fd, 1e-6 * (1.0 + fabs(fd)));
        /* and the Euler-angle form (cos(phi) w_z + sin(phi) w_y) / cos(theta) */
        const double phi = atan2(R[7], R[8]), theta = -asin(R[6]);
        const double euler = (cos(phi) * x[HS_QUAD_OMEGA_B + 2] + sin(phi) * x[HS_QUAD_OMEGA_B + 1]) / cos(theta);
        ADSE_ASSERT_NEAR(hs_quad_yaw_rate(&x[HS_QUAD_Q], &x[HS_QUAD_OMEGA_B]), euler, 1e-12 * (1.0 + fabs(euler)));
    }
}

static void test_yaw_frame_velocity(void **state)
{
    (void)state;
    double x[HS_QUAD_NX] = {0}, u[3];
    const double psi = 0.3;
    x[HS_QUAD_Q] = cos(psi / 2.0);
    x[HS_QUAD_Q + 3] = sin(psi / 2.0);
    x[HS_QUAD_V_W] = cos(psi);
    x[HS_QUAD_V_W + 1] = sin(psi);
    x[HS_QUAD_V_W + 2] = -0.5;
    hs_quad_u_b(x, u);
    ADSE_ASSERT_NEAR(u[0], 1.0, 1e-15);
    ADSE_ASSERT_NEAR(u[1], 0.0, 1e-15);
    ADSE_ASSERT_NEAR(u[2], -0.5, 1e-15);
}

static void test_mixer_inverts_wrench(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_quad_params_default(&qp);
    adse_test_rng_t rng = adse_test_rng_seeded("mixer", 13);
    for (int trial = 0; trial < 100; ++trial) {
        double w[4], W[4], w_sq[4];
        for (int r = 0; r < 4; ++r) { w[r] = adse_test_rng_range(&rng, 0.0, qp.w_max_rad_s); }
        hs_quad_wrench(&qp, w, W);
        hs_quad_mix(&qp, W, w_sq);
        for (int r = 0; r < 4; ++r) {
            /* rounding at the scale of w_max^2 = 1e6 (rad/s)^2 */
            ADSE_ASSERT_NEAR(w_sq[r], w[r] * w[r], 1e-8);
        }
    }
    /* signs: more thrust on the front rotors (1, 3) pitches nose up (tau_y < 0); on the left
     * rotors (2, 3) rolls right side down (tau_x > 0); CW rotors (3, 4) yaw positive. */
    const double w_h = hs_quad_hover_rotor_speed(&qp);
    double W[4];
    const double front[4] = {w_h + 10, w_h - 10, w_h + 10, w_h - 10};
    hs_quad_wrench(&qp, front, W);
    assert_true(W[2] < 0.0);
    const double left[4] = {w_h - 10, w_h + 10, w_h + 10, w_h - 10};
    hs_quad_wrench(&qp, left, W);
    assert_true(W[1] > 0.0);
    const double cw[4] = {w_h - 10, w_h - 10, w_h + 10, w_h + 10};
    hs_quad_wrench(&qp, cw, W);
    assert_true(W[3] > 0.0);
    ADSE_ASSERT_NEAR(W[1], 0.0, 1e-12);
    ADSE_ASSERT_NEAR(W[2], 0.0, 1e-12);
}

static void test_hover_is_equilibrium_of_rhs(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_quad_params_default(&qp);
    double x[HS_QUAD_NX], xd[HS_QUAD_NX];
    hover_state(&qp, x);
    ADSE_ASSERT_NEAR(hs_quad_hover_rotor_speed(&qp), 700.357, 1e-3); /* sqrt(9.81 / 2e-5) */
    hs_quad_rhs(&qp, x, &x[HS_QUAD_ROTOR_W], xd);
    for (int k = 0; k < HS_QUAD_NX; ++k) { ADSE_ASSERT_NEAR(xd[k], 0.0, 1e-12); /* rounding of k_f w^2 - m g / 4 */ }
}

static void test_quaternion_rate_tangent_and_radial(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_quad_params_default(&qp);
    adse_test_rng_t rng = adse_test_rng_seeded("qdot", 14);
    for (int trial = 0; trial < 100; ++trial) {
        double x[HS_QUAD_NX] = {0}, xd[HS_QUAD_NX], cmd[4] = {0};
        random_quat(&rng, &x[HS_QUAD_Q]);
        for (int k = 0; k < 3; ++k) { x[HS_QUAD_OMEGA_B + k] = adse_test_rng_range(&rng, -10.0, 10.0); }
        const double scale = adse_test_rng_range(&rng, 0.9, 1.1);
        for (int k = 0; k < 4; ++k) { x[HS_QUAD_Q + k] *= scale; }
        hs_quad_rhs(&qp, x, cmd, xd);
        double qq = 0.0, qqd = 0.0;
        for (int k = 0; k < 4; ++k) {
            qq += x[HS_QUAD_Q + k] * x[HS_QUAD_Q + k];
            qqd += x[HS_QUAD_Q + k] * xd[HS_QUAD_Q + k];
        }
        /* d|q|^2/dt / 2 = k_q (1 - |q|^2) |q|^2: only the radial term changes the norm */
        ADSE_ASSERT_NEAR(qqd, HS_QUAD_QNORM_GAIN_1_S * (1.0 - qq) * qq, 1e-13);
    }
}

/* ---- closed loop through the fleet ---- */

typedef struct {
    double t_settle_s; /* last time outside the 2 % band */
    double overshoot;  /* (max - target) / target */
    double cross_max;  /* largest |velocity| in the other two yaw-frame axes */
} step_result_t;

static step_result_t fly_step(hs_fleet_mode_t mode, int axis, double target, double T_s)
{
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    hs_quad_params_default(&qp);
    hs_autopilot_params_for(&ap, &qp);
    double x0[HS_QUAD_NX];
    hover_state(&qp, x0);
    char err[128];
    hs_fleet_t *f = hs_fleet_create_mode(1, &qp, &ap, x0, 1e-8, 1e-10, mode, err, sizeof err);
    assert_non_null(f);
    double u_sp[3] = {0.0, 0.0, 0.0};
    u_sp[axis] = target;
    step_result_t r = {0.0, 0.0, 0.0};
    double u_max = 0.0;
    for (int64_t t = TICK_US; t <= (int64_t)(T_s * 1e6); t += TICK_US) {
        hs_fleet_set_setpoint(f, 0, u_sp, 0.0);
        assert_int_equal(hs_fleet_advance(f, t), 0);
        double u[3];
        hs_quad_u_b(hs_fleet_state(f, 0), u);
        u_max = u[axis] > u_max ? u[axis] : u_max;
        if (fabs(u[axis] - target) > 0.02 * target) { r.t_settle_s = (double)t * 1e-6; }
        for (int k = 0; k < 3; ++k) {
            if (k != axis) { r.cross_max = fabs(u[k]) > r.cross_max ? fabs(u[k]) : r.cross_max; }
        }
    }
    r.overshoot = (u_max - target) / target;
    hs_fleet_destroy(f);
    return r;
}

static void test_velocity_step_response(void **state)
{
    (void)state;
    const char *axis_name[3] = {"u_x", "u_y", "u_z"};
    for (int mode = 0; mode < 2; ++mode) {
        for (int axis = 0; axis < 3; ++axis) {
            const step_result_t r = fly_step((hs_fleet_mode_t)mode, axis, 0.7, 3.0);
            printf("[ step     ] %s 0.7 m/s step on %s: 2%% settling %.3f s, overshoot %.2f %%, "
                   "cross-axis max %.2e m/s\n",
                   mode == HS_FLEET_FOH ? "FOH" : "ZOH", axis_name[axis], r.t_settle_s, 100.0 * r.overshoot,
                   r.cross_max);
            /* Linear design (autopilot.h): 2 % settling 9.08/16 = 0.57 s horizontal,
             * 5.83/16 = 0.36 s vertical, no overshoot; measured 0.59 / 0.36 s in both modes.
             * Assert with ~15 % margin, overshoot at most 1 %. */
            const double t_max = axis < 2 ? 0.68 : 0.42;
            assert_true(r.t_settle_s > 0.0);
            assert_true(r.t_settle_s < t_max);
            assert_true(r.overshoot < 0.01);
            /* the axes are decoupled up to the small-angle approximation (measured 7.2e-3) */
            assert_true(r.cross_max < 0.015);
        }
    }
}

static void test_yaw_rate_tracking(void **state)
{
    (void)state;
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    hs_quad_params_default(&qp);
    hs_autopilot_params_for(&ap, &qp);
    double x0[HS_QUAD_NX];
    hover_state(&qp, x0);
    char err[128];
    hs_fleet_t *f = hs_fleet_create(1, &qp, &ap, x0, 1e-8, 1e-10, err, sizeof err);
    assert_non_null(f);
    /* yaw at 0.5 rad/s while flying 0.5 m/s forward in the yaw frame */
    const double u_sp[3] = {0.5, 0.0, 0.0}, w_sp = 0.5;
    double psi_unwrapped = 0.0, psi_prev = 0.0, psi_at_1s = 0.0, t_settle = 0.0;
    double werr_max = 0.0, uerr_max = 0.0;
    for (int64_t t = TICK_US; t <= 4000000; t += TICK_US) {
        hs_fleet_set_setpoint(f, 0, u_sp, w_sp);
        assert_int_equal(hs_fleet_advance(f, t), 0);
        const double *x = hs_fleet_state(f, 0);
        const double psi = hs_quat_yaw(&x[HS_QUAD_Q]);
        psi_unwrapped += atan2(sin(psi - psi_prev), cos(psi - psi_prev));
        psi_prev = psi;
        const double wr = hs_quad_yaw_rate(&x[HS_QUAD_Q], &x[HS_QUAD_OMEGA_B]);
        if (fabs(wr - w_sp) > 0.02 * w_sp) { t_settle = (double)t * 1e-6; }
        if (t == 1000000) { psi_at_1s = psi_unwrapped; }
        if (t > 2000000) {
            double u[3];
            hs_quad_u_b(x, u);
            werr_max = fabs(wr - w_sp) > werr_max ? fabs(wr - w_sp) : werr_max;
            uerr_max = fabs(u[0] - u_sp[0]) > uerr_max ? fabs(u[0] - u_sp[0]) : uerr_max;
            uerr_max = fabs(u[1]) > uerr_max ? fabs(u[1]) : uerr_max;
        }
    }
    printf("[ yaw      ] 0.5 rad/s yaw-rate step at 0.5 m/s: 2%% settling %.3f s, after 2 s |w err| <= %.2e "
           "rad/s, |u err| <= %.2e m/s, psi(4 s) - psi(1 s) = %.6f rad\n",
           t_settle, werr_max, uerr_max, psi_unwrapped - psi_at_1s);
    /* (s+12)^2: 2 % settling 5.83/12 = 0.49 s; measured 0.58 s (coupled with the velocity loop) */
    assert_true(t_settle > 0.3);
    assert_true(t_settle < 0.68);
    ADSE_ASSERT_NEAR(werr_max, 0.0, 1e-6); /* exact yaw kinematics in the controller */
    /* Steady yaw-frame velocity error while yawing: the tilt target rotates with psi and
     * the attitude loop follows it with a phase lag ~ w (1/k_att + 1/k_rate + 1/bw) = 0.08 rad,
     * an acceleration error ~ 0.56 m/s^2 x 0.08 / K_v_xy ~ 1e-2 m/s; measured 5.9e-3. */
    ADSE_ASSERT_NEAR(uerr_max, 0.0, 1e-2);
    ADSE_ASSERT_NEAR(psi_unwrapped - psi_at_1s, w_sp * 3.0, 1e-3); /* measured error 4e-5 rad */
    hs_fleet_destroy(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotation_orthonormal_and_axes),
        cmocka_unit_test(test_yaw_rate_matches_finite_difference),
        cmocka_unit_test(test_yaw_frame_velocity),
        cmocka_unit_test(test_mixer_inverts_wrench),
        cmocka_unit_test(test_hover_is_equilibrium_of_rhs),
        cmocka_unit_test(test_quaternion_rate_tangent_and_radial),
        cmocka_unit_test(test_velocity_step_response),
        cmocka_unit_test(test_yaw_rate_tracking),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
