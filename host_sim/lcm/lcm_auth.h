/*
 * lcm_auth.h - signed LCM packets (codec/auth/adse_auth.h on the transport):
 * the team key from a file, and per process one signer and one verifier.
 *
 * With a key (host_sim run --key-file, adse_agent --key-file, adse_replay
 * --key-file) every packet between the world and its agents is an envelope
 * of adse_auth.h around the LCM encoding, its tag covering the channel name
 * (a frame republished on another channel fails), and every packet received
 * is verified before it is decoded: unsigned, bad-tag, replayed,
 * unknown-sender and unknown-key ones are rejected and counted (HS_REJ_*).
 * Sender ids: agent i is i, the world is HS_AUTH_WORLD. The key id is the
 * low byte of SipHash-2-4(key, "adse key id"), so agents started with
 * another key file are counted as unknown-key, not as forgeries. Sequences
 * start at the wall-clock time in 10 us units since 2015-01-01 (MAVLink 2's
 * timestamp) and count up by one per packet; a verifier takes only
 * sequences above one minute before its own start (so packets recorded in
 * an earlier run do not replay into this one; hosts' clocks within a minute).
 * Without a key: unsigned LCM as before (a warning says so).
 */
#ifndef HS_LCM_AUTH_H
#define HS_LCM_AUTH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adse/config.h"
#include "adse_auth.h"

#define HS_AUTH_WORLD ADSE_MAX_AGENTS /* the world's sender id */
#if HS_AUTH_WORLD >= ADSE_AUTH_MAX_SENDERS
#error                                                                                                                 \
    "the LCM transport signs with one envelope sender id per agent and the world: ADSE_MAX_AGENTS must stay below ADSE_AUTH_MAX_SENDERS (16)"
#endif

typedef struct {
    bool on; /* false: packets go and come unsigned */
    uint8_t key_id;
    adse_auth_signer_t signer;
    adse_auth_verifier_t ver;
} hs_auth_t;

/*
 * The key in path: exactly 16 bytes, or 32 hex digits (and an optional
 * newline); the file must be a regular file readable only by its owner.
 * -1 with a message naming the file and what was expected.
 */
int hs_key_load(const char *path, uint8_t key[ADSE_AUTH_KEY_SIZE], char *err, size_t errlen);

/* key NULL: off. self: this process's sender id; known: the senders it accepts (bit i). */
void hs_auth_init(hs_auth_t *a, const uint8_t *key, int self, uint16_t known);
/* The same with a floor of 0 (replaying a log offline: every sequence in it is new once). */
void hs_auth_init_offline(hs_auth_t *a, const uint8_t *key, uint16_t known);

/* The packet to publish on ch: payload itself when off, else sealed into out[0..cap). Length, -1 on failure. */
int hs_auth_seal(hs_auth_t *a, const char *ch, const void *payload, int len, uint8_t *out, size_t cap,
                 const void **packet);

/*
 * A packet received on ch: 0 and *payload / *plen the LCM bytes inside (the
 * packet itself when off), or the HS_REJ_* reason (node.h) it is rejected for.
 * sender (may be NULL): the envelope's sender, -1 when off.
 */
int hs_auth_open(hs_auth_t *a, const char *ch, const void *data, size_t len, const void **payload, size_t *plen,
                 int *sender);

#endif /* HS_LCM_AUTH_H */
