/*
 * adse_replay.h - the replay stream format: the inputs one agent's loop saw,
 * tick by tick (recorded from host_sim), and the outputs it produced.
 *
 * Two files, both little-endian, both "header + N fixed-size records":
 *
 *   input stream   (host_sim -> replay)    magic "ADRI", header ADSE_REPLAY_IN_HDR_SIZE,
 *                                          records ADSE_REPLAY_IN_REC_SIZE
 *   output stream  (replay -> comparison)  magic "ADRO", header ADSE_REPLAY_OUT_HDR_SIZE,
 *                                          records ADSE_REPLAY_OUT_REC_SIZE
 *
 * The tables below ARE the layout: each row X(t, name, type, count, lvalue) is
 * one field of `count` elements of `type`, written in row order with no
 * padding and no hole, so a field's byte offset is the sum of the sizes of the
 * rows above it (the enums ADSE_REPLAY_<TABLE>_<name> hold them;
 * tests/codec/test_replay.c prints and checks them). A row whose type is
 * another table (STATE, FRAME, BEARING, NBR, PARAMS) embeds that table
 * `count` times; the parameter block is lib's parameter table (below).
 * Nothing else touches the bytes: replay_fmt.c generates the (de)serialisers
 * from these tables.
 *
 * Wire types: U8 U16 U32 U64, I32 I64 two's complement, F32 IEEE-754
 * binary32, BOOL one byte 0/1, REAL adse_real_t in memory and F32 on the wire
 * (the replay is a float stream by definition).
 *
 * Reader's rule: refuse a file whose magic, version, header size or record
 * size (and, for the input, the LCM wire size and fingerprint) differ from
 * this build's (ADSE_REPLAY_E_FORMAT; adse_replay_version names the version
 * found); a trailing partial record is an error too. A new field = a new
 * version.
 *
 * Version 3 (v2: the same content with holes and five parameters appended
 * after the configuration): every table in field order; the parameter block
 * is adse_params_t in declaration order; the record's bearings are in the
 * body frame exactly as the camera measured them.
 *
 * Input stream: the agent's HAL view (adse_sensor.h): own velocity in the body
 * frame, attitude (R_w_b = Rz(yaw) Ry(pitch) Rx(roll)), body rates, camera
 * bearings in the body frame, received frames as the raw LCM bytes (rx_len =
 * the frame's byte count as received, up to ADSE_REPLAY_RX_CAP, so hostile
 * frames can be recorded). t_us = what adse_hal_time_us() returns during the
 * tick. The writer zeroes the frame when has_frame is 0, bearings >= frame.n
 * and rx slots >= n_rx.
 * Output stream: the loop's report; when status < 0 the pose/chi fields
 * repeat the agent's state (unchanged by the step); chi_hat is 0 when the
 * edge is not owned or its SfM not active.
 */
#ifndef ADSE_REPLAY_H
#define ADSE_REPLAY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse/params.h"
#include "adse_sensor.h"

#define ADSE_REPLAY_VERSION 11u
#define ADSE_REPLAY_IN_MAGIC 0x49524441u  /* "ADRI" as a little-endian u32 */
#define ADSE_REPLAY_OUT_MAGIC 0x4F524441u /* "ADRO" */
#define ADSE_REPLAY_SYNC 0x4B434954u      /* "TICK" */

#define ADSE_REPLAY_MAX_RX 8                               /* received frames per tick that a record can hold */
#define ADSE_REPLAY_RX_CAP (120 + 30 * ADSE_MAX_NEIGHBORS) /* bytes per recorded frame (>= ADSE_MSG_WIRE_SIZE): 300 */
#define ADSE_REPLAY_N_COUNTERS 8                           /* loop counters in an output record */

typedef enum {
    ADSE_REPLAY_OK = 0,
    ADSE_REPLAY_E_FORMAT = -1, /* magic, version or sizes differ; or a record's sync/index is wrong */
    ADSE_REPLAY_E_FIELD = -2   /* a count exceeds its maximum */
} adse_replay_status_t;

