/* observ.c - observability index (11) and the unconstrained active law (12). */
#include "adse/observ.h"

/* Largest |p| for which an integer exponent is done by multiplication. */
#define INT_POW_MAX 16

/*
 * x^p for x > 0. The paper's exponents (p = -5, p - 1 = -6) are integers:
 * repeated squaring costs a few multiplies and one divide where powf costs
 * a log and an exp (this runs per edge per tick at 500 Hz on the M4F).
 */
static adse_real_t pow_pos(adse_real_t x, adse_real_t p)
{
    adse_real_t r = ADSE_R(1.0), b = x;
    int n;
    if (!(ADSE_FABS(p) <= (adse_real_t)INT_POW_MAX) || ADSE_FLOOR(p) != p) return ADSE_POW(x, p);
    n = (int)ADSE_FABS(p);
    while (n > 0) {
        if (n & 1) r *= b;
        b *= b;
        n >>= 1;
    }
    return p < ADSE_R(0.0) ? ADSE_R(1.0) / r : r;
}

adse_real_t adse_observ_lambda(adse_vec3_t beta_ij, adse_vec3_t u_ij)
{
    /* (11): Omega Omega^T = u^T P P u = |P u|^2 (P idempotent and symmetric). */
    return adse_v3_norm2(adse_v3_project(beta_ij, u_ij));
}

adse_real_t adse_observ_pow(adse_real_t lambda, adse_real_t p, adse_real_t floor, bool *floored)
{
    /* (11): a negative power of lambda ~ 0 is infinite; the floor keeps the
     * sum finite and lambda-bar at about the floor for a degenerate edge. */
    const bool f = !(lambda > floor);
    if (floored != NULL) *floored = f;
    return pow_pos(f ? floor : lambda, p);
}

adse_real_t adse_observ_lambda_bar(adse_real_t sum_pow, adse_real_t p)
{
    /* (11): lambda-bar = (sum lambda^p)^(1/p). */
    if (!(sum_pow > ADSE_R(0.0)) || !isfinite(sum_pow)) return ADSE_R(0.0);
    return ADSE_POW(sum_pow, ADSE_R(1.0) / p);
}

adse_vec3_t adse_observ_grad_edge(adse_vec3_t beta_ij, adse_vec3_t u_ij, adse_real_t lambda_bar, adse_real_t p,
                                  adse_real_t lambda_floor, bool *capped)
{
    const adse_vec3_t w = adse_v3_project(beta_ij, u_ij);
    adse_real_t lambda, factor;
    bool cap = false;
    if (!(lambda_bar > ADSE_R(0.0))) {
        if (capped != NULL) *capped = false;
        return adse_v3_zero();
    }
    lambda = adse_v3_norm2(w);
    if (!(lambda > lambda_floor)) lambda = lambda_floor;
    /* (12): d lambda-bar / d lambda_ij = (lambda_ij/lambda-bar)^(p-1),
     * d lambda_ij / d u_ij = 2 u^T P, d u_ij / d u_i = -I. A true lambda-bar
     * is <= every lambda_ij, so the factor is <= 1; an over-estimate from
     * consensus would make it blow up like (.)^(p-1), hence the cap. */
    if (lambda < lambda_bar) {
        factor = ADSE_R(1.0);
        cap = true;
    } else {
        factor = pow_pos(lambda / lambda_bar, p - ADSE_R(1.0));
    }
    if (capped != NULL) *capped = cap;
    return adse_v3_scale(w, ADSE_R(-2.0) * factor);
}

adse_status_t adse_active_params_check(const adse_active_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    if (!(prm->k_nu > ADSE_R(0.0)) || !isfinite(prm->k_nu)) return ADSE_E_PARAM;
    if (!(prm->nu_star > ADSE_R(0.0)) || !isfinite(prm->nu_star)) return ADSE_E_PARAM;
    if (!(prm->k_lambda >= ADSE_R(0.0)) || !isfinite(prm->k_lambda)) return ADSE_E_PARAM;
    return ADSE_OK;
}

adse_status_t adse_active_step(adse_vec3_t *u_next, adse_vec3_t u_i, adse_vec3_t grad, const adse_active_params_t *prm,
                               adse_real_t dt_s)
{
    adse_real_t n2, nu_next, s;
    adse_vec3_t g_perp, dir;
    ADSE_ASSERT(u_next != NULL && prm != NULL);
    if (!(dt_s > ADSE_R(0.0))) return ADSE_E_DT;
    n2 = adse_v3_norm2(u_i);
    if (!(n2 > ADSE_REAL_EPS * ADSE_R(2.0) * prm->nu_star)) {
        *u_next = u_i;
        return ADSE_W_DEGENERATE;
    }

    /* (12): the gradient term is orthogonal to u (I - u u^T/(2 nu) is the
     * projector onto u's orthogonal complement), so along u only the speed
     * term acts and nu' = u^T u' = -k_nu (nu - nu*) exactly. Integrate that
     * in closed form: no overshoot and no dependence of |u| on dt or on the
     * gradient. */
    nu_next = prm->nu_star + (ADSE_R(0.5) * n2 - prm->nu_star) * ADSE_EXP(-prm->k_nu * dt_s);

    /* (12), second term: Euler step of the direction. Adding an orthogonal
     * vector never shortens u, so the result is normalisable; its length is
     * then set to sqrt(2 nu_next) from above. */
    g_perp = adse_v3_axpy(grad, -adse_v3_dot(u_i, grad) / n2, u_i);
    dir = adse_v3_axpy(u_i, dt_s * prm->k_lambda, g_perp);
    s = ADSE_SQRT(ADSE_R(2.0) * nu_next / adse_v3_norm2(dir));
    *u_next = adse_v3_scale(dir, s);
    return ADSE_OK;
}
