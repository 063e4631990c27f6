/*
 * replay_fmt.c - byte-exact (de)serialisation of the replay streams
 * (adse_replay.h is the normative layout). Portable C99: builds for the host
 * (writer, runner, tests) and for the target (the QEMU replay board).
 */
#include "adse_replay.h"

#include <string.h>
#include "adse_msg_lcm.h"

static void put_u8(uint8_t *b, size_t o, uint8_t v) { b[o] = v; }
static void put_u16(uint8_t *b, size_t o, uint16_t v)
{
    b[o] = (uint8_t)(v & 0xFFu);
    b[o + 1] = (uint8_t)(v >> 8);
}
static void put_u32(uint8_t *b, size_t o, uint32_t v)
{
    int k;
    for (k = 0; k < 4; ++k) b[o + (size_t)k] = (uint8_t)((v >> (8 * k)) & 0xFFu);
}
static void put_u64(uint8_t *b, size_t o, uint64_t v)
{
    int k;
    for (k = 0; k < 8; ++k) b[o + (size_t)k] = (uint8_t)((v >> (8 * k)) & 0xFFu);
}
static void put_i32(uint8_t *b, size_t o, int32_t v) { put_u32(b, o, (uint32_t)v); }
static void put_i64(uint8_t *b, size_t o, int64_t v) { put_u64(b, o, (uint64_t)v); }
static void put_f32(uint8_t *b, size_t o, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    put_u32(b, o, u);
}
static void put_f32v(uint8_t *b, size_t o, const float *v, int n)
{
    int k;
    for (k = 0; k < n; ++k) put_f32(b, o + 4u * (size_t)k, v[k]);
}

static uint8_t get_u8(const uint8_t *b, size_t o) { return b[o]; }
static uint16_t get_u16(const uint8_t *b, size_t o) { return (uint16_t)(b[o] | (b[o + 1] << 8)); }
static uint32_t get_u32(const uint8_t *b, size_t o)
{
    uint32_t v = 0;
    int k;
    for (k = 3; k >= 0; --k) v = (v << 8) | b[o + (size_t)k];
    return v;
}
static uint64_t get_u64(const uint8_t *b, size_t o)
{
    uint64_t v = 0;
    int k;
    for (k = 7; k >= 0; --k) v = (v << 8) | b[o + (size_t)k];
    return v;
}
static int32_t get_i32(const uint8_t *b, size_t o)
{
    const uint32_t u = get_u32(b, o);
    int32_t v;
    memcpy(&v, &u, sizeof v);
    return v;
}
static int64_t get_i64(const uint8_t *b, size_t o)
{
    const uint64_t u = get_u64(b, o);
    int64_t v;
    memcpy(&v, &u, sizeof v);
    return v;
}
static float get_f32(const uint8_t *b, size_t o)
{
    const uint32_t u = get_u32(b, o);
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}
static void get_f32v(float *v, const uint8_t *b, size_t o, int n)
{
    int k;
    for (k = 0; k < n; ++k) v[k] = get_f32(b, o + 4u * (size_t)k);
}

/* adse_real_t <-> f32 on the wire (the replay is a float stream by definition). */
static void put_r(uint8_t *b, size_t o, adse_real_t v) { put_f32(b, o, (float)v); }
static adse_real_t get_r(const uint8_t *b, size_t o) { return (adse_real_t)get_f32(b, o); }
static void put_v3(uint8_t *b, size_t o, adse_vec3_t v)
{
    put_r(b, o, v.x);
    put_r(b, o + 4, v.y);
    put_r(b, o + 8, v.z);
}
static adse_vec3_t get_v3(const uint8_t *b, size_t o) { return adse_v3(get_r(b, o), get_r(b, o + 4), get_r(b, o + 8)); }

