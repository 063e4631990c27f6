/*
 * sfm_kf.c - the SfM observer (8) under stated noise: its gains from the
 * covariance of (beta_hat, chi_hat), an extended Kalman filter on (8)'s state
 * (adse/sfm.h, "Under noise"). State order: beta_hat x, y, z, chi_hat.
 */
#include "adse/sfm.h"

#define N_KF 4

/* Clamp chi to the physical range; true when the bound acted (as sfm.c). */
static bool clamp(adse_real_t *chi, const adse_sfm_params_t *prm)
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

/* A symmetric P with non-negative diagonal: float rounding of P - K H P can
 * leave a tiny negative variance, which the next update would amplify. */
static void tidy(adse_real_t P[N_KF][N_KF])
{
    int r, c;
    for (r = 0; r < N_KF; ++r) {
        if (!(P[r][r] > ADSE_R(0.0))) P[r][r] = ADSE_R(0.0);
        for (c = r + 1; c < N_KF; ++c) {
            const adse_real_t m = ADSE_R(0.5) * (P[r][c] + P[c][r]);
            P[r][c] = m;
            P[c][r] = m;
        }
    }
}

void adse_sfm_kf_init(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta0, adse_real_t chi0)
{
    const adse_real_t vb = ADSE_R(0.5) * prm->sigma_b * prm->sigma_b; /* per axis */
    int r, c;
    adse_sfm_init(s, prm, beta0, chi0);
    for (r = 0; r < N_KF; ++r)
        for (c = 0; c < N_KF; ++c) s->P[r][c] = ADSE_R(0.0);
    s->P[0][0] = vb;
    s->P[1][1] = vb;
    s->P[2][2] = vb;
    s->P[3][3] = prm->chi0_sigma * prm->chi0_sigma * s->chi_hat * s->chi_hat;
}

/* F, the Jacobian of (8)'s model f(b, chi) = (-w S b + chi (u - b (b.u)), -chi^2 b.u). */
static void jacobian(adse_real_t F[N_KF][N_KF], adse_vec3_t b, adse_real_t chi, adse_vec3_t u, adse_real_t w_i)
{
    const adse_real_t bu = adse_v3_dot(b, u);
    const adse_real_t bv[3] = {b.x, b.y, b.z}, uv[3] = {u.x, u.y, u.z};
    int r, c;
    for (r = 0; r < 3; ++r) {
        for (c = 0; c < 3; ++c) F[r][c] = -chi * bv[r] * uv[c];
        F[r][r] -= chi * bu;
        F[r][3] = uv[r] - bv[r] * bu;
        F[3][r] = -chi * chi * uv[r];
    }
    /* -w S(e3) b = w (b.y, -b.x, 0) */
    F[0][1] += w_i;
    F[1][0] -= w_i;
    F[3][3] = ADSE_R(-2.0) * chi * bu;
}

/* P <- Phi P Phi^T + Q, Phi = I + dt F. */
static void propagate(adse_real_t P[N_KF][N_KF], adse_real_t F[N_KF][N_KF], adse_real_t dt_s)
{
    adse_real_t A[N_KF][N_KF], B[N_KF][N_KF];
    int r, c, k;
    for (r = 0; r < N_KF; ++r) {
        for (c = 0; c < N_KF; ++c) { A[r][c] = dt_s * F[r][c] + (r == c ? ADSE_R(1.0) : ADSE_R(0.0)); }
    }
    for (r = 0; r < N_KF; ++r) {
        for (c = 0; c < N_KF; ++c) {
            adse_real_t a = ADSE_R(0.0);
            for (k = 0; k < N_KF; ++k) a += A[r][k] * P[k][c];
            B[r][c] = a;
        }
    }
    for (r = 0; r < N_KF; ++r) {
        for (c = r; c < N_KF; ++c) {
            adse_real_t a = ADSE_R(0.0);
            for (k = 0; k < N_KF; ++k) a += B[r][k] * A[c][k];
            P[r][c] = a;
            P[c][r] = a;
        }
    }
}

