/*
 * agent_proc.c - one agent as its own process on LCM (see agent_proc.h).
 */
#include "agent_proc.h"

#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "node.h"
#include "adse_agent_status.h"
#include "adse_sim_ctrl.h"
#include "adse_tick_output.h"

#define EXIT_USAGE 2

typedef struct {
    lcm_t *lcm;
    hs_node_t node;
    bool bound, fixed_run, done, aborted, mismatch;
    int64_t n_ticks;
    uint64_t world_digest;
    double last_input_s, done_s;
    adse_tick_output reply;
    uint8_t buf[2048];
    hs_auth_t auth;                            /* signs its packets, verifies the world's */
    uint8_t sealed[2048 + ADSE_AUTH_OVERHEAD]; /* a signed packet */
    char out_ch[32], status_ch[32];
    int lcm_fail;
} agent_t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* buf[0..n) on ch, signed when the run is; a failure is counted. */
static void publish(agent_t *a, const char *ch, int n)
{
    const void *pkt = NULL;
    n = n > 0 ? hs_auth_seal(&a->auth, ch, a->buf, n, a->sealed, sizeof a->sealed, &pkt) : -1;
    if (n <= 0 || lcm_publish(a->lcm, ch, pkt, (unsigned)n) != 0) a->lcm_fail++;
}

static void publish_status(agent_t *a, int8_t state)
{
    adse_agent_status s;
    int k, n;
    memset(&s, 0, sizeof s);
    s.run_id = a->node.run_id;
    s.agent_id = (int8_t)a->node.id;
    s.state = state;
    s.cfg_digest = (int64_t)a->node.digest;
    s.last_tick = a->node.next_tick - 1;
    for (k = 0; k < HS_NODE_N_REJECT; ++k) s.rejected[k] = (int64_t)a->node.rej[k];
    n = adse_agent_status_encode(a->buf, 0, (int)sizeof a->buf, &s);
    publish(a, a->status_ch, n);
}

static void on_ctrl(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    agent_t *a = user;
    adse_sim_ctrl c;
    const void *d;
    size_t n;
    /* signed runs: nothing below sees a packet the world did not sign (a forged STOP cannot abort) */
    int r = hs_auth_open(&a->auth, channel, rb->data, rb->data_size, &d, &n, NULL);
    if (r == 0) r = hs_lcm_check(d, n, __adse_sim_ctrl_get_hash(), HS_LCM_SIZE(adse_sim_ctrl));
    if (r == 0 && adse_sim_ctrl_decode(d, 0, (int)n, &c) != (int)n) r = HS_REJ_SIZE;
    if (r == 0 && !a->bound && c.cmd == ADSE_SIM_CTRL_HELLO && (!a->fixed_run || c.run_id == a->node.run_id)) {
        if (c.n_agents != a->node.n_agents || c.n_ticks < 0) {
            a->node.rej[HS_REJ_CTRL]++;
            return;
        }
        a->bound = true;
        a->node.run_id = c.run_id;
        a->n_ticks = c.n_ticks;
        a->world_digest = (uint64_t)c.cfg_digest[a->node.id];
        a->last_input_s = now_s();
        if (a->world_digest != a->node.digest) {
            a->mismatch = true;
            publish_status(a, ADSE_AGENT_STATUS_MISMATCH);
            return;
        }
    }
    if (r == 0 && (!a->bound || c.run_id != a->node.run_id)) r = HS_REJ_RUN;
    if (r != 0) {
        a->node.rej[r]++;
        return;
    }
    if (c.cmd == ADSE_SIM_CTRL_HELLO) {
        publish_status(a, a->mismatch ? ADSE_AGENT_STATUS_MISMATCH : ADSE_AGENT_STATUS_READY);
    } else if (c.cmd == ADSE_SIM_CTRL_STOP && c.last_tick == -1 && !a->done) {
        a->aborted = true;
    } else if (c.cmd == ADSE_SIM_CTRL_STOP && c.last_tick == a->n_ticks && hs_node_caught_up(&a->node, c.last_tick)) {
        if (!a->done) a->done_s = now_s();
        a->done = true;
        publish_status(a, ADSE_AGENT_STATUS_DONE);
    } else {
        a->node.rej[HS_REJ_CTRL]++; /* a STOP that does not end this run where it is */
    }
}

static void on_input(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    agent_t *a = user;
    hs_node_result_t r;
    int n;
    (void)channel;
    if (!a->bound || a->mismatch) {
        a->node.rej[HS_REJ_RUN]++;
        return;
    }
    r = hs_node_input(&a->node, rb->data, rb->data_size, &a->reply);
    if (r == HS_NODE_STEPPED || r == HS_NODE_DOWN) a->last_input_s = now_s();
    if (r == HS_NODE_IGNORED || r == HS_NODE_DOWN) return;
    n = adse_tick_output_encode(a->buf, 0, (int)sizeof a->buf, &a->reply);
    publish(a, a->out_ch, n);
}

