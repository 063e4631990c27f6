/*
 * test_sensor.c - the body -> yaw frame adapter (codec/sensor/adse_sensor.h):
 * the rotation against a double-precision reference, its inverse, the
 * attitude gate, and what a refused frame or state leaves in the input.
 */
#include "adse_test.h"

#include <string.h>

#include "adse_sensor.h"

#define N_PROP 2000
#define TOL_F32 2e-6 /* a few float ulp on unit vectors */

/* v_y = Ry(pitch) Rx(roll) v_b in double (R_w_b = Rz Ry Rx, adse_sensor.h). */
static void ref_derotate(double out[3], const double v[3], double roll, double pitch)
{
    const double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch);
    const double y1 = cr * v[1] - sr * v[2], z1 = sr * v[1] + cr * v[2];
    out[0] = cp * v[0] + sp * z1;
    out[1] = y1;
    out[2] = -sp * v[0] + cp * z1;
}

static void test_derotate_matches_the_reference_and_inverts(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_derotate", 21u);
    int i, k;
    (void)state;
    for (i = 0; i < N_PROP; ++i) {
        const adse_vec3_t u = adse_test_rng_unit(&rng);
        const float v_b[3] = {(float)u.x, (float)u.y, (float)u.z};
        const float roll = (float)adse_test_rng_range(&rng, -1.0, 1.0);
        const float pitch = (float)adse_test_rng_range(&rng, -1.3, 1.3);
        double vd[3], ref[3];
        float back[3];
        const adse_vec3_t y = adse_sensor_derotate(v_b, roll, pitch);
        for (k = 0; k < 3; ++k) vd[k] = (double)v_b[k];
        ref_derotate(ref, vd, (double)roll, (double)pitch);
        ADSE_ASSERT_NEAR(y.x, ref[0], TOL_F32);
        ADSE_ASSERT_NEAR(y.y, ref[1], TOL_F32);
        ADSE_ASSERT_NEAR(y.z, ref[2], TOL_F32);
        adse_sensor_rotate_to_body(back, y, roll, pitch);
        for (k = 0; k < 3; ++k) ADSE_ASSERT_NEAR(back[k], v_b[k], TOL_F32);
    }
}

/* Known cases: a pitched body's x axis points down in Y; a rolled body's y axis points up. */
static void test_derotate_known_axes(void **state)
{
    const float ex[3] = {1.0f, 0.0f, 0.0f}, ey[3] = {0.0f, 1.0f, 0.0f};
    const adse_vec3_t a = adse_sensor_derotate(ex, 0.0f, 0.5f);
    const adse_vec3_t b = adse_sensor_derotate(ey, 0.5f, 0.0f);
    (void)state;
    ADSE_ASSERT_V3_NEAR(a, adse_v3((adse_real_t)cos(0.5), ADSE_R(0.0), (adse_real_t)-sin(0.5)), TOL_F32);
    ADSE_ASSERT_V3_NEAR(b, adse_v3(ADSE_R(0.0), (adse_real_t)cos(0.5), (adse_real_t)sin(0.5)), TOL_F32);
}

static void test_attitude_gate(void **state)
{
    (void)state;
    assert_int_equal(adse_sensor_check_attitude(3.0f, 1.39f), ADSE_SENSOR_OK);
    assert_int_equal(adse_sensor_check_attitude(0.0f, -1.39f), ADSE_SENSOR_OK);
    assert_int_equal(adse_sensor_check_attitude(0.0f, ADSE_SENSOR_PITCH_MAX_RAD), ADSE_SENSOR_E_ATTITUDE);
    assert_int_equal(adse_sensor_check_attitude(0.0f, -1.5f), ADSE_SENSOR_E_ATTITUDE);
    assert_int_equal(adse_sensor_check_attitude(NAN, 0.0f), ADSE_SENSOR_E_ATTITUDE);
    assert_int_equal(adse_sensor_check_attitude(INFINITY, 0.0f), ADSE_SENSOR_E_ATTITUDE);
    assert_int_equal(adse_sensor_check_attitude(0.0f, NAN), ADSE_SENSOR_E_ATTITUDE);
    assert_int_equal(adse_sensor_check_attitude(0.0f, -INFINITY), ADSE_SENSOR_E_ATTITUDE);
}

