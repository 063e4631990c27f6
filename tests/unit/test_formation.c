/*
 * test_formation.c - the bearing formation law and the null-space active
 * perception terms (13)-(16) of adse/formation.h.
 *
 * References are computed in double from the definitions (bearings from
 * positions and yaws, J, lambda-bar), independently of the library.
 */
#include "adse_test.h"

#include <string.h>

#include "adse/params.h"
#include "adse/agent.h"
#include "adse/formation.h"
#include "adse/observ.h"

#define NA 6
static const int EDGES[][2] = {{0, 1}, {1, 0}, {1, 2}, {2, 1}, {2, 3}, {3, 2}, {3, 4}, {4, 3},
                               {4, 5}, {5, 4}, {0, 2}, {3, 0}, {5, 0}, {1, 5}, {2, 4}, {5, 3}};
#define NE ((int)(sizeof EDGES / sizeof EDGES[0]))
static const int RECIP[][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}};
#define NR ((int)(sizeof RECIP / sizeof RECIP[0]))
#define P_PAPER (-5.0)

typedef struct {
    double p[NA][3];
    double psi[NA];
} conf_t;

static void random_conf(conf_t *q, adse_test_rng_t *r)
{
    int i;
    for (i = 0; i < NA; ++i) {
        q->p[i][0] = adse_test_rng_range(r, -2.5, 2.5);
        q->p[i][1] = adse_test_rng_range(r, -2.5, 2.5);
        q->p[i][2] = adse_test_rng_range(r, 0.5, 2.0);
        q->psi[i] = adse_test_rng_range(r, -3.1, 3.1);
    }
}

/* Rz(a) v */
static void rotz(double a, const double v[3], double o[3])
{
    const double c = cos(a), s = sin(a);
    const double x = c * v[0] - s * v[1], y = s * v[0] + c * v[1];
    o[0] = x;
    o[1] = y;
    o[2] = v[2];
}

/* beta_ij in i's yaw frame, and d_ij */
static double bearing(const conf_t *q, int i, int j, double b[3])
{
    double d[3], n;
    int k;
    for (k = 0; k < 3; ++k) d[k] = q->p[j][k] - q->p[i][k];
    rotz(-q->psi[i], d, b);
    n = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (k = 0; k < 3; ++k) b[k] /= n;
    return n;
}

static adse_vec3_t v3r(const double v[3]) { return adse_v3((adse_real_t)v[0], (adse_real_t)v[1], (adse_real_t)v[2]); }

/* J = sum_e (1 - beta_e . beta^d_e) = 1/2 sum_e |beta_e - beta^d_e|^2 */
static double J_of(const conf_t *q, double bd[NE][3])
{
    double s = 0.0, b[3];
    int e;
    for (e = 0; e < NE; ++e) {
        (void)bearing(q, EDGES[e][0], EDGES[e][1], b);
        s += 1.0 - (b[0] * bd[e][0] + b[1] * bd[e][1] + b[2] * bd[e][2]);
    }
    return s;
}

/* The library's (u^F_i, w^F_i) with exact distances. */
static void lib_formation(const conf_t *q, double bd[NE][3], int i, adse_real_t k_F, adse_vec3_t *u, adse_real_t *w)
{
    int e;
    *u = adse_v3_zero();
    *w = ADSE_R(0.0);
    for (e = 0; e < NE; ++e) {
        double b[3], d;
        if (EDGES[e][0] == i) {
            d = bearing(q, i, EDGES[e][1], b);
            adse_formation_add_out(u, w, v3r(b), v3r(bd[e]), (adse_real_t)(1.0 / d), k_F);
        } else if (EDGES[e][1] == i) {
            const int j = EDGES[e][0];
            d = bearing(q, j, i, b);
            adse_formation_add_in(u, v3r(b), v3r(bd[e]), (adse_real_t)(1.0 / d), (adse_real_t)(q->psi[j] - q->psi[i]),
                                  k_F);
        }
    }
}

static void desired_of(const conf_t *qd, double bd[NE][3])
{
    int e;
    for (e = 0; e < NE; ++e) (void)bearing(qd, EDGES[e][0], EDGES[e][1], bd[e]);
}