/* Its counts, as one line written at once: the agents of a run share the world's stderr, and a line
 * printed in pieces interleaved with the others' ("adse_agent 0: rejected 2 packet(s)adse_agent 1: ..."). */
static void print_counts(const agent_t *a)
{
    char who[32], line[1024]; /* 19 reasons of at most 38 characters, and the rest */
    uint64_t tot = 0;
    FILE *f;
    int k;
    for (k = 0; k < HS_NODE_N_REJECT; ++k) tot += a->node.rej[k];
    if (tot == 0 && a->node.n_resent == 0) return;
    f = fmemopen(line, sizeof line - 1, "w");
    if (f == NULL) return;
    snprintf(who, sizeof who, "adse_agent %d:", a->node.id);
    (void)hs_print_rejects(f, who, a->node.rej);
    fprintf(f, " in %lld ticks, %llu repeated input(s) answered again\n", (long long)a->node.next_tick,
            (unsigned long long)a->node.n_resent);
    line[sizeof line - 1] = '\0';
    if (fclose(f) == 0) (void)fputs(line, stderr); /* stderr is unbuffered: one write */
}

/* Until the run ends: 0 it ended, 1 it failed, 2 the world runs another configuration. */
static int run_loop(agent_t *a, const hs_agent_proc_opts_t *o)
{
    const long long id = o->id;
    const double t0 = now_s();
    for (;;) {
        const double now = now_s();
        if (lcm_handle_timeout(a->lcm, 100) < 0) {
            fprintf(stderr, "adse_agent %lld: LCM receive failed\n", id);
            return 1;
        }
        if (a->mismatch) {
            fprintf(stderr,
                    "adse_agent %lld: the world runs another configuration (its digest for me %016llx, mine %016llx): "
                    "give the world's --scenario and --seed\n",
                    id, (unsigned long long)a->world_digest, (unsigned long long)a->node.digest);
            return EXIT_USAGE;
        }
        if (a->aborted) {
            fprintf(stderr, "adse_agent %lld: the world aborted the run\n", id);
            return 1;
        }
        if (a->done && now - a->done_s > 0.2) return 0; /* lingers a little: answers a repeated STOP */
        if (!a->bound && now - t0 > o->wait_s) {
            fprintf(stderr, "adse_agent %lld: no world said HELLO on %s within %.0f s\n", id, o->url, o->wait_s);
            return 1;
        }
        if (a->bound && !a->done && now - a->last_input_s > o->idle_s) {
            fprintf(stderr, "adse_agent %lld: the world has been silent for %.0f s (last tick %lld)\n", id, o->idle_s,
                    (long long)a->node.next_tick - 1);
            return 1;
        }
        if (a->lcm_fail) {
            fprintf(stderr, "adse_agent %lld: LCM publish failed on %s\n", id, o->url);
            return 1;
        }
    }
}

int hs_agent_proc_run(const hs_scenario_t *sc, const hs_agent_proc_opts_t *o)
{
    agent_t *a = calloc(1, sizeof *a);
    char err[1024], chan[32];
    const long long id = o->id;
    int rc;
    if (a == NULL) {
        fprintf(stderr, "adse_agent: out of memory\n");
        return 1;
    }
    if (hs_node_init(&a->node, sc, o->id, o->run_id, err, sizeof err) != 0) {
        fprintf(stderr, "adse_agent: %s\n", err);
        free(a);
        return EXIT_USAGE;
    }
    a->fixed_run = o->run_id >= 0;
    hs_auth_init(&a->auth, o->key, o->id, (uint16_t)(1u << HS_AUTH_WORLD));
    a->node.auth = &a->auth;
    a->lcm = lcm_create(o->url);
    if (a->lcm == NULL) {
        fprintf(
            stderr,
            "adse_agent %lld: --lcm-url '%s': LCM could not open it (expected e.g. udpm://239.255.76.67:7667?ttl=0)\n",
            id, o->url);
        free(a);
        return EXIT_USAGE;
    }
    snprintf(a->out_ch, sizeof a->out_ch, "ADSE_OUT_%lld", id);
    snprintf(a->status_ch, sizeof a->status_ch, "ADSE_STATUS_%lld", id);
    snprintf(chan, sizeof chan, "ADSE_IN_%lld", id);
    lcm_subscribe(a->lcm, "ADSE_CTRL", on_ctrl, a);
    lcm_subscribe(a->lcm, chan, on_input, a);
    rc = run_loop(a, o);
    print_counts(a);
    lcm_destroy(a->lcm);
    free(a);
    return rc;
}
