/*
 * test_replay.c - the replay stream format (codec/replay/adse_replay.h):
 * layout (sizes and offsets follow from the tables, no holes), byte-exact
 * round trips, version and field refusal, the writer's zeroing rule.
 */
#include "adse_test.h"

#include <string.h>
#include <unistd.h>

#include "adse_msg_lcm.h"
#include "replay_write.h"

/* ------------------------------------------------------------------ layout */
/* Prints one table's rows (the layout the header comment refers to). */
#define PRINT_ROW(t, name, type, n, lv)                                                                                \
    print_message("  %-22s %4d  %-7s x %d\n", #name, (int)t##_##name, #type, (int)(n));
#define PRINT_TABLE(TABLE, t)                                                                                          \
    do {                                                                                                               \
        print_message("%s (%d bytes):\n", #t, (int)t##_SIZE);                                                          \
        TABLE(PRINT_ROW, t)                                                                                            \
    } while (0)

/* The sizes of version 5, counted by hand from the field lists (a change here is a new version).
 * Version 4: the parameters bearing_gate_rad and bearing_reacquire (the outlier gate); version 5:
 * max_speed_mps, max_rate_rad_s, max_pos_m, max_est_rate (physical bounds of the inputs); version 6:
 * bearing_sigma_rad, sfm_sigma_u, sfm_chi0_sigma (the observer under stated noise); version 7: k_w_excite; version 8: link_latency_us, clock_drift_ppm (per-agent clocks); version 9: broadcast_period_us (the broadcast decoupled from the tick); version 10:
 * camera_fov_half_angle_rad, k_yaw_fov (the field of view), and the lambda^p consensus channel's
 * states in ln (adse/consensus.h, 'Log channel': an older stream's messages carry the linear ones);
 * version 11: 16-bit agent ids (n_agents an int, every id u16), 32-bit neighbour masks, and rows
 * of ADSE_MAX_NEIGHBORS (N below) of this build. */
#define N ADSE_MAX_NEIGHBORS
static void test_layout_sizes_of_version_11(void **state)
{
    (void)state;
    assert_int_equal(ADSE_REPLAY_VERSION, 11);
    /* lib's 55 parameters today: motion, bearing_reacquire, predict_bearings 1 byte; 6 i64, 2 int
     * (n_agents, loc_max_substeps), 44 real */
    assert_int_equal(ADSE_PARAM_COUNT, 55);
    assert_int_equal(ADSE_REPLAY_PARAMS_SIZE, 3 + 6 * 8 + 2 * 4 + 44 * 4);
    assert_int_equal(ADSE_REPLAY_NBR_SIZE, 2 + 1 + 12 + 12);
    assert_int_equal(ADSE_REPLAY_IN_HDR_SIZE, 24 + ADSE_REPLAY_PARAMS_SIZE + 3 + N * 27 + 16 + 12 + 8);
    assert_int_equal(ADSE_REPLAY_STATE_SIZE, 8 + 3 * 4 + 3 * 4 + 3 * 4);
    assert_int_equal(ADSE_REPLAY_FRAME_SIZE, 8 + 4 + 4 + 1 + N * 14);
    assert_int_equal(ADSE_REPLAY_RX_CAP, 120 + 30 * N); /* 300 at N = 6 */
    assert_int_equal(ADSE_REPLAY_IN_REC_SIZE,
                     16 + 1 + 44 + 1 + ADSE_REPLAY_FRAME_SIZE + 1 + 8 * 2 + 8 * ADSE_REPLAY_RX_CAP);
    assert_int_equal(ADSE_REPLAY_OUT_HDR_SIZE, 15);
    assert_int_equal(ADSE_REPLAY_OUT_REC_SIZE, 20 + 12 + 4 + 16 + 4 + 1 + 8 + N * 2 + N * 4 + 32);
    /* the framing words every reader looks at first */
    assert_int_equal(ADSE_REPLAY_IN_HDR_version, 4);
    assert_int_equal(ADSE_REPLAY_IN_HDR_params, 24);
    assert_int_equal(ADSE_REPLAY_IN_REC_t_us, 8);
    assert_int_equal(ADSE_REPLAY_IN_REC_rx, ADSE_REPLAY_IN_REC_SIZE - 8 * ADSE_REPLAY_RX_CAP);
    PRINT_TABLE(ADSE_REPLAY_IN_HDR_TABLE, ADSE_REPLAY_IN_HDR);
    PRINT_TABLE(ADSE_REPLAY_IN_REC_TABLE, ADSE_REPLAY_IN_REC);
    PRINT_TABLE(ADSE_REPLAY_OUT_REC_TABLE, ADSE_REPLAY_OUT_REC);
}

/* ------------------------------------------------------------------ fixtures */
static void fixture_header(adse_params_t *prm, adse_agent_config_t *cfg)
{
    int k;
    adse_params_default(prm);
    prm->n_agents = 5;
    prm->motion = ADSE_MOTION_FORMATION_ACTIVE;
    prm->predict_bearings = true;
    prm->loc.max_substeps = 7;
    prm->nullspace.w0 = ADSE_R(0.125);
    memset(cfg, 0, sizeof *cfg);
    cfg->id = 3;
    cfg->n_nbrs = ADSE_MAX_NEIGHBORS;
    cfg->seed = UINT64_C(0x0123456789ABCDEF);
    cfg->pose0.p = adse_v3(ADSE_R(1.5), ADSE_R(-2.25), ADSE_R(0.75));
    cfg->pose0.psi = ADSE_R(-0.5);
    cfg->u0_b = adse_v3(ADSE_R(0.25), ADSE_R(0.0), ADSE_R(-0.125));
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        cfg->nbr[k].id = (uint8_t)(k + 10);
        cfg->nbr[k].flags = (uint8_t)(1 + k % 3);
        cfg->nbr[k].beta_des = adse_v3((adse_real_t)k, ADSE_R(0.5), ADSE_R(-1.0));
        cfg->nbr[k].beta_des_in = adse_v3(ADSE_R(0.25), (adse_real_t)-k, ADSE_R(2.0));
    }
}

static void fixture_record(adse_replay_in_t *r, adse_test_rng_t *rng)
{
    int k, c;
    adse_replay_in_clear(r, INT64_C(123456789012));
    r->index = 41;
    r->state_valid = true;
    r->state.t_us = INT64_C(123456789000);
    for (k = 0; k < 3; ++k) {
        r->state.v_b[k] = (float)adse_test_rng_normal(rng);
        r->state.rate_b[k] = (float)adse_test_rng_normal(rng);
    }
    r->state.roll_rad = 0.1f;
    r->state.pitch_rad = -0.2f;
    r->state.yaw_rad = 3.0f;
    r->has_frame = true;
    r->frame.t_us = INT64_C(123456788000);
    r->frame.roll_rad = 0.05f;
    r->frame.pitch_rad = 0.15f;
    r->frame.n = 4;
    for (k = 0; k < 4; ++k) {
        r->frame.b[k].id = (uint8_t)(k + 1);
        for (c = 0; c < 3; ++c) r->frame.b[k].beta_b[c] = (float)adse_test_rng_normal(rng);
    }
    for (k = 0; k < 3; ++k) {
        uint8_t bytes[ADSE_REPLAY_RX_CAP];
        const size_t len = (size_t)(100 * k + 92);
        for (c = 0; c < (int)len; ++c) bytes[c] = (uint8_t)adse_test_rng_u64(rng);
        assert_int_equal(adse_replay_in_add_rx(r, bytes, len), 0);
    }
}

/* No holes: every byte of a header or record is written (two buffers pre-filled differently end equal). */
static void test_put_writes_every_byte(void **state)
{
    static uint8_t a[ADSE_REPLAY_IN_REC_SIZE], b[ADSE_REPLAY_IN_REC_SIZE];
    static adse_replay_in_t r;
    adse_replay_out_t o;
    adse_params_t prm;
    adse_agent_config_t cfg;
    adse_test_rng_t rng = adse_test_rng_seeded("test_put_writes_every_byte", 5u);
    (void)state;
    fixture_header(&prm, &cfg);
    fixture_record(&r, &rng);
    memset(&o, 0, sizeof o);
    memset(a, 0xAA, sizeof a);
    memset(b, 0x55, sizeof b);
    adse_replay_put_in_header(a, &prm, &cfg);
    adse_replay_put_in_header(b, &prm, &cfg);
    assert_memory_equal(a, b, ADSE_REPLAY_IN_HDR_SIZE);
    adse_replay_put_in(a, &r);
    adse_replay_put_in(b, &r);
    assert_memory_equal(a, b, ADSE_REPLAY_IN_REC_SIZE);
    memset(a, 0xAA, sizeof a);
    memset(b, 0x55, sizeof b);
    adse_replay_put_out_header(a, 1, 2);
    adse_replay_put_out_header(b, 1, 2);
    assert_memory_equal(a, b, ADSE_REPLAY_OUT_HDR_SIZE);
    adse_replay_put_out(a, &o);
    adse_replay_put_out(b, &o);
    assert_memory_equal(a, b, ADSE_REPLAY_OUT_REC_SIZE);
}

/* ------------------------------------------------------------------ round trips */
/* The parameter block follows lib's descriptors: its size and every row, whatever the table holds. */
static void test_params_block_follows_the_descriptors(void **state)
{
    static uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE];
    adse_params_t prm, prm2;
    adse_agent_config_t cfg, cfg2;
    int id, bytes = 0;
    (void)state;
    fixture_header(&prm, &cfg);
    for (id = 0; id < (int)ADSE_PARAM_COUNT; ++id) {
        const adse_param_info_t *r = adse_param_info((adse_param_id_t)id);
        /* a distinct non-zero value in the upper half of the row's range */
        const double f = 0.5 + 0.5 * (double)(id + 1) / (double)(ADSE_PARAM_COUNT + 1);
        adse_param_set(&prm, (adse_param_id_t)id, (double)r->min + f * ((double)r->max - (double)r->min));
        bytes += r->type == ADSE_PT_I64 ? 8 : r->type == ADSE_PT_INT || r->type == ADSE_PT_REAL ? 4 : 1;
    }
    assert_int_equal(bytes, ADSE_REPLAY_PARAMS_SIZE);
    adse_replay_put_in_header(buf, &prm, &cfg);
    assert_int_equal(adse_replay_get_in_header(&prm2, &cfg2, buf), ADSE_REPLAY_OK);
    for (id = 0; id < (int)ADSE_PARAM_COUNT; ++id) {
        const double a = adse_param_get(&prm, (adse_param_id_t)id), b = adse_param_get(&prm2, (adse_param_id_t)id);
        if (a != b) fail_msg("parameter %s: %.9g written, %.9g read", adse_param_desc((adse_param_id_t)id)->key, a, b);
        assert_true(a != 0.0);
    }
    /* the first and last rows at their offsets */
    {
        const uint8_t *na = buf + ADSE_REPLAY_IN_HDR_params + ADSE_REPLAY_PARAMS_top_n_agents; /* int: I32 LE */
        assert_int_equal(na[0] | (na[1] << 8) | (na[2] << 16) | (na[3] << 24), prm.n_agents);
    }
    assert_int_equal(ADSE_REPLAY_PARAMS_nullspace_k_x, ADSE_REPLAY_PARAMS_SIZE - 4);
}

