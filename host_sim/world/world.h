/*
 * world.h - one host_sim run: N quadrotors (CVODE), their sensors, the agents
 * (adse_agent_step, the same code as the firmware), the message bus, and the
 * metrics of design.md sect. 6.
 *
 * Per tick k (t = k * tick_us), in this fixed order:
 *   1. read the true states at t;
 *   2. camera frames due at t (every frame_us) -> bearings in the body frame,
 *      de-rotated to the yaw frame with the measured attitude;
 *   3. messages due at t are decoded, checked and handed to their receivers;
 *   4. agents step in id order (in-process, or in their own processes over
 *      LCM: the same inputs and messages out, the whole output back; or
 *      offline over a recorded LCM log, which also supplies steps 1-3);
 *   5. their messages are encoded (LCM bytes) and queued for t + latency;
 *   6. the velocity / yaw-rate commands go to the autopilots;
 *   7. metrics and the timeseries row for t;
 *   8. all vehicles are integrated to t + tick.
 * Deterministic: integer microsecond time, seeded per-agent and per-link
 * random streams (adding an agent does not change another agent's noise).
 */
#ifndef HS_WORLD_H
#define HS_WORLD_H

#include <stdio.h>
#include "scenario.h"
#include "replay.h"
#include "transport.h"

typedef struct {
    double t_conv_s;          /* < 0: never converged */
    double lambda_bar_mean;
    double lambda_min_mean;
    double e_L_final;
    double e_F_final;         /* NaN without a desired formation */
    double k_E_final_max;     /* largest k_E over agents at the end */
    double w_lambda_final_max;/* largest |w_lambda| over agents at the end [rad/s] */
    /* at the end, the largest relative error over agents of each consensus
     * estimate against its true network value (design.md sect. 6) */
    double cons_err_lambda_bar, cons_err_E, cons_err_barycenter, cons_err_grad_w;
    double lambda6B_min;
    double scale_err_final;
    double sim_s;
    double wall_s;
    double rtf;
    int n_recip;
    double chi_tilde_final[HS_MAX_EDGES];
    char edge_name[HS_MAX_EDGES][16];
    unsigned long long n_msgs_sent, n_msgs_lost, n_msgs_duplicated, n_msgs_rejected, n_frames;
    unsigned long long n_warn_ticks;
    unsigned long long n_msgs_delivered;
    long long msg_age_min_us, msg_age_max_us;   /* age (receive tick - send tick) of delivered messages */
    unsigned long long rhs_evals;
} hs_result_t;

typedef struct {
    FILE *csv;                /* timeseries sink, NULL: none */
    const char *record_path;  /* optional firmware replay recording of agent record_agent, NULL: none */
    int record_agent;
    double duration_s;        /* overrides the scenario's when > 0 */
    hs_lcm_world_t *lcm;      /* step the agents in their own processes over LCM (transport.h), NULL: in-process */
    hs_replay_t *replay;      /* no physics: true states and agent inputs from an LCM log (replay.h), NULL: live */
} hs_run_opts_t;

/* Run the scenario. 0 on success; -1 with a message in err on failure. */
int hs_world_run(const hs_scenario_t *sc, const hs_run_opts_t *opt, hs_result_t *res, char *err, size_t errlen);

#endif /* HS_WORLD_H */
