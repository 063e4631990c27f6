/*
 * fault_stream.c - faults injected into a recorded replay input stream, and
 * what the firmware loop made of them (tests/scenario/test_faults.sh).
 *
 *   fault_stream apply IN.adri OUT.adri KIND FROM N
 *       copy IN to OUT with KIND applied to records [FROM, FROM + N)
 *       (clock-back / clock-fwd shift every record from FROM on; cut drops
 *       the records before FROM: the loop starts there, as after a reboot)
 *   fault_stream summary OUT.adro FROM N
 *       one line: the loop's statuses before, inside and after the window,
 *       the first status inside it, the first tick at or after FROM + N that
 *       stepped (status >= 0), and how many records carry a non-finite value
 *   fault_stream same A.adro B.adro
 *       exit 0 when both streams agree in every field but the loop counters
 *       (what a dropped or a refused frame changes)
 *
 * KIND: nan-vel, huge-vel (1e30 m/s), nan-att (roll), nan-bearing,
 * huge-bearing (1e30), camera-off (no frame), radio-off (no frame received),
 * drop-rx (same as radio-off: the reference of the rx faults), rx-truncated
 * (one byte short), rx-fingerprint (a fingerprint byte flipped), rx-huge (a
 * velocity field 1e20 m/s, finite, re-encoded), rx-nan (a
 * velocity field NaN, re-encoded), rx-replayed (after each frame, the same
 * sender's frame of 25 ticks before, verbatim, which the loop took then), clock-stall (t_us repeats the
 * previous record's), clock-back (-1 s), clock-fwd (+10 s), cut, bad-param (the header's nu_star
 * 3e38: the loop must refuse to start, naming it).
 * Exit 0 on success, 1 on a usage, format or I/O error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "adse_frame.h"
#include "adse_msg_lcm.h"
#include "adse_replay.h"

#define REPLAY_BACK 25 /* rx-replayed: the frame of this many records before */

static uint8_t ibuf[ADSE_REPLAY_IN_REC_SIZE];
static adse_replay_in_t rec, cur;
static adse_replay_in_t hist[REPLAY_BACK]; /* the REPLAY_BACK records before this one, as read */

static int fail(const char *what, const char *path)
{
    fprintf(stderr, "fault_stream: %s: %s\n", path, what);
    return 1;
}

/* The sender of a received frame - a whole message (LCM, by its length) or a radio frame
 * (codec/frame) - or -1 if it does not decode. */
static int sender_of(const uint8_t *b, size_t len)
{
    adse_msg_t m;
    if (len != ADSE_MSG_WIRE_SIZE) return adse_frame_decode(&m, b, len, 0) == ADSE_FRAME_OK ? (int)m.sender : -1;
    return adse_msg_decode(&m, b, len) == ADSE_WIRE_OK ? (int)m.sender : -1;
}

/* The newest frame of sender `from` in the record REPLAY_BACK before, or -1. */
static int old_frame_of(uint32_t index, int from, uint8_t *out)
{
    const adse_replay_in_t *o = &hist[index % REPLAY_BACK];
    int k, found = -1;
    if (index < REPLAY_BACK) return -1;
    for (k = 0; k < o->n_rx; ++k) {
        if (sender_of(o->rx[k], o->rx_len[k]) == from) {
            memcpy(out, o->rx[k], o->rx_len[k]);
            found = o->rx_len[k];
        }
    }
    return found;
}

static void rx_fault(adse_replay_in_t *r, const char *kind)
{
    const int n0 = r->n_rx;
    int k;
    for (k = 0; k < n0; ++k) {
        adse_msg_t m;
        if (strcmp(kind, "rx-truncated") == 0) {
            if (r->rx_len[k] > 0) r->rx_len[k]--;
        } else if (strcmp(kind, "rx-fingerprint") == 0) {
            r->rx[k][3] ^= 0x10u;
        } else if (r->rx_len[k] != ADSE_MSG_WIRE_SIZE && sender_of(r->rx[k], r->rx_len[k]) >= 0) {
            if (strcmp(kind, "rx-nan") == 0 || strcmp(kind, "rx-huge") == 0) {
                /* a radio frame's u_b.x (binary16 at byte 24): NaN, or the largest half (65504 m/s:
                 * finite and beyond every physical bound, as 1e20 is for the whole message) */
                const unsigned h = kind[3] == 'n' ? 0x7E00u : 0x7BFFu;
                r->rx[k][24] = (uint8_t)(h & 0xFFu);
                r->rx[k][25] = (uint8_t)(h >> 8);
            } else if (r->n_rx < ADSE_REPLAY_MAX_RX) {
                const int n = old_frame_of(r->index, sender_of(r->rx[k], r->rx_len[k]), r->rx[r->n_rx]);
                if (n > 0) r->rx_len[r->n_rx++] = (uint16_t)n;
            }
        } else if (adse_msg_decode(&m, r->rx[k], r->rx_len[k]) == ADSE_WIRE_OK) {
            if (strcmp(kind, "rx-nan") == 0 || strcmp(kind, "rx-huge") == 0) {
                m.u_b.x = kind[3] == 'n' ? (adse_real_t)NAN : (adse_real_t)1e20f; /* huge: finite, issue 16 */
                (void)adse_msg_encode(r->rx[k], ADSE_REPLAY_RX_CAP, &m);
            } else if (r->n_rx < ADSE_REPLAY_MAX_RX) { /* rx-replayed: the old frame again, after the new */
                const int n = old_frame_of(r->index, (int)m.sender, r->rx[r->n_rx]);
                if (n > 0) r->rx_len[r->n_rx++] = (uint16_t)n;
            }
        }
    }
}

