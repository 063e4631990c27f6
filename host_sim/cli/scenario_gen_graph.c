/*
 * scenario_gen_graph.c - the generators' sensing graphs and CSV files (see
 * scenario_gen_int.h).
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scenario_gen_int.h"

#define CSV_MAX_ROWS 1000000
#define GEN_MAX_EDGES 10000000 /* directed; 80 MB of pairs */

/* obj's "path", relative to the directory of c->source. */
static int csv_path(hs_json_ctx_t *c, json_t *obj, const char *field, char *out, size_t len)
{
    const char *p = json_string_value(json_object_get(obj, "path")), *slash = strrchr(c->source, '/');
    int n;
    if (p == NULL || p[0] == '\0') return hs_json_fail(c, field, "missing (expected the path of a CSV file)");
    if (p[0] == '/' || slash == NULL)
        n = snprintf(out, len, "%s", p);
    else
        n = snprintf(out, len, "%.*s/%s", (int)(slash - c->source), c->source, p);
    if (n < 0 || (size_t)n >= len) return hs_json_fail(c, field, "\"%s\": path too long (at most %zu)", p, len - 1);
    return 0;
}

/* The numbers of one line into v[0 .. max_cols); their count, or -1 on a token that is not a number. */
static int parse_row(char *line, double *v, int max_cols)
{
    int n = 0;
    char *s = line;
    for (;;) {
        char *end;
        double x;
        while (*s == ' ' || *s == '\t') ++s;
        if (*s == '\0' || *s == '\n' || *s == '\r') return n;
        errno = 0;
        x = strtod(s, &end);
        if (end == s || errno != 0 || !isfinite(x) || n == max_cols) return -1;
        v[n++] = x;
        s = end;
        while (*s == ' ' || *s == '\t') ++s;
        if (*s == ',')
            ++s;
        else if (*s != '\0' && *s != '\n' && *s != '\r')
            return -1;
    }
}

static int is_skipped(const char *s, int first)
{
    while (*s == ' ' || *s == '\t') ++s;
    if (*s == '\0' || *s == '\n' || *s == '\r' || *s == '#') return 1;
    return first && !(*s == '-' || *s == '+' || *s == '.' || (*s >= '0' && *s <= '9'));
}

static int read_rows(hs_json_ctx_t *c, FILE *f, const char *path, const char *field, int min_cols, int max_cols,
                     double **vals, int *rows)
{
    char line[1024];
    int lineno = 0, first = 1, cap = 0, k;
    *vals = NULL;
    *rows = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        double v[8];
        int n;
        ++lineno;
        if (strchr(line, '\n') == NULL && !feof(f))
            return hs_json_fail(c, field, "%s line %d: longer than %zu characters", path, lineno, sizeof line - 1);
        if (is_skipped(line, first)) {
            first = 0;
            continue;
        }
        first = 0;
        n = parse_row(line, v, max_cols);
        if (n < min_cols)
            return hs_json_fail(c, field, "%s line %d: expected %d to %d numbers separated by commas", path, lineno,
                                min_cols, max_cols);
        if (*rows == CSV_MAX_ROWS) return hs_json_fail(c, field, "%s: more than %d rows", path, CSV_MAX_ROWS);
        if (*rows == cap) {
            double *g = realloc(*vals, (size_t)(cap = cap ? 2 * cap : 64) * (size_t)max_cols * sizeof *g);
            if (g == NULL) return hs_json_fail(c, field, "%s: out of memory", path);
            *vals = g;
        }
        for (k = 0; k < max_cols; ++k)
            (*vals)[(size_t)*rows * (size_t)max_cols + (size_t)k] = k < n ? v[k] : (double)NAN;
        ++*rows;
    }
    if (ferror(f)) return hs_json_fail(c, field, "%s: read error", path);
    return *rows > 0 ? 0 : hs_json_fail(c, field, "%s: no rows of numbers", path);
}

int hs_gen_read_csv(hs_json_ctx_t *c, json_t *obj, const char *field, int min_cols, int max_cols, double **vals,
                    int *rows)
{
    char path[1024];
    FILE *f;
    int rc;
    *vals = NULL;
    if (csv_path(c, obj, field, path, sizeof path)) return -1;
    { /* a regular file only: a FIFO or a device could block or never end */
        struct stat st;
        const int fd = open(path, O_RDONLY | O_NONBLOCK);
        if (fd < 0) return hs_json_fail(c, field, "%s: %s (expected a readable CSV file)", path, strerror(errno));
        if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
            close(fd);
            return hs_json_fail(c, field, "%s: not a regular file (expected a CSV file)", path);
        }
        f = fdopen(fd, "r");
        if (f == NULL) {
            close(fd);
            return hs_json_fail(c, field, "%s: %s", path, strerror(errno));
        }
    }
    rc = read_rows(c, f, path, field, min_cols, max_cols, vals, rows);
    fclose(f);
    if (rc) {
        free(*vals);
        *vals = NULL;
    }
    return rc;
}