static void test_header_round_trip(void **state)
{
    static uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE], buf2[ADSE_REPLAY_IN_HDR_SIZE];
    adse_params_t prm, prm2;
    adse_agent_config_t cfg, cfg2;
    (void)state;
    fixture_header(&prm, &cfg);
    adse_replay_put_in_header(buf, &prm, &cfg);
    /* "ADRI", version 11 little-endian, the sizes */
    assert_memory_equal(buf, "ADRI\x0b\x00", 6);
    assert_int_equal(buf[6] | (buf[7] << 8), ADSE_REPLAY_IN_HDR_SIZE);
    assert_int_equal(buf[ADSE_REPLAY_IN_HDR_params], 5); /* n_agents: the first parameter */
    assert_int_equal(buf[ADSE_REPLAY_IN_HDR_id], 3);
    assert_int_equal(buf[ADSE_REPLAY_IN_HDR_seed], 0xEF); /* u64 little-endian */
    assert_int_equal(adse_replay_get_in_header(&prm2, &cfg2, buf), ADSE_REPLAY_OK);
    assert_int_equal(prm2.motion, ADSE_MOTION_FORMATION_ACTIVE);
    assert_true(prm2.predict_bearings);
    assert_int_equal(prm2.loc.max_substeps, 7);
    ADSE_ASSERT_NEAR(prm2.nullspace.w0, 0.125, 0.0);
    ADSE_ASSERT_NEAR(prm2.cons_outer.k_i, prm.cons_outer.k_i, 0.0);
    assert_true(cfg2.seed == cfg.seed);
    ADSE_ASSERT_V3_NEAR(cfg2.nbr[5].beta_des_in, cfg.nbr[5].beta_des_in, 0.0);
    ADSE_ASSERT_V3_NEAR(cfg2.u0_b, cfg.u0_b, 0.0);
    /* every byte reproduces (the fixture's values are exact in f32) */
    adse_replay_put_in_header(buf2, &prm2, &cfg2);
    assert_memory_equal(buf, buf2, sizeof buf);
}

