/* test_sfm.c - bearing kinematics (7), gain H, and the SfM observer (8). */
#include "adse_test.h"

#include <string.h>

#include "adse/params.h"
#include "adse/energy.h"
#include "adse/observ.h"
#include "adse/sfm.h"
#include "team.h"

/* Sect. V: alpha = 10, h = 10 (the table's defaults); chi_min 0.02 1/m here (50 m),
 * as these tests were written with. */
static adse_sfm_params_t paper_params(void)
{
    adse_sfm_params_t p = adse_sfm_params_paper();
    p.chi_min = ADSE_R(0.02);
    return p;
}

/* ---------------------------------------------------------------- (7) */

/*
 * (beta(t+h) - beta(t-h))/2h against -S beta w_i + P u_ij chi with the
 * agents moved exactly by model (1). Central difference: truncation
 * h^2 |beta'''|/6 with |beta'''| <= ~(|u_ij| chi + |w|)^3 ~ 30 here; rounding
 * eps |beta| / h. Float: h = 1e-2 gives 5e-4 + 1e-5; double: h = 1e-5 gives
 * 5e-9 + 1e-11. Tolerances from that bound; measured max error 2.3e-4
 * (float) and 2.3e-10 (double).
 */
static void test_bearing_kinematics_fd(void **state)
{
    const adse_real_t h = ADSE_TEST_TOL(ADSE_R(1e-2), ADSE_R(1e-5));
    const double tol = ADSE_TEST_TOL(1e-3, 1e-8);
    adse_test_rng_t rng = adse_test_rng_seeded("bearing_kinematics_fd", 7u);
    double max_err = 0.0;
    int n;
    (void)state;
    for (n = 0; n < 200; ++n) {
        const adse_vec3_t p_i = adse_v3((adse_real_t)adse_test_rng_range(&rng, -2, 2),
                                        (adse_real_t)adse_test_rng_range(&rng, -2, 2),
                                        (adse_real_t)adse_test_rng_range(&rng, -1, 1));
        const adse_vec3_t p_j = adse_v3_axpy(p_i, (adse_real_t)adse_test_rng_range(&rng, 1.0, 4.0),
                                             adse_test_rng_unit(&rng));
        const adse_real_t psi_i = (adse_real_t)adse_test_rng_range(&rng, -3.1, 3.1);
        const adse_real_t psi_j = (adse_real_t)adse_test_rng_range(&rng, -3.1, 3.1);
        const adse_real_t w_i = (adse_real_t)adse_test_rng_range(&rng, -1.0, 1.0);
        const adse_real_t w_j = (adse_real_t)adse_test_rng_range(&rng, -1.0, 1.0);
        const adse_vec3_t u_i = adse_v3_scale(adse_test_rng_unit(&rng),
                                              (adse_real_t)adse_test_rng_range(&rng, 0.1, 1.0));
        const adse_vec3_t u_j = adse_v3_scale(adse_test_rng_unit(&rng),
                                              (adse_real_t)adse_test_rng_range(&rng, 0.1, 1.0));
        adse_vec3_t pi_p, pi_m, pj_p, pj_m, b_p, b_m, fd, model, beta, u_ij;
        adse_real_t yi_p, yi_m, yj_p, yj_m, chi;
        pi_p = pi_m = p_i;
        yi_p = yi_m = psi_i;
        pj_p = pj_m = p_j;
        yj_p = yj_m = psi_j;
        adse_team_flow_r(&pi_p, &yi_p, u_i, w_i, h);
        adse_team_flow_r(&pi_m, &yi_m, u_i, w_i, -h);
        adse_team_flow_r(&pj_p, &yj_p, u_j, w_j, h);
        adse_team_flow_r(&pj_m, &yj_m, u_j, w_j, -h);
        b_p = adse_team_bearing_r(pi_p, yi_p, pj_p);
        b_m = adse_team_bearing_r(pi_m, yi_m, pj_m);
        fd = adse_v3_scale(adse_v3_sub(b_p, b_m), ADSE_R(1.0) / (ADSE_R(2.0) * h));

        beta = adse_team_bearing_r(p_i, psi_i, p_j);
        chi = ADSE_R(1.0) / adse_v3_norm(adse_v3_sub(p_j, p_i));
        u_ij = adse_v3_sub(adse_v3_rotz(psi_j - psi_i, u_j), u_i);
        model = adse_v3_axpy(adse_v3_scale(adse_v3_skew_e3(beta), -w_i), chi, adse_v3_project(beta, u_ij));
        ADSE_ASSERT_V3_NEAR(fd, model, tol);
        max_err = fmax(max_err, (double)adse_v3_norm(adse_v3_sub(fd, model)));
    }
    printf("[ measure  ] (7) vs central FD: max |error| = %.3g (tol %.3g)\n", max_err, tol);
}