/* (u^F, w^F) = -k_F grad J in agent i's (yaw-frame displacement, yaw) coordinates. */
static void test_formation_is_gradient(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("formation_gradient", 3u);
    const double h = 1e-5, k_F = 2.5;
    /* relative to max(1, |value|): float rounds ~1e-7 per term over up to 16
     * terms; double is limited by the h^2 truncation of the differences (close
     * agents make chi, and the curvature of J, large) */
    const double tol = ADSE_TEST_TOL(2e-5, 1e-7);
    double max_err = 0.0;
    int n, i, c;
    (void)state;
    for (n = 0; n < 40; ++n) {
        conf_t q, qd;
        double bd[NE][3];
        random_conf(&q, &rng);
        random_conf(&qd, &rng);
        desired_of(&qd, bd);
        for (i = 0; i < NA; ++i) {
            adse_vec3_t u;
            adse_real_t w;
            double fd[4];
            lib_formation(&q, bd, i, (adse_real_t)k_F, &u, &w);
            for (c = 0; c < 4; ++c) {
                conf_t a = q, b = q;
                if (c < 3) {
                    /* a displacement along axis c of i's yaw frame */
                    double e3[3] = {0.0, 0.0, 0.0}, dw[3];
                    int k;
                    e3[c] = 1.0;
                    rotz(q.psi[i], e3, dw);
                    for (k = 0; k < 3; ++k) {
                        a.p[i][k] += h * dw[k];
                        b.p[i][k] -= h * dw[k];
                    }
                } else {
                    a.psi[i] += h;
                    b.psi[i] -= h;
                }
                fd[c] = -k_F * (J_of(&a, bd) - J_of(&b, bd)) / (2.0 * h);
            }
            ADSE_ASSERT_NEAR(u.x, fd[0], tol * fmax(1.0, fabs(fd[0])));
            ADSE_ASSERT_NEAR(u.y, fd[1], tol * fmax(1.0, fabs(fd[1])));
            ADSE_ASSERT_NEAR(u.z, fd[2], tol * fmax(1.0, fabs(fd[2])));
            ADSE_ASSERT_NEAR(w, fd[3], tol * fmax(1.0, fabs(fd[3])));
            for (c = 0; c < 3; ++c)
                max_err = fmax(max_err, fabs((c == 0 ? (double)u.x : c == 1 ? (double)u.y : (double)u.z) - fd[c]));
            max_err = fmax(max_err, fabs((double)w - fd[3]));
        }
    }
    print_message("formation law vs -k_F dJ (central differences): max error %.2e\n", max_err);
}

/* At the desired framework (or any configuration BC to it) the law is zero. */
static void test_formation_zero_at_goal(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("formation_goal", 5u);
    conf_t q, moved;
    double bd[NE][3];
    int i, k;
    (void)state;
    random_conf(&q, &rng);
    desired_of(&q, bd);
    /* translate, scale by 1.7 and rotate (positions and yaws) by 0.8 rad: bearings unchanged */
    for (i = 0; i < NA; ++i) {
        double v[3];
        rotz(0.8, q.p[i], v);
        for (k = 0; k < 3; ++k) moved.p[i][k] = 1.7 * v[k] + (k == 0 ? 3.0 : -1.0);
        moved.psi[i] = q.psi[i] + 0.8;
    }
    for (i = 0; i < NA; ++i) {
        adse_vec3_t u;
        adse_real_t w;
        lib_formation(&moved, bd, i, ADSE_R(4.0), &u, &w);
        ADSE_ASSERT_NEAR(adse_v3_norm(u), 0.0, ADSE_TEST_TOL(1e-5, 1e-12));
        ADSE_ASSERT_NEAR(w, 0.0, ADSE_TEST_TOL(1e-5, 1e-12));
    }
}

