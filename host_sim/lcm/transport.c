/*
 * transport.c - the world's side of the LCM transport (see transport.h): open, the
 * handshake, the ticks, the world state; the end of a run is in transport_end.c.
 */
#include "transport.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

#include "agents.h"
#include "eventlog.h"
#include "lcm_conv.h"
#include "node.h"
#include "supervise.h"
#include "adse_agent_status.h"
#include "adse_sim_ctrl.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"
#include "adse_world_state.h"

#include "transport_int.h"

/* Every packet that arrives, for the log (eventlog.h). */
static void on_any(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hs_lcm_world_t *t = user;
    hs_evlog_received(&t->log, rb, channel);
}

void hs_lcm_on_status_packet(hs_lcm_world_t *t, const char *channel, const void *data, size_t size)
{
    adse_agent_status s;
    const int i = hs_chan_index(channel, "ADSE_STATUS_", t->n);
    const void *d;
    size_t n;
    int k, from, r;
    if (i < 0) return; /* not a channel of this run's size: not ours to judge (nor its sender's window) */
    r = hs_auth_open(&t->auth, channel, data, size, &d, &n, &from);
    if (r == 0 && from >= 0 && from != i) r = HS_REJ_UNKNOWN_SENDER; /* agent j signing on agent i's channel */
    if (r == 0) r = hs_lcm_check(d, n, __adse_agent_status_get_hash(), HS_LCM_SIZE(adse_agent_status));
    if (r == 0 && adse_agent_status_decode(d, 0, (int)n, &s) != (int)n) r = HS_REJ_SIZE;
    if (r == 0 && s.run_id != t->run_id) r = HS_REJ_RUN;
    if (r == 0 && s.agent_id != i) r = HS_REJ_ID;
    if (r == 0 && s.state != ADSE_AGENT_STATUS_READY && s.state != ADSE_AGENT_STATUS_DONE &&
        s.state != ADSE_AGENT_STATUS_MISMATCH)
        r = HS_REJ_FIELD;
    if (r != 0) {
        t->rej[r]++;
        return;
    }
    t->their_digest[i] = (uint64_t)s.cfg_digest;
    if (s.state == ADSE_AGENT_STATUS_MISMATCH || (uint64_t)s.cfg_digest != t->digest[i]) {
        t->mismatch[i] = true;
        return;
    }
    if (s.state == ADSE_AGENT_STATUS_READY) t->ready[i] = true;
    if (s.state == ADSE_AGENT_STATUS_DONE) {
        t->done[i] = true;
        for (k = 0; k < HS_NODE_N_REJECT; ++k) t->agent_rej[i][k] = (uint64_t)s.rejected[k];
    }
}

