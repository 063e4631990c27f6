/*
 * adse_hal.h - what the fixed-rate loop (loop.c) needs from a flight
 * controller. One board = one implementation of these functions.
 *
 * Rules for every function here:
 *  - Non-blocking: each returns within a few microseconds. Anything slow (DMA,
 *    UART, SPI, camera processing) happens in interrupts or another core and
 *    is only *handed over* here.
 *  - Called only from the loop's tick (one context, never reentered).
 *  - Buffers passed in are owned by the caller (the loop); the HAL copies what
 *    it needs before returning and keeps no pointer.
 *  - No dynamic memory.
 *
 * Frames and the attitude convention: codec/sensor/adse_sensor.h. The HAL hands
 * over body-frame data; the loop de-rotates it (adse_sensor_*_to_input), the
 * HAL never does.
 */
#ifndef ADSE_HAL_H
#define ADSE_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "adse/config.h"
#include "adse_auth.h"
#include "adse_sensor.h"

/* Own state, one detection, one camera frame: the codec's sensor types. */
typedef adse_sensor_state_t adse_hal_state_t;
typedef adse_sensor_bearing_t adse_hal_bearing_t;
typedef adse_sensor_frame_t adse_hal_frame_t;

/* Monotonic time since boot [us]. Never decreases, never wraps (64 bit). */
int64_t adse_hal_time_us(void);

/*
 * Latest own state into *out. Returns false (and *out is unspecified) when
 * the autopilot has no valid estimate; the loop then skips the step (counted).
 */
bool adse_hal_state_read(adse_hal_state_t *out);

/*
 * Newest camera frame that arrived since the previous call, if any: returns
 * true and fills *out; false when none arrived (*out untouched). If several
 * arrived, older ones are dropped by the HAL and counted in *n_dropped
 * (cumulative, may be NULL).
 */
bool adse_hal_camera_poll(adse_hal_frame_t *out, uint32_t *n_dropped);

/*
 * One received radio frame (the raw bytes of one LCM-encoded adse.agent_msg)
 * into buf[0..cap). Returns its length (> 0), 0 when the receive queue is
 * empty, or -1 when the frame was longer than cap (it is consumed and
 * dropped). The loop calls it repeatedly until 0, at most a bounded number of
 * times per tick.
 */
int adse_hal_radio_recv(uint8_t *buf, size_t cap);

/*
 * Queue buf[0..len) for broadcast to every neighbour. Returns 0 when queued
 * (the bytes are copied), -1 when the radio is busy/full (frame dropped).
 */
int adse_hal_radio_send(const uint8_t *buf, size_t len);

/*
 * Setpoint for the low-level controller: velocity u_y in the yaw frame Y
 * [m/s] and yaw rate [rad/s]. Held by the autopilot until the next call. The
 * autopilot must apply its own timeout (e.g. hover after 20 ms without a
 * new setpoint).
 */
void adse_hal_setpoint(const float u_y[3], float yaw_rate_rad_s);

/*
 * The team's 128-bit message authentication key (codec/auth/adse_auth.h)
 * into key[0..16). Returns false when the board holds none (key untouched):
 * a board provisions it outside the image (OTP, a protected flash page, a
 * secure element), never in the firmware binary it flashes to every robot.
 */
bool adse_hal_team_key(uint8_t key[ADSE_AUTH_KEY_SIZE]);

/*
 * Sequence numbers across reboots. Every neighbour keeps, per sender, the
 * highest sequence it accepted (adse_auth.h's replay window), for as long as
 * it runs. A board that rebooted and started again at sequence 1 would be
 * rejected as a replay by every neighbour until it passed its old sequence:
 * for ever, in practice. MAVLink 2 starts each link from a timestamp for this
 * reason; a flight controller often has no trustworthy wall clock at boot
 * (no RTC battery, no GNSS fix yet), so the board keeps a boot counter
 * instead.
 *
 * Design: a persistent boot session number, incremented once per boot and
 * never repeated for one team key. The loop signs frame k of session s with
 * sequence (s << ADSE_HAL_SESSION_SHIFT) + k, so every frame of a later boot
 * is above every frame of an earlier one whatever the earlier boot sent; the
 * 48-bit sequence holds 2^16 - 1 sessions of 2^32 frames (99 days at 500 Hz:
 * when a session's sequences are used up the loop stops sending, counted in
 * n_tx_fail, until the board reboots). Session 0 is not valid (an erased
 * counter must not look like a fresh one); after session ADSE_HAL_SESSION_MAX
 * a new team key is needed. Neighbours need no state across their own
 * reboots: a verifier starts with an empty window (floor 0) and accepts the
 * first frame of each sender, so right after a receiver boots one frame
 * recorded earlier could be taken once (MAVLink 2 has the same first-frame
 * rule); lib's own message checks (age against the receiver's clock) bound
 * what such a frame can do.
 *
 * Returns true with *session in 1 .. ADSE_HAL_SESSION_MAX, the value of this
 * boot (the same on every call within one boot); false when the board cannot
 * provide one. The loop asks for it only when a team key is present and then
 * refuses to start without it (adse_loop_init: ADSE_E_STATE). The board
 * increments the stored counter before it returns the new value for the first
 * time (write, then use: a power loss in between skips a number, never
 * repeats one).
 */
#define ADSE_HAL_SESSION_SHIFT 32
#define ADSE_HAL_SESSION_MAX 0xFFFFu
bool adse_hal_boot_session(uint32_t *session);

#endif /* ADSE_HAL_H */
