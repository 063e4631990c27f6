/* test_relyaw.c - relative yaw from reciprocal bearings (Sect. III-C). */
#include "adse_test.h"

#include "adse/relyaw.h"
#include "adse/rigidity.h"

#define EPS ((double)ADSE_REAL_EPS)
#define MIN_XY ADSE_R(0.05)

/*
 * Bearings from (2) carry ~2 eps per component; with horizontal parts of
 * length >= 0.2 the atan2 angle moves by <= 2 * 2 eps / 0.2 = 20 eps, and
 * psi_j - psi_i (|psi| <= 4) rounds at 4 eps: 64 eps bounds both
 * (7.6e-6 float, 1.4e-14 double). A wrong sign or swapped argument is O(1).
 */
#define YAW_TOL (64.0 * EPS)

static adse_real_t rnd(adse_test_rng_t *r, double lo, double hi) { return (adse_real_t)adse_test_rng_range(r, lo, hi); }

/* Angular distance between two angles, in [0, pi]. */
static double ang_err(double a, double b)
{
    const double d = fmod(fabs(a - b), 2.0 * 3.14159265358979323846);
    return d > 3.14159265358979323846 ? 2.0 * 3.14159265358979323846 - d : d;
}

static void reciprocal(adse_vec3_t *b_ij, adse_vec3_t *b_ji, adse_vec3_t p_i, adse_real_t psi_i, adse_vec3_t p_j,
                       adse_real_t psi_j)
{
    assert_int_equal(adse_bearing(b_ij, p_i, psi_i, p_j), ADSE_OK);
    assert_int_equal(adse_bearing(b_ji, p_j, psi_j, p_i), ADSE_OK);
}

static void random_configurations(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("relyaw_random", 41);
    int t, checked = 0;
    (void)state;
    for (t = 0; t < 2000; ++t) {
        const adse_vec3_t p_i = adse_v3(rnd(&rng, -5, 5), rnd(&rng, -5, 5), rnd(&rng, -2, 2));
        const adse_vec3_t p_j = adse_v3(rnd(&rng, -5, 5), rnd(&rng, -5, 5), rnd(&rng, -2, 2));
        /* Yaws beyond [-pi, pi) too: the result must still be the wrapped difference. */
        const adse_real_t psi_i = rnd(&rng, -4.0, 4.0), psi_j = rnd(&rng, -4.0, 4.0);
        adse_vec3_t b_ij, b_ji;
        adse_real_t psi = ADSE_R(99.0);
        const adse_vec3_t d = adse_v3_sub(p_j, p_i);
        if (d.x * d.x + d.y * d.y < ADSE_R(0.04) * adse_v3_norm2(d)) continue; /* keep |xy| >= 0.2 */
        reciprocal(&b_ij, &b_ji, p_i, psi_i, p_j, psi_j);
        assert_int_equal(adse_relyaw(&psi, b_ij, b_ji, MIN_XY), ADSE_OK);
        assert_true(psi >= -ADSE_PI && psi < ADSE_PI);
        ADSE_ASSERT_NEAR(ang_err((double)psi, (double)psi_j - (double)psi_i), 0.0, YAW_TOL);
        /* The relation it inverts: beta_ij = -Rz(psi_ij) beta_ji (xy part; z is the same). */
        ADSE_ASSERT_V3_NEAR(b_ij, adse_v3_neg(adse_v3_rotz(psi, b_ji)), 4.0 * YAW_TOL);
        ++checked;
    }
    assert_true(checked > 1500);
}

static void wrap_around(void **state)
{
    const adse_vec3_t p_i = adse_v3(ADSE_R(0.3), ADSE_R(-0.2), ADSE_R(1.0));
    const adse_vec3_t p_j = adse_v3(ADSE_R(2.5), ADSE_R(1.1), ADSE_R(0.4));
    /* psi_i, psi_j and the expected psi_ij wrapped to [-pi, pi). */
    const double cases[][3] = {
        {3.1, -3.1, -6.2 + 2.0 * 3.14159265358979323846}, /* difference beyond -pi */
        {-3.1, 3.1, 6.2 - 2.0 * 3.14159265358979323846},  /* beyond +pi */
        {0.0, 3.14, 3.14},                                /* just below +pi */
        {0.0, -3.14, -3.14},                              /* just above -pi */
        {1.0, 1.0, 0.0},
        {-2.0, 1.5, 3.5 - 2.0 * 3.14159265358979323846},
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        adse_vec3_t b_ij, b_ji;
        adse_real_t psi = ADSE_R(99.0);
        reciprocal(&b_ij, &b_ji, p_i, (adse_real_t)cases[k][0], p_j, (adse_real_t)cases[k][1]);
        assert_int_equal(adse_relyaw(&psi, b_ij, b_ji, MIN_XY), ADSE_OK);
        assert_true(psi >= -ADSE_PI && psi < ADSE_PI);
        ADSE_ASSERT_NEAR(psi, cases[k][2], YAW_TOL);
    }
    /* Exactly opposite horizontal directions: psi_ij = pi, reported as -pi (half-open range). */
    {
        adse_real_t psi = ADSE_R(99.0);
        const adse_vec3_t b = adse_v3(ADSE_R(0.6), ADSE_R(0.0), ADSE_R(0.8));
        assert_int_equal(adse_relyaw(&psi, b, b, MIN_XY), ADSE_OK);
        ADSE_ASSERT_NEAR(psi, -ADSE_PI, 0.0);
    }
    /* Non-unit bearings: only the horizontal directions count. */
    {
        adse_real_t psi = ADSE_R(99.0);
        assert_int_equal(adse_relyaw(&psi, adse_v3(ADSE_R(0.0), ADSE_R(3.0), ADSE_R(0.1)),
                                     adse_v3(ADSE_R(-0.5), ADSE_R(0.0), ADSE_R(0.2)), MIN_XY),
                         ADSE_OK);
        ADSE_ASSERT_NEAR(psi, 0.5 * 3.14159265358979323846, YAW_TOL);
    }
}