void hs_lcm_on_output_packet(hs_lcm_world_t *t, const char *channel, const void *data, size_t size)
{
    adse_tick_output *const Lp = &t->out_pkt;
    adse_agent_output_t out;
    const char *why = "";
    const int i = hs_chan_index(channel, "ADSE_OUT_", t->n);
    const void *d;
    size_t n;
    int from, r;
    if (i < 0) return; /* as on_status */
    r = hs_auth_open(&t->auth, channel, data, size, &d, &n, &from);
    if (r == 0 && from >= 0 && from != i) r = HS_REJ_UNKNOWN_SENDER;
    if (r == 0) r = hs_lcm_check(d, n, __adse_tick_output_get_hash(), HS_LCM_SIZE(adse_tick_output));
    if (r == 0 && adse_tick_output_decode(d, 0, (int)n, Lp) != (int)n) r = HS_REJ_SIZE;
    if (r == 0 && Lp->run_id != t->run_id) r = HS_REJ_RUN;
    if (r == 0 && Lp->agent_id != i) r = HS_REJ_ID;
    if (r == 0 && t->out == NULL) r = HS_REJ_FUTURE; /* no tick in flight */
    if (r == 0 && Lp->tick < t->tick) r = HS_REJ_STALE;
    if (r == 0 && Lp->tick > t->tick) r = HS_REJ_FUTURE;
    if (r == 0 && Lp->t_us != t->t_in[i]) r = HS_REJ_FIELD;
    if (r == 0 && Lp->status < 0) {
        /* the agent rejected an input of this tick: ours (reported at the timeout), or a forged one */
        if (!t->have[i]) t->refused[i] = Lp->status;
        return;
    }
    if (r == 0 &&
        (Lp->rx_delivered < 0 || Lp->rx_rejected < 0 || Lp->rx_delivered > HS_RX_MAX || Lp->rx_rejected > HS_RX_MAX))
        r = HS_REJ_FIELD;
    if (r == 0 && hs_output_from_lcm(Lp, t->n, &out, &why) != 0)
        r = strstr(why, "finite") != NULL ? HS_REJ_NONFINITE : HS_REJ_FIELD;
    if (r == 0 && (adse_msg_validate(&out.msg, t->n, (adse_real_t)t->norm_tol) != ADSE_OK || out.msg.sender != i ||
                   out.msg.t_us != t->t_in[i])) {
        r = HS_REJ_MSG;
        why = "its message fails adse_msg_validate or is not its own";
    }
    if (r != 0) {
        t->rej[r]++;
        /* a reply of this tick from this channel that is wrong inside: maybe a forgery, maybe the agent's own */
        if (r == HS_REJ_NONFINITE || r == HS_REJ_MSG || r == HS_REJ_FIELD) t->invalid[i] = why;
        return;
    }
    if (t->have[i]) {
        t->n_dup_replies++;
        return;
    } /* an answer to a repeated input */
    t->out[i] = out;
    t->st[i].n_delivered = (unsigned long long)Lp->rx_delivered;
    t->st[i].n_rejected = (unsigned long long)Lp->rx_rejected;
    t->st[i].age_min_us = Lp->rx_age_min_us;
    t->st[i].age_max_us = Lp->rx_age_max_us;
    t->status[i] = (adse_status_t)Lp->status;
    t->have[i] = true;
}

static void on_status(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hs_lcm_on_status_packet(user, channel, rb->data, rb->data_size);
}

static void on_output(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hs_lcm_on_output_packet(user, channel, rb->data, rb->data_size);
}

int hs_lcm_publish(hs_lcm_world_t *t, const char *ch, const void *buf, int len)
{
    const void *pkt = NULL;
    len = hs_auth_seal(&t->auth, ch, buf, len, t->sealed, sizeof t->sealed, &pkt);
    if (len <= 0) return -1;
    hs_evlog_own(&t->log, ch, pkt, (uint32_t)len);
    return lcm_publish(t->lcm, ch, pkt, (unsigned)len) == 0 ? 0 : -1;
}

