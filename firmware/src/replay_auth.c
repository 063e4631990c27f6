/*
 * replay_auth.c - signing in a replay (replay_hal.h, adse_replay_hal_auth):
 * the recorded neighbour frames signed as those neighbours would have signed
 * them, the loop's own frames verified and stripped, faults of the signed
 * link injected on request.
 *
 * Everything costly happens in adse_replay_hal_feed (before the tick, outside
 * the instructions a board measures per tick): the record's frames are signed
 * into A.rx, and the frame the loop sent in the previous tick is verified and
 * added to the digest. Inside the tick the HAL only copies.
 */
#include <string.h>
#include "adse_frame.h"
#include "adse_msg_lcm.h"
#include "loop.h"
#include "replay_hal.h"

#define SLOTS (2 * ADSE_REPLAY_MAX_RX) /* a replayed copy after every frame at most */
#define FRAME_MAX (ADSE_REPLAY_RX_CAP + ADSE_AUTH_OVERHEAD)
#define SESSION(s) ((uint64_t)(s) << ADSE_HAL_SESSION_SHIFT)
#define ALIEN_SENDER (ADSE_AUTH_MAX_SENDERS - 1) /* no configured neighbour: ids are < ADSE_MAX_AGENTS */

static const char radio_ad[] = ADSE_LOOP_RADIO_AD; /* as loop.c signs */

typedef enum { F_NONE, F_TAMPER, F_FORGED, F_REPLAY, F_UNSIGNED, F_SENDER, F_REBOOT, F_REBOOT_SAME } fault_t;

static struct {
    bool on, ready;
    fault_t fault;
    uint32_t from, n;
    adse_auth_signer_t sg[ADSE_AUTH_MAX_SENDERS];
    adse_auth_verifier_t tx_ver;
    uint8_t n_rx, next_rx;
    uint16_t rx_len[SLOTS];
    uint8_t rx[SLOTS][FRAME_MAX];
    uint8_t tx[FRAME_MAX];
    size_t tx_len; /* the frame sent this tick, not yet checked (0: none) */
    adse_siphash_t digest;
    adse_replay_auth_stats_t st;
} A;

static const uint8_t zero_key[ADSE_AUTH_KEY_SIZE];

static void test_key(uint8_t key[ADSE_AUTH_KEY_SIZE], uint8_t flip)
{
    uint8_t k;
    for (k = 0; k < ADSE_AUTH_KEY_SIZE; ++k) key[k] = (uint8_t)(k ^ flip);
}

static int parse_u32(const char **s, uint32_t *v)
{
    uint64_t x = 0;
    const char *p = *s;
    if (*p < '0' || *p > '9') return -1;
    while (*p >= '0' && *p <= '9' && x <= 0xFFFFFFFFu) x = x * 10u + (uint64_t)(*p++ - '0');
    if (x > 0xFFFFFFFFu) return -1;
    *v = (uint32_t)x;
    *s = p;
    return 0;
}

static fault_t fault_of(const char *s, size_t len)
{
    static const char *const names[] = {"",         "tamper", "forged", "replay",
                                        "unsigned", "sender", "reboot", "reboot-same"};
    size_t k;
    for (k = 1; k < sizeof names / sizeof names[0]; ++k)
        if (strlen(names[k]) == len && strncmp(s, names[k], len) == 0) return (fault_t)k;
    return F_NONE;
}

int adse_replay_hal_auth(const char *spec)
{
    const char *p, *c;
    memset(&A, 0, sizeof A);
    adse_siphash_init(&A.digest, zero_key);
    if (spec == NULL || strcmp(spec, "unsigned") == 0) return 0;
    if (strncmp(spec, "signed", 6) != 0 || (spec[6] != '\0' && spec[6] != ':')) return -1;
    A.on = true;
    if (spec[6] == '\0') return 0;
    p = spec + 7;
    c = strchr(p, ':');
    if (c == NULL || (A.fault = fault_of(p, (size_t)(c - p))) == F_NONE) return -1;
    p = c + 1;
    if (parse_u32(&p, &A.from) != 0 || *p++ != ':' || parse_u32(&p, &A.n) != 0 || *p != '\0') return -1;
    return 0;
}

bool adse_replay_auth_on(void) { return A.on; }

/* Lazily, at the first feed (the loop's configuration is known by then). */
static void setup(void)
{
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    const adse_agent_t *a = adse_loop_agent();
    uint8_t k;
    test_key(key, 0);
    for (k = 0; k < ADSE_AUTH_MAX_SENDERS; ++k) (void)adse_auth_signer_init(&A.sg[k], key, 0, k, SESSION(1));
    (void)adse_auth_verifier_init(&A.tx_ver, key, 0, (uint16_t)(1u << a->cfg.id), 0);
    A.ready = true;
}

