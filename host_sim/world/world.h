/*
 * world.h - one host_sim run, the scheduler: N quadrotors (dyn/, CVODE), their
 * sensors (sensors.h), the agents (adse_agent_step, the same code as the
 * firmware) behind an agent runner (runner.h), the message bus (bus.h), and
 * the metrics of design.md sect. 6 (metrics.h).
 *
 * Per tick k (t = k * tick_us), in this fixed order:
 *   truth.sense   1. the true states at t (live: the fleet, live.c);
 *                 2. camera frames due at t (every frame_us) -> bearings in the
 *                    body frame, de-rotated to the yaw frame (sensors.c);
 *                 3. the wire messages due at t from the bus (bus.c);
 *   runner.step   4. agents judge their messages and step, in id order
 *                    (in-process; in their own processes over LCM: the same
 *                    inputs and messages out, the whole output back; or offline
 *                    over a recorded LCM log, which also supplies steps 1-3);
 *   truth.act     5. their messages are encoded (LCM bytes) and queued for
 *                    t + latency; 6. the velocity / yaw-rate commands go to the
 *                    autopilots (a log: its truth and link counters instead);
 *   runner.end_tick  (LCM: the true state of the tick on ADSE_WORLD);
 *   metrics       7. metrics and the timeseries row for t (metrics.c);
 *   truth.advance 8. all vehicles are integrated to t + tick.
 * Deterministic: integer microsecond time, seeded per-agent and per-link
 * random streams (adding an agent does not change another agent's noise).
 */
#ifndef HS_WORLD_H
#define HS_WORLD_H

#include <signal.h>
#include <stdio.h>
#include "runner.h"
#include "scenario.h"

typedef struct {
    double t_conv_s;                        /* < 0: never converged */
    unsigned long long n_outliers_injected; /* outliers among the detections of sensed neighbours, by the simulated
                                               camera (0 in adse_replay: the log does not say) */
    unsigned long long n_bearings_gated, n_bearings_unknown; /* the agents' counters at the end, summed */
    double t_scale_1pct_s; /* first time after which the largest relative pairwise-distance error stays below 1%;
                              < 0: never */
    double lambda_bar_mean;
    double lambda_min_mean;
    double e_L_final;
    double e_F_final;          /* NaN without a desired formation */
    double k_E_final_max;      /* largest k_E over agents at the end */
    double w_lambda_final_max; /* largest |w_lambda| over agents at the end [rad/s] */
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
    unsigned long long n_stale_ticks; /* agent-ticks that returned ADSE_W_STALE (adse/agent.h, 'Latency') */
    unsigned long long n_msgs_delivered;
    long long msg_age_min_us, msg_age_max_us; /* age (receive tick - send tick) of delivered messages */
    unsigned long long rhs_evals;
    hs_link_counts_t link; /* the link model's counters at the end (link.h; summary.json "link") */
} hs_result_t;

typedef struct {
    FILE *csv;  /* timeseries sink, NULL: none */
    FILE *traj; /* trajectories sink (traj.h), NULL: none */
    /* every HS_PROGRESS_TICKS ticks, the tick k of 0..n_ticks (NULL: none) */
    void (*progress)(void *ctx, int64_t k, int64_t n_ticks);
    void *progress_ctx;
    const volatile sig_atomic_t *stop; /* non-zero: the run stops before the next tick, "interrupted" (NULL: never) */
    hs_runner_t *runner;               /* who steps the agents: runner_inproc.h, lcm/transport.h, lcm/replay.h */
    hs_truth_src_t *truth;             /* where the true states come from: live.h (the fleet), lcm/replay.h (a log) */
} hs_run_opts_t;

#define HS_PROGRESS_TICKS 64

/* Run the scenario (ticks 0..truth->n_ticks). 0 on success; -1 with a message in err on failure.
 * The runner is started here; runner and truth are the caller's to close. */
int hs_world_run(const hs_scenario_t *sc, const hs_run_opts_t *opt, hs_result_t *res, char *err, size_t errlen);

#endif /* HS_WORLD_H */
