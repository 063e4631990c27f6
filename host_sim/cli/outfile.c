/*
 * outfile.c - output files that cannot be lost or redirected (see outfile.h).
 */
#define _DEFAULT_SOURCE /* NOLINT(bugprone-reserved-identifier): flock(2) is BSD, not POSIX */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cleanup.h"

#define SHOW 160 /* a path longer than this is shortened in messages */

const char *hs_path_show(const char *p, char *buf, size_t n)
{
    const size_t len = strlen(p);
    if (len <= SHOW || n < 128) return p;
    snprintf(buf, n, "%.60s...(%zu characters)...%s", p, len, p + len - 50);
    return buf;
}

int hs_path_check(const char *path, size_t name_extra, char *err, size_t errlen)
{
    const size_t len = strlen(path);
    const char *c = path, *end;
    char s[SHOW + 64];
    if (len == 0) {
        snprintf(err, errlen, "'': an empty path");
        return -1;
    }
    if (len + 1 > HS_PATH_MAX) {
        snprintf(err, errlen, "'%s': the path is %zu characters long, the most is %d (PATH_MAX - 1)",
                 hs_path_show(path, s, sizeof s), len, HS_PATH_MAX - 1);
        return -1;
    }
    for (; *c != '\0'; c = *end != '\0' ? end + 1 : end) {
        const size_t most = (size_t)NAME_MAX - name_extra;
        end = strchr(c, '/');
        if (end == NULL) end = c + strlen(c);
        if ((size_t)(end - c) > (*end == '\0' ? most : (size_t)NAME_MAX)) {
            snprintf(err, errlen, "'%s': a name in it is %zu characters long, the most is %zu (NAME_MAX%s)",
                     hs_path_show(path, s, sizeof s), (size_t)(end - c), *end == '\0' ? most : (size_t)NAME_MAX,
                     *end == '\0' && name_extra > 0 ? ", less room for the temporary name's suffix" : "");
            return -1;
        }
    }
    return 0;
}

int hs_path_join(char *buf, size_t n, const char *dir, const char *name, size_t name_extra, char *err, size_t errlen)
{
    const int k = snprintf(buf, n, "%s/%s", dir, name);
    char s[SHOW + 64];
    if (k < 0 || (size_t)k >= n) {
        snprintf(err, errlen, "'%s' and '%s': the path is %d characters long, the most is %zu",
                 hs_path_show(dir, s, sizeof s), name, k, n - 1);
        return -1;
    }
    return hs_path_check(buf, name_extra, err, errlen);
}

/* mkdir -p (mode 0777 less the umask) */
static int mkdir_p(const char *path)
{
    char buf[HS_PATH_MAX];
    size_t k, n = strlen(path);
    if (n == 0 || n >= sizeof buf) return -1;
    memcpy(buf, path, n + 1);
    for (k = 1; k <= n; ++k) {
        if (buf[k] == '/' || buf[k] == '\0') {
            const char c = buf[k];
            buf[k] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            buf[k] = c;
        }
    }
    return 0;
}

int hs_dir_ready(const char *dir, bool parents, bool *made, char *err, size_t errlen)
{
    struct stat st;
    char s[SHOW + 64];
    if (made != NULL) *made = false;
    if (hs_path_check(dir, 0, err, errlen) != 0) return -1;
    if (stat(dir, &st) != 0) {
        if (errno != ENOENT || (parents ? mkdir_p(dir) : mkdir(dir, 0777)) != 0) {
            snprintf(err, errlen, "'%s': cannot create or write to this folder (%s)", hs_path_show(dir, s, sizeof s),
                     strerror(errno));
            return -1;
        }
        if (made != NULL) *made = true;
    } else if (!S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "'%s': not a folder", hs_path_show(dir, s, sizeof s));
        return -1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        snprintf(err, errlen, "'%s': cannot create or write to this folder (%s)", hs_path_show(dir, s, sizeof s),
                 strerror(errno));
        return -1;
    }
    return 0;
}