static void test_record_round_trip(void **state)
{
    static adse_replay_in_t r, r2;
    static uint8_t buf[ADSE_REPLAY_IN_REC_SIZE], buf2[ADSE_REPLAY_IN_REC_SIZE];
    adse_test_rng_t rng = adse_test_rng_seeded("test_record_round_trip", 7u);
    (void)state;
    fixture_record(&r, &rng);
    adse_replay_put_in(buf, &r);
    assert_memory_equal(buf, "TICK\x29\x00\x00\x00", 8);
    assert_int_equal(adse_replay_get_in(&r2, buf, 41), ADSE_REPLAY_OK);
    assert_memory_equal(&r2.state, &r.state, sizeof r.state);
    assert_true(r2.t_us == r.t_us && r2.frame.t_us == r.frame.t_us && r2.frame.n == 4 && r2.n_rx == 3);
    assert_memory_equal(r2.frame.b, r.frame.b, sizeof r.frame.b);
    assert_memory_equal(r2.rx_len, r.rx_len, sizeof r.rx_len);
    assert_memory_equal(r2.rx, r.rx, sizeof r.rx);
    adse_replay_put_in(buf2, &r2);
    assert_memory_equal(buf, buf2, sizeof buf);
}

static void test_output_round_trip(void **state)
{
    adse_replay_out_t o, o2;
    uint8_t hdr[ADSE_REPLAY_OUT_HDR_SIZE], buf[ADSE_REPLAY_OUT_REC_SIZE], buf2[ADSE_REPLAY_OUT_REC_SIZE];
    adse_id_t id = 0;
    uint8_t n = 0;
    int k;
    (void)state;
    memset(&o, 0, sizeof o);
    o.index = 9;
    o.t_us = -5;
    o.status = -12;
    o.u_cmd_y[2] = 0.5f;
    o.pose[3] = -1.25f;
    o.n_nbrs = 6;
    o.owned_mask = 0x21;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) o.chi_hat[k] = 0.1f * (float)k;
    for (k = 0; k < ADSE_REPLAY_N_COUNTERS; ++k) o.cnt[k] = (uint32_t)(1000 * k + 1);
    adse_replay_put_out_header(hdr, 4, 6);
    assert_int_equal(adse_replay_get_out_header(&id, &n, hdr), ADSE_REPLAY_OK);
    assert_true(id == 4 && n == 6);
    adse_replay_put_out(buf, &o);
    assert_int_equal(adse_replay_get_out(&o2, buf), ADSE_REPLAY_OK);
    adse_replay_put_out(buf2, &o2);
    assert_memory_equal(buf, buf2, sizeof buf);
    assert_int_equal(o2.status, -12);
    assert_int_equal(o2.cnt[7], 7001);
}

