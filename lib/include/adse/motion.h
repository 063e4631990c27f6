/*
 * adse/motion.h - the motion modes: what an agent does with its velocity.
 *
 * A mode is one file lib/src/motion_<name>.c defining its start and step
 * functions, plus one row in motion.c (its uses flags, name and the two
 * dispatch cases) and one value of adse_motion_t. The step computes only what
 * the mode's `uses` flags ask for, then calls its step once per tick after the
 * localization filter (6):
 *
 *   hold              zero velocity (localize only)                 motion_hold.c
 *   active            (12), paper case 1                            motion_active.c
 *   random            random walk of the direction, case 2          motion_random.c
 *   formation         bearing formation law (u^F, w^F), case 3      motion_formation.c
 *   formation-active  formation + null-space rotation (13)-(16), 4  motion_formation.c
 *
 * Modes are pure functions of their state and inputs (no globals);
 * deterministic; reentrant. Cost: a few dozen flops per tick.
 */
#ifndef ADSE_MOTION_H
#define ADSE_MOTION_H

#include "adse/config.h"
#include "adse/linalg.h"
#include "adse/params.h"
#include "adse/status.h"

/* What a mode keeps between ticks (part of adse_agent_t). */
typedef struct {
    adse_vec3_t u_cmd_b;  /* velocity command, own yaw frame [m/s] */
    adse_real_t w_cmd;    /* yaw-rate command [rad/s] */
    adse_real_t w_lambda; /* this agent's copy of (15) [rad/s] */
    adse_real_t k_E;      /* (16) */
    uint64_t rng;         /* the agent's own random stream (random mode) */
} adse_motion_state_t;

/* Counted fallbacks of the modes. */
typedef struct {
    uint64_t n_speed_degenerate;    /* (12) with |u| ~ 0 */
    uint64_t n_wlambda_clamped;     /* (15) hit +-w_max */
    uint64_t n_formation_saturated; /* the formation input hit u_F_max */
} adse_motion_counters_t;

/* What the step hands a mode this tick. */
typedef struct {
    adse_real_t dt_s;
    adse_real_t lambda_bar; /* consensus estimate of lambda-bar (11) */
    adse_vec3_t grad;       /* (d lambda-bar / d u_i)^T, own frame (USES_GRAD) */
    adse_vec3_t u_F;        /* formation terms (USES_FORMATION); the mode bounds them in place */
    adse_real_t w_F;
    adse_vec3_t r_i;        /* null-space direction of (13), own frame (USES_NULLSPACE) */
    adse_real_t grad_w_sum; /* estimate of the sum (14) over agents (USES_NULLSPACE) */
    adse_real_t energy_sum; /* estimate of E (10) over all edges, at least own_energy (USES_NULLSPACE) */
} adse_motion_in_t;

#define ADSE_MOTION_USES_GRAD 1u      /* needs grad */
#define ADSE_MOTION_USES_FORMATION 2u /* needs u_F, w_F (the pass over neighbours adds them up) */
#define ADSE_MOTION_USES_NULLSPACE 4u /* needs r_i, grad_w_sum, energy_sum (and publishes its (14) share) */

/* What mode m needs computed (ADSE_MOTION_USES_*); 0 for a value that is not a mode. */
unsigned adse_motion_uses(adse_motion_t m);
/* At init: dir is a unit direction (given, or drawn from the agent's stream). */
void adse_motion_start(adse_motion_t m, adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir);
/* Each tick: ADSE_OK or an ADSE_W_* fallback (counted in *cnt). Formation modes
 * bound in->u_F, in->w_F in place (the telemetry reports the bounded terms). */
adse_status_t adse_motion_step(adse_motion_t m, adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                               adse_motion_counters_t *cnt);
/* The scenario name of mode m ("active", "formation-active", ...; NULL if not a mode),
 * and the mode of a name (ADSE_MOTION_COUNT if none). Host side (strings). */
const char *adse_motion_name(adse_motion_t m);
adse_motion_t adse_motion_from_name(const char *name);

/* The modes, one file each: what adse_motion_start / _step dispatch to (a
 * switch, not function pointers, so the tick's call graph and its worst-case
 * stack stay statically known). */
#define ADSE_MOTION_MODE_API(name)                                                                                     \
    void adse_motion_##name##_start(adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir);               \
    adse_status_t adse_motion_##name##_step(adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,   \
                                            adse_motion_counters_t *cnt);
ADSE_MOTION_MODE_API(hold)
ADSE_MOTION_MODE_API(active)
ADSE_MOTION_MODE_API(random)
ADSE_MOTION_MODE_API(formation)
ADSE_MOTION_MODE_API(formation_active)

#endif /* ADSE_MOTION_H */
