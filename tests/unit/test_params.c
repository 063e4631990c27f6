/*
 * test_params.c - the one parameter table (adse/params.h):
 *  - every row's default is inside its own range, and the defaults pass the check;
 *  - every row, set just below its min and just above its max (and to NaN for
 *    REAL rows), is rejected, and adse_params_check_field names that row;
 *  - the cross-field conditions name the field to blame;
 *  - the rows of each leaf group cover its struct (a member without a row
 *    would leave bytes of the struct without a row);
 *  - keys and paths are unique, adse_param_find finds each, get/set round-trip;
 *  - the leaf defaults functions return the table's values.
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "adse/agent.h"
#include "adse_test.h"

#define ADSE_TEST_DEFAULT_AGE_US 100000 /* params.h: max_msg_age_us */

static adse_param_id_t id_at(int i) { return (adse_param_id_t)i; }

static size_t type_size(uint8_t type)
{
    switch ((adse_param_type_t)type) {
    case ADSE_PT_U8: return sizeof(uint8_t);
    case ADSE_PT_BOOL: return sizeof(bool);
    case ADSE_PT_MOTION: return sizeof(adse_motion_t);
    case ADSE_PT_INT: return sizeof(int);
    case ADSE_PT_I64: return sizeof(int64_t);
    case ADSE_PT_REAL:
    default: return sizeof(adse_real_t);
    }
}

static void test_defaults_in_range(void **state)
{
    adse_params_t p;
    adse_param_id_t bad = ADSE_PARAM_COUNT;
    int i;
    (void)state;
    memset(&p, 0xA5, sizeof p);
    adse_params_default(&p);
    assert_int_equal(adse_params_check_field(&p, &bad), ADSE_OK);
    assert_int_equal(bad, ADSE_PARAM_COUNT);
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
        const adse_param_info_t *r = adse_param_info(id_at(i));
        const double v = adse_param_get(&p, id_at(i));
        if (!(v >= (double)r->min && v <= (double)r->max)) {
            fail_msg("%s: default %g outside [%g, %g]", adse_param_desc(id_at(i))->key, v, (double)r->min,
                     (double)r->max);
        }
    }
}

/* A value just outside [min, max] for row r: one unit for integer rows, a relative step for REAL rows. */
static double outside(const adse_param_info_t *r, bool above)
{
    const double edge = above ? (double)r->max : (double)r->min;
    if (r->type != ADSE_PT_REAL) return above ? edge + 1.0 : edge - 1.0;
    if (edge == 0.0) return above ? 1e-3 : -1e-3;
    return above ? edge + fabs(edge) * 1e-3 : edge - fabs(edge) * 1e-3;
}

static void expect_rejected(const adse_params_t *p, adse_param_id_t want, const char *what)
{
    adse_param_id_t bad = ADSE_PARAM_COUNT;
    const adse_status_t st = adse_params_check_field(p, &bad);
    if (st != ADSE_E_PARAM || bad != want) {
        fail_msg("%s: got %s naming %s, want ADSE_E_PARAM naming %s", what, adse_status_str(st),
                 bad < ADSE_PARAM_COUNT ? adse_param_desc(bad)->key : "none", adse_param_desc(want)->key);
    }
}

static void test_each_row_range_checked(void **state)
{
    int i, side;
    (void)state;
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
        const adse_param_info_t *r = adse_param_info(id_at(i));
        for (side = 0; side < 2; ++side) {
            adse_params_t p;
            const double v = outside(r, side == 1);
            char what[96];
            /* a u8 / bool / enum row cannot hold every value outside its range */
            if (r->type == ADSE_PT_BOOL) continue;
            if ((r->type == ADSE_PT_U8 || r->type == ADSE_PT_MOTION) && (v < 0.0 || v > 255.0)) continue;
            adse_params_default(&p);
            adse_param_set(&p, id_at(i), v);
            snprintf(what, sizeof what, "%s = %g", adse_param_desc(id_at(i))->key, v);
            expect_rejected(&p, id_at(i), what);
        }
        if (r->type == ADSE_PT_REAL) {
            adse_params_t p;
            adse_params_default(&p);
            adse_param_set(&p, id_at(i), NAN);
            expect_rejected(&p, id_at(i), adse_param_desc(id_at(i))->key);
        }
    }
}

