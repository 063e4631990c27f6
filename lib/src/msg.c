/*
 * msg.c - validation of a decoded inter-agent message (design.md sect. 4):
 * the wire codec trusts nothing, and neither does the step.
 */
#include "adse/msg.h"

#include <math.h>

static bool v3_unit(adse_vec3_t v, adse_real_t tol)
{
    return ADSE_FABS(adse_v3_norm(v) - ADSE_R(1.0)) <= tol;
}

adse_status_t adse_msg_validate(const adse_msg_t *m, int n_agents, adse_real_t norm_tol)
{
    int k, c;
    uint32_t seen = 0u;

    ADSE_ASSERT(m != NULL);
    if ((int)m->sender >= n_agents || m->n_bearings > ADSE_MAX_NEIGHBORS) return ADSE_E_MSG_FIELD;
    if (!adse_v3_isfinite(m->pose.p) || !isfinite(m->pose.psi) || !adse_v3_isfinite(m->p_dot) ||
        !isfinite(m->psi_dot) || !adse_v3_isfinite(m->u_b) || !isfinite(m->w)) {
        return ADSE_E_MSG_NONFINITE;
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        if (!isfinite(m->cons[c].x) || !isfinite(m->cons[c].z)) return ADSE_E_MSG_NONFINITE;
    }
    for (k = 0; k < (int)m->n_bearings; ++k) {
        const uint8_t id = m->bearing_id[k];
        if ((int)id >= n_agents || id == m->sender || (seen & (1u << id)) != 0u) return ADSE_E_MSG_FIELD;
        seen |= 1u << id;
        if (!adse_v3_isfinite(m->bearing[k]) || !adse_v3_isfinite(m->bearing_rate[k]) || !isfinite(m->chi_hat[k])) {
            return ADSE_E_MSG_NONFINITE;
        }
        if (!v3_unit(m->bearing[k], norm_tol)) return ADSE_E_MSG_BEARING;
        if (m->chi_hat[k] < ADSE_R(0.0)) return ADSE_E_MSG_FIELD;
    }
    return ADSE_OK;
}