/* ---------------------------------------------------------------- gain H */

static void test_gain_eigenstructure(void **state)
{
    const adse_sfm_params_t prm = paper_params();
    const double tol = ADSE_TEST_TOL(2e-5, 1e-12); /* a few eps of entries up to ~2 sqrt(alpha lambda) ~ 10 */
    adse_test_rng_t rng = adse_test_rng_seeded("gain_eigenstructure", 11u);
    int n, r, c;
    (void)state;
    for (n = 0; n < 100; ++n) {
        const adse_vec3_t beta = adse_test_rng_unit(&rng);
        const adse_vec3_t u = adse_v3_scale(adse_test_rng_unit(&rng),
                                            (adse_real_t)adse_test_rng_range(&rng, 0.05, 2.0));
        const adse_mat3_t H = adse_sfm_gain(&prm, beta, u);
        const adse_real_t lambda = adse_observ_lambda(beta, u);
        const adse_real_t c1 = ADSE_R(2.0) * ADSE_SQRT(prm.alpha * lambda);
        adse_vec3_t v, e2;
        if (!(lambda > ADSE_R(1e-3))) continue; /* nearly parallel draw: v ill-conditioned for the check */
        v = adse_v3_scale(adse_v3_project(beta, u), ADSE_R(1.0) / ADSE_SQRT(lambda));
        e2 = adse_v3_cross(beta, v);
        for (r = 0; r < 3; ++r)
            for (c = 0; c < 3; ++c) ADSE_ASSERT_NEAR(H.m[r][c], H.m[c][r], tol);
        /* {v, beta, beta x v} is an orthonormal eigenbasis. */
        ADSE_ASSERT_V3_NEAR(adse_m3_mulv(H, v), adse_v3_scale(v, c1), tol);
        ADSE_ASSERT_V3_NEAR(adse_m3_mulv(H, beta), adse_v3_scale(beta, prm.h), tol);
        ADSE_ASSERT_V3_NEAR(adse_m3_mulv(H, e2), adse_v3_scale(e2, prm.h), tol);
    }
}

static void test_gain_fallback(void **state)
{
    const adse_sfm_params_t prm = paper_params();
    const adse_vec3_t beta = adse_v3(ADSE_R(0.6), ADSE_R(0.0), ADSE_R(0.8));
    const adse_mat3_t H0 = adse_sfm_gain(&prm, beta, adse_v3_scale(beta, ADSE_R(3.0))); /* u parallel: lambda = 0 */
    const adse_mat3_t Hz = adse_sfm_gain(&prm, beta, adse_v3_zero());
    /* lambda = 4e-6, just above the floor: the v eigenvalue is 2 sqrt(4e-5) = 0.0126, not h. */
    const adse_vec3_t u_small = adse_v3(ADSE_R(0.0), ADSE_R(2e-3), ADSE_R(0.0));
    const adse_mat3_t Hs = adse_sfm_gain(&prm, beta, u_small);
    int r, c;
    (void)state;
    for (r = 0; r < 3; ++r)
        for (c = 0; c < 3; ++c) {
            ADSE_ASSERT_NEAR(H0.m[r][c], r == c ? prm.h : ADSE_R(0.0), ADSE_TEST_TOL(1e-6, 1e-14));
            ADSE_ASSERT_NEAR(Hz.m[r][c], r == c ? prm.h : ADSE_R(0.0), 0.0);
        }
    ADSE_ASSERT_NEAR(Hs.m[1][1], 2.0 * sqrt(10.0 * 4e-6), ADSE_TEST_TOL(1e-5, 1e-12));
    ADSE_ASSERT_NEAR(Hs.m[0][0], prm.h, 0.0);
}

/* ---------------------------------------------------------------- one step */

