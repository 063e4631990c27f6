/* test_observ.c - observability index (11) and the active law (12). */
#include "adse_test.h"

#include "adse/params.h"
#include "adse/observ.h"
#include "team.h"

#define P_PAPER ADSE_R(-5.0)
#define FLOOR ADSE_R(1e-6)

/* Sect. V: k_nu = 10, nu* = 0.25, k_lambda = 15 (the table's defaults) */
static adse_active_params_t paper_active(void) { return adse_active_params_paper(); }

/* ---------------------------------------------------------------- (11) */

static void test_lambda(void **state)
{
    const adse_vec3_t b = adse_v3(ADSE_R(0.0), ADSE_R(0.6), ADSE_R(0.8));
    (void)state;
    ADSE_ASSERT_NEAR(adse_observ_lambda(b, adse_v3_scale(b, ADSE_R(2.0))), 0.0, ADSE_TEST_TOL(1e-6, 1e-15));
    ADSE_ASSERT_NEAR(adse_observ_lambda(b, adse_v3(ADSE_R(3.0), ADSE_R(0.0), ADSE_R(0.0))), 9.0, 0.0);
    /* u = (1, 1, 0): |u|^2 - (u.b)^2 = 2 - 0.36 */
    ADSE_ASSERT_NEAR(adse_observ_lambda(b, adse_v3(ADSE_R(1.0), ADSE_R(1.0), ADSE_R(0.0))), 1.64,
                     ADSE_TEST_TOL(1e-6, 1e-14));
}

static void test_pow_and_floor(void **state)
{
    const double xs[] = {1e-3, 0.07, 0.5, 1.0, 3.3, 40.0};
    const double ps[] = {-5.0, -6.0, -1.0, 3.0, -2.5, -16.0, -17.0};
    bool fl = true;
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof xs / sizeof xs[0]; ++i)
        for (j = 0; j < sizeof ps / sizeof ps[0]; ++j) {
            const adse_real_t v = adse_observ_pow((adse_real_t)xs[i], (adse_real_t)ps[j], FLOOR, &fl);
            /* repeated squaring: <= 2 log2(17) roundings; powf: ~1 ulp; relative to the double pow */
            ADSE_ASSERT_REL(v, pow((double)(adse_real_t)xs[i], ps[j]), ADSE_TEST_TOL(2e-6, 1e-14));
            assert_false(fl);
        }
    ADSE_ASSERT_REL(adse_observ_pow(ADSE_R(0.0), P_PAPER, FLOOR, &fl), pow((double)FLOOR, -5.0),
                    ADSE_TEST_TOL(2e-6, 1e-14));
    assert_true(fl);
    ADSE_ASSERT_REL(adse_observ_pow(ADSE_R(-3.0), P_PAPER, FLOOR, NULL), pow((double)FLOOR, -5.0),
                    ADSE_TEST_TOL(2e-6, 1e-14));
    ADSE_ASSERT_REL(adse_observ_pow((adse_real_t)NAN, P_PAPER, FLOOR, &fl), pow((double)FLOOR, -5.0),
                    ADSE_TEST_TOL(2e-6, 1e-14));
    assert_true(fl);
}

static void test_lambda_bar(void **state)
{
    const adse_real_t p = P_PAPER;
    adse_real_t s;
    (void)state;
    s = adse_observ_pow(ADSE_R(1.0), p, FLOOR, NULL) + adse_observ_pow(ADSE_R(2.0), p, FLOOR, NULL) +
        adse_observ_pow(ADSE_R(3.0), p, FLOOR, NULL);
    ADSE_ASSERT_REL(adse_observ_lambda_bar(s, p), pow(1.0 + pow(2.0, -5.0) + pow(3.0, -5.0), -0.2),
                    ADSE_TEST_TOL(2e-6, 1e-14));
    /* lambda_1 << lambda_2: ~ lambda_1; m equal smallest: m^(1/p) lambda_1 (Sect. IV-A) */
    s = adse_observ_pow(ADSE_R(0.01), p, FLOOR, NULL) + adse_observ_pow(ADSE_R(1.0), p, FLOOR, NULL);
    ADSE_ASSERT_REL(adse_observ_lambda_bar(s, p), 0.01, 1e-9 + ADSE_TEST_TOL(2e-6, 1e-14));
    s = ADSE_R(3.0) * adse_observ_pow(ADSE_R(0.2), p, FLOOR, NULL);
    ADSE_ASSERT_REL(adse_observ_lambda_bar(s, p), pow(3.0, -0.2) * 0.2, ADSE_TEST_TOL(2e-6, 1e-14));
    ADSE_ASSERT_NEAR(adse_observ_lambda_bar(ADSE_R(0.0), p), 0.0, 0.0);
    ADSE_ASSERT_NEAR(adse_observ_lambda_bar(ADSE_R(-1.0), p), 0.0, 0.0);
    ADSE_ASSERT_NEAR(adse_observ_lambda_bar((adse_real_t)INFINITY, p), 0.0, 0.0);
    ADSE_ASSERT_NEAR(adse_observ_lambda_bar((adse_real_t)NAN, p), 0.0, 0.0);
}

