/*
 * run_watch.h - what `host_sim run` tells you while it runs, and how it stops:
 *   progress  a line on stderr for runs longer than a moment: on a terminal one
 *             line redrawn in place (first after 2 s, then every 0.5 s), else a
 *             plain line every 10 s (--progress S: every S seconds from the first
 *             S; --quiet: none);
 *   signals   SIGINT and SIGTERM set a flag the scheduler reads before each tick
 *             (world.h, opts.stop): the run ends as a failed one, its temporary
 *             files are removed, and it exits 128 + the signal (130, 143). A
 *             second signal of the same kind kills at once (the default action).
 */
#ifndef HS_RUN_WATCH_H
#define HS_RUN_WATCH_H

#include <signal.h>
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

/* SIGINT and SIGTERM from now on set the flag hs_stop_flag() points at (once each, SA_RESETHAND). */
void hs_signals_catch(void);
const volatile sig_atomic_t *hs_stop_flag(void);
/* The signal that stopped the run (0: none) and its name ("SIGINT"). */
int hs_stop_signal(void);
const char *hs_signal_name(int sig);

#endif /* HS_RUN_WATCH_H */