/* One step against (8) written out with the matrix H: includes -chi^2 u^T beta. */
static void test_step_matches_8(void **state)
{
    const adse_sfm_params_t prm = paper_params();
    const adse_vec3_t beta = adse_v3(ADSE_R(0.48), ADSE_R(0.6), ADSE_R(0.64));
    const adse_vec3_t beta_hat = adse_v3(ADSE_R(0.5), ADSE_R(0.58), ADSE_R(0.65));
    const adse_vec3_t u = adse_v3(ADSE_R(0.3), ADSE_R(-0.2), ADSE_R(0.4));
    const adse_real_t w = ADSE_R(0.7), dt = ADSE_R(0.002), chi0 = ADSE_R(0.8);
    const adse_mat3_t H = adse_sfm_gain(&prm, beta, u);
    const adse_vec3_t xi = adse_v3_sub(beta_hat, beta), Pu = adse_v3_project(beta, u);
    const adse_vec3_t bdot = adse_v3_sub(adse_v3_axpy(adse_v3_scale(adse_v3_skew_e3(beta), -w), chi0, Pu),
                                         adse_m3_mulv(H, xi));
    const adse_real_t cdot = -chi0 * chi0 * adse_v3_dot(u, beta) - prm.alpha * adse_v3_dot(Pu, xi);
    adse_sfm_t s;
    (void)state;
    adse_sfm_init(&s, &prm, beta_hat, chi0);
    assert_int_equal(adse_sfm_step(&s, &prm, beta, u, w, dt), ADSE_OK);
    ADSE_ASSERT_V3_NEAR(s.xi, xi, 0.0);
    ADSE_ASSERT_NEAR(s.lambda, adse_v3_norm2(Pu), 0.0);
    ADSE_ASSERT_V3_NEAR(s.beta_hat, adse_v3_axpy(beta_hat, dt, bdot), ADSE_TEST_TOL(1e-6, 1e-15));
    ADSE_ASSERT_NEAR(s.chi_hat, chi0 + dt * cdot, ADSE_TEST_TOL(1e-6, 1e-15));
    /* The quadratic term alone is large here: make sure it is in (it moves chi by ~4e-4). */
    assert_true(fabs((double)(dt * chi0 * chi0 * adse_v3_dot(u, beta))) > 1e-4);
    assert_int_equal((int)s.n_degenerate, 0);
}

static void test_params_and_dt(void **state)
{
    const adse_sfm_params_t good = paper_params();
    adse_sfm_params_t p;
    adse_sfm_t s, before;
    (void)state;
    assert_int_equal(adse_sfm_params_check(&good), ADSE_OK);
    p = good;
    p.alpha = ADSE_R(0.0);
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.alpha = (adse_real_t)NAN;
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.h = ADSE_R(-1.0);
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.h = (adse_real_t)INFINITY;
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.chi_min = ADSE_R(0.0);
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.chi_max = p.chi_min;
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.chi_max = (adse_real_t)INFINITY;
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.lambda_floor = ADSE_R(0.0);
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);
    p = good;
    p.lambda_floor = (adse_real_t)NAN;
    assert_int_equal(adse_sfm_params_check(&p), ADSE_E_PARAM);

    adse_sfm_init(&s, &good, adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.5));
    before = s;
    assert_int_equal(adse_sfm_step(&s, &good, adse_v3(ADSE_R(0.0), ADSE_R(1.0), ADSE_R(0.0)),
                                   adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.0), ADSE_R(0.0)),
                     ADSE_E_DT);
    assert_int_equal(adse_sfm_step(&s, &good, adse_v3(ADSE_R(0.0), ADSE_R(1.0), ADSE_R(0.0)),
                                   adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.0), (adse_real_t)NAN),
                     ADSE_E_DT);
    assert_memory_equal(&s, &before, sizeof s);
}