/* ---------------------------------------------------------------- gradient of (11) */

#define FD_NB 4
typedef struct {
    adse_vec3_t beta[FD_NB]; /* beta_ij, i's frame */
    adse_vec3_t uj[FD_NB];   /* Rz(psi_ij) u_j, i's frame */
    adse_real_t other_pow;   /* sum lambda^p of edges not touching i */
} fd_setup_t;

static adse_real_t fd_lambda_bar(const fd_setup_t *f, adse_vec3_t u_i)
{
    adse_real_t s = f->other_pow;
    int j;
    for (j = 0; j < FD_NB; ++j)
        s += adse_observ_pow(adse_observ_lambda(f->beta[j], adse_v3_sub(f->uj[j], u_i)), P_PAPER, FLOOR, NULL);
    return adse_observ_lambda_bar(s, P_PAPER);
}

/*
 * Sum over i's edges of adse_observ_grad_edge against central differences
 * of the exact lambda-bar (11) in u_i, built in the real type under test.
 * Draws with a small lambda make lambda-bar very curved (|d^3| ~ 1e3 was
 * seen, so a 2nd-order difference needs h too small for float): 4th-order
 * central difference, truncation h^4 |d^5| / 30, rounding ~ 1.5 * 5 eps *
 * lambda-bar / h. Float h = 3e-3: rounding-limited, ~5e-5 (measured 5.4e-5,
 * 4.5e-3 at h = 1e-2 where truncation wins); double h = 1e-4: measured 7e-11.
 * Tolerances ~5x and ~15x the measured maxima.
 */
static void test_grad_fd(void **state)
{
    const adse_real_t h = ADSE_TEST_TOL(ADSE_R(3e-3), ADSE_R(1e-4));
    const double tol = ADSE_TEST_TOL(3e-4, 1e-9);
    adse_test_rng_t rng = adse_test_rng_seeded("observ_grad_fd", 17u);
    double max_err = 0.0;
    int n, j, c, n_weighted = 0;
    (void)state;
    for (n = 0; n < 200; ++n) {
        fd_setup_t f;
        const adse_vec3_t u_i = adse_v3_scale(adse_test_rng_unit(&rng), ADSE_R(0.7071));
        adse_vec3_t g = adse_v3_zero(), fd;
        adse_real_t lb, comp[3];
        for (j = 0; j < FD_NB; ++j) {
            f.beta[j] = adse_test_rng_unit(&rng);
            f.uj[j] = adse_v3_scale(adse_test_rng_unit(&rng), ADSE_R(0.7071));
        }
        /* two edges elsewhere in the graph, lambda in [0.1, 1] */
        f.other_pow = adse_observ_pow((adse_real_t)adse_test_rng_range(&rng, 0.1, 1.0), P_PAPER, FLOOR, NULL) +
                      adse_observ_pow((adse_real_t)adse_test_rng_range(&rng, 0.1, 1.0), P_PAPER, FLOOR, NULL);
        lb = fd_lambda_bar(&f, u_i);
        for (j = 0; j < FD_NB; ++j) {
            bool cap = true;
            const adse_vec3_t u_ij = adse_v3_sub(f.uj[j], u_i);
            g = adse_v3_add(g, adse_observ_grad_edge(f.beta[j], u_ij, lb, P_PAPER, FLOOR, &cap));
            assert_false(cap); /* a true lambda-bar never triggers the cap */
            if (adse_observ_lambda(f.beta[j], u_ij) < ADSE_R(2.0) * lb) ++n_weighted;
        }
        for (c = 0; c < 3; ++c) {
            adse_vec3_t up = u_i, um = u_i;
            adse_real_t *pp = c == 0 ? &up.x : c == 1 ? &up.y : &up.z;
            adse_real_t *pm = c == 0 ? &um.x : c == 1 ? &um.y : &um.z;
            adse_real_t fp, fm;
            *pp += h;
            *pm -= h;
            fp = fd_lambda_bar(&f, up);
            fm = fd_lambda_bar(&f, um);
            *pp += h;
            *pm -= h;
            /* fourth-order central difference */
            comp[c] = (ADSE_R(8.0) * (fp - fm) - (fd_lambda_bar(&f, up) - fd_lambda_bar(&f, um))) / (ADSE_R(12.0) * h);
        }
        fd = adse_v3(comp[0], comp[1], comp[2]);
        ADSE_ASSERT_V3_NEAR(g, fd, tol);
        max_err = fmax(max_err, (double)adse_v3_norm(adse_v3_sub(g, fd)));
    }
    /* the draws exercise the weighting: many edges are near the minimum */
    assert_true(n_weighted > 200);
    printf("[ measure  ] grad lambda-bar vs central FD: max |error| = %.3g (tol %.3g)\n", max_err, tol);
}

