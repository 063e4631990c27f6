/*
 * host_sim/quad.c - 6-DOF quadrotor rigid-body model. Contract in quad.h.
 */
#include "quad.h"

#include <math.h>

/* Rotor layout (see quad.h): sign of x, sign of y, spin s (+1 CCW seen from above). */
static const double ROTOR_SX[4] = {+1.0, -1.0, +1.0, -1.0};
static const double ROTOR_SY[4] = {-1.0, +1.0, +1.0, -1.0};
static const double ROTOR_SPIN[4] = {+1.0, +1.0, -1.0, -1.0};

void hs_quad_params_default(hs_quad_params_t *qp)
{
    const double w_max = 1000.0;
    qp->mass_kg = 1.0;
    qp->J_kgm2[0] = 0.025;
    qp->J_kgm2[1] = 0.025;
    qp->J_kgm2[2] = 0.030;
    qp->arm_m = 0.2;
    qp->k_f = 5.0 / (w_max * w_max);
    qp->k_m = 0.1 / (w_max * w_max);
    qp->tau_motor_s = 0.05;
    qp->w_min_rad_s = 0.0;
    qp->w_max_rad_s = w_max;
    qp->c_drag_Ns_m = 1.0;
    qp->g_m_s2 = 9.81;
}

double hs_quad_hover_rotor_speed(const hs_quad_params_t *qp)
{
    return sqrt(qp->mass_kg * qp->g_m_s2 / (4.0 * qp->k_f));
}

/* Wrench from squared rotor speeds: W = A w^2 with A = diag(k_f, k_f a, k_f a, k_m) S. */
static void wrench_from_sq(const hs_quad_params_t *qp, const double w_sq[4], double wrench[4])
{
    const double a = qp->arm_m * 0.70710678118654752;
    double t = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    for (int i = 0; i < 4; ++i) {
        t += w_sq[i];
        tx += ROTOR_SY[i] * w_sq[i];
        ty -= ROTOR_SX[i] * w_sq[i];
        tz -= ROTOR_SPIN[i] * w_sq[i];
    }
    wrench[0] = qp->k_f * t;
    wrench[1] = qp->k_f * a * tx; /* tau = r x (T e3) = (y T, -x T, 0) */
    wrench[2] = qp->k_f * a * ty;
    wrench[3] = qp->k_m * tz;
}

void hs_quad_wrench(const hs_quad_params_t *qp, const double w_rad_s[4], double wrench[4])
{
    double w_sq[4];
    for (int i = 0; i < 4; ++i) { w_sq[i] = w_rad_s[i] * w_rad_s[i]; }
    wrench_from_sq(qp, w_sq, wrench);
}

void hs_quad_mix(const hs_quad_params_t *qp, const double wrench[4], double w_sq[4])
{
    /* The rows of the sign matrix S are orthogonal with S S^T = 4 I, so S^-1 = S^T / 4. */
    const double a = qp->arm_m * 0.70710678118654752;
    const double n0 = wrench[0] / qp->k_f;
    const double n1 = wrench[1] / (qp->k_f * a);
    const double n2 = wrench[2] / (qp->k_f * a);
    const double n3 = wrench[3] / qp->k_m;
    for (int i = 0; i < 4; ++i) { w_sq[i] = 0.25 * (n0 + ROTOR_SY[i] * n1 - ROTOR_SX[i] * n2 - ROTOR_SPIN[i] * n3); }
}

void hs_quat_to_rot(const double q[4], double R[9])
{
    const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    const double s = 2.0 / n2; /* normalises q */
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1.0 - s * (y * y + z * z);
    R[1] = s * (x * y - w * z);
    R[2] = s * (x * z + w * y);
    R[3] = s * (x * y + w * z);
    R[4] = 1.0 - s * (x * x + z * z);
    R[5] = s * (y * z - w * x);
    R[6] = s * (x * z - w * y);
    R[7] = s * (y * z + w * x);
    R[8] = 1.0 - s * (x * x + y * y);
}

double hs_quat_yaw(const double q[4])
{
    /* Z-Y-X: R = Rz(psi) Ry(theta) Rx(phi)  =>  psi = atan2(R21, R11). */
    double R[9];
    hs_quat_to_rot(q, R);
    return atan2(R[3], R[0]);
}

