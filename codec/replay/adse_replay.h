/*
 * adse_replay.h - the replay stream format: the inputs one agent's loop saw,
 * tick by tick (recorded from host_sim), and the outputs it produced.
 *
 * Two files, both little-endian, both "header + N fixed-size records", no
 * padding, every multi-byte field at the byte offset listed here (the
 * put/get functions below are the only code that touches the bytes):
 *
 *   input stream   (host_sim -> replay)    magic "ADRI", header ADSE_REPLAY_IN_HDR_SIZE,
 *                                          records ADSE_REPLAY_IN_REC_SIZE
 *   output stream  (replay -> comparison)  magic "ADRO", header ADSE_REPLAY_OUT_HDR_SIZE,
 *                                          records ADSE_REPLAY_OUT_REC_SIZE
 *
 * Types: u8/u16/u32/u64, i32/i64 two's complement, f32 IEEE-754 binary32.
 * Reader's rule: refuse a file whose magic, version, header size or record
 * size differ from these (ADSE_REPLAY_E_FORMAT); a trailing partial record is
 * an error too. A new field = a new version.
 *
 * Input header (ADSE_REPLAY_IN_HDR_SIZE = 400 bytes):
 *   0   u32 magic 0x49524441 ("ADRI")        4  u16 version (2)
 *   6   u16 header size (400)                8  u32 record size
 *   12  u32 LCM wire size (292)              16 u64 LCM fingerprint of adse.agent_msg
 *   24  params (adse_params_t, field by field, in declaration order):
 *       24 u8 n_agents, 25 u8 motion, 26 u8 predict_bearings, 27 u8 0,
 *       28 i64 tick_us, 36 i64 max_dt_us, 44 i64 max_msg_age_us, 52 i64 energy_window_us,
 *       60 f32 bearing_norm_tol, 64 bearing_zero, 68 relyaw_min_xy, 72 p, 76 lambda_floor,
 *       80 loc.k_L, 84 loc.k_d, 88 loc.d_min, 92 i32 loc.max_substeps,
 *       96 sfm.alpha, 100 sfm.h, 104 sfm.chi_min, 108 sfm.chi_max, 112 sfm.lambda_floor,
 *       116 active.k_nu, 120 active.nu_star, 124 active.k_lambda,
 *       128 cons.gamma, 132 cons.k_p, 136 cons.k_i, 140 random_turn,
 *       144 k_F, 148 nullspace.k_w, 152 nullspace.gamma, 156 nullspace.k_lambda,
 *       160 E_lo, 164 E_hi
 *   168 agent config (adse_agent_config_t):
 *       168 u8 id, 169 u8 n_nbrs, 170 u16 0, 172 u64 seed,
 *       180 f32 pose0 x y z psi, 196 f32 u0_b x y z,
 *       208 6 x { u8 id, u8 flags, u16 0, f32 beta_des x y z } (16 bytes each)
 *   304 f32 nullspace.w_max
 *   308 6 x f32 beta_des_in x y z (12 bytes each, neighbour slot order)
 *   380 f32 nullspace.w0
 *   384 f32 u_F_max
 *   388 f32 cons_outer.gamma, 392 cons_outer.k_p, 396 cons_outer.k_i
 *
 * Input record (one per tick, ADSE_REPLAY_IN_REC_SIZE bytes):
 *   0   u32 sync 0x4B434954 ("TICK")         4  u32 tick index (0, 1, ...)
 *   8   i64 t_us  tick time = what adse_hal_time_us() returns during that tick
 *   16  u8 state_valid, 17 u8 has_frame, 18 u8 n_bearings, 19 u8 n_rx
 *   20  state: i64 t_us, f32 v_b x y z, roll, pitch, yaw, rate_b p q r    (44 bytes)
 *   64  frame: i64 t_us, f32 roll, pitch                                 (16 bytes)
 *   80  6 x bearing { u8 id, u8 0, u16 0, f32 beta_b x y z }             (16 bytes each)
 *   176 ADSE_REPLAY_MAX_RX x rx slot { u16 len, u16 0, u8 bytes[ADSE_REPLAY_RX_CAP] }
 *       len = the frame's byte count as received (may be anything up to
 *       ADSE_REPLAY_RX_CAP, so hostile frames can be recorded); slots >= n_rx are zero.
 *   Frames and bearings are in the body frame with the attitude convention of
 *   adse_hal.h; received frames are the raw LCM bytes.
 *
 * Output header (ADSE_REPLAY_OUT_HDR_SIZE = 16 bytes):
 *   0 u32 magic 0x4F524441 ("ADRO"), 4 u16 version (1), 6 u16 header size,
 *   8 u32 record size, 12 u8 agent id, 13 u8 n_nbrs, 14 u16 0
 * Output record (ADSE_REPLAY_OUT_REC_SIZE bytes):
 *   0   u32 sync "TICK", 4 u32 tick index, 8 i64 t_us, 16 i32 status (adse_status_t),
 *   20  f32 u_cmd_y x y z, 32 f32 w_cmd, 36 f32 pose x y z psi, 52 f32 lambda_bar,
 *   56  u8 n_nbrs, 57 u8 owned mask (bit k: nbr k owned), 58 u8 sfm_active mask, 59 u8 0,
 *   60  6 x u8 nbr id, 66 u16 0, 68 6 x f32 chi_hat (0 when not owned/active),
 *   92  u32 loop counters: rx, rx_size, rx_decode, rx_invalid, rx_superseded, steps_rejected,
 *       frame_bad, tx_fail (8 x 4 bytes), 124 u32 0
 *   When status < 0 the pose/chi fields repeat the agent's state (unchanged by the step).
 */
