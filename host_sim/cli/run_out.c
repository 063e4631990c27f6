/*
 * run_out.c - the output files of one run (see run_out.h).
 */
#include "run_out.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "eventlog.h"
#include "opts.h"

#define ERR_MAX (2 * HS_PATH_MAX)
#define MIB (1024.0 * 1024.0)
#define GIB (1024.0 * MIB)

static void init(hs_run_out_t *o)
{
    hs_outfile_t *const f[5] = {&o->csv, &o->traj, &o->sum, &o->rec, &o->log};
    int k;
    memset(o, 0, sizeof *o);
    o->lock.fd = o->lock.slot = -1;
    for (k = 0; k < 5; ++k) f[k]->slot = -1;
}

/* n bytes as "12.3 GiB" or "456.7 MiB" */
static const char *size_str(double n, char *buf, size_t len)
{
    if (n >= GIB)
        snprintf(buf, len, "%.1f GiB", n / GIB);
    else
        snprintf(buf, len, "%.1f MiB", n / MIB);
    return buf;
}

/* A warning before a run writes a log over the threshold: how big, and how much room there is. */
static void warn_log_size(const hs_run_args_t *a, int n_agents, int64_t n_ticks, double duration_s)
{
    const double bytes = (double)hs_evlog_projected_bytes(n_agents, n_ticks);
    const char *slash = strrchr(a->lcm_log, '/');
    char dir[HS_PATH_MAX], s1[32], s2[32], s3[32];
    struct statvfs fs;
    if (a->log_warn_mib == 0 || bytes <= (double)a->log_warn_mib * MIB) return;
    fprintf(stderr,
            "%s: warning: --lcm-log '%s' will be about %s (%.0f bytes: %s per simulated second, %d agents, %g s), "
            "over --lcm-log-warn %llu MiB",
            a->prog, a->lcm_log, size_str(bytes, s1, sizeof s1), bytes, size_str(bytes / duration_s, s2, sizeof s2),
            n_agents, duration_s, a->log_warn_mib);
    if (slash == NULL)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", slash == a->lcm_log ? 1 : (int)(slash - a->lcm_log), a->lcm_log);
    if (statvfs(dir, &fs) == 0) {
        const double avail = (double)fs.f_bavail * (double)fs.f_frsize;
        fprintf(stderr, "; its file system has %s free%s", size_str(avail, s3, sizeof s3),
                avail < bytes ? ": the log will not fit" : "");
    }
    fprintf(stderr, "\n");
}

static int refuse(const hs_run_args_t *a, const char *opt, const char *path, const char *why)
{
    if (path != NULL)
        fprintf(stderr, "%s: %s '%s': %s\n", a->prog, opt, path, why);
    else
        fprintf(stderr, "%s: %s %s\n", a->prog, opt, why); /* why starts with the path */
    return HS_EXIT_USAGE;
}

/* A file written through a temporary beside it (outfile.c: PATH.<pid>.<16 hex>.tmp, made in a PATH_MAX
 * buffer): PATH must leave room for that suffix, or the temporary's name is cut short (before: an --out
 * of 4,078 characters ran with temporaries named ".timeseries.csv." and ".trajectories.cs"). */
static int tmp_room(const char *path, char *err)
{
    char s[HS_PATH_MAX];
    const size_t len = strlen(path);
    if (len + HS_TMP_EXTRA < HS_PATH_MAX) return 0;
    snprintf(err, ERR_MAX,
             "'%s': the path is %zu characters long, the most is %d (PATH_MAX - 1, less room for "
             "the temporary name's suffix)",
             hs_path_show(path, s, sizeof s), len, HS_PATH_MAX - 1 - HS_TMP_EXTRA);
    return -1;
}

/* The folder's files (their paths checked before anything is made). */
static int plan(hs_run_out_t *o, const hs_run_args_t *a, const char *name, char (*path)[HS_PATH_MAX], char *err)
{
    static const char *const files[3] = {"timeseries.csv", "trajectories.csv", "summary.json"};
    char rec[64];
    int k;
    if (a->out != NULL)
        snprintf(o->dir, sizeof o->dir, "%.*s", (int)sizeof o->dir - 1, a->out);
    else
        snprintf(o->dir, sizeof o->dir, "out/%s", name); /* name: a safe name of at most 63 characters */
    if (hs_path_check(a->out != NULL ? a->out : o->dir, 0, err, ERR_MAX) != 0) return -1;
    snprintf(rec, sizeof rec, "replay_agent_%llu.adri", a->rec);
    for (k = 0; k < 4; ++k)
        if ((k < 3 || a->have_rec) &&
            (hs_path_join(path[k], HS_PATH_MAX, o->dir, k < 3 ? files[k] : rec, HS_TMP_EXTRA, err, ERR_MAX) != 0 ||
             tmp_room(path[k], err) != 0))
            return -1;
    return 0;
}