void adse_replay_put_in_header(uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE], const adse_params_t *prm,
                               const adse_agent_config_t *cfg)
{
    int k;
    memset(buf, 0, ADSE_REPLAY_IN_HDR_SIZE);
    put_u32(buf, 0, ADSE_REPLAY_IN_MAGIC);
    put_u16(buf, 4, (uint16_t)ADSE_REPLAY_VERSION);
    put_u16(buf, 6, (uint16_t)ADSE_REPLAY_IN_HDR_SIZE);
    put_u32(buf, 8, (uint32_t)ADSE_REPLAY_IN_REC_SIZE);
    put_u32(buf, 12, (uint32_t)ADSE_MSG_WIRE_SIZE);
    put_u64(buf, 16, adse_msg_fingerprint());
    put_u8(buf, 24, prm->n_agents);
    put_u8(buf, 25, (uint8_t)prm->motion);
    put_u8(buf, 26, prm->predict_bearings ? 1u : 0u);
    put_i64(buf, 28, prm->tick_us);
    put_i64(buf, 36, prm->max_dt_us);
    put_i64(buf, 44, prm->max_msg_age_us);
    put_i64(buf, 52, prm->energy_window_us);
    put_r(buf, 60, prm->bearing_norm_tol);
    put_r(buf, 64, prm->bearing_zero);
    put_r(buf, 68, prm->relyaw_min_xy);
    put_r(buf, 72, prm->p);
    put_r(buf, 76, prm->lambda_floor);
    put_r(buf, 80, prm->loc.k_L);
    put_r(buf, 84, prm->loc.k_d);
    put_r(buf, 88, prm->loc.d_min);
    put_i32(buf, 92, (int32_t)prm->loc.max_substeps);
    put_r(buf, 96, prm->sfm.alpha);
    put_r(buf, 100, prm->sfm.h);
    put_r(buf, 104, prm->sfm.chi_min);
    put_r(buf, 108, prm->sfm.chi_max);
    put_r(buf, 112, prm->sfm.lambda_floor);
    put_r(buf, 116, prm->active.k_nu);
    put_r(buf, 120, prm->active.nu_star);
    put_r(buf, 124, prm->active.k_lambda);
    put_r(buf, 128, prm->cons.gamma);
    put_r(buf, 132, prm->cons.k_p);
    put_r(buf, 136, prm->cons.k_i);
    put_r(buf, 140, prm->random_turn);
    put_r(buf, 144, prm->k_F);
    put_r(buf, 148, prm->nullspace.k_w);
    put_r(buf, 152, prm->nullspace.gamma);
    put_r(buf, 156, prm->nullspace.k_lambda);
    put_r(buf, 160, prm->E_lo);
    put_r(buf, 164, prm->E_hi);
    put_u8(buf, 168, cfg->id);
    put_u8(buf, 169, cfg->n_nbrs);
    put_u64(buf, 172, cfg->seed);
    put_v3(buf, 180, cfg->pose0.p);
    put_r(buf, 192, cfg->pose0.psi);
    put_v3(buf, 196, cfg->u0_b);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        const size_t o = 208u + 16u * (size_t)k;
        put_u8(buf, o, cfg->nbr[k].id);
        put_u8(buf, o + 1, cfg->nbr[k].flags);
        put_v3(buf, o + 4, cfg->nbr[k].beta_des);
        put_v3(buf, 308u + 12u * (size_t)k, cfg->nbr[k].beta_des_in);
    }
    put_r(buf, 304, prm->nullspace.w_max);
    put_r(buf, 380, prm->nullspace.w0);
    put_r(buf, 384, prm->u_F_max);
    put_r(buf, 388, prm->cons_outer.gamma);
    put_r(buf, 392, prm->cons_outer.k_p);
    put_r(buf, 396, prm->cons_outer.k_i);
}