static double max_bearing_change(const conf_t *a, const conf_t *b)
{
    double m = 0.0;
    int e, k;
    for (e = 0; e < NE; ++e) {
        double ba[3], bb[3], s = 0.0;
        (void)bearing(a, EDGES[e][0], EDGES[e][1], ba);
        (void)bearing(b, EDGES[e][0], EDGES[e][1], bb);
        for (k = 0; k < 3; ++k) s += (ba[k] - bb[k]) * (ba[k] - bb[k]);
        m = fmax(m, sqrt(s));
    }
    return m;
}

/* Move every agent by h (R_i r_i, 1) [(13) with u^F = 0, w_lambda = 1]; yaw_only drops the translation. */
static void apply_rotation(const conf_t *q, double h, bool yaw_only, conf_t *o)
{
    double bar[3] = {0.0, 0.0, 0.0};
    int i, k;
    for (i = 0; i < NA; ++i)
        for (k = 0; k < 3; ++k) bar[k] += q->p[i][k] / NA;
    *o = *q;
    for (i = 0; i < NA; ++i) {
        const adse_vec3_t r = adse_nullspace_dir((adse_real_t)q->psi[i], v3r(q->p[i]), v3r(bar));
        const double rb[3] = {(double)r.x, (double)r.y, (double)r.z};
        double rw[3];
        rotz(q->psi[i], rb, rw);
        for (k = 0; k < 3 && !yaw_only; ++k) o->p[i][k] += h * rw[k];
        o->psi[i] += h;
    }
}

/* (13) changes no bearing to first order: the change is O(h^2). */
static void test_nullspace_first_order(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("nullspace_first_order", 7u);
    int n;
    (void)state;
    for (n = 0; n < 20; ++n) {
        conf_t q, a, b, c;
        double d1, d2, dy;
        random_conf(&q, &rng);
        apply_rotation(&q, 1e-2, false, &a);
        apply_rotation(&q, 1e-3, false, &b);
        apply_rotation(&q, 1e-3, true, &c);
        d1 = max_bearing_change(&q, &a);
        d2 = max_bearing_change(&q, &b);
        dy = max_bearing_change(&q, &c);
        /* second order: 10x smaller step, ~100x smaller change (float r_i adds a
         * first-order residual of ~1e-7 h, far below h^2 here) */
        assert_true(d2 < 0.02 * d1);
        /* d1 / h^2 bounded by the geometry: |beta'| <= 2 |d'|/d ~ a few */
        assert_true(d1 < 10.0 * 1e-4);
        /* control: the yaw alone (not in the null space) changes bearings at first order */
        assert_true(dy > 0.2e-3);
    }
}

/* lambda-bar of the reciprocal edges with u_i = u^F_i + w r_i, in double. */
typedef struct {
    conf_t q;
    double uF[NA][3];
    double r[NA][3];
} lb_setup_t;

static void u_of(const lb_setup_t *s, double w, int i, double u[3])
{
    int k;
    for (k = 0; k < 3; ++k) u[k] = s->uF[i][k] + w * s->r[i][k];
}

/* u_ij = Rz(psi_j - psi_i) u_j - u_i and beta_ij, in i's frame */
static double lambda_edge(const lb_setup_t *s, double w, int i, int j, double b[3], double uij[3])
{
    double ui[3], uj[3], ujr[3], bu;
    int k;
    (void)bearing(&s->q, i, j, b);
    u_of(s, w, i, ui);
    u_of(s, w, j, uj);
    rotz(s->q.psi[j] - s->q.psi[i], uj, ujr);
    for (k = 0; k < 3; ++k) uij[k] = ujr[k] - ui[k];
    bu = b[0] * uij[0] + b[1] * uij[1] + b[2] * uij[2];
    return uij[0] * uij[0] + uij[1] * uij[1] + uij[2] * uij[2] - bu * bu;
}

static double lambda_bar_of(const lb_setup_t *s, double w)
{
    double sum = 0.0, b[3], uij[3];
    int e;
    for (e = 0; e < NR; ++e) sum += pow(lambda_edge(s, w, RECIP[e][0], RECIP[e][1], b, uij), P_PAPER);
    return pow(sum, 1.0 / P_PAPER);
}