int hs_gen_count_csv(hs_json_ctx_t *c, json_t *obj, const char *field, int *rows)
{
    double *v = NULL;
    const int rc = hs_gen_read_csv(c, obj, field, 3, 4, &v, rows);
    free(v);
    return rc;
}

/* ------------------------------------------------------------------ graphs */

typedef struct {
    hs_pair_t *e;
    int n, cap;
} elist_t;

static int push(elist_t *l, int i, int j)
{
    if (l->n == GEN_MAX_EDGES) return -1;
    if (l->n == l->cap) {
        const int cap = l->cap ? 2 * l->cap : 256;
        hs_pair_t *g = realloc(l->e, (size_t)cap * sizeof *g);
        if (g == NULL) return -1;
        l->e = g;
        l->cap = cap;
    }
    l->e[l->n].i = i;
    l->e[l->n].j = j;
    l->n++;
    return 0;
}

static int push_both(elist_t *l, int i, int j) { return push(l, i, j) || push(l, j, i); }

static double d2(const hs_gen_team_t *t, int i, int j)
{
    const double dx = t->p[j][0] - t->p[i][0], dy = t->p[j][1] - t->p[i][1], dz = t->p[j][2] - t->p[i][2];
    return dx * dx + dy * dy + dz * dz;
}

/* Each agent and its k nearest (ties: the lower index), both directions. O(N^2 k). */
static int graph_knn(elist_t *l, const hs_gen_team_t *t, int k)
{
    double *bd = malloc((size_t)k * sizeof *bd);
    int *bi = malloc((size_t)k * sizeof *bi), i, j, m, nb, rc = 0;
    if (bd == NULL || bi == NULL) rc = -1;
    for (i = 0; i < t->n && rc == 0; ++i) {
        for (nb = 0, j = 0; j < t->n; ++j) {
            const double d = d2(t, i, j);
            if (j == i || (nb == k && d >= bd[k - 1])) continue;
            for (m = nb < k ? nb++ : k - 1; m > 0 && bd[m - 1] > d; --m) {
                bd[m] = bd[m - 1];
                bi[m] = bi[m - 1];
            }
            bd[m] = d;
            bi[m] = j;
        }
        for (m = 0; m < nb && rc == 0; ++m) rc = push_both(l, i, bi[m]);
    }
    free(bd);
    free(bi);
    return rc;
}

static int by_pair(const void *a, const void *b)
{
    const hs_pair_t *u = a, *w = b;
    if (u->i != w->i) return u->i < w->i ? -1 : 1;
    return u->j < w->j ? -1 : (u->j > w->j);
}

/* Sorted, without repeats, into t. */
static void finish(elist_t *l, hs_gen_team_t *t)
{
    int k, m = 0;
    qsort(l->e, (size_t)l->n, sizeof *l->e, by_pair);
    for (k = 0; k < l->n; ++k)
        if (m == 0 || by_pair(&l->e[k], &l->e[m - 1]) != 0) l->e[m++] = l->e[k];
    t->edge = l->e;
    t->n_edges = m;
}

/* An edge list: rows "i, j" (agent indices), both directions unless "reciprocal": false. */
static int graph_csv(hs_json_ctx_t *c, json_t *g, elist_t *l, const hs_gen_team_t *t)
{
    double *v = NULL;
    bool both = true;
    int rows = 0, k, rc = 0;
    if (hs_json_get_bool(c, g, "reciprocal", "generate.graph.reciprocal", &both)) return -1;
    if (hs_gen_read_csv(c, g, "generate.graph.path", 2, 2, &v, &rows)) return -1;
    for (k = 0; k < rows && rc == 0; ++k) {
        const double a = v[2 * k], b = v[2 * k + 1];
        if (a != floor(a) || b != floor(b) || a < 0 || b < 0 || a >= t->n || b >= t->n || a == b) {
            rc = hs_json_fail(c, "generate.graph.path",
                              "row %d: [%g, %g]: expected two different agent indices in "
                              "[0, %d]",
                              k + 1, a, b, t->n - 1);
        } else {
            rc = both ? push_both(l, (int)a, (int)b) : push(l, (int)a, (int)b);
            if (rc) rc = hs_json_fail(c, "generate.graph", "more than %d edges, or out of memory", GEN_MAX_EDGES);
        }
    }
    free(v);
    return rc;
}

