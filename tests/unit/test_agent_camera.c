/*
 * test_agent_camera.c - the step under a real camera's detections:
 *  - a detection of a robot that is not a sensed neighbour (unknown id, self,
 *    a neighbour we do not sense) is dropped and counted; the tick is not
 *    rejected and the other detections of the frame are used;
 *  - the outlier gate: a detection farther than bearing_gate_rad from the
 *    predicted bearing is not used (counted), one within it is; after
 *    bearing_reacquire refused detections in a row the next one is taken;
 *    bearing_gate_rad = 0 turns the gate off;
 *  - seeded random-direction outliers: the gated fraction matches the
 *    analysis in agent_edges.c ((1 - cos gate)/2 pass).
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "adse/agent.h"
#include "adse_test.h"

#define N_AG 5
#define TICK 2000

/* Agent 0 senses 1 and 2 (reciprocal), is sensed by 3. */
static void setup(adse_agent_t *a, adse_params_t *prm)
{
    adse_agent_config_t cfg;
    adse_params_default(prm);
    prm->n_agents = N_AG;
    prm->motion = ADSE_MOTION_HOLD;
    memset(&cfg, 0, sizeof cfg);
    cfg.n_nbrs = 3u;
    cfg.nbr[0].id = 1u;
    cfg.nbr[0].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    cfg.nbr[1].id = 2u;
    cfg.nbr[1].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    cfg.nbr[2].id = 3u;
    cfg.nbr[2].flags = ADSE_NBR_SENSED;
    cfg.pose0.p = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
    assert_int_equal(adse_agent_init(a, prm, &cfg), ADSE_OK);
}

/* A frame at tick k with the given detections (id, direction in the x-y plane at angle ang). */
static void frame(adse_agent_input_t *in, int64_t k, const uint8_t *ids, const double *ang, int n)
{
    int b;
    memset(in, 0, sizeof *in);
    in->t_us = k * TICK;
    in->has_frame = true;
    in->frame_t_us = in->t_us;
    in->n_bearings = (uint8_t)n;
    for (b = 0; b < n; ++b) {
        in->bearing[b].id = ids[b];
        in->bearing[b].beta = adse_v3((adse_real_t)cos(ang[b]), (adse_real_t)sin(ang[b]), ADSE_R(0.0));
    }
}

static double angle_of(adse_vec3_t v) { return atan2((double)v.y, (double)v.x); }

static void test_unknown_ids_dropped_and_counted(void **state)
{
    static const uint8_t ids[4] = {1u, 4u, 3u, 0u}; /* neighbour; not a neighbour; not sensed; self */
    static const double ang[4] = {0.3, 1.0, 2.0, 3.0};
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    (void)state;
    setup(&a, &prm);
    frame(&in, 1, ids, ang, 4);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    assert_int_equal(a.counters.n_bearings_unknown, 3);
    assert_true(a.nbr[0].have_bearing);
    ADSE_ASSERT_NEAR(angle_of(a.nbr[0].beta), 0.3, ADSE_TEST_TOL(1e-6, 1e-12));
    assert_false(a.nbr[1].have_bearing);
    assert_int_equal(out.tel.n_bearings_unknown, 3);
}

static void test_outlier_gate(void **state)
{
    static const uint8_t id1[1] = {1u};
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    double ang;
    int64_t k = 1;
    int r;
    (void)state;
    setup(&a, &prm);
    ang = 0.3;
    frame(&in, k++, id1, &ang, 1);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    /* the neighbour does not move (hold, no message): the prediction stays at 0.3 rad */
    ang = 0.3 + 1.5 * (double)prm.bearing_gate_rad;
    frame(&in, k++, id1, &ang, 1);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    assert_int_equal(a.counters.n_bearings_gated, 1);
    ADSE_ASSERT_NEAR(angle_of(a.nbr[0].beta), 0.3, ADSE_TEST_TOL(1e-6, 1e-12));
    ang = 0.3 + 0.5 * (double)prm.bearing_gate_rad; /* inside the gate: used */
    frame(&in, k++, id1, &ang, 1);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    assert_int_equal(a.counters.n_bearings_gated, 1);
    ADSE_ASSERT_NEAR(angle_of(a.nbr[0].beta), ang, ADSE_TEST_TOL(1e-6, 1e-12));
    /* the neighbour "jumps" (occlusion, reacquired elsewhere): bearing_reacquire refusals, then taken */
    ang = 1.5;
    for (r = 0; r < (int)prm.bearing_reacquire; ++r) {
        frame(&in, k++, id1, &ang, 1);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    }
    assert_int_equal(a.counters.n_bearings_gated, 1 + prm.bearing_reacquire);
    frame(&in, k++, id1, &ang, 1);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    ADSE_ASSERT_NEAR(angle_of(a.nbr[0].beta), 1.5, ADSE_TEST_TOL(1e-6, 1e-12));
    assert_int_equal(out.tel.n_bearings_gated, 1 + prm.bearing_reacquire);
}

