/*
 * outfile.h - output files that cannot be lost or redirected, for every
 * host_sim program that writes (host_sim run, adse_replay, adse_lcmlog2csv).
 *
 *   paths     built with hs_path_join and checked with hs_path_check: a path of
 *             PATH_MAX (4096) characters or more, or a component longer than
 *             NAME_MAX (255), is an error naming it, never a truncated name.
 *   files     DIR/NAME is written as DIR/.NAME.<pid>.<16 hex digits>.tmp, a name
 *             of its own per run and file (random digits from /dev/urandom),
 *             created with O_CREAT|O_EXCL|O_NOFOLLOW, mode 0644 less the umask:
 *             a file or symbolic link planted at that name is never opened
 *             (another name is drawn). It is renamed onto DIR/NAME when complete
 *             (rename(2): atomic, and a link at NAME is replaced, not followed)
 *             and removed on every failure path, on SIGINT and SIGTERM too
 *             (cleanup.h).
 *   folders   one run at a time: DIR/.adse.lock, opened O_NOFOLLOW and held with
 *             flock(LOCK_EX | LOCK_NB); a second run is refused (its message names
 *             the holder's pid). The kernel drops the lock when its holder dies,
 *             however it dies, so a stale file is no lock: a crashed run needs no
 *             cleaning up, the next run takes the folder. The holder removes the
 *             file when it ends (and a run that took the lock on a file being
 *             removed sees that and takes it again).
 * Messages name the path (a very long one shortened in the middle) and the reason.
 */
#ifndef HS_OUTFILE_H
#define HS_OUTFILE_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#define HS_PATH_MAX PATH_MAX
#define HS_LOCK_NAME ".adse.lock"
#define HS_TMP_EXTRA 32 /* the leading dot and ".<pid>.<16 hex>.tmp": NAME may have NAME_MAX less this */

typedef struct {
    char path[HS_PATH_MAX], tmp[HS_PATH_MAX];
    FILE *f;   /* open for writing, NULL once finished */
    int slot;  /* in the cleanup table, -1: none */
    bool live; /* the temporary file exists */
} hs_outfile_t;

typedef struct {
    char path[HS_PATH_MAX];
    int fd, slot;
} hs_dirlock_t;

/* p as it goes into a message: as is, or its start and end around "..." when long (buf: >= 128). */
const char *hs_path_show(const char *p, char *buf, size_t n);

/* 0 when path fits PATH_MAX and every component NAME_MAX (name_extra more for the last one), else
 * -1 with the reason in err ("... characters, the most is ..."). */
int hs_path_check(const char *path, size_t name_extra, char *err, size_t errlen);

/* dir/name into buf (n bytes), checked as hs_path_check (name_extra for the last component). */
int hs_path_join(char *buf, size_t n, const char *dir, const char *name, size_t name_extra, char *err, size_t errlen);

/* dir is (made when missing, with its parents if parents; *made set when it was made) a folder
 * this process can write to. -1 with the reason. */
int hs_dir_ready(const char *dir, bool parents, bool *made, char *err, size_t errlen);

/* path can be created or replaced: not a folder, nor anything but a regular file or a link,
 * its folder exists and is writable. -1 with the reason. */
int hs_file_ready(const char *path, char *err, size_t errlen);

/* A new temporary file for path (see above), open for writing. -1 with the reason. */
int hs_outfile_open(hs_outfile_t *o, const char *path, char *err, size_t errlen);
/* The file as a path another writer can open by itself: "/proc/self/fd/N" (Linux), which is
 * the temporary file itself, whatever happens to its name meanwhile. */
int hs_outfile_fdpath(const hs_outfile_t *o, char *buf, size_t n);
/* Close it (every write checked): 0, or -1 with the reason (the file is still to be discarded). */
int hs_outfile_finish(hs_outfile_t *o, char *err, size_t errlen);
/* Rename the finished file onto its path: 0, or -1 with the reason (then removed). */
int hs_outfile_place(hs_outfile_t *o, char *err, size_t errlen);
/* Close and remove it, whatever was reached (nothing when never opened, or placed). */
void hs_outfile_discard(hs_outfile_t *o);
/* finish + place o[0..n): all placed, or (first failure: its reason in err) none left behind
 * but those already placed. NULL entries are skipped. */
int hs_outfiles_commit(hs_outfile_t *const *o, int n, char *err, size_t errlen);

/* Take dir's lock: 0, 1 when another process holds it (err: who), -1 on another error. */
int hs_dirlock_take(hs_dirlock_t *l, const char *dir, char *err, size_t errlen);
/* Remove the lock file and let go (nothing when not taken). */
void hs_dirlock_release(hs_dirlock_t *l);

#endif /* HS_OUTFILE_H */
