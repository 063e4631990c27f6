/* test_msg.c - adse_msg_validate: every documented rejection, one field at a time. */
#include "adse_test.h"

#include <string.h>

#include "adse/msg.h"

#define N_AGENTS 6
#define NORM_TOL ADSE_R(1e-3)

/*
 * A valid message from agent 2 of 6, bearings of 0, 1 and 4 (unit, in
 * general directions), one owned chi_hat > 0 and two 0 (not estimated),
 * finite non-zero values everywhere else.
 */
static adse_msg_t valid_msg(void)
{
    static const uint8_t ids[3] = {0u, 1u, 4u};
    adse_test_rng_t rng;
    adse_msg_t m;
    int k, c;
    rng.s = 11u; /* fixed: this is a fixture, not a property */
    memset(&m, 0, sizeof m);
    m.sender = 2u;
    m.seq = 17u;
    m.t_us = INT64_C(1234000);
    m.pose.p = adse_v3(ADSE_R(1.5), ADSE_R(-0.5), ADSE_R(2.0));
    m.pose.psi = ADSE_R(0.7);
    m.p_dot = adse_v3(ADSE_R(0.1), ADSE_R(0.2), ADSE_R(-0.3));
    m.psi_dot = ADSE_R(-0.05);
    m.u_b = adse_v3(ADSE_R(0.5), ADSE_R(-0.4), ADSE_R(0.2));
    m.w = ADSE_R(0.1);
    m.n_bearings = 3u;
    for (k = 0; k < 3; ++k) {
        m.bearing_id[k] = ids[k];
        m.bearing[k] = adse_test_rng_unit(&rng);
        m.bearing_rate[k] = adse_v3_scale(adse_test_rng_unit(&rng), ADSE_R(0.3));
        m.chi_hat[k] = k == 0 ? ADSE_R(0.4) : ADSE_R(0.0);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        m.cons[c].x = ADSE_R(0.25) * (adse_real_t)(c + 1);
        m.cons[c].z = ADSE_R(-0.125) * (adse_real_t)(c + 1);
    }
    return m;
}

static void test_valid_passes(void **state)
{
    adse_msg_t m = valid_msg(), full;
    int k;
    (void)state;
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);

    /* boundaries that are valid: no bearings; the largest sender; a full
     * bearing list; chi_hat exactly 0; |bearing| inside the tolerance */
    m.n_bearings = 0u;
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);
    m = valid_msg();
    m.sender = (uint8_t)(N_AGENTS - 1);
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);

    full = valid_msg();
    /* every bearing slot used, in a team of ADSE_MAX_NEIGHBORS + 1 */
    full.sender = (adse_id_t)ADSE_MAX_NEIGHBORS;
    full.n_bearings = ADSE_MAX_NEIGHBORS;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        full.bearing_id[k] = (adse_id_t)k;
        full.bearing[k] = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
        full.bearing_rate[k] = adse_v3_zero();
        full.chi_hat[k] = ADSE_R(0.0);
    }
    assert_int_equal(adse_msg_validate(&full, ADSE_MAX_NEIGHBORS + 1, NORM_TOL), ADSE_OK);

    m = valid_msg();
    m.bearing[1] = adse_v3_scale(m.bearing[1], ADSE_R(1.0) + ADSE_R(0.5) * NORM_TOL);
    m.bearing[2] = adse_v3_scale(m.bearing[2], ADSE_R(1.0) - ADSE_R(0.5) * NORM_TOL);
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);
}

/* ---------------------------------------------------------------- ADSE_E_MSG_FIELD */

typedef struct {
    const char *name;
    void (*mutate)(adse_msg_t *m);
} field_case_t;

static void mut_sender_eq_n(adse_msg_t *m) { m->sender = (uint8_t)N_AGENTS; }
static void mut_sender_255(adse_msg_t *m) { m->sender = 255u; }
static void mut_nb_over(adse_msg_t *m) { m->n_bearings = (uint8_t)(ADSE_MAX_NEIGHBORS + 1); }
static void mut_nb_255(adse_msg_t *m) { m->n_bearings = 255u; }
static void mut_id_eq_n(adse_msg_t *m) { m->bearing_id[1] = (uint8_t)N_AGENTS; }
static void mut_id_255(adse_msg_t *m) { m->bearing_id[2] = 255u; }
static void mut_id_sender(adse_msg_t *m) { m->bearing_id[1] = m->sender; }
static void mut_id_repeat(adse_msg_t *m) { m->bearing_id[2] = m->bearing_id[0]; }
static void mut_chi_neg(adse_msg_t *m) { m->chi_hat[1] = ADSE_R(-1e-6); }
static void mut_chi_neg_owned(adse_msg_t *m) { m->chi_hat[0] = -m->chi_hat[0]; }