static void degenerate_near_z(void **state)
{
    const adse_vec3_t p_i = adse_v3(ADSE_R(1.0), ADSE_R(2.0), ADSE_R(0.0));
    const adse_real_t psi_i = ADSE_R(0.4), psi_j = ADSE_R(-1.3);
    const adse_real_t offsets[] = {ADSE_R(0.0), ADSE_R(0.01), ADSE_R(-0.04)};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof offsets / sizeof offsets[0]; ++k) {
        /* j 1 m above i, horizontally offset by less than MIN_XY: |beta[xy]| < 0.05. */
        const adse_vec3_t above = adse_v3(ADSE_R(1.0) + offsets[k], ADSE_R(2.0), ADSE_R(1.0));
        const adse_vec3_t below = adse_v3(ADSE_R(1.0), ADSE_R(2.0) + offsets[k], ADSE_R(-1.0));
        adse_vec3_t b_ij, b_ji;
        adse_real_t psi = ADSE_R(99.0);
        reciprocal(&b_ij, &b_ji, p_i, psi_i, above, psi_j);
        assert_int_equal(adse_relyaw(&psi, b_ij, b_ji, MIN_XY), ADSE_W_DEGENERATE);
        reciprocal(&b_ij, &b_ji, p_i, psi_i, below, psi_j);
        assert_int_equal(adse_relyaw(&psi, b_ij, b_ji, MIN_XY), ADSE_W_DEGENERATE);
        ADSE_ASSERT_NEAR(psi, 99.0, 0.0);
    }
    /* Only one of the two bearings short (noisy measurements need not agree): still degenerate. */
    {
        adse_real_t psi = ADSE_R(99.0);
        assert_int_equal(adse_relyaw(&psi, adse_v3(ADSE_R(0.6), ADSE_R(0.0), ADSE_R(0.8)),
                                     adse_v3(ADSE_R(0.0), ADSE_R(0.01), ADSE_R(-1.0)), MIN_XY),
                         ADSE_W_DEGENERATE);
        assert_int_equal(adse_relyaw(&psi, adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0)),
                                     adse_v3(ADSE_R(0.6), ADSE_R(0.0), ADSE_R(0.8)), MIN_XY),
                         ADSE_W_DEGENERATE);
        ADSE_ASSERT_NEAR(psi, 99.0, 0.0);
        /* Just above the bound it is defined. */
        assert_int_equal(adse_relyaw(&psi, adse_v3(ADSE_R(0.06), ADSE_R(0.0), ADSE_R(0.998)),
                                     adse_v3(ADSE_R(0.0), ADSE_R(0.06), ADSE_R(-0.998)), MIN_XY),
                         ADSE_OK);
        ADSE_ASSERT_NEAR(psi, 0.5 * 3.14159265358979323846, YAW_TOL);
    }
}

static void nonfinite_and_param(void **state)
{
    const adse_vec3_t good = adse_v3(ADSE_R(0.6), ADSE_R(0.0), ADSE_R(0.8));
    const adse_real_t bad[] = {(adse_real_t)NAN, (adse_real_t)INFINITY, (adse_real_t)-INFINITY};
    adse_real_t psi = ADSE_R(99.0);
    size_t k;
    int c;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        for (c = 0; c < 3; ++c) {
            adse_vec3_t b = good;
            (&b.x)[c] = bad[k];
            assert_int_equal(adse_relyaw(&psi, b, good, MIN_XY), ADSE_E_BEARING_NONFINITE);
            assert_int_equal(adse_relyaw(&psi, good, b, MIN_XY), ADSE_E_BEARING_NONFINITE);
        }
    }
    assert_int_equal(adse_relyaw(&psi, good, good, ADSE_R(0.0)), ADSE_E_PARAM);
    assert_int_equal(adse_relyaw(&psi, good, good, ADSE_R(-0.1)), ADSE_E_PARAM);
    assert_int_equal(adse_relyaw(&psi, good, good, (adse_real_t)NAN), ADSE_E_PARAM);
    assert_int_equal(adse_relyaw(&psi, good, good, (adse_real_t)INFINITY), ADSE_E_PARAM);
    ADSE_ASSERT_NEAR(psi, 99.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_configurations),
        cmocka_unit_test(wrap_around),
        cmocka_unit_test(degenerate_near_z),
        cmocka_unit_test(nonfinite_and_param),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
