/*
 * replay_fmt.c - byte-exact (de)serialisation of the replay streams, generated
 * from the tables of adse_replay.h (the normative layout). Portable C99:
 * builds for the host (writer, runner, tests) and for the target (the QEMU
 * replay board).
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
/* the signed and float fields: the bits of the unsigned field of their width */
static int32_t get_i32(const uint8_t *b, size_t o)
{
    const uint32_t u = get_u32(b, o);
    int32_t v;
    return *(int32_t *)memcpy(&v, &u, sizeof v);
}
static int64_t get_i64(const uint8_t *b, size_t o)
{
    const uint64_t u = get_u64(b, o);
    int64_t v;
    return *(int64_t *)memcpy(&v, &u, sizeof v);
}
static float get_f32(const uint8_t *b, size_t o)
{
    const uint32_t u = get_u32(b, o);
    float v;
    return *(float *)memcpy(&v, &u, sizeof v);
}

/* ------------------------------------------------------------------ one element per wire type */
#define PUT_U8(b, o, v) put_u8(b, o, v)
#define PUT_BOOL(b, o, v) put_u8(b, o, (v) ? 1u : 0u)
#define PUT_U16(b, o, v) put_u16(b, o, v)
#define PUT_U32(b, o, v) put_u32(b, o, v)
#define PUT_I32(b, o, v) put_i32(b, o, (int32_t)(v))
#define PUT_U64(b, o, v) put_u64(b, o, v)
#define PUT_I64(b, o, v) put_i64(b, o, v)
#define PUT_F32(b, o, v) put_f32(b, o, v)
#define PUT_REAL(b, o, v) put_f32(b, o, (float)(v))
#define PUT_PARAMS(b, o, v) put_params(b, o, &(v))
#define PUT_NBR(b, o, v) put_nbr(b, o, &(v))
#define PUT_STATE(b, o, v) put_state(b, o, &(v))
#define PUT_BEARING(b, o, v) put_bearing(b, o, &(v))
#define PUT_FRAME(b, o, v) put_frame(b, o, &(v))

#define GET_U8(b, o, v) (v) = get_u8(b, o)
#define GET_BOOL(b, o, v) (v) = get_u8(b, o) != 0u
#define GET_U16(b, o, v) (v) = get_u16(b, o)
#define GET_U32(b, o, v) (v) = get_u32(b, o)
#define GET_I32(b, o, v) (v) = get_i32(b, o)
#define GET_U64(b, o, v) (v) = get_u64(b, o)
#define GET_I64(b, o, v) (v) = get_i64(b, o)
#define GET_F32(b, o, v) (v) = get_f32(b, o)
#define GET_REAL(b, o, v) (v) = (adse_real_t)get_f32(b, o)
#define GET_PARAMS(b, o, v) get_params(&(v), b, o)
#define GET_NBR(b, o, v) get_nbr(&(v), b, o)
#define GET_STATE(b, o, v) get_state(&(v), b, o)
#define GET_BEARING(b, o, v) get_bearing(&(v), b, o)
#define GET_FRAME(b, o, v) get_frame(&(v), b, o)

/* One table row: its `n` elements at the row's offset (+ o, where the table is embedded). */
#define ELEM_AT(t, name, type) (o + (size_t)t##_##name + (size_t)ADSE_REPLAY_WIRE_##type * k)
#define PUT_ROW(t, name, type, n, lv)                                                                                  \
    for (k = 0; k < (size_t)(n); ++k) PUT_##type(b, ELEM_AT(t, name, type), lv);
#define GET_ROW(t, name, type, n, lv)                                                                                  \
    for (k = 0; k < (size_t)(n); ++k) GET_##type(b, ELEM_AT(t, name, type), lv);

/* put_<fn>/get_<fn> of an embedded table over *r of type ctype (a type name: it cannot be
 * parenthesized, hence the NOLINT). */