static void test_field_rejected(void **state)
{
    static const field_case_t cases[] = {
        {"sender == n_agents", mut_sender_eq_n},          {"sender 255", mut_sender_255},
        {"n_bearings > ADSE_MAX_NEIGHBORS", mut_nb_over}, {"n_bearings 255", mut_nb_255},
        {"bearing id == n_agents", mut_id_eq_n},          {"bearing id 255", mut_id_255},
        {"bearing id == sender", mut_id_sender},          {"bearing id repeated", mut_id_repeat},
        {"chi_hat slightly negative", mut_chi_neg},       {"chi_hat negative (owned)", mut_chi_neg_owned},
    };
    size_t c;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        adse_msg_t m = valid_msg();
        adse_status_t st;
        cases[c].mutate(&m);
        st = adse_msg_validate(&m, N_AGENTS, NORM_TOL);
        if (st != ADSE_E_MSG_FIELD) fail_msg("%s: got %s, want ADSE_E_MSG_FIELD", cases[c].name, adse_status_str(st));
    }
}

/* ---------------------------------------------------------------- ADSE_E_MSG_NONFINITE */

/* Every float field of the message, by name (the used bearing slots only). */
static int float_fields(adse_msg_t *m, adse_real_t **ptr, const char **name, int max)
{
    static const char *const BN[3][7] = {
        {"bearing[0].x", "bearing[0].y", "bearing[0].z", "bearing_rate[0].x", "bearing_rate[0].y", "bearing_rate[0].z",
         "chi_hat[0]"},
        {"bearing[1].x", "bearing[1].y", "bearing[1].z", "bearing_rate[1].x", "bearing_rate[1].y", "bearing_rate[1].z",
         "chi_hat[1]"},
        {"bearing[2].x", "bearing[2].y", "bearing[2].z", "bearing_rate[2].x", "bearing_rate[2].y", "bearing_rate[2].z",
         "chi_hat[2]"},
    };
    static const char *const CN[ADSE_CONS_CHANNELS][2] = {
        {"cons[0].x", "cons[0].z"}, {"cons[1].x", "cons[1].z"}, {"cons[2].x", "cons[2].z"},
        {"cons[3].x", "cons[3].z"}, {"cons[4].x", "cons[4].z"}, {"cons[5].x", "cons[5].z"},
    };
    int n = 0, k, c;
#define ADD(p, s)                                                                                                      \
    do {                                                                                                               \
        assert_true(n < max);                                                                                          \
        ptr[n] = (p);                                                                                                  \
        name[n] = (s);                                                                                                 \
        ++n;                                                                                                           \
    } while (0)
    ADD(&m->pose.p.x, "pose.p.x");
    ADD(&m->pose.p.y, "pose.p.y");
    ADD(&m->pose.p.z, "pose.p.z");
    ADD(&m->pose.psi, "pose.psi");
    ADD(&m->p_dot.x, "p_dot.x");
    ADD(&m->p_dot.y, "p_dot.y");
    ADD(&m->p_dot.z, "p_dot.z");
    ADD(&m->psi_dot, "psi_dot");
    ADD(&m->u_b.x, "u_b.x");
    ADD(&m->u_b.y, "u_b.y");
    ADD(&m->u_b.z, "u_b.z");
    ADD(&m->w, "w");
    assert_int_equal(m->n_bearings, 3);
    for (k = 0; k < 3; ++k) {
        ADD(&m->bearing[k].x, BN[k][0]);
        ADD(&m->bearing[k].y, BN[k][1]);
        ADD(&m->bearing[k].z, BN[k][2]);
        ADD(&m->bearing_rate[k].x, BN[k][3]);
        ADD(&m->bearing_rate[k].y, BN[k][4]);
        ADD(&m->bearing_rate[k].z, BN[k][5]);
        ADD(&m->chi_hat[k], BN[k][6]);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        ADD(&m->cons[c].x, CN[c][0]);
        ADD(&m->cons[c].z, CN[c][1]);
    }
#undef ADD
    return n;
}

static void test_nonfinite_rejected(void **state)
{
    const adse_real_t bad[3] = {(adse_real_t)NAN, (adse_real_t)INFINITY, -(adse_real_t)INFINITY};
    static const char *const bad_name[3] = {"NaN", "+Inf", "-Inf"};
    adse_real_t *ptr[64];
    const char *name[64];
    int n_fields, f, v, n_checked = 0;
    (void)state;
    {
        adse_msg_t probe = valid_msg();
        n_fields = float_fields(&probe, ptr, name, 64);
    }
    assert_int_equal(n_fields, 12 + 3 * 7 + 2 * ADSE_CONS_CHANNELS);
    for (f = 0; f < n_fields; ++f) {
        for (v = 0; v < 3; ++v) {
            adse_msg_t m = valid_msg();
            adse_real_t *p[64];
            const char *nm[64];
            adse_status_t st;
            (void)float_fields(&m, p, nm, 64);
            *p[f] = bad[v];
            st = adse_msg_validate(&m, N_AGENTS, NORM_TOL);
            if (st != ADSE_E_MSG_NONFINITE) {
                fail_msg("%s = %s: got %s, want ADSE_E_MSG_NONFINITE", nm[f], bad_name[v], adse_status_str(st));
            }
            ++n_checked;
        }
    }
    printf("[ measure  ] %d non-finite field cases rejected\n", n_checked);
}