static void test_gate_off(void **state)
{
    static const uint8_t id1[1] = {1u};
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    double ang = 0.3;
    (void)state;
    setup(&a, &prm);
    prm.bearing_gate_rad = ADSE_R(0.0);
    frame(&in, 1, id1, &ang, 1);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    ang = 2.0;
    frame(&in, 2, id1, &ang, 1);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    assert_int_equal(a.counters.n_bearings_gated, 0);
    ADSE_ASSERT_NEAR(angle_of(a.nbr[0].beta), 2.0, ADSE_TEST_TOL(1e-6, 1e-12));
}

/* Random-direction detections between good ones: the fraction that passes the gate is the
 * solid-angle fraction of the cone, (1 - cos gate)/2 = 0.0225% at 0.03 rad. With n = 4000 the
 * expected count is 0.9, its binomial standard deviation 0.95: passing <= 0.9 + 5 sigma = 6. */
static void test_random_outliers_gated(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_agent_camera", 0xCA3E4Aull);
    static const uint8_t id1[1] = {1u};
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    const int n = 4000;
    int i, passed = 0;
    double ang = 0.3;
    (void)state;
    for (i = 0; i < n; ++i) {
        /* each trial: a held bearing from one good frame, then one detection in a random direction */
        setup(&a, &prm);
        frame(&in, 1, id1, &ang, 1);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
        frame(&in, 2, id1, &ang, 1);
        in.bearing[0].beta = adse_test_rng_unit(&rng);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
        passed += a.counters.n_bearings_gated == 0 ? 1 : 0;
    }
    printf("[ measure  ] %d of %d random-direction detections passed the %.2f rad gate (expected %.1f)\n", passed, n,
           (double)prm.bearing_gate_rad, n * 0.5 * (1.0 - cos((double)prm.bearing_gate_rad)));
    assert_true(passed <= 6);
}

/* The stated noise widens the gate to sqrt(g^2 + (3.5 sigma_b)^2): 0.0428 rad at 0.5 deg
 * (agent_edges.c). A detection 0.036 rad off the prediction is gated noise-free, used at 0.5 deg;
 * one 0.05 rad off is gated at both. */
static void test_gate_widens_with_stated_noise(void **state)
{
    static const uint8_t id1[1] = {1u};
    static const double off[2] = {0.036, 0.05};
    static const uint64_t gated_free[2] = {1u, 1u}, gated_noisy[2] = {0u, 1u};
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    double ang;
    int c, noisy;
    (void)state;
    for (noisy = 0; noisy < 2; ++noisy) {
        for (c = 0; c < 2; ++c) {
            setup(&a, &prm);
            if (noisy) {
                const adse_agent_config_t cfg = a.cfg;
                prm.sfm.sigma_b = (adse_real_t)(0.5 * 3.14159265358979323846 / 180.0);
                assert_int_equal(adse_agent_init(&a, &prm, &cfg), ADSE_OK);
            }
            ang = 0.3;
            frame(&in, 1, id1, &ang, 1);
            assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
            ang = 0.3 + off[c];
            frame(&in, 2, id1, &ang, 1);
            assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
            assert_int_equal(a.counters.n_bearings_gated, noisy ? gated_noisy[c] : gated_free[c]);
        }
    }
}

/* Field of view (adse/agent.h): with a stated half-angle the yaw command gains k_yaw_fov times
 * the azimuth of the middle of the smallest arc holding the sensed neighbours' bearings,
 * saturated at the half-angle. Neighbours 1 and 2 are sensed (3 is not: its detection is
 * dropped, and it would not count). Hold motion commands no yaw of its own. */
static void test_fov_yaw_law(void **state)
{
    static const uint8_t ids[2] = {1u, 2u};
    /* azimuths, the arc's middle expected, the command (k 1, half-angle 1.0 rad) */
    static const double ang[4][2] = {{0.5, 1.3}, {-0.2, -1.0}, {2.8, -2.9}, {0.4, 0.4}};
    static const double want[4] = {0.9, -0.6, 1.0, 0.4};
    adse_params_t prm;
    adse_agent_t a;
    adse_agent_input_t in;
    adse_agent_output_t out;
    int c;
    (void)state;
    for (c = 0; c < 4; ++c) {
        adse_agent_config_t cfg;
        setup(&a, &prm);
        cfg = a.cfg;
        prm.camera_fov_rad = ADSE_R(1.0);
        prm.k_yaw_fov = ADSE_R(1.0);
        assert_int_equal(adse_agent_init(&a, &prm, &cfg), ADSE_OK);
        frame(&in, 1, ids, ang[c], 2);
        assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
        /* {2.8, -2.9}: the arc crosses +-pi, its middle 3.09 rad, saturated at 1.0 */
        ADSE_ASSERT_NEAR(out.w_cmd, want[c], ADSE_TEST_TOL(1e-5, 1e-12));
    }
    /* no stated field of view: the paper's, no yaw */
    setup(&a, &prm);
    frame(&in, 1, ids, ang[0], 2);
    assert_true(adse_agent_step(&a, &prm, &in, &out) >= 0);
    ADSE_ASSERT_NEAR(out.w_cmd, 0.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unknown_ids_dropped_and_counted),
        cmocka_unit_test(test_outlier_gate),
        cmocka_unit_test(test_gate_off),
        cmocka_unit_test(test_gate_widens_with_stated_noise),
        cmocka_unit_test(test_fov_yaw_law),
        cmocka_unit_test(test_random_outliers_gated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