adse_status_t adse_sfm_kf_predict(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta, adse_vec3_t u_ij,
                                  adse_real_t w_i, adse_real_t dt_s)
{
    adse_real_t F[N_KF][N_KF], q, chi2;
    adse_vec3_t b, w, b_dot;
    bool clamped;
    int r, c;
    ADSE_ASSERT(s != NULL && prm != NULL);
    if (!(dt_s > ADSE_R(0.0))) return ADSE_E_DT;

    /* (11) from the measured bearing, as adse_sfm_step */
    w = adse_v3_project(beta, u_ij);
    s->lambda = adse_v3_norm2(w);
    s->xi = adse_v3_sub(s->beta_hat, beta);

    b = s->beta_hat;
    if (!adse_v3_normalize(&b, s->beta_hat, ADSE_R(0.5))) b = beta;
    jacobian(F, b, s->chi_hat, u_ij, w_i);
    propagate(s->P, F, dt_s);
    chi2 = s->chi_hat * s->chi_hat;
    q = dt_s * prm->sigma_u * prm->sigma_u * chi2;
    for (r = 0; r < 3; ++r) {
        const adse_real_t br[3] = {b.x, b.y, b.z};
        for (c = 0; c < 3; ++c) s->P[r][c] += q * ((r == c ? ADSE_R(1.0) : ADSE_R(0.0)) - br[r] * br[c]);
    }
    s->P[3][3] += q * chi2;

    /* (8) without innovation: the model at the estimate */
    b_dot = adse_v3_add(adse_v3_scale(adse_v3_skew_e3(b), -w_i), adse_v3_scale(adse_v3_project(b, u_ij), s->chi_hat));
    s->beta_hat = adse_v3_axpy(s->beta_hat, dt_s, b_dot);
    s->chi_hat += dt_s * (-chi2 * adse_v3_dot(u_ij, b));

    clamped = clamp(&s->chi_hat, prm);
    if (!(s->lambda > prm->lambda_floor)) ++s->n_degenerate;
    if (clamped) {
        ++s->n_clamped;
        return ADSE_W_CLAMPED;
    }
    return s->lambda > prm->lambda_floor ? ADSE_OK : ADSE_W_DEGENERATE;
}

/* inv = S^-1 for the symmetric positive definite 3x3 S (adjugate). */
static bool inverse3(adse_real_t inv[3][3], adse_real_t S[3][3])
{
    adse_real_t det;
    int r, c;
    inv[0][0] = S[1][1] * S[2][2] - S[1][2] * S[2][1];
    inv[0][1] = S[0][2] * S[2][1] - S[0][1] * S[2][2];
    inv[0][2] = S[0][1] * S[1][2] - S[0][2] * S[1][1];
    inv[1][1] = S[0][0] * S[2][2] - S[0][2] * S[2][0];
    inv[1][2] = S[0][2] * S[1][0] - S[0][0] * S[1][2];
    inv[2][2] = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    inv[1][0] = inv[0][1];
    inv[2][0] = inv[0][2];
    inv[2][1] = inv[1][2];
    det = S[0][0] * inv[0][0] + S[0][1] * inv[1][0] + S[0][2] * inv[2][0];
    if (!(det > ADSE_R(0.0)) || !isfinite(det)) return false;
    for (r = 0; r < 3; ++r)
        for (c = 0; c < 3; ++c) inv[r][c] /= det;
    return true;
}

adse_status_t adse_sfm_kf_update(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta)
{
    const adse_real_t vb = ADSE_R(0.5) * prm->sigma_b * prm->sigma_b; /* per axis */
    adse_real_t S[3][3], Si[3][3], K[N_KF][3], KHP[N_KF][N_KF];
    adse_vec3_t r3 = adse_v3_sub(beta, s->beta_hat);
    const adse_real_t rv[3] = {r3.x, r3.y, r3.z};
    adse_real_t dx[N_KF];
    int r, c, k;
    ADSE_ASSERT(s != NULL && prm != NULL);
    for (r = 0; r < 3; ++r)
        for (c = 0; c < 3; ++c) S[r][c] = s->P[r][c] + (r == c ? vb : ADSE_R(0.0));
    if (!inverse3(Si, S)) return ADSE_W_DEGENERATE;
    for (r = 0; r < N_KF; ++r) {
        for (c = 0; c < 3; ++c) {
            adse_real_t a = ADSE_R(0.0);
            for (k = 0; k < 3; ++k) a += s->P[r][k] * Si[k][c];
            K[r][c] = a;
        }
        dx[r] = K[r][0] * rv[0] + K[r][1] * rv[1] + K[r][2] * rv[2];
    }
    for (r = 0; r < N_KF; ++r)
        for (c = 0; c < N_KF; ++c) KHP[r][c] = K[r][0] * s->P[0][c] + K[r][1] * s->P[1][c] + K[r][2] * s->P[2][c];
    for (r = 0; r < N_KF; ++r)
        for (c = 0; c < N_KF; ++c) s->P[r][c] -= KHP[r][c];
    tidy(s->P);
    s->beta_hat = adse_v3_add(s->beta_hat, adse_v3(dx[0], dx[1], dx[2]));
    s->chi_hat += dx[3];
    if (clamp(&s->chi_hat, prm)) {
        ++s->n_clamped;
        return ADSE_W_CLAMPED;
    }
    return ADSE_OK;
}