/* One tick of input, exactly what the HAL hands the loop. */
typedef struct {
    uint32_t index;
    int64_t t_us;
    bool state_valid;
    adse_sensor_state_t state;
    bool has_frame;
    adse_sensor_frame_t frame;
    uint8_t n_rx;
    uint16_t rx_len[ADSE_REPLAY_MAX_RX];
    uint8_t rx[ADSE_REPLAY_MAX_RX][ADSE_REPLAY_RX_CAP];
} adse_replay_in_t;

/* One tick of output. */
typedef struct {
    uint32_t index;
    int64_t t_us;
    int32_t status; /* adse_status_t */
    float u_cmd_y[3];
    float w_cmd;
    float pose[4]; /* x y z psi */
    float lambda_bar;
    uint8_t n_nbrs;
    uint32_t owned_mask, sfm_mask; /* bit k: neighbour slot k owned / SfM active */
    adse_id_t nbr_id[ADSE_MAX_NEIGHBORS];
    float chi_hat[ADSE_MAX_NEIGHBORS];
    uint32_t cnt[ADSE_REPLAY_N_COUNTERS]; /* loop counters: rx, rx_size, rx_decode, rx_invalid,
                                             rx_superseded, steps_rejected, frame_bad, tx_fail */
} adse_replay_out_t;

/* ------------------------------------------------------------------ the tables */
/* Element k of an adse_vec3_t as an lvalue (x, y, z). */
#define ADSE_REPLAY_V3(v, k) (*((k) == 0 ? &(v).x : (k) == 1 ? &(v).y : &(v).z))

/* Framing words (f: replay_fmt.c's frame_t) open every header and record. */
/* clang-format off */
#define ADSE_REPLAY_IN_HDR_TABLE(X, t) \
    X(t, magic,        U32,    1, f.magic) \
    X(t, version,      U16,    1, f.version) \
    X(t, hdr_size,     U16,    1, f.hdr_size) \
    X(t, rec_size,     U32,    1, f.rec_size) \
    X(t, wire_size,    U32,    1, f.wire_size)   /* ADSE_MSG_WIRE_SIZE */ \
    X(t, fingerprint,  U64,    1, f.fingerprint) /* LCM fingerprint of adse.agent_msg */ \
    X(t, params,       PARAMS, 1, *prm) \
    X(t, id,           U16,    1, cfg->id)       /* adse_agent_config_t from here */ \
    X(t, n_nbrs,       U8,     1, cfg->n_nbrs) \
    X(t, nbr,          NBR,    ADSE_MAX_NEIGHBORS, cfg->nbr[k]) \
    X(t, pose0_p,      REAL,   3, ADSE_REPLAY_V3(cfg->pose0.p, k)) \
    X(t, pose0_psi,    REAL,   1, cfg->pose0.psi) \
    X(t, u0_b,         REAL,   3, ADSE_REPLAY_V3(cfg->u0_b, k)) \
    X(t, seed,         U64,    1, cfg->seed)
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_NBR_TABLE(X, t) \
    X(t, id,           U16,    1, r->id) \
    X(t, flags,        U8,     1, r->flags) \
    X(t, beta_des,     REAL,   3, ADSE_REPLAY_V3(r->beta_des, k)) \
    X(t, beta_des_in,  REAL,   3, ADSE_REPLAY_V3(r->beta_des_in, k))
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_IN_REC_TABLE(X, t) \
    X(t, sync,         U32,    1, f.sync) \
    X(t, index,        U32,    1, r->index) \
    X(t, t_us,         I64,    1, r->t_us) \
    X(t, state_valid,  BOOL,   1, r->state_valid) \
    X(t, state,        STATE,  1, r->state) \
    X(t, has_frame,    BOOL,   1, r->has_frame) \
    X(t, frame,        FRAME,  1, r->frame) \
    X(t, n_rx,         U8,     1, r->n_rx) \
    X(t, rx_len,       U16,    ADSE_REPLAY_MAX_RX, r->rx_len[k]) \
    X(t, rx,           U8,     ADSE_REPLAY_MAX_RX * ADSE_REPLAY_RX_CAP, \
                               r->rx[k / ADSE_REPLAY_RX_CAP][k % ADSE_REPLAY_RX_CAP])
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_STATE_TABLE(X, t) \
    X(t, t_us,         I64,    1, r->t_us) \
    X(t, v_b,          F32,    3, r->v_b[k]) \
    X(t, roll_rad,     F32,    1, r->roll_rad) \
    X(t, pitch_rad,    F32,    1, r->pitch_rad) \
    X(t, yaw_rad,      F32,    1, r->yaw_rad) \
    X(t, rate_b,       F32,    3, r->rate_b[k])
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_FRAME_TABLE(X, t) \
    X(t, t_us,         I64,    1, r->t_us) \
    X(t, roll_rad,     F32,    1, r->roll_rad) \
    X(t, pitch_rad,    F32,    1, r->pitch_rad) \
    X(t, n,            U8,     1, r->n) \
    X(t, b,            BEARING, ADSE_MAX_NEIGHBORS, r->b[k])
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_BEARING_TABLE(X, t) \
    X(t, id,           U16,    1, r->id) \
    X(t, beta_b,       F32,    3, r->beta_b[k])
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_OUT_HDR_TABLE(X, t) \
    X(t, magic,        U32,    1, f.magic) \
    X(t, version,      U16,    1, f.version) \
    X(t, hdr_size,     U16,    1, f.hdr_size) \
    X(t, rec_size,     U32,    1, f.rec_size) \
    X(t, agent_id,     U16,    1, *agent_id) \
    X(t, n_nbrs,       U8,     1, *n_nbrs)
