/*
 * test_auth.c - SipHash-2-4 and the signing envelope (codec/auth/adse_auth.h):
 * the reference implementation's 64 published vectors, a comparison with
 * libsodium's crypto_shorthash (SipHash-2-4) on random keys and inputs, and
 * the envelope: accepted, every flipped bit rejected, replays, reordering in
 * the window, the sequence's end, unknown keys and senders.
 */
#include "adse_test.h"

#include <sodium.h>
#include <string.h>

#include "adse_auth.h"

#define N_SODIUM 20000 /* random comparisons with libsodium */

/* vectors_sip64 of the reference implementation (github.com/veorq/SipHash, vectors.h):
 * key 00 01 .. 0f, message 00 01 .. (n-1); row n is the tag's 8 bytes, little-endian. */
static const uint8_t SIP64[64][8] = {
    {0x31, 0x0e, 0x0e, 0xdd, 0x47, 0xdb, 0x6f, 0x72}, {0xfd, 0x67, 0xdc, 0x93, 0xc5, 0x39, 0xf8, 0x74},
    {0x5a, 0x4f, 0xa9, 0xd9, 0x09, 0x80, 0x6c, 0x0d}, {0x2d, 0x7e, 0xfb, 0xd7, 0x96, 0x66, 0x67, 0x85},
    {0xb7, 0x87, 0x71, 0x27, 0xe0, 0x94, 0x27, 0xcf}, {0x8d, 0xa6, 0x99, 0xcd, 0x64, 0x55, 0x76, 0x18},
    {0xce, 0xe3, 0xfe, 0x58, 0x6e, 0x46, 0xc9, 0xcb}, {0x37, 0xd1, 0x01, 0x8b, 0xf5, 0x00, 0x02, 0xab},
    {0x62, 0x24, 0x93, 0x9a, 0x79, 0xf5, 0xf5, 0x93}, {0xb0, 0xe4, 0xa9, 0x0b, 0xdf, 0x82, 0x00, 0x9e},
    {0xf3, 0xb9, 0xdd, 0x94, 0xc5, 0xbb, 0x5d, 0x7a}, {0xa7, 0xad, 0x6b, 0x22, 0x46, 0x2f, 0xb3, 0xf4},
    {0xfb, 0xe5, 0x0e, 0x86, 0xbc, 0x8f, 0x1e, 0x75}, {0x90, 0x3d, 0x84, 0xc0, 0x27, 0x56, 0xea, 0x14},
    {0xee, 0xf2, 0x7a, 0x8e, 0x90, 0xca, 0x23, 0xf7}, {0xe5, 0x45, 0xbe, 0x49, 0x61, 0xca, 0x29, 0xa1},
    {0xdb, 0x9b, 0xc2, 0x57, 0x7f, 0xcc, 0x2a, 0x3f}, {0x94, 0x47, 0xbe, 0x2c, 0xf5, 0xe9, 0x9a, 0x69},
    {0x9c, 0xd3, 0x8d, 0x96, 0xf0, 0xb3, 0xc1, 0x4b}, {0xbd, 0x61, 0x79, 0xa7, 0x1d, 0xc9, 0x6d, 0xbb},
    {0x98, 0xee, 0xa2, 0x1a, 0xf2, 0x5c, 0xd6, 0xbe}, {0xc7, 0x67, 0x3b, 0x2e, 0xb0, 0xcb, 0xf2, 0xd0},
    {0x88, 0x3e, 0xa3, 0xe3, 0x95, 0x67, 0x53, 0x93}, {0xc8, 0xce, 0x5c, 0xcd, 0x8c, 0x03, 0x0c, 0xa8},
    {0x94, 0xaf, 0x49, 0xf6, 0xc6, 0x50, 0xad, 0xb8}, {0xea, 0xb8, 0x85, 0x8a, 0xde, 0x92, 0xe1, 0xbc},
    {0xf3, 0x15, 0xbb, 0x5b, 0xb8, 0x35, 0xd8, 0x17}, {0xad, 0xcf, 0x6b, 0x07, 0x63, 0x61, 0x2e, 0x2f},
    {0xa5, 0xc9, 0x1d, 0xa7, 0xac, 0xaa, 0x4d, 0xde}, {0x71, 0x65, 0x95, 0x87, 0x66, 0x50, 0xa2, 0xa6},
    {0x28, 0xef, 0x49, 0x5c, 0x53, 0xa3, 0x87, 0xad}, {0x42, 0xc3, 0x41, 0xd8, 0xfa, 0x92, 0xd8, 0x32},
    {0xce, 0x7c, 0xf2, 0x72, 0x2f, 0x51, 0x27, 0x71}, {0xe3, 0x78, 0x59, 0xf9, 0x46, 0x23, 0xf3, 0xa7},
    {0x38, 0x12, 0x05, 0xbb, 0x1a, 0xb0, 0xe0, 0x12}, {0xae, 0x97, 0xa1, 0x0f, 0xd4, 0x34, 0xe0, 0x15},
    {0xb4, 0xa3, 0x15, 0x08, 0xbe, 0xff, 0x4d, 0x31}, {0x81, 0x39, 0x62, 0x29, 0xf0, 0x90, 0x79, 0x02},
    {0x4d, 0x0c, 0xf4, 0x9e, 0xe5, 0xd4, 0xdc, 0xca}, {0x5c, 0x73, 0x33, 0x6a, 0x76, 0xd8, 0xbf, 0x9a},
    {0xd0, 0xa7, 0x04, 0x53, 0x6b, 0xa9, 0x3e, 0x0e}, {0x92, 0x59, 0x58, 0xfc, 0xd6, 0x42, 0x0c, 0xad},
    {0xa9, 0x15, 0xc2, 0x9b, 0xc8, 0x06, 0x73, 0x18}, {0x95, 0x2b, 0x79, 0xf3, 0xbc, 0x0a, 0xa6, 0xd4},
    {0xf2, 0x1d, 0xf2, 0xe4, 0x1d, 0x45, 0x35, 0xf9}, {0x87, 0x57, 0x75, 0x19, 0x04, 0x8f, 0x53, 0xa9},
    {0x10, 0xa5, 0x6c, 0xf5, 0xdf, 0xcd, 0x9a, 0xdb}, {0xeb, 0x75, 0x09, 0x5c, 0xcd, 0x98, 0x6c, 0xd0},
    {0x51, 0xa9, 0xcb, 0x9e, 0xcb, 0xa3, 0x12, 0xe6}, {0x96, 0xaf, 0xad, 0xfc, 0x2c, 0xe6, 0x66, 0xc7},
    {0x72, 0xfe, 0x52, 0x97, 0x5a, 0x43, 0x64, 0xee}, {0x5a, 0x16, 0x45, 0xb2, 0x76, 0xd5, 0x92, 0xa1},
    {0xb2, 0x74, 0xcb, 0x8e, 0xbf, 0x87, 0x87, 0x0a}, {0x6f, 0x9b, 0xb4, 0x20, 0x3d, 0xe7, 0xb3, 0x81},
    {0xea, 0xec, 0xb2, 0xa3, 0x0b, 0x22, 0xa8, 0x7f}, {0x99, 0x24, 0xa4, 0x3c, 0xc1, 0x31, 0x57, 0x24},
    {0xbd, 0x83, 0x8d, 0x3a, 0xaf, 0xbf, 0x8d, 0xb7}, {0x0b, 0x1a, 0x2a, 0x32, 0x65, 0xd5, 0x1a, 0xea},
    {0x13, 0x50, 0x79, 0xa3, 0x23, 0x1c, 0xe6, 0x60}, {0x93, 0x2b, 0x28, 0x46, 0xe4, 0xd7, 0x06, 0x66},
    {0xe1, 0x91, 0x5f, 0x5c, 0xb1, 0xec, 0xa4, 0x6c}, {0xf3, 0x25, 0x96, 0x5c, 0xa1, 0x6d, 0x62, 0x9f},
    {0x57, 0x5f, 0xf2, 0x8e, 0x60, 0x38, 0x1b, 0xe5}, {0x72, 0x45, 0x06, 0xeb, 0x4c, 0x32, 0x8a, 0x95},
};

