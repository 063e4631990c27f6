/*
 * adse_frame.h - the inter-agent message as radio frames of a stated MTU
 * (issue 12): 60 B (Crazyflie P2P), 64 B (CAN-FD), 250 B (ESP-NOW), 255 B
 * (MAVLink). One codec: host_sim's in-process bus, the LCM transport and the
 * firmware put these same bytes on their links.
 *
 * A frame is one view of the sender's adse_msg_t of that tick: always its
 * pose and velocity (the part every receiver needs fresh), then as many of
 * its items - consensus channels, bearings - as the MTU leaves room for.
 * The sender's scheduler (adse_frame_tx_t) picks the items that have waited
 * longest, so with m item bytes per message and r bytes of room per frame
 * each item is refreshed every ceil(m / r) frames or so. The receiver decodes
 * a frame into an adse_msg_t that says what it does not carry (cons_absent,
 * ADSE_MSG_PARTIAL): the step keeps the items it holds and ages each from
 * the frame that brought it (adse/agent.h, 'Frames').
 *
 * Layout (little-endian; all offsets in bytes):
 *
 *   0      u8   version (high nibble, ADSE_FRAME_VERSION) | bearing items n_b (low nibble)
 *   1      u8   bits 0..5: the consensus channels carried, in order; bit 6: the bearing items are
 *               ALL the sender's bearings (a receiver not among them is not seen); bit 7: 0
 *   2      u16  sender id
 *   4      u16  seq, low 16 bits
 *   6      u32  t_us, low 32 bits of the sender's clock (unwrapped by the receiver against the
 *               time it holds of that sender: frames within +-35 min of it)
 *  10      3 x f32  pose p [m]
 *  22      i16  pose psi, psi * 32768 / pi (9.6e-5 rad steps)
 *  24      3 x f16  u_b [m/s]             (IEEE binary16: 2^-11 relative)
 *  30      f16  w [rad/s]
 *  32      per channel carried: f32 x, f32 z                                  8 B
 *  ..      per bearing item: u16 id, bearing (octahedral, 2 x i16), its rate
 *          (7) in the tangent plane of the decoded bearing (2 x f16), chi_hat
 *          (f16)                                                              12 B
 *
 * Header and state: 32 B; a whole message of 6 channels and 6 bearings 152 B.
 * At 64 B a frame carries 32 B of items: paper-1 (the lambda^p channel and
 * 4 bearings, 56 B) needs 2 frames per message, paper-4 (6 channels and 2-3
 * bearings, 72-84 B) 3.
 *
 * What the quantisation costs (bounds, tested in tests/codec/test_frame.c):
 *   psi: 4.8e-5 rad (half a step; 4.85e-5 with the float rounding of encoder
 *   and decoder, 4.82e-5 measured); u_b, w, chi_hat: 2^-11 relative (round to
 *   nearest even) for normal halves (|v| >= 2^-14), 2^-25 absolute below; the
 *   bearing: the best of the 4 grid points around it, at most 4.30e-5 rad
 *   (0.0025 deg; measured over a Fibonacci sphere of 1e7 directions, 4.24e-5
 *   over the test's 1e5 and the octant boundaries), unit within 2e-7; its
 *   rate: 2^-11 relative per tangent component, plus its part along the
 *   decoded bearing, dropped: the rate's own radial part (0 for (7)) and
 *   |rate| times the bearing's angle error; p, cons: float (as the LCM message).
 * p_dot and psi_dot are not sent: the decoder sets them from the decoded psi
 * and u_b (Rz(psi) u_b, w: what agent_out.c sends).
 *
 * No allocation, no stdio; the same bytes on host and M4F (integer packing,
 * float arithmetic in a fixed order, no libm beyond sqrt/cos/sin-free code).
 */
#ifndef ADSE_FRAME_H
#define ADSE_FRAME_H

#include <stddef.h>
#include <stdint.h>
#include "adse/msg.h"

