/*
 * test_agent_rx.c - adse_agent_offer_msg, the intake rule every adapter uses:
 *  - a batch keeps one message per sender, the newest, whatever the arrival
 *    order (checked against a brute-force model over random arrival orders);
 *  - a duplicate is reported as ADSE_E_DUPLICATE, a rejected message with
 *    adse_agent_check_msg's status, and neither changes anything else;
 *  - decoding in place into in->msg[n_msgs] copies nothing and takes the slot;
 *  - the batch it builds is one adse_agent_step accepts.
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

/* Agent 0 with neighbours 1, 2, 3 (all reciprocal). */
static void setup_agent(adse_agent_t *a, adse_params_t *prm) { adse_fixture_agent0(a, prm, N_AG); }

static adse_msg_t msg_from(uint8_t sender, int64_t t_us)
{
    adse_msg_t m;
    memset(&m, 0, sizeof m);
    m.sender = sender;
    m.t_us = t_us;
    m.seq = (uint32_t)t_us;
    m.pose.p = adse_v3(ADSE_R(1.0), (adse_real_t)sender, ADSE_R(1.0));
    return m;
}

static void empty_input(adse_agent_input_t *in)
{
    memset(in, 0, sizeof *in);
    in->t_us = T_US;
}

static void test_keeps_newest_per_sender(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_agent_rx", 0x0FFE5ull);
    adse_params_t prm;
    adse_agent_t a;
    int trial;
    (void)state;
    setup_agent(&a, &prm);
    for (trial = 0; trial < 200; ++trial) {
        adse_agent_input_t in;
        adse_msg_t arrivals[8];
        int64_t newest[N_AG] = {0};
        int n = 2 + (int)(adse_test_rng_u64(&rng) % 7u), k, n_ok = 0, n_dup = 0, senders = 0;
        empty_input(&in);
        for (k = 0; k < n; ++k) {
            const uint8_t s = (uint8_t)(1u + adse_test_rng_u64(&rng) % 3u);
            const int64_t t = T_US - 2000 * (int64_t)(1u + adse_test_rng_u64(&rng) % 20u);
            arrivals[k] = msg_from(s, t);
        }
        for (k = 0; k < n; ++k) {
            const adse_status_t st = adse_agent_offer_msg(&a, &prm, &in, &arrivals[k], T_US);
            const adse_id_t s = arrivals[k].sender;
            if (newest[s] == 0) {
                assert_int_equal(st, ADSE_OK);
                n_ok++;
                senders++;
            } else {
                assert_int_equal(st, ADSE_E_DUPLICATE);
                n_dup++;
            }
            if (arrivals[k].t_us > newest[s]) newest[s] = arrivals[k].t_us;
        }
        assert_int_equal(in.n_msgs, senders);
        assert_int_equal(n_ok + n_dup, n);
        for (k = 0; k < (int)in.n_msgs; ++k) assert_true(in.msg[k].t_us == newest[in.msg[k].sender]);
        /* the batch is one the step accepts */
        {
            adse_agent_t copy = a;
            adse_agent_output_t out;
            assert_true(adse_agent_step(&copy, &prm, &in, &out) >= 0);
        }
    }
}

static void test_rejects_leave_batch_unchanged(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in, before;
    adse_msg_t m;
    (void)state;
    setup_agent(&a, &prm);
    empty_input(&in);
    m = msg_from(1u, T_US - 2000);
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_OK);
    before = in;
    m = msg_from(4u, T_US - 2000); /* a team member, not a neighbour */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_UNKNOWN_ID);
    m = msg_from(2u, INT64_C(1) << 62); /* beyond the time range */
    m.t_us += 1;
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_MSG_STALE);
    m = msg_from(2u, T_US - 2000);
    m.pose.p.x = (adse_real_t)NAN;
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_MSG_NONFINITE);
    m = msg_from(1u, T_US - 4000); /* older than the one in the batch: dropped */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_DUPLICATE);
    assert_memory_equal(&in, &before, sizeof in);
}

static void test_decode_in_place(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    (void)state;
    setup_agent(&a, &prm);
    empty_input(&in);
    in.msg[0] = msg_from(3u, T_US - 2000); /* "decoded" into the next free slot */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &in.msg[0], T_US), ADSE_OK);
    assert_int_equal(in.n_msgs, 1);
    in.msg[1] = msg_from(3u, T_US - 1000); /* a newer one of the same sender, in place */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &in.msg[1], T_US), ADSE_E_DUPLICATE);
    assert_int_equal(in.n_msgs, 1);
    assert_true(in.msg[0].t_us == T_US - 1000);
}