static void ref_key(uint8_t key[16])
{
    int k;
    for (k = 0; k < 16; ++k) key[k] = (uint8_t)k;
}

static uint64_t le64(const uint8_t *p)
{
    uint64_t v = 0;
    int k;
    for (k = 7; k >= 0; --k) v = (v << 8) | p[k];
    return v;
}

static void test_reference_vectors(void **state)
{
    uint8_t key[16], msg[64];
    int n, split, passed = 0;
    (void)state;
    ref_key(key);
    for (n = 0; n < 64; ++n) msg[n] = (uint8_t)n;
    for (n = 0; n < 64; ++n) {
        assert_true(adse_siphash24(key, msg, (size_t)n) == le64(SIP64[n]));
        /* the incremental form, split at every point */
        for (split = 0; split <= n; ++split) {
            adse_siphash_t s;
            adse_siphash_init(&s, key);
            adse_siphash_update(&s, msg, (size_t)split);
            adse_siphash_update(&s, msg + split, (size_t)(n - split));
            assert_true(adse_siphash_final(&s) == le64(SIP64[n]));
        }
        passed++;
    }
    printf("siphash: %d of 64 reference vectors passed (one call, and split at every point)\n", passed);
}

static void test_against_libsodium(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_against_libsodium", 16u);
    static uint8_t msg[1100];
    uint8_t key[crypto_shorthash_KEYBYTES], out[crypto_shorthash_BYTES];
    int i, k, n_cmp = 0;
    (void)state;
    assert_int_equal(crypto_shorthash_KEYBYTES, ADSE_AUTH_KEY_SIZE);
    assert_int_equal(crypto_shorthash_BYTES, 8);
    assert_true(sodium_init() >= 0);
    for (i = 0; i < N_SODIUM; ++i) {
        /* lengths: every one up to 80, then up to 1100 (the envelope's message sizes) */
        const size_t len = i < 81 ? (size_t)i : (size_t)(adse_test_rng_u64(&rng) % sizeof msg);
        adse_siphash_t s;
        size_t at = 0;
        for (k = 0; k < 16; ++k) key[k] = (uint8_t)adse_test_rng_u64(&rng);
        for (k = 0; k < (int)len; ++k) msg[k] = (uint8_t)adse_test_rng_u64(&rng);
        assert_int_equal(crypto_shorthash(out, msg, len, key), 0);
        assert_true(adse_siphash24(key, msg, len) == le64(out));
        /* random chunks */
        adse_siphash_init(&s, key);
        while (at < len) {
            const size_t c = (size_t)(adse_test_rng_u64(&rng) % 20u);
            const size_t take = c < len - at ? c : len - at;
            adse_siphash_update(&s, msg + at, take);
            at += take;
        }
        assert_true(adse_siphash_final(&s) == le64(out));
        n_cmp += 2;
    }
    printf("siphash: %d comparisons with libsodium crypto_shorthash agree (%d inputs, one call and chunked)\n", n_cmp,
           N_SODIUM);
}