/* NOLINTBEGIN(bugprone-macro-parentheses) */
#define TABLE_CODEC(fn, TABLE, t, ctype)                                                                               \
    static void put_##fn(uint8_t *b, size_t o, const ctype *r)                                                         \
    {                                                                                                                  \
        size_t k;                                                                                                      \
        TABLE(PUT_ROW, t)                                                                                              \
    }                                                                                                                  \
    static void get_##fn(ctype *r, const uint8_t *b, size_t o)                                                         \
    {                                                                                                                  \
        size_t k;                                                                                                      \
        TABLE(GET_ROW, t)                                                                                              \
    }
/* NOLINTEND(bugprone-macro-parentheses) */

/*
 * The parameter block: one loop over lib's parameter descriptors, table order
 * (adse_replay.h). Members are reached through their offsets, as in params.c.
 */
static void put_params(uint8_t *b, size_t o, const adse_params_t *prm)
{
    int id;
    for (id = 0; id < (int)ADSE_PARAM_COUNT; ++id) {
        const adse_param_info_t *r = adse_param_info((adse_param_id_t)id);
        const void *at = (const unsigned char *)prm + r->offset;
        switch ((adse_param_type_t)r->type) {
        case ADSE_PT_U8:
            put_u8(b, o, *(const uint8_t *)at);
            o += ADSE_REPLAY_WIRE_U8;
            break;
        case ADSE_PT_BOOL:
            put_u8(b, o, *(const bool *)at ? 1u : 0u);
            o += ADSE_REPLAY_WIRE_BOOL;
            break;
        case ADSE_PT_MOTION:
            put_u8(b, o, (uint8_t) * (const adse_motion_t *)at);
            o += ADSE_REPLAY_WIRE_MOTION;
            break;
        case ADSE_PT_INT:
            put_i32(b, o, (int32_t) * (const int *)at);
            o += ADSE_REPLAY_WIRE_INT;
            break;
        case ADSE_PT_I64:
            put_i64(b, o, *(const int64_t *)at);
            o += ADSE_REPLAY_WIRE_I64;
            break;
        case ADSE_PT_REAL:
        default:
            put_f32(b, o, (float)*(const adse_real_t *)at);
            o += ADSE_REPLAY_WIRE_REAL;
            break;
        }
    }
}

static void get_params(adse_params_t *prm, const uint8_t *b, size_t o)
{
    int id;
    for (id = 0; id < (int)ADSE_PARAM_COUNT; ++id) {
        const adse_param_info_t *r = adse_param_info((adse_param_id_t)id);
        void *at = (unsigned char *)prm + r->offset;
        switch ((adse_param_type_t)r->type) {
        case ADSE_PT_U8:
            *(uint8_t *)at = get_u8(b, o);
            o += ADSE_REPLAY_WIRE_U8;
            break;
        case ADSE_PT_BOOL:
            *(bool *)at = get_u8(b, o) != 0u;
            o += ADSE_REPLAY_WIRE_BOOL;
            break;
        case ADSE_PT_MOTION:
            *(adse_motion_t *)at = (adse_motion_t)get_u8(b, o);
            o += ADSE_REPLAY_WIRE_MOTION;
            break;
        case ADSE_PT_INT:
            *(int *)at = (int)get_i32(b, o);
            o += ADSE_REPLAY_WIRE_INT;
            break;
        case ADSE_PT_I64:
            *(int64_t *)at = get_i64(b, o);
            o += ADSE_REPLAY_WIRE_I64;
            break;
        case ADSE_PT_REAL:
        default:
            *(adse_real_t *)at = (adse_real_t)get_f32(b, o);
            o += ADSE_REPLAY_WIRE_REAL;
            break;
        }
    }
}

/* A top-level table over buf (offset 0); the framing rows read/write the local f. */
#define PUT_TABLE(TABLE, t)                                                                                            \
    do {                                                                                                               \
        uint8_t *const b = buf;                                                                                        \
        const size_t o = 0;                                                                                            \
        size_t k;                                                                                                      \
        TABLE(PUT_ROW, t)                                                                                              \
    } while (0)
#define GET_TABLE(TABLE, t)                                                                                            \
    do {                                                                                                               \
        frame_t f;                                                                                                     \
        const uint8_t *const b = buf;                                                                                  \
        const size_t o = 0;                                                                                            \
        size_t k;                                                                                                      \
        TABLE(GET_ROW, t)                                                                                              \
        (void)f;                                                                                                       \
    } while (0)