static void test_cross_field_named(void **state)
{
    adse_params_t p;
    (void)state;
    adse_params_default(&p);
    p.max_dt_us = p.tick_us - 1;
    expect_rejected(&p, ADSE_PARAM_top_max_dt_us, "max_dt_us < tick_us");
    adse_params_default(&p);
    p.E_hi = p.E_lo;
    expect_rejected(&p, ADSE_PARAM_top_E_hi, "E_hi == E_lo");
    adse_params_default(&p);
    p.sfm.chi_max = p.sfm.chi_min;
    expect_rejected(&p, ADSE_PARAM_sfm_chi_max, "chi_max == chi_min");
    adse_params_default(&p);
    p.energy_window_us = 1000001;
    expect_rejected(&p, ADSE_PARAM_top_energy_window_us, "window not a multiple of the blocks");
    adse_params_default(&p);
    p.cons.k_i = ADSE_R(1000.0); /* inside the row's range, Euler-unstable at 2 ms */
    expect_rejected(&p, ADSE_PARAM_cons_k_i, "consensus unstable at 2 ms");
    adse_params_default(&p);
    p.nullspace.w0 = p.nullspace.w_max * ADSE_R(2.0);
    expect_rejected(&p, ADSE_PARAM_nullspace_w0, "|w0| > w_max");
    adse_params_default(&p);
    p.nullspace.k_w = ADSE_R(25.0); /* k_w max_dt = 2.5: (15)'s Euler unstable at the longest tick */
    expect_rejected(&p, ADSE_PARAM_nullspace_k_w, "k_w max_dt >= 2");
    /* issue 16: accepted values that failed mid-run (host_sim paper-1 exit 1 from h = 1200 at 2 ms;
     * every input rejected at max_speed_mps 0.1, max_rate_rad_s 0.1) */
    adse_params_default(&p);
    p.sfm.h = ADSE_R(1000.0); /* h dt = 2: (8)'s Euler marginal at 2 ms */
    expect_rejected(&p, ADSE_PARAM_sfm_h, "h tick >= 2");
    p.tick_us = 1000; /* h dt = 1 */
    assert_int_equal(adse_params_check(&p), ADSE_OK);
    adse_params_default(&p);
    p.max_speed_mps = ADSE_R(3.9); /* below 2 u_F_max = 4 */
    expect_rejected(&p, ADSE_PARAM_top_max_speed_mps, "max_speed_mps < 2 u_F_max");
    adse_params_default(&p);
    p.active.nu_star = ADSE_R(100.0); /* commands |u| = sqrt(200) = 14.1 m/s */
    p.max_speed_mps = ADSE_R(28.0);
    expect_rejected(&p, ADSE_PARAM_top_max_speed_mps, "max_speed_mps < 2 sqrt(2 nu_star)");
    p.max_speed_mps = ADSE_R(28.5);
    assert_int_equal(adse_params_check(&p), ADSE_OK);
    adse_params_default(&p);
    p.nullspace.w_max = ADSE_R(1.0);
    p.max_rate_rad_s = ADSE_R(2.9);
    expect_rejected(&p, ADSE_PARAM_top_max_rate_rad_s, "max_rate_rad_s < 3 w_max");
    /* the field-of-view yaw law commands up to k_yaw_fov camera_fov: 3 (0.6 + 10 x 1.5) = 46.8 */
    adse_params_default(&p);
    p.camera_fov_rad = ADSE_R(1.5);
    p.k_yaw_fov = ADSE_R(10.0);
    p.max_rate_rad_s = ADSE_R(46.0);
    expect_rejected(&p, ADSE_PARAM_top_max_rate_rad_s, "max_rate_rad_s < 3 (w_max + k_yaw_fov fov)");
    p.max_rate_rad_s = ADSE_R(47.0);
    assert_int_equal(adse_params_check(&p), ADSE_OK);
}

/* Bytes of the leaf struct at prefix covered by rows (each byte at most once). */
static size_t covered(const char *prefix, size_t base, size_t size)
{
    unsigned char mark[64];
    size_t n = 0, b;
    int i;
    assert_true(size <= sizeof mark);
    memset(mark, 0, sizeof mark);
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
        const adse_param_info_t *r = adse_param_info(id_at(i));
        if (strncmp(adse_param_desc(id_at(i))->path, prefix, strlen(prefix)) != 0) continue;
        assert_true(r->offset >= base && r->offset + type_size(r->type) <= base + size);
        for (b = 0; b < type_size(r->type); ++b) {
            assert_int_equal(mark[r->offset - base + b], 0);
            mark[r->offset - base + b] = 1;
        }
    }
    for (b = 0; b < size; ++b) n += mark[b];
    return n;
}

