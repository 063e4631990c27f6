/*
 * msg.c - validation of a decoded inter-agent message (design.md sect. 4):
 * the wire codec trusts nothing, and neither does the step.
 *
 * Cost matters: the firmware validates every received message twice per tick
 * (the loop's screen, then the step's own contract), so the checks are shaped
 * for a Cortex-M4F: one finiteness pass instead of a classify-and-branch per
 * value, squared norms instead of square roots.
 */
#include "adse/msg.h"

#include <math.h>

/*
 * Finiteness of many values at once: x * 0 is +-0 for every finite x and NaN
 * for +-Inf and NaN, and a sum of zeros is never NaN (nor can it overflow),
 * so the accumulated sum is NaN exactly when one of the values is not
 * finite. One multiply-accumulate per value, one test at the end. (The
 * product cannot be folded to 0 by the compiler: that needs -ffinite-math-only,
 * which config.h refuses.)
 */
static adse_real_t nf3(adse_real_t acc, adse_vec3_t v)
{
    return acc + v.x * ADSE_R(0.0) + v.y * ADSE_R(0.0) + v.z * ADSE_R(0.0);
}

adse_status_t adse_msg_validate(const adse_msg_t *m, int n_agents, adse_real_t norm_tol)
{
    /* | |b| - 1 | <= tol  <=>  (1 - tol)^2 <= |b|^2 <= (1 + tol)^2  (tol < 1) */
    const adse_real_t lo2 = (ADSE_R(1.0) - norm_tol) * (ADSE_R(1.0) - norm_tol);
    const adse_real_t hi2 = (ADSE_R(1.0) + norm_tol) * (ADSE_R(1.0) + norm_tol);
    adse_real_t acc;
    int k, j, c, nb;

    ADSE_ASSERT(m != NULL);
    nb = (int)m->n_bearings;
    if ((int)m->sender >= n_agents || nb > ADSE_MAX_NEIGHBORS) return ADSE_E_MSG_FIELD;
    if ((m->cons_absent >> ADSE_CONS_CHANNELS) != 0u || (m->flags & (uint8_t)~ADSE_MSG_PARTIAL) != 0u)
        return ADSE_E_MSG_FIELD;
    acc = nf3(nf3(nf3(m->pose.psi * ADSE_R(0.0), m->pose.p), m->p_dot), m->u_b) + m->psi_dot * ADSE_R(0.0) +
          m->w * ADSE_R(0.0);
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) acc += m->cons[c].x * ADSE_R(0.0) + m->cons[c].z * ADSE_R(0.0);
    for (k = 0; k < nb; ++k) acc = nf3(nf3(acc, m->bearing[k]), m->bearing_rate[k]) + m->chi_hat[k] * ADSE_R(0.0);
    if (isnan(acc)) return ADSE_E_MSG_NONFINITE;
    for (k = 0; k < nb; ++k) {
        const adse_id_t id = m->bearing_id[k];
        const adse_real_t n2 = adse_v3_norm2(m->bearing[k]);
        if ((int)id >= n_agents || id == m->sender) return ADSE_E_MSG_FIELD;
        for (j = 0; j < k; ++j) {
            if (m->bearing_id[j] == id) return ADSE_E_MSG_FIELD; /* nb <= ADSE_MAX_NEIGHBORS: O(nb^2) is small */
        }
        if (!(n2 >= lo2 && n2 <= hi2)) return ADSE_E_MSG_BEARING;
        if (m->chi_hat[k] < ADSE_R(0.0)) return ADSE_E_MSG_FIELD;
    }
    return ADSE_OK;
}
