/*
 * params.c - defaults and checks of adse_params_t, generated from the one
 * table ADSE_PARAMS_TABLE (adse/params.h).
 */
#include "adse/params.h"

#include <math.h>
#include <string.h>

#include "adse/energy.h"

/* Defaults: REAL rows go through ADSE_R so the float build gets the float literal
 * itself (decimal -> float directly, not decimal -> double -> float). */
#define DEFAULT_U8(d) ((uint8_t)(d))
#define DEFAULT_BOOL(d) ((d) != 0)
#define DEFAULT_MOTION(d) ((adse_motion_t)(d))
#define DEFAULT_INT(d) ((int)(d))
#define DEFAULT_I64(d) ((int64_t)(d))
#define DEFAULT_REAL(d) ADSE_R(d)
#define SET_DEFAULT(g, t, n, k, d, lo, hi, u, doc) prm->ADSE_PARAM_PATH(g, n) = DEFAULT_##t(d);

void adse_params_default(adse_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    memset(prm, 0, sizeof *prm);
    ADSE_PARAMS_TABLE(SET_DEFAULT)
}

/* ------------------------------------------------------------------ rows */

#define PT_U8 ADSE_PT_U8
#define PT_BOOL ADSE_PT_BOOL
#define PT_MOTION ADSE_PT_MOTION
#define PT_INT ADSE_PT_INT
#define PT_I64 ADSE_PT_I64
#define PT_REAL ADSE_PT_REAL
#define INFO_ROW(g, t, n, k, d, lo, hi, u, doc)                                                                        \
    {(uint16_t)offsetof(adse_params_t, ADSE_PARAM_PATH(g, n)), (uint8_t)PT_##t, (adse_real_t)(lo), (adse_real_t)(hi)},
static const adse_param_info_t INFO[ADSE_PARAM_COUNT] = {ADSE_PARAMS_TABLE(INFO_ROW)};

const adse_param_info_t *adse_param_info(adse_param_id_t id)
{
    ADSE_ASSERT((int)id >= 0 && id < ADSE_PARAM_COUNT);
    return &INFO[id];
}

/* A row's value in adse_real_t (exact for every accepted value of the integer rows:
 * their ranges stay below 2^24). */
static adse_real_t row_value(const adse_params_t *prm, const adse_param_info_t *r)
{
    const void *at = (const unsigned char *)prm + r->offset;
    switch ((adse_param_type_t)r->type) {
    case ADSE_PT_U8: return (adse_real_t) * (const uint8_t *)at;
    case ADSE_PT_BOOL: return *(const bool *)at ? ADSE_R(1.0) : ADSE_R(0.0);
    case ADSE_PT_MOTION: return (adse_real_t)(int)*(const adse_motion_t *)at;
    case ADSE_PT_INT: return (adse_real_t) * (const int *)at;
    case ADSE_PT_I64: return (adse_real_t) * (const int64_t *)at;
    case ADSE_PT_REAL:
    default: return *(const adse_real_t *)at;
    }
}

/* ------------------------------------------------------------------ checks */

/* The largest degree an agent of this team can have: the consensus checks'
 * bound (a 32-neighbour build of an 8-agent team is as stable as a 7). */
static int degree_max(const adse_params_t *prm)
{
    return prm->n_agents - 1 < ADSE_MAX_NEIGHBORS ? prm->n_agents - 1 : ADSE_MAX_NEIGHBORS;
}

/* Euler at the tick, and the neighbours' states held over the broadcast
 * period: its ticks, and one more for a jittery clock (adse/consensus.h,
 * 'Stability of held states'). */

static bool euler_ok(const adse_consensus_params_t *cp, const adse_params_t *prm)
{
    const adse_real_t dt_s = (adse_real_t)prm->tick_us * ADSE_R(1e-6);
    const int64_t hold = (prm->broadcast_period_us + prm->tick_us - 1) / prm->tick_us;
    const int deg = degree_max(prm);
    if (adse_consensus_params_check(cp, dt_s, deg) != ADSE_OK) return false;
    if (hold <= 1) return true;
    if (hold >= ADSE_CONSENSUS_HOLD_MAX) return false;
    return adse_consensus_hold_check(cp, dt_s, (int)hold, deg) == ADSE_OK &&
           adse_consensus_hold_check(cp, dt_s, (int)hold + 1, deg) == ADSE_OK;
}

/* The gains of the lambda^p channel, which runs in ln (adse/consensus.h,
 * 'Log channel', 'Team size'): its input term's slope in y_i is gamma dt q per
 * tick, q = r_i e^{-y_i} in [0, n_agents] at the equilibrium, and the step
 * cuts it into n sub-steps of slope gamma dt q / n <= 1 each. The checks take
 * the channel at both ends of q as a linear one of the same per-tick slope
 * 1 - (1 - gamma dt q / n)^n: q = n_agents (the agent that holds the whole
 * sum) and q = 1 / n_agents (one with a share far below average; at 0 the
 * average mode is held only by the others, not by itself). Before the
 * sub-steps the upper end was gamma n_agents itself, which bounded the team to
 * n_agents = 8 at the 2 ms tick and the default gains. */
static adse_real_t log_gain(const adse_params_t *prm, adse_real_t q)
{
    const adse_real_t dt_s = (adse_real_t)prm->tick_us * ADSE_R(1e-6), gdt = prm->cons.gamma * dt_s;
    const adse_real_t n = (adse_real_t)adse_consensus_log_substeps(gdt, q);
    return (ADSE_R(1.0) - ADSE_POW(ADSE_R(1.0) - gdt * q / n, n)) / dt_s;
}

static void log_ends(const adse_params_t *prm, adse_consensus_params_t ends[2])
{
    ends[0] = ends[1] = prm->cons;
    ends[0].gamma = log_gain(prm, (adse_real_t)prm->n_agents);
    ends[1].gamma = log_gain(prm, ADSE_R(1.0) / (adse_real_t)prm->n_agents);
}

static bool cons_ok(const adse_params_t *prm)
{
    adse_consensus_params_t ends[2];
    const adse_real_t gdt = prm->cons.gamma * (adse_real_t)prm->tick_us * ADSE_R(1e-6);
    /* the clip's ratio, 2 n_agents, within the sub-step bound */
    if (!(gdt * ADSE_R(2.0) * (adse_real_t)prm->n_agents <=
          ADSE_CONSENSUS_LOG_SLOPE * (adse_real_t)(ADSE_CONSENSUS_LOG_SUBSTEPS_MAX - 1))) {
        return false;
    }
    if (!euler_ok(&prm->cons, prm)) return false;
    log_ends(prm, ends);
    return euler_ok(&ends[0], prm) && euler_ok(&ends[1], prm);
}

int adse_params_cons_hold_max(const adse_params_t *prm)
{
    adse_consensus_params_t ends[2];
    adse_real_t dt_s;
    int64_t top;
    int k, deg;
    if (adse_params_check(prm) != ADSE_OK) return 0; /* before the division: tick_us > 0 */
    deg = degree_max(prm);
    dt_s = (adse_real_t)prm->tick_us * ADSE_R(1e-6);
    top = (prm->max_msg_age_us + prm->tick_us - 1) / prm->tick_us;
    log_ends(prm, ends);
    for (k = 2; k <= top && k < ADSE_CONSENSUS_HOLD_MAX; ++k) {
        if (adse_consensus_hold_check(&prm->cons, dt_s, k, deg) != ADSE_OK ||
            adse_consensus_hold_check(&ends[0], dt_s, k, deg) != ADSE_OK ||
            adse_consensus_hold_check(&ends[1], dt_s, k, deg) != ADSE_OK ||
            adse_consensus_hold_check(&prm->cons_outer, dt_s, k, deg) != ADSE_OK) {
            break;
        }
    }
    return k - 1; /* 1 at least: the Euler step, which adse_params_check passed */
}

/* The conditions between fields; the row to blame, or ADSE_PARAM_COUNT. */
static adse_param_id_t cross_check(const adse_params_t *prm)
{
    const adse_real_t max_dt_s = (adse_real_t)prm->max_dt_us * ADSE_R(1e-6);
    if (prm->max_dt_us < prm->tick_us) return ADSE_PARAM_top_max_dt_us;
    if (prm->broadcast_period_us > prm->max_msg_age_us) return ADSE_PARAM_top_broadcast_period_us;
    /* the largest possible sum of floored powers must stay finite */
    if (!isfinite(ADSE_POW(prm->lambda_floor, prm->p) * (adse_real_t)prm->n_agents * (adse_real_t)degree_max(prm))) {
        return ADSE_PARAM_top_lambda_floor;
    }
    if (prm->energy_window_us % ADSE_ENERGY_BLOCKS != 0) return ADSE_PARAM_top_energy_window_us;
    if (!(prm->E_hi > prm->E_lo)) return ADSE_PARAM_top_E_hi;
    /* the leaf modules' own checks add to the rows' ranges only these relations
     * (test_params asserts the leaf checks accept every in-range default) */
    if (!(prm->sfm.chi_min < prm->sfm.chi_max)) return ADSE_PARAM_sfm_chi_max;
    if (!(ADSE_FABS(prm->nullspace.w0) <= prm->nullspace.w_max)) return ADSE_PARAM_nullspace_w0;
    if (!cons_ok(prm)) return ADSE_PARAM_cons_k_i;
    if (!euler_ok(&prm->cons_outer, prm)) return ADSE_PARAM_cons_outer_k_i;
    /* explicit Euler of (15) at the longest accepted tick */
    if (!(prm->nullspace.k_w * max_dt_s < ADSE_R(2.0))) return ADSE_PARAM_nullspace_k_w;
    /* explicit Euler of (8) at the nominal tick: xi's modes orthogonal to v decay as (1 - h dt)^k
     * (the mode along v, 2 sqrt(alpha lambda), depends on the motion and is not checked here) */
    if (!(prm->sfm.h * (adse_real_t)prm->tick_us * ADSE_R(1e-6) < ADSE_R(2.0))) return ADSE_PARAM_sfm_h;
    /* the physical bounds must let the team fly what its motion laws command, with a margin for
     * the autopilot's overshoot (measured: paper-4 needs 3 m/s at u_F_max = 2, 1.5 rad/s at w_max 0.6) */
    if (!(prm->max_speed_mps >= ADSE_R(2.0) * ADSE_SQRT(ADSE_R(2.0) * prm->active.nu_star) &&
          prm->max_speed_mps >= ADSE_R(2.0) * prm->u_F_max)) {
        return ADSE_PARAM_top_max_speed_mps;
    }
    /* the yaw rates the laws command: (15)'s and the field-of-view law's bound (adse/agent.h) */
    if (!(prm->max_rate_rad_s >= ADSE_R(3.0) * (prm->nullspace.w_max + prm->k_yaw_fov * prm->camera_fov_rad))) {
        return ADSE_PARAM_top_max_rate_rad_s;
    }
    return ADSE_PARAM_COUNT;
}

adse_status_t adse_params_check_field(const adse_params_t *prm, adse_param_id_t *bad_id)
{
    adse_param_id_t id;
    ADSE_ASSERT(prm != NULL);
    for (id = (adse_param_id_t)0; id < ADSE_PARAM_COUNT; id = (adse_param_id_t)(id + 1)) {
        const adse_real_t v = row_value(prm, &INFO[id]);
        if (!(v >= INFO[id].min && v <= INFO[id].max)) break; /* NaN fails too */
    }
    if (id == ADSE_PARAM_COUNT) id = cross_check(prm);
    if (bad_id != NULL) *bad_id = id;
    return id == ADSE_PARAM_COUNT ? ADSE_OK : ADSE_E_PARAM;
}

adse_status_t adse_params_check(const adse_params_t *prm) { return adse_params_check_field(prm, NULL); }

/* ------------------------------------------------------------------ leaf defaults */

#define PAPER(T, fn, member)                                                                                           \
    T fn(void)                                                                                                         \
    {                                                                                                                  \
        adse_params_t prm;                                                                                             \
        adse_params_default(&prm);                                                                                     \
        return prm.member;                                                                                             \
    }
PAPER(adse_loc_params_t, adse_loc_params_paper, loc)
PAPER(adse_sfm_params_t, adse_sfm_params_paper, sfm)
PAPER(adse_active_params_t, adse_active_params_paper, active)
PAPER(adse_consensus_params_t, adse_consensus_params_paper, cons)
PAPER(adse_consensus_params_t, adse_consensus_outer_params_paper, cons_outer)
PAPER(adse_nullspace_params_t, adse_nullspace_params_paper, nullspace)
