/*
 * adse_auth.h - message authentication in the spirit of MAVLink 2 signing:
 * SipHash-2-4 (Aumasson & Bernstein 2012, 64-bit tag) and a signing envelope
 * around arbitrary payload bytes, with a per-sender replay window.
 *
 * Envelope (little-endian, ADSE_AUTH_OVERHEAD = 17 bytes around the payload):
 *
 *   offset  size  field
 *   0       1     magic ADSE_AUTH_MAGIC (envelope version 1)
 *   1       1     key id (which team key signed it)
 *   2       1     sender (link) id, < ADSE_AUTH_MAX_SENDERS
 *   3       6     sequence, 1 .. ADSE_AUTH_SEQ_MAX, strictly increasing per sender
 *   9       n     payload (opaque bytes; the envelope never looks inside)
 *   9+n     8     tag = SipHash-2-4(key, bytes 0..8 | ad_len (1 byte) | ad | payload)
 *
 * `ad` is associated data the tag covers but the frame does not carry (the
 * host puts the LCM channel name there, so a frame moved to another channel
 * fails the tag). MAVLink 2 signs with the first 48 bits of SHA-256 over
 * key | header | payload | CRC | link id | timestamp; this is the same
 * construction with SipHash-2-4, a keyed PRF whose 64-bit output is the MAC
 * (its designers' intended use for short inputs), and a key id byte.
 *
 * Replay window (choice): a 64-frame sliding bitmap per sender, as IPsec ESP
 * (RFC 4303 3.4.3) and DTLS (RFC 6347 4.1.2.6) do: a sequence above the
 * highest accepted one is new; one within the 64 below it is accepted once
 * (reordering on a radio or a UDP socket), a second time is a replay; older
 * ones are replays. The window moves only after the tag verified, so a
 * forgery cannot move it. A verifier starts with every sequence <= `floor`
 * already seen (MAVLink 2 starts links from a timestamp for the same reason:
 * frames recorded earlier do not replay into a new session).
 * Wrap: never. Sequence 0 is not valid; a signer whose sequence reached
 * ADSE_AUTH_SEQ_MAX refuses to sign (ADSE_AUTH_E_EXHAUSTED): a new key is
 * needed (2^48 frames: 17,800 years at 500 Hz).
 *
 * C99, no allocation, no globals, no I/O; reentrant on distinct states.
 * Cost (x86-64 and Cortex-M4F figures: make firmware-report): one SipHash
 * compression per 8 bytes, i.e. sign and verify each hash 9 + 1 + ad_len + n
 * bytes once. Verifying does not copy: *payload points into the frame.
 */
#ifndef ADSE_AUTH_H
#define ADSE_AUTH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define ADSE_AUTH_KEY_SIZE 16u
#define ADSE_AUTH_TAG_SIZE 8u
#define ADSE_AUTH_HDR_SIZE 9u
#define ADSE_AUTH_OVERHEAD (ADSE_AUTH_HDR_SIZE + ADSE_AUTH_TAG_SIZE) /* 17 bytes */
#define ADSE_AUTH_MAGIC 0xADu
#define ADSE_AUTH_SEQ_MAX 0xFFFFFFFFFFFFull /* 2^48 - 1 */
#define ADSE_AUTH_MAX_SENDERS 16
#define ADSE_AUTH_WINDOW 64
#define ADSE_AUTH_MAX_AD 255u

typedef enum {
    ADSE_AUTH_OK = 0,
    ADSE_AUTH_E_UNSIGNED = -1,  /* shorter than an envelope, or not its magic */
    ADSE_AUTH_E_KEY = -2,       /* signed with another key id */
    ADSE_AUTH_E_SENDER = -3,    /* a sender id this verifier does not know */
    ADSE_AUTH_E_TAG = -4,       /* the tag does not match (forged, tampered, wrong key, wrong ad) */
    ADSE_AUTH_E_REPLAY = -5,    /* a sequence already accepted, older than the window, or 0 */
    ADSE_AUTH_E_SPACE = -6,     /* sign: the output buffer is too small, or ad_len > ADSE_AUTH_MAX_AD */
    ADSE_AUTH_E_EXHAUSTED = -7, /* sign: the sequence reached ADSE_AUTH_SEQ_MAX; a new key is needed */
    ADSE_AUTH_E_ARG = -8        /* init: sender id or key id out of range */
} adse_auth_status_t;
#define ADSE_AUTH_N_STATUS 9 /* counters: index -status */