/* ---------------------------------------------------------------- envelope */
static const uint8_t KEY[16] = {0x4b, 0x1e, 0x9c, 0x02, 0x77, 0xd0, 0x3a, 0xe5,
                                0x18, 0x6f, 0xc4, 0x91, 0x2d, 0xb8, 0x55, 0x0a};
static const char AD[] = "ADSE_IN_3";
#define WORLD 8u

static size_t sign_one(adse_auth_signer_t *s, const uint8_t *payload, size_t n, uint8_t *out, size_t cap)
{
    size_t len = 0;
    assert_int_equal(adse_auth_sign(s, AD, sizeof AD - 1, payload, n, out, cap, &len), ADSE_AUTH_OK);
    assert_int_equal(len, n + ADSE_AUTH_OVERHEAD);
    return len;
}

static adse_auth_status_t verify(adse_auth_verifier_t *v, const uint8_t *f, size_t len)
{
    return adse_auth_verify(v, AD, sizeof AD - 1, f, len, NULL, NULL, NULL);
}

static void test_good_frame_accepted(void **state)
{
    adse_auth_signer_t s;
    adse_auth_verifier_t v;
    uint8_t p[64], f[128], sender = 0, kid = 0;
    const uint8_t *got;
    size_t len, glen = 0;
    uint64_t seq = 0;
    int k;
    (void)state;
    for (k = 0; k < 64; ++k) p[k] = (uint8_t)(3 * k + 1);
    assert_int_equal(adse_auth_signer_init(&s, KEY, 7, WORLD, 0), ADSE_AUTH_OK);
    assert_int_equal(adse_auth_verifier_init(&v, KEY, 7, 1u << WORLD, 0), ADSE_AUTH_OK);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_int_equal(ADSE_AUTH_OVERHEAD, 17);
    assert_int_equal(f[0], ADSE_AUTH_MAGIC);
    assert_true(adse_auth_peek(f, len, &kid, &sender, &seq));
    assert_int_equal(kid, 7);
    assert_int_equal(sender, WORLD);
    assert_true(seq == 1);
    assert_int_equal(adse_auth_verify(&v, AD, sizeof AD - 1, f, len, &got, &glen, &sender), ADSE_AUTH_OK);
    assert_ptr_equal(got, f + ADSE_AUTH_HDR_SIZE);
    assert_int_equal(glen, sizeof p);
    assert_memory_equal(got, p, sizeof p);
    assert_int_equal(sender, WORLD);
    assert_true(v.n_ok == 1);
    /* the tag is SipHash-2-4 over header | ad_len | ad | payload, stored little-endian */
    {
        uint8_t m[9 + 1 + sizeof AD - 1 + 64];
        memcpy(m, f, 9);
        m[9] = (uint8_t)(sizeof AD - 1);
        memcpy(m + 10, AD, sizeof AD - 1);
        memcpy(m + 10 + sizeof AD - 1, p, 64);
        assert_true(adse_siphash24(KEY, m, sizeof m) == le64(f + 9 + 64));
    }
    /* an empty payload is a frame too; in place: payload already at out + 9 */
    len = sign_one(&s, NULL, 0, f, sizeof f);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_OK);
    memcpy(f + ADSE_AUTH_HDR_SIZE, p, sizeof p);
    len = sign_one(&s, f + ADSE_AUTH_HDR_SIZE, sizeof p, f, sizeof f);
    assert_int_equal(adse_auth_verify(&v, AD, sizeof AD - 1, f, len, &got, &glen, NULL), ADSE_AUTH_OK);
    assert_memory_equal(got, p, sizeof p);
}

