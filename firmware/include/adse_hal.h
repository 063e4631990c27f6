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
 * Frames (design.md sect. 3):
 *  - body frame B: x forward, y left, z up (FLU), attached to the airframe;
 *    the camera's bearings arrive expressed in B (the camera-to-body extrinsic
 *    rotation is the HAL's job).
 *  - yaw frame Y: B rotated back by roll and pitch, i.e. z along gravity-up
 *    and x the horizontal projection of the body x axis. Attitude convention:
 *    R_w_b = Rz(yaw) Ry(pitch) Rx(roll) (Tait-Bryan z-y'-x''), so
 *    v_y = Ry(pitch) Rx(roll) v_b. loop.c performs this de-rotation; the HAL
 *    never does.
 *  - Yaw itself is not needed by the algorithm (there is no common frame); it
 *    is carried for logging only.
 */
#ifndef ADSE_HAL_H
#define ADSE_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "adse/config.h"

/* Own state, as estimated by the autopilot's attitude/velocity filter. */
typedef struct {
    int64_t t_us;        /* sample time, same clock as adse_hal_time_us() */
    float v_b[3];        /* own velocity in the body frame B [m/s] (e.g. optical flow + baro) */
    float roll_rad;      /* attitude, R_w_b = Rz(yaw) Ry(pitch) Rx(roll) [rad] */
    float pitch_rad;     /*   |pitch| < pi/2 */
    float yaw_rad;       /*   logging only */
    float rate_b[3];     /* body angular rate (p, q, r) about B's x, y, z [rad/s] */
} adse_hal_state_t;

/* One detection in a camera frame. */
typedef struct {
    uint8_t id;          /* the neighbour recognised (marker / LED code) */
    float beta_b[3];     /* unit bearing towards it, body frame B */
} adse_hal_bearing_t;

/* A processed camera frame. */
typedef struct {
    int64_t t_us;        /* exposure time (same clock), <= the time it is polled */
    float roll_rad;      /* attitude at exposure, used for the de-rotation [rad] */
    float pitch_rad;
    uint8_t n;           /* detections, <= ADSE_MAX_NEIGHBORS */
    adse_hal_bearing_t b[ADSE_MAX_NEIGHBORS];
} adse_hal_frame_t;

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

#endif /* ADSE_HAL_H */