int hs_file_ready(const char *path, char *err, size_t errlen)
{
    const char *slash = strrchr(path, '/');
    char dir[HS_PATH_MAX], s[SHOW + 64];
    struct stat st;
    if (hs_path_check(path, HS_TMP_EXTRA, err, errlen) != 0) return -1;
    if (slash != NULL && slash[1] == '\0') {
        snprintf(err, errlen, "'%s': names a folder (it ends in '/'), expected a file",
                 hs_path_show(path, s, sizeof s));
        return -1;
    }
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "'%s': %s, expected a file name", hs_path_show(path, s, sizeof s),
                 S_ISDIR(st.st_mode) ? "is a folder" : "exists and is not a regular file");
        return -1;
    }
    if (slash == NULL)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        const bool missing = stat(dir, &st) != 0;
        snprintf(err, errlen, "'%s': its folder '%s' %s", hs_path_show(path, s, sizeof s), dir,
                 missing ? "does not exist" : "is not a folder");
        return -1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        snprintf(err, errlen, "'%s': cannot write to its folder '%s' (%s)", hs_path_show(path, s, sizeof s), dir,
                 strerror(errno));
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------------------------------ temporary files */

/* 64 bits for a temporary name: /dev/urandom, mixed with the clock and a count (never the same twice here) */
static unsigned long long random64(void)
{
    static unsigned long long count;
    unsigned long long x = 0;
    struct timespec ts;
    const int fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        if (read(fd, &x, sizeof x) != (ssize_t)sizeof x) x = 0;
        (void)close(fd);
    }
    clock_gettime(CLOCK_REALTIME, &ts);
    return x ^ ((unsigned long long)ts.tv_nsec << 21) ^ (++count * 0x9E3779B97F4A7C15ull);
}

int hs_outfile_open(hs_outfile_t *o, const char *path, char *err, size_t errlen)
{
    const char *slash = strrchr(path, '/');
    const int dn = slash != NULL ? (int)(slash - path) + 1 : 0;
    char s[SHOW + 64];
    int k, fd = -1, e = 0;
    o->f = NULL;
    o->slot = -1;
    o->live = false;
    o->tmp[0] = '\0';
    if (hs_path_check(path, HS_TMP_EXTRA, err, errlen) != 0) return -1;
    snprintf(o->path, sizeof o->path, "%s", path);
    for (k = 0; k < 16 && fd < 0; ++k) { /* a name that exists (planted, or a collision) is never opened */
        snprintf(o->tmp, sizeof o->tmp, "%.*s.%s.%ld.%016llx.tmp", dn, path, path + dn, (long)getpid(), random64());
        o->slot = hs_cleanup_add(o->tmp, false); /* before it exists: a signal right after open removes it */
        if (o->slot < 0) {
            snprintf(err, errlen, "'%s': too many temporary files at once", hs_path_show(path, s, sizeof s));
            return -1;
        }
        fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        e = errno;
        if (fd < 0) {
            hs_cleanup_drop(o->slot);
            o->slot = -1;
            if (e != EEXIST) break;
        }
    }
    if (fd < 0) {
        snprintf(err, errlen, "cannot create '%s' (%s)", hs_path_show(o->tmp, s, sizeof s), strerror(e));
        return -1;
    }
    o->live = true;
    o->f = fdopen(fd, "w");
    if (o->f == NULL) {
        e = errno;
        (void)close(fd);
        hs_outfile_discard(o);
        snprintf(err, errlen, "cannot write '%s' (%s)", hs_path_show(o->tmp, s, sizeof s), strerror(e));
        return -1;
    }
    return 0;
}

int hs_outfile_fdpath(const hs_outfile_t *o, char *buf, size_t n)
{
    const int k = o->f != NULL ? snprintf(buf, n, "/proc/self/fd/%d", fileno(o->f)) : -1;
    return k > 0 && (size_t)k < n ? 0 : -1;
}