/* ------------------------------------------------------------------ refusal */
static void test_other_versions_and_sizes_are_refused(void **state)
{
    static uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE], bad[ADSE_REPLAY_IN_HDR_SIZE];
    uint8_t ohdr[ADSE_REPLAY_OUT_HDR_SIZE], n = 77;
    adse_id_t id = 77;
    adse_params_t prm, out_prm;
    adse_agent_config_t cfg, out_cfg;
    static const size_t patch[] = {ADSE_REPLAY_IN_HDR_magic,     ADSE_REPLAY_IN_HDR_version,
                                   ADSE_REPLAY_IN_HDR_hdr_size,  ADSE_REPLAY_IN_HDR_rec_size,
                                   ADSE_REPLAY_IN_HDR_wire_size, ADSE_REPLAY_IN_HDR_fingerprint};
    size_t i;
    (void)state;
    fixture_header(&prm, &cfg);
    adse_replay_put_in_header(buf, &prm, &cfg);
    memset(&out_prm, 0xA5, sizeof out_prm);
    for (i = 0; i < sizeof patch / sizeof patch[0]; ++i) {
        memcpy(bad, buf, sizeof buf);
        bad[patch[i]] ^= 0x01u; /* version 5 -> 4, one bit of a size, the magic, the fingerprint */
        assert_int_equal(adse_replay_get_in_header(&out_prm, &out_cfg, bad), ADSE_REPLAY_E_FORMAT);
        assert_int_equal(((uint8_t *)&out_prm)[0], 0xA5); /* untouched */
    }
    memcpy(bad, buf, sizeof buf);
    bad[ADSE_REPLAY_IN_HDR_version] = 2;
    assert_int_equal(adse_replay_version(bad), 2);
    bad[ADSE_REPLAY_IN_HDR_version] = (uint8_t)ADSE_REPLAY_VERSION;
    bad[ADSE_REPLAY_IN_HDR_n_nbrs] = ADSE_MAX_NEIGHBORS + 1;
    assert_int_equal(adse_replay_get_in_header(&out_prm, &out_cfg, bad), ADSE_REPLAY_E_FIELD);
    /* the output stream: same rule */
    adse_replay_put_out_header(ohdr, 1, 2);
    ohdr[ADSE_REPLAY_OUT_HDR_version] = 2;
    assert_int_equal(adse_replay_get_out_header(&id, &n, ohdr), ADSE_REPLAY_E_FORMAT);
    assert_true(id == 77 && n == 77);
}

