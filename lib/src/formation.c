/* formation.c - bearing formation control and the null-space law (13)-(16). */
#include "adse/formation.h"

#include <math.h>

void adse_formation_add_out(adse_vec3_t *u_F, adse_real_t *w_F, adse_vec3_t beta_ij, adse_vec3_t beta_des_ij,
                            adse_real_t chi_ij, adse_real_t k_F)
{
    ADSE_ASSERT(u_F != NULL && w_F != NULL);
    /* dJ'/du_i = chi P beta^d (from -beta^d^T beta'), dJ'/dw_i = beta^d^T S beta */
    *u_F = adse_v3_axpy(*u_F, -k_F * chi_ij, adse_v3_project(beta_ij, beta_des_ij));
    *w_F -= k_F * adse_v3_dot(beta_des_ij, adse_v3_skew_e3(beta_ij));
}

void adse_formation_add_in(adse_vec3_t *u_F, adse_vec3_t beta_ji, adse_vec3_t beta_des_ji, adse_real_t chi_ji,
                           adse_real_t psi_ij, adse_real_t k_F)
{
    ADSE_ASSERT(u_F != NULL);
    /* beta_ji' contains chi P_ji Rz(psi_ji) u_i: dJ'/du_i = -chi Rz(psi_ij) P_ji beta^d_ji */
    *u_F = adse_v3_axpy(*u_F, k_F * chi_ji, adse_v3_rotz(psi_ij, adse_v3_project(beta_ji, beta_des_ji)));
}

bool adse_formation_saturate(adse_vec3_t *u_F, adse_real_t *w_F, adse_real_t u_max)
{
    const adse_real_t n2 = adse_v3_norm2(*u_F);
    adse_real_t s;
    ADSE_ASSERT(u_F != NULL && w_F != NULL && u_max > ADSE_R(0.0));
    if (!(n2 > u_max * u_max)) return false;
    s = u_max / ADSE_SQRT(n2);
    *u_F = adse_v3_scale(*u_F, s);
    *w_F *= s;
    return true;
}

adse_vec3_t adse_nullspace_dir(adse_real_t psi_i, adse_vec3_t p_i, adse_vec3_t p_bar)
{
    return adse_v3_rotz(-psi_i, adse_v3_skew_e3(adse_v3_sub(p_i, p_bar)));
}

adse_real_t adse_k_E(adse_real_t E, adse_real_t E_lo, adse_real_t E_hi)
{
    adse_real_t s, a, b;
    ADSE_ASSERT(E_lo >= ADSE_R(0.0) && E_hi > E_lo);
    if (!(E > E_lo)) return ADSE_R(0.0); /* NaN too */
    if (E >= E_hi) return ADSE_R(1.0);
    s = (E - E_lo) / (E_hi - E_lo);
    /* g(s)/(g(s)+g(1-s)) = 1/(1 + exp(1/s - 1/(1-s))): one exp, no underflow
     * trouble (exp of a large positive argument gives +Inf, hence 0). */
    a = ADSE_R(1.0) / s;
    b = ADSE_R(1.0) / (ADSE_R(1.0) - s);
    return ADSE_R(1.0) / (ADSE_R(1.0) + ADSE_EXP(a - b));
}

adse_status_t adse_nullspace_params_check(const adse_nullspace_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    if (!(isfinite(prm->k_w) && prm->k_w > ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!(isfinite(prm->k_x) && prm->k_x >= ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!(isfinite(prm->gamma) && prm->gamma > ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!(isfinite(prm->k_lambda) && prm->k_lambda > ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!(isfinite(prm->w_max) && prm->w_max > ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!(isfinite(prm->w0) && ADSE_FABS(prm->w0) <= prm->w_max)) return ADSE_E_PARAM;
    return ADSE_OK;
}

adse_real_t adse_wlambda_step(adse_real_t w_lambda, adse_real_t grad_w, adse_real_t lambda_bar, adse_real_t k_E,
                              const adse_nullspace_params_t *prm, adse_real_t dt_s, bool *clamped)
{
    adse_real_t rate = -prm->k_w * w_lambda, w;
    bool c = false;
    ADSE_ASSERT(prm != NULL && dt_s > ADSE_R(0.0));

    if (isfinite(grad_w) && isfinite(lambda_bar) && lambda_bar >= ADSE_R(0.0)) {
        rate += prm->k_lambda * k_E * (prm->gamma / (prm->gamma + lambda_bar)) * grad_w;
    }
    w = w_lambda + dt_s * rate;
    {
        /* excitation while the gate is open (header): |w| toward k_E w_max,
         * the first-order approach in closed form (stable for any k_x dt) */
        const adse_real_t sgn = w_lambda < ADSE_R(0.0) ? ADSE_R(-1.0) : ADSE_R(1.0);
        const adse_real_t short_by = k_E * prm->w_max - sgn * w_lambda;
        if (short_by > ADSE_R(0.0)) w += sgn * short_by * (ADSE_R(1.0) - ADSE_EXP(-prm->k_x * dt_s));
    }
    if (w > prm->w_max) {
        w = prm->w_max;
        c = true;
    }
    if (w < -prm->w_max) {
        w = -prm->w_max;
        c = true;
    }
    if (clamped != NULL) *clamped = c;
    return w;
}