adse_replay_status_t adse_replay_get_in_header(adse_params_t *prm, adse_agent_config_t *cfg,
                                               const uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE])
{
    int k;
    if (get_u32(buf, 0) != ADSE_REPLAY_IN_MAGIC || get_u16(buf, 4) != ADSE_REPLAY_VERSION ||
        get_u16(buf, 6) != ADSE_REPLAY_IN_HDR_SIZE || get_u32(buf, 8) != (uint32_t)ADSE_REPLAY_IN_REC_SIZE ||
        get_u32(buf, 12) != (uint32_t)ADSE_MSG_WIRE_SIZE || get_u64(buf, 16) != adse_msg_fingerprint()) {
        return ADSE_REPLAY_E_FORMAT;
    }
    if (get_u8(buf, 169) > ADSE_MAX_NEIGHBORS) return ADSE_REPLAY_E_FIELD;
    memset(prm, 0, sizeof *prm);
    memset(cfg, 0, sizeof *cfg);
    prm->n_agents = get_u8(buf, 24);
    prm->motion = (adse_motion_t)get_u8(buf, 25);
    prm->predict_bearings = get_u8(buf, 26) != 0u;
    prm->tick_us = get_i64(buf, 28);
    prm->max_dt_us = get_i64(buf, 36);
    prm->max_msg_age_us = get_i64(buf, 44);
    prm->energy_window_us = get_i64(buf, 52);
    prm->bearing_norm_tol = get_r(buf, 60);
    prm->bearing_zero = get_r(buf, 64);
    prm->relyaw_min_xy = get_r(buf, 68);
    prm->p = get_r(buf, 72);
    prm->lambda_floor = get_r(buf, 76);
    prm->loc.k_L = get_r(buf, 80);
    prm->loc.k_d = get_r(buf, 84);
    prm->loc.d_min = get_r(buf, 88);
    prm->loc.max_substeps = (int)get_i32(buf, 92);
    prm->sfm.alpha = get_r(buf, 96);
    prm->sfm.h = get_r(buf, 100);
    prm->sfm.chi_min = get_r(buf, 104);
    prm->sfm.chi_max = get_r(buf, 108);
    prm->sfm.lambda_floor = get_r(buf, 112);
    prm->active.k_nu = get_r(buf, 116);
    prm->active.nu_star = get_r(buf, 120);
    prm->active.k_lambda = get_r(buf, 124);
    prm->cons.gamma = get_r(buf, 128);
    prm->cons.k_p = get_r(buf, 132);
    prm->cons.k_i = get_r(buf, 136);
    prm->random_turn = get_r(buf, 140);
    prm->k_F = get_r(buf, 144);
    prm->nullspace.k_w = get_r(buf, 148);
    prm->nullspace.gamma = get_r(buf, 152);
    prm->nullspace.k_lambda = get_r(buf, 156);
    prm->E_lo = get_r(buf, 160);
    prm->E_hi = get_r(buf, 164);
    cfg->id = get_u8(buf, 168);
    cfg->n_nbrs = get_u8(buf, 169);
    cfg->seed = get_u64(buf, 172);
    cfg->pose0.p = get_v3(buf, 180);
    cfg->pose0.psi = get_r(buf, 192);
    cfg->u0_b = get_v3(buf, 196);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        const size_t o = 208u + 16u * (size_t)k;
        cfg->nbr[k].id = get_u8(buf, o);
        cfg->nbr[k].flags = get_u8(buf, o + 1);
        cfg->nbr[k].beta_des = get_v3(buf, o + 4);
        cfg->nbr[k].beta_des_in = get_v3(buf, 308u + 12u * (size_t)k);
    }
    prm->nullspace.w_max = get_r(buf, 304);
    prm->nullspace.w0 = get_r(buf, 380);
    prm->u_F_max = get_r(buf, 384);
    prm->cons_outer.gamma = get_r(buf, 388);
    prm->cons_outer.k_p = get_r(buf, 392);
    prm->cons_outer.k_i = get_r(buf, 396);
    return ADSE_REPLAY_OK;
}