/* KIND on one record inside the window; 0, or -1 for an unknown KIND. */
static int inject(adse_replay_in_t *r, const char *kind, int64_t prev_t_us)
{
    const float huge = 1e30f;
    if (strcmp(kind, "nan-vel") == 0)
        r->state.v_b[0] = NAN;
    else if (strcmp(kind, "huge-vel") == 0)
        r->state.v_b[0] = huge;
    else if (strcmp(kind, "nan-att") == 0)
        r->state.roll_rad = NAN;
    else if (strcmp(kind, "nan-bearing") == 0 || strcmp(kind, "huge-bearing") == 0) {
        if (r->has_frame && r->frame.n > 0) r->frame.b[0].beta_b[0] = kind[0] == 'n' ? NAN : huge;
    } else if (strcmp(kind, "camera-off") == 0) {
        r->has_frame = false;
        memset(&r->frame, 0, sizeof r->frame);
    } else if (strcmp(kind, "radio-off") == 0 || strcmp(kind, "drop-rx") == 0) {
        r->n_rx = 0;
        memset(r->rx_len, 0, sizeof r->rx_len);
        memset(r->rx, 0, sizeof r->rx);
    } else if (strncmp(kind, "rx-", 3) == 0) {
        rx_fault(r, kind);
    } else if (strcmp(kind, "clock-stall") == 0) {
        r->t_us = prev_t_us;
    } else if (strcmp(kind, "clock-back") != 0 && strcmp(kind, "clock-fwd") != 0 && strcmp(kind, "cut") != 0 &&
               strcmp(kind, "bad-param") != 0) {
        return -1;
    }
    return 0;
}

/* The same clock for the tick, the state estimate and the camera exposure. */
static void shift_clock(adse_replay_in_t *r, int64_t d_us)
{
    r->t_us += d_us;
    r->state.t_us += d_us;
    if (r->has_frame) r->frame.t_us += d_us;
}

static int apply(const char *in, const char *out, const char *kind, uint32_t from, uint32_t n)
{
    uint8_t hdr[ADSE_REPLAY_IN_HDR_SIZE];
    adse_params_t prm;
    adse_agent_config_t cfg;
    FILE *fi = fopen(in, "rb"), *fo;
    uint32_t i = 0, k = 0;
    int64_t prev_t_us = 0;
    const int64_t shift = strcmp(kind, "clock-back") == 0 ? -1000000 : strcmp(kind, "clock-fwd") == 0 ? 10000000 : 0;
    if (fi == NULL || fread(hdr, 1, sizeof hdr, fi) != sizeof hdr) return fail("cannot read a replay header", in);
    if (adse_replay_get_in_header(&prm, &cfg, hdr) != ADSE_REPLAY_OK) return fail("not a replay input stream", in);
    if (strcmp(kind, "bad-param") == 0) { /* issue 16: header parameters of 3e38 gave NaN commands from tick 0 */
        prm.active.nu_star = (adse_real_t)3e38f;
        adse_replay_put_in_header(hdr, &prm, &cfg);
    }
    fo = fopen(out, "wb");
    if (fo == NULL || fwrite(hdr, 1, sizeof hdr, fo) != sizeof hdr) return fail("cannot write", out);
    while (fread(ibuf, 1, sizeof ibuf, fi) == sizeof ibuf) {
        if (adse_replay_get_in(&rec, ibuf, i) != ADSE_REPLAY_OK) return fail("bad record", in);
        cur = rec;
        if (i >= from && shift != 0) shift_clock(&rec, shift);
        if (i >= from && i - from < n && inject(&rec, kind, prev_t_us) != 0) return fail("unknown KIND", kind);
        hist[i % REPLAY_BACK] = cur;
        prev_t_us = cur.t_us;
        i++;
        if (strcmp(kind, "cut") == 0 && i <= from) continue;
        rec.index = k++;
        adse_replay_put_in(ibuf, &rec);
        if (fwrite(ibuf, 1, sizeof ibuf, fo) != sizeof ibuf) return fail("cannot write", out);
    }
    fclose(fi);
    if (fclose(fo) != 0) return fail("cannot write", out);
    return 0;
}