TABLE_CODEC(nbr, ADSE_REPLAY_NBR_TABLE, ADSE_REPLAY_NBR, adse_nbr_config_t)
TABLE_CODEC(state, ADSE_REPLAY_STATE_TABLE, ADSE_REPLAY_STATE, adse_sensor_state_t)
TABLE_CODEC(bearing, ADSE_REPLAY_BEARING_TABLE, ADSE_REPLAY_BEARING, adse_sensor_bearing_t)
TABLE_CODEC(frame, ADSE_REPLAY_FRAME_TABLE, ADSE_REPLAY_FRAME, adse_sensor_frame_t)

/* The framing words of headers and records (the tables' f.* rows). */
typedef struct {
    uint32_t magic, rec_size, wire_size, sync;
    uint16_t version, hdr_size;
    uint64_t fingerprint;
} frame_t;

static frame_t framing(uint32_t magic, uint16_t hdr_size, uint32_t rec_size)
{
    frame_t f;
    f.magic = magic;
    f.version = (uint16_t)ADSE_REPLAY_VERSION;
    f.hdr_size = hdr_size;
    f.rec_size = rec_size;
    f.wire_size = (uint32_t)ADSE_MSG_WIRE_SIZE;
    f.fingerprint = adse_msg_fingerprint();
    f.sync = ADSE_REPLAY_SYNC;
    return f;
}

/* Both headers open with magic, version, header size, record size. */
typedef char
    version_at_4_in_both_headers[(ADSE_REPLAY_IN_HDR_version == 4 && ADSE_REPLAY_OUT_HDR_version == 4) ? 1 : -1];

static bool framing_ok(const uint8_t *b, uint32_t magic, uint16_t hdr_size, uint32_t rec_size)
{
    return get_u32(b, ADSE_REPLAY_IN_HDR_magic) == magic &&
           get_u16(b, ADSE_REPLAY_IN_HDR_version) == ADSE_REPLAY_VERSION &&
           get_u16(b, ADSE_REPLAY_IN_HDR_hdr_size) == hdr_size && get_u32(b, ADSE_REPLAY_IN_HDR_rec_size) == rec_size;
}

uint16_t adse_replay_version(const uint8_t *hdr) { return get_u16(hdr, ADSE_REPLAY_IN_HDR_version); }

/* ------------------------------------------------------------------ input stream */
void adse_replay_put_in_header(uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE], const adse_params_t *prm,
                               const adse_agent_config_t *cfg)
{
    const frame_t f = framing(ADSE_REPLAY_IN_MAGIC, ADSE_REPLAY_IN_HDR_SIZE, ADSE_REPLAY_IN_REC_SIZE);
    PUT_TABLE(ADSE_REPLAY_IN_HDR_TABLE, ADSE_REPLAY_IN_HDR);
}

adse_replay_status_t adse_replay_get_in_header(adse_params_t *prm, adse_agent_config_t *cfg,
                                               const uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE])
{
    if (!framing_ok(buf, ADSE_REPLAY_IN_MAGIC, ADSE_REPLAY_IN_HDR_SIZE, ADSE_REPLAY_IN_REC_SIZE) ||
        get_u32(buf, ADSE_REPLAY_IN_HDR_wire_size) != (uint32_t)ADSE_MSG_WIRE_SIZE ||
        get_u64(buf, ADSE_REPLAY_IN_HDR_fingerprint) != adse_msg_fingerprint()) {
        return ADSE_REPLAY_E_FORMAT;
    }
    if (get_u8(buf, ADSE_REPLAY_IN_HDR_n_nbrs) > ADSE_MAX_NEIGHBORS) return ADSE_REPLAY_E_FIELD;
    memset(prm, 0, sizeof *prm);
    memset(cfg, 0, sizeof *cfg);
    GET_TABLE(ADSE_REPLAY_IN_HDR_TABLE, ADSE_REPLAY_IN_HDR);
    return ADSE_REPLAY_OK;
}

