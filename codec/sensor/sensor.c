/*
 * sensor.c - the two kernels of the body -> yaw frame adapter (adse_sensor.h).
 *
 * Why float and adse_sincosf: this runs in the firmware loop every tick, and
 * the host replay runner must produce the same bits as the M4F (the on-target
 * test compares them); libm's sinf/cosf differ between newlib and glibc.
 */
#include "adse_sensor.h"

adse_sensor_att_t adse_sensor_att(float roll_rad, float pitch_rad)
{
    adse_sensor_att_t a;
    adse_sincosf(roll_rad, &a.sr, &a.cr);
    adse_sincosf(pitch_rad, &a.sp, &a.cp);
    return a;
}

adse_vec3_t adse_sensor_derotate_cs(const float v_b[3], const adse_sensor_att_t *a)
{
    /* Rx(roll) v_b, then Ry(pitch) of that. */
    const float y1 = a->cr * v_b[1] - a->sr * v_b[2];
    const float z1 = a->sr * v_b[1] + a->cr * v_b[2];
    return adse_v3((adse_real_t)(a->cp * v_b[0] + a->sp * z1), (adse_real_t)y1,
                   (adse_real_t)(-a->sp * v_b[0] + a->cp * z1));
}
