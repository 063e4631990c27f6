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

void hs_sense_camera(const hs_scenario_t *sc, const hs_truth_t *tr, int i, int64_t t_us, rng_t *rng,
                     adse_sensor_frame_t *f, adse_agent_input_t *in)
{
    int e;
    f->t_us = t_us;
    attitude(tr->R_w_b[i], &f->roll_rad, &f->pitch_rad);
    f->n = 0;
    for (e = 0; e < sc->n_edges; ++e) {
        double d[3], b_body[3], n;
        int k;
        if (sc->edge[e].i != i) continue;
        v3_sub(tr->p_w[sc->edge[e].j], tr->p_w[i], d);
        n = v3_norm(d);
        for (k = 0; k < 3; ++k) d[k] /= n;
        mat_tmul(tr->R_w_b[i], d, b_body);
        /* optional field of view: a cone about the body x axis */
        if (sc->fov_half_angle_rad > 0.0 && acos(fmax(-1.0, fmin(1.0, b_body[0]))) > sc->fov_half_angle_rad) continue;
        perturb_bearing(b_body, sc->bearing_noise_rad, rng);
        f->b[f->n].id = sc->edge[e].j;
        for (k = 0; k < 3; ++k) f->b[f->n].beta_b[k] = (float)b_body[k];
        f->n++;
    }
    (void)adse_sensor_frame_to_input(in, f); /* refused (attitude): no frame, as on the vehicle */
}
