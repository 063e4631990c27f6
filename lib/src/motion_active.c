/*
 * motion_active.c - the unconstrained active law (12), paper case 1
 * (adse/motion.h). The law itself is adse_active_step (adse/observ.h).
 */
#include "adse/motion.h"

#include <math.h>

/* Sect. IV-A: u_i(t0) random with |u|^2/2 = nu*. */
void adse_motion_active_start(adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir)
{
    st->u_cmd_b = adse_v3_scale(dir, ADSE_SQRT(ADSE_R(2.0) * prm->active.nu_star));
}

adse_status_t adse_motion_active_step(adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                                      adse_motion_counters_t *cnt)
{
    const adse_status_t s = adse_active_step(&st->u_cmd_b, st->u_cmd_b, in->grad, &prm->active, in->dt_s);
    st->w_cmd = ADSE_R(0.0);
    if (s != ADSE_OK) cnt->n_speed_degenerate++;
    return s;
}