static void test_older_than_accepted_is_stale(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    adse_msg_t m;
    (void)state;
    setup_agent(&a, &prm);
    empty_input(&in);
    m = msg_from(2u, T_US - 2000);
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_OK);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    /* next tick: the same message again, and an older one, are stale */
    empty_input(&in);
    in.t_us = T_US + 2000;
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, in.t_us), ADSE_E_MSG_STALE);
    m.t_us -= 2000;
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, in.t_us), ADSE_E_MSG_STALE);
    assert_int_equal(in.n_msgs, 0);
}

/* Per-agent clocks (adse/agent.h, 'Clocks'): neighbour 1's clock runs 5 s ahead
 * of ours. Its messages are accepted, the offset estimate is the least
 * (receive - send) seen, and the age it gives is the link latency. */
static void test_clock_offset(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    const int64_t ahead = 5000000;
    int k;
    (void)state;
    setup_agent(&a, &prm);
    for (k = 0; k < 20; ++k) {
        const int64_t now = T_US + 2000 * k;
        /* sent a tick ago by its clock; every 5th one 2 ticks late on the link */
        const int64_t late = k % 5 == 4 ? 4000 : 2000;
        adse_msg_t m = msg_from(1u, now - late + ahead);
        empty_input(&in);
        in.t_us = now;
        if (k % 5 != 3) assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, now), ADSE_OK);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
        /* the least difference seen: 2000 - ahead; the late ones and the gaps do not
         * raise it beyond the drift bound (400 ppm of 4 ms: 2 us) */
        assert_true(a.nbr[0].off_us >= 2000 - ahead && a.nbr[0].off_us <= 2000 - ahead + 2);
    }
    assert_int_equal(a.counters.n_msgs_ignored, 0);
    /* a sender whose clock is behind ours by more than the age bound: as good */
    setup_agent(&a, &prm);
    empty_input(&in);
    {
        adse_msg_t m = msg_from(2u, 1000);
        assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_OK);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
        assert_true(a.nbr[1].off_us == T_US - 1000);
        assert_int_equal(a.counters.n_msgs_ignored, 0);
    }
}

/* A sender that reboots: its clock restarts near 0. Its messages are stale
 * while the held one is recent by our clock, accepted once it is older than
 * max_msg_age_us (the sender was silent through its reboot); the offset
 * estimate starts again. */
static void test_rebooted_sender(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    adse_msg_t m;
    (void)state;
    setup_agent(&a, &prm);
    empty_input(&in);
    m = msg_from(3u, 7000000);
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_OK);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    empty_input(&in); /* a silent tick between (ticks stay within max_dt_us) */
    in.t_us = T_US + prm.max_msg_age_us / 2;
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    m = msg_from(3u, 500);
    empty_input(&in);
    in.t_us = T_US + prm.max_msg_age_us; /* held message exactly max_msg_age_us old: still current */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, in.t_us), ADSE_E_MSG_STALE);
    in.t_us += 1;
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, in.t_us), ADSE_OK);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    assert_true(a.nbr[2].off_us == in.t_us - 500);
    assert_true(a.nbr[2].msg.t_us == 500);
}

/* Physical bounds (adse/params.h): a finite but impossible message or own velocity is rejected
 * with its status, nothing changed; at the bound it is accepted. */
static void test_physical_bounds(void **state)
{
    adse_params_t prm;
    adse_agent_t a, before;
    adse_agent_input_t in;
    adse_agent_output_t out;
    adse_msg_t m;
    (void)state;
    setup_agent(&a, &prm);
    empty_input(&in);
    m = msg_from(1u, T_US - 2000);
    m.u_b.x = ADSE_R(1e20); /* the fuzzer's find: 1e20 m/s passed validation */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_MSG_RANGE);
    m = msg_from(1u, T_US - 2000);
    m.pose.p.y = prm.max_pos_m * ADSE_R(2.0);
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_MSG_RANGE);
    m = msg_from(1u, T_US - 2000);
    m.cons[0].x = ADSE_R(1e35);
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_E_MSG_RANGE);
    m = msg_from(1u, T_US - 2000);
    m.u_b.z = prm.max_speed_mps; /* at the bound */
    assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, T_US), ADSE_OK);
    empty_input(&in);
    in.u_b.x = prm.max_speed_mps * ADSE_R(1.5);
    before = a;
    assert_int_equal(adse_agent_step(&a, &prm, &in, &out), ADSE_E_VEL_RANGE);
    assert_memory_equal(&a, &before, sizeof a);
    in.u_b.x = ADSE_R(0.0);
    in.w = -prm.max_rate_rad_s * ADSE_R(2.0);
    assert_int_equal(adse_agent_step(&a, &prm, &in, &out), ADSE_E_VEL_RANGE);
    in.w = prm.max_rate_rad_s;
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
}

