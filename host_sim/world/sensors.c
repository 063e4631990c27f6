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
    a[0] = rng_normal(r);
    a[1] = rng_normal(r);
    a[2] = rng_normal(r);
    k = v3_dot(a, b);
    for (i = 0; i < 3; ++i) ax[i] = a[i] - k * b[i];
    n = v3_norm(ax);
    if (n < 1e-12) return;
    for (i = 0; i < 3; ++i) ax[i] /= n;
    ang = sigma * rng_normal(r);
    c = cos(ang);
    s = sin(ang);
    /* rotation of b about ax (ax orthogonal to b): b cos + (ax x b) sin */
    {
        const double cr[3] = {ax[1] * b[2] - ax[2] * b[1], ax[2] * b[0] - ax[0] * b[2], ax[0] * b[1] - ax[1] * b[0]};
        for (i = 0; i < 3; ++i) b[i] = b[i] * c + cr[i] * s;
    }
}

/* Roll and pitch of R_w_b = Rz(yaw) Ry(pitch) Rx(roll) (row-major). */
static void attitude(const double *R, float *roll_rad, float *pitch_rad)
{
    *roll_rad = (float)atan2(R[7], R[8]);
    *pitch_rad = (float)-asin(fmax(-1.0, fmin(1.0, R[6])));
}

int hs_sense_motion(const hs_scenario_t *sc, const hs_truth_t *tr, int i, const double *x, int64_t t_us, rng_t *rng,
                    adse_sensor_state_t *st, adse_agent_input_t *in)
{
    double v_b[3];
    int k;
    mat_tmul(tr->R_w_b[i], tr->v_w[i], v_b);
    for (k = 0; k < 3 && sc->velocity_noise_mps > 0.0; ++k) v_b[k] += sc->velocity_noise_mps * rng_normal(rng);
    st->t_us = t_us;
    for (k = 0; k < 3; ++k) {
        st->v_b[k] = (float)v_b[k];
        st->rate_b[k] = (float)x[HS_QUAD_OMEGA_B + k];
    }
    attitude(tr->R_w_b[i], &st->roll_rad, &st->pitch_rad);
    st->yaw_rad = (float)tr->psi[i];
    return adse_sensor_state_to_input(in, st) == ADSE_SENSOR_OK ? 0 : -1;
}

/* Is j occluded from i at t_us (scenario "sensors.occlusions")? */
static bool occluded(const hs_scenario_t *sc, int i, int j, int64_t t_us)
{
    int k;
    for (k = 0; k < sc->n_occlusions; ++k) {
        if (sc->occlusion[k].agent == i && sc->occlusion[k].target == j && t_us >= sc->occlusion[k].from_us &&
            t_us < sc->occlusion[k].until_us)
            return true;
    }
    return false;
}

/* Does i sense j (a sensing edge of the scenario)? */
static bool senses(const hs_scenario_t *sc, int i, int j)
{
    int e;
    for (e = 0; e < sc->n_edges; ++e)
        if (sc->edge[e].i == i && sc->edge[e].j == j) return true;
    return false;
}

/* Agent j as i's camera sees it at t_us, appended to f: body-frame bearing, field of
 * view, occlusion, noise, and (with probability outlier_fraction) replaced by a random
 * direction. The draws are made only for the features the scenario turns on, so a
 * scenario without them draws exactly what it always did. */
static int detect(const hs_scenario_t *sc, const hs_truth_t *tr, int i, int j, int64_t t_us, rng_t *rng,
                  adse_sensor_frame_t *f)
{
    int outlier = 0;
    double d[3], b_body[3], n;
    int k;
    if (f->n >= ADSE_MAX_NEIGHBORS) return 0; /* the frame's capacity */
    v3_sub(tr->p_w[j], tr->p_w[i], d);
    n = v3_norm(d);
    for (k = 0; k < 3; ++k) d[k] /= n;
    mat_tmul(tr->R_w_b[i], d, b_body);
    /* optional field of view: a cone about the body x axis */
    if (sc->fov_half_angle_rad > 0.0 && acos(fmax(-1.0, fmin(1.0, b_body[0]))) > sc->fov_half_angle_rad) return 0;
    if (sc->n_occlusions > 0 && occluded(sc, i, j, t_us)) return 0;
    perturb_bearing(b_body, sc->bearing_noise_rad, rng);
    if (sc->outlier_fraction > 0.0 && rng_uniform(rng) < sc->outlier_fraction) {
        /* an outlier: a direction uniform on the sphere */
        double u[3] = {rng_normal(rng), rng_normal(rng), rng_normal(rng)}, un = v3_norm(u);
        for (k = 0; k < 3; ++k) b_body[k] = un > 1e-12 ? u[k] / un : (k == 0 ? 1.0 : 0.0);
        outlier = 1;
    }
    f->b[f->n].id = (adse_id_t)j;
    for (k = 0; k < 3; ++k) f->b[f->n].beta_b[k] = (float)b_body[k];
    f->n++;
    return outlier;
}

int hs_sense_camera(const hs_scenario_t *sc, const hs_truth_t *tr, int i, int64_t t_us, rng_t *rng,
                    adse_sensor_frame_t *f, adse_agent_input_t *in)
{
    int e, j, n_out = 0;
    f->t_us = t_us;
    attitude(tr->R_w_b[i], &f->roll_rad, &f->pitch_rad);
    f->n = 0;
    for (e = 0; e < sc->n_edges; ++e)
        if (sc->edge[e].i == i) n_out += detect(sc, tr, i, sc->edge[e].j, t_us, rng, f);
    /* every other robot in view too, after the neighbours (the frame holds ADSE_MAX_NEIGHBORS) */
    for (j = 0; j < sc->n_agents && sc->detect_all; ++j)
        if (j != i && !senses(sc, i, j)) (void)detect(sc, tr, i, j, t_us, rng, f); /* dropped by id anyway */
    (void)adse_sensor_frame_to_input(in, f); /* refused (attitude): no frame, as on the vehicle */
    return n_out;
}

bool hs_sense_frame_lost(const hs_scenario_t *sc, rng_t *rng)
{
    return sc->frame_dropout > 0.0 && rng_uniform(rng) < sc->frame_dropout;
}