hs_lcm_world_t *hs_lcm_world_open(const hs_lcm_opts_t *o, char *err, size_t errlen)
{
    hs_lcm_world_t *t = calloc(1, sizeof *t);
    uint64_t rid;
    FILE *ur;
    if (t == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (o->url != NULL) {
        if (strlen(o->url) >= sizeof t->url) {
            snprintf(err, errlen, "--lcm-url: too long");
            free(t);
            return NULL;
        }
        memcpy(t->url, o->url, strlen(o->url) + 1);
    } else {
        /* a port of its own per run; ttl=0: multicast never leaves this host */
        snprintf(t->url, sizeof t->url, "udpm://239.255.76.67:%d?ttl=0&recv_buf_size=4194304",
                 20000 + (int)(getpid() % 40000));
    }
    if (!o->wait_agents && hs_procs_init(&t->procs, o->agent_bin, o->agent_args, err, errlen) != 0) {
        free(t);
        return NULL;
    }
    t->wait_agents = o->wait_agents;
    t->timeout_s = o->timeout_s > 0.0 ? o->timeout_s : 10.0;
    t->stop = o->stop;
    t->last_tick = -1;
    hs_auth_init(&t->auth, o->key, HS_AUTH_WORLD, 0); /* the agents it accepts: hs_lcm_world_start */
    /* run id: distinguishes this run's packets from any other on the same group */
    rid = ((uint64_t)getpid() << 32) ^ (uint64_t)hs_utime_now();
    ur = fopen("/dev/urandom", "rb");
    if (ur != NULL) {
        uint64_t x = 0;
        if (fread(&x, sizeof x, 1, ur) == 1) rid ^= x;
        fclose(ur);
    }
    t->run_id = (int64_t)(rid & 0x7FFFFFFFFFFFFFFFull);
    {
        /* LCM's receive thread is made here: it inherits SIGINT and SIGTERM held, so they reach
         * this thread, whose waits they interrupt, and its holding them (cli/cleanup.h) is exact */
        sigset_t stop, old;
        sigemptyset(&stop);
        sigaddset(&stop, SIGINT);
        sigaddset(&stop, SIGTERM);
        (void)sigprocmask(SIG_BLOCK, &stop, &old);
        t->lcm = lcm_create(t->url);
        (void)sigprocmask(SIG_SETMASK, &old, NULL);
    }
    if (t->lcm == NULL) {
        snprintf(err, errlen,
                 "--lcm-url '%s': LCM could not open it (expected e.g. udpm://239.255.76.67:7667?ttl=0; "
                 "a multicast route is needed)",
                 t->url);
        free(t);
        return NULL;
    }
    if (o->log != NULL) {
        hs_evlog_open(&t->log, o->log);
        /* the log keeps every packet the world sees: no queue limit (LCM's default of 30 per
         * subscription dropped packets from the log under a flood that the world still took) */
        lcm_subscription_set_queue_capacity(lcm_subscribe(t->lcm, ".*", on_any, t), 0);
    }
    lcm_subscribe(t->lcm, "ADSE_STATUS_[0-9]+", on_status, t);
    lcm_subscribe(t->lcm, "ADSE_OUT_[0-9]+", on_output, t);
    return t;
}

const char *hs_lcm_world_url(const hs_lcm_world_t *t) { return t->url; }

int hs_lcm_publish_ctrl(hs_lcm_world_t *t, int8_t cmd)
{
    adse_sim_ctrl c;
    uint8_t buf[256];
    int i;
    memset(&c, 0, sizeof c);
    c.run_id = t->run_id;
    c.cmd = cmd;
    c.n_agents = (int8_t)t->n;
    c.tick_us = t->tick_us;
    c.n_ticks = t->n_ticks;
    c.last_tick = t->last_tick;
    for (i = 0; i < t->n; ++i) c.cfg_digest[i] = (int64_t)t->digest[i];
    return hs_lcm_publish(t, "ADSE_CTRL", buf, adse_sim_ctrl_encode(buf, 0, (int)sizeof buf, &c));
}

void hs_lcm_list_missing(const hs_lcm_world_t *t, const bool *have, char *s, size_t n)
{
    int i;
    size_t len = 0;
    s[0] = '\0';
    for (i = 0; i < t->n; ++i) {
        if (!have[i] && len + 8 < n) len += (size_t)snprintf(s + len, n - len, "%s%d", len ? ", " : "", i);
    }
}

/* A signal asked the run to stop (the caller ends it as interrupted: cli/cleanup.h). */
static bool stopped(const hs_lcm_world_t *t, const char *what, char *err, size_t errlen)
{
    if (t->stop == NULL || *t->stop == 0) return false;
    snprintf(err, errlen, "interrupted while %s", what);
    return true;
}

int hs_lcm_world_start(hs_lcm_world_t *t, int n, const uint64_t *digest, double bearing_norm_tol, int64_t tick_us,
                       int64_t n_ticks, const hs_link_t *link, char *err, size_t errlen)
{
    double t0, next_hello = 0.0;
    int i;
    t->n = n;
    t->link = link;
    t->norm_tol = bearing_norm_tol;
    memcpy(t->digest, digest, sizeof(uint64_t) * (size_t)n);
    t->tick_us = tick_us;
    t->n_ticks = n_ticks;
    t->auth.ver.known = (uint16_t)((1u << n) - 1u);
    if (!t->wait_agents) {
        t->procs.n = n;
        for (i = 0; i < n; ++i)
            if (hs_procs_spawn(&t->procs, i, t->url, t->run_id, err, errlen) != 0) return -1;
    }
    t0 = now_s();
    for (;;) {
        bool all = true;
        const double now = now_s();
        for (i = 0; i < n; ++i) {
            if (t->mismatch[i]) {
                snprintf(err, errlen,
                         "agent %d runs another configuration (digest %016llx, this run's %016llx): "
                         "start it with the same scenario and seed",
                         i, (unsigned long long)t->their_digest[i], (unsigned long long)t->digest[i]);
                return -1;
            }
            all &= t->ready[i];
        }
        if (all) break;
        if (hs_procs_check(&t->procs, err, errlen) != 0) return -1;
        if (stopped(t, "waiting for the agents' READY", err, errlen)) return -1;
        if (now - t0 > t->timeout_s) {
            char miss[64];
            hs_lcm_list_missing(t, t->ready, miss, sizeof miss);
            snprintf(err, errlen, "no READY from agent(s) %s on %s within %.0f s%s", miss, t->url, t->timeout_s,
                     t->wait_agents
                         ? " (start them with: adse_agent --id I --lcm-url URL and this run's --scenario/--seed)"
                         : "");
            return -1;
        }
        if (now >= next_hello) {
            if (hs_lcm_publish_ctrl(t, ADSE_SIM_CTRL_HELLO) != 0) {
                snprintf(err, errlen, "LCM publish failed on %s", t->url);
                return -1;
            }
            next_hello = now + HELLO_MS * 1e-3;
        }
        (void)lcm_handle_timeout(t->lcm, 20);
    }
    t->tick = -1;
    return 0;
}

static int publish_input(hs_lcm_world_t *t, int i, const adse_agent_input_t *in,
                         const uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], const uint16_t *rx_len, int n_rx)
{
    char ch[32];
    hs_input_to_lcm(&t->in_pkt, t->run_id, i, t->tick, in, rx, rx_len, n_rx);
    snprintf(ch, sizeof ch, "ADSE_IN_%d", i);
    return hs_lcm_publish(t, ch, t->buf, adse_tick_input_encode(t->buf, 0, (int)sizeof t->buf, &t->in_pkt));
}

