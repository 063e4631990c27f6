/*
 * adse/status.h - status codes returned by adse functions.
 *
 * Three tiers (conventions.md):
 *  - programmer errors are ADSE_ASSERTs, not statuses;
 *  - bad runtime input: a negative status, and the callee changed nothing;
 *  - numerical degeneracy: a positive status (the call completed, with a
 *    documented fallback) plus a per-instance counter.
 */
#ifndef ADSE_STATUS_H
#define ADSE_STATUS_H

typedef enum {
    ADSE_OK = 0,

    /* --- rejected input: nothing was changed --- */
    ADSE_E_PARAM = -1,             /* a parameter is out of its documented range */
    ADSE_E_DT = -2,                /* time did not advance (dt <= 0) */
    ADSE_E_VEL_NONFINITE = -3,     /* own velocity or yaw rate is NaN or +-Inf */
    ADSE_E_BEARING_NONFINITE = -4, /* a camera bearing has a NaN or +-Inf component */
    ADSE_E_BEARING_ZERO = -5,      /* a camera bearing is (close to) the zero vector */
    ADSE_E_BEARING_NORM = -6,      /* a camera bearing is not unit (beyond tolerance) */
    ADSE_E_UNKNOWN_ID = -7, /* a message names an id that is not a neighbour (a camera detection of one is dropped) */
    ADSE_E_FRAME_TIME = -8, /* camera frame time is in the future or older than the last frame */
    ADSE_E_COUNT = -9,      /* a count field exceeds its compile-time maximum */
    ADSE_E_DUPLICATE = -10, /* the same neighbour twice in one frame or message batch */
    ADSE_E_MSG_NONFINITE = -11, /* a received message has a non-finite field */
    ADSE_E_MSG_BEARING = -12,   /* a received message carries a non-unit bearing */
    ADSE_E_MSG_STALE = -13,     /* a received message is older than the last one from that sender, or from the future */
    ADSE_E_MSG_FIELD = -14,     /* a received message field is out of range (ids, counts, flags) */
    ADSE_E_STATE = -15,         /* the agent was not initialised */
    ADSE_E_VEL_RANGE = -16,     /* own velocity or yaw rate beyond max_speed_mps / max_rate_rad_s (adse/params.h) */
    ADSE_E_MSG_RANGE = -17,     /* a received message's position, velocity, rate or state beyond its physical bound */

    /* --- completed with a documented fallback; see the per-instance counters --- */
    ADSE_W_DEGENERATE = 1, /* a quantity was undefined (bearing along +-z, lambda ~ 0) */
    ADSE_W_CLAMPED = 2,    /* a state was bounded to its physical range */
    ADSE_W_RESUMED = 3,    /* time jumped beyond max_dt_us: stepped as one tick, neighbour data dropped */
    ADSE_W_STALE = 4       /* neighbour data older than the consensus's stability bound were used (adse/agent.h,
                              'Latency'); a tick's status names it before DEGENERATE / CLAMPED */
} adse_status_t;

/* Human-readable name of a status ("ADSE_E_DT", ...). Never NULL. */
const char *adse_status_str(adse_status_t s);

#endif /* ADSE_STATUS_H */
