/*
 * replay.c - the agents offline over a recorded LCM log (see replay.h).
 */
#include "replay.h"

#include <stdlib.h>
#include <string.h>

#include "agents.h"
#include "lcmlog.h"
#include "node.h"
#include "adse_sim_ctrl.h"
#include "adse_world_state.h"

struct hs_replay {
    hs_lcmlog_reader_t log;
    hs_lcmlog_event_t ev;
    char path[512];
    char read_err[HS_LCMLOG_ERR]; /* why the log stopped (a corrupt event), or "" */
    int n;
    int64_t run_id, n_ticks;
    hs_node_t node[ADSE_MAX_AGENTS];
    adse_tick_output reply;
    bool have_state;
    adse_world_state state;
    uint64_t rej_world[HS_NODE_N_REJECT];
    unsigned long long n_events;
    const uint8_t *key;            /* NULL: an unsigned log */
    hs_auth_t auth;                /* the world's ADSE_CTRL and ADSE_WORLD packets */
    hs_auth_t in[ADSE_MAX_AGENTS]; /* agent i's inputs: its own window, as the live agent had */
};

/* The run's HELLO: 1 ev is one, 0 it is not, -1 it does not fit sc (message in err). */
static int hello(hs_replay_t *r, const hs_lcmlog_event_t *ev, const hs_scenario_t *sc, char *err, size_t errlen)
{
    adse_sim_ctrl c;
    const void *d;
    size_t n;
    int i;
    if (strcmp(ev->channel, "ADSE_CTRL") != 0 ||
        hs_auth_open(&r->auth, ev->channel, ev->data, ev->datalen, &d, &n, NULL))
        return 0;
    if (hs_lcm_check(d, n, __adse_sim_ctrl_get_hash(), HS_LCM_SIZE(adse_sim_ctrl)) != 0) {
        if (r->key != NULL || !adse_auth_peek(ev->data, ev->datalen, NULL, NULL, NULL)) return 0;
        snprintf(err, errlen, "--log '%s': its packets are signed (lcm_auth.h): give the run's --key-file", r->path);
        return -1;
    }
    if (adse_sim_ctrl_decode(d, 0, (int)n, &c) != (int)n || c.cmd != ADSE_SIM_CTRL_HELLO) return 0;
    if (c.n_agents != sc->n_agents) {
        snprintf(err, errlen, "--log '%s': the run had %d agents, scenario %s has %d", r->path, c.n_agents, sc->name,
                 sc->n_agents);
        return -1;
    }
    if (c.tick_us != sc->tick_us || c.n_ticks < 0) {
        snprintf(err, errlen, "--log '%s': the run had tick_us %lld, scenario %s has %lld", r->path,
                 (long long)c.tick_us, sc->name, (long long)sc->tick_us);
        return -1;
    }
    r->n = sc->n_agents; /* == c.n_agents, checked above */
    r->run_id = c.run_id;
    r->n_ticks = c.n_ticks;
    for (i = 0; i < r->n; ++i) {
        if (hs_node_init(&r->node[i], sc, i, r->run_id, err, errlen) != 0) return -1;
        hs_auth_init_offline(&r->in[i], r->key, (uint16_t)(1u << HS_AUTH_WORLD));
        r->node[i].auth = &r->in[i];
        if ((int64_t)r->node[i].digest != c.cfg_digest[i]) {
            snprintf(err, errlen,
                     "--log '%s': agent %d of the logged run had another configuration (digest %016llx, "
                     "this scenario and seed give %016llx): give the run's --scenario and --seed",
                     r->path, i, (unsigned long long)c.cfg_digest[i], (unsigned long long)r->node[i].digest);
            return -1;
        }
    }
    return 1;
}

