/*
 * adse/agent.h - one agent's whole control tick: the seam that firmware/ and
 * host_sim/ wrap (design.md sect. 2).
 *
 *   adse_agent_init(self, params, cfg)               once
 *   adse_agent_offer_msg(self, params, in, msg, now)  per received message, before the tick
 *   adse_agent_step(self, params, in, out)           every tick (500 Hz nominal)
 *
 * The tick, phase by phase (agent.c; lib/src/agent_tick.h names the files):
 *   1. validate the whole input (reject => nothing changed)
 *   2. intake: store the received messages (one per sender, the newest)
 *   3. bearings: take the camera frame if one arrived (detections of robots
 *      that are not sensed neighbours dropped and counted; outliers against
 *      the prediction (7) gated and counted: agent_edges.c), else propagate
 *      the held bearings with (7)
 *   4. one pass over the neighbours: relative yaw on reciprocal edges; SfM
 *      observer (8) and innovation energy (10) on the edges this agent owns
 *      (reciprocal, lower id); observability (11); the rate (7) of the held
 *      bearing; the neighbour's terms of (6) and of the formation law
 *   5. dynamic average consensus [31] of lambda^p, the barycenter and E; from
 *      their estimates lambda-bar, the gradient of (12) and this agent's
 *      share of (14), then its consensus (Fig. 1)
 *   6. localization filter (6)
 *   7. the motion mode (adse/motion.h): (12), random, formation, (13)-(16)
 *   8. the outgoing message and telemetry
 *
 * State: all in the caller-owned adse_agent_t (fixed size, no pointers into
 * anything else). No malloc, no globals, no static scratch; reentrant;
 * deterministic (same inputs, same bits).
 *
 * Cost on the Cortex-M4F (arm-none-eabi-gcc -Os, `make firmware-report`, the
 * recorded paper-1 stream of agent 0, 4 neighbours, 2001 ticks), measured for
 * the whole loop tick (decode of the 4 messages, adse_agent_offer_msg, this
 * step, the message encode): 19.0k instructions per tick mean, 20.1k max
 * (signing off). Stack: the scratch adse_tick_t of lib/src/agent_tick.h
 * (about 0.7 KiB) is most of adse_agent_step's frame; worst case of the tick
 * 1408 B static, 1352 B measured. Both scale with ADSE_MAX_NEIGHBORS;
 * `make firmware-report` measures them (firmware/README.md: how).
 *
 * Clocks: every time an agent reads is its own (monotonic, from its boot):
 * in->t_us, in->frame_t_us, and the now_us of adse_agent_offer_msg. A
 * message carries its sender's clock (t_us at its tick); nothing compares two
 * agents' clocks. Per sender the messages are ordered by that clock (a
 * message not newer than the held one is ADSE_E_MSG_STALE, unless the held one
 * was taken in more than max_msg_age_us ago by our clock: the sender has
 * rebooted, its clock restarted). The age of neighbour data, for (7)-style
 * extrapolation and the max_msg_age_us test, comes from a clock-offset
 * estimate, the least difference seen between our receive instant and its
 * send stamp (a minimum-delay filter):
 *   off = min(off + drift, rx - t_sent),  drift = clock_drift_ppm x (our ticks)
 *   age = now - (t_sent + off) + link_latency_us
 * so the age is exact up to e = (true least one-way latency - link_latency_us)
 * + (this message's latency - the least one seen) + drift since the least was
 * seen: |e| <= jitter + |least latency - link_latency_us| + clock_drift_ppm x
 * (time since the least-latency message). With the default link_latency_us of
 * one tick and a one-tick link, as host_sim's default, the age equals the
 * shared-clock age exactly. A message is taken in at the tick after it is
 * offered (rx = that tick's t_us).
 *
 * Latency: a neighbour's data are extrapolated over their age. Its estimate
 * travels with its motion, Rz(psi_hat_j) u_j and w_j (the feed-forward of
 * (6)), which the message's p_dot and psi_dot carry (the sender rotates it
 * once), not with its total rate (telemetry only): the correction part of
 * p_dot decays within 1 / (k_L s) (10 ms on a 1 m edge at the paper's k_L);
 * continued linearly over a longer age it overshoots, and our own correction
 * of the same bearing then doubles it, a loop that oscillated at the camera's
 * 50 Hz and diverged. The observer (8) pairs the bearing and our velocity of
 * now with the neighbour's velocity advanced over the age with its
 * acceleration: the difference of its last two velocities over their send
 * times, smoothed with a time constant of ADSE_NBR_RATE_TAU_US (0 for a new
 * sender and after a gap beyond max_msg_age_us). With the velocity as sent, chi
 * was biased while the team accelerated, and the gate (16) closed on the bias.
 * lambda (11) and (7) take the velocity as sent (with the advanced one too,
 * paper-1's t_conv_s came later: seed 3 1.546 -> 1.712 s). Measured (seed 1,
 * link_latency_us stated to match; e_L_final / scale_err_final):
 *   paper-1, 20 ms latency   0.223 / 106% (diverged from 17 s) -> 1.6e-3 / 0.60%
 *   paper-1, 50 ms           0.520 / 209%                      -> 3.7e-3 / 0.82%
 *   paper-1, 50 ms at a 50 Hz broadcast: e_L max 0.54 after 5 s -> 0.034; 0.48%
 *   paper-4, 20 ms           0.133 / 16%, t_conv_s 1.454       -> 1.2e-5 / 0.02%, 1.434 s
 *   paper-4, 50 ms at 50 Hz  0.43 / 93%, never                  -> 3.7e-4 / 0.22%, 1.444 s
 *   paper-2, 50 ms           (the motion alone: 5.1%)          -> 0.96%
 * (the motion alone, without the acceleration: paper-4 at 20 ms 1.5% with the
 * gate closed, never converged). One tick, as the paper: t_conv_s 1.424 /
 * 7.682 / never / 1.426 s in paper-1..4 (1.422 / 7.598 / never / 1.428 with
 * the velocity as sent, which reached the 0.01 1/m threshold sooner on a
 * biased chi), scale error 0.13 / 0.57 / 54 / 0.17% -> 0.09 / 0.48 / 54 /
 * 0.01%. Under 1 cm/s of velocity noise (stated in sfm_sigma_u) at 20 ms:
 * paper-4 1.8% -> 0.30%, paper-1 1.2% -> 0.91%. Time constants of 4, 8 and
 * 20 ms gave the same figures within 0.1% (measured with the advanced velocity
 * in (7) and (11) too); the longest is kept, for the noise.
 * The couplings through neighbour data and their bounds on its age: (6) is
 * stable at any age (its gains shrink with it, adse/localize.h); the
 * consensus [31] only up to cons_hold_max ticks (adse_params_cons_hold_max).
 * A tick that uses a neighbour's consensus states older than that (a slow
 * broadcast, latency, losses) still runs, returns ADSE_W_STALE and counts
 * n_stale: the link is slower than the gains allow; lower consensus_k_i (the
 * check's limit) or speed the link up. Defaults (k_i 10, 2 ms tick, 6
 * agents): 5 ticks (the check takes the largest degree a team of n_agents
 * can have in this build, min(ADSE_MAX_NEIGHBORS, n_agents - 1): 4 ticks at
 * degree 6; paper-1's degree-4 graph is still stable at 9), so 6 ticks of
 * latency or a 12 ms broadcast warn; k_i 5: 23 ticks; k_i 2.5: all 50 (the
 * lambda^p channel's gains are checked at its ends: adse/consensus.h, 'Log
 * channel', 'Team size').
 *
 * Stale neighbours: data older than max_msg_age_us leave the couplings (the
 * terms of (6), the formation law, the consensus), but the observer (8) of
 * an edge keeps running on the held message: the neighbour's velocity
 * advanced with its acceleration up to max_msg_age_us and held beyond, the
 * relative yaw carried on with the measured yaw rates (psi_ij' = w_j - w_i),
 * and lambda (11) and the held bearing's rate (7) with them. chi moves with
 * the pair's motion (chi' = -chi^2 u_ij . beta); an observer stopped for the
 * gap resumed with a stale beta_hat and chi and took the jump into chi. At a
 * 50 Hz broadcast with 30% loss, three losses in a row (2.7% of the time)
 * already pass 100 ms. Measured on paper-1 (seed 1, consensus_k_i 5; scale
 * error, e_L final):
 *   50 Hz, 20 +- 5 ms latency, 30% loss   5.3% / 3.4e-2 -> 0.30% / 3.2e-3
 *   50 Hz, 10 ms, 30% loss                2.9% / 1.3e-2 -> 0.21% / 2.1e-3
 *   50 Hz, one tick, 30% loss             0.41%, t_scale_1pct_s 19.8 -> 0.16%, 2.07 s
 *   agent 2 silent 2 s from t = 4 s       back under 1% 1.89 -> 0.81 s after it
 *   agent 2 rebooted at 4 s, 0.5 s down   1.92 -> 1.50 s after the rejoin
 * With max_msg_age_us 200 ms instead (nothing stale) the first case gave the
 * same 0.30%. A neighbour gone for longer runs the observer on its last
 * velocity; its chi then re-converges once the neighbour is back.
 *
 * Frames (issue 12): over a narrow radio a message arrives as frames, each
 * with the sender's pose and velocity and some of its items
 * (codec/frame/adse_frame.h; adse/msg.h cons_absent, ADSE_MSG_PARTIAL). The
 * step keeps every item it holds and ages each from the frame that brought
 * it: adse_nbr_msg_t's back_lag_us and cons_lag_us say how much older than
 * the held pose an item is. A back bearing is extrapolated with its rate
 * (7) over its own age and dropped past max_msg_age_us (one as old as the
 * pose is as good as the rest of the held message: 'Stale neighbours'),
 * the relative yaw then carried with the yaw rates as for a stale
 * neighbour: falling back to the estimates' yaw was a jump each time, and
 * paper-1 at 50 Hz, 20 +- 5 ms, 30% loss over 64 B frames ended at 13%
 * scale error (0.33% carried; 0.30% with the whole message); a
 * channel's state is used while its own age is within max_msg_age_us, and
 * the consensus's age bound (ADSE_W_STALE, 'Latency') is checked on the
 * oldest one used. A whole message, or a frame that carries all of the
 * sender's bearings without ours, drops the back bearing (it does not see
 * us); a new run of the sender (a reboot) drops everything held. Two frames
 * of one sender in one batch merge (adse_agent_offer_msg). The scheduler
 * sends the channels adse_agent_cons_channels names, and a receiver's
 * unsent channels run on its own state alone.
 *
 * Field of view (not in the paper, whose cameras see every neighbour): with
 * a stated half-angle camera_fov_rad > 0 around body x, the agent adds
 *   w_cmd += k_yaw_fov * clamp(a, +-camera_fov_rad)
 * to its mode's yaw command, a the azimuth (own yaw frame) of the middle of
 * the smallest arc that holds its sensed neighbours' held bearings (a
 * neighbour never seen yet counts with the direction of its estimate). A
 * neighbour out of view is the camera's business (held, predicted with (7),
 * reacquired: the outlier gate, lib/src/agent_edges.c). The command turns the view by at
 * most k_yaw_fov camera_fov_rad per second: with k_yaw_fov 1 and 60 deg,
 * 0.021 rad per 50 Hz frame, inside the gate's 0.03 rad. Measured on paper-1
 * with a 60 deg half-angle (3 of its 16 edges in view at t = 0), seeds 1-3,
 * final scale error: no yaw law 26% / 99% / 19% (e_L 0.5-1.9, never
 * localized); k_yaw_fov 1: 0.40% / 0.38% / 0.07%; 2: 0.17% / 0.34% / 1.07%;
 * 5: 1.5% / 1.1% / 9.3% (the view turning faster than the gate allows).
 *
 * Time gaps: in->t_us must advance (dt <= 0 is ADSE_E_DT: a repeated call or
 * a clock that went back, which a monotonic clock never does). A tick more
 * than max_dt_us after the previous one (the board stalled, or its clock
 * jumped forward) is a resume, ADSE_W_RESUMED, counted in n_resumed: it is
 * integrated as one nominal tick (tick_us), not over the gap, since (7) and
 * the motion extrapolated over seconds mean nothing; every neighbour's held
 * message is dropped, so its clock offset is learnt again from its next one
 * (the least-delay estimate would otherwise keep the pre-jump offset and age
 * every later message by the jump). The estimates (pose, chi_hat, consensus)
 * are kept: the observers re-converge from them. Rejecting such a tick, as
 * before, refused every later one too (dt stays beyond max_dt_us after a
 * jump), so one stall of the board stopped the agent for good.
 *
 * Broadcast: out->send says whether out->msg goes on the air this tick: at
 * the first tick, then at the first tick at least broadcast_period_us (less
 * half a tick, for a jittery clock) after the last one sent, by our clock. The
 * caller (loop, host_sim) sends only those; every tick's message is still
 * filled (telemetry, logs). The integral terms of the consensus [31] use
 * this agent's state as of its last broadcast, which is what its neighbours
 * hold of it, so each edge's pair of terms stays antisymmetric and
 * sum_i z_i invariant at any period (adse/consensus.h, 'Held states'). With
 * the default period, every tick, that state is the one the tick starts
 * from: the outputs are byte-identical to a step without the rule.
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
#include "adse/params.h"
#include "adse/motion.h"

/* Time constant of the neighbour acceleration estimate ('Latency') [us]. */
#define ADSE_NBR_RATE_TAU_US 20000