void hs_quad_u_b(const double x[HS_QUAD_NX], double u_b[3])
{
    const double psi = hs_quat_yaw(&x[HS_QUAD_Q]);
    const double c = cos(psi), s = sin(psi);
    const double *v = &x[HS_QUAD_V_W];
    u_b[0] = c * v[0] + s * v[1];
    u_b[1] = -s * v[0] + c * v[1];
    u_b[2] = v[2];
}

double hs_quad_yaw_rate(const double q[4], const double omega_b[3])
{
    /* psi = atan2(R21, R11), R' = R [omega]x  =>  R_i1' = R_i2 w_z - R_i3 w_y, and
     * psi' = (R11 R21' - R21 R11') / (R11^2 + R21^2). */
    double R[9];
    hs_quat_to_rot(q, R);
    const double r11d = R[1] * omega_b[2] - R[2] * omega_b[1];
    const double r21d = R[4] * omega_b[2] - R[5] * omega_b[1];
    return (R[0] * r21d - R[3] * r11d) / (R[0] * R[0] + R[3] * R[3]);
}

void hs_quad_rhs(const hs_quad_params_t *qp, const double x[HS_QUAD_NX], const double rotor_cmd[4],
                 double xdot[HS_QUAD_NX])
{
    const double *v = &x[HS_QUAD_V_W];
    const double *q = &x[HS_QUAD_Q];
    const double *om = &x[HS_QUAD_OMEGA_B];
    const double *w = &x[HS_QUAD_ROTOR_W];
    const double *J = qp->J_kgm2;
    double R[9], wrench[4];

    hs_quat_to_rot(q, R);
    hs_quad_wrench(qp, w, wrench);

    /* translation: thrust along the body z axis = third column of R */
    const double inv_m = 1.0 / qp->mass_kg;
    xdot[0] = v[0];
    xdot[1] = v[1];
    xdot[2] = v[2];
    xdot[3] = (R[2] * wrench[0] - qp->c_drag_Ns_m * v[0]) * inv_m;
    xdot[4] = (R[5] * wrench[0] - qp->c_drag_Ns_m * v[1]) * inv_m;
    xdot[5] = (R[8] * wrench[0] - qp->c_drag_Ns_m * v[2]) * inv_m - qp->g_m_s2;

    /* q' = 1/2 q (x) (0, omega) (tangent to |q| = const) + radial gauge term (see quad.h) */
    const double rad = HS_QUAD_QNORM_GAIN_1_S * (1.0 - (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]));
    xdot[6] = 0.5 * (-q[1] * om[0] - q[2] * om[1] - q[3] * om[2]) + rad * q[0];
    xdot[7] = 0.5 * (q[0] * om[0] + q[2] * om[2] - q[3] * om[1]) + rad * q[1];
    xdot[8] = 0.5 * (q[0] * om[1] + q[3] * om[0] - q[1] * om[2]) + rad * q[2];
    xdot[9] = 0.5 * (q[0] * om[2] + q[1] * om[1] - q[2] * om[0]) + rad * q[3];

    /* Euler: J omega' = tau - omega x J omega */
    const double h0 = J[0] * om[0], h1 = J[1] * om[1], h2 = J[2] * om[2];
    xdot[10] = (wrench[1] - (om[1] * h2 - om[2] * h1)) / J[0];
    xdot[11] = (wrench[2] - (om[2] * h0 - om[0] * h2)) / J[1];
    xdot[12] = (wrench[3] - (om[0] * h1 - om[1] * h0)) / J[2];

    /* motors: first-order lag towards the clipped command */
    const double inv_tau = 1.0 / qp->tau_motor_s;
    for (int i = 0; i < 4; ++i) {
        double c = rotor_cmd[i];
        c = c < qp->w_min_rad_s ? qp->w_min_rad_s : c;
        c = c > qp->w_max_rad_s ? qp->w_max_rad_s : c;
        xdot[HS_QUAD_ROTOR_W + i] = (c - w[i]) * inv_tau;
    }
}
