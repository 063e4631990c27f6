/*
 * metrics.h - the run's metrics (design.md sect. 6): per tick the
 * scale-estimation terms of every reciprocal edge (chi, chi-hat, lambda_ij,
 * lambda-bar, lambda_1), O(reciprocal edges); every scale_every ticks the
 * scale error over all pairs, O(N^2); every log_every ticks the bearing errors
 * over the sensing edges (e_L, e_F), the consensus estimates against their
 * true network values and a timeseries row, O(N + edges); every global_every
 * ticks lambda_6^B, the dense eigen-solver of lib (O((4N)^3)); all of them on
 * the last tick; at the end the summary (hs_result_t). Costs: host_sim/README.md.
 */
#ifndef HS_METRICS_H
#define HS_METRICS_H

#include <stdbool.h>
#include <stdio.h>
#include "runner.h"
#include "scenario.h"
#include "world.h"

typedef struct {
    double chi[HS_MAX_EDGES], chi_hat[HS_MAX_EDGES], lambda[HS_MAX_EDGES];
    double lambda_bar, lambda_1;
    double e_L, lambda6B, scale_err, e_F;
} hs_metrics_tick_t;

typedef struct {
    const hs_scenario_t *sc;
    int n;
    int n_recip;
    adse_edge_t recip[HS_MAX_EDGES];  /* i < j */
    int owner_slot[HS_MAX_EDGES];     /* slot of j in agent i's telemetry */
    double beta_des[HS_MAX_EDGES][3]; /* desired bearing of each sensing edge, i's yaw frame */
    adse_real_t *rig_work;
    size_t rig_work_len;
    hs_metrics_tick_t m; /* the latest values */
    double last_bad_s, lam_sum, lmin_sum;
    bool ever_bad_at_end;
    double scale_last_bad_s; /* the scale error was >= 1% until here */
    bool scale_bad_at_end;
    int64_t scale_bad_us; /* the last evaluation at which it was >= 1% */
    bool scale_pending;   /* ... and no evaluation since */
} hs_metrics_t;

/* For the team of sc; names the edges in res, writes the CSV header (csv NULL: none). -1: out of memory. */
int hs_metrics_init(hs_metrics_t *mt, const hs_scenario_t *sc, FILE *csv, hs_result_t *res, char *err, size_t errlen);
/* Tick io->k of ticks 0..n_ticks: its metrics and, when due, the timeseries row. */
void hs_metrics_tick(hs_metrics_t *mt, const hs_tick_t *io, int64_t n_ticks, FILE *csv, hs_result_t *res);
/* The summary after the last tick. */
void hs_metrics_finish(hs_metrics_t *mt, const hs_tick_t *io, int64_t n_ticks, hs_result_t *res);
void hs_metrics_free(hs_metrics_t *mt);

#endif /* HS_METRICS_H */