static void test_grad_cap(void **state)
{
    const adse_vec3_t b = adse_v3(ADSE_R(0.0), ADSE_R(0.6), ADSE_R(0.8));
    const adse_vec3_t u = adse_v3(ADSE_R(0.5), ADSE_R(0.0), ADSE_R(0.0)); /* lambda = 0.25, P u = u */
    bool cap = false;
    adse_vec3_t g;
    (void)state;
    /* lambda-bar (e.g. a consensus estimate) above lambda: factor capped at 1 */
    g = adse_observ_grad_edge(b, u, ADSE_R(0.4), P_PAPER, FLOOR, &cap);
    assert_true(cap);
    ADSE_ASSERT_V3_NEAR(g, adse_v3(ADSE_R(-1.0), ADSE_R(0.0), ADSE_R(0.0)), 0.0);
    /* below: (0.25/0.1)^(-6) exactly as (12) */
    g = adse_observ_grad_edge(b, u, ADSE_R(0.1), P_PAPER, FLOOR, &cap);
    assert_false(cap);
    ADSE_ASSERT_REL(g.x, -2.0 * pow(2.5, -6.0) * 0.5, ADSE_TEST_TOL(2e-6, 1e-14));
    /* equal: factor 1, not capped */
    g = adse_observ_grad_edge(b, u, ADSE_R(0.25), P_PAPER, FLOOR, &cap);
    assert_false(cap);
    ADSE_ASSERT_NEAR(g.x, -1.0, ADSE_TEST_TOL(1e-6, 1e-15));
    /* no lambda-bar: nothing */
    g = adse_observ_grad_edge(b, u, ADSE_R(0.0), P_PAPER, FLOOR, NULL);
    ADSE_ASSERT_V3_NEAR(g, adse_v3_zero(), 0.0);
    g = adse_observ_grad_edge(b, u, (adse_real_t)NAN, P_PAPER, FLOOR, &cap);
    ADSE_ASSERT_V3_NEAR(g, adse_v3_zero(), 0.0);
    assert_false(cap);
}

/* ---------------------------------------------------------------- (12) */

/* | |u| - sqrt(2 nu*) | at the fixed point: 25 eps * 0.707, doubled (see test_active_norm). */
#define U_NORM_TOL ADSE_TEST_TOL(4e-6, 8e-15)

static void test_active_params(void **state)
{
    const adse_active_params_t good = paper_active();
    adse_active_params_t a;
    (void)state;
    assert_int_equal(adse_active_params_check(&good), ADSE_OK);
    a = good;
    a.k_nu = ADSE_R(0.0);
    assert_int_equal(adse_active_params_check(&a), ADSE_E_PARAM);
    a = good;
    a.nu_star = ADSE_R(-0.1);
    assert_int_equal(adse_active_params_check(&a), ADSE_E_PARAM);
    a = good;
    a.nu_star = (adse_real_t)NAN;
    assert_int_equal(adse_active_params_check(&a), ADSE_E_PARAM);
    a = good;
    a.k_lambda = ADSE_R(-1.0);
    assert_int_equal(adse_active_params_check(&a), ADSE_E_PARAM);
    a = good;
    a.k_lambda = (adse_real_t)INFINITY;
    assert_int_equal(adse_active_params_check(&a), ADSE_E_PARAM);
    a = good;
    a.k_lambda = ADSE_R(0.0);
    assert_int_equal(adse_active_params_check(&a), ADSE_OK);
}