static void test_bad_records_are_refused(void **state)
{
    static adse_replay_in_t r, out;
    static uint8_t buf[ADSE_REPLAY_IN_REC_SIZE], bad[ADSE_REPLAY_IN_REC_SIZE];
    adse_test_rng_t rng = adse_test_rng_seeded("test_bad_records_are_refused", 8u);
    (void)state;
    fixture_record(&r, &rng);
    adse_replay_put_in(buf, &r);
    assert_int_equal(adse_replay_get_in(&out, buf, 40), ADSE_REPLAY_E_FORMAT); /* index 41, not 40 */
    memcpy(bad, buf, sizeof buf);
    bad[ADSE_REPLAY_IN_REC_sync] = 'X';
    assert_int_equal(adse_replay_get_in(&out, bad, 41), ADSE_REPLAY_E_FORMAT);
    memcpy(bad, buf, sizeof buf);
    bad[ADSE_REPLAY_IN_REC_frame + ADSE_REPLAY_FRAME_n] = ADSE_MAX_NEIGHBORS + 1;
    assert_int_equal(adse_replay_get_in(&out, bad, 41), ADSE_REPLAY_E_FIELD);
    memcpy(bad, buf, sizeof buf);
    bad[ADSE_REPLAY_IN_REC_n_rx] = ADSE_REPLAY_MAX_RX + 1;
    assert_int_equal(adse_replay_get_in(&out, bad, 41), ADSE_REPLAY_E_FIELD);
    memcpy(bad, buf, sizeof buf);
    bad[ADSE_REPLAY_IN_REC_rx_len + 2 * 2] = (uint8_t)(ADSE_REPLAY_RX_CAP + 1); /* slot 2 < n_rx: 301 bytes */
    bad[ADSE_REPLAY_IN_REC_rx_len + 2 * 2 + 1] = (uint8_t)((ADSE_REPLAY_RX_CAP + 1) >> 8);
    assert_int_equal(adse_replay_get_in(&out, bad, 41), ADSE_REPLAY_E_FIELD);
}