/* Every agent's input of the tick in flight. An agent down for a reboot (link.reboots) is held
 * as in-process (hs_runner_hold_down); its input is still published (the log keeps what its
 * sensors read: adse_replay), once, and no reply is awaited. */
static int publish_inputs(hs_lcm_world_t *t, const adse_agent_input_t *in,
                          const uint8_t (*rx)[HS_RX_MAX][ADSE_MSG_WIRE_SIZE], const uint16_t (*rx_len)[HS_RX_MAX],
                          const int *n_rx, char *err, size_t errlen)
{
    int i;
    for (i = 0; i < t->n; ++i) {
        const bool down = t->link != NULL && hs_link_down(t->link, i, t->tick * t->tick_us);
        if (publish_input(t, i, &in[i], rx[i], rx_len[i], down ? 0 : n_rx[i]) != 0) {
            snprintf(err, errlen, "LCM publish of ADSE_IN_%d failed on %s", i, t->url);
            return -1;
        }
        if (!down) continue;
        hs_runner_hold_down(&t->out[i], &t->st[i], &t->status[i]);
        t->have[i] = true;
    }
    return 0;
}

int hs_lcm_world_tick(hs_lcm_world_t *t, int64_t tick, const adse_agent_input_t *in,
                      const uint8_t (*rx)[HS_RX_MAX][ADSE_MSG_WIRE_SIZE], const uint16_t (*rx_len)[HS_RX_MAX],
                      const int *n_rx, adse_agent_output_t *out, hs_rx_stats_t *st, adse_status_t *status, char *err,
                      size_t errlen)
{
    double t0, last_send;
    int i;
    t->tick = tick;
    t->t_us = in[0].t_us;
    for (i = 0; i < t->n && i < ADSE_MAX_AGENTS; ++i) t->t_in[i] = in[i].t_us;
    t->out = out;
    t->st = st;
    t->status = status;
    memset(t->have, 0, sizeof t->have);
    memset(t->refused, 0, sizeof t->refused);
    memset(t->invalid, 0, sizeof t->invalid);
    if (publish_inputs(t, in, rx, rx_len, n_rx, err, errlen) != 0) return -1;
    t0 = last_send = now_s();
    for (;;) {
        bool all = true;
        double now;
        for (i = 0; i < t->n; ++i) all &= t->have[i];
        if (all) break;
        (void)lcm_handle_timeout(t->lcm, RESEND_MS);
        for (i = 0, all = true; i < t->n; ++i) all &= t->have[i];
        if (all) break;
        now = now_s();
        if (hs_procs_check(&t->procs, err, errlen) != 0) return -1;
        if (stopped(t, "waiting for the agents' replies", err, errlen)) return -1;
        if (now - t0 > t->timeout_s) {
            char miss[64];
            size_t len;
            hs_lcm_list_missing(t, t->have, miss, sizeof miss);
            len = (size_t)snprintf(err, errlen, "t = %.3f s (tick %lld): no reply from agent(s) %s within %.1f s",
                                   (double)t->t_us * 1e-6, (long long)tick, miss, t->timeout_s);
            for (i = 0; i < t->n && len < errlen; ++i) {
                if (!t->have[i] && t->refused[i] != 0)
                    len += (size_t)snprintf(err + len, errlen - len, "; agent %d rejected its input: %s", i,
                                            adse_status_str((adse_status_t)t->refused[i]));
                if (!t->have[i] && t->invalid[i] != NULL && len < errlen)
                    len += (size_t)snprintf(err + len, errlen - len, "; agent %d's reply was rejected: %s", i,
                                            t->invalid[i]);
            }
            return -1;
        }
        if (now - last_send >= RESEND_MS * 1e-3) {
            /* a lost packet (or a reply lost): ask again; the agent answers from its cache */
            for (i = 0; i < t->n; ++i) {
                if (!t->have[i]) {
                    (void)publish_input(t, i, &in[i], rx[i], rx_len[i], n_rx[i]);
                    t->n_resent++;
                }
            }
            last_send = now;
        }
    }
    t->out = NULL;
    t->last_tick = tick;
    if (t->log.failed) {
        snprintf(err, errlen, "writing the LCM log failed (%s)", hs_evlog_error(&t->log));
        return -1;
    }
    return 0;
}