static void test_degenerate_and_clamp_counted(void **state)
{
    const adse_sfm_params_t prm = paper_params();
    const adse_vec3_t beta = adse_v3(ADSE_R(0.0), ADSE_R(0.6), ADSE_R(0.8));
    adse_sfm_t s;
    (void)state;
    /* init bounds chi0 without counting */
    adse_sfm_init(&s, &prm, beta, ADSE_R(50.0));
    ADSE_ASSERT_NEAR(s.chi_hat, prm.chi_max, 0.0);
    assert_int_equal((int)s.n_clamped, 0);

    /* Closing in along the bearing: lambda = 0 and chi' = -chi^2 u^T beta = +2 chi^2 > 0
     * escapes over chi_max in one step: both events counted, CLAMPED returned. */
    adse_sfm_init(&s, &prm, beta, ADSE_R(9.99));
    assert_int_equal(adse_sfm_step(&s, &prm, beta, adse_v3_scale(beta, ADSE_R(-2.0)), ADSE_R(0.0), ADSE_R(0.002)),
                     ADSE_W_CLAMPED);
    ADSE_ASSERT_NEAR(s.chi_hat, prm.chi_max, 0.0);
    assert_int_equal((int)s.n_clamped, 1);
    assert_int_equal((int)s.n_degenerate, 1);

    /* Parallel but slow: degenerate only. */
    adse_sfm_init(&s, &prm, beta, ADSE_R(0.5));
    assert_int_equal(adse_sfm_step(&s, &prm, beta, adse_v3_scale(beta, ADSE_R(0.1)), ADSE_R(0.3), ADSE_R(0.002)),
                     ADSE_W_DEGENERATE);
    assert_int_equal((int)s.n_degenerate, 1);
    assert_int_equal((int)s.n_clamped, 0);

    /* Excited, receding fast near chi_min: lower bound, not degenerate. */
    adse_sfm_init(&s, &prm, beta, ADSE_R(0.0201));
    assert_int_equal(
        adse_sfm_step(&s, &prm, beta, adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.0), ADSE_R(0.002)),
        ADSE_OK);
    s.beta_hat = adse_v3_axpy(beta, ADSE_R(0.05), adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)));
    /* xi along +x, Omega = (1,0,0): chi' = -alpha * 0.05 -> -1 1/(m s): 0.002 s takes it below chi_min */
    assert_int_equal(
        adse_sfm_step(&s, &prm, beta, adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.0), ADSE_R(0.002)),
        ADSE_W_CLAMPED);
    ADSE_ASSERT_NEAR(s.chi_hat, prm.chi_min, 0.0);
    assert_int_equal((int)s.n_clamped, 1);
    assert_int_equal((int)s.n_degenerate, 0);
}

/* ---------------------------------------------------------------- convergence */

/*
 * A smooth, generic, persistently exciting two-agent motion (world frame):
 * i wobbles near the origin with an oscillating yaw, j circles it at radius
 * 2 m, 0.6 m/s, bobbing in z, with a constant yaw rate. Velocities are the
 * exact derivatives; u = R^T p' is the body-frame velocity of model (1).
 */
typedef struct {
    adse_vec3_t beta, u_ij;
    adse_real_t w_i, chi;
} edge_sample_t;

static edge_sample_t exciting_motion(double t)
{
    edge_sample_t e;
    const double psi_i = 0.3 * sin(0.5 * t), w_i = 0.15 * cos(0.5 * t), psi_j = 0.2 * t;
    const adse_vec3_t p_i = adse_v3((adse_real_t)(0.4 * sin(0.6 * t)), (adse_real_t)(0.3 * cos(0.4 * t) - 0.3),
                                    (adse_real_t)(0.1 * sin(0.9 * t)));
    const adse_vec3_t v_i = adse_v3((adse_real_t)(0.24 * cos(0.6 * t)), (adse_real_t)(-0.12 * sin(0.4 * t)),
                                    (adse_real_t)(0.09 * cos(0.9 * t)));
    const adse_vec3_t p_j = adse_v3((adse_real_t)(2.0 * cos(0.3 * t)), (adse_real_t)(2.0 * sin(0.3 * t)),
                                    (adse_real_t)(0.8 + 0.3 * sin(0.5 * t)));
    const adse_vec3_t v_j = adse_v3((adse_real_t)(-0.6 * sin(0.3 * t)), (adse_real_t)(0.6 * cos(0.3 * t)),
                                    (adse_real_t)(0.15 * cos(0.5 * t)));
    const adse_vec3_t u_i = adse_v3_rotz((adse_real_t)-psi_i, v_i);
    const adse_vec3_t u_j = adse_v3_rotz((adse_real_t)-psi_j, v_j);
    e.beta = adse_team_bearing_r(p_i, (adse_real_t)psi_i, p_j);
    e.u_ij = adse_v3_sub(adse_v3_rotz((adse_real_t)(psi_j - psi_i), u_j), u_i); /* as the agent forms it */
    e.w_i = (adse_real_t)w_i;
    e.chi = ADSE_R(1.0) / adse_v3_norm(adse_v3_sub(p_j, p_i));
    return e;
}

