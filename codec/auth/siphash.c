/*
 * siphash.c - SipHash-2-4 (see adse_auth.h): the reference algorithm
 * (Aumasson & Bernstein, "SipHash: a fast short-input PRF", 2012), written
 * incrementally so the envelope can hash its header, associated data and
 * payload without copying them together.
 */
#include "adse_auth.h"

#define ROTL(x, b) (uint64_t)(((x) << (b)) | ((x) >> (64 - (b))))

static uint32_t load32_le(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t load64_le(const uint8_t *p) { return (uint64_t)load32_le(p) | (uint64_t)load32_le(p + 4) << 32; }

/* SipRound (paper, section 2), on locals: on a 32-bit core the state lives in registers. */
#define SIPROUND(v0, v1, v2, v3)                                                                                       \
    do {                                                                                                               \
        (v0) += (v1);                                                                                                  \
        (v1) = ROTL((v1), 13);                                                                                         \
        (v1) ^= (v0);                                                                                                  \
        (v0) = ROTL((v0), 32);                                                                                         \
        (v2) += (v3);                                                                                                  \
        (v3) = ROTL((v3), 16);                                                                                         \
        (v3) ^= (v2);                                                                                                  \
        (v0) += (v3);                                                                                                  \
        (v3) = ROTL((v3), 21);                                                                                         \
        (v3) ^= (v0);                                                                                                  \
        (v2) += (v1);                                                                                                  \
        (v1) = ROTL((v1), 17);                                                                                         \
        (v1) ^= (v2);                                                                                                  \
        (v2) = ROTL((v2), 32);                                                                                         \
    } while (0)

/* Compression of the n_blocks 8-byte words at p: c = 2 SipRounds each. */
static void compress(adse_siphash_t *s, const uint8_t *p, size_t n_blocks)
{
    uint64_t v0 = s->v0, v1 = s->v1, v2 = s->v2, v3 = s->v3;
    size_t k;
    for (k = 0; k < n_blocks; ++k) {
        const uint64_t w = load64_le(p + 8 * k);
        v3 ^= w;
        SIPROUND(v0, v1, v2, v3);
        SIPROUND(v0, v1, v2, v3);
        v0 ^= w;
    }
    s->v0 = v0;
    s->v1 = v1;
    s->v2 = v2;
    s->v3 = v3;
}

/* One word m (the tail block, the last block). */
static void compress_word(adse_siphash_t *s, uint64_t m)
{
    uint8_t b[8];
    int k;
    for (k = 0; k < 8; ++k) b[k] = (uint8_t)(m >> (8 * k));
    compress(s, b, 1);
}

void adse_siphash_init(adse_siphash_t *s, const uint8_t key[ADSE_AUTH_KEY_SIZE])
{
    const uint64_t k0 = load64_le(key), k1 = load64_le(key + 8);
    /* "somepseudorandomlygeneratedbytes" */
    s->v0 = k0 ^ 0x736f6d6570736575ull;
    s->v1 = k1 ^ 0x646f72616e646f6dull;
    s->v2 = k0 ^ 0x6c7967656e657261ull;
    s->v3 = k1 ^ 0x7465646279746573ull;
    s->tail = 0;
    s->len = 0;
}

void adse_siphash_update(adse_siphash_t *s, const void *data, size_t len)
{
    const uint8_t *p = data;
    size_t fill = s->len & 7u;
    if (len == 0) return;
    s->len += len;
    /* complete a pending block byte by byte */
    while (fill != 0 && len > 0) {
        s->tail |= (uint64_t)*p++ << (8u * fill);
        --len;
        if (++fill == 8) {
            compress_word(s, s->tail);
            s->tail = 0;
            fill = 0;
        }
    }
    compress(s, p, len / 8);
    p += len & ~(size_t)7;
    len &= 7;
    for (fill = 0; fill < len; ++fill) s->tail |= (uint64_t)p[fill] << (8u * fill);
}

uint64_t adse_siphash_final(const adse_siphash_t *s)
{
    adse_siphash_t f = *s;
    /* last block: the length mod 256 in the top byte */
    uint64_t v0, v1, v2, v3;
    compress_word(&f, f.tail | ((uint64_t)(f.len & 0xFFu) << 56));
    /* finalisation: d = 4 SipRounds */
    v0 = f.v0;
    v1 = f.v1;
    v2 = f.v2 ^ 0xFFu;
    v3 = f.v3;
    SIPROUND(v0, v1, v2, v3);
    SIPROUND(v0, v1, v2, v3);
    SIPROUND(v0, v1, v2, v3);
    SIPROUND(v0, v1, v2, v3);
    return v0 ^ v1 ^ v2 ^ v3;
}

uint64_t adse_siphash24(const uint8_t key[ADSE_AUTH_KEY_SIZE], const void *data, size_t len)
{
    adse_siphash_t s;
    adse_siphash_init(&s, key);
    adse_siphash_update(&s, data, len);
    return adse_siphash_final(&s);
}
