/*
 * lcmlog.h - LCM event log files, read without trusting a length, written
 * with an integrity record (host_sim/README.md, "Log format").
 *
 * An event is, big-endian: sync word 0xEDA1DA01 (u32), event number (i64),
 * timestamp [us] (i64), channel length (u32), data length (u32), the channel
 * (no NUL), the data: the format of liblcm's lcm_eventlog, which lcm-logplayer
 * and lcm-spy read. The reader checks every length against a stated maximum
 * before it reads or allocates for it and names the file, the
 * byte offset and the field of the first thing that is wrong.
 *
 * The writer ends the file with one event on HS_LCMLOG_DIGEST_CHANNEL whose
 * data is HS_LCMLOG_DIGEST_SIZE bytes: "ADSELOG1", the number of events and of
 * bytes before it (u64 each), and the FNV-1a-64 of those bytes (u64). Every
 * step of FNV-1a is a bijection of its state, so any change to any number of
 * bytes within one byte position changes the digest for certain; a cut or a
 * longer change is caught by the counts or with probability 1 - 2^-64. It is
 * a check against accidents (bit flips, a truncated copy), not against a
 * forger, who can recompute it.
 */
#ifndef HS_LCMLOG_H
#define HS_LCMLOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define HS_LCMLOG_SYNC 0xEDA1DA01u
#define HS_LCMLOG_HEADER 28u          /* bytes before the channel */
#define HS_LCMLOG_CHANNEL_MAX 256u    /* longest channel accepted (LCM's own limit is 63) */
#define HS_LCMLOG_DATA_MAX (1u << 20) /* largest event data accepted [bytes] (adse's: < 8 KiB) */
#define HS_LCMLOG_DIGEST_CHANNEL "ADSE_LOG_DIGEST"
#define HS_LCMLOG_DIGEST_MAGIC "ADSELOG1"
#define HS_LCMLOG_DIGEST_SIZE 32u
#define HS_LCMLOG_ERR 512

typedef struct {
    int64_t eventnum, timestamp;
    uint32_t channellen, datalen;
    char channel[HS_LCMLOG_CHANNEL_MAX + 1]; /* NUL-terminated */
    const uint8_t *data;                     /* datalen bytes, the reader's: valid until the next read */
    uint64_t offset;                         /* of its sync word in the file */
} hs_lcmlog_event_t;

typedef struct {
    FILE *f;
    char path[1024]; /* for messages */
    uint8_t *buf;    /* the current event's data: grown to the largest so far, never past HS_LCMLOG_DATA_MAX */
    uint32_t cap;
    uint64_t offset, n_events, digest;
    bool require_digest; /* a file without the record is an error */
    bool verified;       /* the record was read and matched */
    bool done;
} hs_lcmlog_reader_t;

/*
 * Open path for reading. require_digest: the file must end with a matching
 * integrity record. -1 with a message in err when it cannot be opened.
 */
int hs_lcmlog_open(hs_lcmlog_reader_t *r, const char *path, bool require_digest, char *err, size_t errlen);
/* The same over an open stream f (name: for messages); the reader closes f. */
int hs_lcmlog_open_stream(hs_lcmlog_reader_t *r, FILE *f, const char *name, bool require_digest, char *err,
                          size_t errlen);
/*
 * The next event into ev: 1 an event, 0 the end of the log (the integrity
 * record, if any, was verified and is not returned), -1 the file is not a
 * valid log from here on (message in err: file, offset, field, what).
 */
int hs_lcmlog_next(hs_lcmlog_reader_t *r, hs_lcmlog_event_t *ev, char *err, size_t errlen);
void hs_lcmlog_close(hs_lcmlog_reader_t *r);
/* Read the whole file as hs_lcmlog_next would: 0 valid, -1 (message in err). */
int hs_lcmlog_check_file(const char *path, bool require_digest, char *err, size_t errlen);

typedef struct {
    FILE *f;
    uint64_t n_bytes, n_events, digest;
    unsigned long long n_skipped; /* events over the reader's limits, not written */
    bool failed;                  /* a write failed: nothing more is written */
    int error;                    /* errno of the first failed write (0: none set) */
} hs_lcmlog_writer_t;

/* Write a log to f (the caller's: it opens and closes it, see outfile.h). */
void hs_lcmlog_wopen(hs_lcmlog_writer_t *w, FILE *f);
/* One event (numbered in order from 0); one over the reader's limits is skipped and counted. */
void hs_lcmlog_write(hs_lcmlog_writer_t *w, const char *channel, const void *data, uint32_t len, int64_t utime);
/* The integrity record, then flush (f stays open): 0, or -1 when any write failed. */
int hs_lcmlog_wclose(hs_lcmlog_writer_t *w, int64_t utime);

#endif /* HS_LCMLOG_H */