/*
 * Time to bring |chi-tilde| from c0 to c1 for the critically damped pair of
 * (17) with constant lambda: chi-tilde = c0 (1 + s t) e^{-s t}, s = sqrt(alpha
 * lambda), xi(0) = 0. Solve (1 + x) e^{-x} = c1/c0 by bisection.
 */
static double t_critical(double alpha, double lambda, double c0, double c1)
{
    double lo = 0.0, hi = 50.0;
    int k;
    for (k = 0; k < 100; ++k) {
        const double x = 0.5 * (lo + hi);
        if ((1.0 + x) * exp(-x) > c1 / c0)
            lo = x;
        else
            hi = x;
    }
    return 0.5 * (lo + hi) / sqrt(alpha * lambda);
}

#define DT_US 2000
#define DT_S ADSE_R(0.002)

static void run_exciting(double chi_offset)
{
    const adse_sfm_params_t prm = paper_params();
    const int steps = 6000; /* 12 s */
    edge_sample_t e = exciting_motion(0.0);
    adse_sfm_t s;
    adse_energy_t en;
    double t_conv = -1.0, lam_min = 1e30, lam_max = 0.0, E_min_unconv = 1e30, E_end;
    double t_pred_min, t_pred_max, err;
    int k;
    assert_int_equal(adse_energy_init(&en, 1000000), ADSE_OK);
    adse_sfm_init(&s, &prm, e.beta, e.chi + (adse_real_t)chi_offset);
    for (k = 0; k < steps; ++k) {
        const double t1 = (k + 1) * 0.002;
        adse_status_t st = adse_sfm_step(&s, &prm, e.beta, e.u_ij, e.w_i, DT_S);
        assert_int_equal(st, ADSE_OK);
        adse_energy_push(&en, adse_v3_norm2(s.xi), DT_US);
        lam_min = fmin(lam_min, (double)s.lambda);
        lam_max = fmax(lam_max, (double)s.lambda);
        e = exciting_motion(t1);
        err = fabs((double)(s.chi_hat - e.chi));
        if (err >= 0.01) {
            t_conv = -1.0;
            /* Prop. 1: E > 0 while not converged (after the first 0.1 s, where
             * xi is still building up from xi(0) = 0). */
            if (t1 >= 0.1) E_min_unconv = fmin(E_min_unconv, (double)adse_energy_value(&en));
        } else if (t_conv < 0.0) {
            t_conv = t1;
        }
    }
    E_end = (double)adse_energy_value(&en);
    t_pred_min = t_critical(10.0, lam_min, fabs(chi_offset), 0.01);
    t_pred_max = t_critical(10.0, lam_max, fabs(chi_offset), 0.01);
    printf("[ measure  ] chi0 offset %+.2f: lambda in [%.3f, %.3f], t_conv = %.3f s, critical-damping prediction "
           "[%.3f, %.3f] s; final |chi~| = %.2e; E min before conv = %.3g, E end = %.3g\n",
           chi_offset, lam_min, lam_max, t_conv, t_pred_max, t_pred_min, err, E_min_unconv, E_end);
    /* Converged, and within the window of the linearised analysis: not slower
     * than the weakest excitation predicts (+20% for the -chi^2 u^T beta term
     * and the turning of v), not faster than the strongest allows (-20%). */
    assert_true(t_conv > 0.0);
    assert_true(t_conv <= 1.2 * t_pred_min);
    assert_true(t_conv >= 0.8 * t_pred_max);
    /* Converges on: 12 s is > 10 time constants 1/sqrt(alpha lambda_min).
     * Explicit Euler of beta_hat against the exact beta leaves an O(dt) bias,
     * chi-tilde ~ (dt/2) |beta''| / sqrt(lambda) ~ 0.001 * 0.09 / 0.5 ~ 2e-4
     * (measured 1.1e-4 at the end, both real types): assert 5e-4. */
    ADSE_ASSERT_NEAR(s.chi_hat, e.chi, 5e-4);
    /* Prop. 1: E clearly positive while unconverged, ~0 once converged. The
     * measured ratio is ~4e5 (E 2.2e-5 vs 5.8e-11); assert 1e2. */
    assert_true(E_min_unconv > 0.0);
    assert_true(E_end < 1e-2 * E_min_unconv);
    assert_true(E_end < 1e-7);
}