/* Neighbour relation flags. */
#define ADSE_NBR_SENSES 1u /* this agent measures the neighbour's bearing */
#define ADSE_NBR_SENSED 2u /* the neighbour measures this agent's bearing */

typedef struct {
    adse_id_t id;
    uint8_t flags;           /* ADSE_NBR_* (at least one) */
    adse_vec3_t beta_des;    /* desired beta^d_ij, own yaw frame (formation modes, SENSES edges) */
    adse_vec3_t beta_des_in; /* desired beta^d_ji, the neighbour's frame (formation modes, SENSED edges) */
} adse_nbr_config_t;

/* One agent's configuration. */
typedef struct {
    adse_id_t id;   /* < n_agents */
    uint8_t n_nbrs; /* <= ADSE_MAX_NEIGHBORS */
    adse_nbr_config_t nbr[ADSE_MAX_NEIGHBORS];
    adse_pose_t pose0; /* initial estimate q_hat_i(0) */
    adse_vec3_t u0_b;  /* initial velocity command (ACTIVE/RANDOM); zero: drawn from seed */
    uint64_t seed;     /* agent's own random stream (RANDOM motion, u0) */
} adse_agent_config_t;

/* One bearing of a camera frame. */
typedef struct {
    adse_id_t id;     /* the robot seen (one that is not a sensed neighbour is dropped and counted) */
    adse_vec3_t beta; /* unit bearing in this agent's yaw frame */
} adse_bearing_meas_t;

