/*
 * motion_hold.c - zero velocity: the agent only localizes (adse/motion.h).
 */
#include "adse/motion.h"

void adse_motion_hold_start(adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir)
{
    (void)prm;
    (void)dir;
    st->u_cmd_b = adse_v3_zero();
}

adse_status_t adse_motion_hold_step(adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                                    adse_motion_counters_t *cnt)
{
    (void)prm;
    (void)in;
    (void)cnt;
    st->u_cmd_b = adse_v3_zero();
    st->w_cmd = ADSE_R(0.0);
    return ADSE_OK;
}