/* Latency (adse/agent.h, 'Latency'): a message's p_dot / psi_dot carry its
 * sender's motion, Rz(psi_hat) u_b and w, not its total rate (which includes
 * the correction of (6): telemetry only), and a receiver extrapolates the
 * estimate over its age with them. Agent 0 takes one message from each
 * neighbour, 20 ms old, each with a back-bearing (an in edge of (6)). Receiver:
 * a pose moved by age d with a rate less d extrapolates to the same point (the
 * same step to rounding); the pose moved alone gives another step. Sender:
 * its own message carries Rz(psi_hat) u_b, w exactly, not tel.p_dot. */
static void step_with(adse_agent_t *a, const adse_params_t *prm, const adse_vec3_t dp, const adse_vec3_t shift,
                      adse_agent_output_t *out)
{
    const int64_t age = prm->link_latency_us;
    adse_agent_input_t in;
    int k;
    empty_input(&in);
    in.u_b = adse_v3(ADSE_R(0.2), ADSE_R(0.1), ADSE_R(0.0));
    in.w = ADSE_R(0.03);
    for (k = 1; k <= 3; ++k) {
        adse_msg_t m = msg_from((uint8_t)k, T_US - age);
        m.pose.psi = ADSE_R(0.3) * (adse_real_t)k;
        m.u_b = adse_v3(ADSE_R(0.4), ADSE_R(-0.2) * (adse_real_t)k, ADSE_R(0.1));
        m.w = ADSE_R(0.05) * (adse_real_t)k;
        m.p_dot = adse_v3_add(adse_v3_rotz(m.pose.psi, m.u_b), dp);
        m.psi_dot = m.w;
        m.pose.p = adse_v3_add(m.pose.p, shift);
        m.n_bearings = 1u;
        m.bearing_id[0] = 0u;
        (void)adse_v3_normalize(&m.bearing[0], adse_v3(ADSE_R(-1.0), ADSE_R(0.2) * (adse_real_t)k, ADSE_R(0.1)),
                                ADSE_R(0.5));
        assert_int_equal(adse_agent_offer_msg(a, prm, &in, &m, T_US), ADSE_OK);
    }
    assert_true(adse_agent_step(a, prm, &in, out) >= 0);
    /* the sender side of the contract, on its own message */
    {
        const adse_vec3_t motion = adse_v3_rotz(out->msg.pose.psi, in.u_b);
        assert_memory_equal(&out->msg.p_dot, &motion, sizeof motion);
        assert_true(out->msg.psi_dot == in.w);
        assert_true(adse_v3_norm(adse_v3_sub(out->tel.p_dot, out->msg.p_dot)) > ADSE_R(1e-3)); /* (6) corrects */
    }
}

static void test_extrapolates_with_motion(void **state)
{
    adse_params_t prm;
    adse_agent_t a0, a, b, c;
    adse_agent_output_t plain, moved, shifted;
    const adse_vec3_t d = adse_v3(ADSE_R(3.0), ADSE_R(-2.0), ADSE_R(1.0)), none = adse_v3_zero();
    adse_agent_input_t in;
    (void)state;
    setup_agent(&a0, &prm);
    prm.link_latency_us = 20000; /* every message 20 ms old (its first: the offset is learnt from it) */
    empty_input(&in);
    in.t_us = T_US - prm.tick_us; /* the first tick only starts the clock */
    assert_true(adse_agent_step(&a0, &prm, &in, &plain) >= 0);
    a = b = c = a0;
    step_with(&a, &prm, none, none, &plain);
    assert_true(a.nbr[0].have_msg && a.nbr[0].msg.has_back);
    step_with(&b, &prm, adse_v3_neg(d), adse_v3_scale(d, ADSE_R(0.02)), &moved);
    /* the two extrapolated points differ by the rounding of p + age v (an ulp at 2 m is 2.4e-7 in
     * float), which the step carries into its update with a gain below 1; measured 3.7e-8 in
     * float, 0 in double: the bound is 4 ulp */
    print_message("same point by another pose and rate: |d pose| %.2g m\n",
                  (double)(ADSE_FABS(a.pose.p.x - b.pose.p.x) + ADSE_FABS(a.pose.p.y - b.pose.p.y) +
                           ADSE_FABS(a.pose.p.z - b.pose.p.z)));
    assert_true(ADSE_FABS(a.pose.p.x - b.pose.p.x) + ADSE_FABS(a.pose.p.y - b.pose.p.y) +
                    ADSE_FABS(a.pose.p.z - b.pose.p.z) <=
                ADSE_TEST_TOL(ADSE_R(1e-6), ADSE_R(1e-12)));
    step_with(&c, &prm, none, adse_v3_scale(d, ADSE_R(0.02)), &shifted);
    assert_true(ADSE_FABS(c.pose.p.x - a.pose.p.x) + ADSE_FABS(c.pose.p.y - a.pose.p.y) > ADSE_R(1e-4));
}

