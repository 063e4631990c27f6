/* test_linalg.c - small linear algebra (linalg.h) and the Jacobi eigen-solver. */
#include "adse_test.h"

#include <string.h>

#define MAXN 24

/* Rounding level of one arithmetic operation in the real type under test. */
#define EPS ((double)ADSE_REAL_EPS)

static adse_real_t rnd(adse_test_rng_t *r, double lo, double hi) { return (adse_real_t)adse_test_rng_range(r, lo, hi); }

/* ------------------------------------------------------------ adse_sincosf */

/*
 * Error of a float result y in ulp of the correctly rounded value, the
 * reference being libm's double sin/cos (accurate to < 1 double ulp, i.e.
 * 2^-29 float ulp: its own error does not show at this resolution).
 */
static double ulp_err(float y, double ref)
{
    const float rf = (float)ref;
    int e;
    if (rf == 0.0f) return y == 0.0f ? 0.0 : 1e30;
    (void)frexpf(rf, &e); /* |rf| = m 2^e, m in [0.5, 1): one ulp is 2^(e-24) */
    return fabs((double)y - ref) / ldexp(1.0, e - 24);
}

/* Largest sin and cos error over every stride-th float from lo up to hi (both > 0). */
static void sincos_max_ulp(float lo, float hi, uint32_t stride, double *ms, double *mc)
{
    uint32_t b, b_hi;
    memcpy(&b, &lo, sizeof b);
    memcpy(&b_hi, &hi, sizeof b_hi);
    *ms = *mc = 0.0;
    for (; b <= b_hi; b += stride) {
        float x, s, c, s_neg, c_neg;
        double es, ec;
        memcpy(&x, &b, sizeof x);
        adse_sincosf(x, &s, &c);
        es = ulp_err(s, sin((double)x));
        ec = ulp_err(c, cos((double)x));
        if (es > *ms) *ms = es;
        if (ec > *mc) *mc = ec;
        adse_sincosf(-x, &s_neg, &c_neg); /* odd / even, bit for bit */
        if (s_neg != -s || c_neg != c) fail_msg("sincos(-%.9g) is not (-sin, cos) of %.9g", (double)x, (double)x);
    }
}

/*
 * The bounds documented in linalg.h. Over every float (ADSE_TEST_EXHAUSTIVE=1,
 * about a minute) the maxima were 0.81 ulp (sin) / 0.99 ulp (cos) on
 * [0, pi/4], 1.52 / 1.66 on [pi/4, 2 pi], 2.47 / 2.39 on [2 pi, 4096]. By
 * default a dense stride keeps the test fast; the asserted bounds are the
 * documented ones either way.
 */
static void sincosf_ulp_bounds(void **state)
{
    const int all = getenv("ADSE_TEST_EXHAUSTIVE") != NULL;
    double ms, mc;
    (void)state;
    sincos_max_ulp(1e-30f, 6.28318548f, all ? 1u : 613u, &ms, &mc); /* ~1.8 M arguments in (0, 2 pi] */
    print_message("adse_sincosf on (0, 2 pi]%s: max %.3f ulp (sin), %.3f ulp (cos)\n", all ? ", every float" : "", ms,
                  mc);
    ADSE_ASSERT_NEAR(ms, 0.0, 1.7);
    ADSE_ASSERT_NEAR(mc, 0.0, 1.7);
    sincos_max_ulp(6.28318548f, ADSE_TRIG_ACCURATE_RAD, all ? 1u : 61u, &ms, &mc); /* ~1.3 M in [2 pi, 4096] */
    print_message("adse_sincosf on [2 pi, %g]%s: max %.3f ulp (sin), %.3f ulp (cos)\n", (double)ADSE_TRIG_ACCURATE_RAD,
                  all ? ", every float" : "", ms, mc);
    ADSE_ASSERT_NEAR(ms, 0.0, 2.5);
    ADSE_ASSERT_NEAR(mc, 0.0, 2.5);
}

