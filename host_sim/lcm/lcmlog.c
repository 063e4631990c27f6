/*
 * lcmlog.c - LCM event log files: a bounded reader and a writer with an
 * integrity record (see lcmlog.h).
 */
#include "lcmlog.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "agents.h"

/* HS_LCMLOG_DIGEST_MAGIC without its NUL */
static const uint8_t magic[8] = {'A', 'D', 'S', 'E', 'L', 'O', 'G', '1'};

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

static uint64_t get64(const uint8_t *p) { return (uint64_t)get32(p) << 32 | get32(p + 4); }

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void put64(uint8_t *p, uint64_t v)
{
    put32(p, (uint32_t)(v >> 32));
    put32(p + 4, (uint32_t)v);
}

/* ------------------------------------------------------------------------------------------------ reader */

int hs_lcmlog_open(hs_lcmlog_reader_t *r, const char *path, bool require_digest, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        memset(r, 0, sizeof *r);
        snprintf(err, errlen, "%s: cannot open it (%s)", path, strerror(errno));
        return -1;
    }
    return hs_lcmlog_open_stream(r, f, path, require_digest, err, errlen);
}

int hs_lcmlog_open_stream(hs_lcmlog_reader_t *r, FILE *f, const char *name, bool require_digest, char *err,
                          size_t errlen)
{
    memset(r, 0, sizeof *r);
    snprintf(r->path, sizeof r->path, "%s", name);
    r->require_digest = require_digest;
    r->digest = HS_FNV1A_START;
    r->f = f;
    (void)err;
    (void)errlen;
    return 0;
}

/* Room for n data bytes (n <= HS_LCMLOG_DATA_MAX, checked by the caller): the buffer grows to the largest event. */
static int reserve(hs_lcmlog_reader_t *r, uint32_t n)
{
    uint8_t *b;
    if (n <= r->cap) return 0;
    b = realloc(r->buf, n);
    if (b == NULL) return -1;
    r->buf = b;
    r->cap = n;
    return 0;
}

void hs_lcmlog_close(hs_lcmlog_reader_t *r)
{
    if (r->f != NULL) fclose(r->f);
    free(r->buf);
    r->f = NULL;
    r->buf = NULL;
}

/* Up to n bytes (n is bounded by the caller), counted and digested. */
static size_t rd(hs_lcmlog_reader_t *r, void *p, size_t n)
{
    const size_t got = fread(p, 1, n, r->f);
    r->digest = hs_fnv1a(r->digest, p, got);
    r->offset += got;
    return got;
}

/* -1 with "PATH: offset N: what" in err. */
static int fail(const hs_lcmlog_reader_t *r, uint64_t at, const char *what, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: offset %llu: %s", r->path, (unsigned long long)at, what);
    return -1;
}

/* Fewer bytes than asked: a read error, or the file ends inside the event. */
static int short_read(const hs_lcmlog_reader_t *r, uint64_t at, const char *field, size_t got, size_t want, char *err,
                      size_t errlen)
{
    char m[160];
    if (ferror(r->f))
        snprintf(m, sizeof m, "read error in the %s (%s)", field, strerror(errno));
    else
        snprintf(m, sizeof m, "the file ends inside the %s (%zu of %zu bytes): a log cut short", field, got, want);
    return fail(r, at, m, err, errlen);
}

/* The end of the file at an event boundary. */
static int at_end(hs_lcmlog_reader_t *r, char *err, size_t errlen)
{
    if (ferror(r->f)) {
        char m[128];
        snprintf(m, sizeof m, "read error (%s)", strerror(errno));
        return fail(r, r->offset, m, err, errlen);
    }
    if (r->offset == 0) return fail(r, 0, "empty file: not an LCM log", err, errlen);
    if (r->require_digest)
        return fail(r, r->offset,
                    "the file ends without its integrity record (" HS_LCMLOG_DIGEST_CHANNEL
                    "): a log cut short, or not written by host_sim --lcm-log",
                    err, errlen);
    r->done = true;
    return 0;
}