static void test_converges_when_exciting_high(void **state)
{
    (void)state;
    run_exciting(+0.15);
}
static void test_converges_when_exciting_low(void **state)
{
    (void)state;
    run_exciting(-0.15);
}

/*
 * No excitation 1: both agents translate with the same world velocity and
 * turn at different rates, so u_ij = 0: lambda = 0, chi' = 0 and (8) leaves
 * chi-tilde exactly where it is, while xi (and E) stay ~0: E is blind to
 * chi-tilde without excitation (the hypothesis of Prop. 1 fails).
 */
static void test_no_convergence_common_translation(void **state)
{
    const adse_sfm_params_t prm = paper_params();
    const adse_vec3_t v = adse_v3(ADSE_R(0.4), ADSE_R(-0.3), ADSE_R(0.1)),
                      p0 = adse_v3(ADSE_R(1.5), ADSE_R(1.0), ADSE_R(0.5));
    const adse_real_t chi = ADSE_R(1.0) / adse_v3_norm(p0), off = ADSE_R(0.15);
    adse_sfm_t s;
    adse_energy_t en;
    int k;
    (void)state;
    assert_int_equal(adse_energy_init(&en, 1000000), ADSE_OK);
    adse_sfm_init(&s, &prm, adse_team_bearing_r(adse_v3_zero(), ADSE_R(0.0), p0), chi + off);
    for (k = 0; k < 2500; ++k) {
        const adse_real_t t = (adse_real_t)k * DT_S;
        const adse_real_t psi_i = ADSE_R(0.3) * t, psi_j = ADSE_R(-0.2) * t;
        const adse_vec3_t p_i = adse_v3_scale(v, t), p_j = adse_v3_add(p0, p_i);
        const adse_vec3_t u_ij = adse_v3_sub(adse_v3_rotz(psi_j - psi_i, adse_v3_rotz(-psi_j, v)),
                                             adse_v3_rotz(-psi_i, v));
        assert_int_equal(adse_sfm_step(&s, &prm, adse_team_bearing_r(p_i, psi_i, p_j), u_ij, ADSE_R(0.3), DT_S),
                         ADSE_W_DEGENERATE);
        adse_energy_push(&en, adse_v3_norm2(s.xi), DT_US);
    }
    assert_int_equal((int)s.n_degenerate, 2500);
    /* u_ij is zero to rounding (~1e-7 in float), so chi' ~ alpha 1e-7 |xi|: none. */
    ADSE_ASSERT_NEAR(s.chi_hat - chi, off, ADSE_TEST_TOL(1e-5, 1e-12));
    /* xi is only the Euler error of the rotation term damped by h:
     * ~ dt w^2 / (2 h) = 1e-5, E ~ 1e-10 (measured 2e-11 double). */
    assert_true((double)adse_energy_value(&en) < 1e-8);
}

/*
 * No excitation 2: j recedes along the bearing (u_ij parallel to beta,
 * lambda = 0). Then (8) reduces to chi_hat' = -chi_hat^2 d', the same law as
 * chi, whose invariant is 1/chi_hat - 1/chi = const: the depth error never
 * decays (chi-tilde only shrinks by the geometric 1/d^2 effect).
 */
