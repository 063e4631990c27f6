/*
 * adse/agent.h - one agent's whole control tick: the seam that firmware/ and
 * host_sim/ wrap (design.md sect. 2).
 *
 *   adse_agent_step(self, params, in, out)  every tick (500 Hz nominal)
 *
 * Per tick, in this order: validate everything (reject => nothing changed);
 * store received messages; take the camera frame if one arrived, else
 * propagate the held bearings with (7); relative yaw on reciprocal edges;
 * SfM observer (8) and innovation energy (10) on the edges this agent owns
 * (reciprocal, lower id); observability (11); the formation law's terms
 * (formation modes); dynamic average consensus of lambda^p, the barycenter
 * and E, then of this agent's share of (14) (Fig. 1); localization filter
 * (6); the motion law of the chosen mode ((12), random, formation, formation
 * + (13)-(16)); the outgoing message and telemetry.
 *
 * State: all in the caller-owned adse_agent_t (fixed size, no pointers into
 * anything else). No malloc, no globals, no static scratch; reentrant;
 * deterministic (same inputs, same bits). Stack use is bounded and small.
 *
 * Errors: a negative status means the input was rejected and *self is
 * byte-for-byte unchanged (its counters too: the caller counts rejections by
 * status); *out is then unspecified. ADSE_W_* means the tick completed with a
 * documented fallback, counted in self->counters.
 */
#ifndef ADSE_AGENT_H
#define ADSE_AGENT_H

#include "adse/config.h"
#include "adse/status.h"
#include "adse/linalg.h"
#include "adse/localize.h"
#include "adse/sfm.h"
#include "adse/energy.h"
#include "adse/observ.h"
#include "adse/consensus.h"
#include "adse/msg.h"
#include "adse/formation.h"

/* What the agent does with its velocity. */
typedef enum {
    ADSE_MOTION_HOLD = 0,        /* command zero velocity (localize only) */
    ADSE_MOTION_ACTIVE = 1,      /* unconstrained active law (12), paper case 1 */
    ADSE_MOTION_RANDOM = 2,      /* random direction at constant |u| = sqrt(2 nu*), paper case 2 */
    ADSE_MOTION_FORMATION = 3,   /* bearing formation control (u^F, w^F), paper case 3 */
    ADSE_MOTION_FORMATION_ACTIVE = 4 /* formation + null-space active law (13)-(16), paper case 4 */
} adse_motion_t;

/* Consensus channels (indices into the message's cons[]). */
enum {
    ADSE_CONS_LAMBDA_POW = 0,    /* average over agents of sum_{owned edges} lambda^p */
    ADSE_CONS_BARY_X = 1,        /* barycenter of the estimates (formation) */
    ADSE_CONS_BARY_Y = 2,
    ADSE_CONS_BARY_Z = 3,
    ADSE_CONS_GRAD_W = 4,        /* average of (delta lambda-bar)_i of (14) (0 unless FORMATION_ACTIVE) */
    ADSE_CONS_ENERGY = 5         /* average of sum_{owned edges} E_ij */
};

/* Team-wide parameters (the same for every agent). Units in the comments. */
typedef struct {
    uint8_t n_agents;                 /* team size N (2 .. ADSE_MAX_AGENTS) */
    adse_motion_t motion;
    int64_t tick_us;                  /* nominal tick (2000 us); dt of the first tick */
    int64_t max_dt_us;                /* a tick later than this after the previous one is rejected */
    int64_t max_msg_age_us;           /* messages older than this are ignored (not rejected) */
    adse_real_t bearing_norm_tol;     /* | |beta| - 1 | allowed on input bearings */
    adse_real_t bearing_zero;         /* |beta| below this is a zero bearing */
    adse_real_t relyaw_min_xy;        /* min horizontal norm for relative yaw */
    bool predict_bearings;            /* propagate held bearings with (7) between frames (else hold) */
    adse_real_t p;                    /* exponent of (11), < 0 (paper: -5) */
    adse_real_t lambda_floor;         /* floor of lambda before the negative power [m^2/s^2] */
    int64_t energy_window_us;         /* T of (10) (paper: 1 s) */
    adse_loc_params_t loc;            /* (6) */
    adse_sfm_params_t sfm;            /* (8) */
    adse_active_params_t active;      /* (12) */
    adse_consensus_params_t cons;     /* [31] */
    adse_consensus_params_t cons_outer; /* [31] for E and the sum (14), which feed only (15)-(16) */
    adse_real_t random_turn;          /* direction diffusion of the random motion [rad/sqrt(s)] */
    /* bearing-constrained active perception (13)-(16) (formation modes) */
    adse_real_t k_F;                  /* gain of the formation gradient law [m/s] (not in the paper) */
    adse_real_t u_F_max;              /* speed bound of the formation input [m/s] (not in the paper) */
    adse_nullspace_params_t nullspace;/* (15): k_w = 1, gamma = 0.05, k'_lambda = 2 (Sect. V), w_max */
    adse_real_t E_lo, E_hi;           /* thresholds of k_E (16) (paper: 1e-4, 1e-3) */
} adse_params_t;