static adse_sensor_frame_t fixture_frame(void)
{
    adse_sensor_frame_t f;
    int k;
    memset(&f, 0, sizeof f);
    f.t_us = 4000;
    f.roll_rad = 0.2f;
    f.pitch_rad = -0.3f;
    f.n = 3;
    for (k = 0; k < 3; ++k) {
        f.b[k].id = (uint8_t)(2 * k + 1);
        f.b[k].beta_b[k] = 1.0f;
    }
    return f;
}

static void test_frame_to_input(void **state)
{
    static adse_agent_input_t in;
    adse_sensor_frame_t f = fixture_frame();
    int k;
    (void)state;
    memset(&in, 0, sizeof in);
    assert_int_equal(adse_sensor_frame_to_input(&in, &f), ADSE_SENSOR_OK);
    assert_true(in.has_frame);
    assert_true(in.frame_t_us == 4000 && in.n_bearings == 3);
    for (k = 0; k < 3; ++k) {
        const adse_vec3_t y = adse_sensor_derotate(f.b[k].beta_b, f.roll_rad, f.pitch_rad);
        assert_int_equal(in.bearing[k].id, 2 * k + 1);
        assert_memory_equal(&in.bearing[k].beta, &y, sizeof y); /* the same bits as the single call */
    }
}

static void test_refused_frame_leaves_input_untouched(void **state)
{
    static adse_agent_input_t in, before;
    adse_sensor_frame_t f = fixture_frame();
    (void)state;
    memset(&in, 0x5A, sizeof in);
    before = in;
    f.n = ADSE_MAX_NEIGHBORS + 1;
    assert_int_equal(adse_sensor_frame_to_input(&in, &f), ADSE_SENSOR_E_COUNT);
    f.n = 3;
    f.pitch_rad = NAN;
    assert_int_equal(adse_sensor_frame_to_input(&in, &f), ADSE_SENSOR_E_ATTITUDE);
    assert_memory_equal(&in, &before, sizeof in);
}

static void test_state_to_input(void **state)
{
    static adse_agent_input_t in, before;
    adse_sensor_state_t st;
    const double roll = 0.3, pitch = -0.4;
    (void)state;
    memset(&st, 0, sizeof st);
    memset(&in, 0, sizeof in);
    st.v_b[0] = 1.0f;
    st.v_b[2] = -0.5f;
    st.roll_rad = (float)roll;
    st.pitch_rad = (float)pitch;
    st.rate_b[0] = 0.7f; /* p does not enter the yaw rate */
    st.rate_b[1] = 0.2f;
    st.rate_b[2] = -0.1f;
    assert_int_equal(adse_sensor_state_to_input(&in, &st), ADSE_SENSOR_OK);
    {
        const adse_vec3_t y = adse_sensor_derotate(st.v_b, st.roll_rad, st.pitch_rad);
        assert_memory_equal(&in.u_b, &y, sizeof y);
    }
    /* Euler kinematics: psi_dot = (q sin(roll) + r cos(roll)) / cos(pitch) */
    ADSE_ASSERT_NEAR(in.w, (0.2 * sin(roll) - 0.1 * cos(roll)) / cos(pitch), TOL_F32);
    memset(&in, 0x5A, sizeof in);
    before = in;
    st.roll_rad = INFINITY;
    assert_int_equal(adse_sensor_state_to_input(&in, &st), ADSE_SENSOR_E_ATTITUDE);
    assert_memory_equal(&in, &before, sizeof in);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_derotate_matches_the_reference_and_inverts),
        cmocka_unit_test(test_derotate_known_axes),
        cmocka_unit_test(test_attitude_gate),
        cmocka_unit_test(test_frame_to_input),
        cmocka_unit_test(test_refused_frame_leaves_input_untouched),
        cmocka_unit_test(test_state_to_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