/*
 * |u| under (12) with a strong, changing gradient: nu - nu* = (nu0 - nu*)
 * e^{-k_nu t} exactly, monotone, whatever dt. Tolerance: each step rounds
 * nu_next and the rescale (a few eps of max(nu0, nu*)); the per-step
 * rounding of exp(-k_nu dt) compounds only on nu - nu*, which decays, to at
 * most (1/(k_nu dt)) e^-1 eps |nu0 - nu*| (50 eps at dt = 2 ms). So 1e-5
 * (float) / 1e-13 (double) of max(nu0, nu*) is ~100 eps, with margin.
 */
static void test_active_norm(void **state)
{
    const adse_active_params_t a = paper_active();
    const double u_star = sqrt(2.0 * (double)a.nu_star);
    const double u0s[] = {0.05, 0.3, 2.0, 3.0};
    const double dts[] = {0.002, 0.05, 1.0};
    adse_test_rng_t rng = adse_test_rng_seeded("active_norm", 23u);
    double max_dev = 0.0;
    size_t i, m;
    int k;
    (void)state;
    for (i = 0; i < sizeof u0s / sizeof u0s[0]; ++i)
        for (m = 0; m < sizeof dts / sizeof dts[0]; ++m) {
            const adse_real_t dt = (adse_real_t)dts[m];
            adse_vec3_t u = adse_v3_scale(adse_test_rng_unit(&rng), (adse_real_t)u0s[i]);
            const double nu0 = 0.5 * u0s[i] * u0s[i];
            const int steps = (int)(5.0 / dts[m]);
            for (k = 1; k <= steps; ++k) {
                const adse_vec3_t g = adse_v3_scale(adse_test_rng_unit(&rng), ADSE_R(2.0));
                adse_vec3_t un;
                double nu, nu_exact;
                assert_int_equal(adse_active_step(&un, u, g, &a, dt), ADSE_OK);
                nu = 0.5 * (double)adse_v3_norm2(un);
                nu_exact = (double)a.nu_star + (nu0 - (double)a.nu_star) * exp(-10.0 * (double)dt * k);
                ADSE_ASSERT_NEAR(nu, nu_exact, ADSE_TEST_TOL(1e-5, 1e-13) * fmax(nu0, (double)a.nu_star));
                /* no overshoot: nu stays on its side of nu* (up to the ~50 eps nu* rounding) */
                assert_true((nu - (double)a.nu_star) * (nu0 > (double)a.nu_star ? 1.0 : -1.0) >=
                            -ADSE_TEST_TOL(1e-5, 1e-13) * (double)a.nu_star);
                u = un;
            }
            /* after 5 s (50 time constants): at sqrt(2 nu*) to rounding. Each step
             * adds ~eps nu* of rounding to nu - nu* and then shrinks it by
             * e^{-k_nu dt}: a fixed point of eps nu* / (1 - e^{-k_nu dt}) ~ 50 eps nu*
             * at dt = 2 ms, i.e. 25 eps of |u|: 2.1e-6 (float), 3.9e-15 (double). */
            max_dev = fmax(max_dev, fabs((double)adse_v3_norm(u) - u_star));
            ADSE_ASSERT_NEAR(adse_v3_norm(u), u_star, U_NORM_TOL);
        }
    printf("[ measure  ] | |u| - sqrt(2 nu*) | after 5 s: max %.3g\n", max_dev);
}

