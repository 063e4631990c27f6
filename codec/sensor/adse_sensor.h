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

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse/linalg.h"

/* Own state, as estimated by the autopilot's attitude/velocity filter. */
typedef struct {
    int64_t t_us;    /* sample time, same clock as the tick [us] */
    float v_b[3];    /* own velocity in the body frame B [m/s] (e.g. optical flow + baro) */
    float roll_rad;  /* attitude, R_w_b = Rz(yaw) Ry(pitch) Rx(roll) [rad] */
    float pitch_rad; /*   |pitch| < pi/2 */
    float yaw_rad;   /*   logging only */
    float rate_b[3]; /* body angular rate (p, q, r) about B's x, y, z [rad/s] */
} adse_sensor_state_t;

/* One detection in a camera frame. */
typedef struct {
    adse_id_t id;    /* the robot recognised (marker / LED code) */
    float beta_b[3]; /* unit bearing towards it, body frame B */
} adse_sensor_bearing_t;

/* A processed camera frame. */
typedef struct {
    int64_t t_us;   /* exposure time (same clock), <= the time it is used */
    float roll_rad; /* attitude at exposure, used for the de-rotation [rad] */
    float pitch_rad;
    uint8_t n; /* detections, <= ADSE_MAX_NEIGHBORS */
    adse_sensor_bearing_t b[ADSE_MAX_NEIGHBORS];
} adse_sensor_frame_t;

typedef enum {
    ADSE_SENSOR_OK = 0,
    ADSE_SENSOR_E_COUNT = -1,   /* more detections than ADSE_MAX_NEIGHBORS */
    ADSE_SENSOR_E_ATTITUDE = -2 /* roll or pitch not finite, or |pitch| >= ADSE_SENSOR_PITCH_MAX_RAD */
} adse_sensor_status_t;

/* |pitch| below 80 deg keeps 1/cos(pitch) of the yaw-rate map bounded. */
#define ADSE_SENSOR_PITCH_MAX_RAD 1.396f

/*
 * The adapter. Pure float math (adse_sincosf: bit-identical on the host and the
 * M4F), no state, reentrant. Cost: one adse_sincosf pair per call plus 12 flops
 * per de-rotated vector.
 *
 * Why the adapters are static inline and the two kernels (sensor.c) are not:
 * that is the shape the firmware loop had when it de-rotated by itself, and
 * its cost on the M4F. All out of line, the extra call level measured +18
 * instructions/tick and +12 B flash; all inline, +24 B of tick stack.
 */

/* cos/sin of roll and pitch, computed once per attitude. */
typedef struct {
    float cr, sr, cp, sp;
} adse_sensor_att_t;

adse_sensor_att_t adse_sensor_att(float roll_rad, float pitch_rad);

/* v_y = Ry(pitch) Rx(roll) v_b with the attitude's cos/sin. */
adse_vec3_t adse_sensor_derotate_cs(const float v_b[3], const adse_sensor_att_t *a);

/* True when roll is finite and |pitch| < ADSE_SENSOR_PITCH_MAX_RAD (false for a NaN or +-Inf pitch too). */
static inline bool adse_sensor_attitude_ok(float roll_rad, float pitch_rad)
{
    return isfinite(roll_rad) && fabsf(pitch_rad) < ADSE_SENSOR_PITCH_MAX_RAD;
}

/* ADSE_SENSOR_OK when adse_sensor_attitude_ok, else ADSE_SENSOR_E_ATTITUDE. */
static inline adse_sensor_status_t adse_sensor_check_attitude(float roll_rad, float pitch_rad)
{
    return adse_sensor_attitude_ok(roll_rad, pitch_rad) ? ADSE_SENSOR_OK : ADSE_SENSOR_E_ATTITUDE;
}

/* v_y = Ry(pitch) Rx(roll) v_b (body frame -> yaw frame). */
static inline adse_vec3_t adse_sensor_derotate(const float v_b[3], float roll_rad, float pitch_rad)
{
    const adse_sensor_att_t a = adse_sensor_att(roll_rad, pitch_rad);
    return adse_sensor_derotate_cs(v_b, &a);
}

/* v_b = Rx(roll)^T Ry(pitch)^T v_y, the inverse (synthetic streams and tests; not used by the loop). */
static inline void adse_sensor_rotate_to_body(float v_b[3], adse_vec3_t v_y, float roll_rad, float pitch_rad)
{
    const adse_sensor_att_t a = adse_sensor_att(roll_rad, pitch_rad);
    const float x = (float)v_y.x, y = (float)v_y.y, z = (float)v_y.z;
    /* Ry(pitch)^T v_y, then Rx(roll)^T of that. */
    const float x1 = a.cp * x - a.sp * z;
    const float z1 = a.sp * x + a.cp * z;
    v_b[0] = x1;
    v_b[1] = a.cr * y + a.sr * z1;
    v_b[2] = -a.sr * y + a.cr * z1;
}

/*
 * Camera frame -> in->has_frame, frame_t_us, n_bearings, bearing[0..n) (ids as
 * detected, bearings de-rotated with the frame's attitude; their norm is kept).
 * On an error *in is untouched (clear has_frame and n_bearings first when a
 * refused frame must leave no frame); the status says why. The agent
 * validates the bearings themselves (adse_agent_step).
 */
static inline adse_sensor_status_t adse_sensor_frame_to_input(adse_agent_input_t *in, const adse_sensor_frame_t *f)
{
    adse_sensor_att_t a;
    uint8_t k;
    if (f->n > ADSE_MAX_NEIGHBORS) return ADSE_SENSOR_E_COUNT;
    if (!adse_sensor_attitude_ok(f->roll_rad, f->pitch_rad)) return ADSE_SENSOR_E_ATTITUDE;
    in->has_frame = true;
    in->frame_t_us = f->t_us;
    in->n_bearings = f->n;
    a = adse_sensor_att(f->roll_rad, f->pitch_rad);
    for (k = 0; k < f->n; ++k) {
        in->bearing[k].id = f->b[k].id;
        in->bearing[k].beta = adse_sensor_derotate_cs(f->b[k].beta_b, &a);
    }
    return ADSE_SENSOR_OK;
}

/*
 * Own state -> in->u_b (v_b de-rotated) and in->w, the yaw rate from the Euler
 * kinematics (q sin(roll) + r cos(roll)) / cos(pitch). On an error *in is
 * untouched. in->t_us (the tick time) is the caller's.
 */
static inline adse_sensor_status_t adse_sensor_state_to_input(adse_agent_input_t *in, const adse_sensor_state_t *st)
{
    adse_sensor_att_t a;
    if (!adse_sensor_attitude_ok(st->roll_rad, st->pitch_rad)) return ADSE_SENSOR_E_ATTITUDE;
    a = adse_sensor_att(st->roll_rad, st->pitch_rad);
    in->u_b = adse_sensor_derotate_cs(st->v_b, &a);
    in->w = (adse_real_t)((st->rate_b[1] * a.sr + st->rate_b[2] * a.cr) / a.cp);
    return ADSE_SENSOR_OK;
}

#endif /* ADSE_SENSOR_H */
