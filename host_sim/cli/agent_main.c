/*
 * agent_main.c - adse_agent: one agent as its own process on LCM.
 *
 *   adse_agent --id I --lcm-url URL (--scenario NAME | --scenario-file FILE) [--seed N]
 *              [--run-id R] [--wait S] [--idle-timeout S] [--parent]
 *
 * Waits for a world's HELLO on ADSE_CTRL (the given run, or the first one),
 * answers READY on ADSE_STATUS_<I>, then for every input on ADSE_IN_<I> runs
 * the agent's tick (node.c) and publishes its reply on ADSE_OUT_<I>; after the
 * world's STOP it reports DONE with its rejection counts and exits 0.
 * Protocol: host_sim/README.md, "LCM channels".
 *
 * Exit codes: 0 the run ended, 1 the run failed (world aborted or went
 * silent, LCM error), 2 bad usage or input (flags, scenario, a world with
 * another configuration).
 */
#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

#include "node.h"
#include "scenario.h"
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
    char out_ch[32], status_ch[32];
    int lcm_fail;
} agent_t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: adse_agent --id I --lcm-url URL (--scenario NAME | --scenario-file FILE) [--seed N]\n"
            "                  [--run-id R] [--wait S] [--idle-timeout S] [--parent]\n"
            "\n"
            "One adse agent as its own process, driven over LCM by 'host_sim run --transport lcm'.\n"
            "  --id I              this agent's id in the scenario\n"
            "  --lcm-url URL       e.g. udpm://239.255.76.67:7667?ttl=1 (the world's URL)\n"
            "  --scenario NAME, --scenario-file FILE, --seed N: the world's scenario and seed\n"
            "                      (the world refuses an agent whose configuration differs)\n"
            "  --run-id R          join only this run (default: the first HELLO seen)\n"
            "  --wait S            give up if no world says HELLO within S seconds (default 60)\n"
            "  --idle-timeout S    give up if a joined world is silent for S seconds (default 30)\n"
            "  --parent            exit when the parent process exits (set by host_sim for its children)\n"
            "channels: host_sim/README.md, 'LCM channels'. exit: 0 ok, 1 run failed, 2 bad usage or input.\n");
}

static int parse_pos(const char *s, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || *end != '\0' || !isfinite(v) || v <= 0.0 || v > 86400.0) return -1;
    *out = v;
    return 0;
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
    if (n <= 0 || lcm_publish(a->lcm, a->status_ch, a->buf, (unsigned)n) != 0) a->lcm_fail++;
}

