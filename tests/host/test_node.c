/*
 * test_node.c - the agent side of the LCM transport (host_sim/lcm/node.c) and the
 * C <-> LCM conversion (host_sim/lcm/lcm_conv.c), packet by packet: every
 * rejected packet leaves the agent byte-for-byte unchanged and is counted
 * under its reason; outputs go through LCM bit for bit.
 */
#include "adse_test.h"

#include <string.h>

#include "lcm_conv.h"
#include "node.h"
#include "scenario.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"

#define RUN 0x1234567
static hs_scenario_t sc;
static hs_node_t node, before;
static adse_tick_input L;
static uint8_t buf[8192];
static adse_tick_output reply;

/* A plausible input of agent 0 for tick k: its own motion, a frame with unit bearings to the
 * neighbours it senses (tick 0 only), no messages. */
static int make_input(int64_t k)
{
    adse_agent_input_t in;
    int s;
    memset(&in, 0, sizeof in);
    in.t_us = k * sc.tick_us;
    in.u_b = adse_v3(ADSE_R(0.1), ADSE_R(0.0), ADSE_R(0.0));
    if (k == 0) {
        in.has_frame = true;
        in.frame_t_us = 0;
        for (s = 0; s < (int)node.agent.cfg.n_nbrs; ++s) {
            if ((node.agent.cfg.nbr[s].flags & ADSE_NBR_SENSES) == 0u) continue;
            in.bearing[in.n_bearings].id = node.agent.cfg.nbr[s].id;
            in.bearing[in.n_bearings].beta = adse_v3(ADSE_R(0.6), ADSE_R(0.8), ADSE_R(0.0));
            in.n_bearings++;
        }
    }
    hs_input_to_lcm(&L, RUN, 0, k, &in, NULL, NULL, 0);
    return adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
}

static int setup(void **state)
{
    char err[512];
    (void)state;
    assert_int_equal(hs_scenario_load_builtin(&sc, "paper-1", err, sizeof err), 0);
    assert_int_equal(hs_node_init(&node, &sc, 0, RUN, err, sizeof err), 0);
    assert_int_equal(hs_node_input(&node, buf, (size_t)make_input(0), &reply), HS_NODE_STEPPED);
    assert_int_equal(hs_node_input(&node, buf, (size_t)make_input(1), &reply), HS_NODE_STEPPED);
    assert_int_equal(node.next_tick, 2);
    return 0;
}

/* The packet in buf (len) must be rejected for `reason` with the agent untouched. */
static void expect_reject(int len, hs_node_result_t want, int reason)
{
    const uint64_t n0 = node.rej[reason];
    before = node;
    assert_int_equal(hs_node_input(&node, buf, (size_t)len, &reply), want);
    assert_int_equal(node.rej[reason], n0 + 1);
    assert_memory_equal(&before.agent, &node.agent, sizeof node.agent);
    assert_memory_equal(&before.in, &node.in, sizeof node.in);
    assert_memory_equal(&before.out, &node.out, sizeof node.out);
    assert_int_equal(node.next_tick, before.next_tick);
}

static void test_packet_rejections(void **state)
{
    int len;
    (void)state;
    len = make_input(2);
    expect_reject(len - 1, HS_NODE_IGNORED, HS_REJ_SIZE); /* truncated */
    expect_reject(7, HS_NODE_IGNORED, HS_REJ_SIZE);       /* shorter than a fingerprint */
    memset(buf + len, 0, 16);
    expect_reject(len + 16, HS_NODE_IGNORED, HS_REJ_SIZE); /* over-long */
    buf[5] ^= 0x10;
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_FINGERPRINT);
    make_input(2);
    L.run_id = RUN + 1;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_RUN);
    make_input(2);
    L.agent_id = 3;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_ID);
    len = make_input(0);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_STALE); /* replay of tick 0 */
    len = make_input(7);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_FUTURE);
    make_input(2);
    L.n_bearings = 7;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_FIELD);
    make_input(2);
    L.n_rx = 13;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_FIELD);
    make_input(2);
    L.n_bearings = 1;
    L.bearing_id[0] = 9;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_IGNORED, HS_REJ_FIELD);
    /* the next tick with values adse_agent_step refuses: the world is told the status */
    make_input(2);
    L.u_b[2] = NAN;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_REFUSED, HS_REJ_INPUT);
    assert_int_equal(reply.status, ADSE_E_VEL_NONFINITE);
    assert_int_equal(reply.tick, 2);
    make_input(2);
    L.has_frame = 1;
    L.frame_t_us = L.t_us;
    L.n_bearings = 1;
    L.bearing_id[0] = 1;
    L.bearing[0][0] = 2.0;
    L.bearing[0][1] = 0.0;
    L.bearing[0][2] = 0.0;
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    expect_reject(len, HS_NODE_REFUSED, HS_REJ_INPUT);
    assert_int_equal(reply.status, ADSE_E_BEARING_NORM);
    /* and after all that the genuine next tick is taken */
    assert_int_equal(hs_node_input(&node, buf, (size_t)make_input(2), &reply), HS_NODE_STEPPED);
    assert_int_equal(node.next_tick, 3);
}

