/*
 * adse_sensor.h - what a flight controller measures, in the body frame, and
 * the adapter that turns it into the agent's input (adse_agent_input_t).
 * The firmware HAL hands these types to the loop (adse_hal.h), the replay
 * stream records them (adse_replay.h) and host_sim's recorder produces them.
 *
 * Frames (design.md sect. 3):
 *  - body frame B: x forward, y left, z up (FLU), attached to the airframe;
 *    the camera's bearings arrive expressed in B (the camera-to-body
 *    extrinsic rotation is done before this point).
 *  - yaw frame Y: B rotated back by roll and pitch, i.e. z along gravity-up
 *    and x the horizontal projection of the body x axis. Attitude convention:
 *    R_w_b = Rz(yaw) Ry(pitch) Rx(roll) (Tait-Bryan z-y'-x''), so
 *    v_y = Ry(pitch) Rx(roll) v_b.
 *  - Yaw itself is not needed by the algorithm (there is no common frame); it
 *    is carried for logging only.
 */
#ifndef ADSE_SENSOR_H
#define ADSE_SENSOR_H

#include <stdbool.h>
#include <stdint.h>
#include "adse/agent.h"

/* Own state, as estimated by the autopilot's attitude/velocity filter. */
typedef struct {
    int64_t t_us;        /* sample time, same clock as the tick [us] */
    float v_b[3];        /* own velocity in the body frame B [m/s] (e.g. optical flow + baro) */
    float roll_rad;      /* attitude, R_w_b = Rz(yaw) Ry(pitch) Rx(roll) [rad] */
    float pitch_rad;     /*   |pitch| < pi/2 */
    float yaw_rad;       /*   logging only */
    float rate_b[3];     /* body angular rate (p, q, r) about B's x, y, z [rad/s] */
} adse_sensor_state_t;

/* One detection in a camera frame. */
typedef struct {
    uint8_t id;          /* the neighbour recognised (marker / LED code) */
    float beta_b[3];     /* unit bearing towards it, body frame B */
} adse_sensor_bearing_t;

/* A processed camera frame. */
typedef struct {
    int64_t t_us;        /* exposure time (same clock), <= the time it is used */
    float roll_rad;      /* attitude at exposure, used for the de-rotation [rad] */
    float pitch_rad;
    uint8_t n;           /* detections, <= ADSE_MAX_NEIGHBORS */
    adse_sensor_bearing_t b[ADSE_MAX_NEIGHBORS];
} adse_sensor_frame_t;

typedef enum {
    ADSE_SENSOR_OK = 0,
    ADSE_SENSOR_E_COUNT = -1,     /* more detections than ADSE_MAX_NEIGHBORS */
    ADSE_SENSOR_E_ATTITUDE = -2   /* roll or pitch not finite, or |pitch| >= ADSE_SENSOR_PITCH_MAX_RAD */
} adse_sensor_status_t;

/* |pitch| below 80 deg keeps 1/cos(pitch) of the yaw-rate map bounded. */
#define ADSE_SENSOR_PITCH_MAX_RAD 1.396f

/*
 * The adapter. Pure float math (adse_sincosf: bit-identical on the host and the
 * M4F), no state, reentrant. Cost: one adse_sincosf pair per call plus 12 flops
 * per de-rotated vector.
 */

/* ADSE_SENSOR_OK when roll and pitch are finite and |pitch| < ADSE_SENSOR_PITCH_MAX_RAD. */
adse_sensor_status_t adse_sensor_check_attitude(float roll_rad, float pitch_rad);

/* v_y = Ry(pitch) Rx(roll) v_b (body frame -> yaw frame). */
adse_vec3_t adse_sensor_derotate(const float v_b[3], float roll_rad, float pitch_rad);

/* v_b = Rx(roll)^T Ry(pitch)^T v_y, the inverse (synthetic streams and tests; not used by the loop). */
void adse_sensor_rotate_to_body(float v_b[3], adse_vec3_t v_y, float roll_rad, float pitch_rad);

/*
 * Camera frame -> in->has_frame, frame_t_us, n_bearings, bearing[0..n) (ids as
 * detected, bearings de-rotated with the frame's attitude; their norm is kept).
 * On an error *in is untouched (clear has_frame and n_bearings first when a
 * refused frame must leave no frame); the status says why. The agent
 * validates the bearings themselves (adse_agent_step).
 */
adse_sensor_status_t adse_sensor_frame_to_input(adse_agent_input_t *in, const adse_sensor_frame_t *f);

/*
 * Own state -> in->u_b (v_b de-rotated) and in->w, the yaw rate from the Euler
 * kinematics (q sin(roll) + r cos(roll)) / cos(pitch). On an error *in is
 * untouched. in->t_us (the tick time) is the caller's.
 */
adse_sensor_status_t adse_sensor_state_to_input(adse_agent_input_t *in, const adse_sensor_state_t *st);

#endif /* ADSE_SENSOR_H */