/* every link counter has its slot in the world state */
typedef char
    link_counts_fit[sizeof((adse_world_state *)0)->link_counts == HS_LINK_N_SCALARS * sizeof(int64_t) ? 1 : -1];

int hs_lcm_world_state(hs_lcm_world_t *t, int64_t tick, int64_t t_us, int n, const double (*p_w)[3],
                       const double (*v_w)[3], const double (*R_w_b)[9], const double *psi,
                       const hs_link_counts_t *link)
{
    adse_world_state *const sp = &t->state_pkt;
    int i;
    memset(sp, 0, sizeof *sp);
    sp->run_id = t->run_id;
    sp->tick = tick;
    sp->t_us = t_us;
    sp->n_agents = (int8_t)n;
    memcpy(sp->p_w, p_w, sizeof(double) * 3 * (size_t)n);
    memcpy(sp->v_w, v_w, sizeof(double) * 3 * (size_t)n);
    memcpy(sp->R_w_b, R_w_b, sizeof(double) * 9 * (size_t)n);
    memcpy(sp->psi, psi, sizeof(double) * (size_t)n);
    sp->msgs_sent = (int64_t)link->sent;
    sp->msgs_lost = (int64_t)link->lost;
    sp->msgs_duplicated = (int64_t)link->duplicated;
    hs_link_counts_pack(link, sp->link_counts);
    for (i = 0; i < ADSE_MAX_AGENTS; ++i) sp->held_age_max_us[i] = (int64_t)link->held_age_max_us[i];
    return hs_lcm_publish(t, "ADSE_WORLD", t->buf, adse_world_state_encode(t->buf, 0, (int)sizeof t->buf, sp));
}