#ifndef ADSE_REPLAY_H
#define ADSE_REPLAY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse_sensor.h"

#define ADSE_REPLAY_VERSION 2u
#define ADSE_REPLAY_IN_MAGIC 0x49524441u  /* "ADRI" as a little-endian u32 */
#define ADSE_REPLAY_OUT_MAGIC 0x4F524441u /* "ADRO" */
#define ADSE_REPLAY_SYNC 0x4B434954u      /* "TICK" */

#define ADSE_REPLAY_MAX_RX 8              /* received frames per tick that a record can hold */
#define ADSE_REPLAY_RX_CAP 300            /* bytes per recorded frame (>= ADSE_MSG_WIRE_SIZE) */

#define ADSE_REPLAY_IN_HDR_SIZE 400
#define ADSE_REPLAY_IN_REC_SIZE (176 + ADSE_REPLAY_MAX_RX * (4 + ADSE_REPLAY_RX_CAP))
#define ADSE_REPLAY_OUT_HDR_SIZE 16
#define ADSE_REPLAY_OUT_REC_SIZE 128

typedef enum {
    ADSE_REPLAY_OK = 0,
    ADSE_REPLAY_E_FORMAT = -1,   /* magic, version or sizes differ; or a record's sync/index is wrong */
    ADSE_REPLAY_E_FIELD = -2     /* a count exceeds its maximum */
} adse_replay_status_t;

/* One tick of input, exactly what the HAL hands the loop (adse_sensor.h). */
typedef struct {
    uint32_t index;
    int64_t t_us;
    bool state_valid;
    adse_sensor_state_t state;
    bool has_frame;
    adse_sensor_frame_t frame;     /* frame.n = n_bearings */
    uint8_t n_rx;
    uint16_t rx_len[ADSE_REPLAY_MAX_RX];
    uint8_t rx[ADSE_REPLAY_MAX_RX][ADSE_REPLAY_RX_CAP];
} adse_replay_in_t;

/* One tick of output. */
typedef struct {
    uint32_t index;
    int64_t t_us;
    int32_t status;
    float u_cmd_y[3];
    float w_cmd;
    float pose[4];
    float lambda_bar;
    uint8_t n_nbrs;
    uint8_t owned_mask, sfm_mask;
    uint8_t nbr_id[ADSE_MAX_NEIGHBORS];
    float chi_hat[ADSE_MAX_NEIGHBORS];
    uint32_t cnt[8];
} adse_replay_out_t;

/* Serialisers. buf has exactly the documented size; all return ADSE_REPLAY_* or write only. */
void adse_replay_put_in_header(uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE], const adse_params_t *prm,
                               const adse_agent_config_t *cfg);
adse_replay_status_t adse_replay_get_in_header(adse_params_t *prm, adse_agent_config_t *cfg,
                                               const uint8_t buf[ADSE_REPLAY_IN_HDR_SIZE]);
void adse_replay_put_in(uint8_t buf[ADSE_REPLAY_IN_REC_SIZE], const adse_replay_in_t *r);
/* Checks the sync word and that r->index == expected_index. */
adse_replay_status_t adse_replay_get_in(adse_replay_in_t *r, const uint8_t buf[ADSE_REPLAY_IN_REC_SIZE],
                                        uint32_t expected_index);

void adse_replay_put_out_header(uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE], uint8_t agent_id, uint8_t n_nbrs);
adse_replay_status_t adse_replay_get_out_header(uint8_t *agent_id, uint8_t *n_nbrs,
                                                const uint8_t buf[ADSE_REPLAY_OUT_HDR_SIZE]);
void adse_replay_put_out(uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE], const adse_replay_out_t *r);
adse_replay_status_t adse_replay_get_out(adse_replay_out_t *r, const uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE]);

#endif /* ADSE_REPLAY_H */
