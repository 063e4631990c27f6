/*
 * motion.c - the motion modes by adse_motion_t (adse/motion.h): what each
 * needs, and the dispatch to its file.
 */
#include "adse/motion.h"

#include <string.h>

static const uint8_t USES[ADSE_MOTION_COUNT] = {
    [ADSE_MOTION_HOLD] = 0u,
    [ADSE_MOTION_ACTIVE] = ADSE_MOTION_USES_GRAD,
    [ADSE_MOTION_RANDOM] = 0u,
    [ADSE_MOTION_FORMATION] = ADSE_MOTION_USES_FORMATION,
    [ADSE_MOTION_FORMATION_ACTIVE] = ADSE_MOTION_USES_GRAD | ADSE_MOTION_USES_FORMATION | ADSE_MOTION_USES_NULLSPACE,
};

static const char *const NAMES[ADSE_MOTION_COUNT] = {
    [ADSE_MOTION_HOLD] = "hold",
    [ADSE_MOTION_ACTIVE] = "active",
    [ADSE_MOTION_RANDOM] = "random",
    [ADSE_MOTION_FORMATION] = "formation",
    [ADSE_MOTION_FORMATION_ACTIVE] = "formation-active",
};

static bool is_mode(adse_motion_t m) { return (unsigned)m < (unsigned)ADSE_MOTION_COUNT; }

unsigned adse_motion_uses(adse_motion_t m) { return is_mode(m) ? USES[m] : 0u; }

void adse_motion_start(adse_motion_t m, adse_motion_state_t *st, const adse_params_t *prm, adse_vec3_t dir)
{
    ADSE_ASSERT(is_mode(m) && st != NULL && prm != NULL);
    switch (m) {
    case ADSE_MOTION_ACTIVE: adse_motion_active_start(st, prm, dir); break;
    case ADSE_MOTION_RANDOM: adse_motion_random_start(st, prm, dir); break;
    case ADSE_MOTION_FORMATION: adse_motion_formation_start(st, prm, dir); break;
    case ADSE_MOTION_FORMATION_ACTIVE: adse_motion_formation_active_start(st, prm, dir); break;
    case ADSE_MOTION_HOLD:
    default: adse_motion_hold_start(st, prm, dir); break;
    }
}

adse_status_t adse_motion_step(adse_motion_t m, adse_motion_state_t *st, const adse_params_t *prm, adse_motion_in_t *in,
                               adse_motion_counters_t *cnt)
{
    ADSE_ASSERT(is_mode(m) && st != NULL && prm != NULL && in != NULL && cnt != NULL);
    switch (m) {
    case ADSE_MOTION_ACTIVE: return adse_motion_active_step(st, prm, in, cnt);
    case ADSE_MOTION_RANDOM: return adse_motion_random_step(st, prm, in, cnt);
    case ADSE_MOTION_FORMATION: return adse_motion_formation_step(st, prm, in, cnt);
    case ADSE_MOTION_FORMATION_ACTIVE: return adse_motion_formation_active_step(st, prm, in, cnt);
    case ADSE_MOTION_HOLD:
    default: return adse_motion_hold_step(st, prm, in, cnt);
    }
}

const char *adse_motion_name(adse_motion_t m) { return is_mode(m) ? NAMES[m] : NULL; }

adse_motion_t adse_motion_from_name(const char *name)
{
    int m;
    ADSE_ASSERT(name != NULL);
    for (m = 0; m < ADSE_MOTION_COUNT; ++m) {
        if (strcmp(NAMES[m], name) == 0) break;
    }
    return (adse_motion_t)m;
}
