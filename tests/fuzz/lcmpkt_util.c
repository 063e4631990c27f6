/*
 * lcmpkt_util.c - the fixture and the packet pipeline of the lcmpkt fuzz
 * target (see fuzz_lcmpkt.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcmpkt.h"
#include "lcm_conv.h"
#include "adse_tick_input.h"

const uint8_t fz_key[ADSE_AUTH_KEY_SIZE] = {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                                            0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0f};
static const uint8_t wrong_key[ADSE_AUTH_KEY_SIZE] = {0xf0, 0xe1, 0xd2, 0xc3, 0xb4, 0xa5, 0x96, 0x87,
                                                      0x78, 0x69, 0x5a, 0x4b, 0x3c, 0x2d, 0x1e, 0x0f};

/* Agent id of sc steps a plausible tick-0 input (own motion, unit bearings to the neighbours it senses). */
static void genuine_tick0(fixture_t *fx, int si, int id)
{
    static hs_node_t n;
    static adse_tick_input L;
    static uint8_t buf[PKT_CAP];
    adse_agent_input_t in;
    char err[256];
    int k, len;
    if (hs_node_init(&n, &fx->sc[si], id, RUN, err, sizeof err) != 0) {
        fprintf(stderr, "fuzz_lcmpkt: %s\n", err);
        abort();
    }
    memset(&in, 0, sizeof in);
    in.u_b = adse_v3(ADSE_R(0.1), ADSE_R(0.0), ADSE_R(0.0));
    in.has_frame = true;
    for (k = 0; k < (int)n.agent.cfg.n_nbrs; ++k) {
        if ((n.agent.cfg.nbr[k].flags & ADSE_NBR_SENSES) == 0u) continue;
        in.bearing[in.n_bearings].id = n.agent.cfg.nbr[k].id;
        in.bearing[in.n_bearings].beta = adse_v3(ADSE_R(0.6), ADSE_R(0.8), ADSE_R(0.0));
        in.n_bearings++;
    }
    hs_input_to_lcm(&L, RUN, id, 0, &in, NULL, NULL, 0);
    len = adse_tick_input_encode(buf, 0, (int)sizeof buf, &L);
    if (len <= 0 || hs_node_input(&n, buf, (size_t)len, &fx->reply[si][id]) != HS_NODE_STEPPED ||
        adse_msg_encode(fx->msg[si][id], ADSE_MSG_WIRE_SIZE, &n.out.msg) != ADSE_MSG_WIRE_SIZE) {
        fprintf(stderr, "fuzz_lcmpkt: %s agent %d: a plausible tick-0 input does not step\n", fx->sc[si].name, id);
        abort();
    }
    fx->digest[si][id] = n.digest;
}

void fixture_load(fixture_t *fx)
{
    static const char *const names[N_SCEN] = {"paper-1", "paper-2", "paper-3", "paper-4"};
    char err[256];
    int si, i;
    for (si = 0; si < N_SCEN; ++si) {
        if (hs_scenario_load_builtin(&fx->sc[si], names[si], err, sizeof err) != 0) {
            fprintf(stderr, "fuzz_lcmpkt: %s\n", err);
            abort();
        }
        for (i = 0; i < fx->sc[si].n_agents; ++i) genuine_tick0(fx, si, i);
    }
    fx->loaded = true;
}

void sealer_init(sealer_t *z, uint8_t key_id)
{
    int k;
    for (k = 0; k < ADSE_AUTH_MAX_SENDERS; ++k)
        (void)adse_auth_signer_init(&z->good[k], fz_key, key_id, (uint8_t)k, SEQ0);
    z->last_len = 0;
}

size_t take(src_t *s, uint8_t *out, size_t n)
{
    const size_t m = n < s->n ? n : s->n;
    memcpy(out, s->p, m);
    memset(out + m, 0, n - m);
    s->p += m;
    s->n -= m;
    return n;
}

size_t mutate(src_t *s, uint8_t *b, size_t len, size_t cap)
{
    const uint8_t how = u8(s);
    int k;
    if (how < 208 || len == 0) return len;
    if (how < 240) {
        for (k = 0; k < 1 + how % 4; ++k) {
            const size_t at = u16(s) % len;
            b[at] ^= (uint8_t)(u8(s) | 1u);
        }
        return len;
    }
    if (how < 248) return u16(s) % len;
    k = 1 + u8(s) % 64;
    return len + (size_t)k <= cap ? len + take(s, b + len, (size_t)k) : len;
}

size_t seal(src_t *s, sealer_t *z, int self, const char *ch, const uint8_t *p, size_t len, uint8_t *out)
{
    const uint8_t how = u8(s);
    int who = self;
    adse_auth_signer_t x;
    char other[48];
    const char *ad = ch;
    size_t n = 0;
    if ((how >= 200 && how < 212) || (how >= 248 && z->last_len == 0)) { /* unsigned */
        memcpy(out, p, len);
        return len;
    }
    if (how >= 248) { /* the previous packet again */
        memcpy(out, z->last, z->last_len);
        return z->last_len;
    }
    if (how >= 230 && how < 240) who = u8(s) % ADSE_AUTH_MAX_SENDERS; /* another sender's signer */
    x = z->good[who];
    if (how >= 212 && how < 224) memcpy(x.key, wrong_key, sizeof x.key); /* another key, same key id */
    if (how >= 224 && how < 230) x.key_id ^= 0x5a;                       /* another key id */
    if (how >= 240) {                                                    /* for another channel */
        snprintf(other, sizeof other, "%s%c", ch, 'x');
        ad = other;
    }
    if (adse_auth_sign(&x, ad, strlen(ad), p, len, out, PKT_CAP + ADSE_AUTH_OVERHEAD, &n) != ADSE_AUTH_OK) {
        memcpy(out, p, len);
        return len;
    }
    z->good[who].seq = x.seq;
    memcpy(z->last, out, n);
    z->last_len = n;
    return n;
}

int one_more(const uint64_t *now, const uint64_t *was, int n)
{
    int k, which = 0;
    for (k = 0; k < n; ++k) {
        if (now[k] == was[k]) continue;
        if (k == 0 || which != 0 || now[k] != was[k] + 1) return -1;
        which = k;
    }
    return which;
}

const char *node_result_name(hs_node_result_t r, const uint64_t *rej, const uint64_t *rej_before)
{
    static char s[48];
    const int k = one_more(rej, rej_before, HS_NODE_N_REJECT);
    switch (r) {
    case HS_NODE_STEPPED: return "stepped";
    case HS_NODE_RESENT: return "resent";
    case HS_NODE_REFUSED: return "refused";
    default: snprintf(s, sizeof s, "ignored (%s)", k > 0 ? hs_reject_name(k) : "?"); return s;
    }
}
