/*
 * test_agent_frames.c - messages that carry only some of the sender's items
 * (adse/msg.h cons_absent / ADSE_MSG_PARTIAL; adse/agent.h, 'Frames'):
 *  - an item a message does not carry is kept, one message older each time
 *    (its lag), and a whole message drops a back bearing it does not carry;
 *  - a sender's new run (a reboot) drops what was held;
 *  - two frames of one sender in one batch merge into the newer one;
 *  - a consensus state older than the age bound warns (ADSE_W_STALE) even
 *    when the pose is fresh, and one older than max_msg_age_us is not used;
 *  - adse_agent_held_t_us and adse_agent_cons_channels;
 *  - validation of the two fields.
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "adse/agent.h"
#include "adse_test.h"
#include "agent_fixture.h"

#define N_AG 5
#define T_US 1000000
#define ALL ((uint8_t)((1u << ADSE_CONS_CHANNELS) - 1u))

/* Agent 0 with neighbours 1, 2, 3 (all reciprocal). */
static void setup_agent(adse_agent_t *a, adse_params_t *prm) { adse_fixture_agent0(a, prm, N_AG); }

/* From agent 1 at t_us: a bearing of agent 0 and the channel states cons[c] = (c + 1, 0.1 c). */
static adse_msg_t whole_from_1(int64_t t_us)
{
    adse_msg_t m;
    int c;
    memset(&m, 0, sizeof m);
    m.sender = 1u;
    m.t_us = t_us;
    m.pose.p = adse_v3(ADSE_R(1.0), ADSE_R(1.0), ADSE_R(1.0));
    m.n_bearings = 1u;
    m.bearing_id[0] = 0u;
    m.bearing[0] = adse_v3(ADSE_R(-0.6), ADSE_R(-0.8), ADSE_R(0.0));
    m.bearing_rate[0] = adse_v3(ADSE_R(0.08), ADSE_R(-0.06), ADSE_R(0.0));
    m.chi_hat[0] = ADSE_R(0.5);
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        m.cons[c].x = (adse_real_t)(c + 1);
        m.cons[c].z = ADSE_R(0.1) * (adse_real_t)c;
    }
    return m;
}

/* The same sender's frame at t_us carrying no item (only its pose). */
static adse_msg_t bare_from_1(int64_t t_us)
{
    adse_msg_t m = whole_from_1(t_us);
    m.n_bearings = 0u;
    memset(m.cons, 0, sizeof m.cons);
    m.cons_absent = ALL;
    m.flags = ADSE_MSG_PARTIAL;
    return m;
}

static adse_status_t take(adse_agent_t *a, const adse_params_t *prm, const adse_msg_t *m, int64_t now_us)
{
    adse_agent_input_t in;
    adse_agent_output_t out;
    memset(&in, 0, sizeof in);
    in.t_us = now_us;
    if (m != NULL) assert_int_equal(adse_agent_offer_msg(a, prm, &in, m, now_us), ADSE_OK);
    return adse_agent_step(a, prm, &in, &out);
}

static void test_items_kept_and_aged(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_msg_t m;
    const adse_nbr_msg_t *h;
    (void)state;
    setup_agent(&a, &prm);
    h = &a.nbr[0].msg;
    m = whole_from_1(T_US - 2000);
    assert_true(take(&a, &prm, &m, T_US) >= 0);
    assert_true(h->has_back && h->back_lag_us == 0u && h->cons_lag_us[3] == 0u);
    m = bare_from_1(T_US);
    assert_true(take(&a, &prm, &m, T_US + 2000) >= 0);
    assert_true(h->has_back && h->back_lag_us == 2000u);
    assert_true(h->chi_back == ADSE_R(0.5) && h->beta_back.x == ADSE_R(-0.6));
    assert_true(h->cons_lag_us[3] == 2000u && h->cons[3].x == ADSE_R(4.0));
    m = bare_from_1(T_US + 3000); /* lags add up */
    m.cons_absent = (uint8_t)(ALL & ~(1u << 3));
    m.cons[3].x = ADSE_R(7.0);
    assert_true(take(&a, &prm, &m, T_US + 4000) >= 0);
    assert_true(h->back_lag_us == 5000u && h->cons_lag_us[2] == 5000u);
    assert_true(h->cons_lag_us[3] == 0u && h->cons[3].x == ADSE_R(7.0));
    /* a whole list without us: not seen (the PARTIAL flag is what keeps it) */
    m = bare_from_1(T_US + 5000);
    m.flags = 0u;
    assert_true(take(&a, &prm, &m, T_US + 6000) >= 0);
    assert_true(!h->has_back && h->back_lag_us == ADSE_LAG_NEVER && h->chi_back == ADSE_R(0.0));
}

static void test_reboot_drops_items(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_msg_t m;
    int64_t now = T_US;
    const adse_nbr_msg_t *h;
    (void)state;
    setup_agent(&a, &prm);
    h = &a.nbr[0].msg;
    m = whole_from_1(7000000);
    assert_true(take(&a, &prm, &m, now) >= 0);
    for (now += prm.max_dt_us / 2; now <= T_US + prm.max_msg_age_us; now += prm.max_dt_us / 2)
        assert_true(take(&a, &prm, NULL, now) >= 0);
    m = bare_from_1(500); /* its clock restarted: a new run */
    assert_true(take(&a, &prm, &m, now) >= 0);
    assert_true(h->t_us == 500 && !h->has_back && h->back_lag_us == ADSE_LAG_NEVER);
    assert_true(h->cons_lag_us[0] == ADSE_LAG_NEVER && h->cons[0].x == ADSE_R(0.0));
}