static void test_repeat_answers_from_cache(void **state)
{
    adse_tick_output first;
    const int len = make_input(3);
    (void)state;
    assert_int_equal(hs_node_input(&node, buf, (size_t)len, &reply), HS_NODE_STEPPED);
    first = reply;
    before = node;
    assert_int_equal(hs_node_input(&node, buf, (size_t)len, &reply), HS_NODE_RESENT);
    assert_memory_equal(&first, &reply, sizeof reply);
    assert_memory_equal(&before.agent, &node.agent, sizeof node.agent);
    assert_int_equal(node.n_resent, before.n_resent + 1);
}

static void test_output_bit_exact(void **state)
{
    adse_tick_output A, B;
    adse_agent_output_t back;
    uint8_t b1[4096], b2[4096];
    const char *why = "";
    int n1, n2;
    (void)state;
    /* a real output (after 4 steps), through LCM bytes and back */
    hs_output_to_lcm(&A, &node.out);
    A.run_id = RUN;
    n1 = adse_tick_output_encode(b1, 0, (int)sizeof b1, &A);
    assert_int_equal(n1, HS_LCM_SIZE(adse_tick_output));
    assert_int_equal(adse_tick_output_decode(b1, 0, n1, &B), n1);
    assert_int_equal(hs_output_from_lcm(&B, sc.n_agents, &back, &why), 0);
    /* field by field, bits included (padding aside): encode again, same bytes */
    hs_output_to_lcm(&B, &back);
    B.run_id = RUN;
    n2 = adse_tick_output_encode(b2, 0, (int)sizeof b2, &B);
    assert_int_equal(n1, n2);
    assert_memory_equal(b1, b2, (size_t)n1);
    assert_memory_equal(&back.tel.pose, &node.out.tel.pose, sizeof back.tel.pose);
    assert_memory_equal(&back.tel.est, &node.out.tel.est, sizeof back.tel.est);
    assert_memory_equal(&back.tel.share, &node.out.tel.share, sizeof back.tel.share);
    assert_memory_equal(&back.msg.bearing, &node.out.msg.bearing, sizeof back.msg.bearing);
    assert_true(memcmp(&back.u_cmd_b, &node.out.u_cmd_b, sizeof back.u_cmd_b) == 0);
}

static void test_output_nonfinite_named(void **state)
{
    adse_agent_output_t o = node.out, back;
    adse_tick_output A;
    const char *why = NULL;
    (void)state;
    assert_int_equal(hs_output_finite(&o, &why), 0);
    o.tel.nbr[2].lambda = (adse_real_t)INFINITY;
    assert_int_equal(hs_output_finite(&o, &why), -1);
    assert_string_equal(why, "tel.nbr[].lambda is not finite");
    hs_output_to_lcm(&A, &o);
    assert_int_equal(hs_output_from_lcm(&A, sc.n_agents, &back, &why), -1);
    assert_string_equal(why, "tel.nbr[].lambda is not finite");
    hs_output_to_lcm(&A, &node.out);
    A.tel.p_dot[1] = 1e300; /* finite as a double, not as a float */
#if !ADSE_REAL_DOUBLE
    assert_int_equal(hs_output_from_lcm(&A, sc.n_agents, &back, &why), -1);
    assert_string_equal(why, "tel.p_dot_y is not finite");
#endif
    hs_output_to_lcm(&A, &node.out);
    A.tel.n_nbrs = 7;
    assert_int_equal(hs_output_from_lcm(&A, sc.n_agents, &back, &why), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_packet_rejections),
        cmocka_unit_test(test_repeat_answers_from_cache),
        cmocka_unit_test(test_output_bit_exact),
        cmocka_unit_test(test_output_nonfinite_named),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
