/*
 * motion.c - the table of motion modes (adse/motion.h), indexed by adse_motion_t.
 */
#include "adse/motion.h"

static const adse_motion_mode_t *const MODES[ADSE_MOTION_COUNT] = {
    [ADSE_MOTION_HOLD] = &adse_motion_hold,
    [ADSE_MOTION_ACTIVE] = &adse_motion_active,
    [ADSE_MOTION_RANDOM] = &adse_motion_random,
    [ADSE_MOTION_FORMATION] = &adse_motion_formation,
    [ADSE_MOTION_FORMATION_ACTIVE] = &adse_motion_formation_active,
};

const adse_motion_mode_t *adse_motion_mode(adse_motion_t m)
{
    return (unsigned)m < (unsigned)ADSE_MOTION_COUNT ? MODES[m] : NULL;
}
