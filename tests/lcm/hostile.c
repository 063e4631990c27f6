/*
 * hostile.c - hostile traffic on a live adse LCM run (tests/scenario/test_lcm.sh).
 *
 *   lcm_hostile --lcm-url URL [--max S] [--wrong-key-file PATH] [--late-abort]
 *
 * Listens to the run (ADSE_CTRL for the run id, ADSE_IN_<i> / ADSE_OUT_<i>
 * for captured packets and the current tick) and, for every input the world
 * sends, publishes one hostile packet of the next kind in turn, on the
 * agents' and the world's channels:
 *   truncated and over-long packets, a wrong fingerprint, another run's id,
 *   a packet naming another agent (impersonation / misrouting), replays of
 *   old ticks, ticks from the future, the *next* tick with non-finite or
 *   non-unit values or out-of-range counts, replies with a non-finite
 *   command or telemetry, with a message whose sender is out of range or
 *   another agent, forged STOPs and statuses.
 * Every forgery is derived from a genuine packet (never from one of its own)
 * with one invalid change. Ends when the run STOPs (or after --max seconds) and prints what it sent,
 * "hostile: sent N ..." per kind. Only well-formed *valid* forgeries could
 * change an unsigned run (host_sim/README.md, 'Signed packets'); none are sent to one.
 *
 * --wrong-key-file PATH: the run is signed (lcm_auth.h) and PATH is a key that
 * is not the run's. Every kind above goes out twice, unsigned and signed with
 * the wrong key (the genuine sender id, key id and the next sequence: valid
 * in every field but the tag), plus the kinds only a signed run meets:
 * verbatim replays of genuine frames (inputs and replies), genuine frames
 * with one bit flipped, a genuine input moved to another agent's channel,
 * unknown sender and key ids, the valid next tick with other velocities,
 * a valid reply with another command, and a forged abort (STOP, last tick -1).
 *
 * --late-abort: none of the above; only one forged abort (STOP, last tick -1,
 * the run's id: valid in every field), sent once every agent has reported DONE
 * on ADSE_STATUS_<i> (the run is over for them; they linger to answer a
 * repeated STOP). Unsigned, and with --wrong-key-file also signed with the
 * wrong key. Ends once it is sent: "hostile: late abort: sent N packet(s) ...".
 */
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adse_auth.h"
#include "agents.h"
#include "node.h"
#include "adse_agent_status.h"
#include "adse_sim_ctrl.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"

enum {
    K_TRUNC,
    K_LONG,
    K_FP,
    K_RUN,
    K_ID,
    K_REPLAY,
    K_FUTURE,
    K_NAN_VEL,
    K_NONUNIT,
    K_COUNT,
    K_NAN_FRAME,
    K_OUT_TRUNC,
    K_OUT_FP,
    K_OUT_ID,
    K_OUT_NAN,
    K_OUT_SENDER,
    K_OUT_IMPERSONATE,
    K_OUT_STALE,
    K_CTRL_RUN,
    K_CTRL_TICK,
    K_STATUS_RUN,
    K_BASE, /* the kinds above go to any run; those below only to signed ones */
    K_S_REPLAY_IN = K_BASE,
    K_S_TAMPER_IN,
    K_S_CROSS_IN,
    K_S_SENDER,
    K_S_KEYID,
    K_S_VALID_NEXT,
    K_S_ABORT,
    K_S_REPLAY_OUT,
    K_S_VALID_OUT,
    K_N,
    K_LATE = K_N /* --late-abort (counted apart: not one of the kinds above) */
};
static const char *const kname[K_N] = {"in-truncated",
                                       "in-overlong",
                                       "in-fingerprint",
                                       "in-foreign-run",
                                       "in-other-agent",
                                       "in-replay-old-tick",
                                       "in-future-tick",
                                       "in-next-tick-nan-velocity",
                                       "in-next-tick-nonunit-bearing",
                                       "in-bad-counts",
                                       "in-next-tick-nan-bearing",
                                       "out-truncated",
                                       "out-fingerprint",
                                       "out-impersonating-agent",
                                       "out-nan-telemetry",
                                       "out-msg-sender-out-of-range",
                                       "out-msg-sender-other-agent",
                                       "out-replay-old-tick",
                                       "ctrl-stop-foreign-run",
                                       "ctrl-stop-wrong-tick",
                                       "status-foreign-run",
                                       "signed-replay-genuine-input",
                                       "signed-genuine-input-one-bit-flipped",
                                       "signed-genuine-input-other-channel",
                                       "signed-unknown-sender",
                                       "signed-unknown-key-id",
                                       "signed-wrong-key-valid-next-tick",
                                       "signed-wrong-key-abort",
                                       "signed-replay-genuine-reply",
                                       "signed-wrong-key-valid-reply"};