static void test_every_flipped_bit_rejected(void **state)
{
    adse_auth_signer_t s;
    adse_auth_verifier_t v;
    adse_auth_window_t before[ADSE_AUTH_MAX_SENDERS];
    uint8_t p[64], f[128], g[128];
    size_t len, bit;
    int n_by[ADSE_AUTH_N_STATUS] = {0};
    (void)state;
    memset(p, 0x5C, sizeof p);
    adse_auth_signer_init(&s, KEY, 0, 2, 0);
    adse_auth_verifier_init(&v, KEY, 0, 0x3Fu, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    memcpy(before, v.win, sizeof before);
    for (bit = 0; bit < 8 * len; ++bit) {
        adse_auth_status_t st;
        memcpy(g, f, len);
        g[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        st = verify(&v, g, len);
        assert_true(st < 0);
        n_by[-(int)st]++;
        assert_memory_equal(v.win, before, sizeof before); /* a rejected frame moves no window */
    }
    /* magic: unsigned; key id: unknown key; sender: unknown (or, for 0..5, a bad tag); the rest: bad tag */
    assert_int_equal(n_by[-ADSE_AUTH_E_UNSIGNED], 8);
    assert_int_equal(n_by[-ADSE_AUTH_E_KEY], 8);
    assert_int_equal(n_by[-ADSE_AUTH_E_SENDER] + n_by[-ADSE_AUTH_E_TAG], (int)(8 * len) - 16);
    assert_true(n_by[-ADSE_AUTH_E_SENDER] >= 5);
    assert_true(v.n_rej[-ADSE_AUTH_E_TAG] == (uint64_t)n_by[-ADSE_AUTH_E_TAG]);
    /* the wrong associated data (another channel), a frame cut short by one byte or grown by one */
    {
        assert_int_equal(adse_auth_verify(&v, "ADSE_IN_4", 9, f, len, NULL, NULL, NULL), ADSE_AUTH_E_TAG);
        assert_int_equal(adse_auth_verify(&v, NULL, 0, f, len, NULL, NULL, NULL), ADSE_AUTH_E_TAG);
        assert_int_equal(verify(&v, f, len - 1), ADSE_AUTH_E_TAG);
        f[len] = 0;
        assert_int_equal(verify(&v, f, len + 1), ADSE_AUTH_E_TAG);
        assert_int_equal(verify(&v, f, ADSE_AUTH_OVERHEAD - 1), ADSE_AUTH_E_UNSIGNED);
        assert_int_equal(verify(&v, NULL, 0), ADSE_AUTH_E_UNSIGNED);
    }
    printf("envelope: %d flipped bits of a %zu-byte frame: unsigned %d, unknown-key %d, unknown-sender %d, "
           "bad-tag %d\n",
           (int)(8 * len), len, n_by[1], n_by[2], n_by[3], n_by[4]);
    /* the genuine frame still goes through after all of them */
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_OK);
}

static void test_replay_rejected(void **state)
{
    adse_auth_signer_t s;
    adse_auth_verifier_t v;
    uint8_t p[8] = {1, 2, 3, 4, 5, 6, 7, 8}, f[64];
    size_t len;
    (void)state;
    adse_auth_signer_init(&s, KEY, 0, 1, 0);
    adse_auth_verifier_init(&v, KEY, 0, 0x2u, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_REPLAY);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_REPLAY);
    assert_true(v.n_rej[-ADSE_AUTH_E_REPLAY] == 2 && v.n_ok == 1);
}

