/*
 * compare_replay.c - on-target test: the QEMU image's output stream against
 * the host replay runner's, for the same input stream (cmocka).
 *
 *   compare_replay TARGET.adro HOST.adro IN.adri [synthetic]
 *
 * Requirements: same record count as the input; status codes, neighbour ids,
 * ownership/SfM masks and loop counters identical; every float within
 *   |a - b| <= ATOL + RTOL * max(|a|, |b|),  ATOL = 1e-5, RTOL = 1e-4.
 * Why that tolerance: both sides run the same C code in IEEE binary32 with no
 * contraction (-std=c99 implies -ffp-contract=off; x86-64 SSE has no excess
 * precision; the M4F's FPSCR keeps denormals and default rounding), so only
 * the libm results differ: newlib's atan2f/powf/expf/logf vs glibc's, each
 * within 1-2 ulp (sin/cos are adse_sincosf on both sides, bit-identical). The estimators are contracting, so those per-tick ulp
 * differences stay bounded instead of accumulating; over the 3000-tick
 * synthetic stream the largest difference measured was 1.0e-6 (about 16 ulp
 * at the outputs' magnitude ~0.5), so ATOL leaves a 10x margin; RTOL covers
 * quantities of a few metres. A divergence (a different branch taken, a
 * different random draw) shows up as an error of order 1e-2..1, far above.
 * With "synthetic", also check that the stream exercised what it was built
 * to (drops of every kind, a rejected step, active SfM).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "adse_replay.h"

#define ATOL 1e-5
#define RTOL 1e-4
#define N_FLOATS (9 + ADSE_MAX_NEIGHBORS)

typedef struct {
    adse_id_t id;
    uint8_t n_nbrs;
    size_t n;
    adse_replay_out_t *r;
} stream_t;

static stream_t tgt, host;
static long n_in = -1;
static int synthetic;

static int load(stream_t *s, const char *path)
{
    FILE *f = fopen(path, "rb");
    uint8_t hdr[ADSE_REPLAY_OUT_HDR_SIZE], buf[ADSE_REPLAY_OUT_REC_SIZE];
    size_t cap = 0;
    memset(s, 0, sizeof *s);
    if (f == NULL) return -1;
    if (fread(hdr, 1, sizeof hdr, f) != sizeof hdr || adse_replay_get_out_header(&s->id, &s->n_nbrs, hdr) != 0) {
        fclose(f);
        return -1;
    }
    while (fread(buf, 1, sizeof buf, f) == sizeof buf) {
        if (s->n == cap) {
            cap = cap ? 2 * cap : 4096;
            s->r = realloc(s->r, cap * sizeof *s->r);
            if (s->r == NULL) exit(1);
        }
        if (adse_replay_get_out(&s->r[s->n], buf) != 0) break;
        s->n++;
    }
    fclose(f);
    return 0;
}

static void floats(const adse_replay_out_t *r, double *v)
{
    int k;
    for (k = 0; k < 3; ++k) v[k] = r->u_cmd_y[k];
    v[3] = r->w_cmd;
    for (k = 0; k < 4; ++k) v[4 + k] = r->pose[k];
    v[8] = r->lambda_bar;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) v[9 + k] = r->chi_hat[k];
}
static const char *const float_name[N_FLOATS] = {"u_x",        "u_y",  "u_z",  "w",    "p_x",  "p_y",  "p_z", "psi",
                                                 "lambda_bar", "chi0", "chi1", "chi2", "chi3", "chi4", "chi5"};

/* The one tolerance rule of this test. */
static int within_tol(double a, double b)
{
    if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
    return fabs(a - b) <= ATOL + RTOL * fmax(fabs(a), fabs(b));
}

/* Mismatches between a and b: 0 when equivalent. Prints the first few. */
static long compare(const stream_t *a, const stream_t *b, int verbose, double *max_abs)
{
    size_t i;
    long bad = 0;
    int k;
    double va[N_FLOATS], vb[N_FLOATS];
    if (max_abs)
        for (k = 0; k < N_FLOATS; ++k) max_abs[k] = 0.0;
    if (a->n != b->n || a->id != b->id || a->n_nbrs != b->n_nbrs) return 1;
    for (i = 0; i < a->n; ++i) {
        const adse_replay_out_t *x = &a->r[i], *y = &b->r[i];
        int meta = x->index != y->index || x->t_us != y->t_us || x->status != y->status || x->n_nbrs != y->n_nbrs ||
                   x->owned_mask != y->owned_mask || x->sfm_mask != y->sfm_mask ||
                   memcmp(x->nbr_id, y->nbr_id, sizeof x->nbr_id) != 0 || memcmp(x->cnt, y->cnt, sizeof x->cnt) != 0;
        if (meta) {
            if (verbose && bad < 5)
                printf("  tick %zu: status %d vs %d (or ids/masks/counters differ)\n", i, x->status, y->status);
            bad++;
            continue;
        }
        floats(x, va);
        floats(y, vb);
        for (k = 0; k < N_FLOATS; ++k) {
            if (max_abs && fabs(va[k] - vb[k]) > max_abs[k]) max_abs[k] = fabs(va[k] - vb[k]);
            if (!within_tol(va[k], vb[k])) {
                if (verbose && bad < 5) printf("  tick %zu: %s %.9g vs %.9g\n", i, float_name[k], va[k], vb[k]);
                bad++;
            }
        }
    }
    return bad;
}