/* clang-format on */

/* clang-format off */
#define ADSE_REPLAY_OUT_REC_TABLE(X, t) \
    X(t, sync,         U32,    1, f.sync) \
    X(t, index,        U32,    1, r->index) \
    X(t, t_us,         I64,    1, r->t_us) \
    X(t, status,       I32,    1, r->status) \
    X(t, u_cmd_y,      F32,    3, r->u_cmd_y[k]) \
    X(t, w_cmd,        F32,    1, r->w_cmd) \
    X(t, pose,         F32,    4, r->pose[k]) \
    X(t, lambda_bar,   F32,    1, r->lambda_bar) \
    X(t, n_nbrs,       U8,     1, r->n_nbrs) \
    X(t, owned_mask,   U32,    1, r->owned_mask) \
    X(t, sfm_mask,     U32,    1, r->sfm_mask) \
    X(t, nbr_id,       U16,    ADSE_MAX_NEIGHBORS, r->nbr_id[k]) \
    X(t, chi_hat,      F32,    ADSE_MAX_NEIGHBORS, r->chi_hat[k]) \
    X(t, cnt,          U32,    ADSE_REPLAY_N_COUNTERS, r->cnt[k])
/* clang-format on */

/*
 * The parameter block (row type PARAMS above) is lib's parameter table
 * (adse/params.h, ADSE_PARAMS_TABLE): every row in table order, each as its
 * type's wire type (U8, BOOL, MOTION as one byte, INT as I32, I64, REAL as
 * F32). replay_fmt.c walks the runtime descriptors (adse_param_info), so a new
 * parameter needs no edit here; it changes the header size, which is a new
 * version: bump ADSE_REPLAY_VERSION (test_replay's size check fails until then).
 * Field offsets: ADSE_REPLAY_PARAMS_<group>_<name>.
 */

/* ------------------------------------------------------------------ offsets and sizes */
/* Bytes of one element of each wire type; a table's type is the table's size. */
#define ADSE_REPLAY_WIRE_U8 1
#define ADSE_REPLAY_WIRE_BOOL 1
#define ADSE_REPLAY_WIRE_MOTION 1
#define ADSE_REPLAY_WIRE_U16 2
#define ADSE_REPLAY_WIRE_U32 4
#define ADSE_REPLAY_WIRE_I32 4
#define ADSE_REPLAY_WIRE_INT 4
#define ADSE_REPLAY_WIRE_F32 4
#define ADSE_REPLAY_WIRE_REAL 4
#define ADSE_REPLAY_WIRE_U64 8
#define ADSE_REPLAY_WIRE_I64 8
#define ADSE_REPLAY_WIRE_PARAMS ADSE_REPLAY_PARAMS_SIZE
#define ADSE_REPLAY_WIRE_NBR ADSE_REPLAY_NBR_SIZE
#define ADSE_REPLAY_WIRE_STATE ADSE_REPLAY_STATE_SIZE
#define ADSE_REPLAY_WIRE_BEARING ADSE_REPLAY_BEARING_SIZE
#define ADSE_REPLAY_WIRE_FRAME ADSE_REPLAY_FRAME_SIZE