/* The integrity record at offset at; d0, n0: the digest and event count of the bytes before it. */
static int check_digest(hs_lcmlog_reader_t *r, const hs_lcmlog_event_t *ev, uint64_t d0, uint64_t n0, char *err,
                        size_t errlen)
{
    const uint8_t *d = ev->data;
    const uint64_t at = ev->offset;
    uint8_t extra;
    char m[256];
    if (ev->datalen != HS_LCMLOG_DIGEST_SIZE || memcmp(d, magic, sizeof magic) != 0)
        return fail(r, at, "integrity record (" HS_LCMLOG_DIGEST_CHANNEL "): not 32 bytes starting ADSELOG1", err,
                    errlen);
    if (get64(d + 8) != n0 || get64(d + 16) != at || get64(d + 24) != d0) {
        snprintf(m, sizeof m,
                 "integrity record: %llu events, %llu bytes, digest %016llx written; the file has %llu events, "
                 "%llu bytes, digest %016llx before it: the log was changed after it was written",
                 (unsigned long long)get64(d + 8), (unsigned long long)get64(d + 16), (unsigned long long)get64(d + 24),
                 (unsigned long long)n0, (unsigned long long)at, (unsigned long long)d0);
        return fail(r, at, m, err, errlen);
    }
    if (fread(&extra, 1, 1, r->f) != 0)
        return fail(r, r->offset, "data after the integrity record (it must end the file)", err, errlen);
    r->verified = r->done = true;
    return 0;
}

/* The channel and data lengths of header h (at offset at): -1 when over the limits. */
static int check_lengths(const hs_lcmlog_reader_t *r, const uint8_t *h, uint64_t at, char *err, size_t errlen)
{
    const uint32_t cl = get32(h + 20), dl = get32(h + 24);
    char m[160];
    if (cl == 0 || cl > HS_LCMLOG_CHANNEL_MAX) {
        snprintf(m, sizeof m, "channel length %lu (want 1 to %u)", (unsigned long)cl, HS_LCMLOG_CHANNEL_MAX);
        return fail(r, at + 20, m, err, errlen);
    }
    if (dl > HS_LCMLOG_DATA_MAX) {
        snprintf(m, sizeof m, "data length %lu (the most this reader takes is %u)", (unsigned long)dl,
                 HS_LCMLOG_DATA_MAX);
        return fail(r, at + 24, m, err, errlen);
    }
    return 0;
}

int hs_lcmlog_next(hs_lcmlog_reader_t *r, hs_lcmlog_event_t *ev, char *err, size_t errlen)
{
    const uint64_t at = r->offset, d0 = r->digest, n0 = r->n_events;
    uint8_t h[HS_LCMLOG_HEADER];
    size_t got;
    if (r->done) return 0;
    got = rd(r, h, 4);
    if (got == 0) return at_end(r, err, errlen);
    if (got < 4 && at > 0) return short_read(r, at, "event header", got, HS_LCMLOG_HEADER, err, errlen);
    if (got < 4 || get32(h) != HS_LCMLOG_SYNC) {
        char m[160];
        snprintf(m, sizeof m, "sync word %08lx, want %08x (%s)", got < 4 ? 0ul : (unsigned long)get32(h),
                 HS_LCMLOG_SYNC, at == 0 ? "not an LCM log" : "a corrupt event");
        return fail(r, at, m, err, errlen);
    }
    got = rd(r, h + 4, HS_LCMLOG_HEADER - 4);
    if (got < HS_LCMLOG_HEADER - 4) return short_read(r, at, "event header", got + 4, HS_LCMLOG_HEADER, err, errlen);
    if (check_lengths(r, h, at, err, errlen) != 0) return -1;
    memset(ev, 0, sizeof *ev);
    ev->offset = at;
    ev->eventnum = (int64_t)get64(h + 4);
    ev->timestamp = (int64_t)get64(h + 12);
    ev->channellen = get32(h + 20);
    ev->datalen = get32(h + 24);
    got = rd(r, ev->channel, ev->channellen);
    if (got < ev->channellen) return short_read(r, at, "channel", got, ev->channellen, err, errlen);
    if (memchr(ev->channel, '\0', ev->channellen) != NULL)
        return fail(r, at + HS_LCMLOG_HEADER, "a NUL byte in the channel name", err, errlen);
    if (reserve(r, ev->datalen) != 0) return fail(r, at + 24, "out of memory for the data", err, errlen);
    got = ev->datalen == 0 ? 0 : rd(r, r->buf, ev->datalen);
    if (got < ev->datalen) return short_read(r, at, "data", got, ev->datalen, err, errlen);
    ev->data = r->buf != NULL ? r->buf : (const uint8_t *)""; /* never NULL */
    r->n_events++;
    if (strcmp(ev->channel, HS_LCMLOG_DIGEST_CHANNEL) == 0) return check_digest(r, ev, d0, n0, err, errlen);
    return 1;
}