/* ------------------------------------------------------------------ outputs */

static bool finite_out(const adse_replay_out_t *o)
{
    bool ok = isfinite(o->w_cmd) && isfinite(o->lambda_bar);
    int k;
    for (k = 0; k < 3; ++k) ok = ok && isfinite(o->u_cmd_y[k]);
    for (k = 0; k < 4; ++k) ok = ok && isfinite(o->pose[k]);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) ok = ok && isfinite(o->chi_hat[k]);
    return ok;
}

static FILE *open_out(const char *path)
{
    uint8_t hdr[ADSE_REPLAY_OUT_HDR_SIZE], nn;
    adse_id_t id;
    FILE *f = fopen(path, "rb");
    if (f == NULL || fread(hdr, 1, sizeof hdr, f) != sizeof hdr ||
        adse_replay_get_out_header(&id, &nn, hdr) != ADSE_REPLAY_OK) {
        fail("not a replay output stream", path);
        if (f != NULL) fclose(f);
        return NULL;
    }
    return f;
}

static int summary(const char *path, uint32_t from, uint32_t n)
{
    uint8_t buf[ADSE_REPLAY_OUT_REC_SIZE];
    adse_replay_out_t o;
    unsigned cnt[3][2] = {{0, 0}, {0, 0}, {0, 0}}; /* before / in / after x stepped / refused */
    long first_in = 1, resumed = -1;
    unsigned nonfinite = 0, i = 0;
    FILE *f = open_out(path);
    if (f == NULL) return 1;
    while (fread(buf, 1, sizeof buf, f) == sizeof buf) {
        const int part = i < from ? 0 : i - from < n ? 1 : 2;
        if (adse_replay_get_out(&o, buf) != ADSE_REPLAY_OK) return fail("bad record", path);
        cnt[part][o.status < 0]++;
        if (part == 1 && first_in == 1) first_in = o.status;
        if (part == 2 && resumed < 0 && o.status >= 0) resumed = (long)i;
        if (!finite_out(&o)) nonfinite++;
        i++;
    }
    fclose(f);
    printf("ticks %u: before %u stepped %u refused; window %u stepped %u refused (first status %ld %s); "
           "after %u stepped %u refused; resumed at %ld; non-finite records %u\n",
           i, cnt[0][0], cnt[0][1], cnt[1][0], cnt[1][1], first_in,
           first_in == 1 ? "-" : adse_status_str((adse_status_t)first_in), cnt[2][0], cnt[2][1], resumed, nonfinite);
    return 0;
}

static int same(const char *a, const char *b)
{
    uint8_t ba[ADSE_REPLAY_OUT_REC_SIZE], bb[ADSE_REPLAY_OUT_REC_SIZE];
    adse_replay_out_t oa, ob;
    FILE *fa = open_out(a), *fb = open_out(b);
    unsigned i = 0;
    size_t na, nb;
    if (fa == NULL || fb == NULL) return 1;
    for (;;) {
        na = fread(ba, 1, sizeof ba, fa);
        nb = fread(bb, 1, sizeof bb, fb);
        if (na != sizeof ba || nb != sizeof bb) break;
        if (adse_replay_get_out(&oa, ba) != ADSE_REPLAY_OK || adse_replay_get_out(&ob, bb) != ADSE_REPLAY_OK)
            return fail("bad record", a);
        memset(oa.cnt, 0, sizeof oa.cnt);
        memset(ob.cnt, 0, sizeof ob.cnt);
        adse_replay_put_out(ba, &oa);
        adse_replay_put_out(bb, &ob);
        if (memcmp(ba, bb, sizeof ba) != 0) {
            printf("fault_stream: %s and %s differ at record %u\n", a, b, i);
            return 1;
        }
        i++;
    }
    fclose(fa);
    fclose(fb);
    if (na != nb) {
        printf("fault_stream: %s and %s differ in length\n", a, b);
        return 1;
    }
    printf("fault_stream: %u records agree in every field but the loop counters\n", i);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 7 && strcmp(argv[1], "apply") == 0)
        return apply(argv[2], argv[3], argv[4], (uint32_t)strtoul(argv[5], NULL, 10),
                     (uint32_t)strtoul(argv[6], NULL, 10));
    if (argc == 5 && strcmp(argv[1], "summary") == 0)
        return summary(argv[2], (uint32_t)strtoul(argv[3], NULL, 10), (uint32_t)strtoul(argv[4], NULL, 10));
    if (argc == 4 && strcmp(argv[1], "same") == 0) return same(argv[2], argv[3]);
    fprintf(stderr, "usage: fault_stream apply IN.adri OUT.adri KIND FROM N | summary OUT.adro FROM N | "
                    "same A.adro B.adro\n");
    return 1;
}