/* The consensus's age bound (adse/agent.h, 'Latency'): data up to
 * cons_hold_max ticks old are used silently; older ones still are, and the
 * tick says so (ADSE_W_STALE, counted in n_stale). */
static adse_status_t step_aged(adse_agent_t *a, const adse_params_t *prm, int64_t age_us)
{
    adse_agent_input_t in;
    adse_agent_output_t out;
    adse_msg_t m = msg_from(1u, T_US - 2000);
    adse_params_t p = *prm;
    p.link_latency_us = age_us; /* the first message's age is the stated latency ('Clocks') */
    empty_input(&in);
    assert_int_equal(adse_agent_offer_msg(a, &p, &in, &m, T_US), ADSE_OK);
    return adse_agent_step(a, &p, &in, &out);
}

static void test_stale_consensus_warns(void **state)
{
    adse_params_t prm;
    adse_agent_t a0, a;
    adse_status_t st;
    (void)state;
    setup_agent(&a0, &prm);
    assert_int_equal(a0.cons_hold_max, adse_params_cons_hold_max(&prm));
    assert_true(a0.cons_hold_max >= 1);
    a = a0;
    st = step_aged(&a, &prm, (int64_t)a0.cons_hold_max * prm.tick_us);
    assert_true(st >= 0 && st != ADSE_W_STALE);
    assert_int_equal(a.counters.n_stale, 0);
    a = a0;
    st = step_aged(&a, &prm, (int64_t)a0.cons_hold_max * prm.tick_us + 1);
    assert_int_equal(st, ADSE_W_STALE);
    assert_int_equal(a.counters.n_stale, 1);
    assert_string_equal(adse_status_str(st), "ADSE_W_STALE");
}

/* The neighbour's acceleration (adse/agent.h, 'Latency'): from messages 2 ms
 * apart whose velocity grows by a per second, u_dot approaches a as the
 * smoothing predicts, 1 - (tau / (tau + 2 ms))^n after n differences; a new
 * sender, and a message after a gap beyond max_msg_age_us, start it at 0. */
static void test_neighbour_acceleration(void **state)
{
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    const adse_vec3_t acc = adse_v3(ADSE_R(0.5), ADSE_R(-1.0), ADSE_R(2.0));
    const double keep = (double)ADSE_NBR_RATE_TAU_US / (ADSE_NBR_RATE_TAU_US + 2000.0);
    int k;
    (void)state;
    setup_agent(&a, &prm);
    for (k = 0; k < 40; ++k) {
        const int64_t now = T_US + 2000 * k;
        adse_msg_t m = msg_from(1u, now - 2000);
        m.u_b = adse_v3_scale(acc, (adse_real_t)(2000 * k) * ADSE_R(1e-6));
        empty_input(&in);
        in.t_us = now;
        assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, now), ADSE_OK);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
        {
            const double want = 1.0 - pow(keep, (double)k); /* k differences so far */
            assert_true(fabs((double)a.nbr[0].msg.u_dot.x - want * 0.5) <= 1e-3 * 0.5 + 1e-9);
            assert_true(fabs((double)a.nbr[0].msg.u_dot.z - want * 2.0) <= 1e-3 * 2.0 + 1e-9);
        }
    }
    /* a gap beyond max_msg_age_us (the sender was silent): the difference over it is not taken */
    {
        const int64_t now = T_US + 2000 * 40 + prm.max_msg_age_us + 2000;
        adse_msg_t m = msg_from(1u, now - 2000);
        m.u_b = adse_v3(ADSE_R(10.0), ADSE_R(0.0), ADSE_R(0.0));
        int64_t t;
        for (t = T_US + 2000 * 40; t < now; t += prm.max_dt_us / 2) { /* silent ticks, no resume */
            empty_input(&in);
            in.t_us = t;
            assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0 && a.counters.n_resumed == 0);
        }
        empty_input(&in);
        in.t_us = now;
        assert_int_equal(adse_agent_offer_msg(&a, &prm, &in, &m, now), ADSE_OK);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0 && a.counters.n_resumed == 0);
        assert_true(a.nbr[0].have_msg);
        assert_true(a.nbr[0].msg.u_dot.x == ADSE_R(0.0) && a.nbr[0].msg.u_dot.z == ADSE_R(0.0));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_keeps_newest_per_sender), cmocka_unit_test(test_rejects_leave_batch_unchanged),
        cmocka_unit_test(test_decode_in_place),         cmocka_unit_test(test_older_than_accepted_is_stale),
        cmocka_unit_test(test_physical_bounds),         cmocka_unit_test(test_clock_offset),
        cmocka_unit_test(test_rebooted_sender),         cmocka_unit_test(test_extrapolates_with_motion),
        cmocka_unit_test(test_stale_consensus_warns),   cmocka_unit_test(test_neighbour_acceleration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