/* "ok", "unsigned", "unknown-key", "unknown-sender", "bad-tag", "replayed", ... */
const char *adse_auth_status_str(adse_auth_status_t s);

/* ---------------------------------------------------------------- SipHash-2-4 */
typedef struct {
    uint64_t v0, v1, v2, v3;
    uint64_t tail; /* the bytes of an incomplete 8-byte block, little-endian */
    size_t len;    /* bytes hashed so far */
} adse_siphash_t;

void adse_siphash_init(adse_siphash_t *s, const uint8_t key[ADSE_AUTH_KEY_SIZE]);
void adse_siphash_update(adse_siphash_t *s, const void *data, size_t len);
/* The 64-bit result (s is not changed; the reference writes it little-endian). */
uint64_t adse_siphash_final(const adse_siphash_t *s);
/* One call: SipHash-2-4(key, data[0..len)). */
uint64_t adse_siphash24(const uint8_t key[ADSE_AUTH_KEY_SIZE], const void *data, size_t len);

/* ---------------------------------------------------------------- envelope */
typedef struct {
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    uint8_t key_id;
    uint8_t sender;
    uint64_t seq; /* the last sequence used (the next frame gets seq + 1) */
} adse_auth_signer_t;

/* seq0: the last sequence "used" (0 for a fresh key; a timestamp for a session, see above). */
adse_auth_status_t adse_auth_signer_init(adse_auth_signer_t *s, const uint8_t key[ADSE_AUTH_KEY_SIZE], uint8_t key_id,
                                         uint8_t sender, uint64_t seq0);

/*
 * Wrap payload[0..len) into out[0..len + ADSE_AUTH_OVERHEAD) (*out_len).
 * payload may be out + ADSE_AUTH_HDR_SIZE (encode in place) and must not
 * overlap out otherwise. On an error nothing is written and s is unchanged.
 */
adse_auth_status_t adse_auth_sign(adse_auth_signer_t *s, const void *ad, size_t ad_len, const void *payload, size_t len,
                                  uint8_t *out, size_t out_cap, size_t *out_len);

typedef struct {
    uint64_t top;    /* highest accepted sequence */
    uint64_t bitmap; /* bit k: sequence top - k accepted (bit 0: top) */
} adse_auth_window_t;

typedef struct {
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    uint8_t key_id;
    uint16_t known; /* bit i: sender i is known */
    adse_auth_window_t win[ADSE_AUTH_MAX_SENDERS];
    uint64_t n_ok;
    uint64_t n_rej[ADSE_AUTH_N_STATUS]; /* by -status */
} adse_auth_verifier_t;

/* known: bit i set = frames from sender i are accepted; every sequence <= floor counts as seen. */
adse_auth_status_t adse_auth_verifier_init(adse_auth_verifier_t *v, const uint8_t key[ADSE_AUTH_KEY_SIZE],
                                           uint8_t key_id, uint16_t known, uint64_t floor);

/*
 * Check frame[0..len) with ad; on ADSE_AUTH_OK *payload / *payload_len is
 * the payload inside the frame, *sender its sender (any output may be NULL)
 * and the sender's window has moved. Otherwise the status (counted in
 * v->n_rej) and v's windows unchanged.
 */
adse_auth_status_t adse_auth_verify(adse_auth_verifier_t *v, const void *ad, size_t ad_len, const uint8_t *frame,
                                    size_t len, const uint8_t **payload, size_t *payload_len, uint8_t *sender);

/* The envelope's fields without any check (for tools; 0 if frame is not long enough to hold them). */
bool adse_auth_peek(const uint8_t *frame, size_t len, uint8_t *key_id, uint8_t *sender, uint64_t *seq);

#endif /* ADSE_AUTH_H */