/* Every member of a leaf struct has a row: the rows cover the struct up to its tail padding. */
#define ASSERT_COVERED(prefix, member, T)                                                                              \
    do {                                                                                                               \
        const size_t c = covered(prefix, offsetof(adse_params_t, member), sizeof(T));                                  \
        if (!(c <= sizeof(T) && sizeof(T) - c < sizeof(adse_real_t)))                                                  \
            fail_msg("%s: rows cover %zu of %zu bytes (a member without a row?)", prefix, c, sizeof(T));               \
    } while (0)

static void test_leaf_structs_covered(void **state)
{
    (void)state;
    ASSERT_COVERED("loc.", loc, adse_loc_params_t);
    ASSERT_COVERED("sfm.", sfm, adse_sfm_params_t);
    ASSERT_COVERED("active.", active, adse_active_params_t);
    ASSERT_COVERED("cons.", cons, adse_consensus_params_t);
    ASSERT_COVERED("cons_outer.", cons_outer, adse_consensus_params_t);
    ASSERT_COVERED("nullspace.", nullspace, adse_nullspace_params_t);
}

static void test_keys_unique_find_get_set(void **state)
{
    adse_params_t p;
    int i, j;
    (void)state;
    adse_params_default(&p);
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
        const adse_param_desc_t *d = adse_param_desc(id_at(i));
        const adse_param_info_t *r = adse_param_info(id_at(i));
        double v;
        assert_true(strlen(d->key) > 0 && strlen(d->unit) > 0 && strlen(d->doc) > 0);
        for (j = 0; j < i; ++j) {
            assert_string_not_equal(d->key, adse_param_desc(id_at(j))->key);
            assert_string_not_equal(d->path, adse_param_desc(id_at(j))->path);
        }
        assert_int_equal(adse_param_find(d->key), id_at(i));
        /* a value inside the range survives set/get exactly (integers; REAL rows: to the real type) */
        v = r->type == ADSE_PT_REAL ? (double)(adse_real_t)(0.5 * ((double)r->min + (double)r->max))
                                    : floor(0.5 * ((double)r->min + (double)r->max));
        adse_param_set(&p, id_at(i), v);
        assert_true(adse_param_get(&p, id_at(i)) == v);
    }
    assert_int_equal(adse_param_find("no_such_key"), ADSE_PARAM_COUNT);
}

static void test_leaf_defaults_from_table(void **state)
{
    adse_params_t p;
    adse_loc_params_t loc = adse_loc_params_paper();
    adse_sfm_params_t sfm = adse_sfm_params_paper();
    adse_active_params_t act = adse_active_params_paper();
    adse_consensus_params_t cons = adse_consensus_params_paper(), outer = adse_consensus_outer_params_paper();
    adse_nullspace_params_t ns = adse_nullspace_params_paper();
    (void)state;
    adse_params_default(&p);
    assert_memory_equal(&loc, &p.loc, sizeof loc);
    assert_memory_equal(&sfm, &p.sfm, sizeof sfm);
    assert_memory_equal(&act, &p.active, sizeof act);
    assert_memory_equal(&cons, &p.cons, sizeof cons);
    assert_memory_equal(&outer, &p.cons_outer, sizeof outer);
    assert_memory_equal(&ns, &p.nullspace, sizeof ns);
    /* the paper's values (Sect. V) */
    ADSE_ASSERT_NEAR(loc.k_L, ADSE_R(100.0), 0.0);
    ADSE_ASSERT_NEAR(sfm.alpha, ADSE_R(10.0), 0.0);
    ADSE_ASSERT_NEAR(act.nu_star, ADSE_R(0.25), 0.0);
    ADSE_ASSERT_NEAR(ns.gamma, ADSE_R(0.05), 0.0);
    assert_int_equal(adse_loc_params_check(&loc), ADSE_OK);
    assert_int_equal(adse_sfm_params_check(&sfm), ADSE_OK);
    assert_int_equal(adse_active_params_check(&act), ADSE_OK);
    assert_int_equal(adse_nullspace_params_check(&ns), ADSE_OK);
}

/* Whatever passes adse_params_check passes the leaf modules' own checks: the
 * table's ranges plus the cross-field conditions cover them (seeded random
 * in-range values, one row at a time and all rows at once). */