/* (14): sum_i (d lambda-bar / d u_i) r_i equals d lambda-bar / d w_lambda. */
static void test_grad_w_fd(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("grad_w_fd", 11u);
    const double h = 1e-5;
    const double rtol = ADSE_TEST_TOL(2e-4, 1e-6);
    double max_rel = 0.0;
    int n, i, e, k;
    (void)state;
    for (n = 0; n < 100; ++n) {
        lb_setup_t s;
        double bar[3] = {0.0, 0.0, 0.0}, w, lb, fd, sum = 0.0;
        random_conf(&s.q, &rng);
        for (i = 0; i < NA; ++i)
            for (k = 0; k < 3; ++k) bar[k] += s.q.p[i][k] / NA;
        for (i = 0; i < NA; ++i) {
            const adse_vec3_t r = adse_nullspace_dir((adse_real_t)s.q.psi[i], v3r(s.q.p[i]), v3r(bar));
            const adse_vec3_t uf = adse_v3_scale(adse_test_rng_unit(&rng),
                                                 (adse_real_t)adse_test_rng_range(&rng, 0.0, 0.6));
            s.r[i][0] = (double)r.x;
            s.r[i][1] = (double)r.y;
            s.r[i][2] = (double)r.z;
            s.uF[i][0] = (double)uf.x;
            s.uF[i][1] = (double)uf.y;
            s.uF[i][2] = (double)uf.z;
        }
        w = adse_test_rng_range(&rng, -0.6, 0.6);
        lb = lambda_bar_of(&s, w);
        fd = (lambda_bar_of(&s, w + h) - lambda_bar_of(&s, w - h)) / (2.0 * h);
        /* each agent's share, as the agent computes it: its reciprocal edges, its frame */
        for (i = 0; i < NA; ++i) {
            adse_vec3_t g = adse_v3_zero();
            for (e = 0; e < NR; ++e) {
                double b[3], uij[3];
                int j;
                if (RECIP[e][0] == i)
                    j = RECIP[e][1];
                else if (RECIP[e][1] == i)
                    j = RECIP[e][0];
                else
                    continue;
                (void)lambda_edge(&s, w, i, j, b, uij);
                /* the cap min(1, .) acts at most by rounding here (a true
                 * lambda-bar is <= every lambda_ij) */
                g = adse_v3_add(g, adse_observ_grad_edge(v3r(b), v3r(uij), (adse_real_t)lb, (adse_real_t)P_PAPER,
                                                         ADSE_R(1e-9), NULL));
            }
            sum += (double)adse_v3_dot(g, v3r(s.r[i]));
        }
        ADSE_ASSERT_NEAR(sum, fd, rtol * fmax(1.0, fabs(fd)));
        max_rel = fmax(max_rel, fabs(sum - fd) / fmax(1.0, fabs(fd)));
    }
    print_message("(14) vs d lambda-bar / d w_lambda (central differences): max error %.2e (relative, >= 1)\n",
                  max_rel);
}

