/*
 * sensors.c - own-motion sensing and the camera (see sensors.h).
 */
#include "sensors.h"

#include <math.h>

#include "dvec.h"
#include "quad.h"

/* Rotate unit b by a random angle ~ N(0, sigma) about a random axis orthogonal to it. */
static void perturb_bearing(double *b, double sigma, rng_t *r)
{
    double a[3], ax[3], n, ang, c, s, k;
    int i;
    if (sigma <= 0.0) return;
    a[0] = rng_normal(r); a[1] = rng_normal(r); a[2] = rng_normal(r);
    k = v3_dot(a, b);
    for (i = 0; i < 3; ++i) ax[i] = a[i] - k * b[i];
    n = v3_norm(ax);
    if (n < 1e-12) return;
    for (i = 0; i < 3; ++i) ax[i] /= n;
    ang = sigma * rng_normal(r);
    c = cos(ang); s = sin(ang);
    /* rotation of b about ax (ax orthogonal to b): b cos + (ax x b) sin */
    {
        const double cr[3] = { ax[1] * b[2] - ax[2] * b[1], ax[2] * b[0] - ax[0] * b[2], ax[0] * b[1] - ax[1] * b[0] };
        for (i = 0; i < 3; ++i) b[i] = b[i] * c + cr[i] * s;
    }
}

/* Own-motion sensing: yaw-frame velocity, yaw rate (from the true state + noise). */
void hs_sense_motion(const hs_scenario_t *sc, const double *x, rng_t *rng, adse_agent_input_t *in)
{
    double u[3];
    int k;
    hs_quad_u_b(x, u);
    for (k = 0; k < 3 && sc->velocity_noise_mps > 0.0; ++k) u[k] += sc->velocity_noise_mps * rng_normal(rng);
    in->u_b = to_v3(u);
    in->w = (adse_real_t)hs_quad_yaw_rate(x + HS_QUAD_Q, x + HS_QUAD_OMEGA_B);
}

/* Camera: bearing in the body frame, then de-rotated with the attitude to the yaw frame (2). */
void hs_sense_camera(const hs_scenario_t *sc, const hs_truth_t *tr, int i, int64_t t_us, rng_t *rng,
                     adse_agent_input_t *in)
{
    int e;
    in->has_frame = true;
    in->frame_t_us = t_us;
    in->n_bearings = 0;
    for (e = 0; e < sc->n_edges; ++e) {
        double d[3], b_body[3], b_world[3], b_yaw[3], n;
        int k;
        if (sc->edge[e].i != i) continue;
        v3_sub(tr->p_w[sc->edge[e].j], tr->p_w[i], d);
        n = v3_norm(d);
        for (k = 0; k < 3; ++k) d[k] /= n;
        mat_tmul(tr->R_w_b[i], d, b_body);
        /* optional field of view: a cone about the body x axis */
        if (sc->fov_half_angle_rad > 0.0 && acos(fmax(-1.0, fmin(1.0, b_body[0]))) > sc->fov_half_angle_rad) continue;
        perturb_bearing(b_body, sc->bearing_noise_rad, rng);
        mat_mul(tr->R_w_b[i], b_body, b_world);
        rotz_t(tr->psi[i], b_world, b_yaw);
        n = v3_norm(b_yaw);
        for (k = 0; k < 3; ++k) b_yaw[k] /= n;
        in->bearing[in->n_bearings].id = sc->edge[e].j;
        in->bearing[in->n_bearings].beta = to_v3(b_yaw);
        in->n_bearings++;
    }
}