typedef struct {
    int64_t t_us;       /* tick time, strictly increasing, in [0, 2^62] us */
    adse_vec3_t u_b;    /* measured own yaw-frame velocity [m/s] */
    adse_real_t w;      /* measured own yaw rate [rad/s] */
    bool has_frame;     /* a camera frame arrived since the last tick */
    int64_t frame_t_us; /* exposure instant, not after t_us */
    uint8_t n_bearings;
    adse_bearing_meas_t bearing[ADSE_MAX_NEIGHBORS];
    uint8_t n_msgs; /* messages received since the last tick */
    adse_msg_t msg[ADSE_MAX_NEIGHBORS];
} adse_agent_input_t;

/* Per-neighbour telemetry. */
typedef struct {
    adse_id_t id;
    bool owned; /* this agent runs the SfM observer of the edge */
    bool sfm_active;
    adse_real_t chi_hat; /* [1/m], 0 if not owned/active */
    adse_real_t lambda;  /* lambda_ij (reciprocal edges) */
    adse_real_t energy;  /* E_ij (owned edges) */
    adse_real_t psi_ij;  /* relative yaw (reciprocal edges) */
} adse_nbr_telemetry_t;

typedef struct {
    uint64_t n_ticks;
    uint64_t n_frames;
    uint64_t n_bearings_unknown; /* detections of ids that are not a sensed neighbour: dropped */
    uint64_t n_bearings_gated;   /* detections inconsistent with the predicted bearing (7): not used */
    uint64_t n_msgs;
    uint64_t n_msgs_ignored; /* too old (max_msg_age_us) */
    uint64_t n_relyaw_degenerate;
    uint64_t n_sfm_degenerate;
    uint64_t n_chi_clamped;
    uint64_t n_grad_capped;
    uint64_t n_loc_substep_limited;
    uint64_t n_loc_degenerate;
    uint64_t n_resumed;            /* ticks after a gap beyond max_dt_us (ADSE_W_RESUMED) */
    uint64_t n_stale;              /* ticks that used data older than cons_hold_max (ADSE_W_STALE) */
    adse_motion_counters_t motion; /* the motion mode's fallbacks */
} adse_agent_counters_t;

