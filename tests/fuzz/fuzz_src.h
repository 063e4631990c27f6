/*
 * fuzz_src.h - the fuzz input as a source of structured values, shared by the
 * libFuzzer targets that build inputs from the bytes (fuzz_agent.c,
 * fuzz_lcmpkt.c): bytes, small plausible reals or raw IEEE bits, bearings
 * (normalised unless told otherwise), a whole agent message. An exhausted
 * source gives zeros.
 */
#ifndef ADSE_FUZZ_SRC_H
#define ADSE_FUZZ_SRC_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "adse/agent.h"

typedef struct {
    const uint8_t *p;
    size_t n;
} src_t;

static inline uint8_t u8(src_t *s)
{
    uint8_t v = 0;
    if (s->n > 0) {
        v = *s->p++;
        s->n--;
    }
    return v;
}

static inline uint16_t u16(src_t *s) { return (uint16_t)(u8(s) | u8(s) << 8); }

/* A real: usually small (|x| <= 8, 1/4096 steps), sometimes raw bits. */
static inline adse_real_t real(src_t *s)
{
    const uint8_t tag = u8(s);
    if (tag < 16) {
        adse_real_t r;
        uint8_t b[sizeof r];
        size_t k;
        for (k = 0; k < sizeof b; ++k) b[k] = u8(s);
        memcpy(&r, b, sizeof r);
        return r;
    }
    return (adse_real_t)((int16_t)u16(s)) / (adse_real_t)4096;
}

static inline adse_vec3_t vec(src_t *s)
{
    adse_vec3_t v;
    v.x = real(s);
    v.y = real(s);
    v.z = real(s);
    return v;
}

/* A bearing: normalised unless the first byte says otherwise. */
static inline adse_vec3_t unit(src_t *s)
{
    const int raw = u8(s) < 16;
    adse_vec3_t v = vec(s);
    const double x = (double)v.x, y = (double)v.y, z = (double)v.z, n = sqrt(x * x + y * y + z * z);
    if (!raw && n > 1e-6 && isfinite(n)) {
        v.x = (adse_real_t)(x / n);
        v.y = (adse_real_t)(y / n);
        v.z = (adse_real_t)(z / n);
    }
    return v;
}

static inline void message(src_t *s, adse_msg_t *m, int64_t now)
{
    int k;
    memset(m, 0, sizeof *m);
    m->sender = u8(s) % (ADSE_MAX_AGENTS + 1);
    m->seq = u8(s);
    m->t_us = now - (int64_t)u16(s);
    m->pose.p = vec(s);
    m->pose.psi = real(s);
    m->p_dot = vec(s);
    m->psi_dot = real(s);
    m->u_b = vec(s);
    m->w = real(s);
    m->n_bearings = u8(s) % (ADSE_MAX_NEIGHBORS + 2);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        m->bearing_id[k] = u8(s) % (ADSE_MAX_AGENTS + 1);
        m->bearing[k] = unit(s);
        m->bearing_rate[k] = vec(s);
        m->chi_hat[k] = real(s);
    }
    for (k = 0; k < ADSE_CONS_CHANNELS; ++k) {
        m->cons[k].x = real(s);
        m->cons[k].z = real(s);
    }
}

#endif /* ADSE_FUZZ_SRC_H */