hs_replay_t *hs_replay_open(const char *path, const hs_scenario_t *sc, const uint8_t *key, char *err, size_t errlen)
{
    hs_replay_t *r = calloc(1, sizeof *r);
    char m[HS_LCMLOG_ERR];
    int rc = 0;
    if (r == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    snprintf(r->path, sizeof r->path, "%s", path);
    r->key = key;
    hs_auth_init_offline(&r->auth, key, (uint16_t)(1u << HS_AUTH_WORLD));
    /* the whole log is checked (lengths, integrity record) before a tick is replayed */
    if (hs_lcmlog_check_file(path, true, m, sizeof m) != 0 || hs_lcmlog_open(&r->log, path, true, m, sizeof m) != 0) {
        snprintf(err, errlen, "--log: %s", m);
        free(r);
        return NULL;
    }
    while (rc == 0 && hs_lcmlog_next(&r->log, &r->ev, m, sizeof m) == 1) {
        r->n_events++;
        rc = hello(r, &r->ev, sc, err, errlen);
    }
    if (rc == 1) return r;
    if (rc == 0)
        snprintf(err, errlen, "--log '%s': no run in it (no HELLO on ADSE_CTRL): not a log of host_sim --transport lcm",
                 path);
    hs_lcmlog_close(&r->log);
    free(r);
    return NULL;
}

int64_t hs_replay_n_ticks(const hs_replay_t *r) { return r->n_ticks; }

/* One event of the log. 0 ok, 1 end of the log (or a corrupt event: r->read_err). */
static int next_event(hs_replay_t *r)
{
    const hs_lcmlog_event_t *ev = &r->ev;
    const void *d;
    size_t n;
    int i;
    if (hs_lcmlog_next(&r->log, &r->ev, r->read_err, sizeof r->read_err) != 1) return 1;
    r->n_events++;
    if ((i = hs_chan_index(ev->channel, "ADSE_IN_", r->n)) >= 0) {
        (void)hs_node_input(&r->node[i], ev->data, ev->datalen, &r->reply);
    } else if (strcmp(ev->channel, "ADSE_WORLD") == 0) {
        adse_world_state s;
        int rej = hs_auth_open(&r->auth, ev->channel, ev->data, ev->datalen, &d, &n, NULL);
        if (rej == 0) rej = hs_lcm_check(d, n, __adse_world_state_get_hash(), HS_LCM_SIZE(adse_world_state));
        if (rej == 0 && adse_world_state_decode(d, 0, (int)n, &s) != (int)n) rej = HS_REJ_SIZE;
        if (rej == 0 && s.run_id != r->run_id) rej = HS_REJ_RUN;
        if (rej == 0 && s.n_agents != r->n) rej = HS_REJ_FIELD;
        if (rej == 0 && r->have_state && s.tick <= r->state.tick) rej = HS_REJ_STALE;
        if (rej != 0)
            r->rej_world[rej]++;
        else {
            r->state = s;
            r->have_state = true;
        }
    }
    return 0;
}

/* The message of a log that ends before what is needed. */
static void log_ends(const hs_replay_t *r, const char *what, char *err, size_t errlen)
{
    if (r->read_err[0] != '\0')
        snprintf(err, errlen, "--log: %s", r->read_err);
    else
        snprintf(err, errlen, "--log '%s' ends before %s (a run cut short?)", r->path, what);
}

int hs_replay_tick(hs_replay_t *r, int64_t k, adse_agent_input_t *in, adse_agent_output_t *out, hs_rx_stats_t *st,
                   adse_status_t *status, char *err, size_t errlen)
{
    int i;
    for (;;) {
        bool all = true;
        for (i = 0; i < r->n; ++i) all &= r->node[i].next_tick > k || hs_node_down(&r->node[i], k);
        if (all) break;
        if (next_event(r) != 0) {
            char what[64];
            for (i = 0; i < r->n && (r->node[i].next_tick > k || hs_node_down(&r->node[i], k)); ++i) {}
            snprintf(what, sizeof what, "agent %d's input of tick %lld", i, (long long)k);
            log_ends(r, what, err, errlen);
            return -1;
        }
    }
    for (i = 0; i < r->n; ++i) {
        const adse_tick_output *L = &r->node[i].reply;
        in[i] = r->node[i].in;
        out[i] = r->node[i].out;
        st[i].n_delivered = (unsigned long long)L->rx_delivered;
        st[i].n_rejected = (unsigned long long)L->rx_rejected;
        st[i].age_min_us = L->rx_age_min_us;
        st[i].age_max_us = L->rx_age_max_us;
        status[i] = (adse_status_t)L->status;
        if (hs_node_down(&r->node[i], k)) hs_runner_hold_down(&out[i], &st[i], &status[i]);
    }
    return 0;
}

int hs_replay_state(hs_replay_t *r, int64_t k, double (*p_w)[3], double (*v_w)[3], double (*R_w_b)[9], double *psi,
                    hs_link_counts_t *link, char *err, size_t errlen)
{
    int i;
    while (!(r->have_state && r->state.tick >= k)) {
        if (next_event(r) != 0) {
            char what[64];
            snprintf(what, sizeof what, "the world state (ADSE_WORLD) of tick %lld", (long long)k);
            log_ends(r, what, err, errlen);
            return -1;
        }
    }
    if (r->state.tick != k) {
        snprintf(err, errlen, "--log '%s': no world state (ADSE_WORLD) for tick %lld", r->path, (long long)k);
        return -1;
    }
    memcpy(p_w, r->state.p_w, sizeof(double) * 3 * (size_t)r->n);
    memcpy(v_w, r->state.v_w, sizeof(double) * 3 * (size_t)r->n);
    memcpy(R_w_b, r->state.R_w_b, sizeof(double) * 9 * (size_t)r->n);
    memcpy(psi, r->state.psi, sizeof(double) * (size_t)r->n);
    hs_link_counts_unpack(link, r->state.link_counts);
    for (i = 0; i < ADSE_MAX_AGENTS; ++i) link->held_age_max_us[i] = (unsigned long long)r->state.held_age_max_us[i];
    return 0;
}

void hs_replay_close(hs_replay_t *r, FILE *report)
{
    int i;
    if (r == NULL) return;
    if (report != NULL) {
        fprintf(report, "replay: %llu events read from %s\n", r->n_events, r->path);
        (void)hs_print_rejects(report, "replay: ADSE_WORLD:", r->rej_world);
        fprintf(report, "\n");
        for (i = 0; i < r->n; ++i) {
            char who[32];
            snprintf(who, sizeof who, "replay: agent %d", i);
            (void)hs_print_rejects(report, who, r->node[i].rej);
            fprintf(report, "\n");
        }
    }
    hs_lcmlog_close(&r->log);
    free(r);
}

/* ------------------------------------------------------------------ agent runner and truth source (world/runner.h) */

static int runner_step(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    return hs_replay_tick(self, io->k, io->in, io->out, io->rx_st, io->status, err, errlen);
}

static int runner_close(void *self, bool ok, FILE *report, char *err, size_t errlen)
{
    (void)ok;
    (void)err;
    (void)errlen;
    hs_replay_close(self, report);
    return 0;
}

hs_runner_t hs_replay_runner(hs_replay_t *r)
{
    return (hs_runner_t){r, hs_runner_nop_start, runner_step, hs_runner_nop_end_tick, runner_close};
}

/* The logged truth of tick k, after the agents' step (log order: inputs, replies, then ADSE_WORLD). */
static int truth_act(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    hs_truth_t *tr = &io->truth;
    return hs_replay_state(self, io->k, tr->p_w, tr->v_w, tr->R_w_b, tr->psi, &io->link, err, errlen);
}

hs_truth_src_t hs_replay_truth(hs_replay_t *r)
{
    /* its close does nothing: the runner closes the log */
    return (hs_truth_src_t){r, r->n_ticks, hs_truth_nop_sense, truth_act, hs_runner_nop_end_tick, hs_truth_nop_close};
}