/* The global quantities the team estimates by consensus (Fig. 1). */
typedef struct {
    adse_real_t lambda_pow; /* sum over owned edges of lambda_ij^p (11) */
    adse_vec3_t bary;       /* position estimate (its average is the barycenter, (13)) [m] */
    adse_real_t grad_w;     /* (delta lambda-bar)_i of (14) (FORMATION_ACTIVE, else 0) */
    adse_real_t energy;     /* sum over owned edges of E_ij (10) */
} adse_agent_globals_t;

typedef struct {
    adse_pose_t pose; /* q_hat_i */
    adse_vec3_t p_dot;
    adse_real_t psi_dot;
    adse_real_t lambda_bar;      /* consensus estimate of lambda-bar */
    adse_real_t energy;          /* consensus estimate of E (sum over edges) */
    adse_agent_globals_t est;    /* consensus estimates of the network averages of `share` */
    adse_agent_globals_t share;  /* this agent's inputs (their mean over agents is the true average) */
    adse_vec3_t u_F_b;           /* formation term u^F (formation modes) */
    adse_real_t w_F;             /* formation term w^F */
    adse_real_t k_E;             /* (16) (FORMATION_ACTIVE) */
    adse_real_t w_lambda;        /* this agent's copy of (15) */
    uint32_t n_bearings_gated;   /* counters.n_bearings_gated (saturating) */
    uint32_t n_bearings_unknown; /* counters.n_bearings_unknown (saturating) */
    uint8_t n_nbrs;
    adse_nbr_telemetry_t nbr[ADSE_MAX_NEIGHBORS];
} adse_agent_telemetry_t;