#define HIST 8
#define MINE 256 /* fingerprints of the packets it sent itself, which it must not take for genuine ones */

typedef struct {
    lcm_t *lcm;
    int64_t run_id;
    int n;
    bool bound, stopped;
    int64_t n_ticks;
    bool late, done[ADSE_MAX_AGENTS]; /* --late-abort: the agents that reported DONE */
    int next_kind[ADSE_MAX_AGENTS];   /* per agent: every agent gets every kind in turn */
    unsigned long long sent[K_N + 1];
    adse_tick_input in_hist[ADSE_MAX_AGENTS][HIST]; /* captured inputs by tick % HIST */
    bool have_in[ADSE_MAX_AGENTS][HIST];
    adse_tick_output last_out[ADSE_MAX_AGENTS];
    bool have_out[ADSE_MAX_AGENTS];
    uint8_t buf[8192];
    uint64_t mine[MINE];
    int n_mine;
    /* signed runs */
    bool sign;
    adse_auth_signer_t wrong;                    /* the wrong key; sender, key id, seq set per packet */
    uint8_t key_id;                              /* the run's, as its frames show it */
    uint64_t seq[ADSE_AUTH_MAX_SENDERS];         /* the highest genuine sequence seen per sender */
    uint8_t raw_in[ADSE_MAX_AGENTS][HIST][4200]; /* captured genuine input frames by tick % HIST */
    size_t raw_in_len[ADSE_MAX_AGENTS][HIST];
    uint8_t raw_out[ADSE_MAX_AGENTS][4200]; /* the last genuine reply frame */
    size_t raw_out_len[ADSE_MAX_AGENTS];
    uint8_t sealed[8192 + ADSE_AUTH_OVERHEAD];
    int sender_override, keyid_delta; /* K_S_SENDER, K_S_KEYID */
} hostile_t;

static bool is_mine(const hostile_t *h, const void *data, size_t n)
{
    const uint64_t f = hs_fnv1a(HS_FNV1A_START, data, n);
    int k;
    for (k = 0; k < MINE; ++k)
        if (h->mine[k] == f) return true;
    return false;
}

static void pub_raw(hostile_t *h, const char *ch, const void *data, size_t len, int kind)
{
    h->mine[h->n_mine++ % MINE] = hs_fnv1a(HS_FNV1A_START, data, len);
    if (lcm_publish(h->lcm, ch, data, (unsigned)len) == 0) h->sent[kind]++;
}

/* The genuine sender of a channel: agent i on ADSE_OUT_<i> / ADSE_STATUS_<i>, else the world. */
static int sender_of(const char *ch)
{
    const char *d = strrchr(ch, '_');
    if (strncmp(ch, "ADSE_OUT_", 9) == 0 || strncmp(ch, "ADSE_STATUS_", 12) == 0) return atoi(d + 1);
    return ADSE_MAX_AGENTS; /* HS_AUTH_WORLD */
}

/* Unsigned; and for a signed run also sealed with the wrong key as the channel's sender would. */
static void pub(hostile_t *h, const char *ch, const void *data, int len, int kind)
{
    size_t n = 0;
    const int who = h->sender_override >= 0 ? h->sender_override : sender_of(ch);
    if (len <= 0) return;
    if (kind < K_BASE || kind == K_LATE) pub_raw(h, ch, data, (size_t)len, kind);
    if (!h->sign) return;
    h->wrong.sender = (uint8_t)who;
    h->wrong.key_id = (uint8_t)(h->key_id + h->keyid_delta);
    h->wrong.seq = h->seq[who % ADSE_AUTH_MAX_SENDERS]; /* the next one is the genuine sender's next */
    if (adse_auth_sign(&h->wrong, ch, strlen(ch), data, (size_t)len, h->sealed, sizeof h->sealed, &n) == ADSE_AUTH_OK)
        pub_raw(h, ch, h->sealed, n, kind);
}