/* The paper's parameter set (Sect. V), dt = 2 ms, paper-1 motion. */
void adse_params_default(adse_params_t *prm);
/* ADSE_E_PARAM when any field is out of its documented range. */
adse_status_t adse_params_check(const adse_params_t *prm);

/* Neighbour relation flags. */
#define ADSE_NBR_SENSES 1u   /* this agent measures the neighbour's bearing */
#define ADSE_NBR_SENSED 2u   /* the neighbour measures this agent's bearing */

typedef struct {
    uint8_t id;
    uint8_t flags;                    /* ADSE_NBR_* (at least one) */
    adse_vec3_t beta_des;             /* desired beta^d_ij, own yaw frame (formation modes, SENSES edges) */
    adse_vec3_t beta_des_in;          /* desired beta^d_ji, the neighbour's frame (formation modes, SENSED edges) */
} adse_nbr_config_t;

/* One agent's configuration. */
typedef struct {
    uint8_t id;                       /* < n_agents */
    uint8_t n_nbrs;                   /* <= ADSE_MAX_NEIGHBORS */
    adse_nbr_config_t nbr[ADSE_MAX_NEIGHBORS];
    adse_pose_t pose0;                /* initial estimate q_hat_i(0) */
    adse_vec3_t u0_b;                 /* initial velocity command (ACTIVE/RANDOM); zero: drawn from seed */
    uint64_t seed;                    /* agent's own random stream (RANDOM motion, u0) */
} adse_agent_config_t;

/* One bearing of a camera frame. */
typedef struct {
    uint8_t id;                       /* the neighbour seen */
    adse_vec3_t beta;                 /* unit bearing in this agent's yaw frame */
} adse_bearing_meas_t;

typedef struct {
    int64_t t_us;                     /* tick time, strictly increasing, in [0, 2^62] us */
    adse_vec3_t u_b;                  /* measured own yaw-frame velocity [m/s] */
    adse_real_t w;                    /* measured own yaw rate [rad/s] */
    bool has_frame;                   /* a camera frame arrived since the last tick */
    int64_t frame_t_us;               /* exposure instant, not after t_us */
    uint8_t n_bearings;
    adse_bearing_meas_t bearing[ADSE_MAX_NEIGHBORS];
    uint8_t n_msgs;                   /* messages received since the last tick */
    adse_msg_t msg[ADSE_MAX_NEIGHBORS];
} adse_agent_input_t;

/* Per-neighbour telemetry. */
typedef struct {
    uint8_t id;
    bool owned;                       /* this agent runs the SfM observer of the edge */
    bool sfm_active;
    adse_real_t chi_hat;              /* [1/m], 0 if not owned/active */
    adse_real_t lambda;               /* lambda_ij (reciprocal edges) */
    adse_real_t energy;               /* E_ij (owned edges) */
    adse_real_t psi_ij;               /* relative yaw (reciprocal edges) */
} adse_nbr_telemetry_t;

typedef struct {
    uint64_t n_ticks;
    uint64_t n_frames;
    uint64_t n_msgs;
    uint64_t n_msgs_ignored;          /* too old (max_msg_age_us) */
    uint64_t n_relyaw_degenerate;
    uint64_t n_sfm_degenerate;
    uint64_t n_chi_clamped;
    uint64_t n_grad_capped;
    uint64_t n_loc_substep_limited;
    uint64_t n_loc_degenerate;
    uint64_t n_speed_degenerate;
    uint64_t n_wlambda_clamped;
    uint64_t n_formation_saturated;
} adse_agent_counters_t;

