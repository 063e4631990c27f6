/*
 * json_out.c - scenario documents as readable JSON (see json_out.h).
 */
#include "json_out.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define INLINE_MAX 100 /* a value whose one-line form is longer is printed one member per line */

static int reads_back(const char *s, double v, int float_prec)
{
    const double r = strtod(s, NULL);
    return float_prec ? (float)r == (float)v : r == v;
}

void hs_json_shortest(double v, int float_prec, char *buf, size_t len)
{
    int p;
    for (p = 1; p < 17 && (snprintf(buf, len, "%.*g", p, v), !reads_back(buf, v, float_prec)); ++p) {}
    snprintf(buf, len, "%.*g", p, v);
    if (isfinite(v) && v != 0.0 && fabs(v) >= 1e-4 && fabs(v) < 1e15) {
        /* the same digits without an exponent: 30.0, not 3e+01 */
        const int dec = p - 1 - (int)floor(log10(fabs(v)));
        snprintf(buf, len, "%.*f", dec > 0 ? dec : 0, v);
        if (!reads_back(buf, v, float_prec)) snprintf(buf, len, "%.*g", p, v);
    }
    if (isfinite(v) && strpbrk(buf, ".eE") == NULL) {
        const size_t n = strlen(buf);
        snprintf(buf + n, len - n, ".0");
    }
}

/* A growing string; s NULL after a failed allocation (every later append is a no-op). */
typedef struct {
    char *s;
    size_t n, cap;
} str_t;

static void put(str_t *b, const char *t)
{
    const size_t len = t ? strlen(t) : 0;
    if (b->s == NULL) return;
    if (t == NULL) {
        free(b->s);
        b->s = NULL;
        return;
    }
    if (b->n + len + 1 > b->cap) {
        char *g = realloc(b->s, 2 * (b->n + len + 1));
        if (g == NULL) {
            free(b->s);
            b->s = NULL;
            return;
        }
        b->s = g;
        b->cap = 2 * (b->n + len + 1);
    }
    memcpy(b->s + b->n, t, len + 1);
    b->n += len;
}

static void put_owned(str_t *b, char *t)
{
    put(b, t);
    free(t);
}

/* A scalar or a key as JSON text, malloc'd (NULL: out of memory). */
static char *scalar_text(json_t *v)
{
    char s[40];
    if (!json_is_real(v)) return json_dumps(v, JSON_ENCODE_ANY);
    hs_json_shortest(json_real_value(v), 0, s, sizeof s);
    return strdup(s);
}

static char *key_text(const char *key)
{
    json_t *js = json_string(key);
    char *s = js ? json_dumps(js, JSON_ENCODE_ANY) : NULL;
    json_decref(js);
    return s;
}

/* The one-line form of v, malloc'd (NULL: out of memory). */
static char *inline_text(json_t *v)
{
    str_t b = {NULL, 0, 0};
    const char *key;
    json_t *x;
    size_t k = 0;
    if (!json_is_array(v) && !json_is_object(v)) return scalar_text(v);
    b.s = calloc(1, 64);
    b.cap = 64;
    put(&b, json_is_array(v) ? "[" : "{");
    if (json_is_array(v)) {
        json_array_foreach(v, k, x)
        {
            put(&b, k ? ", " : "");
            put_owned(&b, inline_text(x));
        }
    } else {
        json_object_foreach(v, key, x)
        {
            put(&b, k++ ? ", " : "");
            put_owned(&b, key_text(key));
            put(&b, ": ");
            put_owned(&b, inline_text(x));
        }
    }
    put(&b, json_is_array(v) ? "]" : "}");
    return b.s;
}

/* v at nesting depth d (the caller printed the indentation and any key before it). */
static int print_value(FILE *f, json_t *v, int d)
{
    char *t = inline_text(v);
    const char *key;
    json_t *x;
    size_t k = 0, n;
    if (t == NULL) return -1;
    if ((d > 0 && strlen(t) <= INLINE_MAX) || (!json_is_array(v) && !json_is_object(v))) {
        fputs(t, f);
        free(t);
        return 0;
    }
    free(t);
    n = json_is_array(v) ? json_array_size(v) : json_object_size(v);
    fputs(json_is_array(v) ? "[\n" : "{\n", f);
    if (json_is_array(v)) {
        json_array_foreach(v, k, x)
        {
            fprintf(f, "%*s", 2 * (d + 1), "");
            if (print_value(f, x, d + 1) != 0) return -1;
            fputs(k + 1 < n ? ",\n" : "\n", f);
        }
    } else {
        json_object_foreach(v, key, x)
        {
            char *ks = key_text(key);
            if (ks == NULL) return -1;
            fprintf(f, "%*s%s: ", 2 * (d + 1), "", ks);
            free(ks);
            if (print_value(f, x, d + 1) != 0) return -1;
            fputs(++k < n ? ",\n" : "\n", f);
        }
    }
    fprintf(f, "%*s%s", 2 * d, "", json_is_array(v) ? "]" : "}");
    return 0;
}

int hs_json_print(FILE *f, json_t *v)
{
    if (print_value(f, v, 0) != 0) return -1;
    fputc('\n', f);
    return 0;
}
