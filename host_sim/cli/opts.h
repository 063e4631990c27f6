/*
 * opts.h - the one command-line option parser of the host_sim programs
 * (host_sim run, adse_agent, adse_replay, adse_lcmlog2csv): each option is
 * one row of a table (name, argument kind, destination, help text), and
 * --help is printed from the same table.
 *
 * Errors name the option, the value and what was expected:
 *   "PROG: --seed 'abc': expected an integer in [0, 4294967295]"
 * and every program exits 2 on them (bad usage).
 */
#ifndef HS_OPTS_H
#define HS_OPTS_H

#include <stdbool.h>
#include <stdio.h>

typedef enum {
    HS_OPT_FLAG,    /* no argument: *(bool *)dst = true */
    HS_OPT_STRING,  /* *(const char **)dst = the argument */
    HS_OPT_UINT,    /* *(unsigned long long *)dst: decimal, no sign, in [0, max_u] */
    HS_OPT_SECONDS, /* *(double *)dst: finite, in (0, max_s] */
    HS_OPT_CHOICE,  /* *(const char **)dst: one of choices */
    HS_OPT_HELP     /* print the help to stdout: hs_opts_parse returns HS_OPTS_HELP */
} hs_opt_kind_t;

typedef struct {
    const char *name; /* "--seed" */
    hs_opt_kind_t kind;
    void *dst;                  /* as the kind says; NULL for HS_OPT_HELP */
    bool *seen;                 /* set true when given; NULL: not tracked */
    const char *arg;            /* the argument in --help ("N", "FILE"); NULL: none */
    const char *help;           /* one or more lines, '\n' between them */
    const char *expect;         /* UINT, SECONDS, CHOICE: "an integer in [0, 4294967295]" */
    unsigned long long max_u;   /* UINT */
    double max_s;               /* SECONDS */
    const char *const *choices; /* CHOICE, NULL-terminated */
} hs_opt_t;

typedef struct {
    const char *prog;         /* value errors: "PROG: --name 'value': expected ..." */
    const char *who;          /* unknown options: "WHO: " + unknown */
    const char *unknown;      /* an unknown option, one %s for it */
    const char *unknown_last; /* an unknown option as the last argument, NULL: as unknown */
    const char *incomplete;   /* a known option without its argument, one %s */
    const char *usage;        /* --help: before the options */
    const char *footer;       /* --help: after them, NULL: nothing */
    const hs_opt_t *opt;
    int n_opt;
    const char **pos; /* positional arguments go here, NULL: none allowed */
    int max_pos;
} hs_opts_t;

enum { HS_OPTS_OK = 0, HS_OPTS_HELP = 1, HS_OPTS_USAGE = 2 };

/* The exit codes of every host_sim program: 0 ok, 1 failed, 2 bad usage or input. */
#define HS_EXIT_FAIL 1
#define HS_EXIT_USAGE 2

/*
 * Parse argv[0..argc) (no program name) against t. HS_OPTS_OK; HS_OPTS_HELP
 * after printing the help to stdout; HS_OPTS_USAGE after printing why to
 * stderr. The number of positional arguments in *n_pos (may be NULL).
 */
int hs_opts_parse(const hs_opts_t *t, int argc, char **argv, int *n_pos);
/* (--version prints "PROG VERSION" to stdout and returns HS_OPTS_HELP.) */

/* The programs' version ("0.1.0", the Makefile's VERSION); every parser answers --version with it. */
const char *hs_version(void);

/* The help text: usage, one line per option row (and its continuation lines), footer. */
void hs_opts_help(const hs_opts_t *t, FILE *f);

#endif /* HS_OPTS_H */