/* The temporary files, once the folder is there and locked. */
static int create(hs_run_out_t *o, const hs_run_args_t *a, char (*path)[HS_PATH_MAX], char *err)
{
    hs_outfile_t *const f[4] = {&o->csv, &o->traj, &o->sum, &o->rec};
    int k;
    for (k = 0; k < 4; ++k)
        if ((k < 3 || a->have_rec) && hs_outfile_open(f[k], path[k], err, ERR_MAX) != 0)
            return refuse(a, "--out", o->dir, err);
    o->have_rec = a->have_rec;
    if (o->have_rec && hs_outfile_fdpath(&o->rec, o->rec_fd, sizeof o->rec_fd) != 0)
        return refuse(a, "--out", o->dir, "cannot name the recording's temporary file");
    if (a->lcm_log != NULL) {
        if (hs_outfile_open(&o->log, a->lcm_log, err, ERR_MAX) != 0) return refuse(a, "--lcm-log", a->lcm_log, err);
        o->have_log = true;
    }
    return 0;
}

int hs_run_out_open(hs_run_out_t *o, const hs_run_args_t *a, const char *name, int n_agents, int64_t n_ticks,
                    double duration_s)
{
    char path[4][HS_PATH_MAX], err[ERR_MAX];
    bool made = false;
    int rc;
    init(o);
    if (plan(o, a, name, path, err) != 0) return refuse(a, "--out", NULL, err);
    if (a->lcm_log != NULL &&
        (hs_path_check(a->lcm_log, HS_TMP_EXTRA, err, sizeof err) != 0 || tmp_room(a->lcm_log, err) != 0))
        return refuse(a, "--lcm-log", NULL, err);
    if (hs_dir_ready(o->dir, true, &made, err, sizeof err) != 0) return refuse(a, "--out", NULL, err);
    rc = hs_dirlock_take(&o->lock, o->dir, err, sizeof err);
    if (rc != 0) {
        rc = refuse(a, "--out", o->dir, err);
    } else if (a->lcm_log != NULL && hs_file_ready(a->lcm_log, err, sizeof err) != 0) {
        rc = refuse(a, "--lcm-log", NULL, err);
    } else {
        rc = create(o, a, path, err);
    }
    if (rc != 0) {
        (void)hs_run_out_log(o, false, err, sizeof err);
        (void)hs_run_out_close(o, false, err, sizeof err);
        if (made) (void)rmdir(o->dir);
        return rc;
    }
    if (o->have_log && a->lcm_log != NULL) warn_log_size(a, n_agents, n_ticks, duration_s);
    return 0;
}

int hs_run_out_log(hs_run_out_t *o, bool keep, char *err, size_t errlen)
{
    hs_outfile_t *const f[1] = {&o->log};
    if (!o->have_log) return 0;
    o->have_log = false;
    if (keep) return hs_outfiles_commit(f, 1, err, errlen);
    hs_outfile_discard(&o->log);
    return 0;
}

/* link(2) never replaces: tmp under to, or EEXIST */
static int place_new(const hs_outfile_t *f, const char *to) { return link(f->tmp, to) == 0 ? 0 : errno; }

int hs_run_out_log_failed(hs_run_out_t *o, char *where, size_t wn, char *err, size_t errlen)
{
    char alt[HS_PATH_MAX];
    int e;
    if (!o->have_log) return 0;
    o->have_log = false;
    if (hs_outfile_finish(&o->log, err, errlen) != 0) {
        hs_outfile_discard(&o->log);
        return -1;
    }
    e = place_new(&o->log, o->log.path);
    snprintf(where, wn, "%s", o->log.path);
    if (e == EEXIST) {
        const int n = snprintf(alt, sizeof alt, "%s.failed-%ld", o->log.path, (long)getpid());
        e = n > 0 && (size_t)n < sizeof alt ? place_new(&o->log, alt) : ENAMETOOLONG;
        snprintf(where, wn, "%s", alt);
    }
    if (e != 0) snprintf(err, errlen, "keeping the failed run's LCM log at '%s' failed (%s)", where, strerror(e));
    hs_outfile_discard(&o->log); /* the temporary name; the log stays under its new one */
    return e == 0 ? 0 : -1;
}

int hs_run_out_close(hs_run_out_t *o, bool ok, char *err, size_t errlen)
{
    hs_outfile_t *const f[4] = {&o->csv, &o->traj, &o->sum, o->have_rec ? &o->rec : NULL};
    int k, rc = 0;
    if (ok) {
        rc = hs_outfiles_commit(f, 4, err, errlen);
    } else {
        for (k = 0; k < 4; ++k)
            if (f[k] != NULL) hs_outfile_discard(f[k]);
    }
    hs_dirlock_release(&o->lock);
    return rc;
}
