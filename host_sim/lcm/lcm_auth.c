/*
 * lcm_auth.c - signed LCM packets (see lcm_auth.h).
 */
#include "lcm_auth.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "node.h"

#define MAVLINK_EPOCH_S 1420070400LL /* 2015-01-01T00:00:00Z */
#define FLOOR_10US (60LL * 100000LL) /* one minute */

static int hexval(int c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* 16 raw bytes, or 32 hex digits with an optional trailing newline: 0, else -1. */
static int parse_key(const uint8_t *b, size_t n, uint8_t key[ADSE_AUTH_KEY_SIZE])
{
    size_t k;
    if (n == ADSE_AUTH_KEY_SIZE) {
        memcpy(key, b, ADSE_AUTH_KEY_SIZE);
        return 0;
    }
    if (n == 33 && b[32] == '\n') n = 32;
    if (n != 32) return -1;
    for (k = 0; k < 16; ++k) {
        const int hi = hexval(b[2 * k]), lo = hexval(b[2 * k + 1]);
        if (hi < 0 || lo < 0) return -1;
        key[k] = (uint8_t)(hi * 16 + lo);
    }
    return 0;
}

int hs_key_load(const char *path, uint8_t key[ADSE_AUTH_KEY_SIZE], char *err, size_t errlen)
{
    uint8_t b[40];
    struct stat st;
    ssize_t n;
    const int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NOCTTY);
    if (fd < 0) {
        snprintf(err, errlen, "--key-file '%s': cannot open it (%s)", path, strerror(errno));
        return -1;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "--key-file '%s': not a regular file", path);
        close(fd);
        return -1;
    }
    if ((st.st_mode & 077) != 0) {
        snprintf(err, errlen, "--key-file '%s': mode %04o lets others read it; expected 0600 or 0400 (chmod 600 '%s')",
                 path, (unsigned)(st.st_mode & 07777), path);
        close(fd);
        return -1;
    }
    n = read(fd, b, sizeof b);
    close(fd);
    if (n < 0 || parse_key(b, (size_t)n, key) != 0) {
        snprintf(err, errlen,
                 "--key-file '%s': %lld byte(s); expected the 128-bit key as 16 raw bytes or 32 hex digits "
                 "(e.g. head -c 16 /dev/urandom > FILE)",
                 path, (long long)n);
        return -1;
    }
    return 0;
}

static uint64_t now_10us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    if (ts.tv_sec < MAVLINK_EPOCH_S) return 0;
    return (uint64_t)(ts.tv_sec - MAVLINK_EPOCH_S) * 100000u + (uint64_t)ts.tv_nsec / 10000u;
}

static void init(hs_auth_t *a, const uint8_t *key, int self, uint16_t known, uint64_t floor)
{
    static const char ID[] = "adse key id";
    memset(a, 0, sizeof *a);
    if (key == NULL) return;
    a->on = true;
    a->key_id = (uint8_t)adse_siphash24(key, ID, sizeof ID - 1);
    (void)adse_auth_signer_init(&a->signer, key, a->key_id, (uint8_t)self, now_10us());
    (void)adse_auth_verifier_init(&a->ver, key, a->key_id, known, floor);
}

void hs_auth_init(hs_auth_t *a, const uint8_t *key, int self, uint16_t known)
{
    const uint64_t t = now_10us();
    init(a, key, self, known, t > (uint64_t)FLOOR_10US ? t - (uint64_t)FLOOR_10US : 0);
}

void hs_auth_init_offline(hs_auth_t *a, const uint8_t *key, uint16_t known) { init(a, key, HS_AUTH_WORLD, known, 0); }

int hs_auth_seal(hs_auth_t *a, const char *ch, const void *payload, int len, uint8_t *out, size_t cap,
                 const void **packet)
{
    size_t n = 0;
    if (len <= 0) return -1;
    if (!a->on) {
        *packet = payload;
        return len;
    }
    if (adse_auth_sign(&a->signer, ch, strlen(ch), payload, (size_t)len, out, cap, &n) != ADSE_AUTH_OK) return -1;
    *packet = out;
    return (int)n;
}

int hs_auth_open(hs_auth_t *a, const char *ch, const void *data, size_t len, const void **payload, size_t *plen,
                 int *sender)
{
    const uint8_t *p = NULL;
    uint8_t who = 0;
    if (sender != NULL) *sender = -1;
    if (!a->on) {
        *payload = data;
        *plen = len;
        return 0;
    }
    switch (adse_auth_verify(&a->ver, ch, strlen(ch), data, len, &p, plen, &who)) {
    case ADSE_AUTH_OK: break;
    case ADSE_AUTH_E_UNSIGNED: return HS_REJ_UNSIGNED;
    case ADSE_AUTH_E_KEY: return HS_REJ_UNKNOWN_KEY;
    case ADSE_AUTH_E_SENDER: return HS_REJ_UNKNOWN_SENDER;
    case ADSE_AUTH_E_REPLAY: return HS_REJ_REPLAYED;
    default: return HS_REJ_BAD_TAG;
    }
    *payload = p;
    if (sender != NULL) *sender = who;
    return 0;
}