static void test_same_length(void **st)
{
    (void)st;
    assert_true(tgt.n > 0);
    assert_int_equal(tgt.n, host.n);
    assert_int_equal(tgt.n, (size_t)n_in);
    assert_int_equal(tgt.id, host.id);
}

static void test_status_identical(void **st)
{
    size_t i, bad = 0;
    (void)st;
    assert_int_equal(tgt.n, host.n);
    for (i = 0; i < tgt.n; ++i) {
        if (tgt.r[i].status != host.r[i].status) {
            if (bad < 5) printf("  tick %zu: status %d (target) vs %d (host)\n", i, tgt.r[i].status, host.r[i].status);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

static void test_outputs_within_tolerance(void **st)
{
    double mx[N_FLOATS];
    long bad;
    int k;
    (void)st;
    bad = compare(&tgt, &host, 1, mx);
    printf("  max |target - host|:");
    for (k = 0; k < N_FLOATS; ++k) printf(" %s %.2g", float_name[k], mx[k]);
    printf("\n  tolerance: %g + %g * max(|a|,|b|)\n", ATOL, RTOL);
    assert_int_equal(bad, 0);
}

/* The comparison must be able to fail: perturb a copy of the host stream. */
static void test_comparator_detects_divergence(void **st)
{
    stream_t c = host;
    const size_t mid = host.n / 2;
    (void)st;
    assert_true(host.n > 2);
    c.r = malloc(host.n * sizeof *host.r);
    assert_non_null(c.r);
    memcpy(c.r, host.r, host.n * sizeof *host.r);
    assert_int_equal(compare(&host, &c, 0, NULL), 0);
    c.r[mid].pose[0] += (float)(3.0 * ATOL + 2.0 * RTOL * fabs((double)c.r[mid].pose[0]));
    assert_int_equal(compare(&host, &c, 0, NULL), 1);
    c.r[mid] = host.r[mid];
    c.r[mid].status = c.r[mid].status == 0 ? 1 : 0;
    assert_int_equal(compare(&host, &c, 0, NULL), 1);
    c.n--;
    assert_int_not_equal(compare(&host, &c, 0, NULL), 0);
    free(c.r);
}

/* The synthetic stream must exercise what it was built to. */
static void test_stream_exercises_loop(void **st)
{
    const adse_replay_out_t *last;
    size_t i, n_ok = 0, n_rej = 0, n_chi = 0;
    (void)st;
    assert_true(host.n > 0);
    last = &host.r[host.n - 1];
    for (i = 0; i < host.n; ++i) {
        n_ok += host.r[i].status >= 0;
        n_rej += host.r[i].status < 0;
        n_chi += host.r[i].chi_hat[0] > 0.0f;
    }
    assert_true(n_ok >= host.n - 2); /* everything but the NaN and the no-estimate tick */
    assert_int_equal(n_rej, 2);
    assert_true(n_chi > host.n / 2); /* the owned edge's SfM ran */
    assert_true(last->cnt[1] >= 1 && last->cnt[2] >= 1 && last->cnt[3] >= 1 && last->cnt[4] >= 1);
    assert_int_equal(last->cnt[5], 1); /* one step rejected (the other tick was skipped) */
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_length),
        cmocka_unit_test(test_status_identical),
        cmocka_unit_test(test_outputs_within_tolerance),
        cmocka_unit_test(test_comparator_detects_divergence),
        cmocka_unit_test(test_stream_exercises_loop),
    };
    FILE *f;
    if (argc < 4) {
        fprintf(stderr, "usage: %s TARGET.adro HOST.adro IN.adri [synthetic]\n", argv[0]);
        return 2;
    }
    if (load(&tgt, argv[1]) != 0) fprintf(stderr, "compare_replay: cannot read %s\n", argv[1]);
    if (load(&host, argv[2]) != 0) fprintf(stderr, "compare_replay: cannot read %s\n", argv[2]);
    f = fopen(argv[3], "rb");
    if (f != NULL && fseek(f, 0, SEEK_END) == 0) {
        const long sz = ftell(f);
        n_in = (sz - ADSE_REPLAY_IN_HDR_SIZE) / (long)ADSE_REPLAY_IN_REC_SIZE;
    }
    if (f != NULL) fclose(f);
    synthetic = argc > 4 && strcmp(argv[4], "synthetic") == 0;
    /* The coverage check only applies to the synthetic stream built to exercise
     * every drop path; a recording runs the other four. */
    if (synthetic) return cmocka_run_group_tests_name("target_replay_synthetic", tests, NULL, NULL);
    return _cmocka_run_group_tests("target_replay_recorded", tests, sizeof tests / sizeof tests[0] - 1, NULL, NULL);
}