static void test_no_convergence_radial(void **state)
{
    const adse_sfm_params_t prm = paper_params();
    const adse_vec3_t dir = adse_v3(ADSE_R(0.48), ADSE_R(0.6), ADSE_R(0.64));
    const adse_real_t speed = ADSE_R(0.2), d0 = ADSE_R(2.0), off = ADSE_R(0.15);
    adse_sfm_t s;
    adse_real_t d = d0, depth_err0;
    int k;
    (void)state;
    adse_sfm_init(&s, &prm, dir, ADSE_R(1.0) / d0 + off);
    depth_err0 = ADSE_R(1.0) / s.chi_hat - d0;
    for (k = 0; k < 2500; ++k) {
        const adse_real_t psi_i = ADSE_R(0.25) * (adse_real_t)k * DT_S;
        const adse_vec3_t beta = adse_v3_rotz(-psi_i, dir);
        assert_int_equal(adse_sfm_step(&s, &prm, beta, adse_v3_scale(beta, speed), ADSE_R(0.25), DT_S),
                         ADSE_W_DEGENERATE);
        d = d0 + speed * (adse_real_t)(k + 1) * DT_S;
    }
    /* Explicit Euler of chi' = -chi^2 s has local error dt^2 chi^3 s^2: summed
     * over 5 s the depth error moves by < 1e-3 m (measured ~2e-4). */
    ADSE_ASSERT_NEAR(ADSE_R(1.0) / s.chi_hat - d, depth_err0, 1e-3);
    /* ... so chi-tilde is still far from 0.01 after 5 s (0.0606 here). */
    assert_true(fabs((double)(s.chi_hat - ADSE_R(1.0) / d)) > 0.05);
}

/* ------------------------------------------------------- under noise (KF) */

/* b rotated by sigma N(0,1) about a random axis orthogonal to it (host_sim's camera model). */
static adse_vec3_t noisy(adse_vec3_t b, double sigma, adse_test_rng_t *rng)
{
    adse_vec3_t a = adse_test_rng_unit(rng), out;
    const double ang = sigma * adse_test_rng_normal(rng);
    a = adse_v3_axpy(a, -adse_v3_dot(a, b), b);
    if (!adse_v3_normalize(&a, a, ADSE_R(1e-6))) return b;
    out = adse_v3_add(adse_v3_scale(b, (adse_real_t)cos(ang)),
                      adse_v3_scale(adse_v3_cross(a, b), (adse_real_t)sin(ang)));
    return out;
}

/* A neighbour passing at 1 m/s (r0 = (2, -3, 0.5) m, u = (0.1, 1, 0.2) m/s), 50 Hz
 * frames of 0.5 deg noise, 2 ms ticks, chi_hat(t0) 50% low. Returns the RMS of
 * chi-tilde/chi over the last 2 s of 8 s; kf: the covariance gains. */
static double noisy_pass(bool kf, uint64_t seed)
{
    adse_test_rng_t rng = adse_test_rng_seeded("sfm_noisy", seed);
    adse_sfm_params_t prm = paper_params();
    const adse_vec3_t r0 = adse_v3(ADSE_R(2.0), ADSE_R(-3.0), ADSE_R(0.5)),
                      u = adse_v3(ADSE_R(0.1), ADSE_R(1.0), ADSE_R(0.2));
    const double sigma = 0.5 * 3.14159265358979 / 180.0, dt = 0.002;
    adse_vec3_t b_held;
    adse_sfm_t s;
    double acc = 0.0;
    int k, n = 0;
    prm.sigma_b = kf ? (adse_real_t)sigma : ADSE_R(0.0);
    b_held = noisy(adse_v3_scale(r0, ADSE_R(1.0) / adse_v3_norm(r0)), sigma, &rng);
    if (kf)
        adse_sfm_kf_init(&s, &prm, b_held, ADSE_R(0.5) / adse_v3_norm(r0));
    else
        adse_sfm_init(&s, &prm, b_held, ADSE_R(0.5) / adse_v3_norm(r0));
    for (k = 0; k < 4000; ++k) {
        const adse_vec3_t r = adse_v3_axpy(r0, (adse_real_t)(k * dt), u);
        const double chi = 1.0 / (double)adse_v3_norm(r);
        const bool frame = k % 10 == 0;
        if (frame && k > 0) b_held = noisy(adse_v3_scale(r, (adse_real_t)chi), sigma, &rng);
        if (kf) {
            assert_true(adse_sfm_kf_predict(&s, &prm, b_held, u, ADSE_R(0.0), (adse_real_t)dt) >= 0);
            if (frame) assert_true(adse_sfm_kf_update(&s, &prm, b_held) >= 0);
        } else {
            assert_true(adse_sfm_step(&s, &prm, b_held, u, ADSE_R(0.0), (adse_real_t)dt) >= 0);
        }
        if (kf) {
            /* the covariance stays symmetric with a non-negative diagonal */
            assert_true(s.P[0][3] == s.P[3][0] && s.P[3][3] >= ADSE_R(0.0) && s.P[1][1] >= ADSE_R(0.0));
        }
        if (k >= 3000) {
            const double e = ((double)s.chi_hat - chi) / chi;
            acc += e * e;
            ++n;
        }
    }
    return sqrt(acc / n);
}