/* (16): 0 / 1 outside, smooth, strictly monotone inside, symmetric about the middle. */
static void test_k_E(void **state)
{
    const adse_real_t lo = ADSE_R(1e-4), hi = ADSE_R(1e-3);
    const int n = 2000;
    double prev = -1.0, max_slope = 0.0, max_curv = 0.0, prev_slope = 0.0;
    int k;
    (void)state;
    assert_true(adse_k_E(ADSE_R(0.0), lo, hi) == ADSE_R(0.0));
    assert_true(adse_k_E(lo, lo, hi) == ADSE_R(0.0));
    assert_true(adse_k_E(hi, lo, hi) == ADSE_R(1.0));
    assert_true(adse_k_E(ADSE_R(1.0), lo, hi) == ADSE_R(1.0));
    assert_true(adse_k_E((adse_real_t)NAN, lo, hi) == ADSE_R(0.0));
    assert_true(adse_k_E(-(adse_real_t)INFINITY, lo, hi) == ADSE_R(0.0));
    assert_true(adse_k_E((adse_real_t)INFINITY, lo, hi) == ADSE_R(1.0));
    ADSE_ASSERT_NEAR(adse_k_E(ADSE_R(5.5e-4), lo, hi), 0.5, ADSE_TEST_TOL(1e-5, 1e-12));
    for (k = 0; k <= n; ++k) {
        const double s = (double)k / n;
        const adse_real_t E = lo + (adse_real_t)s * (hi - lo);
        const double v = (double)adse_k_E(E, lo, hi);
        assert_true(v >= 0.0 && v <= 1.0);
        assert_true(v >= prev); /* monotone */
        if (k > 0) {
            /* slope in s: max is f(1-f)(1/s^2 + 1/(1-s)^2) = 2 at s = 1/2 */
            const double slope = (v - prev) * n;
            max_slope = fmax(max_slope, slope);
            if (k > 1) max_curv = fmax(max_curv, fabs(slope - prev_slope) * n);
            prev_slope = slope;
        }
        /* symmetry k(s) + k(1 - s) = 1 */
        ADSE_ASSERT_NEAR(v + (double)adse_k_E(hi - (adse_real_t)s * (hi - lo), lo, hi), 1.0,
                         ADSE_TEST_TOL(2e-6, 1e-12));
        prev = v;
    }
    /* strictly increasing where it is not yet saturated in the precision */
    assert_true(adse_k_E(ADSE_R(2e-4), lo, hi) < adse_k_E(ADSE_R(2.1e-4), lo, hi));
    assert_true(adse_k_E(ADSE_R(9e-4), lo, hi) > adse_k_E(ADSE_R(8.9e-4), lo, hi));
    /* bounded slope and curvature: no kink anywhere, flat at both ends */
    assert_true(max_slope <= 2.0 + 0.01);
    assert_true(max_slope >= 1.99);
    print_message("k_E: max slope %.4f (2 at the middle), max |second difference| %.3g\n", max_slope, max_curv);
    assert_true(max_curv < ADSE_TEST_TOL(40.0, 20.0));
    assert_true(adse_k_E(lo + ADSE_R(0.02) * (hi - lo), lo, hi) < ADSE_R(1e-20) + ADSE_R(1e-20));
}

/* Sect. V: k_w = 1, gamma = 0.05, k'_lambda = 2; w_max 0.6 rad/s, w0 = 0 (the table's defaults) */
static adse_nullspace_params_t paper_ns(void) { return adse_nullspace_params_paper(); }

/* The excitation on top of (15) (adse/formation.h): while the gate is open,
 * |w| approaches k_E w_max at k_x, in closed form; never pushes |w| down. */
static void test_wlambda_excitation(void **state)
{
    adse_nullspace_params_t p = paper_ns();
    const adse_real_t dt = ADSE_R(0.002);
    const double f = 1.0 - exp(-20.0 * 0.002);
    adse_real_t w;
    int k;
    (void)state;
    assert_true(p.k_x == ADSE_R(20.0));
    /* from 0, gate open, no gradient: w_max (1 - e^{-k_x dt}) */
    w = adse_wlambda_step(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(0.2), ADSE_R(1.0), &p, dt, NULL);
    ADSE_ASSERT_NEAR(w, 0.6 * f, ADSE_TEST_TOL(1e-7, 1e-15));
    /* negative w keeps its sign: target -k_E w_max = -0.3, short by 0.2 */
    w = adse_wlambda_step(ADSE_R(-0.1), ADSE_R(0.0), ADSE_R(0.2), ADSE_R(0.5), &p, dt, NULL);
    ADSE_ASSERT_NEAR(w, -0.1 * (1.0 - 0.002) - 0.2 * f, ADSE_TEST_TOL(1e-7, 1e-15));
    /* above the target only (15) acts: damping */
    w = adse_wlambda_step(ADSE_R(0.5), ADSE_R(0.0), ADSE_R(0.2), ADSE_R(0.5), &p, dt, NULL);
    ADSE_ASSERT_NEAR(w, 0.5 * (1.0 - 0.002), ADSE_TEST_TOL(1e-7, 1e-15));
    /* gate closed: none */
    w = adse_wlambda_step(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(0.2), ADSE_R(0.0), &p, dt, NULL);
    assert_true(w == ADSE_R(0.0));
    /* from 0 with the gate open the flow reaches within 1% of w_max in
     * ln(100)/k_x = 0.23 s (k_w = 1 holds it 1/20 below: k_w w = k_x (w_max - w)) */
    w = ADSE_R(0.0);
    for (k = 0; k < 150; ++k) w = adse_wlambda_step(w, ADSE_R(0.0), ADSE_R(0.2), ADSE_R(1.0), &p, dt, NULL);
    assert_true((double)w > 0.6 * 20.0 / 21.0 * 0.99);
    /* and a huge k_x dt stays bounded (closed form): one step lands on the target */
    p.k_x = ADSE_R(1e3);
    w = adse_wlambda_step(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(0.2), ADSE_R(1.0), &p, ADSE_R(0.1), NULL);
    assert_true(w > ADSE_R(0.59) && w <= p.w_max);
}

