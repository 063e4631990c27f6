/*
 * siphash.c - SipHash-2-4 (see adse_auth.h): the reference algorithm
 * (Aumasson & Bernstein, "SipHash: a fast short-input PRF", 2012), written
 * incrementally so the envelope can hash its header, associated data and
 * payload without copying them together.
 */
#include "adse_auth.h"

#define ROTL(x, b) (uint64_t)(((x) << (b)) | ((x) >> (64 - (b))))

static uint64_t load64_le(const uint8_t *p)
{
    uint64_t v = 0;
    int k;
    for (k = 7; k >= 0; --k) v = (v << 8) | p[k];
    return v;
}

/* SipRound (paper, section 2) */
static void sipround(uint64_t *v0, uint64_t *v1, uint64_t *v2, uint64_t *v3)
{
    *v0 += *v1;
    *v1 = ROTL(*v1, 13);
    *v1 ^= *v0;
    *v0 = ROTL(*v0, 32);
    *v2 += *v3;
    *v3 = ROTL(*v3, 16);
    *v3 ^= *v2;
    *v0 += *v3;
    *v3 = ROTL(*v3, 21);
    *v3 ^= *v0;
    *v2 += *v1;
    *v1 = ROTL(*v1, 17);
    *v1 ^= *v2;
    *v2 = ROTL(*v2, 32);
}

/* Compression: c = 2 SipRounds per message word. */
static void compress(adse_siphash_t *s, uint64_t m)
{
    s->v3 ^= m;
    sipround(&s->v0, &s->v1, &s->v2, &s->v3);
    sipround(&s->v0, &s->v1, &s->v2, &s->v3);
    s->v0 ^= m;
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
    s->len += len;
    /* complete a pending block byte by byte */
    while (fill != 0 && len > 0) {
        s->tail |= (uint64_t)*p++ << (8u * fill);
        --len;
        if (++fill == 8) {
            compress(s, s->tail);
            s->tail = 0;
            fill = 0;
        }
    }
    for (; len >= 8; len -= 8, p += 8) compress(s, load64_le(p));
    for (fill = 0; fill < len; ++fill) s->tail |= (uint64_t)p[fill] << (8u * fill);
}

uint64_t adse_siphash_final(const adse_siphash_t *s)
{
    adse_siphash_t f = *s;
    /* last block: the length mod 256 in the top byte */
    compress(&f, f.tail | ((uint64_t)(f.len & 0xFFu) << 56));
    /* finalisation: d = 4 SipRounds */
    f.v2 ^= 0xFFu;
    sipround(&f.v0, &f.v1, &f.v2, &f.v3);
    sipround(&f.v0, &f.v1, &f.v2, &f.v3);
    sipround(&f.v0, &f.v1, &f.v2, &f.v3);
    sipround(&f.v0, &f.v1, &f.v2, &f.v3);
    return f.v0 ^ f.v1 ^ f.v2 ^ f.v3;
}

uint64_t adse_siphash24(const uint8_t key[ADSE_AUTH_KEY_SIZE], const void *data, size_t len)
{
    adse_siphash_t s;
    adse_siphash_init(&s, key);
    adse_siphash_update(&s, data, len);
    return adse_siphash_final(&s);
}
