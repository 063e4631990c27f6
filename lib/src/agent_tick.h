/*
 * agent_tick.h - internal to lib/: the phases of adse_agent_step and the one
 * scratch struct they share (agent.c runs them in the paper's tick order).
 *
 *   agent_rx.c      validation of the whole input; intake of the messages
 *   agent_edges.c   bearings (frame or (7)); the single pass over neighbours
 *   agent_global.c  consensus [31] on the global quantities, lambda-bar (11),
 *                   the gradient for (12) and this agent's share of (14)
 *   motion*.c       the motion modes (adse/motion.h)
 *   agent_out.c     the outgoing message and the telemetry
 *
 * Nothing is written to the agent before adse_agent_validate_input accepted
 * the tick, so a rejected tick leaves the state byte-for-byte unchanged.
 */
#ifndef ADSE_AGENT_TICK_H
#define ADSE_AGENT_TICK_H

#include "adse/agent.h"

#define AGENT_MAGIC 0xAD5E0A61u

/* Consensus channels: the meaning of adse_msg_t.cons[c] (internal to lib). */
enum {
    CH_LAMBDA_POW = 0, /* average over agents of sum_{owned edges} lambda^p */
    CH_BARY_X = 1,     /* barycenter of the estimates (formation) */
    CH_BARY_Y = 2,
    CH_BARY_Z = 3,
    CH_GRAD_W = 4, /* average of (delta lambda-bar)_i of (14) (0 unless FORMATION_ACTIVE) */
    CH_ENERGY = 5  /* average of sum_{owned edges} E_ij */
};
#if ADSE_CONS_CHANNELS != 6
#error "agent_tick.h: the consensus channel layout has 6 channels"
#endif

/* The tick's scratch, filled phase by phase (one per step, on its stack). */
typedef struct {
    unsigned uses; /* the motion mode's ADSE_MOTION_USES_* */
    int64_t dt_us;
    adse_vec3_t u_i;                       /* measured own velocity (yaw frame) */
    adse_real_t w_i;                       /* measured own yaw rate */
    uint32_t fresh;                        /* bit k: neighbour slot k's message is fresh */
    uint8_t cons_skip[ADSE_MAX_NEIGHBORS]; /* [k] bit c: but its state of channel c is not ('Frames') */
    bool stale;                            /* a fresh message older than self->cons_hold_max ticks ('Latency') */
    uint32_t taken;                        /* bit k: slot k's bearing came from this tick's frame */
    adse_status_t result;                  /* ADSE_OK or the last ADSE_W_* of the tick */
    /* from the pass over neighbours */
    adse_vec3_t u_ij[ADSE_MAX_NEIGHBORS];
    adse_real_t lambda_pow_sum; /* sum over owned edges of lambda^p */
    adse_real_t energy_sum;     /* sum over owned edges of E_ij */
    int n_out, n_in, n_dist;
    adse_loc_bearing_t loc_out[ADSE_MAX_NEIGHBORS], loc_in[ADSE_MAX_NEIGHBORS];
    adse_loc_dist_t loc_dist[ADSE_MAX_NEIGHBORS];
    /* from the consensus phase */
    adse_real_t cons_in[ADSE_CONS_CHANNELS]; /* this agent's inputs */
    /* what the motion mode reads (dt_s from the start; u_F, w_F from the pass;
     * the rest from the consensus phase); formation modes bound u_F, w_F in place */
    adse_motion_in_t mv;
    /* the estimate this tick publishes (before (6) advances it) */
    adse_pose_t pose_now;
} adse_tick_t;

/* A module's fallback status st: when it is `kind`, counted in *counter and made the tick's result. */
static inline void adse_tick_note(adse_tick_t *t, adse_status_t st, adse_status_t kind, uint64_t *counter)
{
    if (st == kind) {
        (*counter)++;
        t->result = st;
    }
}

/* agent_rx.c */
adse_status_t adse_agent_validate_input(const adse_agent_t *self, const adse_params_t *prm,
                                        const adse_agent_input_t *in);
void adse_agent_intake(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in);
adse_status_t adse_agent_check_bearing(adse_vec3_t b, const adse_params_t *prm);
int adse_agent_slot(const adse_agent_t *self, adse_id_t id);

/* agent_edges.c */
void adse_agent_take_bearings(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in,
                              adse_tick_t *t);
void adse_agent_edges(adse_agent_t *self, const adse_params_t *prm, int64_t now_us, adse_tick_t *t);

/* agent_global.c */
void adse_agent_global(adse_agent_t *self, const adse_params_t *prm, adse_tick_t *t);

/* agent_out.c */
void adse_agent_emit(const adse_agent_t *self, const adse_params_t *prm, const adse_tick_t *t, int64_t t_us,
                     adse_agent_output_t *out);

#endif /* ADSE_AGENT_TICK_H */