typedef struct {
    adse_pose_t pose;                 /* q_hat_i */
    adse_vec3_t p_dot;
    adse_real_t psi_dot;
    adse_real_t lambda_bar;           /* consensus estimate of lambda-bar */
    adse_real_t energy;               /* consensus estimate of E (sum over edges) */
    adse_real_t cons[ADSE_CONS_CHANNELS]; /* consensus estimates (network averages) */
    adse_real_t cons_in[ADSE_CONS_CHANNELS]; /* this agent's inputs to them (their mean is the true value) */
    adse_vec3_t u_F_b;                /* formation term u^F (formation modes) */
    adse_real_t w_F;                  /* formation term w^F */
    adse_real_t k_E;                  /* (16) (FORMATION_ACTIVE) */
    adse_real_t w_lambda;             /* this agent's copy of (15) */
    uint8_t n_nbrs;
    adse_nbr_telemetry_t nbr[ADSE_MAX_NEIGHBORS];
} adse_agent_telemetry_t;

typedef struct {
    adse_vec3_t u_cmd_b;              /* velocity command, own yaw frame [m/s] */
    adse_real_t w_cmd;                /* yaw-rate command [rad/s] */
    adse_msg_t msg;                   /* to broadcast this tick */
    adse_agent_telemetry_t tel;
} adse_agent_output_t;

/* What the step keeps of a neighbour's latest accepted message: the fields it
 * reads (136 of the message's 288 bytes). */
typedef struct {
    int64_t t_us;
    adse_pose_t pose;
    adse_vec3_t p_dot;
    adse_real_t psi_dot;
    adse_vec3_t u_b;
    adse_real_t w;
    bool has_back;                    /* it carries a bearing of us */
    adse_vec3_t beta_back;            /* that bearing beta_ji, its yaw frame */
    adse_vec3_t beta_back_rate;       /* and its rate by (7) */
    adse_real_t chi_back;             /* its chi_hat of our edge, 0 if none */
    adse_consensus_t cons[ADSE_CONS_CHANNELS];
} adse_nbr_msg_t;

/* Per-neighbour state (internal; documented for size and debugging). Slot k
 * is the neighbour cfg.nbr[k] of the agent's configuration. */
typedef struct {
    bool reciprocal, owner;
    bool have_msg;
    adse_nbr_msg_t msg;               /* latest accepted message */
    bool have_bearing;
    adse_vec3_t beta;                 /* held/predicted bearing of this neighbour */
    adse_vec3_t beta_rate;            /* its rate by (7) */
    int64_t frame_t_us;
    bool psi_valid;
    adse_real_t psi_ij;
    bool sfm_active;
    adse_sfm_t sfm;
    adse_energy_t energy;
    adse_real_t lambda;
} adse_nbr_state_t;

typedef struct {
    uint32_t magic;                   /* set by init */
    adse_agent_config_t cfg;
    int64_t t_prev_us;
    bool started;
    uint32_t seq;
    adse_pose_t pose;
    adse_vec3_t p_dot;
    adse_real_t psi_dot;
    adse_vec3_t u_cmd_b;
    adse_real_t w_cmd;
    adse_real_t w_lambda;
    adse_real_t k_E;
    adse_consensus_t cons[ADSE_CONS_CHANNELS];
    adse_nbr_state_t nbr[ADSE_MAX_NEIGHBORS];
    uint64_t rng;
    int64_t last_frame_t_us;
    adse_agent_counters_t counters;
} adse_agent_t;

/*
 * Validate params and cfg and initialise *self (ADSE_E_PARAM, self untouched,
 * on a bad field: unknown/duplicate/self neighbour id, no flags, too many).
 */
adse_status_t adse_agent_init(adse_agent_t *self, const adse_params_t *prm, const adse_agent_config_t *cfg);

/* One tick. See the file comment for the contract. */
adse_status_t adse_agent_step(adse_agent_t *self, const adse_params_t *prm, const adse_agent_input_t *in,
                              adse_agent_output_t *out);

/*
 * Would this message be accepted by adse_agent_step? (adse_msg_validate plus
 * sender is a neighbour, not older than the last accepted one.) Adapters use
 * it to drop and count hostile traffic before the tick.
 */
adse_status_t adse_agent_check_msg(const adse_agent_t *self, const adse_params_t *prm, const adse_msg_t *m,
                                   int64_t now_us);

#endif /* ADSE_AGENT_H */