typedef struct {
    adse_vec3_t u_cmd_b; /* velocity command, own yaw frame [m/s] */
    adse_real_t w_cmd;   /* yaw-rate command [rad/s] */
    adse_msg_t msg;      /* this tick's message */
    adse_agent_telemetry_t tel;
    bool send; /* broadcast msg this tick ('Broadcast') */
} adse_agent_output_t;

/* What the step keeps of a neighbour's latest accepted message: the fields it
 * reads (152 of the message's 288 bytes). */
typedef struct {
    int64_t t_us;
    adse_pose_t pose;
    adse_vec3_t p_dot;
    adse_real_t psi_dot;
    adse_vec3_t u_b;
    adse_real_t w;
    adse_vec3_t u_dot;          /* d u_b / dt, from consecutive messages ('Latency') */
    bool has_back;              /* it carries a bearing of us */
    adse_vec3_t beta_back;      /* that bearing beta_ji, its yaw frame */
    adse_vec3_t beta_back_rate; /* and its rate by (7) */
    adse_real_t chi_back;       /* its chi_hat of our edge, 0 if none */
    adse_consensus_t cons[ADSE_CONS_CHANNELS];
    /* how much older than t_us each item is, from the message that brought it
     * ('Frames'); ADSE_LAG_NEVER: not held (0 for every item of a whole message) */
    uint32_t back_lag_us;
    uint32_t cons_lag_us[ADSE_CONS_CHANNELS];
    uint8_t cons_lagging; /* bit c: cons_lag_us[c] != 0 (none for a whole message: the fast path) */
} adse_nbr_msg_t;

#define ADSE_LAG_NEVER UINT32_MAX

/* Per-neighbour state (internal; documented for size and debugging). Slot k
 * is the neighbour cfg.nbr[k] of the agent's configuration. */