static void test_check_implies_leaf_checks(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_params", 0x9A8A5ull);
    int trial, i, n_ok = 0;
    (void)state;
    for (trial = 0; trial < 4000; ++trial) {
        adse_params_t p;
        adse_params_default(&p);
        for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
            const adse_param_info_t *r = adse_param_info(id_at(i));
            double v;
            if (trial % 2 == 0 && i != trial / 2 % ADSE_PARAM_COUNT) continue;
            v = adse_test_rng_range(&rng, (double)r->min, (double)r->max);
            if (r->type != ADSE_PT_REAL) v = floor(v);
            adse_param_set(&p, id_at(i), v);
        }
        if (adse_params_check(&p) != ADSE_OK) continue;
        n_ok++;
        assert_int_equal(adse_loc_params_check(&p.loc), ADSE_OK);
        assert_int_equal(adse_sfm_params_check(&p.sfm), ADSE_OK);
        assert_int_equal(adse_active_params_check(&p.active), ADSE_OK);
        assert_int_equal(adse_nullspace_params_check(&p.nullspace), ADSE_OK);
    }
    /* enough accepted sets for the property to mean something */
    assert_true(n_ok > 1000);
}

/* adse_params_cons_hold_max: the largest K with every hold 1..K accepted by
 * the held-state check for both gain sets (and the lambda^p channel's gains
 * at gamma times and divided by n_agents: adse/consensus.h, 'Log channel'),
 * against a scan written here; at the top (max_msg_age_us in ticks) when
 * every hold passes; 0 for bad params. */
static adse_real_t substepped_gain(adse_real_t gamma, adse_real_t dt, adse_real_t q)
{
    const double x = (double)(gamma * dt * q);
    const int n = x > 1.0 ? (int)ceil(x) : 1; /* the least n with x / n <= 1 */
    return (adse_real_t)((1.0 - pow(1.0 - x / n, n)) / (double)dt);
}

static int holds_ok(const adse_params_t *p, int k)
{
    const adse_real_t dt = (adse_real_t)p->tick_us * ADSE_R(1e-6);
    /* the largest degree in a team of n_agents, at most the build's maximum */
    const int deg = p->n_agents - 1 < ADSE_MAX_NEIGHBORS ? p->n_agents - 1 : ADSE_MAX_NEIGHBORS;
    /* the lambda^p channel's ends (adse/consensus.h, 'Team size'): n sub-steps of slope
     * gamma dt q / n, the per-tick slope 1 - (1 - gamma dt q / n)^n, at q = N and 1 / N */
    adse_consensus_params_t hi = p->cons, lo = p->cons;
    hi.gamma = substepped_gain(p->cons.gamma, dt, (adse_real_t)p->n_agents);
    lo.gamma = substepped_gain(p->cons.gamma, dt, ADSE_R(1.0) / (adse_real_t)p->n_agents);
    return adse_consensus_hold_check(&p->cons, dt, k, deg) == ADSE_OK &&
           adse_consensus_hold_check(&hi, dt, k, deg) == ADSE_OK &&
           adse_consensus_hold_check(&lo, dt, k, deg) == ADSE_OK &&
           adse_consensus_hold_check(&p->cons_outer, dt, k, deg) == ADSE_OK;
}

static void test_cons_hold_max(void **state)
{
    static const double ki[] = {10.0, 5.0, 2.5};
    adse_params_t p;
    size_t c;
    int k, m;
    (void)state;
    for (c = 0; c < sizeof ki / sizeof ki[0]; ++c) {
        const int top = (int)(ADSE_TEST_DEFAULT_AGE_US / 2000);
        adse_params_default(&p);
        assert_int_equal(p.max_msg_age_us, ADSE_TEST_DEFAULT_AGE_US);
        p.cons.k_i = p.cons_outer.k_i = (adse_real_t)ki[c];
        m = adse_params_cons_hold_max(&p);
        assert_true(m >= 1 && m <= top);
        for (k = 2; k <= m; ++k) assert_true(holds_ok(&p, k));
        if (m < top) assert_false(holds_ok(&p, m + 1));
        print_message("consensus_k_i %g: stable up to %d ticks of age\n", ki[c], m);
    }
    /* measured: 5 ticks at the defaults (6 agents: degree 5; 4 when the bound was
     * the build's ADSE_MAX_NEIGHBORS = 6), 23 at k_i 5, all 50 at 2.5 */
    adse_params_default(&p);
    assert_int_equal(adse_params_cons_hold_max(&p), 5);
    p.cons.k_i = p.cons_outer.k_i = ADSE_R(2.5);
    assert_int_equal(adse_params_cons_hold_max(&p), 50);
    p.tick_us = 0;
    assert_int_equal(adse_params_cons_hold_max(&p), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_in_range),         cmocka_unit_test(test_each_row_range_checked),
        cmocka_unit_test(test_cross_field_named),         cmocka_unit_test(test_leaf_structs_covered),
        cmocka_unit_test(test_keys_unique_find_get_set),  cmocka_unit_test(test_leaf_defaults_from_table),
        cmocka_unit_test(test_check_implies_leaf_checks), cmocka_unit_test(test_cons_hold_max),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
