/*
 * params_desc.c - the strings of the parameter table and value access by row
 * (adse/params.h). A translation unit of its own so that firmware, which only
 * checks parameters, links none of the strings.
 */
#include "adse/params.h"

#include <string.h>

#define STR_(x) #x
#define STR(x) STR_(x)
#define DESC_ROW(g, t, n, k, d, lo, hi, u, doc) {k, STR(ADSE_PARAM_PATH(g, n)), u, doc},
static const adse_param_desc_t DESC[ADSE_PARAM_COUNT] = {ADSE_PARAMS_TABLE(DESC_ROW)};

const adse_param_desc_t *adse_param_desc(adse_param_id_t id)
{
    ADSE_ASSERT((int)id >= 0 && id < ADSE_PARAM_COUNT);
    return &DESC[id];
}

const char *adse_params_relation(adse_param_id_t id)
{
    switch (id) {
    case ADSE_PARAM_top_max_dt_us: return "max_dt_us must be at least tick_us";
    case ADSE_PARAM_top_broadcast_period_us:
        return "broadcast_period_us must not exceed max_msg_age_us (neighbours would drop every message as too old)";
    case ADSE_PARAM_top_lambda_floor: return "lambda_floor^p times the most edges must stay finite";
    case ADSE_PARAM_top_energy_window_us: return "energy_window_us must be a multiple of 50 us (the blocks of (10))";
    case ADSE_PARAM_top_E_hi: return "E_hi must be above E_lo (k_E of (16) maps [E_lo, E_hi] to [0, 1])";
    case ADSE_PARAM_sfm_chi_max: return "chi_max must be above chi_min";
    case ADSE_PARAM_nullspace_w0: return "|w_lambda0| must not exceed w_lambda_max";
    case ADSE_PARAM_cons_k_i:
        return "consensus_gamma, consensus_k_p and consensus_k_i must keep explicit Euler stable at tick_us, with the "
               "neighbours' states held broadcast_period_us, for degree <= min(ADSE_MAX_NEIGHBORS, n_agents - 1), also "
               "at "
               "the lambda^p channel's sub-stepped gains for a share of n_agents and of 1 / n_agents, and "
               "consensus_gamma x tick x 2 n_agents within 4096 sub-steps (adse/consensus.h, 'Log channel', 'Team "
               "size')";
    case ADSE_PARAM_cons_outer_k_i:
        return "consensus_gamma_outer, consensus_k_p_outer and consensus_k_i_outer must keep explicit Euler stable "
               "at tick_us, with the neighbours' states held broadcast_period_us, for degree <= "
               "min(ADSE_MAX_NEIGHBORS, n_agents - 1) "
               "(adse/consensus.h)";
    case ADSE_PARAM_nullspace_k_w: return "k_w * max_dt_us must stay below 2 (explicit Euler of (15))";
    case ADSE_PARAM_sfm_h: return "h * tick_us must stay below 2 (explicit Euler of (8))";
    case ADSE_PARAM_top_max_speed_mps:
        return "max_speed_mps must be at least twice the commanded speed, max(sqrt(2 nu_star), u_F_max)";
    case ADSE_PARAM_top_max_rate_rad_s:
        return "max_rate_rad_s must be at least 3 (w_lambda_max + k_yaw_fov camera_fov_half_angle_rad), 3 times the "
               "yaw rate the laws command";
    default: return "it must be inside the range of its row (adse/params.h)";
    }
}

adse_param_id_t adse_param_find(const char *key)
{
    adse_param_id_t id;
    ADSE_ASSERT(key != NULL);
    for (id = (adse_param_id_t)0; id < ADSE_PARAM_COUNT; id = (adse_param_id_t)(id + 1)) {
        if (strcmp(DESC[id].key, key) == 0) break;
    }
    return id;
}

double adse_param_get(const adse_params_t *prm, adse_param_id_t id)
{
    const adse_param_info_t *r = adse_param_info(id);
    const unsigned char *at = (const unsigned char *)prm + r->offset;
    ADSE_ASSERT(prm != NULL);
    switch ((adse_param_type_t)r->type) {
    case ADSE_PT_U8: return (double)*(const uint8_t *)(const void *)at;
    case ADSE_PT_BOOL: return *(const bool *)(const void *)at ? 1.0 : 0.0;
    case ADSE_PT_MOTION: return (double)(int)*(const adse_motion_t *)(const void *)at;
    case ADSE_PT_INT: return (double)*(const int *)(const void *)at;
    case ADSE_PT_I64: return (double)*(const int64_t *)(const void *)at;
    case ADSE_PT_REAL:
    default: return (double)*(const adse_real_t *)(const void *)at;
    }
}

/* v within [lo, hi] (NaN: lo): the conversions below are then defined. */
static double within(double v, double lo, double hi) { return v >= lo ? (v <= hi ? v : hi) : lo; }

void adse_param_set(adse_params_t *prm, adse_param_id_t id, double v)
{
    const adse_param_info_t *r = adse_param_info(id);
    unsigned char *at = (unsigned char *)prm + r->offset;
    ADSE_ASSERT(prm != NULL);
    switch ((adse_param_type_t)r->type) {
    case ADSE_PT_U8: *(uint8_t *)(void *)at = (uint8_t)within(v, 0.0, 255.0); break;
    case ADSE_PT_BOOL: *(bool *)(void *)at = v != 0.0; break;
    case ADSE_PT_MOTION: *(adse_motion_t *)(void *)at = (adse_motion_t)(int)within(v, 0.0, 255.0); break;
    case ADSE_PT_INT: *(int *)(void *)at = (int)within(v, -2147483647.0, 2147483647.0); break;
    case ADSE_PT_I64: *(int64_t *)(void *)at = (int64_t)within(v, -9.2e18, 9.2e18); break;
    case ADSE_PT_REAL:
    default: *(adse_real_t *)(void *)at = (adse_real_t)v; break;
    }
}