int hs_lcmlog_check_file(const char *path, bool require_digest, char *err, size_t errlen)
{
    hs_lcmlog_reader_t r;
    hs_lcmlog_event_t ev;
    int rc;
    if (hs_lcmlog_open(&r, path, require_digest, err, errlen) != 0) return -1;
    while ((rc = hs_lcmlog_next(&r, &ev, err, errlen)) == 1) {}
    hs_lcmlog_close(&r);
    return rc;
}

/* ------------------------------------------------------------------------------------------------ writer */

void hs_lcmlog_wopen(hs_lcmlog_writer_t *w, FILE *f)
{
    memset(w, 0, sizeof *w);
    w->digest = HS_FNV1A_START;
    w->f = f;
}

static void wbytes(hs_lcmlog_writer_t *w, const void *p, size_t n)
{
    if (w->failed) return;
    if (fwrite(p, 1, n, w->f) != n) {
        w->failed = true;
        w->error = errno;
    }
    w->digest = hs_fnv1a(w->digest, p, n);
    w->n_bytes += n;
}

static void put_event(hs_lcmlog_writer_t *w, const char *channel, const void *data, uint32_t len, int64_t utime)
{
    const size_t cl = strlen(channel);
    uint8_t h[HS_LCMLOG_HEADER];
    put32(h, HS_LCMLOG_SYNC);
    put64(h + 4, w->n_events);
    put64(h + 12, (uint64_t)utime);
    put32(h + 20, (uint32_t)cl);
    put32(h + 24, len);
    wbytes(w, h, sizeof h);
    wbytes(w, channel, cl);
    wbytes(w, data, len);
    w->n_events++;
}

void hs_lcmlog_write(hs_lcmlog_writer_t *w, const char *channel, const void *data, uint32_t len, int64_t utime)
{
    const size_t cl = strlen(channel);
    if (w->f == NULL || w->failed) return;
    /* what the reader would refuse, and a packet posing as the record, are not logged */
    if (cl == 0 || cl > HS_LCMLOG_CHANNEL_MAX || len > HS_LCMLOG_DATA_MAX ||
        strcmp(channel, HS_LCMLOG_DIGEST_CHANNEL) == 0) {
        w->n_skipped++;
        return;
    }
    put_event(w, channel, data, len, utime);
}

int hs_lcmlog_wclose(hs_lcmlog_writer_t *w, int64_t utime)
{
    uint8_t d[HS_LCMLOG_DIGEST_SIZE];
    if (w->f == NULL) return 0;
    memcpy(d, magic, sizeof magic);
    put64(d + 8, w->n_events);
    put64(d + 16, w->n_bytes);
    put64(d + 24, w->digest);
    put_event(w, HS_LCMLOG_DIGEST_CHANNEL, d, sizeof d, utime);
    if (fflush(w->f) != 0 || ferror(w->f)) {
        if (!w->failed) w->error = errno;
        w->failed = true;
    }
    w->f = NULL; /* the caller's to close */
    return w->failed ? -1 : 0;
}