static void test_reordering_within_the_window(void **state)
{
    enum { N = 80 };
    static uint8_t f[N][40];
    adse_auth_signer_t s;
    adse_auth_verifier_t v;
    uint8_t p[16];
    size_t len = 0;
    int i;
    (void)state;
    memset(p, 0x33, sizeof p);
    adse_auth_signer_init(&s, KEY, 0, 0, 0);
    adse_auth_verifier_init(&v, KEY, 0, 0x1u, 0);
    for (i = 0; i < N; ++i) len = sign_one(&s, p, sizeof p, f[i], sizeof f[i]);
    /* frames 2..70 first, then 1 (seq 2, 69 below the top: outside the window), then ... */
    for (i = 2; i <= 70; ++i) assert_int_equal(verify(&v, f[i], len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f[1], len), ADSE_AUTH_E_REPLAY); /* seq 2: 69 behind seq 71 */
    assert_int_equal(verify(&v, f[0], len), ADSE_AUTH_E_REPLAY);
    /* swapped pairs ahead: 72 before 71, 75 before 73 before 74 */
    assert_int_equal(verify(&v, f[72], len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f[71], len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f[75], len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f[73], len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f[74], len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f[73], len), ADSE_AUTH_E_REPLAY);
    /* the oldest one still inside: seq 76 is the top, seq 13 is 63 below it */
    assert_int_equal(verify(&v, f[12], len), ADSE_AUTH_E_REPLAY); /* seen */
    /* a jump of more than the window clears it: everything behind is old */
    assert_int_equal(verify(&v, f[79], len), ADSE_AUTH_OK); /* seq 80 */
    assert_int_equal(verify(&v, f[76], len), ADSE_AUTH_OK); /* seq 77, not seen yet: 3 behind */
    assert_int_equal(verify(&v, f[76], len), ADSE_AUTH_E_REPLAY);
    assert_true(v.win[0].top == 80);
}

static void test_sequence_end_and_floor(void **state)
{
    adse_auth_signer_t s;
    adse_auth_verifier_t v;
    uint8_t p[4] = {9, 9, 9, 9}, f[64], g[64];
    size_t len, len2 = 0;
    uint64_t seq = 0;
    (void)state;
    assert_int_equal(adse_auth_signer_init(&s, KEY, 0, 3, ADSE_AUTH_SEQ_MAX + 1), ADSE_AUTH_E_ARG);
    assert_int_equal(adse_auth_signer_init(&s, KEY, 0, ADSE_AUTH_MAX_SENDERS, 0), ADSE_AUTH_E_ARG);
    adse_auth_signer_init(&s, KEY, 0, 3, ADSE_AUTH_SEQ_MAX - 1);
    adse_auth_verifier_init(&v, KEY, 0, 0x8u, ADSE_AUTH_SEQ_MAX - 10);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_true(adse_auth_peek(f, len, NULL, NULL, &seq) && seq == ADSE_AUTH_SEQ_MAX);
    /* the last sequence is used: no wrap to 0 or 1, nothing written, the signer unchanged */
    memset(g, 0xEE, sizeof g);
    assert_int_equal(adse_auth_sign(&s, NULL, 0, p, sizeof p, g, sizeof g, &len2), ADSE_AUTH_E_EXHAUSTED);
    assert_true(g[0] == 0xEE && len2 == 0 && s.seq == ADSE_AUTH_SEQ_MAX);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_OK);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_REPLAY);
    /* a signer restarted from 0 (its frames 1, 2, ...) is old news for this verifier */
    adse_auth_signer_init(&s, KEY, 0, 3, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_REPLAY);
    /* the floor: sequences <= floor are seen, floor + 1 is new */
    adse_auth_verifier_init(&v, KEY, 0, 0x8u, 1000);
    adse_auth_signer_init(&s, KEY, 0, 3, 999);
    len = sign_one(&s, p, sizeof p, f, sizeof f); /* seq 1000 */
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_REPLAY);
    len = sign_one(&s, p, sizeof p, f, sizeof f); /* seq 1001 */
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_OK);
    /* sequence 0 is never valid, even with a correct tag */
    adse_auth_verifier_init(&v, KEY, 0, 0x8u, 0);
    adse_auth_signer_init(&s, KEY, 0, 3, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    memset(f + 3, 0, 6); /* a signer never writes sequence 0 */
    {
        /* re-tag the zero-sequence frame by hand */
        uint8_t m[9 + 1 + sizeof AD - 1 + 4];
        uint64_t t;
        int k;
        memcpy(m, f, 9);
        m[9] = (uint8_t)(sizeof AD - 1);
        memcpy(m + 10, AD, sizeof AD - 1);
        memcpy(m + 10 + sizeof AD - 1, p, 4);
        t = adse_siphash24(KEY, m, sizeof m);
        for (k = 0; k < 8; ++k) f[9 + 4 + k] = (uint8_t)(t >> (8 * k));
    }
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_REPLAY);
}

