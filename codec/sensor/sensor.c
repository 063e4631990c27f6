/*
 * sensor.c - body-frame sensor data -> adse_agent_input_t (adse_sensor.h).
 *
 * Why float and adse_sincosf: this runs in the firmware loop every tick, and
 * the host replay runner must produce the same bits as the M4F (the on-target
 * test compares them); libm's sinf/cosf differ between newlib and glibc.
 */
#include "adse_sensor.h"

#include <math.h>

/* cos/sin of roll and pitch, computed once per attitude. */
typedef struct { float cr, sr, cp, sp; } att_cs_t;

static att_cs_t att_cs(float roll_rad, float pitch_rad)
{
    att_cs_t a;
    adse_sincosf(roll_rad, &a.sr, &a.cr);
    adse_sincosf(pitch_rad, &a.sp, &a.cp);
    return a;
}

static adse_vec3_t derotate_cs(const float v_b[3], const att_cs_t *a)
{
    /* Rx(roll) v_b, then Ry(pitch) of that. */
    const float y1 = a->cr * v_b[1] - a->sr * v_b[2];
    const float z1 = a->sr * v_b[1] + a->cr * v_b[2];
    return adse_v3((adse_real_t)(a->cp * v_b[0] + a->sp * z1), (adse_real_t)y1,
                   (adse_real_t)(-a->sp * v_b[0] + a->cp * z1));
}

static bool attitude_ok(float roll_rad, float pitch_rad)
{
    /* the pitch comparison is false for NaN and +-Inf as well */
    return isfinite(roll_rad) && fabsf(pitch_rad) < ADSE_SENSOR_PITCH_MAX_RAD;
}

adse_sensor_status_t adse_sensor_check_attitude(float roll_rad, float pitch_rad)
{
    return attitude_ok(roll_rad, pitch_rad) ? ADSE_SENSOR_OK : ADSE_SENSOR_E_ATTITUDE;
}

adse_vec3_t adse_sensor_derotate(const float v_b[3], float roll_rad, float pitch_rad)
{
    const att_cs_t a = att_cs(roll_rad, pitch_rad);
    return derotate_cs(v_b, &a);
}

void adse_sensor_rotate_to_body(float v_b[3], adse_vec3_t v_y, float roll_rad, float pitch_rad)
{
    const att_cs_t a = att_cs(roll_rad, pitch_rad);
    const float x = (float)v_y.x, y = (float)v_y.y, z = (float)v_y.z;
    /* Ry(pitch)^T v_y, then Rx(roll)^T of that. */
    const float x1 = a.cp * x - a.sp * z;
    const float z1 = a.sp * x + a.cp * z;
    v_b[0] = x1;
    v_b[1] = a.cr * y + a.sr * z1;
    v_b[2] = -a.sr * y + a.cr * z1;
}

adse_sensor_status_t adse_sensor_frame_to_input(adse_agent_input_t *in, const adse_sensor_frame_t *f)
{
    att_cs_t a;
    uint8_t k;
    if (f->n > ADSE_MAX_NEIGHBORS) return ADSE_SENSOR_E_COUNT;
    if (!attitude_ok(f->roll_rad, f->pitch_rad)) return ADSE_SENSOR_E_ATTITUDE;
    in->has_frame = true;
    in->frame_t_us = f->t_us;
    in->n_bearings = f->n;
    a = att_cs(f->roll_rad, f->pitch_rad);
    for (k = 0; k < f->n; ++k) {
        in->bearing[k].id = f->b[k].id;
        in->bearing[k].beta = derotate_cs(f->b[k].beta_b, &a);
    }
    return ADSE_SENSOR_OK;
}

adse_sensor_status_t adse_sensor_state_to_input(adse_agent_input_t *in, const adse_sensor_state_t *st)
{
    att_cs_t a;
    if (!attitude_ok(st->roll_rad, st->pitch_rad)) return ADSE_SENSOR_E_ATTITUDE;
    a = att_cs(st->roll_rad, st->pitch_rad);
    in->u_b = derotate_cs(st->v_b, &a);
    in->w = (adse_real_t)((st->rate_b[1] * a.sr + st->rate_b[2] * a.cr) / a.cp);
    return ADSE_SENSOR_OK;
}