/* The sender a recorded frame is signed as: its message's, or the first neighbour for an undecodable one. */
static uint8_t sender_of(const uint8_t *raw, size_t len)
{
    static adse_msg_t m;
    const adse_agent_t *a = adse_loop_agent();
    const int32_t from = len == ADSE_MSG_WIRE_SIZE ? -1 : adse_frame_sender(raw, len); /* a frame's */
    if (from >= 0 && from < ADSE_AUTH_MAX_SENDERS) return (uint8_t)from;
    if (adse_msg_decode(&m, raw, len) == ADSE_WIRE_OK && m.sender < ADSE_AUTH_MAX_SENDERS) return (uint8_t)m.sender;
    return a->cfg.n_nbrs > 0 && a->cfg.nbr[0].id < ADSE_AUTH_MAX_SENDERS ? (uint8_t)a->cfg.nbr[0].id : 0u;
}

/* Sign raw[0..len) into slot A.n_rx as its sender would, with the fault of this record. */
static void put_signed(const uint8_t *raw, size_t len, fault_t f)
{
    uint8_t *out = A.rx[A.n_rx];
    size_t n = 0;
    uint8_t who = sender_of(raw, len);
    adse_auth_signer_t *sg = &A.sg[who], tmp;
    if (f == F_UNSIGNED) {
        memcpy(out, raw, len);
        A.rx_len[A.n_rx++] = (uint16_t)len;
        return;
    }
    if (f == F_FORGED || f == F_SENDER) { /* valid in every field but the key / a sender nobody knows */
        uint8_t key[ADSE_AUTH_KEY_SIZE];
        test_key(key, f == F_FORGED ? 0x5Au : 0u);
        tmp = *sg;
        (void)adse_auth_signer_init(&tmp, key, 0, f == F_SENDER ? (uint8_t)ALIEN_SENDER : who, sg->seq);
        sg = &tmp;
    }
    (void)adse_auth_sign(sg, radio_ad, sizeof radio_ad - 1u, raw, len, out, FRAME_MAX, &n);
    if (f == F_TAMPER) out[ADSE_AUTH_HDR_SIZE + len / 2u] ^= 0x01u;
    A.rx_len[A.n_rx++] = (uint16_t)n;
    if (f == F_REPLAY) { /* the same frame again, verbatim: accepted once, then a replay */
        memcpy(A.rx[A.n_rx], out, n);
        A.rx_len[A.n_rx++] = (uint16_t)n;
    }
}

/* The frame the loop sent last: verified as its neighbours would, stripped, digested. */
static void check_tx(void)
{
    const uint8_t *p = A.tx;
    size_t n = A.tx_len;
    if (n == 0) return;
    A.tx_len = 0;
    if (A.on && adse_auth_verify(&A.tx_ver, radio_ad, sizeof radio_ad - 1u, A.tx, n, &p, &n, NULL) != ADSE_AUTH_OK) {
        A.st.n_tx_bad++;
        return;
    }
    A.st.n_tx_ok++;
    adse_siphash_update(&A.digest, p, n);
}

void adse_replay_auth_feed(const adse_replay_in_t *rec)
{
    const bool in = rec->index >= A.from && rec->index - A.from < A.n;
    uint8_t k, s;
    check_tx();
    A.n_rx = 0;
    A.next_rx = 0;
    if (!A.on) return;
    if (!A.ready) setup();
    if (rec->index == A.from && (A.fault == F_REBOOT || A.fault == F_REBOOT_SAME))
        for (s = 0; s < ADSE_AUTH_MAX_SENDERS; ++s) A.sg[s].seq = SESSION(A.fault == F_REBOOT ? 2 : 1);
    for (k = 0; k < rec->n_rx; ++k) put_signed(rec->rx[k], rec->rx_len[k], in ? A.fault : F_NONE);
}

int adse_replay_auth_recv(uint8_t *buf, size_t cap)
{
    size_t len;
    if (A.next_rx >= A.n_rx) return 0;
    len = A.rx_len[A.next_rx++];
    if (len > cap) return -1;
    memcpy(buf, A.rx[A.next_rx - 1u], len);
    return (int)len;
}

void adse_replay_auth_sent(const uint8_t *buf, size_t len)
{
    if (len > sizeof A.tx) len = sizeof A.tx; /* cannot happen: the loop sends at most one envelope */
    memcpy(A.tx, buf, len);
    A.tx_len = len;
}

const adse_replay_auth_stats_t *adse_replay_hal_auth_stats(void)
{
    check_tx();
    A.st.on = A.on;
    A.st.tx_digest = adse_siphash_final(&A.digest);
    return &A.st;
}