/* ADSE_REPLAY_<T>_<name> = offset of the field in table T; ADSE_REPLAY_<T>_SIZE = its size. */
#define ADSE_REPLAY_OFFSET_ROW(t, name, type, n, lv)                                                                   \
    t##_##name, t##_##name##_last = t##_##name + ADSE_REPLAY_WIRE_##type * (n)-1,
#define ADSE_REPLAY_PARAM_OFFSET_ROW(g, type, n, k, d, lo, hi, u, doc)                                                 \
    ADSE_REPLAY_OFFSET_ROW(ADSE_REPLAY_PARAMS, g##_##n, type, 1, -)
enum { ADSE_PARAMS_TABLE(ADSE_REPLAY_PARAM_OFFSET_ROW) ADSE_REPLAY_PARAMS_SIZE };
enum { ADSE_REPLAY_NBR_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_NBR) ADSE_REPLAY_NBR_SIZE };
enum { ADSE_REPLAY_STATE_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_STATE) ADSE_REPLAY_STATE_SIZE };
enum { ADSE_REPLAY_BEARING_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_BEARING) ADSE_REPLAY_BEARING_SIZE };
enum { ADSE_REPLAY_FRAME_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_FRAME) ADSE_REPLAY_FRAME_SIZE };
enum { ADSE_REPLAY_IN_HDR_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_IN_HDR) ADSE_REPLAY_IN_HDR_SIZE };
enum { ADSE_REPLAY_IN_REC_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_IN_REC) ADSE_REPLAY_IN_REC_SIZE };
enum { ADSE_REPLAY_OUT_HDR_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_OUT_HDR) ADSE_REPLAY_OUT_HDR_SIZE };
enum { ADSE_REPLAY_OUT_REC_TABLE(ADSE_REPLAY_OFFSET_ROW, ADSE_REPLAY_OUT_REC) ADSE_REPLAY_OUT_REC_SIZE };

/* ------------------------------------------------------------------ serialisers */
/* buf has exactly the documented size. put_* write every byte; get_* return ADSE_REPLAY_*
 * and write *out only on success. */
void adse_replay_put_in_header(uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE], const adse_params_t *prm,
                               const adse_agent_config_t *cfg);
adse_replay_status_t adse_replay_get_in_header(adse_params_t *prm, adse_agent_config_t *cfg,
                                               const uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE]);
/* Every field as is (the writer zeroes the unused parts first, see above). */
void adse_replay_put_in(uint8_t buf[ADSE_REPLAY_IN_REC_SIZE], const adse_replay_in_t *r);
/* Checks the sync word and that the record's index == expected_index (E_FORMAT), the counts (E_FIELD). */
adse_replay_status_t adse_replay_get_in(adse_replay_in_t *r, const uint8_t buf[ADSE_REPLAY_IN_REC_SIZE],
                                        uint32_t expected_index);

void adse_replay_put_out_header(uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE], adse_id_t agent_id, uint8_t n_nbrs);
adse_replay_status_t adse_replay_get_out_header(adse_id_t *agent_id, uint8_t *n_nbrs,
                                                const uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE]);
void adse_replay_put_out(uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE], const adse_replay_out_t *r);
adse_replay_status_t adse_replay_get_out(adse_replay_out_t *r, const uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE]);

/* The version field of a header of either stream (its first 6 bytes), for error messages. */
uint16_t adse_replay_version(const uint8_t *hdr);

#endif /* ADSE_REPLAY_H */
