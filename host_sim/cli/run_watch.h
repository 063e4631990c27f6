/*
 * run_watch.h - what `host_sim run` tells you while it runs: a progress line
 * on stderr for runs longer than a moment: on a terminal one line redrawn in
 * place (first after 2 s, then every 0.5 s), else a plain line every 10 s
 * (--progress S: every S seconds from the first S; --quiet: none). How it
 * stops on SIGINT and SIGTERM: cleanup.h.
 */
#ifndef HS_RUN_WATCH_H
#define HS_RUN_WATCH_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

typedef struct {
    const char *name; /* the scenario */
    double tick_s;
    double t0, next; /* wall clock: start, next line due */
    double first, every;
    bool tty, shown, quiet;
    FILE *f;
} hs_progress_t;

/* every_s > 0: --progress S, else the defaults above. */
void hs_progress_init(hs_progress_t *p, FILE *f, const char *name, int64_t tick_us, bool quiet, double every_s);
/* The world's progress hook (ctx: an hs_progress_t). */
void hs_progress_tick(void *ctx, int64_t k, int64_t n_ticks);
/* After the run: a terminal's line is cleared. */
void hs_progress_done(hs_progress_t *p);

#endif /* HS_RUN_WATCH_H */