/* The gradient term turns u by exactly atan(dt k_lambda |g_perp| / |u|); g along u does nothing. */
static void test_active_direction(void **state)
{
    const adse_active_params_t a = paper_active();
    const adse_vec3_t u = adse_v3(ADSE_R(0.7071067811865476), ADSE_R(0.0), ADSE_R(0.0));
    const adse_real_t dt = ADSE_R(0.002);
    adse_vec3_t un, before = adse_v3(ADSE_R(9.0), ADSE_R(9.0), ADSE_R(9.0));
    double ang;
    (void)state;
    /* g = (0.3 along u) + (0.4 across): only the 0.4 counts */
    assert_int_equal(adse_active_step(&un, u, adse_v3(ADSE_R(0.3), ADSE_R(0.4), ADSE_R(0.0)), &a, dt), ADSE_OK);
    ang = atan2((double)un.y, (double)un.x);
    ADSE_ASSERT_NEAR(ang, atan(0.002 * 15.0 * 0.4 / 0.7071067811865476), ADSE_TEST_TOL(1e-6, 1e-14));
    ADSE_ASSERT_NEAR(un.z, 0.0, 0.0);
    assert_int_equal(adse_active_step(&un, u, adse_v3(ADSE_R(-5.0), ADSE_R(0.0), ADSE_R(0.0)), &a, dt), ADSE_OK);
    ADSE_ASSERT_V3_NEAR(un, u, ADSE_TEST_TOL(1e-6, 1e-15));
    /* degenerate: zero velocity has no direction */
    un = before;
    assert_int_equal(adse_active_step(&un, adse_v3_zero(), adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), &a, dt),
                     ADSE_W_DEGENERATE);
    ADSE_ASSERT_V3_NEAR(un, adse_v3_zero(), 0.0);
    /* dt <= 0: rejected, output untouched */
    un = before;
    assert_int_equal(adse_active_step(&un, u, u, &a, ADSE_R(0.0)), ADSE_E_DT);
    ADSE_ASSERT_V3_NEAR(un, before, 0.0);
}

/* ---------------------------------------------------------------- 6 agents, model (1) */

#define NA 6
#define NE 6

/* model (1) and (2) in adse_real_t: adse_team_flow_r, adse_team_bearing_r (tests/support/team.h) */
typedef struct {
    adse_vec3_t p[NA];
    adse_real_t psi[NA];
    adse_vec3_t u[NA];
} team_t;

static const int edges[NE][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}};
static const adse_real_t yaw_rate[NA] = {ADSE_R(0.05), ADSE_R(-0.03), ADSE_R(0.02),
                                         ADSE_R(0.0),  ADSE_R(0.04),  ADSE_R(-0.06)};

/* beta_ij and u_ij of an edge in i's yaw frame, from the true state. */
static void edge_in_i(adse_vec3_t *beta, adse_vec3_t *u_ij, const team_t *t, int i, int j)
{
    *beta = adse_team_bearing_r(t->p[i], t->psi[i], t->p[j]);
    *u_ij = adse_v3_sub(adse_v3_rotz(t->psi[j] - t->psi[i], t->u[j]), t->u[i]);
}

static adse_real_t team_lambda_bar(const team_t *t, adse_real_t *lambda_min, adse_real_t *d_min)
{
    adse_real_t s = ADSE_R(0.0);
    int e;
    for (e = 0; e < NE; ++e) {
        adse_vec3_t b, u;
        adse_real_t l, d;
        edge_in_i(&b, &u, t, edges[e][0], edges[e][1]);
        l = adse_observ_lambda(b, u);
        d = adse_v3_norm(adse_v3_sub(t->p[edges[e][1]], t->p[edges[e][0]]));
        if (l < *lambda_min) *lambda_min = l;
        if (d < *d_min) *d_min = d;
        s += adse_observ_pow(l, P_PAPER, FLOOR, NULL);
    }
    return adse_observ_lambda_bar(s, P_PAPER);
}

static team_t initial_team(adse_test_rng_t *rng, adse_real_t u_star)
{
    /* fixed, generic 3D configuration (not planar, no three collinear) */
    static const adse_real_t p0[NA][3] = {
        {ADSE_R(0.0), ADSE_R(0.0), ADSE_R(0.0)},   {ADSE_R(2.1), ADSE_R(0.3), ADSE_R(0.2)},
        {ADSE_R(1.0), ADSE_R(1.9), ADSE_R(-0.3)},  {ADSE_R(-1.2), ADSE_R(1.4), ADSE_R(0.5)},
        {ADSE_R(-0.8), ADSE_R(-1.5), ADSE_R(0.1)}, {ADSE_R(1.6), ADSE_R(-1.3), ADSE_R(0.6)}};
    static const adse_real_t psi0[NA] = {ADSE_R(0.1), ADSE_R(-0.7), ADSE_R(1.2),
                                         ADSE_R(2.5), ADSE_R(-2.0), ADSE_R(0.4)};
    team_t t;
    int i;
    for (i = 0; i < NA; ++i) {
        t.p[i] = adse_v3(p0[i][0], p0[i][1], p0[i][2]);
        t.psi[i] = psi0[i];
        t.u[i] = adse_v3_scale(adse_test_rng_unit(rng), u_star);
    }
    return t;
}