#define ADSE_FRAME_VERSION 1u
#define ADSE_FRAME_HEADER 32 /* header and state: the smallest frame, and the smallest MTU */
#define ADSE_FRAME_CHAN 8    /* bytes per consensus channel */
#define ADSE_FRAME_BEARING 12
/* the longest frame: every channel and bearing (152 B) */
/* Bearings in one frame: the header's count is a nibble. A build with more
 * neighbours (ADSE_MAX_NEIGHBORS > 15) sends its bearings over several frames. */
#define ADSE_FRAME_BEAR_MAX (ADSE_MAX_NEIGHBORS < 15 ? ADSE_MAX_NEIGHBORS : 15)
#define ADSE_FRAME_MAX                                                                                                 \
    (ADSE_FRAME_HEADER + ADSE_FRAME_CHAN * ADSE_CONS_CHANNELS + ADSE_FRAME_BEARING * ADSE_FRAME_BEAR_MAX)
#define ADSE_FRAME_ALL_CHANNELS ((uint8_t)((1u << ADSE_CONS_CHANNELS) - 1u))

typedef enum {
    ADSE_FRAME_OK = 0,
    ADSE_FRAME_E_ARG = -1,     /* NULL pointer, or an MTU below ADSE_FRAME_HEADER */
    ADSE_FRAME_E_SIZE = -2,    /* decode: len is not what the header's counts make */
    ADSE_FRAME_E_VERSION = -3, /* decode: another version */
    ADSE_FRAME_E_FIELD = -4,   /* decode: reserved bit set, id beyond ADSE_ID_MAX, n_b > ADSE_FRAME_BEAR_MAX;
                                  encode: a value the format cannot hold (non-finite, |u|, |w|, chi,
                                  |rate| beyond f16, id beyond u16) */
} adse_frame_status_t;

/*
 * The sender's scheduler: when each item last went out. chan_mask names the
 * channels this sender's receivers read (adse_motion_cons_channels; never
 * sent: the others).
 */
typedef struct {
    uint8_t chan_mask;
    int64_t chan_sent_us[ADSE_CONS_CHANNELS];
    uint8_t n_bear;
    adse_id_t bear_id[ADSE_MAX_NEIGHBORS];
    int64_t bear_sent_us[ADSE_MAX_NEIGHBORS];
} adse_frame_tx_t;

/* A fresh scheduler: every item not yet sent (a reboot resets it). */
void adse_frame_tx_init(adse_frame_tx_t *tx, uint8_t chan_mask);

/*
 * Encode the next frame of *m (the agent's output message, whole) into
 * buf[0..mtu): header and state, then the items that have waited longest
 * (never sent first; ties: channels before bearings, each in order) while
 * they fit. Returns the frame's length (ADSE_FRAME_HEADER .. mtu) or a
 * negative adse_frame_status_t; *tx moves only on success.
 */
int adse_frame_encode(adse_frame_tx_t *tx, uint8_t *buf, size_t mtu, const adse_msg_t *m);

/* The sender id of a frame (for the receiver to look up what it holds), or -1 if len < 4. */
int32_t adse_frame_sender(const uint8_t *buf, size_t len);

/*
 * Decode one frame of exactly len bytes into *m (written only on success).
 * ref_t_us: the sender's time the receiver holds (adse_agent_held_t_us), or
 * <= 0 for none. The frame's 32-bit time t32 is unwrapped to
 * ref + (int32_t)(t32 - (uint32_t)ref), plus 2^32 if that is negative; with
 * no reference it is t32 itself. The decoded message has cons_absent / ADSE_MSG_PARTIAL set from the
 * frame; range checks are adse_msg_validate's and the step's.
 */
adse_frame_status_t adse_frame_decode(adse_msg_t *m, const uint8_t *buf, size_t len, int64_t ref_t_us);

#endif /* ADSE_FRAME_H */