static void test_batch_merges_frames(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_msg_t older, newer;
    (void)state;
    setup_agent(&a, &prm);
    older = whole_from_1(T_US - 4000);
    older.cons_absent = (uint8_t)(ALL & ~1u); /* channel 0 and the bearing */
    older.flags = ADSE_MSG_PARTIAL;
    newer = bare_from_1(T_US - 2000);
    newer.cons_absent = (uint8_t)(ALL & ~2u); /* channel 1 only */
    newer.cons[1].x = ADSE_R(9.0);
    memset(&in, 0, sizeof in);
    in.t_us = T_US;
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &newer, T_US), ADSE_OK);
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &older, T_US), ADSE_E_DUPLICATE);
    assert_int_equal(in.n_msgs, 1);
    assert_true(in.msg[0].t_us == T_US - 2000);
    assert_int_equal(in.msg[0].cons_absent, ALL & ~3u);
    assert_true(in.msg[0].cons[0].x == ADSE_R(1.0) && in.msg[0].cons[1].x == ADSE_R(9.0));
    assert_int_equal(in.msg[0].n_bearings, 1);
    assert_int_equal(in.msg[0].bearing_id[0], 0);
    /* the other arrival order gives the same message */
    {
        adse_agent_input_t in2;
        memset(&in2, 0, sizeof in2);
        in2.t_us = T_US;
        assert_int_equal(adse_agent_offer_msg(&a, &prm, &in2, &older, T_US), ADSE_OK);
        assert_int_equal(adse_agent_offer_msg(&a, &prm, &in2, &newer, T_US), ADSE_E_DUPLICATE);
        assert_memory_equal(&in2.msg[0], &in.msg[0], sizeof in.msg[0]);
    }
}

/* The channels' ages: a fresh pose with a channel state older than the
 * consensus's bound warns; past max_msg_age_us that state is left out (no
 * warning from it). */
static void test_channel_age(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_msg_t m;
    adse_status_t st;
    int64_t now = T_US, age;
    (void)state;
    setup_agent(&a, &prm);
    m = whole_from_1(now - prm.tick_us);
    assert_true(take(&a, &prm, &m, now) >= 0);
    /* the offset is learnt from that first message: every message is link_latency_us old, and
     * a channel state that many plus its lag */
    age = prm.link_latency_us;
    assert_true(age <= (int64_t)a.cons_hold_max * prm.tick_us);
    /* every tick a frame with the pose only: the pose stays as old, the channels age */
    while (age + prm.tick_us <= prm.max_msg_age_us) {
        now += prm.tick_us;
        age += prm.tick_us;
        m = bare_from_1(now - prm.tick_us);
        st = take(&a, &prm, &m, now);
        if (age <= (int64_t)a.cons_hold_max * prm.tick_us)
            assert_true(st >= 0 && st != ADSE_W_STALE);
        else
            assert_int_equal(st, ADSE_W_STALE);
    }
    assert_true(a.counters.n_stale > 0u);
    now += prm.tick_us; /* every channel state older than max_msg_age_us: left out */
    m = bare_from_1(now - prm.tick_us);
    st = take(&a, &prm, &m, now);
    assert_true(st >= 0 && st != ADSE_W_STALE);
}

static void test_accessors(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_msg_t m;
    (void)state;
    setup_agent(&a, &prm);
    assert_true(adse_agent_held_t_us(&a, 1u) == 0 && adse_agent_held_t_us(&a, 4u) == 0);
    m = whole_from_1(T_US - 2000);
    assert_true(take(&a, &prm, &m, T_US) >= 0);
    assert_true(adse_agent_held_t_us(&a, 1u) == T_US - 2000);
    assert_true(adse_agent_held_t_us(&a, 2u) == 0);
    prm.motion = ADSE_MOTION_ACTIVE;
    assert_int_equal(adse_agent_cons_channels(&prm), 1);
    prm.motion = ADSE_MOTION_RANDOM;
    assert_int_equal(adse_agent_cons_channels(&prm), 1);
    prm.motion = ADSE_MOTION_FORMATION_ACTIVE;
    assert_int_equal(adse_agent_cons_channels(&prm), ALL);
}

static void test_validation(void **state)
{
    adse_msg_t m = whole_from_1(T_US);
    (void)state;
    assert_int_equal(adse_msg_validate(&m, N_AG, ADSE_R(1e-3)), ADSE_OK);
    m.cons_absent = ALL;
    m.flags = ADSE_MSG_PARTIAL;
    assert_int_equal(adse_msg_validate(&m, N_AG, ADSE_R(1e-3)), ADSE_OK);
    m.cons_absent = (uint8_t)(1u << ADSE_CONS_CHANNELS);
    assert_int_equal(adse_msg_validate(&m, N_AG, ADSE_R(1e-3)), ADSE_E_MSG_FIELD);
    m.cons_absent = 0u;
    m.flags = 2u;
    assert_int_equal(adse_msg_validate(&m, N_AG, ADSE_R(1e-3)), ADSE_E_MSG_FIELD);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_items_kept_and_aged), cmocka_unit_test(test_reboot_drops_items),
        cmocka_unit_test(test_batch_merges_frames), cmocka_unit_test(test_channel_age),
        cmocka_unit_test(test_accessors),           cmocka_unit_test(test_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
