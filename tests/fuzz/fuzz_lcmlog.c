/*
 * fuzz_lcmlog.c - libFuzzer target: the bounded LCM log reader
 * (host_sim/lcm/lcmlog.c) over any bytes, with and without the integrity
 * record required. Contract: every event it returns lies inside the input
 * (offset + header + channel + data <= size, lengths within the stated
 * maxima, a NUL-free channel), offsets strictly increase, and the reading
 * ends (0 or -1, with a message naming the offset) without a sanitizer report.
 */
#include <string.h>

#include "fuzz.h"
#include "lcmlog.h"

static void read_all(const uint8_t *data, size_t size, bool require)
{
    hs_lcmlog_reader_t r;
    hs_lcmlog_event_t ev;
    char err[HS_LCMLOG_ERR];
    uint64_t last = 0;
    int rc, n = 0;
    FILE *f = fmemopen((void *)(uintptr_t)data, size, "rb");
    if (f == NULL) return; /* fmemopen refuses size 0 */
    err[0] = '\0';
    if (hs_lcmlog_open_stream(&r, f, "fuzz", require, err, sizeof err) != 0) return;
    while ((rc = hs_lcmlog_next(&r, &ev, err, sizeof err)) == 1) {
        FUZZ_CHECK(n == 0 || ev.offset > last, "event offsets increase");
        FUZZ_CHECK(ev.channellen >= 1 && ev.channellen <= HS_LCMLOG_CHANNEL_MAX, "channel length within limits");
        FUZZ_CHECK(ev.datalen <= HS_LCMLOG_DATA_MAX, "data length within limits");
        FUZZ_CHECK(ev.offset + HS_LCMLOG_HEADER + ev.channellen + ev.datalen <= size, "the event lies in the input");
        FUZZ_CHECK(strlen(ev.channel) == ev.channellen, "the channel is a NUL-free string of its length");
        FUZZ_CHECK(memcmp(ev.data, data + ev.offset + HS_LCMLOG_HEADER + ev.channellen, ev.datalen) == 0,
                   "the data are the input's bytes");
        last = ev.offset;
        ++n;
    }
    FUZZ_CHECK(rc == 0 || (rc == -1 && strstr(err, "fuzz: offset ") == err), "an error names the offset");
    FUZZ_CHECK(rc != 0 || !require || r.verified, "a required record was verified");
    hs_lcmlog_close(&r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    read_all(data, size, false);
    read_all(data, size, true);
    return 0;
}