/*
 * Paper case 1 vs case 2 with model (1) and the exact global lambda-bar:
 * every agent runs (12) on the sum of its edges' gradients, or turns its
 * direction by a random walk (sigma rad/sqrt(s)) at the same speed. The
 * paper reports lambda-bar ~10x larger with (12).
 */
static void test_six_agents_active_vs_random(void **state)
{
    const adse_active_params_t a = paper_active();
    const adse_real_t dt = ADSE_R(0.002), u_star = ADSE_SQRT(ADSE_R(2.0) * a.nu_star);
    const double sigma = 1.0;
    const int steps = 5000; /* 10 s */
    adse_test_rng_t rng = adse_test_rng_seeded("six_agents", 42u);
    const team_t start = initial_team(&rng, u_star);
    double mean[2] = {0.0, 0.0}, mean_min[2] = {0.0, 0.0}, dmin[2], max_dev = 0.0;
    int mode, k, i, j, e;
    (void)state;
    for (mode = 0; mode < 2; ++mode) { /* 0: active (12), 1: random */
        team_t t = start;
        adse_real_t d_min = ADSE_R(1e9);
        for (k = 0; k < steps; ++k) {
            adse_real_t l_min = ADSE_R(1e9);
            const adse_real_t lb = team_lambda_bar(&t, &l_min, &d_min);
            adse_vec3_t u_next[NA];
            mean[mode] += (double)lb / steps;
            mean_min[mode] += (double)l_min / steps;
            for (i = 0; i < NA; ++i) {
                if (mode == 0) {
                    adse_vec3_t g = adse_v3_zero();
                    for (e = 0; e < NE; ++e) {
                        adse_vec3_t b, u;
                        if (edges[e][0] == i)
                            j = edges[e][1];
                        else if (edges[e][1] == i)
                            j = edges[e][0];
                        else
                            continue;
                        edge_in_i(&b, &u, &t, i, j); /* the edge seen from i, in i's frame */
                        g = adse_v3_add(g, adse_observ_grad_edge(b, u, lb, P_PAPER, FLOOR, NULL));
                    }
                    assert_int_equal(adse_active_step(&u_next[i], t.u[i], g, &a, dt), ADSE_OK);
                } else {
                    const double s = sigma * sqrt((double)dt);
                    adse_vec3_t d = adse_v3_add(adse_v3_scale(t.u[i], ADSE_R(1.0) / u_star),
                                                adse_v3((adse_real_t)(s * adse_test_rng_normal(&rng)),
                                                        (adse_real_t)(s * adse_test_rng_normal(&rng)),
                                                        (adse_real_t)(s * adse_test_rng_normal(&rng))));
                    u_next[i] = adse_v3_scale(d, u_star / adse_v3_norm(d));
                }
                /* |u_i| = sqrt(2 nu*): starts there, and the norm is set every step
                 * (rounding bound as in test_active_norm) */
                ADSE_ASSERT_NEAR(adse_v3_norm(u_next[i]), u_star, U_NORM_TOL);
                max_dev = fmax(max_dev, fabs((double)(adse_v3_norm(u_next[i]) - u_star)));
            }
            for (i = 0; i < NA; ++i) {
                t.u[i] = u_next[i];
                adse_team_flow_r(&t.p[i], &t.psi[i], t.u[i], yaw_rate[i], dt);
            }
        }
        dmin[mode] = (double)d_min;
    }
    printf("[ measure  ] 6 agents, 10 s: mean lambda-bar active %.4f vs random %.4f (ratio %.2f); mean lambda_1 "
           "%.4f vs %.4f; min edge length %.2f / %.2f m; max | |u| - u* | %.2g\n",
           mean[0], mean[1], mean[0] / mean[1], mean_min[0], mean_min[1], dmin[0], dmin[1], max_dev);
    assert_true(dmin[0] > 0.2 && dmin[1] > 0.2); /* bearings stayed well defined */
    assert_true(mean[0] >= 3.0 * mean[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lambda),
        cmocka_unit_test(test_pow_and_floor),
        cmocka_unit_test(test_lambda_bar),
        cmocka_unit_test(test_grad_fd),
        cmocka_unit_test(test_grad_cap),
        cmocka_unit_test(test_active_params),
        cmocka_unit_test(test_active_norm),
        cmocka_unit_test(test_active_direction),
        cmocka_unit_test(test_six_agents_active_vs_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
