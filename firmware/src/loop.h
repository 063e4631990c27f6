/*
 * loop.h - the fixed-rate adse loop (design.md sect. 1, 2): every tick
 * (2 ms nominal) it reads the HAL (adse_hal.h), decodes and screens the
 * received LCM frames, de-rotates the camera bearings and own velocity into
 * the yaw frame (adse_sensor.h), runs adse_agent_step, sends the velocity/yaw-rate setpoint
 * and broadcasts the encoded outgoing message.
 *
 * Storage: one loop instance in static storage inside loop.c (the agent state
 * is several KiB; nothing of it is on the stack). No dynamic memory. Not
 * reentrant: call adse_loop_tick from one context only (the tick task or the
 * main loop woken by the tick interrupt), never from the interrupt itself if
 * the radio/camera interrupts share data with it without the HAL's own
 * hand-over.
 *
 * Cost per tick: one adse_agent_step, up to ADSE_LOOP_MAX_RX decodes, one
 * encode; see `make firmware-report` for measured figures.
 *
 * Message authentication (codec/auth/adse_auth.h): when adse_hal_team_key
 * gives a key at adse_loop_init, every frame sent is the encoded message in a
 * signing envelope (sender = cfg->id, sequences from the board's boot session,
 * adse_hal.h) and every frame received is verified before it is decoded: an
 * unsigned, forged, tampered, replayed or unknown-sender frame is dropped and
 * counted by reason (n_rx_unsigned ... below), and a verified frame whose
 * message names another sender than its envelope is dropped too. Without a key
 * the loop sends and accepts plain LCM frames exactly as before. Build with
 * -DADSE_LOOP_AUTH=0 to leave the signing code out of the image (no key is
 * then asked for; the flash figure of `make firmware-report` without it).
 */
#ifndef ADSE_LOOP_H
#define ADSE_LOOP_H

#include <stdint.h>
#include "adse/agent.h"

#ifndef ADSE_LOOP_AUTH
#define ADSE_LOOP_AUTH 1
#endif

/*
 * The radio's frame size (codec/frame/adse_frame.h), default 64 B (CAN-FD;
 * 60 for Crazyflie P2P, 250 ESP-NOW, 255 MAVLink): at every broadcast tick one
 * frame of at most that many bytes, with the items that waited longest. When
 * signing, the envelope's 17 B are inside it: 47 B of payload at 64, one item
 * per frame, so paper-1 needs 5 frames per message instead of 2 and paper-4
 * 8-9 instead of 3 (measured in host_sim, paper-4 at 50 Hz: 1.1% scale error
 * over 47 B, 0.044% over 64, 0.045% over 81; a keyed team wants 81 or more).
 * 0 sends the whole message instead (the LCM encoding, ADSE_MSG_WIRE_SIZE
 * bytes). Received frames of both kinds are taken whatever this is: a whole
 * message by its length, a frame otherwise. At least 44 (61 when signing):
 * the header, the state and one bearing.
 */
#ifndef ADSE_LOOP_FRAME_MTU
#define ADSE_LOOP_FRAME_MTU 64
#endif

/*
 * Associated data of every signed radio frame (adse_auth.h's ad): a fixed
 * short tag, not the empty string. The team key may also sign other links
 * (host_sim's LCM channels put their channel name there: ADSE_IN_<i>,
 * ADSE_OUT_<i>, ADSE_CTRL); a tag that is none of those names separates the
 * domains, so a frame captured on one link never verifies on another. Its
 * 14 bytes make header + ad_len + ad exactly 3 SipHash blocks, so the
 * payload is hashed in whole blocks (no byte-wise tail per frame).
 */
#define ADSE_LOOP_RADIO_AD "ADSE_RADIO_MSG"

/* Received frames handled per tick at most (the rest wait for the next tick). */
#define ADSE_LOOP_MAX_RX 16

typedef struct {
    uint64_t n_ticks;          /* adse_loop_tick calls */
    uint64_t n_steps_ok;       /* steps that returned ADSE_OK */
    uint64_t n_steps_warn;     /* steps that returned ADSE_W_* */
    uint64_t n_steps_rejected; /* steps that returned a negative status (hover commanded) */
    uint64_t n_state_invalid;  /* adse_hal_state_read returned false (step skipped, hover) */
    uint64_t n_rx;             /* frames received */
    uint64_t n_rx_size;        /* dropped: too long, or neither ADSE_MSG_WIRE_SIZE bytes nor a frame's */
    uint64_t n_rx_decode;      /* dropped: LCM fingerprint/field error */
    uint64_t n_rx_invalid;     /* dropped: adse_agent_check_msg refused (bad field, unknown, stale...) */
    uint64_t n_rx_superseded;  /* dropped: a newer message from the same sender in the same tick */
    uint64_t n_frames_dropped; /* camera frames dropped by the HAL (overrun) */
    uint64_t n_frame_bad;      /* camera frames with too many detections or a bad attitude (dropped) */
    uint64_t n_tx_fail;        /* adse_hal_radio_send refused, or signing refused (session used up) */
    /* signing on only (adse_loop_signing): frames dropped before decode, by reason */
    uint64_t n_rx_unsigned; /* no envelope (too short for one, or not its magic) */
    uint64_t n_rx_bad_tag;  /* tag mismatch: forged, tampered, another key */
    uint64_t n_rx_replayed; /* sequence already accepted or below the sender's window */
    uint64_t n_rx_unknown;  /* unknown key id or sender id, or the message's sender is not the envelope's */
} adse_loop_counters_t;

/* What the last tick did (a view for telemetry/replay; valid until the next tick). */
typedef struct {
    int64_t t_us;                   /* tick time */
    adse_status_t status;           /* adse_agent_step's status, or ADSE_E_STATE when the step was skipped */
    float u_cmd_y[3];               /* setpoint sent [m/s], yaw frame */
    float w_cmd;                    /* [rad/s] */
    const adse_agent_output_t *out; /* the step's output (meaningful when status >= 0) */
} adse_loop_report_t;

/*
 * Validate params/config and initialise the static instance
 * (adse_agent_init's status; the loop is unusable when it is not ADSE_OK).
 * *prm is copied.
 */
adse_status_t adse_loop_init(const adse_params_t *prm, const adse_agent_config_t *cfg);

/* One tick (see the file comment). Returns the step status, as in the report. */
adse_status_t adse_loop_tick(void);

const adse_loop_report_t *adse_loop_report(void);
const adse_loop_counters_t *adse_loop_counters(void);
/* The agent (read-only: telemetry, debugging). */
const adse_agent_t *adse_loop_agent(void);
/* Whether the frames are signed and verified (a team key was given at init). */
bool adse_loop_signing(void);

#endif /* ADSE_LOOP_H */
