/*
 * adse/relyaw.h - relative yaw psi_ij from a reciprocal bearing pair (Sect. III-C, [11]).
 *
 * With beta_ij = -Rz(psi_ij) beta_ji, psi_ij = psi_j - psi_i is the planar
 * angle from -beta_ji[xy] to beta_ij[xy]. Undefined when either bearing is
 * close to +-z: reported, never guessed. Cost: one atan2. Reentrant.
 */
#ifndef ADSE_RELYAW_H
#define ADSE_RELYAW_H

#include "adse/linalg.h"
#include "adse/status.h"

/*
 * *psi_ij_rad in [-pi, pi) from unit bearings beta_ij (yaw frame of i) and
 * beta_ji (yaw frame of j). Returns ADSE_W_DEGENERATE, *psi_ij_rad untouched,
 * when the horizontal norm of either bearing is below min_xy.
 * ADSE_E_BEARING_NONFINITE on a non-finite bearing, ADSE_E_PARAM unless
 * min_xy > 0 (finite); *psi_ij_rad untouched on both. Bearings need not be
 * exactly unit: only the directions of their horizontal parts are used.
 */
adse_status_t adse_relyaw(adse_real_t *psi_ij_rad, adse_vec3_t beta_ij, adse_vec3_t beta_ji, adse_real_t min_xy);

#endif /* ADSE_RELYAW_H */