int hs_outfile_finish(hs_outfile_t *o, char *err, size_t errlen)
{
    char s[SHOW + 64];
    int bad, e;
    if (o->f == NULL) return 0;
    errno = 0;
    bad = fflush(o->f) != 0 || ferror(o->f);
    e = errno;
    if (fclose(o->f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    o->f = NULL;
    if (!bad) return 0;
    snprintf(err, errlen, "writing '%s' failed (%s)", hs_path_show(o->tmp, s, sizeof s),
             e != 0 ? strerror(e) : "a write error");
    return -1;
}

int hs_outfile_place(hs_outfile_t *o, char *err, size_t errlen)
{
    char s[SHOW + 64], t[SHOW + 64];
    if (!o->live) return 0;
    if (rename(o->tmp, o->path) != 0) {
        snprintf(err, errlen, "cannot rename '%s' to '%s' (%s)", hs_path_show(o->tmp, s, sizeof s),
                 hs_path_show(o->path, t, sizeof t), strerror(errno));
        hs_outfile_discard(o);
        return -1;
    }
    o->live = false;
    hs_cleanup_drop(o->slot);
    o->slot = -1;
    return 0;
}

void hs_outfile_discard(hs_outfile_t *o)
{
    if (o->f != NULL) (void)fclose(o->f);
    o->f = NULL;
    if (o->live) (void)unlink(o->tmp);
    o->live = false;
    hs_cleanup_drop(o->slot);
    o->slot = -1;
}

int hs_outfiles_commit(hs_outfile_t *const *o, int n, char *err, size_t errlen)
{
    int k, rc = 0;
    for (k = 0; k < n; ++k)
        if (o[k] != NULL && hs_outfile_finish(o[k], err, errlen) != 0 && rc == 0) rc = -1;
    for (k = 0; k < n && rc == 0; ++k)
        if (o[k] != NULL && hs_outfile_place(o[k], err, errlen) != 0) rc = -1;
    for (k = 0; k < n; ++k)
        if (o[k] != NULL) hs_outfile_discard(o[k]); /* after a failure: the ones not placed */
    return rc;
}

/* ------------------------------------------------------------------------------------------ the folder lock */

/* "pid N" from the lock file, or "another process" */
static void holder(int fd, char *buf, size_t n)
{
    char b[24];
    const ssize_t k = pread(fd, b, sizeof b - 1, 0);
    long pid = 0;
    int i;
    for (i = 0; i < (int)k && b[i] >= '0' && b[i] <= '9' && pid < 100000000L; ++i) pid = 10 * pid + (b[i] - '0');
    if (pid > 0)
        snprintf(buf, n, "the run of pid %ld", pid);
    else
        snprintf(buf, n, "another process");
}

/* fd holds the lock: is it the file at path (not one removed meanwhile), and a lock file of this user? */
static int lock_is_ours(int fd, const char *path, char *err, size_t errlen)
{
    struct stat a, b;
    char s[SHOW + 64];
    if (fstat(fd, &a) != 0 || lstat(path, &b) != 0 || a.st_dev != b.st_dev || a.st_ino != b.st_ino) return 1;
    if (!S_ISREG(a.st_mode) || a.st_nlink != 1 || a.st_uid != geteuid()) {
        snprintf(err, errlen, "'%s' is not a lock file of this user (%s): remove it", hs_path_show(path, s, sizeof s),
                 !S_ISREG(a.st_mode) ? "not a regular file"
                 : a.st_nlink != 1   ? "it has other names"
                                     : "another owner");
        return -1;
    }
    return 0;
}

int hs_dirlock_take(hs_dirlock_t *l, const char *dir, char *err, size_t errlen)
{
    char s[SHOW + 64], who[64], pid[24];
    int tries;
    l->fd = l->slot = -1;
    if (hs_path_join(l->path, sizeof l->path, dir, HS_LOCK_NAME, 0, err, errlen) != 0) return -1;
    for (tries = 0; tries < 8; ++tries) {
        const int fd = open(l->path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
        int e, own;
        if (fd < 0) {
            e = errno;
            snprintf(err, errlen, "cannot open the lock '%s' (%s)", hs_path_show(l->path, s, sizeof s),
                     e == ELOOP ? "a symbolic link is there: remove it" : strerror(e));
            return -1;
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            e = errno;
            holder(fd, who, sizeof who);
            (void)close(fd);
            if (e == EWOULDBLOCK) {
                snprintf(err, errlen, "in use by %s (it holds '%s'): wait for it to end, or give another folder", who,
                         hs_path_show(l->path, s, sizeof s));
                return 1;
            }
            snprintf(err, errlen, "cannot lock '%s' (%s)", hs_path_show(l->path, s, sizeof s), strerror(e));
            return -1;
        }
        own = lock_is_ours(fd, l->path, err, errlen);
        if (own == 0) {
            const int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            l->fd = fd;
            l->slot = hs_cleanup_add(l->path, false);
            const bool noted = ftruncate(fd, 0) == 0 && write(fd, pid, (size_t)n) == (ssize_t)n;
            (void)noted; /* the pid is only for the messages of a run refused */
            return 0;
        }
        (void)close(fd);
        if (own < 0) return -1;
        /* own > 0: the file was removed (its holder ended) or replaced meanwhile: take the one there now */
    }
    snprintf(err, errlen, "cannot take the lock '%s': it keeps being replaced", hs_path_show(l->path, s, sizeof s));
    return -1;
}

void hs_dirlock_release(hs_dirlock_t *l)
{
    if (l->fd < 0) return;
    (void)unlink(l->path); /* while it is held: whoever waits on this file sees it removed and starts again */
    hs_cleanup_drop(l->slot);
    (void)close(l->fd);
    l->fd = l->slot = -1;
}