/* The kind's pairs into l (both directions); -1 with the message in c. */
static int graph_pairs(hs_json_ctx_t *c, json_t *g, const char *kind, elist_t *l, const hs_gen_team_t *t)
{
    long long ll = 1;
    double r = 0.0;
    int i, j, h, rc = 0;
    if (strcmp(kind, "knn") == 0) {
        if (hs_json_get_int(c, g, "k", "generate.graph.k", 1, t->n - 1, &ll, true)) return -1;
        rc = graph_knn(l, t, (int)ll);
    } else if (strcmp(kind, "disk") == 0) {
        if (hs_json_get_num(c, g, "radius_m", "generate.graph.radius_m", 1e-6, 1e5, &r, true)) return -1;
        for (i = 0; i < t->n && rc == 0; ++i)
            for (j = i + 1; j < t->n && rc == 0; ++j)
                if (d2(t, i, j) <= r * r) rc = push_both(l, i, j);
    } else if (strcmp(kind, "ring") == 0) {
        if (hs_json_get_int(c, g, "hops", "generate.graph.hops", 1, t->n / 2, &ll, false)) return -1;
        for (i = 0; i < t->n && rc == 0; ++i)
            for (h = 1; h <= (int)ll && rc == 0; ++h) rc = push_both(l, i, (i + h) % t->n);
    } else if (strcmp(kind, "complete") == 0) {
        for (i = 0; i < t->n && rc == 0; ++i)
            for (j = i + 1; j < t->n && rc == 0; ++j) rc = push_both(l, i, j);
    } else if (strcmp(kind, "csv") == 0) {
        return graph_csv(c, g, l, t);
    } else {
        return hs_json_fail(c, "generate.graph.kind", "value \"%s\" is unknown, expected one of " HS_GEN_GRAPHS, kind);
    }
    return rc ? hs_json_fail(c, "generate.graph",
                             "more than %d edges for %d agents, or out of memory (expected a "
                             "sparser graph)",
                             GEN_MAX_EDGES, t->n)
              : 0;
}

int hs_gen_graph(hs_json_ctx_t *c, json_t *graph, hs_gen_team_t *t)
{
    static const char *const keys[] = {"kind", "k", "radius_m", "hops", "path", "reciprocal", NULL};
    const char *kind = json_string_value(json_object_get(graph, "kind"));
    elist_t l = {NULL, 0, 0};
    if (hs_json_check_keys(c, graph, "generate.graph", keys) || graph_pairs(c, graph, kind, &l, t)) {
        free(l.e);
        return -1;
    }
    if (l.n == 0) {
        free(l.e);
        return hs_json_fail(c, "generate.graph", "kind \"%s\" gives no edge for these %d agents", kind, t->n);
    }
    finish(&l, t);
    return 0;
}

int hs_gen_max_degree(const hs_gen_team_t *t, int *agent)
{
    hs_pair_t *u = malloc((size_t)(t->n_edges > 0 ? t->n_edges : 1) * sizeof *u);
    int *deg = calloc((size_t)t->n, sizeof *deg), k, m = 0, best = -1;
    *agent = -1;
    if (u == NULL || deg == NULL) {
        free(u);
        free(deg);
        return -1;
    }
    for (k = 0; k < t->n_edges; ++k) { /* undirected: (min, max), once each */
        u[k].i = t->edge[k].i < t->edge[k].j ? t->edge[k].i : t->edge[k].j;
        u[k].j = t->edge[k].i < t->edge[k].j ? t->edge[k].j : t->edge[k].i;
    }
    qsort(u, (size_t)t->n_edges, sizeof *u, by_pair);
    for (k = 0; k < t->n_edges; ++k) {
        if (m > 0 && by_pair(&u[k], &u[m - 1]) == 0) continue;
        u[m++] = u[k];
        deg[u[k].i]++;
        deg[u[k].j]++;
    }
    for (k = 0; k < t->n; ++k)
        if (deg[k] > best) best = deg[k], *agent = k;
    free(u);
    free(deg);
    return best;
}