/*
 * The paper's constant gains track the noise; the covariance gains average it.
 * Over 5 seeds, measured RMS relative chi error in the last 2 s: paper gains
 * 0.77-1.06%, covariance gains 0.009-0.053% (float and double alike). Bounds:
 * the KF under 0.2% (4x its worst run), the paper gains over 0.5% and 10x the
 * KF, so the test fails if either the noise model or the filter stops doing
 * what the header says.
 */
static void test_kf_averages_noise(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 1; seed <= 5; ++seed) {
        const double e_kf = noisy_pass(true, seed), e_paper = noisy_pass(false, seed);
        printf("[ info     ] seed %u: rms chi error, paper gains %.4f, covariance gains %.5f\n", (unsigned)seed,
               e_paper, e_kf);
        assert_true(e_kf < 0.002);
        assert_true(e_paper > 0.005);
        assert_true(e_paper > 10.0 * e_kf);
    }
}

/* Without noise in the bearings the covariance gains still converge (stated sigma, exact data). */
static void test_kf_exact_bearings(void **state)
{
    adse_sfm_params_t prm = paper_params();
    const adse_vec3_t r0 = adse_v3(ADSE_R(2.0), ADSE_R(-3.0), ADSE_R(0.5)),
                      u = adse_v3(ADSE_R(0.1), ADSE_R(1.0), ADSE_R(0.2));
    adse_sfm_t s;
    adse_real_t p33_0;
    int k;
    (void)state;
    prm.sigma_b = ADSE_R(0.0087);
    adse_sfm_kf_init(&s, &prm, adse_v3_scale(r0, ADSE_R(1.0) / adse_v3_norm(r0)), ADSE_R(0.5) / adse_v3_norm(r0));
    /* P(t0) = diag(sigma^2/2 I, (chi0_sigma chi0)^2) */
    ADSE_ASSERT_NEAR(s.P[0][0], 0.5 * 0.0087 * 0.0087, ADSE_TEST_TOL(1e-9, 1e-15));
    p33_0 = s.P[3][3];
    ADSE_ASSERT_REL(p33_0, pow(0.5 / sqrt(13.25), 2.0), ADSE_TEST_TOL(1e-5, 1e-12));
    for (k = 0; k < 2000; ++k) {
        const adse_vec3_t r = adse_v3_axpy(r0, (adse_real_t)(k * 0.002), u);
        const adse_vec3_t b = adse_v3_scale(r, ADSE_R(1.0) / adse_v3_norm(r));
        assert_true(adse_sfm_kf_predict(&s, &prm, b, u, ADSE_R(0.0), ADSE_R(0.002)) >= 0);
        if (k % 10 == 0) assert_true(adse_sfm_kf_update(&s, &prm, b) >= 0);
    }
    {
        const adse_vec3_t r = adse_v3_axpy(r0, ADSE_R(4.0), u);
        /* measured 5.9e-4 relative after 4 s (float and double; the gains have
         * fallen with the information: P_chi,chi by 1.7e-5); bound 2e-3 */
        ADSE_ASSERT_REL(s.chi_hat, 1.0 / (double)adse_v3_norm(r), 2e-3);
        assert_true(s.P[3][3] < ADSE_R(1e-3) * p33_0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bearing_kinematics_fd),
        cmocka_unit_test(test_gain_eigenstructure),
        cmocka_unit_test(test_gain_fallback),
        cmocka_unit_test(test_step_matches_8),
        cmocka_unit_test(test_params_and_dt),
        cmocka_unit_test(test_degenerate_and_clamp_counted),
        cmocka_unit_test(test_converges_when_exciting_high),
        cmocka_unit_test(test_converges_when_exciting_low),
        cmocka_unit_test(test_no_convergence_common_translation),
        cmocka_unit_test(test_no_convergence_radial),
        cmocka_unit_test(test_kf_averages_noise),
        cmocka_unit_test(test_kf_exact_bearings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