/* (15): damping, the gamma/(gamma + lambda-bar) factor, k_E, the bound. */
static void test_wlambda_step(void **state)
{
    adse_nullspace_params_t p = paper_ns();
    const adse_real_t dt = ADSE_R(0.002);
    bool cl = true;
    adse_real_t w;
    (void)state;
    assert_int_equal(adse_nullspace_params_check(&p), ADSE_OK);
    p.k_x = ADSE_R(0.0); /* (15) as printed; the excitation: test_wlambda_excitation */
    /* damping only (k_E = 0): w (1 - k_w dt) */
    w = adse_wlambda_step(ADSE_R(0.3), ADSE_R(50.0), ADSE_R(0.2), ADSE_R(0.0), &p, dt, &cl);
    ADSE_ASSERT_NEAR(w, 0.3 * (1.0 - 0.002), ADSE_TEST_TOL(1e-7, 1e-15));
    assert_false(cl);
    /* forcing: k' k_E gamma/(gamma + lb) g */
    w = adse_wlambda_step(ADSE_R(0.0), ADSE_R(1.5), ADSE_R(0.2), ADSE_R(0.5), &p, dt, NULL);
    ADSE_ASSERT_NEAR(w, 0.002 * 2.0 * 0.5 * (0.05 / 0.25) * 1.5, ADSE_TEST_TOL(1e-9, 1e-16));
    /* the bound */
    w = adse_wlambda_step(ADSE_R(0.599), ADSE_R(1e4), ADSE_R(0.0), ADSE_R(1.0), &p, dt, &cl);
    assert_true(w == p.w_max && cl);
    w = adse_wlambda_step(ADSE_R(-0.599), ADSE_R(-1e4), ADSE_R(0.0), ADSE_R(1.0), &p, dt, &cl);
    assert_true(w == -p.w_max && cl);
    /* a non-finite gradient or lambda-bar contributes nothing */
    w = adse_wlambda_step(ADSE_R(0.3), (adse_real_t)NAN, ADSE_R(0.2), ADSE_R(1.0), &p, dt, NULL);
    ADSE_ASSERT_NEAR(w, 0.3 * (1.0 - 0.002), ADSE_TEST_TOL(1e-7, 1e-15));
    w = adse_wlambda_step(ADSE_R(0.3), ADSE_R(1.0), (adse_real_t)INFINITY, ADSE_R(1.0), &p, dt, NULL);
    ADSE_ASSERT_NEAR(w, 0.3 * (1.0 - 0.002), ADSE_TEST_TOL(1e-7, 1e-15));
    /* pure rotation: lambda-bar = c w^2, d/dw = 2 c w; the flow settles on
     * w*^2 = gamma (2 k'/k_w - 1/c) (adse/formation.h) */
    {
        const double c = 3.5;
        double x = 0.05;
        int k;
        p.w_max = ADSE_R(10.0);
        for (k = 0; k < 20000; ++k) {
            x = (double)adse_wlambda_step((adse_real_t)x, (adse_real_t)(2.0 * c * x), (adse_real_t)(c * x * x),
                                          ADSE_R(1.0), &p, dt, NULL);
        }
        ADSE_ASSERT_REL(x, sqrt(0.05 * (2.0 * 2.0 / 1.0 - 1.0 / c)), ADSE_TEST_TOL(1e-4, 1e-9));
    }
    /* parameters */
    p = paper_ns();
    p.w0 = ADSE_R(0.7);
    assert_int_equal(adse_nullspace_params_check(&p), ADSE_E_PARAM);
    p = paper_ns();
    p.gamma = ADSE_R(0.0);
    assert_int_equal(adse_nullspace_params_check(&p), ADSE_E_PARAM);
    p = paper_ns();
    p.k_w = (adse_real_t)NAN;
    assert_int_equal(adse_nullspace_params_check(&p), ADSE_E_PARAM);
}

