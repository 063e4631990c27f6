/*
 * test_msg_lcm.c - the whole message over LCM (codec/lcm/adse_msg_lcm.h):
 * its size for this build's ADSE_MAX_NEIGHBORS, 16-bit ids both ways, the
 * refusals, and the fingerprint that tells builds of other sizes apart.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "adse_msg_lcm.h"
#include "adse_agent_msg.h"
#include "adse_test.h"

/* sender and bearing ids across the 16 bits: both halves of LCM's int16_t */
static adse_msg_t fixture(void)
{
    adse_msg_t m;
    int k, c;
    memset(&m, 0, sizeof m);
    m.sender = 40000u;
    m.seq = 77u;
    m.t_us = 123456789;
    m.pose.p = adse_v3(ADSE_R(1.0), ADSE_R(-2.0), ADSE_R(3.0));
    m.pose.psi = ADSE_R(0.25);
    m.n_bearings = (uint8_t)ADSE_MAX_NEIGHBORS;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        m.bearing_id[k] = (adse_id_t)(k == 0 ? ADSE_ID_MAX : k == 1 ? 32767u : k == 2 ? 32768u : 300u + (unsigned)k);
        m.bearing[k] = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
        m.chi_hat[k] = ADSE_R(0.5);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) m.cons[c].x = (adse_real_t)c;
    return m;
}

static void test_size_is_the_formula_and_the_generated_type(void **state)
{
    adse_agent_msg w;
    (void)state;
    memset(&w, 0, sizeof w);
    /* 8 fingerprint + 63 fixed + 48 consensus + 30 per bearing slot */
    assert_int_equal(ADSE_MSG_WIRE_SIZE, 119 + 30 * ADSE_MAX_NEIGHBORS);
    assert_int_equal(adse_agent_msg_encoded_size(&w), ADSE_MSG_WIRE_SIZE);
#if ADSE_MAX_NEIGHBORS == 6
    assert_int_equal(ADSE_MSG_WIRE_SIZE, 299);
#endif
}

static void test_16_bit_ids_round_trip(void **state)
{
    const adse_msg_t m = fixture();
    uint8_t buf[ADSE_MSG_WIRE_SIZE];
    adse_msg_t d;
    int k;
    (void)state;
    assert_int_equal(adse_msg_encode(buf, sizeof buf, &m), ADSE_MSG_WIRE_SIZE);
    memset(&d, 0, sizeof d);
    assert_int_equal(adse_msg_decode(&d, buf, sizeof buf), ADSE_WIRE_OK);
    assert_int_equal(d.sender, 40000);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) assert_int_equal(d.bearing_id[k], m.bearing_id[k]);
    assert_int_equal(d.bearing_id[0], ADSE_ID_MAX);
    assert_int_equal(adse_msg_validate(&d, 65535, ADSE_R(1e-3)), ADSE_OK);
    /* the same ids in a team too small for them: the id check is the step's (msg.h) */
    assert_int_equal(adse_msg_validate(&d, 40000, ADSE_R(1e-3)), ADSE_E_MSG_FIELD);
}

static void test_id_0xffff_and_bad_sizes_refused(void **state)
{
    const adse_msg_t m = fixture();
    uint8_t buf[ADSE_MSG_WIRE_SIZE + 1];
    adse_msg_t d, before;
    (void)state;
    assert_int_equal(adse_msg_encode(buf, sizeof buf, &m), ADSE_MSG_WIRE_SIZE);
    memset(&d, 0x5A, sizeof d);
    before = d;
    /* sender: the first field after the fingerprint, big-endian int16 */
    buf[8] = 0xFFu;
    buf[9] = 0xFFu;
    assert_int_equal(adse_msg_decode(&d, buf, ADSE_MSG_WIRE_SIZE), ADSE_WIRE_E_FIELD);
    assert_memory_equal(&d, &before, sizeof d);
    assert_int_equal(adse_msg_decode(&d, buf, ADSE_MSG_WIRE_SIZE - 1), ADSE_WIRE_E_SIZE);
    assert_int_equal(adse_msg_decode(&d, buf, ADSE_MSG_WIRE_SIZE + 1), ADSE_WIRE_E_SIZE);
    assert_int_equal(adse_msg_encode(buf, ADSE_MSG_WIRE_SIZE - 1, &m), ADSE_WIRE_E_SIZE);
    buf[0] ^= 0x01u; /* another type (or another build's size): the fingerprint */
    assert_int_equal(adse_msg_decode(&d, buf, ADSE_MSG_WIRE_SIZE), ADSE_WIRE_E_FINGERPRINT);
    assert_memory_equal(&d, &before, sizeof d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_size_is_the_formula_and_the_generated_type),
        cmocka_unit_test(test_16_bit_ids_round_trip),
        cmocka_unit_test(test_id_0xffff_and_bad_sizes_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
