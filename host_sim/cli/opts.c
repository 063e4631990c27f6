/*
 * opts.c - table-driven option parsing (see opts.h).
 */
#include "opts.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HELP_COL 23 /* width of the option column in --help */
#ifndef ADSE_VERSION
#define ADSE_VERSION "unknown" /* the build passes the Makefile's VERSION */
#endif

const char *hs_version(void) { return ADSE_VERSION; }

static int parse_uint(const char *s, unsigned long long max, unsigned long long *out)
{
    char *end;
    unsigned long long v;
    if (s == NULL || *s == '\0' || *s == '-') return -1;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0' || v > max) return -1;
    *out = v;
    return 0;
}

static int parse_seconds(const char *s, double max, double *out)
{
    char *end;
    double v;
    if (s == NULL || *s == '\0') return -1;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || *end != '\0' || !isfinite(v) || v <= 0.0 || v > max) return -1;
    *out = v;
    return 0;
}

static int parse_choice(const char *s, const char *const *choices, const char **out)
{
    int k;
    for (k = 0; choices[k] != NULL; ++k) {
        if (strcmp(s, choices[k]) == 0) {
            *out = choices[k];
            return 0;
        }
    }
    return -1;
}

static const hs_opt_t *find(const hs_opts_t *t, const char *name)
{
    int k;
    for (k = 0; k < t->n_opt; ++k) {
        if (strcmp(t->opt[k].name, name) == 0) return &t->opt[k];
    }
    return NULL;
}

/* The argument v of option o into its destination; -1 when it does not parse. */
static int store(const hs_opt_t *o, const char *v)
{
    switch (o->kind) {
    case HS_OPT_STRING: *(const char **)o->dst = v; return 0;
    case HS_OPT_UINT: return parse_uint(v, o->max_u, o->dst);
    case HS_OPT_SECONDS: return parse_seconds(v, o->max_s, o->dst);
    case HS_OPT_CHOICE: return parse_choice(v, o->choices, o->dst);
    case HS_OPT_FLAG:
    case HS_OPT_HELP: break;
    }
    return -1;
}

static int complain(const hs_opts_t *t, const char *fmt, const char *arg)
{
    fprintf(stderr, "%s: ", t->who);
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n");
    return HS_OPTS_USAGE;
}

int hs_opts_parse(const hs_opts_t *t, int argc, char **argv, int *n_pos)
{
    int k, np = 0;
    for (k = 0; k < argc; ++k) {
        const char *a = argv[k], *v = k + 1 < argc ? argv[k + 1] : NULL;
        const hs_opt_t *o = a[0] == '-' ? find(t, a) : NULL;
        if (o == NULL && strcmp(a, "--version") == 0) {
            printf("%s %s\n", t->prog, ADSE_VERSION);
            return HS_OPTS_HELP;
        }
        if (o == NULL && a[0] != '-' && t->pos != NULL && np < t->max_pos) {
            t->pos[np++] = a;
            continue;
        }
        if (o == NULL) return complain(t, v == NULL && t->unknown_last != NULL ? t->unknown_last : t->unknown, a);
        if (o->kind == HS_OPT_HELP) {
            hs_opts_help(t, stdout);
            return HS_OPTS_HELP;
        }
        if (o->seen != NULL) *o->seen = true;
        if (o->kind == HS_OPT_FLAG) {
            *(bool *)o->dst = true;
            continue;
        }
        if (v == NULL) return complain(t, t->incomplete, a);
        if (store(o, v) != 0) {
            fprintf(stderr, "%s: %s '%s': expected %s\n", t->prog, a, v, o->expect);
            return HS_OPTS_USAGE;
        }
        ++k;
    }
    if (n_pos != NULL) *n_pos = np;
    return HS_OPTS_OK;
}

/* text's lines, the first after col (already printed, len characters), the rest indented to the help column */
static void print_lines(FILE *f, const char *text, int len)
{
    const char *s = text;
    for (;;) {
        const char *nl = strchr(s, '\n');
        const int n = nl != NULL ? (int)(nl - s) : (int)strlen(s);
        fprintf(f, "%*s%.*s\n", len < HELP_COL + 2 ? HELP_COL + 2 - len : 1, "", n, s);
        if (nl == NULL) break;
        s = nl + 1;
        len = 0;
    }
}

void hs_opts_help(const hs_opts_t *t, FILE *f)
{
    int k;
    fputs(t->usage, f);
    for (k = 0; k < t->n_opt; ++k) {
        const hs_opt_t *o = &t->opt[k];
        int len;
        if (o->help == NULL) continue; /* an alias, listed with its option */
        len = fprintf(f, "  %s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
        print_lines(f, o->help, len);
    }
    print_lines(f, "print the version and exit", fprintf(f, "  --version"));
    if (t->footer != NULL) fputs(t->footer, f);
}
