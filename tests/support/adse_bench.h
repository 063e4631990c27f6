/*
 * adse_bench.h - what the host benchmarks share (header only): a monotonic
 * clock in seconds and a qsort comparator for the medians they print.
 */
#ifndef ADSE_BENCH_H
#define ADSE_BENCH_H

#include <time.h>

static inline double adse_bench_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* qsort comparator of doubles, ascending. */
static inline int adse_bench_by_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif /* ADSE_BENCH_H */
