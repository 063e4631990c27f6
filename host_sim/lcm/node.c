/*
 * node.c - one agent behind the LCM transport (see node.h).
 */
#include "node.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "agents.h"
#include "lcm_conv.h"
#include "link.h"
#include "rx.h"
#include "adse_tick_input.h"

const char *hs_reject_name(int reason)
{
    static const char *const names[HS_NODE_N_REJECT] = {
        "ok",        "size",           "fingerprint", "foreign-run", "wrong-id", "stale-tick", "future-tick",
        "bad-field", "rejected-input", "non-finite",  "bad-msg",     "bad-ctrl", "unsigned",   "bad-tag",
        "replayed",  "unknown-sender", "unknown-key", "r17",         "r18",      "r19"};
    return reason >= 0 && reason < HS_NODE_N_REJECT ? names[reason] : "?";
}

uint64_t hs_print_rejects(FILE *f, const char *who, const uint64_t *rej)
{
    uint64_t tot = 0;
    int k;
    for (k = 0; k < HS_NODE_N_REJECT; ++k) tot += rej[k];
    fprintf(f, "%s rejected %llu packet(s)", who, (unsigned long long)tot);
    for (k = 0; k < HS_NODE_N_REJECT; ++k)
        if (rej[k] != 0) fprintf(f, " %s=%llu", hs_reject_name(k), (unsigned long long)rej[k]);
    return tot;
}

int hs_chan_index(const char *channel, const char *prefix, int n)
{
    const size_t lp = strlen(prefix);
    char *end;
    long v;
    if (strncmp(channel, prefix, lp) != 0 || channel[lp] < '0' || channel[lp] > '9') return -1;
    v = strtol(channel + lp, &end, 10);
    return (*end == '\0' && v >= 0 && v < n) ? (int)v : -1;
}

int hs_lcm_check(const void *data, size_t len, int64_t hash, int size)
{
    const uint8_t *b = data;
    uint64_t h = 0;
    int k;
    if (data == NULL || len < 8) return HS_REJ_SIZE;
    for (k = 0; k < 8; ++k) h = (h << 8) | b[k]; /* LCM: big-endian fingerprint first */
    if ((int64_t)h != hash) return HS_REJ_FINGERPRINT;
    if (size < 0 || len != (size_t)size) return HS_REJ_SIZE;
    return 0;
}

int hs_node_init(hs_node_t *n, const hs_scenario_t *sc, int id, int64_t run_id, char *err, size_t errlen)
{
    adse_agent_config_t cfg;
    adse_status_t st;
    memset(n, 0, sizeof *n);
    if (id < 0 || id >= sc->n_agents) {
        snprintf(err, errlen, "agent id %d: scenario %s has agents 0 to %d", id, sc->name, sc->n_agents - 1);
        return -1;
    }
    n->id = id;
    n->n_agents = sc->n_agents;
    n->prm = sc->params;
    hs_agent_config(sc, id, &cfg);
    n->digest = hs_agent_digest(&sc->params, &cfg);
    st = adse_agent_init(&n->agent, &n->prm, &cfg);
    if (st != ADSE_OK) {
        snprintf(err, errlen, "scenario %s: agent %d: adse_agent_init: %s", sc->name, id, adse_status_str(st));
        return -1;
    }
    n->run_id = run_id;
    snprintf(n->in_ch, sizeof n->in_ch, "ADSE_IN_%d", id);
    hs_clocks_init(&n->clocks, sc);
    n->sc = sc;
    return 0;
}

bool hs_node_down(const hs_node_t *n, int64_t tick) { return hs_link_down(&n->sc->link, n->id, tick * n->sc->tick_us); }

/* link.reboots (host_sim/README.md, "Link model"): the world sends no input while the agent is
 * down, so a tick beyond the next one is accepted when every tick skipped is a down one. */
static bool skipped_down(const hs_node_t *n, int64_t from, int64_t to)
{
    int64_t k;
    for (k = from; k < to; ++k)
        if (!hs_node_down(n, k)) return false;
    return true;
}

bool hs_node_caught_up(const hs_node_t *n, int64_t last_tick)
{
    return n->next_tick - 1 == last_tick || (n->next_tick <= last_tick && skipped_down(n, n->next_tick, last_tick + 1));
}