static void sincosf_special_arguments(void **state)
{
    static const float big[] = {4096.5f, -1e5f, 3e7f, -1.5e19f, 3.4028235e38f};
    float s, c;
    size_t k;
    int q;
    (void)state;
    adse_sincosf(0.0f, &s, &c);
    ADSE_ASSERT_NEAR(s, 0.0, 0.0);
    ADSE_ASSERT_NEAR(c, 1.0, 0.0);
    assert_false(signbit(s));
    adse_sincosf(-0.0f, &s, &c);
    assert_true(signbit(s)); /* sin(-0) = -0 */
    adse_sincosf(1e-30f, &s, &c);
    ADSE_ASSERT_NEAR(s, 1e-30f, 0.0);
    ADSE_ASSERT_NEAR(c, 1.0, 0.0);
    /* quadrant boundaries: both sides of every multiple of pi/4 up to 8 pi */
    for (q = 1; q <= 32; ++q) {
        const float x = (float)(q * 0.78539816339744831);
        float xs[3];
        int i;
        xs[0] = nextafterf(x, 0.0f);
        xs[1] = x;
        xs[2] = nextafterf(x, 100.0f);
        for (i = 0; i < 3; ++i) {
            adse_sincosf(xs[i], &s, &c);
            assert_true(ulp_err(s, sin((double)xs[i])) <= 1.7);
            assert_true(ulp_err(c, cos((double)xs[i])) <= 1.7);
        }
    }
    /* NaN and +-Inf: NaN */
    adse_sincosf((float)NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    adse_sincosf((float)INFINITY, &s, &c);
    assert_true(isnan(s) && isnan(c));
    adse_sincosf(-(float)INFINITY, &s, &c);
    assert_true(isnan(s) && isnan(c));
    /* beyond the accurate range: finite, on the unit circle, and sin(x) with x
     * reduced modulo the float 2 pi (the documented behaviour) */
    for (k = 0; k < sizeof big / sizeof big[0]; ++k) {
        const float r = fmodf(big[k], 6.28318548f);
        float sr, cr;
        adse_sincosf(big[k], &s, &c);
        adse_sincosf(r, &sr, &cr);
        assert_true(isfinite(s) && isfinite(c));
        ADSE_ASSERT_NEAR((double)s * (double)s + (double)c * (double)c, 1.0, 4.0 * 1.1920929e-07);
        ADSE_ASSERT_NEAR(s, sr, 0.0);
        ADSE_ASSERT_NEAR(c, cr, 0.0);
    }
    /* the inline wrappers and the adse_real_t form agree with it */
    adse_sincosf(2.0f, &s, &c);
    ADSE_ASSERT_NEAR(adse_sinf(2.0f), s, 0.0);
    ADSE_ASSERT_NEAR(adse_cosf(2.0f), c, 0.0);
}

/* ------------------------------------------------------------ 3x3 helpers */

static void rotz_orthonormal(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("rotz_orthonormal", 11);
    int t, r, c;
    (void)state;
    for (t = 0; t < 200; ++t) {
        const adse_real_t psi = rnd(&rng, -10.0, 10.0);
        const adse_mat3_t R = adse_m3_rotz(psi);
        const adse_mat3_t RtR = adse_m3_mul(adse_m3_transpose(R), R);
        const adse_vec3_t v = adse_test_rng_unit(&rng);
        const adse_vec3_t Rv = adse_m3_mulv(R, v);
        const double det = (double)R.m[0][0] * (double)R.m[1][1] - (double)R.m[0][1] * (double)R.m[1][0];
        /* Entries are cos/sin rounded once (eps/2 each): products sum to 1 within a few eps. */
        const double tol = 4.0 * EPS;
        for (r = 0; r < 3; ++r)
            for (c = 0; c < 3; ++c) ADSE_ASSERT_NEAR(RtR.m[r][c], r == c ? 1.0 : 0.0, tol);
        ADSE_ASSERT_NEAR(det, 1.0, tol);
        ADSE_ASSERT_NEAR(R.m[2][2], 1.0, 0.0);
        /* The vector form agrees with the matrix, and rotates about +z (counter-clockwise). */
        ADSE_ASSERT_V3_NEAR(adse_v3_rotz(psi, v), Rv, tol);
        ADSE_ASSERT_V3_NEAR(adse_v3_rotz_cs(ADSE_COS(psi), ADSE_SIN(psi), v), Rv, tol);
        ADSE_ASSERT_NEAR(adse_v3_norm(Rv), adse_v3_norm(v), tol);
    }
    {
        const adse_vec3_t ey = adse_v3_rotz(ADSE_PI / ADSE_R(2.0), adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)));
        ADSE_ASSERT_V3_NEAR(ey, adse_v3(ADSE_R(0.0), ADSE_R(1.0), ADSE_R(0.0)), 2.0 * EPS);
        /* S a = e3 x a, and S = d Rz / d psi at psi = 0. */
        ADSE_ASSERT_V3_NEAR(adse_v3_skew_e3(adse_v3(ADSE_R(1.0), ADSE_R(2.0), ADSE_R(3.0))),
                            adse_v3(ADSE_R(-2.0), ADSE_R(1.0), ADSE_R(0.0)), 0.0);
    }
}