/* ---------------------------------------------------------------- ADSE_E_MSG_BEARING */

static void test_nonunit_bearing_rejected(void **state)
{
    /* 2 tol off unit either way, far off, and zero; each bearing slot */
    const adse_real_t scale[5] = {ADSE_R(1.0) + ADSE_R(2.0) * NORM_TOL, ADSE_R(1.0) - ADSE_R(2.0) * NORM_TOL,
                                  ADSE_R(1.01), ADSE_R(0.99), ADSE_R(0.0)};
    int k, s;
    (void)state;
    for (k = 0; k < 3; ++k) {
        for (s = 0; s < 5; ++s) {
            adse_msg_t m = valid_msg();
            adse_status_t st;
            m.bearing[k] = adse_v3_scale(m.bearing[k], scale[s]);
            st = adse_msg_validate(&m, N_AGENTS, NORM_TOL);
            if (st != ADSE_E_MSG_BEARING) {
                fail_msg("bearing[%d] scaled by %.6g: got %s, want ADSE_E_MSG_BEARING", k, (double)scale[s],
                         adse_status_str(st));
            }
        }
    }
}

/* The norm test is |b|^2 against (1 -+ tol)^2 (no sqrt): the boundary is still 1 +- tol. */
static void test_bearing_norm_boundary(void **state)
{
    const adse_real_t in[4] = {ADSE_R(1.0) + ADSE_R(0.98) * NORM_TOL, ADSE_R(1.0) - ADSE_R(0.98) * NORM_TOL,
                               ADSE_R(1.0) + ADSE_R(0.9) * NORM_TOL, ADSE_R(1.0) - ADSE_R(0.9) * NORM_TOL};
    const adse_real_t out[2] = {ADSE_R(1.0) + ADSE_R(1.02) * NORM_TOL, ADSE_R(1.0) - ADSE_R(1.02) * NORM_TOL};
    adse_msg_t m;
    int s;
    (void)state;
    for (s = 0; s < 4; ++s) {
        m = valid_msg();
        m.bearing[1] = adse_v3_scale(m.bearing[1], in[s]);
        assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);
    }
    for (s = 0; s < 2; ++s) {
        m = valid_msg();
        m.bearing[1] = adse_v3_scale(m.bearing[1], out[s]);
        assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_E_MSG_BEARING);
    }
    /* finite but so large that |b|^2 overflows: a norm error, not a non-finite one */
    m = valid_msg();
    m.bearing[0] = adse_v3(ADSE_R(1e30), ADSE_R(0.0), ADSE_R(0.0));
#if ADSE_REAL_DOUBLE
    m.bearing[0].x = 1e200;
#endif
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_E_MSG_BEARING);
}

/*
 * The one-pass finiteness test (sum of x * 0) must not mistake large finite
 * values for non-finite ones: every checked float at the largest finite value.
 * And a message with several defects gets the documented first status.
 */
static void test_large_finite_and_defect_order(void **state)
{
#if ADSE_REAL_DOUBLE
    const adse_real_t big = 1.7976931348623157e308;
#else
    const adse_real_t big = 3.40282347e38f;
#endif
    adse_real_t *ptr[64];
    const char *name[64];
    adse_msg_t m = valid_msg();
    int n, f;
    (void)state;
    n = float_fields(&m, ptr, name, 64);
    for (f = 0; f < n; ++f) {
        /* bearings must stay unit; chi_hat must stay >= 0 */
        if (name[f][0] == 'b' && name[f][7] == '[') continue;
        *ptr[f] = name[f][0] == 'c' && name[f][1] == 'h' ? big : (f % 2 ? big : -big);
    }
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);

    /* sender/count before finiteness; finiteness before bearing ids and norms */
    m = valid_msg();
    m.sender = (uint8_t)N_AGENTS;
    m.pose.p.x = (adse_real_t)NAN;
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_E_MSG_FIELD);
    m = valid_msg();
    m.bearing_id[0] = m.sender;
    m.bearing_rate[2].y = (adse_real_t)INFINITY;
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_E_MSG_NONFINITE);
    m = valid_msg();
    m.bearing[0] = adse_v3_scale(m.bearing[0], ADSE_R(2.0));
    m.chi_hat[2] = (adse_real_t)NAN;
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_E_MSG_NONFINITE);
    /* unused bearing slots are not read */
    m = valid_msg();
    m.bearing[5].x = (adse_real_t)NAN;
    m.chi_hat[4] = ADSE_R(-1.0);
    m.bearing_id[3] = 255u;
    assert_int_equal(adse_msg_validate(&m, N_AGENTS, NORM_TOL), ADSE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_passes),          cmocka_unit_test(test_field_rejected),
        cmocka_unit_test(test_nonfinite_rejected),    cmocka_unit_test(test_nonunit_bearing_rejected),
        cmocka_unit_test(test_bearing_norm_boundary), cmocka_unit_test(test_large_finite_and_defect_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