/* The first tick after a reboot: the agent starts again from its configuration, as in-process. */
static int reboot_if_due(hs_node_t *n, int64_t tick)
{
    adse_agent_config_t cfg;
    if (!hs_link_reboot_due(&n->sc->link, n->id, tick * n->sc->tick_us, n->sc->tick_us)) return 0;
    hs_agent_config(n->sc, n->id, &cfg);
    return adse_agent_init(&n->agent, &n->prm, &cfg) == ADSE_OK ? 0 : -1; /* it passed at hs_node_init */
}

hs_node_result_t hs_node_input(hs_node_t *n, const void *data, size_t len, adse_tick_output *reply)
{
    adse_tick_input L;
    adse_agent_input_t in;
    adse_agent_output_t out;
    hs_rx_stats_t st;
    uint16_t rx_len[HS_RX_MAX];
    const char *why = "";
    adse_status_t s;
    int k;
    int r = n->auth != NULL ? hs_auth_open(n->auth, n->in_ch, data, len, &data, &len, NULL) : 0;
    if (r == 0) r = hs_lcm_check(data, len, __adse_tick_input_get_hash(), HS_LCM_SIZE(adse_tick_input));
    if (r == 0 && adse_tick_input_decode(data, 0, (int)len, &L) != (int)len) r = HS_REJ_SIZE;
    if (r == 0 && L.run_id != n->run_id) r = HS_REJ_RUN;
    if (r == 0 && L.agent_id != n->id) r = HS_REJ_ID;
    if (r == 0 && L.tick == n->next_tick - 1 && n->have_reply) {
        *reply = n->reply;
        n->n_resent++;
        return HS_NODE_RESENT;
    }
    if (r == 0 && L.tick < n->next_tick) r = HS_REJ_STALE;
    if (r == 0 && L.tick > n->next_tick && !skipped_down(n, n->next_tick, L.tick)) r = HS_REJ_FUTURE;
    in = n->in;
    if (r == 0 && hs_input_from_lcm(&L, n->n_agents, &in, &why) != 0) r = HS_REJ_FIELD;
    if (r != 0) {
        n->rej[r]++;
        return HS_NODE_IGNORED;
    }
    if (hs_node_down(n, L.tick)) { /* as the in-process runner: not stepped, no messages taken */
        n->in = in;
        n->next_tick = L.tick + 1;
        n->have_reply = false; /* nothing to answer a repeat of it with */
        return HS_NODE_DOWN;
    }
    if (reboot_if_due(n, L.tick) != 0) {
        n->rej[HS_REJ_INPUT]++;
        return HS_NODE_IGNORED;
    }
    memset(&st, 0, sizeof st);
    for (k = 0; k < L.n_rx; ++k) rx_len[k] = (uint16_t)L.rx_len[k]; /* in [1, ADSE_MSG_WIRE_SIZE]: hs_input_from_lcm */
    hs_rx_filter(&n->agent, &n->prm, in.t_us, (const uint8_t(*)[ADSE_MSG_WIRE_SIZE])L.rx, rx_len, L.n_rx, &in, &st,
                 &n->clocks, n->id, INT64_MAX);
    out = n->out;
    s = adse_agent_step(&n->agent, &n->prm, &in, &out);
    memset(reply, 0, sizeof *reply);
    reply->run_id = n->run_id;
    reply->agent_id = (int8_t)n->id;
    reply->tick = L.tick;
    reply->t_us = L.t_us;
    reply->status = (int16_t)s;
    if (s < 0) {
        /* the agent is unchanged (adse_agent_step's contract); the world learns why */
        n->rej[HS_REJ_INPUT]++;
        return HS_NODE_REFUSED;
    }
    n->in = in;
    n->out = out;
    n->next_tick = L.tick + 1;
    reply->rx_delivered = (int32_t)st.n_delivered;
    reply->rx_rejected = (int32_t)st.n_rejected;
    reply->rx_age_min_us = st.age_min_us;
    reply->rx_age_max_us = st.age_max_us;
    hs_output_to_lcm(reply, &n->out);
    n->reply = *reply;
    n->have_reply = true;
    return HS_NODE_STEPPED;
}