static void test_saturate(void **state)
{
    adse_vec3_t u = adse_v3(ADSE_R(0.3), ADSE_R(0.4), ADSE_R(0.0));
    adse_real_t w = ADSE_R(0.2);
    (void)state;
    assert_false(adse_formation_saturate(&u, &w, ADSE_R(0.5)));
    assert_true(u.x == ADSE_R(0.3) && u.y == ADSE_R(0.4) && w == ADSE_R(0.2)); /* untouched */
    u = adse_v3(ADSE_R(3.0), ADSE_R(4.0), ADSE_R(0.0));
    w = ADSE_R(1.0);
    assert_true(adse_formation_saturate(&u, &w, ADSE_R(2.0)));
    ADSE_ASSERT_NEAR(adse_v3_norm(u), 2.0, ADSE_TEST_TOL(1e-6, 1e-14));
    ADSE_ASSERT_NEAR(u.x / u.y, 0.75, ADSE_TEST_TOL(1e-6, 1e-14)); /* same direction */
    ADSE_ASSERT_NEAR(w, 0.4, ADSE_TEST_TOL(1e-6, 1e-14));          /* same factor */
}

/* Formation modes need a unit desired bearing on every edge the agent is part of. */
static void test_agent_formation_config(void **state)
{
    adse_params_t prm;
    adse_agent_config_t cfg;
    adse_agent_t *a = test_malloc(sizeof *a);
    (void)state;
    adse_params_default(&prm);
    prm.n_agents = 3;
    memset(&cfg, 0, sizeof cfg);
    cfg.id = 0;
    cfg.n_nbrs = 2;
    cfg.nbr[0].id = 1;
    cfg.nbr[0].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    cfg.nbr[1].id = 2;
    cfg.nbr[1].flags = ADSE_NBR_SENSED;
    /* active mode ignores the (zero) desired bearings */
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_OK);
    prm.motion = ADSE_MOTION_FORMATION_ACTIVE;
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_E_PARAM);
    cfg.nbr[0].beta_des = adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0));
    cfg.nbr[0].beta_des_in = adse_v3(ADSE_R(-1.0), ADSE_R(0.0), ADSE_R(0.0));
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_E_PARAM);          /* nbr 2: beta_des_in missing */
    cfg.nbr[1].beta_des_in = adse_v3(ADSE_R(0.0), ADSE_R(0.6), ADSE_R(0.7)); /* not unit */
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_E_PARAM);
    cfg.nbr[1].beta_des_in = adse_v3(ADSE_R(0.0), ADSE_R(0.6), ADSE_R(0.8));
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_OK);
    assert_true(a->motion.w_lambda == prm.nullspace.w0);
    assert_true(adse_v3_norm(a->motion.u_cmd_b) == ADSE_R(0.0));
    /* (15)'s explicit Euler must be stable at the longest tick */
    prm.nullspace.k_w = ADSE_R(25.0);
    assert_int_equal(adse_params_check(&prm), ADSE_E_PARAM);
    test_free(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_formation_is_gradient),
        cmocka_unit_test(test_formation_zero_at_goal),
        cmocka_unit_test(test_nullspace_first_order),
        cmocka_unit_test(test_grad_w_fd),
        cmocka_unit_test(test_k_E),
        cmocka_unit_test(test_wlambda_step),
        cmocka_unit_test(test_wlambda_excitation),
        cmocka_unit_test(test_saturate),
        cmocka_unit_test(test_agent_formation_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
