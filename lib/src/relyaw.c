/* relyaw.c - relative yaw from a reciprocal bearing pair (Sect. III-C, [11]). */
#include "adse/relyaw.h"

/*
 * From (2), R_i beta_ij = p_ij/d_ij = -R_j beta_ji, hence
 * beta_ij = -Rz(psi_ij) beta_ji: the horizontal part of beta_ij is that of
 * -beta_ji turned by psi_ij about z, and psi_ij is the signed planar angle
 * atan2(a x b, a . b) with a = -beta_ji[xy], b = beta_ij[xy]. atan2 is
 * scale-free, so no normalisation is needed; it is only ill-conditioned when
 * a horizontal part is short, which is what min_xy rejects.
 */
adse_status_t adse_relyaw(adse_real_t *psi_ij_rad, adse_vec3_t beta_ij, adse_vec3_t beta_ji, adse_real_t min_xy)
{
    const adse_real_t ax = -beta_ji.x, ay = -beta_ji.y;
    const adse_real_t bx = beta_ij.x, by = beta_ij.y;
    const adse_real_t min_xy2 = min_xy * min_xy;

    ADSE_ASSERT(psi_ij_rad != NULL);
    if (!adse_v3_isfinite(beta_ij) || !adse_v3_isfinite(beta_ji)) return ADSE_E_BEARING_NONFINITE;
    if (!(min_xy > ADSE_R(0.0)) || !isfinite(min_xy)) return ADSE_E_PARAM;
    if (!(ax * ax + ay * ay >= min_xy2) || !(bx * bx + by * by >= min_xy2)) return ADSE_W_DEGENERATE;

    /* atan2 returns [-pi, pi]; the contract is [-pi, pi). */
    *psi_ij_rad = adse_wrap_pi(ADSE_ATAN2(ax * by - ay * bx, ax * bx + ay * by));
    return ADSE_OK;
}