/* The LCM bytes of a received packet (inside the envelope of a signed run); NULL: not one. */
static const uint8_t *payload(hostile_t *h, const lcm_recv_buf_t *rb, int *len)
{
    uint8_t kid = 0, who = 0;
    uint64_t seq = 0;
    *len = (int)rb->data_size;
    if (!h->sign) return rb->data;
    if (!adse_auth_peek(rb->data, rb->data_size, &kid, &who, &seq) || who >= ADSE_AUTH_MAX_SENDERS) return NULL;
    h->key_id = kid;
    if (seq > h->seq[who]) h->seq[who] = seq;
    *len = (int)(rb->data_size - ADSE_AUTH_OVERHEAD);
    return (const uint8_t *)rb->data + ADSE_AUTH_HDR_SIZE;
}

static int enc_in(hostile_t *h, const adse_tick_input *L)
{
    return adse_tick_input_encode(h->buf, 0, (int)sizeof h->buf, L);
}
static int enc_out(hostile_t *h, const adse_tick_output *L)
{
    return adse_tick_output_encode(h->buf, 0, (int)sizeof h->buf, L);
}

static void on_ctrl(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hostile_t *h = user;
    adse_sim_ctrl c;
    int len;
    const uint8_t *d;
    (void)channel;
    if (is_mine(h, rb->data, rb->data_size) || (d = payload(h, rb, &len)) == NULL) return;
    if (adse_sim_ctrl_decode(d, 0, len, &c) != len) return;
    if (c.cmd == ADSE_SIM_CTRL_HELLO && !h->bound) {
        h->bound = true;
        h->run_id = c.run_id;
        h->n = c.n_agents;
        h->n_ticks = c.n_ticks;
    }
    if (c.cmd == ADSE_SIM_CTRL_STOP && h->bound && c.run_id == h->run_id &&
        (c.last_tick == h->n_ticks || c.last_tick == -1))
        h->stopped = true; /* the world's, not one of ours */
}

static void on_out(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hostile_t *h = user;
    adse_tick_output L;
    int len;
    const uint8_t *d;
    if (is_mine(h, rb->data, rb->data_size) || (d = payload(h, rb, &len)) == NULL) return;
    if (adse_tick_output_decode(d, 0, len, &L) != len) return;
    if (!h->bound || L.run_id != h->run_id || L.agent_id < 0 || L.agent_id >= h->n || L.status < 0) return;
    (void)channel;
    h->last_out[L.agent_id] = L;
    h->have_out[L.agent_id] = true;
    if (rb->data_size <= sizeof h->raw_out[0]) {
        memcpy(h->raw_out[L.agent_id], rb->data, rb->data_size);
        h->raw_out_len[L.agent_id] = rb->data_size;
    }
}

/* A forged abort of this run: STOP, last tick -1, the run's id (what the world sends when a run fails). */
static void pub_abort(hostile_t *h, int kind)
{
    adse_sim_ctrl c;
    memset(&c, 0, sizeof c);
    c.run_id = h->run_id;
    c.cmd = ADSE_SIM_CTRL_STOP;
    c.n_agents = (int8_t)h->n;
    c.last_tick = -1;
    pub(h, "ADSE_CTRL", h->buf, adse_sim_ctrl_encode(h->buf, 0, (int)sizeof h->buf, &c), kind);
}

/* --late-abort: an agent's DONE for this run; once every agent has said it, the forged abort. */
static void on_status(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hostile_t *h = user;
    adse_agent_status s;
    int len, i, all = 1;
    const uint8_t *d;
    (void)channel;
    if (h->sent[K_LATE] > 0 || is_mine(h, rb->data, rb->data_size) || (d = payload(h, rb, &len)) == NULL) return;
    if (adse_agent_status_decode(d, 0, len, &s) != len) return;
    if (!h->bound || s.run_id != h->run_id || s.agent_id < 0 || s.agent_id >= h->n) return;
    if (s.state == ADSE_AGENT_STATUS_DONE) h->done[s.agent_id] = true;
    for (i = 0; i < h->n; ++i) all &= h->done[i];
    if (all) pub_abort(h, K_LATE);
}

