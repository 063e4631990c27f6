/* test_energy.c - sliding-window innovation energy (10). */
#include "adse_test.h"

#include "adse/energy.h"

#define T_US 1000000
#define DT_US 2000
#define WIN_PUSHES (T_US / DT_US)                      /* 500 */
#define BLOCK_PUSHES (WIN_PUSHES / ADSE_ENERGY_BLOCKS) /* 10 */

static void test_init(void **state)
{
    adse_energy_t e;
    (void)state;
    assert_int_equal(adse_energy_init(&e, 0), ADSE_E_PARAM);
    assert_int_equal(adse_energy_init(&e, -T_US), ADSE_E_PARAM);
    assert_int_equal(adse_energy_init(&e, T_US + 1), ADSE_E_PARAM); /* not a multiple of the block count */
    assert_int_equal(adse_energy_init(&e, ADSE_ENERGY_WINDOW_MAX_US + ADSE_ENERGY_BLOCKS), ADSE_E_PARAM);
    assert_int_equal(adse_energy_init(&e, ADSE_ENERGY_WINDOW_MAX_US), ADSE_OK);
    assert_int_equal(adse_energy_init(&e, T_US), ADSE_OK);
    assert_int_equal((int)e.block_us, T_US / ADSE_ENERGY_BLOCKS);
    ADSE_ASSERT_NEAR(adse_energy_value(&e), 0.0, 0.0);
}

/* Constant |xi|^2: E is that value after any number of pushes (partial, full, wrapped). */
static void test_constant(void **state)
{
    const adse_real_t c = ADSE_R(0.37);
    adse_energy_t e;
    int k;
    (void)state;
    assert_int_equal(adse_energy_init(&e, T_US), ADSE_OK);
    for (k = 0; k < 3 * WIN_PUSHES + 7; ++k) {
        adse_energy_push(&e, c, DT_US);
        /* sum of <= 50 blocks of 10 products: rounding <= ~60 eps relative */
        ADSE_ASSERT_REL(adse_energy_value(&e), c, ADSE_TEST_TOL(1e-5, 1e-13));
    }
}

/*
 * The documented definition at every push, against a reference built from
 * the raw samples: covered = closed blocks + open block, capped at the ring,
 * and E = mean of the samples in the covered span. Whenever a block has just
 * closed with a full ring, this is the mean over exactly the last T.
 */
static void test_window_definition(void **state)
{
    double x[4 * WIN_PUSHES];
    adse_test_rng_t rng = adse_test_rng_seeded("energy_window_definition", 3u);
    adse_energy_t e;
    int n, exact_T_checks = 0;
    (void)state;
    assert_int_equal(adse_energy_init(&e, T_US), ADSE_OK);
    for (n = 1; n <= 4 * WIN_PUSHES; ++n) {
        int closed = (n / BLOCK_PUSHES), open = n % BLOCK_PUSHES, covered, k;
        double ref = 0.0;
        x[n - 1] = (double)(adse_real_t)adse_test_rng_range(&rng, 0.0, 2.0);
        adse_energy_push(&e, (adse_real_t)x[n - 1], DT_US);
        if (closed > ADSE_ENERGY_BLOCKS) closed = ADSE_ENERGY_BLOCKS;
        covered = closed * BLOCK_PUSHES + open;
        for (k = n - covered; k < n; ++k) ref += x[k];
        ref /= covered;
        ADSE_ASSERT_REL(adse_energy_value(&e), ref, ADSE_TEST_TOL(2e-5, 1e-12));
        if (open == 0 && n >= WIN_PUSHES) {
            assert_int_equal(covered, WIN_PUSHES); /* exactly T */
            ++exact_T_checks;
        }
    }
    assert_int_equal(exact_T_checks, 3 * ADSE_ENERGY_BLOCKS + 1);
}

/* A step leaves the window exactly T after it ended (at a block boundary). */
static void test_step_leaves_after_T(void **state)
{
    adse_energy_t e;
    int k;
    (void)state;
    assert_int_equal(adse_energy_init(&e, T_US), ADSE_OK);
    for (k = 0; k < 2 * WIN_PUSHES; ++k) adse_energy_push(&e, ADSE_R(1.0), DT_US);
    for (k = 0; k < WIN_PUSHES / 2; ++k) adse_energy_push(&e, ADSE_R(0.0), DT_US);
    ADSE_ASSERT_NEAR(adse_energy_value(&e), 0.5, ADSE_TEST_TOL(1e-6, 1e-14)); /* half the window */
    for (; k < WIN_PUSHES - 1; ++k) adse_energy_push(&e, ADSE_R(0.0), DT_US);
    /* T - 2 ms after the step: the last block of ones is still in. */
    assert_true(adse_energy_value(&e) > ADSE_R(0.01));
    adse_energy_push(&e, ADSE_R(0.0), DT_US);
    ADSE_ASSERT_NEAR(adse_energy_value(&e), 0.0, 0.0); /* exactly T: gone, exactly */
}

