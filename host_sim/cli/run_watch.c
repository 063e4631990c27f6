/*
 * run_watch.c - progress on stderr (see run_watch.h).
 */
#include "run_watch.h"

#include <string.h>
#include <time.h>
#include <unistd.h>

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void hs_progress_init(hs_progress_t *p, FILE *f, const char *name, int64_t tick_us, bool quiet, double every_s)
{
    memset(p, 0, sizeof *p);
    p->f = f;
    p->name = name;
    p->tick_s = (double)tick_us * 1e-6;
    p->quiet = quiet;
    p->tty = isatty(fileno(f)) != 0;
    p->first = every_s > 0.0 ? every_s : p->tty ? 2.0 : 10.0;
    p->every = every_s > 0.0 ? every_s : p->tty ? 0.5 : 10.0;
    p->t0 = wall_now();
    p->next = p->t0 + p->first;
}

void hs_progress_tick(void *ctx, int64_t k, int64_t n_ticks)
{
    hs_progress_t *p = ctx;
    const double now = wall_now(), t = (double)k * p->tick_s, T = (double)n_ticks * p->tick_s;
    const double frac = n_ticks > 0 ? (double)k / (double)n_ticks : 1.0, wall = now - p->t0;
    if (p->quiet || now < p->next) return;
    p->next = now + p->every;
    fprintf(p->f, "%shost_sim: %s t = %.1f / %.1f s (%.0f%%), wall %.1f s", p->tty ? "\r" : "", p->name, t, T,
            100.0 * frac, wall);
    if (frac > 0.0) fprintf(p->f, ", ~%.0f s left", wall * (1.0 - frac) / frac);
    fputs(p->tty ? "\033[K" : "\n", p->f);
    fflush(p->f);
    p->shown = true;
}

void hs_progress_done(hs_progress_t *p)
{
    if (p->tty && p->shown) fputs("\r\033[K", p->f);
    fflush(p->f);
}
