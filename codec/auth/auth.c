/*
 * auth.c - the signing envelope and its replay window (see adse_auth.h).
 */
#include "adse_auth.h"

#include <string.h>

const char *adse_auth_status_str(adse_auth_status_t s)
{
    static const char *const names[ADSE_AUTH_N_STATUS] = {"ok",          "unsigned", "unknown-key", "unknown-sender",
                                                          "bad-tag",     "replayed", "no-space",    "exhausted",
                                                          "bad-argument"};
    const int k = -(int)s;
    return k >= 0 && k < ADSE_AUTH_N_STATUS ? names[k] : "?";
}

static void put48_le(uint8_t *p, uint64_t v)
{
    int k;
    for (k = 0; k < 6; ++k) p[k] = (uint8_t)(v >> (8 * k));
}

static uint64_t get48_le(const uint8_t *p)
{
    uint64_t v = 0;
    int k;
    for (k = 5; k >= 0; --k) v = (v << 8) | p[k];
    return v;
}

/* SipHash-2-4 over header | ad_len | ad | payload. */
static uint64_t tag_of(const uint8_t key[ADSE_AUTH_KEY_SIZE], const uint8_t *hdr, const void *ad, size_t ad_len,
                       const void *payload, size_t len)
{
    adse_siphash_t h;
    const uint8_t adl = (uint8_t)ad_len;
    adse_siphash_init(&h, key);
    adse_siphash_update(&h, hdr, ADSE_AUTH_HDR_SIZE);
    adse_siphash_update(&h, &adl, 1);
    if (ad_len > 0) adse_siphash_update(&h, ad, ad_len);
    adse_siphash_update(&h, payload, len);
    return adse_siphash_final(&h);
}

adse_auth_status_t adse_auth_signer_init(adse_auth_signer_t *s, const uint8_t key[ADSE_AUTH_KEY_SIZE], uint8_t key_id,
                                         uint8_t sender, uint64_t seq0)
{
    if (sender >= ADSE_AUTH_MAX_SENDERS || seq0 > ADSE_AUTH_SEQ_MAX) return ADSE_AUTH_E_ARG;
    memcpy(s->key, key, ADSE_AUTH_KEY_SIZE);
    s->key_id = key_id;
    s->sender = sender;
    s->seq = seq0;
    return ADSE_AUTH_OK;
}

adse_auth_status_t adse_auth_sign(adse_auth_signer_t *s, const void *ad, size_t ad_len, const void *payload, size_t len,
                                  uint8_t *out, size_t out_cap, size_t *out_len)
{
    uint8_t hdr[ADSE_AUTH_HDR_SIZE];
    uint64_t tag;
    int k;
    if (ad_len > ADSE_AUTH_MAX_AD || out_cap < ADSE_AUTH_OVERHEAD || len > out_cap - ADSE_AUTH_OVERHEAD)
        return ADSE_AUTH_E_SPACE;
    if (s->seq >= ADSE_AUTH_SEQ_MAX) return ADSE_AUTH_E_EXHAUSTED;
    hdr[0] = ADSE_AUTH_MAGIC;
    hdr[1] = s->key_id;
    hdr[2] = s->sender;
    put48_le(hdr + 3, s->seq + 1u);
    if (len > 0 && (const uint8_t *)payload != out + ADSE_AUTH_HDR_SIZE)
        memmove(out + ADSE_AUTH_HDR_SIZE, payload, len);
    memcpy(out, hdr, ADSE_AUTH_HDR_SIZE);
    tag = tag_of(s->key, hdr, ad, ad_len, out + ADSE_AUTH_HDR_SIZE, len);
    for (k = 0; k < 8; ++k) out[ADSE_AUTH_HDR_SIZE + len + (size_t)k] = (uint8_t)(tag >> (8 * k));
    s->seq++;
    if (out_len != NULL) *out_len = len + ADSE_AUTH_OVERHEAD;
    return ADSE_AUTH_OK;
}