void adse_replay_put_in(uint8_t buf[ADSE_REPLAY_IN_REC_SIZE], const adse_replay_in_t *r)
{
    const frame_t f = framing(ADSE_REPLAY_IN_MAGIC, ADSE_REPLAY_IN_HDR_SIZE, ADSE_REPLAY_IN_REC_SIZE);
    PUT_TABLE(ADSE_REPLAY_IN_REC_TABLE, ADSE_REPLAY_IN_REC);
}

adse_replay_status_t adse_replay_get_in(adse_replay_in_t *r, const uint8_t buf[ADSE_REPLAY_IN_REC_SIZE],
                                        uint32_t expected_index)
{
    const uint8_t n_rx = get_u8(buf, ADSE_REPLAY_IN_REC_n_rx);
    size_t j;
    if (get_u32(buf, ADSE_REPLAY_IN_REC_sync) != ADSE_REPLAY_SYNC ||
        get_u32(buf, ADSE_REPLAY_IN_REC_index) != expected_index) {
        return ADSE_REPLAY_E_FORMAT;
    }
    if (get_u8(buf, ADSE_REPLAY_IN_REC_frame + ADSE_REPLAY_FRAME_n) > ADSE_MAX_NEIGHBORS || n_rx > ADSE_REPLAY_MAX_RX) {
        return ADSE_REPLAY_E_FIELD;
    }
    for (j = 0; j < n_rx; ++j) {
        if (get_u16(buf, ADSE_REPLAY_IN_REC_rx_len + 2u * j) > ADSE_REPLAY_RX_CAP) return ADSE_REPLAY_E_FIELD;
    }
    GET_TABLE(ADSE_REPLAY_IN_REC_TABLE, ADSE_REPLAY_IN_REC);
    return ADSE_REPLAY_OK;
}

/* ------------------------------------------------------------------ output stream */
void adse_replay_put_out_header(uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE], adse_id_t agent_id_v, uint8_t n_nbrs_v)
{
    const frame_t f = framing(ADSE_REPLAY_OUT_MAGIC, ADSE_REPLAY_OUT_HDR_SIZE, ADSE_REPLAY_OUT_REC_SIZE);
    const adse_id_t *const agent_id = &agent_id_v;
    const uint8_t *const n_nbrs = &n_nbrs_v;
    PUT_TABLE(ADSE_REPLAY_OUT_HDR_TABLE, ADSE_REPLAY_OUT_HDR);
}

adse_replay_status_t adse_replay_get_out_header(adse_id_t *agent_id, uint8_t *n_nbrs,
                                                const uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE])
{
    if (!framing_ok(buf, ADSE_REPLAY_OUT_MAGIC, ADSE_REPLAY_OUT_HDR_SIZE, ADSE_REPLAY_OUT_REC_SIZE)) {
        return ADSE_REPLAY_E_FORMAT;
    }
    GET_TABLE(ADSE_REPLAY_OUT_HDR_TABLE, ADSE_REPLAY_OUT_HDR);
    return ADSE_REPLAY_OK;
}

void adse_replay_put_out(uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE], const adse_replay_out_t *r)
{
    const frame_t f = framing(ADSE_REPLAY_OUT_MAGIC, ADSE_REPLAY_OUT_HDR_SIZE, ADSE_REPLAY_OUT_REC_SIZE);
    PUT_TABLE(ADSE_REPLAY_OUT_REC_TABLE, ADSE_REPLAY_OUT_REC);
}

adse_replay_status_t adse_replay_get_out(adse_replay_out_t *r, const uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE])
{
    if (get_u32(buf, ADSE_REPLAY_OUT_REC_sync) != ADSE_REPLAY_SYNC) return ADSE_REPLAY_E_FORMAT;
    if (get_u8(buf, ADSE_REPLAY_OUT_REC_n_nbrs) > ADSE_MAX_NEIGHBORS) return ADSE_REPLAY_E_FIELD;
    GET_TABLE(ADSE_REPLAY_OUT_REC_TABLE, ADSE_REPLAY_OUT_REC);
    return ADSE_REPLAY_OK;
}