static void projector_idempotent_symmetric(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("projector", 12);
    int t, r, c;
    (void)state;
    for (t = 0; t < 200; ++t) {
        const adse_vec3_t b = adse_test_rng_unit(&rng);
        const adse_vec3_t a = adse_v3_scale(adse_test_rng_unit(&rng), rnd(&rng, 0.1, 5.0));
        const adse_mat3_t P = adse_m3_projector(b);
        const adse_mat3_t PP = adse_m3_mul(P, P);
        const adse_vec3_t Pb = adse_m3_mulv(P, b);
        /* b is unit only to ~eps (test RNG rounding), so P P - P = O(eps) per entry. */
        const double tol = 8.0 * EPS;
        for (r = 0; r < 3; ++r)
            for (c = 0; c < 3; ++c) {
                ADSE_ASSERT_NEAR(PP.m[r][c], P.m[r][c], tol);
                ADSE_ASSERT_NEAR(P.m[r][c], P.m[c][r], 0.0);
            }
        ADSE_ASSERT_V3_NEAR(Pb, adse_v3_zero(), tol);
        /* The vector form agrees with the matrix and leaves a component orthogonal to b. */
        ADSE_ASSERT_V3_NEAR(adse_v3_project(b, a), adse_m3_mulv(P, a), 5.0 * tol);
        ADSE_ASSERT_NEAR(adse_v3_dot(b, adse_v3_project(b, a)), 0.0, 5.0 * tol);
    }
}

static void wrap_pi_range_and_offset(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("wrap_pi", 13);
    const double pi = 3.14159265358979323846;
    const adse_real_t fixed[] = {
        ADSE_R(0.0),   ADSE_PI,        -ADSE_PI,   ADSE_R(3.0) * ADSE_PI, ADSE_R(-3.0) * ADSE_PI, ADSE_R(2.0) * ADSE_PI,
        ADSE_R(100.0), ADSE_R(-100.0), ADSE_R(1e4)};
    size_t t;
    (void)state;
    ADSE_ASSERT_NEAR(adse_wrap_pi(ADSE_R(1.0)), 1.0, 0.0);  /* in range: unchanged, bit for bit */
    ADSE_ASSERT_NEAR(adse_wrap_pi(ADSE_PI), -ADSE_PI, 0.0); /* half-open: +pi maps to -pi */
    ADSE_ASSERT_NEAR(adse_wrap_pi(-ADSE_PI), -ADSE_PI, 0.0);
    ADSE_ASSERT_NEAR(adse_wrap_pi(ADSE_R(2.5) * ADSE_PI), 0.5 * pi, 8.0 * EPS * 2.5 * pi);
    ADSE_ASSERT_NEAR(adse_wrap_pi(ADSE_R(-2.5) * ADSE_PI), -0.5 * pi, 8.0 * EPS * 2.5 * pi);
    assert_true(isnan(adse_wrap_pi((adse_real_t)NAN)));
    for (t = 0; t < 1000 + sizeof fixed / sizeof fixed[0]; ++t) {
        const adse_real_t a = t < 1000 ? rnd(&rng, -50.0, 50.0) : fixed[t - 1000];
        const adse_real_t w = adse_wrap_pi(a);
        const double turns = ((double)a - (double)w) / (2.0 * pi);
        assert_true(w >= -ADSE_PI && w < ADSE_PI);
        /* a - w is a whole number of turns; the subtraction of k 2pi rounds at |a| eps. */
        ADSE_ASSERT_NEAR(turns, floor(turns + 0.5), 4.0 * EPS * (fabs((double)a) + 2.0 * pi));
    }
}