adse_auth_status_t adse_auth_verifier_init(adse_auth_verifier_t *v, const uint8_t key[ADSE_AUTH_KEY_SIZE],
                                           uint8_t key_id, uint16_t known, uint64_t floor)
{
    int i;
    if (floor > ADSE_AUTH_SEQ_MAX) return ADSE_AUTH_E_ARG;
    memset(v, 0, sizeof *v);
    memcpy(v->key, key, ADSE_AUTH_KEY_SIZE);
    v->key_id = key_id;
    v->known = known;
    for (i = 0; i < ADSE_AUTH_MAX_SENDERS; ++i) {
        v->win[i].top = floor;
        v->win[i].bitmap = ~0ull; /* floor and the 63 below it: seen */
    }
    return ADSE_AUTH_OK;
}

/* Is seq new for w (above it, or inside it and not yet seen)? */
static bool fresh(const adse_auth_window_t *w, uint64_t seq)
{
    uint64_t d;
    if (seq == 0) return false;
    if (seq > w->top) return true;
    d = w->top - seq;
    return d < ADSE_AUTH_WINDOW && (w->bitmap & (1ull << d)) == 0;
}

static void accept(adse_auth_window_t *w, uint64_t seq)
{
    if (seq > w->top) {
        const uint64_t shift = seq - w->top;
        w->bitmap = shift >= ADSE_AUTH_WINDOW ? 1ull : (w->bitmap << shift) | 1ull;
        w->top = seq;
    } else {
        w->bitmap |= 1ull << (w->top - seq);
    }
}

static adse_auth_status_t check(adse_auth_verifier_t *v, const void *ad, size_t ad_len, const uint8_t *frame,
                                size_t len)
{
    const size_t n = len - ADSE_AUTH_OVERHEAD;
    const uint8_t *t = frame + ADSE_AUTH_HDR_SIZE + n;
    uint64_t want, got = 0, seq;
    int k;
    if (frame[1] != v->key_id) return ADSE_AUTH_E_KEY;
    if (frame[2] >= ADSE_AUTH_MAX_SENDERS || (v->known & (1u << frame[2])) == 0) return ADSE_AUTH_E_SENDER;
    if (ad_len > ADSE_AUTH_MAX_AD) return ADSE_AUTH_E_TAG; /* could not have been signed */
    want = tag_of(v->key, frame, ad, ad_len, frame + ADSE_AUTH_HDR_SIZE, n);
    for (k = 7; k >= 0; --k) got = (got << 8) | t[k];
    if ((want ^ got) != 0) return ADSE_AUTH_E_TAG; /* one comparison of the whole word: no early exit by byte */
    seq = get48_le(frame + 3);
    if (!fresh(&v->win[frame[2]], seq)) return ADSE_AUTH_E_REPLAY;
    accept(&v->win[frame[2]], seq);
    return ADSE_AUTH_OK;
}

adse_auth_status_t adse_auth_verify(adse_auth_verifier_t *v, const void *ad, size_t ad_len, const uint8_t *frame,
                                    size_t len, const uint8_t **payload, size_t *payload_len, uint8_t *sender)
{
    adse_auth_status_t st = ADSE_AUTH_E_UNSIGNED;
    if (frame != NULL && len >= ADSE_AUTH_OVERHEAD && frame[0] == ADSE_AUTH_MAGIC)
        st = check(v, ad, ad_len, frame, len);
    if (st != ADSE_AUTH_OK) {
        v->n_rej[-(int)st]++;
        return st;
    }
    v->n_ok++;
    if (payload != NULL) *payload = frame + ADSE_AUTH_HDR_SIZE;
    if (payload_len != NULL) *payload_len = len - ADSE_AUTH_OVERHEAD;
    if (sender != NULL) *sender = frame[2];
    return ADSE_AUTH_OK;
}

bool adse_auth_peek(const uint8_t *frame, size_t len, uint8_t *key_id, uint8_t *sender, uint64_t *seq)
{
    if (frame == NULL || len < ADSE_AUTH_OVERHEAD || frame[0] != ADSE_AUTH_MAGIC) return false;
    if (key_id != NULL) *key_id = frame[1];
    if (sender != NULL) *sender = frame[2];
    if (seq != NULL) *seq = get48_le(frame + 3);
    return true;
}