/* The kinds only a signed run meets (see the top), reacting to the genuine input G. */
static void attack_signed(hostile_t *h, const adse_tick_input *G, int kind)
{
    const int i = G->agent_id, j = (G->agent_id + 1) % h->n, slot = (int)(G->tick % HIST);
    const int old = (int)((G->tick + HIST - 5) % HIST);
    adse_tick_input L = *G;
    adse_tick_output O = h->last_out[i];
    char ch[32], jch[32], och[32];
    static uint8_t f[4200];
    snprintf(ch, sizeof ch, "ADSE_IN_%d", i);
    snprintf(jch, sizeof jch, "ADSE_IN_%d", j);
    snprintf(och, sizeof och, "ADSE_OUT_%d", i);
    switch (kind) {
    case K_S_REPLAY_IN: /* verbatim: the frame of 5 ticks ago, or else the one just seen */
        if (G->tick >= 5 && h->raw_in_len[i][old] > 0 && h->in_hist[i][old].tick == G->tick - 5)
            pub_raw(h, ch, h->raw_in[i][old], h->raw_in_len[i][old], kind);
        else
            pub_raw(h, ch, h->raw_in[i][slot], h->raw_in_len[i][slot], kind);
        break;
    case K_S_TAMPER_IN: /* one bit of the payload (in u_b) flipped */
        memcpy(f, h->raw_in[i][slot], h->raw_in_len[i][slot]);
        f[ADSE_AUTH_HDR_SIZE + 40] ^= 0x10;
        pub_raw(h, ch, f, h->raw_in_len[i][slot], kind);
        break;
    case K_S_CROSS_IN: pub_raw(h, jch, h->raw_in[i][slot], h->raw_in_len[i][slot], kind); break;
    case K_S_SENDER:
    case K_S_KEYID:
        L.tick++;
        L.t_us += 2000;
        h->sender_override = kind == K_S_SENDER ? 13 : -1;
        h->keyid_delta = kind == K_S_KEYID ? 1 : 0;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        h->sender_override = -1;
        h->keyid_delta = 0;
        break;
    case K_S_VALID_NEXT: /* the next tick, valid in every field, other velocities */
        L.tick++;
        L.t_us += 2000;
        L.u_b[0] += 0.5;
        L.w = -L.w;
        L.n_rx = 0;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    case K_S_ABORT: pub_abort(h, kind); break;
    case K_S_REPLAY_OUT:
        if (h->raw_out_len[i] > 0) pub_raw(h, och, h->raw_out[i], h->raw_out_len[i], kind);
        break;
    case K_S_VALID_OUT: /* a valid reply for the tick in flight with another command */
        if (!h->have_out[i]) break;
        O.tick = G->tick;
        O.t_us = G->t_us;
        O.msg.t_us = G->t_us;
        O.u_cmd_b[0] += 0.3;
        pub(h, och, h->buf, enc_out(h, &O), kind);
        break;
    default: break;
    }
}

