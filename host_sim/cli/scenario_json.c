/*
 * scenario_json.c - reading a scenario document's values (see scenario_json.h).
 */
#include "scenario_json.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int hs_json_fail(hs_json_ctx_t *c, const char *field, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (c->failed) return -1;
    c->failed = 1;
    n = snprintf(c->buf, c->len, "scenario %s: field '%s': ", c->source, field);
    if (n < 0 || (size_t)n >= c->len) return -1;
    va_start(ap, fmt);
    vsnprintf(c->buf + n, c->len - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}

const char *hs_json_type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER: return "an integer";
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    case JSON_NULL: return "null";
    }
    return "?";
}

/* Keys allowed in an object; anything else is a typo worth reporting. */
int hs_json_check_keys(hs_json_ctx_t *c, json_t *obj, const char *where, const char *const *allowed)
{
    const char *key;
    json_t *v;
    json_object_foreach(obj, key, v)
    {
        int ok = 0, k;
        for (k = 0; allowed[k] != NULL; ++k) ok |= strcmp(key, allowed[k]) == 0;
        if (!ok) {
            char f[160], list[1024];
            size_t len = 0;
            list[0] = '\0';
            for (k = 0; allowed[k] != NULL && len < sizeof list; ++k) {
                const int n = snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", allowed[k]);
                if (n < 0) break;
                len += (size_t)n;
            }
            snprintf(f, sizeof f, "%s%s%s", where, where[0] ? "." : "", key);
            return hs_json_fail(c, f, "unknown key (allowed here: %s)", list);
        }
    }
    return 0;
}

int hs_json_get_num(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, double lo, double hi,
                    double *out, bool required)
{
    json_t *v = json_object_get(obj, key);
    double x;
    if (v == NULL) {
        if (required) return hs_json_fail(c, field, "missing (expected a number in [%g, %g])", lo, hi);
        return 0;
    }
    if (!json_is_number(v))
        return hs_json_fail(c, field, "is %s, expected a number in [%g, %g]", hs_json_type_name(v), lo, hi);
    x = json_number_value(v);
    if (!isfinite(x) || x < lo || x > hi)
        return hs_json_fail(c, field, "value %g is out of range, expected [%g, %g]", x, lo, hi);
    *out = x;
    return 0;
}

int hs_json_get_int(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, long long lo, long long hi,
                    long long *out, bool required)
{
    json_t *v = json_object_get(obj, key);
    long long x;
    if (v == NULL) {
        if (required) return hs_json_fail(c, field, "missing (expected an integer in [%lld, %lld])", lo, hi);
        return 0;
    }
    if (!json_is_integer(v))
        return hs_json_fail(c, field, "is %s, expected an integer in [%lld, %lld]", hs_json_type_name(v), lo, hi);
    x = json_integer_value(v);
    if (x < lo || x > hi) return hs_json_fail(c, field, "value %lld is out of range, expected [%lld, %lld]", x, lo, hi);
    *out = x;
    return 0;
}

int hs_json_get_vec3(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, double out[3])
{
    json_t *v = json_object_get(obj, key);
    size_t k;
    if (v == NULL) return hs_json_fail(c, field, "missing (expected an array of 3 numbers)");
    if (!json_is_array(v) || json_array_size(v) != 3) {
        return hs_json_fail(c, field, "is %s%s, expected an array of 3 numbers", hs_json_type_name(v),
                            json_is_array(v) ? " of the wrong length" : "");
    }
    for (k = 0; k < 3; ++k) {
        json_t *e = json_array_get(v, k);
        if (!json_is_number(e) || !isfinite(json_number_value(e)) || fabs(json_number_value(e)) > 1e4) {
            return hs_json_fail(c, field, "element %zu is not a finite number within +-1e4 m", k);
        }
        out[k] = json_number_value(e);
    }
    return 0;
}

int hs_json_get_bool(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, bool *out)
{
    json_t *v = json_object_get(obj, key);
    if (v == NULL) return 0;
    if (!json_is_boolean(v)) return hs_json_fail(c, field, "is %s, expected true or false", hs_json_type_name(v));
    *out = json_is_true(v);
    return 0;
}