void adse_replay_put_in(uint8_t buf[ADSE_REPLAY_IN_REC_SIZE], const adse_replay_in_t *r)
{
    int k;
    const uint8_t nb = r->has_frame ? r->frame.n : 0u;
    memset(buf, 0, ADSE_REPLAY_IN_REC_SIZE);
    put_u32(buf, 0, ADSE_REPLAY_SYNC);
    put_u32(buf, 4, r->index);
    put_i64(buf, 8, r->t_us);
    put_u8(buf, 16, r->state_valid ? 1u : 0u);
    put_u8(buf, 17, r->has_frame ? 1u : 0u);
    put_u8(buf, 18, nb);
    put_u8(buf, 19, r->n_rx);
    put_i64(buf, 20, r->state.t_us);
    put_f32v(buf, 28, r->state.v_b, 3);
    put_f32(buf, 40, r->state.roll_rad);
    put_f32(buf, 44, r->state.pitch_rad);
    put_f32(buf, 48, r->state.yaw_rad);
    put_f32v(buf, 52, r->state.rate_b, 3);
    if (r->has_frame) {
        put_i64(buf, 64, r->frame.t_us);
        put_f32(buf, 72, r->frame.roll_rad);
        put_f32(buf, 76, r->frame.pitch_rad);
        for (k = 0; k < ADSE_MAX_NEIGHBORS && k < (int)nb; ++k) {
            const size_t o = 80u + 16u * (size_t)k;
            put_u8(buf, o, r->frame.b[k].id);
            put_f32v(buf, o + 4, r->frame.b[k].beta_b, 3);
        }
    }
    for (k = 0; k < ADSE_REPLAY_MAX_RX && k < (int)r->n_rx; ++k) {
        const size_t o = 176u + (size_t)(4 + ADSE_REPLAY_RX_CAP) * (size_t)k;
        const uint16_t len = r->rx_len[k] > ADSE_REPLAY_RX_CAP ? (uint16_t)ADSE_REPLAY_RX_CAP : r->rx_len[k];
        put_u16(buf, o, len);
        memcpy(buf + o + 4, r->rx[k], len);
    }
}

adse_replay_status_t adse_replay_get_in(adse_replay_in_t *r, const uint8_t buf[ADSE_REPLAY_IN_REC_SIZE],
                                        uint32_t expected_index)
{
    int k;
    if (get_u32(buf, 0) != ADSE_REPLAY_SYNC || get_u32(buf, 4) != expected_index) return ADSE_REPLAY_E_FORMAT;
    if (get_u8(buf, 18) > ADSE_MAX_NEIGHBORS || get_u8(buf, 19) > ADSE_REPLAY_MAX_RX) return ADSE_REPLAY_E_FIELD;
    for (k = 0; k < (int)get_u8(buf, 19); ++k) {
        if (get_u16(buf, 176u + (size_t)(4 + ADSE_REPLAY_RX_CAP) * (size_t)k) > ADSE_REPLAY_RX_CAP) {
            return ADSE_REPLAY_E_FIELD;
        }
    }
    r->index = expected_index;
    r->t_us = get_i64(buf, 8);
    r->state_valid = get_u8(buf, 16) != 0u;
    r->has_frame = get_u8(buf, 17) != 0u;
    r->frame.n = get_u8(buf, 18);
    r->n_rx = get_u8(buf, 19);
    r->state.t_us = get_i64(buf, 20);
    get_f32v(r->state.v_b, buf, 28, 3);
    r->state.roll_rad = get_f32(buf, 40);
    r->state.pitch_rad = get_f32(buf, 44);
    r->state.yaw_rad = get_f32(buf, 48);
    get_f32v(r->state.rate_b, buf, 52, 3);
    r->frame.t_us = get_i64(buf, 64);
    r->frame.roll_rad = get_f32(buf, 72);
    r->frame.pitch_rad = get_f32(buf, 76);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        const size_t o = 80u + 16u * (size_t)k;
        r->frame.b[k].id = get_u8(buf, o);
        get_f32v(r->frame.b[k].beta_b, buf, o + 4, 3);
    }
    for (k = 0; k < ADSE_REPLAY_MAX_RX; ++k) {
        const size_t o = 176u + (size_t)(4 + ADSE_REPLAY_RX_CAP) * (size_t)k;
        r->rx_len[k] = get_u16(buf, o);
        memcpy(r->rx[k], buf + o + 4, ADSE_REPLAY_RX_CAP);
    }
    return ADSE_REPLAY_OK;
}

