/*
 * test_outfile.c - the temporary files of every output (host_sim/cli/outfile.h) against an
 * attacker who wins the race: open(2) is wrapped (-Wl,--wrap=open), and the wrapper plants a
 * symbolic link to a victim file at the very temporary name the code is about to open, between
 * its choice of the name and the open. Issue 16: the temporary names were fixed and opened
 * through links, so a planted `.timeseries.csv.tmp` overwrote its target. Now each name is
 * random and opened O_CREAT | O_EXCL | O_NOFOLLOW: a name that exists is never opened, another
 * is drawn (16 tries), and the victim is never written. test_outputs.sh plants links at the old
 * names end to end; this test is the one that sees the flags and the race.
 */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <stdarg.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "adse_test.h"
#include "outfile.h"

int __real_open(const char *path, int flags, ...);
int __wrap_open(const char *path, int flags, ...);

static int plant;        /* links still to plant at the next temporary names */
static int n_tmp_opens;  /* opens of a temporary name */
static int bad_flags;    /* of those, opened without O_CREAT | O_EXCL | O_NOFOLLOW */
static char victim[512]; /* what a planted link points to */
static char planted[16][512];
static int n_planted;

static int is_tmp(const char *p)
{
    const size_t n = strlen(p);
    return n > 4 && strcmp(p + n - 4, ".tmp") == 0;
}

int __wrap_open(const char *path, int flags, ...)
{
    mode_t mode = 0;
    if ((flags & O_CREAT) != 0) {
        va_list ap;
        va_start(ap, flags);
        mode = (mode_t)va_arg(ap, int);
        va_end(ap);
    }
    if (is_tmp(path)) {
        n_tmp_opens++;
        if ((flags & (O_CREAT | O_EXCL | O_NOFOLLOW)) != (O_CREAT | O_EXCL | O_NOFOLLOW)) bad_flags++;
        if (plant > 0 && n_planted < 16 && symlink(victim, path) == 0) { /* the attacker wins the race */
            snprintf(planted[n_planted++], sizeof planted[0], "%s", path);
            plant--;
        }
    }
    return __real_open(path, flags, mode);
}

static char dir[256];

static int setup(void **state)
{
    FILE *f;
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/adse-test-outfile-XXXXXX");
    assert_non_null(mkdtemp(dir));
    snprintf(victim, sizeof victim, "%s/victim", dir);
    f = fopen(victim, "w");
    assert_non_null(f);
    fputs("precious\n", f);
    assert_int_equal(fclose(f), 0);
    plant = n_tmp_opens = bad_flags = n_planted = 0;
    return 0;
}

static int teardown(void **state)
{
    char p[600];
    int k;
    (void)state;
    for (k = 0; k < n_planted; ++k) (void)unlink(planted[k]);
    snprintf(p, sizeof p, "%s/out.csv", dir);
    (void)unlink(p);
    (void)unlink(victim);
    (void)rmdir(dir);
    return 0;
}

static void assert_file(const char *path, const char *want)
{
    char buf[64] = {0};
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_true(fread(buf, 1, sizeof buf - 1, f) == strlen(want));
    assert_int_equal(fclose(f), 0);
    assert_string_equal(buf, want);
}

/* One link planted at the chosen name: that name is refused (EEXIST), the next one is used, the
 * victim keeps its bytes and the output lands at its path. */
static void test_planted_link_not_followed(void **state)
{
    hs_outfile_t o;
    char err[512], path[600];
    struct stat st;
    (void)state;
    plant = 1;
    snprintf(path, sizeof path, "%s/out.csv", dir);
    assert_int_equal(hs_outfile_open(&o, path, err, sizeof err), 0);
    fputs("data\n", o.f);
    assert_int_equal(hs_outfile_finish(&o, err, sizeof err), 0);
    assert_int_equal(hs_outfile_place(&o, err, sizeof err), 0);
    assert_int_equal(n_planted, 1);
    assert_int_equal(n_tmp_opens, 2); /* the planted name, then a fresh one */
    assert_int_equal(bad_flags, 0);
    assert_file(victim, "precious\n");
    assert_file(path, "data\n");
    assert_int_equal(lstat(planted[0], &st), 0); /* the link is left alone, never written through */
    assert_true(S_ISLNK(st.st_mode));
}

/* Every name planted: after 16 tries it gives up with the reason, nothing written anywhere. */
static void test_every_name_planted(void **state)
{
    hs_outfile_t o;
    char err[512], path[600];
    (void)state;
    plant = 16;
    snprintf(path, sizeof path, "%s/out.csv", dir);
    assert_int_equal(hs_outfile_open(&o, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot create"));
    assert_non_null(strstr(err, "File exists"));
    assert_int_equal(n_tmp_opens, 16);
    assert_int_equal(bad_flags, 0);
    assert_file(victim, "precious\n");
    assert_int_equal(access(path, F_OK), -1);
}

/* Two outputs of one path in one process: two names, neither opened twice. */
static void test_two_writers_two_names(void **state)
{
    hs_outfile_t a, b;
    char err[512], path[600];
    (void)state;
    snprintf(path, sizeof path, "%s/out.csv", dir);
    assert_int_equal(hs_outfile_open(&a, path, err, sizeof err), 0);
    assert_int_equal(hs_outfile_open(&b, path, err, sizeof err), 0);
    assert_string_not_equal(a.tmp, b.tmp);
    hs_outfile_discard(&a);
    hs_outfile_discard(&b);
    assert_int_equal(access(a.tmp, F_OK), -1);
    assert_int_equal(access(b.tmp, F_OK), -1);
    assert_int_equal(bad_flags, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_planted_link_not_followed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_every_name_planted, setup, teardown),
        cmocka_unit_test_setup_teardown(test_two_writers_two_names, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