static void test_unknown_key_and_sender(void **state)
{
    adse_auth_signer_t s;
    adse_auth_verifier_t v;
    uint8_t p[20], f[64], other[16];
    size_t len;
    (void)state;
    memset(p, 1, sizeof p);
    memcpy(other, KEY, 16);
    other[15] ^= 0x80;
    adse_auth_verifier_init(&v, KEY, 2, 0x00FFu, 0);
    /* another key id */
    adse_auth_signer_init(&s, KEY, 3, 1, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_KEY);
    /* the right key id, another key (a valid-in-every-field forgery) */
    adse_auth_signer_init(&s, other, 2, 1, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_TAG);
    /* a sender it does not know (8 .. 15 here) */
    adse_auth_signer_init(&s, KEY, 2, 8, 0);
    len = sign_one(&s, p, sizeof p, f, sizeof f);
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_SENDER);
    f[2] = 200; /* beyond ADSE_AUTH_MAX_SENDERS */
    assert_int_equal(verify(&v, f, len), ADSE_AUTH_E_SENDER);
    assert_true(v.n_rej[-ADSE_AUTH_E_KEY] == 1 && v.n_rej[-ADSE_AUTH_E_TAG] == 1 && v.n_rej[-ADSE_AUTH_E_SENDER] == 2);
    assert_string_equal(adse_auth_status_str(ADSE_AUTH_E_TAG), "bad-tag");
    assert_string_equal(adse_auth_status_str(ADSE_AUTH_E_REPLAY), "replayed");
}

static void test_sign_refuses_small_buffers(void **state)
{
    adse_auth_signer_t s;
    uint8_t p[32], f[64];
    size_t len = 99;
    (void)state;
    memset(p, 2, sizeof p);
    memset(f, 0xEE, sizeof f);
    adse_auth_signer_init(&s, KEY, 0, 0, 0);
    assert_int_equal(adse_auth_sign(&s, NULL, 0, p, sizeof p, f, sizeof p + ADSE_AUTH_OVERHEAD - 1, &len),
                     ADSE_AUTH_E_SPACE);
    assert_int_equal(adse_auth_sign(&s, NULL, 0, p, sizeof p, f, 3, &len), ADSE_AUTH_E_SPACE);
    assert_int_equal(adse_auth_sign(&s, p, ADSE_AUTH_MAX_AD + 1, p, 1, f, sizeof f, &len), ADSE_AUTH_E_SPACE);
    assert_true(f[0] == 0xEE && len == 99 && s.seq == 0);
    assert_int_equal(adse_auth_sign(&s, NULL, 0, p, sizeof p, f, sizeof p + ADSE_AUTH_OVERHEAD, &len), ADSE_AUTH_OK);
    assert_int_equal(len, sizeof f - 15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_vectors),
        cmocka_unit_test(test_against_libsodium),
        cmocka_unit_test(test_good_frame_accepted),
        cmocka_unit_test(test_every_flipped_bit_rejected),
        cmocka_unit_test(test_replay_rejected),
        cmocka_unit_test(test_reordering_within_the_window),
        cmocka_unit_test(test_sequence_end_and_floor),
        cmocka_unit_test(test_unknown_key_and_sender),
        cmocka_unit_test(test_sign_refuses_small_buffers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
