/* sfm.c - inverse-depth SfM observer (8) of one reciprocal edge. */
#include "adse/sfm.h"

adse_status_t adse_sfm_params_check(const adse_sfm_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    /* Written as positive comparisons so that NaN fails every test. */
    if (!(prm->alpha > ADSE_R(0.0)) || !isfinite(prm->alpha)) return ADSE_E_PARAM;
    if (!(prm->h > ADSE_R(0.0)) || !isfinite(prm->h)) return ADSE_E_PARAM;
    if (!(prm->chi_min > ADSE_R(0.0)) || !(prm->chi_max > prm->chi_min) || !isfinite(prm->chi_max)) return ADSE_E_PARAM;
    if (!(prm->lambda_floor > ADSE_R(0.0)) || !isfinite(prm->lambda_floor)) return ADSE_E_PARAM;
    return ADSE_OK;
}

/* Bound chi to the physical range; true when the bound acted. */
static bool clamp_chi(adse_real_t *chi, const adse_sfm_params_t *prm)
{
    if (*chi < prm->chi_min) {
        *chi = prm->chi_min;
        return true;
    }
    if (*chi > prm->chi_max) {
        *chi = prm->chi_max;
        return true;
    }
    return false;
}

void adse_sfm_init(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta0, adse_real_t chi0)
{
    ADSE_ASSERT(s != NULL && prm != NULL);
    s->beta_hat = beta0;
    s->chi_hat = chi0;
    (void)clamp_chi(&s->chi_hat, prm);
    s->xi = adse_v3_zero();
    s->lambda = ADSE_R(0.0);
    s->n_degenerate = 0u;
    s->n_clamped = 0u;
}

/*
 * Gain design of Sect. V: H = V C V^T, C = diag(2 sqrt(alpha lambda), h, h).
 * Omega = u^T P is 1x3, so its only right singular vector with a non-zero
 * singular value is v = P u/|P u| and H = h I + (2 sqrt(alpha lambda) - h) v v^T.
 * The v-eigenvalue makes the (xi_v, chi-tilde) pair of (17) critically damped:
 * s^2 + 2 sqrt(alpha lambda) s + alpha lambda = 0.
 * Returns c_over_lambda = (2 sqrt(alpha lambda) - h)/lambda, so that
 * H x = h x + c_over_lambda (w.x) w with w = P u (no normalisation of v
 * needed: v v^T = w w^T/lambda). false (and c_over_lambda = 0, H = h I) when
 * lambda <= lambda_floor, where v is undefined.
 */
static bool gain_rank1(adse_real_t *c_over_lambda, const adse_sfm_params_t *prm, adse_real_t lambda)
{
    if (!(lambda > prm->lambda_floor)) {
        *c_over_lambda = ADSE_R(0.0);
        return false;
    }
    *c_over_lambda = (ADSE_R(2.0) * ADSE_SQRT(prm->alpha * lambda) - prm->h) / lambda;
    return true;
}

adse_mat3_t adse_sfm_gain(const adse_sfm_params_t *prm, adse_vec3_t beta, adse_vec3_t u_ij)
{
    adse_vec3_t w;
    adse_real_t wv[3], c;
    adse_mat3_t H;
    int r, k;
    ADSE_ASSERT(prm != NULL);
    w = adse_v3_project(beta, u_ij);
    wv[0] = w.x;
    wv[1] = w.y;
    wv[2] = w.z;
    H = adse_m3_scale(adse_m3_identity(), prm->h);
    (void)gain_rank1(&c, prm, adse_v3_norm2(w));
    for (r = 0; r < 3; ++r)
        for (k = 0; k < 3; ++k) H.m[r][k] += c * wv[r] * wv[k];
    return H;
}

adse_status_t adse_sfm_step(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta, adse_vec3_t u_ij,
                            adse_real_t w_i, adse_real_t dt_s)
{
    adse_vec3_t w, Hxi, beta_hat_dot;
    adse_real_t c, chi_dot;
    bool excited, clamped;
    ADSE_ASSERT(s != NULL && prm != NULL);
    if (!(dt_s > ADSE_R(0.0))) return ADSE_E_DT;

    /* (8), (11): Omega^T = P u and lambda = Omega Omega^T at the pre-step state. */
    w = adse_v3_project(beta, u_ij);
    s->lambda = adse_v3_norm2(w);
    s->xi = adse_v3_sub(s->beta_hat, beta);
    excited = gain_rank1(&c, prm, s->lambda);
    Hxi = adse_v3_axpy(adse_v3_scale(s->xi, prm->h), c * adse_v3_dot(w, s->xi), w);

    /* (8), first row: the rotation term uses the measured beta, as in the paper,
     * so that it cancels exactly in the error dynamics (17). */
    beta_hat_dot = adse_v3_sub(adse_v3_axpy(adse_v3_scale(adse_v3_skew_e3(beta), -w_i), s->chi_hat, w), Hxi);
    /* (8), second row: -chi^2 u^T beta is the exact inverse-depth dynamics
     * (chi' = -chi^2 d', d' = u^T beta), evaluated at the estimate. */
    chi_dot = -s->chi_hat * s->chi_hat * adse_v3_dot(u_ij, beta) - prm->alpha * adse_v3_dot(w, s->xi);

    s->beta_hat = adse_v3_axpy(s->beta_hat, dt_s, beta_hat_dot);
    s->chi_hat += dt_s * chi_dot;

    /* The quadratic term can escape in finite time under weak excitation
     * (design.md sect. 3): bound chi to the physical range and count it. */
    clamped = clamp_chi(&s->chi_hat, prm);
    if (!excited) ++s->n_degenerate;
    if (clamped) ++s->n_clamped;
    if (clamped) return ADSE_W_CLAMPED;
    return excited ? ADSE_OK : ADSE_W_DEGENERATE;
}
