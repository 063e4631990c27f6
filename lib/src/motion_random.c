/*
 * motion_random.c - paper case 2: a random walk of the direction at the
 * constant speed of (12), |u| = sqrt(2 nu*) (adse/motion.h).
 */
#include "adse/motion.h"

#include <math.h>

#include "rng.h"

void adse_motion_random_start(adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir)
{
    st->u_cmd_b = adse_v3_scale(dir, ADSE_SQRT(ADSE_R(2.0) * prm->active.nu_star));
}

/* The direction diffuses by random_turn rad/sqrt(s). */
adse_status_t adse_motion_random_step(adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                                      adse_motion_counters_t *cnt)
{
    const adse_real_t speed = ADSE_SQRT(ADSE_R(2.0) * prm->active.nu_star);
    const adse_real_t s = prm->random_turn * ADSE_SQRT(in->dt_s);
    adse_vec3_t d = adse_v3_axpy(st->u_cmd_b, s * speed, adse_rng_unit(&st->rng));
    (void)cnt;
    if (adse_v3_normalize(&d, d, ADSE_R(1e-6))) st->u_cmd_b = adse_v3_scale(d, speed);
    st->w_cmd = ADSE_R(0.0);
    return ADSE_OK;
}