void adse_replay_put_out_header(uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE], uint8_t agent_id, uint8_t n_nbrs)
{
    memset(buf, 0, ADSE_REPLAY_OUT_HDR_SIZE);
    put_u32(buf, 0, ADSE_REPLAY_OUT_MAGIC);
    put_u16(buf, 4, (uint16_t)ADSE_REPLAY_VERSION);
    put_u16(buf, 6, (uint16_t)ADSE_REPLAY_OUT_HDR_SIZE);
    put_u32(buf, 8, (uint32_t)ADSE_REPLAY_OUT_REC_SIZE);
    put_u8(buf, 12, agent_id);
    put_u8(buf, 13, n_nbrs);
}

adse_replay_status_t adse_replay_get_out_header(uint8_t *agent_id, uint8_t *n_nbrs,
                                                const uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE])
{
    if (get_u32(buf, 0) != ADSE_REPLAY_OUT_MAGIC || get_u16(buf, 4) != ADSE_REPLAY_VERSION ||
        get_u16(buf, 6) != ADSE_REPLAY_OUT_HDR_SIZE || get_u32(buf, 8) != ADSE_REPLAY_OUT_REC_SIZE) {
        return ADSE_REPLAY_E_FORMAT;
    }
    *agent_id = get_u8(buf, 12);
    *n_nbrs = get_u8(buf, 13);
    return ADSE_REPLAY_OK;
}

void adse_replay_put_out(uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE], const adse_replay_out_t *r)
{
    int k;
    memset(buf, 0, ADSE_REPLAY_OUT_REC_SIZE);
    put_u32(buf, 0, ADSE_REPLAY_SYNC);
    put_u32(buf, 4, r->index);
    put_i64(buf, 8, r->t_us);
    put_i32(buf, 16, r->status);
    put_f32v(buf, 20, r->u_cmd_y, 3);
    put_f32(buf, 32, r->w_cmd);
    put_f32v(buf, 36, r->pose, 4);
    put_f32(buf, 52, r->lambda_bar);
    put_u8(buf, 56, r->n_nbrs);
    put_u8(buf, 57, r->owned_mask);
    put_u8(buf, 58, r->sfm_mask);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) put_u8(buf, 60u + (size_t)k, r->nbr_id[k]);
    put_f32v(buf, 68, r->chi_hat, ADSE_MAX_NEIGHBORS);
    for (k = 0; k < 8; ++k) put_u32(buf, 92u + 4u * (size_t)k, r->cnt[k]);
}

adse_replay_status_t adse_replay_get_out(adse_replay_out_t *r, const uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE])
{
    int k;
    if (get_u32(buf, 0) != ADSE_REPLAY_SYNC || get_u8(buf, 56) > ADSE_MAX_NEIGHBORS) return ADSE_REPLAY_E_FORMAT;
    r->index = get_u32(buf, 4);
    r->t_us = get_i64(buf, 8);
    r->status = get_i32(buf, 16);
    get_f32v(r->u_cmd_y, buf, 20, 3);
    r->w_cmd = get_f32(buf, 32);
    get_f32v(r->pose, buf, 36, 4);
    r->lambda_bar = get_f32(buf, 52);
    r->n_nbrs = get_u8(buf, 56);
    r->owned_mask = get_u8(buf, 57);
    r->sfm_mask = get_u8(buf, 58);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) r->nbr_id[k] = get_u8(buf, 60u + (size_t)k);
    get_f32v(r->chi_hat, buf, 68, ADSE_MAX_NEIGHBORS);
    for (k = 0; k < 8; ++k) r->cnt[k] = get_u32(buf, 92u + 4u * (size_t)k);
    return ADSE_REPLAY_OK;
}