/* ------------------------------------------------------------------ the writer */
static void test_writer_writes_header_and_zeroed_records(void **state)
{
    static adse_replay_in_t r, back;
    static uint8_t hdr[ADSE_REPLAY_IN_HDR_SIZE], rec[ADSE_REPLAY_IN_REC_SIZE];
    char path[] = "/tmp/adse_test_replay_XXXXXX";
    adse_replay_writer_t w;
    adse_params_t prm, prm2;
    adse_agent_config_t cfg, cfg2;
    adse_test_rng_t rng = adse_test_rng_seeded("test_writer", 9u);
    FILE *f;
    const int fd = mkstemp(path);
    (void)state;
    assert_true(fd >= 0);
    close(fd);
    fixture_header(&prm, &cfg);
    fixture_record(&r, &rng);
    assert_int_equal(adse_replay_writer_open(&w, path, &prm, &cfg), 0);
    r.has_frame = false;         /* a frame the loop will not see: recorded as zeros */
    r.rx[1][r.rx_len[1]] = 0xFF; /* a byte past a frame's length */
    r.rx_len[5] = 17;            /* a slot past n_rx */
    assert_int_equal(adse_replay_writer_tick(&w, &r), 0);
    r.n_rx = ADSE_REPLAY_MAX_RX + 1;
    assert_int_equal(adse_replay_writer_tick(&w, &r), -1); /* refused, and sticky */
    r.n_rx = 0;
    assert_int_equal(adse_replay_writer_tick(&w, &r), -1);
    assert_int_equal(adse_replay_writer_close(&w), -1);
    f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(fread(hdr, 1, sizeof hdr, f), sizeof hdr);
    assert_int_equal(fread(rec, 1, sizeof rec, f), sizeof rec);
    assert_int_equal(fread(rec, 1, 1, f), 0); /* exactly one record */
    fclose(f);
    unlink(path);
    assert_int_equal(adse_replay_get_in_header(&prm2, &cfg2, hdr), ADSE_REPLAY_OK);
    assert_int_equal(adse_replay_get_in(&back, rec, 0), ADSE_REPLAY_OK); /* index = running count */
    assert_false(back.has_frame);
    assert_true(back.frame.n == 0 && back.frame.t_us == 0 && back.frame.b[0].id == 0);
    assert_int_equal(back.rx[1][r.rx_len[1]], 0);
    assert_int_equal(back.rx_len[5], 0);
    assert_memory_equal(back.rx[2], r.rx[2], r.rx_len[2]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout_sizes_of_version_11),
        cmocka_unit_test(test_put_writes_every_byte),
        cmocka_unit_test(test_params_block_follows_the_descriptors),
        cmocka_unit_test(test_header_round_trip),
        cmocka_unit_test(test_record_round_trip),
        cmocka_unit_test(test_output_round_trip),
        cmocka_unit_test(test_other_versions_and_sizes_are_refused),
        cmocka_unit_test(test_bad_records_are_refused),
        cmocka_unit_test(test_writer_writes_header_and_zeroed_records),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