/* One hostile packet, reacting to the genuine input L (just seen on ADSE_IN_<i>). */
static void attack(hostile_t *h, const adse_tick_input *G)
{
    const int i = G->agent_id, j = (G->agent_id + 1) % h->n;
    adse_tick_input L = *G;
    adse_tick_output O;
    char ch[32], och[32];
    int len, kind = h->next_kind[i];
    h->next_kind[i] = (h->next_kind[i] + 1) % (h->sign ? K_N : K_BASE);
    snprintf(ch, sizeof ch, "ADSE_IN_%d", i);
    snprintf(och, sizeof och, "ADSE_OUT_%d", i);
    switch (kind) {
    case K_TRUNC:
        len = enc_in(h, &L);
        pub(h, ch, h->buf, len / 2, kind);
        break;
    case K_LONG:
        len = enc_in(h, &L);
        memset(h->buf + len, 0xA5, 64);
        pub(h, ch, h->buf, len + 64, kind);
        break;
    case K_FP:
        len = enc_in(h, &L);
        h->buf[3] ^= 0x40;
        pub(h, ch, h->buf, len, kind);
        break;
    case K_RUN:
        L.run_id ^= 0x1234;
        L.tick++;
        L.u_b[0] += 1.0;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    case K_ID:
        L.agent_id = (int8_t)j;
        L.tick++;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    case K_REPLAY:
        if (L.tick >= HIST && h->have_in[i][(L.tick - 5) % HIST] &&
            h->in_hist[i][(L.tick - 5) % HIST].tick == L.tick - 5) {
            pub(h, ch, h->buf, enc_in(h, &h->in_hist[i][(L.tick - 5) % HIST]), kind);
        }
        break;
    case K_FUTURE:
        L.tick += 5;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break; /* t_us left: never valid later */
    case K_NAN_VEL:
        L.tick++;
        L.t_us += 2000;
        L.u_b[1] = NAN;
        L.n_rx = 0;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    case K_NONUNIT:
        L.tick++;
        L.t_us += 2000;
        L.has_frame = 1;
        L.frame_t_us = L.t_us;
        L.n_bearings = 1;
        L.bearing_id[0] = (int8_t)j;
        L.bearing[0][0] = 3.0;
        L.bearing[0][1] = 0.0;
        L.bearing[0][2] = 0.0;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    case K_COUNT:
        L.tick++;
        L.t_us += 2000;
        L.n_rx = 100;
        L.n_bearings = -3;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    case K_NAN_FRAME:
        L.tick++;
        L.t_us += 2000;
        L.has_frame = 1;
        L.frame_t_us = L.t_us;
        L.n_bearings = 1;
        L.bearing_id[0] = (int8_t)j;
        L.bearing[0][0] = INFINITY;
        pub(h, ch, h->buf, enc_in(h, &L), kind);
        break;
    default:
        if (kind >= K_BASE) {
            attack_signed(h, G, kind);
        } else if (kind >= K_OUT_TRUNC && kind <= K_OUT_STALE) {
            if (!h->have_out[i]) break;
            O = h->last_out[i];
            O.tick = G->tick; /* the tick in flight: only a check of the content can reject it */
            O.t_us = G->t_us;
            O.msg.t_us = G->t_us;
            switch (kind) {
            case K_OUT_TRUNC:
                len = enc_out(h, &O);
                pub(h, och, h->buf, len - 7, kind);
                break;
            case K_OUT_FP:
                len = enc_out(h, &O);
                h->buf[0] ^= 0x01;
                pub(h, och, h->buf, len, kind);
                break;
            case K_OUT_ID:
                O.agent_id = (int8_t)j;
                pub(h, och, h->buf, enc_out(h, &O), kind);
                break;
            case K_OUT_NAN:
                O.tel.lambda_bar = NAN;
                O.u_cmd_b[0] = 1e300;
                pub(h, och, h->buf, enc_out(h, &O), kind);
                break;
            case K_OUT_SENDER:
                O.msg.sender = 42;
                pub(h, och, h->buf, enc_out(h, &O), kind);
                break;
            case K_OUT_IMPERSONATE:
                O.msg.sender = (int8_t)j;
                pub(h, och, h->buf, enc_out(h, &O), kind);
                break;
            case K_OUT_STALE:
                O.tick = G->tick - 3;
                pub(h, och, h->buf, enc_out(h, &O), kind);
                break;
            default: break;
            }
        } else if (kind == K_CTRL_RUN || kind == K_CTRL_TICK) {
            adse_sim_ctrl c;
            memset(&c, 0, sizeof c);
            c.run_id = kind == K_CTRL_RUN ? h->run_id ^ 0x77 : h->run_id;
            c.cmd = ADSE_SIM_CTRL_STOP;
            c.n_agents = (int8_t)h->n;
            c.last_tick = G->tick + 3; /* not where the run is */
            pub(h, "ADSE_CTRL", h->buf, adse_sim_ctrl_encode(h->buf, 0, (int)sizeof h->buf, &c), kind);
        } else if (kind == K_STATUS_RUN) {
            adse_agent_status s;
            char sch[32];
            memset(&s, 0, sizeof s);
            s.run_id = h->run_id ^ 0x99;
            s.agent_id = (int8_t)i;
            s.state = ADSE_AGENT_STATUS_DONE;
            snprintf(sch, sizeof sch, "ADSE_STATUS_%d", i);
            pub(h, sch, h->buf, adse_agent_status_encode(h->buf, 0, (int)sizeof h->buf, &s), kind);
        }
        break;
    }
}