typedef struct {
    bool reciprocal, owner;
    bool have_msg;
    adse_nbr_msg_t msg; /* latest accepted message */
    int64_t rx_us;      /* our clock when it was taken in */
    int64_t off_us;     /* clock offset estimate: least (our receive time - its send time) seen ('Clocks') */
    bool have_bearing;
    uint8_t gated_run;     /* consecutive detections the outlier gate refused */
    adse_vec3_t beta;      /* held/predicted bearing of this neighbour */
    adse_vec3_t beta_rate; /* its rate by (7) */
    adse_vec3_t beta_meas; /* this tick's detection (advanced to now), under noise */
    adse_real_t beta_var;  /* under noise: variance of beta per axis [rad^2] */
    adse_real_t beta_q;    /* and its growth rate through (7) [rad^2/s] */
    adse_real_t nis_avg;   /* running mean of the detections' normalised innovation */
    int64_t frame_t_us;
    bool psi_valid;
    adse_real_t psi_ij;
    bool sfm_active;
    adse_sfm_t sfm;
    adse_energy_t energy;
    adse_real_t settle; /* int sqrt(alpha lambda) dt of the observer: E meaningful at ADSE_ENERGY_SETTLE */
    adse_real_t lambda;
} adse_nbr_state_t;

typedef struct {
    uint32_t magic; /* set by init */
    adse_agent_config_t cfg;
    int64_t t_prev_us;
    bool started;
    uint32_t seq;
    adse_pose_t pose;
    adse_vec3_t p_dot;
    adse_real_t psi_dot;
    adse_motion_state_t motion; /* the motion mode's state (adse/motion.h) */
    adse_consensus_t cons[ADSE_CONS_CHANNELS];
    adse_consensus_t cons_sent[ADSE_CONS_CHANNELS]; /* cons as of the last broadcast ('Broadcast') */
    adse_real_t lambda_pow_avg;                     /* e^y of the lambda^p channel (adse/consensus.h, 'Log channel') */
    int64_t t_sent_us;                              /* that broadcast's tick time */
    int32_t cons_hold_max;                          /* adse_params_cons_hold_max at init [ticks] ('Latency') */
    adse_nbr_state_t nbr[ADSE_MAX_NEIGHBORS];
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
 * Would this message be accepted by adse_agent_step at now_us? (adse_msg_validate
 * plus: the sender is a neighbour, the message is not from the future and newer
 * than the last one accepted from that sender.)
 */
adse_status_t adse_agent_check_msg(const adse_agent_t *self, const adse_params_t *prm, const adse_msg_t *m,
                                   int64_t now_us);

/*
 * Offer a received message m for the tick at now_us (the in->t_us the caller
 * will step with): the one intake rule of every adapter. in->msg[0..n_msgs)
 * keeps at most one message per sender, the newest. Returns
 *   ADSE_OK           m was taken (a sender new to this batch);
 *   ADSE_E_DUPLICATE  the batch already held a message from that sender: the
 *                     newer of the two is kept (count m as not delivered);
 *   what adse_agent_check_msg says otherwise (m not taken, in unchanged).
 * m may point at in->msg[in->n_msgs] (decode in place): nothing is copied then.
 * Start a batch with in->n_msgs = 0. Cost: check_msg + O(n_msgs).
 */
adse_status_t adse_agent_offer_msg(const adse_agent_t *self, const adse_params_t *prm, adse_agent_input_t *in,
                                   const adse_msg_t *m, int64_t now_us);

/*
 * The sender's time of the newest message held from neighbour id, 0 if none
 * (what a frame's 32-bit time is unwrapped against: codec/frame/adse_frame.h).
 */
int64_t adse_agent_held_t_us(const adse_agent_t *self, adse_id_t id);

/*
 * The consensus channels (bit c: cons[c]) that agents running prm->motion
 * read of their neighbours: what a frame scheduler must send ('Frames'). The
 * lambda^p channel always (lambda-bar is reported in every mode), the others
 * for the null-space law.
 */
uint8_t adse_agent_cons_channels(const adse_params_t *prm);

#endif /* ADSE_AGENT_H */