static void normalize_status(void **state)
{
    const adse_vec3_t sentinel = adse_v3(ADSE_R(7.0), ADSE_R(8.0), ADSE_R(9.0));
    adse_vec3_t out = sentinel;
    (void)state;
    assert_true(adse_v3_normalize(&out, adse_v3(ADSE_R(3.0), ADSE_R(0.0), ADSE_R(-4.0)), ADSE_R(1e-6)));
    ADSE_ASSERT_V3_NEAR(out, adse_v3(ADSE_R(0.6), ADSE_R(0.0), ADSE_R(-0.8)), 2.0 * EPS);
    ADSE_ASSERT_NEAR(adse_v3_norm(out), 1.0, 2.0 * EPS);

    out = sentinel;
    assert_false(adse_v3_normalize(&out, adse_v3_zero(), ADSE_R(0.0)));
    ADSE_ASSERT_V3_NEAR(out, sentinel, 0.0);
    /* |a| == min_norm is rejected: the bound is strict. */
    assert_false(adse_v3_normalize(&out, adse_v3(ADSE_R(0.5), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.5)));
    assert_false(adse_v3_normalize(&out, adse_v3(ADSE_R(1e-3), ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(1e-2)));
    assert_false(adse_v3_normalize(&out, adse_v3((adse_real_t)NAN, ADSE_R(1.0), ADSE_R(0.0)), ADSE_R(0.0)));
    assert_false(adse_v3_normalize(&out, adse_v3(ADSE_R(1.0), (adse_real_t)INFINITY, ADSE_R(0.0)), ADSE_R(0.0)));
    assert_false(adse_v3_normalize(&out, adse_v3(ADSE_R(1.0), ADSE_R(0.0), (adse_real_t)-INFINITY), ADSE_R(0.0)));
    ADSE_ASSERT_V3_NEAR(out, sentinel, 0.0);
}

/* ------------------------------------------------------------ Jacobi */

/* Q = H_1 ... H_n, Householder reflections with random normals: a random orthogonal matrix. */
static void random_orthogonal(double *q, int n, adse_test_rng_t *rng)
{
    double v[MAXN], tmp[MAXN * MAXN];
    int h, r, c, k;
    for (r = 0; r < n; ++r)
        for (c = 0; c < n; ++c) q[r * n + c] = r == c ? 1.0 : 0.0;
    for (h = 0; h < n; ++h) {
        double nn = 0.0;
        for (k = 0; k < n; ++k) {
            v[k] = adse_test_rng_normal(rng);
            nn += v[k] * v[k];
        }
        for (k = 0; k < n; ++k) v[k] /= sqrt(nn);
        /* q <- q (I - 2 v v^T) */
        for (r = 0; r < n; ++r) {
            double qv = 0.0;
            for (k = 0; k < n; ++k) qv += q[r * n + k] * v[k];
            for (c = 0; c < n; ++c) tmp[r * n + c] = q[r * n + c] - 2.0 * qv * v[c];
        }
        memcpy(q, tmp, sizeof(double) * (size_t)(n * n));
    }
}

/* a = Q diag(lam) Q^T, formed in double and rounded once to the real type. */
static void build_symmetric(adse_real_t *a, const double *lam, int n, adse_test_rng_t *rng)
{
    double q[MAXN * MAXN];
    int r, c, k;
    random_orthogonal(q, n, rng);
    for (r = 0; r < n; ++r)
        for (c = r; c < n; ++c) {
            double s = 0.0;
            for (k = 0; k < n; ++k) s += q[r * n + k] * lam[k] * q[c * n + k];
            a[r * n + c] = a[c * n + r] = (adse_real_t)s;
        }
}

static int cmp_double(const void *x, const void *y)
{
    const double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

static void eig_known_spectra(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("eig_known_spectra", 21);
    const int sizes[] = {1, 2, 3, 5, 8, 12, 20, 24};
    size_t si;
    int trial, k;
    (void)state;
    for (si = 0; si < sizeof sizes / sizeof sizes[0]; ++si) {
        const int n = sizes[si];
        for (trial = 0; trial < 6; ++trial) {
            adse_real_t a[MAXN * MAXN], eig[MAXN];
            double lam[MAXN], rho = 0.0, tol;
            int sweeps;
            for (k = 0; k < n; ++k) {
                lam[k] = adse_test_rng_range(&rng, -5.0, 5.0);
                /* Trials 2..5 add the structure of B^T B: repeated eigenvalues and a null space. */
                if (trial >= 2 && k % 3 == 0) lam[k] = 0.0;
                if (trial >= 4 && k % 4 == 1) lam[k] = 2.5;
                if (fabs(lam[k]) > rho) rho = fabs(lam[k]);
            }
            build_symmetric(a, lam, n, &rng);
            qsort(lam, (size_t)n, sizeof lam[0], cmp_double);
            sweeps = adse_linalg_sym_eig(a, eig, n, 30);
            /*
             * Jacobi is backward stable: each eigenvalue is exact for a
             * matrix within O(n eps) |A| of the input (Demmel-Veselic), and
             * rounding A once adds eps |A|. 10 n eps |A| bounds both with
             * margin: 2.9e-5 |A| in float, 5e-14 |A| in double at n = 24.
             */
            tol = 10.0 * (double)n * EPS * rho;
            assert_in_range(sweeps, 1, 15);
            for (k = 0; k < n; ++k) ADSE_ASSERT_NEAR(eig[k], lam[k], tol);
            for (k = 1; k < n; ++k) assert_true(eig[k - 1] <= eig[k]);
        }
    }
}

static void eig_diagonal_and_2x2(void **state)
{
    adse_real_t d[9] = {ADSE_R(3.0), 0, 0, 0, ADSE_R(-1.0), 0, 0, 0, ADSE_R(2.0)};
    adse_real_t m2[4] = {ADSE_R(2.0), ADSE_R(1.0), ADSE_R(1.0), ADSE_R(2.0)};
    adse_real_t eig[3];
    (void)state;
    /* Already diagonal: one sweep with no rotation, exact values, sorted. */
    assert_int_equal(adse_linalg_sym_eig(d, eig, 3, 5), 1);
    ADSE_ASSERT_NEAR(eig[0], -1.0, 0.0);
    ADSE_ASSERT_NEAR(eig[1], 2.0, 0.0);
    ADSE_ASSERT_NEAR(eig[2], 3.0, 0.0);
    /* [[2,1],[1,2]]: eigenvalues 1 and 3; one rotation diagonalises a 2x2 exactly up to rounding. */
    assert_int_equal(adse_linalg_sym_eig(m2, eig, 2, 5), 2);
    ADSE_ASSERT_NEAR(eig[0], 1.0, 4.0 * EPS);
    ADSE_ASSERT_NEAR(eig[1], 3.0, 4.0 * EPS);
}

static void eig_not_converged(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("eig_not_converged", 22);
    adse_real_t a[12 * 12], eig[12];
    double lam[12], tr = 0.0, s = 0.0;
    int k;
    (void)state;
    for (k = 0; k < 12; ++k) {
        lam[k] = adse_test_rng_range(&rng, -3.0, 3.0);
        tr += lam[k];
    }
    build_symmetric(a, lam, 12, &rng);
    /* One sweep cannot diagonalise a dense 12x12: -1, and eig is the sorted current diagonal. */
    assert_int_equal(adse_linalg_sym_eig(a, eig, 12, 1), -1);
    for (k = 0; k < 12; ++k) {
        assert_true(isfinite(eig[k]));
        s += (double)eig[k];
        if (k > 0) assert_true(eig[k - 1] <= eig[k]);
    }
    /* Rotations preserve the trace: sum of the diagonal within 12 roundings of |lam| <= 3 per sweep step. */
    ADSE_ASSERT_NEAR(s, tr, 200.0 * EPS * 3.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sincosf_ulp_bounds),       cmocka_unit_test(sincosf_special_arguments),
        cmocka_unit_test(rotz_orthonormal),         cmocka_unit_test(projector_idempotent_symmetric),
        cmocka_unit_test(wrap_pi_range_and_offset), cmocka_unit_test(normalize_status),
        cmocka_unit_test(eig_known_spectra),        cmocka_unit_test(eig_diagonal_and_2x2),
        cmocka_unit_test(eig_not_converged),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
