/*
 * bench_step.c - make bench: the agent step alone, in ns per agent-tick on this host.
 *
 * The team of paper-1 (host_sim's built-in: its 6 agents, 16 edges, initial estimates and
 * parameters) runs once in closed loop in the kinematic team harness (tests/support/team.c:
 * exact velocities, true bearings at 50 Hz, messages delivered one tick later), and every
 * agent's input of every tick is recorded. The timed part then starts the agents again from
 * adse_agent_init and steps them through the recorded inputs: adse_agent_step and nothing
 * else (no world, no bus, no encoding), REPS times; the figure is the median (and the best)
 * of the repetitions. Each repetition must end in the closed-loop run's agent state, byte for
 * byte (the step is deterministic), else the program fails. Printed, not asserted.
 *
 *   bench_step [SECONDS]     simulated duration of the recording (default 10)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adse_bench.h"
#include "adse_test.h"
#include "scenario.h"
#include "team.h"

#define REPS 7

/* The team of scenario sc in the harness, every agent freshly initialised. */
static void setup(adse_team_t *f, const hs_scenario_t *sc)
{
    double p[3 * ADSE_MAX_AGENTS], psi[ADSE_MAX_AGENTS], ph[3 * ADSE_MAX_AGENTS], psih[ADSE_MAX_AGENTS];
    adse_team_edge_t e[HS_MAX_EDGES];
    int i, a;
    for (i = 0; i < sc->n_agents; ++i) {
        for (a = 0; a < 3; ++a) {
            p[3 * i + a] = sc->agent[i].p_w[a];
            ph[3 * i + a] = sc->agent[i].p_hat0[a];
        }
        psi[i] = sc->agent[i].psi_rad;
        psih[i] = sc->agent[i].psi_hat0_rad;
    }
    for (i = 0; i < sc->n_edges; ++i) {
        e[i].i = sc->edge[i].i;
        e[i].j = sc->edge[i].j;
    }
    adse_team_setup(f, &sc->params, sc->n_agents, p, psi, e, sc->n_edges, ph, psih);
}

/* One timed pass: fresh agents through the recorded inputs; the elapsed seconds. */
static double replay(adse_team_t *f, const hs_scenario_t *sc, const adse_agent_input_t *rec, long ticks)
{
    adse_agent_output_t out;
    const int n = sc->n_agents;
    long k;
    int i;
    double t0;
    setup(f, sc);
    t0 = adse_bench_now_s();
    for (k = 0; k < ticks; ++k) {
        for (i = 0; i < n; ++i) (void)adse_agent_step(&f->ag[i], &f->prm, &rec[k * n + i], &out);
    }
    return adse_bench_now_s() - t0;
}

int main(int argc, char **argv)
{
    static hs_scenario_t sc;
    const double secs = argc > 1 ? atof(argv[1]) : 10.0;
    adse_team_t *f = adse_team_new(), *g = adse_team_new();
    adse_agent_input_t *rec;
    double t[REPS], ns[REPS];
    char err[512];
    long ticks, k;
    int i, r, n;
    if (hs_scenario_load_builtin(&sc, "paper-1", err, sizeof err) != 0) {
        fprintf(stderr, "bench_step: %s\n", err);
        return 1;
    }
    n = sc.n_agents;
    ticks = (long)(secs * 1e6 / (double)ADSE_TEAM_TICK_US);
    if (ticks < 1 || ticks > 100000) {
        fprintf(stderr, "bench_step: SECONDS = %s: expected 0.002 .. 200 s of simulated time\n", argv[1]);
        return 1;
    }
    rec = (adse_agent_input_t *)calloc((size_t)(ticks * n), sizeof *rec);
    if (rec == NULL) {
        fprintf(stderr, "bench_step: no memory for %ld recorded inputs\n", ticks * n);
        return 1;
    }
    setup(f, &sc);
    for (k = 0; k < ticks; ++k) {
        for (i = 0; i < n; ++i) adse_team_input(f, i, &rec[k * n + i]);
        adse_team_tick(f);
    }
    for (r = 0; r < REPS; ++r) {
        t[r] = replay(g, &sc, rec, ticks);
        ns[r] = 1e9 * t[r] / (double)(ticks * n);
        if (memcmp(g->ag, f->ag, (size_t)n * sizeof f->ag[0]) != 0) {
            fprintf(stderr,
                    "bench_step: repetition %d did not end in the closed-loop agent state: "
                    "adse_agent_step is not deterministic on these inputs\n",
                    r);
            return 1;
        }
    }
    qsort(ns, REPS, sizeof ns[0], adse_bench_by_double);
    printf("agent step alone (adse_agent_step on recorded inputs, paper-1 team of %d, %.0f s = %ld ticks): "
           "%.0f ns per agent-tick (median of %d; best %.0f, worst %.0f); the team's step = %.0fx real time\n",
           n, secs, ticks, ns[REPS / 2], REPS, ns[0], ns[REPS - 1],
           (double)ADSE_TEAM_TICK_US * 1e3 / (ns[REPS / 2] * (double)n));
    printf("swarm per-N table (issue 13: real-time factor at N = 6, 60, 600, 1000): not available - this build "
           "stops at ADSE_MAX_AGENTS = %d agents; N = 6 is paper-1 above\n",
           ADSE_MAX_AGENTS);
    free(rec);
    free(f);
    free(g);
    return 0;
}