static void on_in(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    hostile_t *h = user;
    static adse_tick_input L;
    int len;
    const uint8_t *d;
    (void)channel;
    if (is_mine(h, rb->data, rb->data_size) || (d = payload(h, rb, &len)) == NULL) return;
    if (adse_tick_input_decode(d, 0, len, &L) != len) return;
    if (!h->bound || L.run_id != h->run_id || L.agent_id < 0 || L.agent_id >= h->n || L.tick < 0) return;
    if (h->late || (h->have_in[L.agent_id][L.tick % HIST] && h->in_hist[L.agent_id][L.tick % HIST].tick == L.tick))
        return; /* --late-abort sends nothing during the run; or a repeat */
    h->in_hist[L.agent_id][L.tick % HIST] = L;
    h->have_in[L.agent_id][L.tick % HIST] = true;
    if (rb->data_size <= sizeof h->raw_in[0][0]) {
        memcpy(h->raw_in[L.agent_id][L.tick % HIST], rb->data, rb->data_size);
        h->raw_in_len[L.agent_id][L.tick % HIST] = rb->data_size;
    }
    attack(h, &L);
}

int main(int argc, char **argv)
{
    static hostile_t h;
    const char *url = NULL, *wrong_key = NULL;
    double max_s = 120.0;
    struct timespec t0, t;
    unsigned long long tot = 0;
    int k;
    for (k = 1; k < argc; ++k) {
        if (strcmp(argv[k], "--late-abort") == 0)
            h.late = true;
        else if (k + 1 < argc && strcmp(argv[k], "--lcm-url") == 0)
            url = argv[++k];
        else if (k + 1 < argc && strcmp(argv[k], "--max") == 0)
            max_s = atof(argv[++k]);
        else if (k + 1 < argc && strcmp(argv[k], "--wrong-key-file") == 0)
            wrong_key = argv[++k];
    }
    if (url == NULL) {
        fprintf(stderr, "usage: lcm_hostile --lcm-url URL [--max S] [--wrong-key-file PATH] [--late-abort]\n");
        return 2;
    }
    h.sender_override = -1;
    if (wrong_key != NULL) {
        uint8_t key[ADSE_AUTH_KEY_SIZE];
        FILE *kf = fopen(wrong_key, "rb");
        if (kf == NULL || fread(key, 1, sizeof key, kf) != sizeof key) {
            fprintf(stderr, "lcm_hostile: --wrong-key-file %s: cannot read 16 bytes\n", wrong_key);
            return 2;
        }
        fclose(kf);
        h.sign = true;
        (void)adse_auth_signer_init(&h.wrong, key, 0, 0, 0);
    }
    h.lcm = lcm_create(url);
    if (h.lcm == NULL) {
        fprintf(stderr, "lcm_hostile: cannot open %s\n", url);
        return 2;
    }
    lcm_subscribe(h.lcm, "ADSE_CTRL", on_ctrl, &h);
    lcm_subscribe(h.lcm, "ADSE_IN_[0-9]+", on_in, &h);
    lcm_subscribe(h.lcm, "ADSE_OUT_[0-9]+", on_out, &h);
    if (h.late) lcm_subscribe(h.lcm, "ADSE_STATUS_[0-9]+", on_status, &h);
    printf("hostile: listening on %s\n", url);
    fflush(stdout);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    while (h.late ? h.sent[K_LATE] == 0 : !h.stopped) {
        (void)lcm_handle_timeout(h.lcm, 100);
        clock_gettime(CLOCK_MONOTONIC, &t);
        if ((double)(t.tv_sec - t0.tv_sec) > max_s) break;
    }
    if (h.late) {
        printf("hostile: late abort: sent %llu packet(s) after DONE from all %d agents (run %s)\n", h.sent[K_LATE], h.n,
               h.stopped ? "stopped" : "not seen to stop");
        lcm_destroy(h.lcm);
        return h.stopped && h.sent[K_LATE] > 0 ? 0 : 1;
    }
    for (k = 0; k < K_N; ++k) {
        printf("hostile: sent %llu %s\n", h.sent[k], kname[k]);
        tot += h.sent[k];
    }
    printf("hostile: sent %llu packets in all (run %s)\n", tot, h.stopped ? "stopped" : "not seen to stop");
    lcm_destroy(h.lcm);
    return h.stopped && tot > 0 ? 0 : 1;
}