static void on_ctrl(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    agent_t *a = user;
    adse_sim_ctrl c;
    int r = hs_lcm_check(rb->data, rb->data_size, __adse_sim_ctrl_get_hash(), HS_LCM_SIZE(adse_sim_ctrl));
    (void)channel;
    if (r == 0 && adse_sim_ctrl_decode(rb->data, 0, (int)rb->data_size, &c) != (int)rb->data_size) r = HS_REJ_SIZE;
    if (r == 0 && !a->bound && c.cmd == ADSE_SIM_CTRL_HELLO && (!a->fixed_run || c.run_id == a->node.run_id)) {
        if (c.n_agents != a->node.n_agents || c.n_ticks < 0) { a->node.rej[HS_REJ_CTRL]++; return; }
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
    if (r != 0) { a->node.rej[r]++; return; }
    if (c.cmd == ADSE_SIM_CTRL_HELLO) {
        publish_status(a, a->mismatch ? ADSE_AGENT_STATUS_MISMATCH : ADSE_AGENT_STATUS_READY);
    } else if (c.cmd == ADSE_SIM_CTRL_STOP && c.last_tick == -1) {
        a->aborted = true;
    } else if (c.cmd == ADSE_SIM_CTRL_STOP && c.last_tick == a->n_ticks && a->node.next_tick - 1 == c.last_tick) {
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
    if (!a->bound || a->mismatch) { a->node.rej[HS_REJ_RUN]++; return; }
    r = hs_node_input(&a->node, rb->data, rb->data_size, &a->reply);
    if (r == HS_NODE_IGNORED) return;
    if (r == HS_NODE_STEPPED) a->last_input_s = now_s();
    n = adse_tick_output_encode(a->buf, 0, (int)sizeof a->buf, &a->reply);
    if (n <= 0 || lcm_publish(a->lcm, a->out_ch, a->buf, (unsigned)n) != 0) a->lcm_fail++;
}

static void print_counts(const agent_t *a)
{
    char who[32];
    uint64_t tot = 0;
    int k;
    for (k = 0; k < HS_NODE_N_REJECT; ++k) tot += a->node.rej[k];
    if (tot == 0 && a->node.n_resent == 0) return;
    snprintf(who, sizeof who, "adse_agent %d:", a->node.id);
    (void)hs_print_rejects(stderr, who, a->node.rej);
    fprintf(stderr, " in %lld ticks, %llu repeated input(s) answered again\n", (long long)a->node.next_tick,
            (unsigned long long)a->node.n_resent);
}

int main(int argc, char **argv)
{
    const char *url = NULL, *name = NULL, *file = NULL;
    char err[1024], chan[32];
    long long id = -1, seed = -1, run_id = -1;
    double wait_s = 60.0, idle_s = 30.0, t0;
    bool parent = false;
    hs_scenario_t *sc = calloc(1, sizeof *sc);
    agent_t *a = calloc(1, sizeof *a);
    int k, rc;
    if (sc == NULL || a == NULL) { fprintf(stderr, "adse_agent: out of memory\n"); return 1; }
    for (k = 1; k < argc; ++k) {
        const char *o = argv[k], *v = k + 1 < argc ? argv[k + 1] : NULL;
        char *end = NULL;
        if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) { usage(stdout); return 0; }
        if (strcmp(o, "--parent") == 0) { parent = true; continue; }
        if (v == NULL) { fprintf(stderr, "adse_agent: unknown or incomplete option '%s' (see --help)\n", o); return EXIT_USAGE; }
        ++k;
        errno = 0;
        if (strcmp(o, "--id") == 0) {
            id = strtoll(v, &end, 10);
            if (errno || *end || id < 0 || id >= ADSE_MAX_AGENTS) {
                fprintf(stderr, "adse_agent: --id '%s': expected an agent id in [0, %d]\n", v, ADSE_MAX_AGENTS - 1);
                return EXIT_USAGE;
            }
        } else if (strcmp(o, "--seed") == 0) {
            seed = strtoll(v, &end, 10);
            if (errno || *end || *v == '-' || seed < 0 || seed > 4294967295LL) {
                fprintf(stderr, "adse_agent: --seed '%s': expected an integer in [0, 4294967295]\n", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(o, "--run-id") == 0) {
            run_id = strtoll(v, &end, 10);
            if (errno || *end || run_id < 0) { fprintf(stderr, "adse_agent: --run-id '%s': expected a non-negative integer\n", v); return EXIT_USAGE; }
        } else if (strcmp(o, "--wait") == 0) {
            if (parse_pos(v, &wait_s) != 0) { fprintf(stderr, "adse_agent: --wait '%s': expected seconds in (0, 86400]\n", v); return EXIT_USAGE; }
        } else if (strcmp(o, "--idle-timeout") == 0) {
            if (parse_pos(v, &idle_s) != 0) { fprintf(stderr, "adse_agent: --idle-timeout '%s': expected seconds in (0, 86400]\n", v); return EXIT_USAGE; }
        } else if (strcmp(o, "--lcm-url") == 0) url = v;
        else if (strcmp(o, "--scenario") == 0) name = v;
        else if (strcmp(o, "--scenario-file") == 0) file = v;
        else { fprintf(stderr, "adse_agent: unknown option '%s' (see --help)\n", o); return EXIT_USAGE; }
    }
    if (id < 0 || url == NULL || (name == NULL) == (file == NULL)) {
        fprintf(stderr, "adse_agent: needs --id I, --lcm-url URL and exactly one of --scenario NAME or --scenario-file FILE\n");
        return EXIT_USAGE;
    }
    if (parent) {
        /* a child of host_sim: go when it goes (no agent left running after a crash) */
        const pid_t pp = getppid();
        (void)prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != pp || pp == 1) return 1;
    }
    rc = name ? hs_scenario_load_builtin(sc, name, err, sizeof err) : hs_scenario_load_file(sc, file, err, sizeof err);
    if (rc != 0) { fprintf(stderr, "adse_agent: %s\n", err); return EXIT_USAGE; }
    if (seed >= 0) sc->seed = (uint64_t)seed;
    if (hs_node_init(&a->node, sc, (int)id, run_id, err, sizeof err) != 0) {
        fprintf(stderr, "adse_agent: %s\n", err);
        return EXIT_USAGE;
    }
    a->fixed_run = run_id >= 0;
    a->lcm = lcm_create(url);
    if (a->lcm == NULL) {
        fprintf(stderr, "adse_agent %lld: --lcm-url '%s': LCM could not open it (expected e.g. udpm://239.255.76.67:7667?ttl=0)\n", id, url);
        return EXIT_USAGE;
    }
    snprintf(a->out_ch, sizeof a->out_ch, "ADSE_OUT_%lld", id);
    snprintf(a->status_ch, sizeof a->status_ch, "ADSE_STATUS_%lld", id);
    snprintf(chan, sizeof chan, "ADSE_IN_%lld", id);
    lcm_subscribe(a->lcm, "ADSE_CTRL", on_ctrl, a);
    lcm_subscribe(a->lcm, chan, on_input, a);
    t0 = now_s();
    rc = 0;
    for (;;) {
        const double now = now_s();
        if (lcm_handle_timeout(a->lcm, 100) < 0) { fprintf(stderr, "adse_agent %lld: LCM receive failed\n", id); rc = 1; break; }
        if (a->mismatch) {
            fprintf(stderr, "adse_agent %lld: the world runs another configuration (its digest for me %016llx, mine %016llx): "
                    "give the world's --scenario and --seed\n", id, (unsigned long long)a->world_digest,
                    (unsigned long long)a->node.digest);
            rc = EXIT_USAGE;
            break;
        }
        if (a->aborted) { fprintf(stderr, "adse_agent %lld: the world aborted the run\n", id); rc = 1; break; }
        if (a->done && now - a->done_s > 0.2) break; /* lingers a little: answers a repeated STOP */
        if (!a->bound && now - t0 > wait_s) {
            fprintf(stderr, "adse_agent %lld: no world said HELLO on %s within %.0f s\n", id, url, wait_s);
            rc = 1;
            break;
        }
        if (a->bound && !a->done && now - a->last_input_s > idle_s) {
            fprintf(stderr, "adse_agent %lld: the world has been silent for %.0f s (last tick %lld)\n", id, idle_s,
                    (long long)a->node.next_tick - 1);
            rc = 1;
            break;
        }
        if (a->lcm_fail) { fprintf(stderr, "adse_agent %lld: LCM publish failed on %s\n", id, url); rc = 1; break; }
    }
    print_counts(a);
    lcm_destroy(a->lcm);
    free(a);
    free(sc);
    return rc;
}