/* A push straddling block boundaries equals the same input in small pieces. */
static void test_straddling_pushes(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("energy_straddling", 5u);
    adse_energy_t a, b;
    int n, k;
    (void)state;
    assert_int_equal(adse_energy_init(&a, T_US), ADSE_OK);
    assert_int_equal(adse_energy_init(&b, T_US), ADSE_OK);
    for (n = 0; n < 1500; ++n) {
        const adse_real_t x = (adse_real_t)adse_test_rng_range(&rng, 0.0, 1.0);
        const int pieces = 1 + (int)(adse_test_rng_uniform(&rng) * 7.0); /* 1..7 ms */
        adse_energy_push(&a, x, (int64_t)pieces * 1000);
        for (k = 0; k < pieces; ++k) adse_energy_push(&b, x, 1000);
        assert_int_equal((int)a.open_us, (int)b.open_us);
        assert_int_equal((int)a.n_closed, (int)b.n_closed);
        ADSE_ASSERT_REL(adse_energy_value(&a), adse_energy_value(&b), ADSE_TEST_TOL(1e-5, 1e-12));
    }
    /* One push longer than the window fills the ring with that value... */
    adse_energy_push(&a, ADSE_R(0.25), 5 * T_US + 3000);
    assert_int_equal((int)a.n_closed, ADSE_ENERGY_BLOCKS);
    ADSE_ASSERT_REL(adse_energy_value(&a), 0.25, ADSE_TEST_TOL(1e-6, 1e-14));
    /* ... and leaves like any other input: once zeros cover the rest of the
     * open block plus a whole T. */
    adse_energy_push(&a, ADSE_R(0.0), (a.open_us > 0 ? a.block_us - a.open_us : 0) + T_US - 1000);
    assert_true(adse_energy_value(&a) > ADSE_R(0.0));
    adse_energy_push(&a, ADSE_R(0.0), 1000);
    ADSE_ASSERT_NEAR(adse_energy_value(&a), 0.0, 0.0);
}

/*
 * An hour at 2 ms (1.8e6 pushes) after a burst 1e8 times larger: a running
 * add/subtract sum would keep the burst's rounding (~1e4 * 0.02 * eps = 2.4e-5
 * in float, against a window sum of 1e-4) for ever; rebuilt from the ring,
 * E is the constant to float rounding.
 */
static void test_no_drift_over_an_hour(void **state)
{
    const adse_real_t c = ADSE_R(1e-4);
    adse_energy_t e;
    long k;
    (void)state;
    assert_int_equal(adse_energy_init(&e, T_US), ADSE_OK);
    for (k = 0; k < 2 * WIN_PUSHES; ++k) adse_energy_push(&e, ADSE_R(1e4), DT_US);
    for (k = 0; k < 1800000L; ++k) adse_energy_push(&e, c, DT_US);
    printf("[ measure  ] E after 1 h = %.9g (relative error %.2g)\n", (double)adse_energy_value(&e),
           fabs((double)adse_energy_value(&e) / (double)c - 1.0));
    ADSE_ASSERT_REL(adse_energy_value(&e), c, ADSE_TEST_TOL(1e-5, 1e-13));
}

static void test_bad_input_asserts(void **state)
{
    adse_energy_t e;
    (void)state;
    assert_int_equal(adse_energy_init(&e, T_US), ADSE_OK);
    expect_assert_failure(adse_energy_push(&e, (adse_real_t)NAN, DT_US));
    expect_assert_failure(adse_energy_push(&e, ADSE_R(-1.0), DT_US));
    expect_assert_failure(adse_energy_push(&e, ADSE_R(1.0), 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init),
        cmocka_unit_test(test_constant),
        cmocka_unit_test(test_window_definition),
        cmocka_unit_test(test_step_leaves_after_T),
        cmocka_unit_test(test_straddling_pushes),
        cmocka_unit_test(test_no_drift_over_an_hour),
        cmocka_unit_test(test_bad_input_asserts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
