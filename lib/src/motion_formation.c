/*
 * motion_formation.c - bearing formation control (u^F, w^F), paper case 3,
 * and with the null-space active perception (13)-(16), case 4
 * (adse/motion.h). The laws are in adse/formation.h; the pass over
 * neighbours adds up the formation terms, agent_global.c the consensus
 * estimates of E and of the sum (14).
 */
#include "adse/motion.h"

#include "adse/formation.h"

void adse_motion_formation_start(adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir)
{
    (void)prm;
    (void)dir;
    st->u_cmd_b = adse_v3_zero();
}

/* u^F within its speed bound (not in the paper: adse/formation.h says why). */
static void bound_formation(const adse_params_t *prm, adse_motion_in_t *in, adse_motion_counters_t *cnt)
{
    if (adse_formation_saturate(&in->u_F, &in->w_F, prm->u_F_max)) cnt->n_formation_saturated++;
}

adse_status_t adse_motion_formation_step(adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                                         adse_motion_counters_t *cnt)
{
    bound_formation(prm, in, cnt);
    st->u_cmd_b = in->u_F;
    st->w_cmd = in->w_F;
    return ADSE_OK;
}

/* w_lambda(t0) = w0, the same in every agent. */
void adse_motion_formation_active_start(adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir)
{
    adse_motion_formation_start(st, prm, dir);
    st->w_lambda = prm->nullspace.w0;
}

/* (16) on the estimated E, (15) on the estimated sum (14), then (13). */
adse_status_t adse_motion_formation_active_step(adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                                                adse_motion_counters_t *cnt)
{
    bool clamped = false;
    bound_formation(prm, in, cnt);
    st->k_E = adse_k_E(in->energy_sum, prm->E_lo, prm->E_hi);
    st->w_lambda = adse_wlambda_step(st->w_lambda, in->grad_w_sum, in->lambda_bar, st->k_E, &prm->nullspace, in->dt_s,
                                     &clamped);
    st->u_cmd_b = adse_v3_axpy(in->u_F, st->w_lambda, in->r_i);
    st->w_cmd = in->w_F + st->w_lambda;
    if (clamped) {
        cnt->n_wlambda_clamped++;
        return ADSE_W_CLAMPED;
    }
    return ADSE_OK;
}
