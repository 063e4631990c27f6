/*
 * host_sim/autopilot.c - cascaded velocity / attitude / rate controller. Contract and the
 * gain design in autopilot.h.
 */
#include "autopilot.h"

#include <math.h>

/* Rotor speed below which the motor-lag linearisation uses this value [rad/s]. */
#define W_FLOOR_RAD_S 50.0

/* Largest s in [0, 1] with lo <= base_i + s add_i <= hi wherever base_i itself is inside. */
static double fit_scale(const double base[4], const double add[4], double lo, double hi)
{
    double s = 1.0;
    for (int i = 0; i < 4; ++i) {
        if (add[i] > 0.0 && base[i] + s * add[i] > hi) {
            s = base[i] < hi ? (hi - base[i]) / add[i] : 0.0;
        } else if (add[i] < 0.0 && base[i] + s * add[i] < lo) {
            s = base[i] > lo ? (lo - base[i]) / add[i] : 0.0;
        }
    }
    return s;
}

void hs_autopilot_params_for(hs_autopilot_params_t *ap, const hs_quad_params_t *qp)
{
    /* Repeated real poles (autopilot.h): horizontal and vertical at -16, yaw rate at -12
     * rad/s, matching the polynomials with the drag rate c = c_drag / m included. */
    const double p_xy = 16.0, p_z = 16.0, p_yaw = 12.0;
    const double c = qp->c_drag_Ns_m / qp->mass_kg;
    ap->bw_torque_xy_rad_s = 4.0 * p_xy - c;
    ap->k_rate_xy_1_s = 6.0 * p_xy * p_xy / ap->bw_torque_xy_rad_s - c;
    ap->k_att_1_s = 4.0 * p_xy * p_xy * p_xy / (ap->bw_torque_xy_rad_s * ap->k_rate_xy_1_s) - c;
    ap->k_vel_xy_1_s = p_xy * p_xy * p_xy * p_xy / (ap->bw_torque_xy_rad_s * ap->k_rate_xy_1_s * ap->k_att_1_s);
    ap->bw_thrust_rad_s = 2.0 * p_z - c;
    ap->k_vel_z_1_s = p_z * p_z / ap->bw_thrust_rad_s;
    ap->bw_torque_z_rad_s = 2.0 * p_yaw;
    ap->k_rate_yaw_1_s = 0.5 * p_yaw;
    ap->tilt_max_rad = 0.6;      /* ~34 deg */
    ap->rate_max_xy_rad_s = 4.0; /* ~230 deg/s, PX4's default is 220 deg/s */
    ap->thrust_z_min_frac = 0.1;
}

void hs_autopilot_params_default(hs_autopilot_params_t *ap)
{
    hs_quad_params_t qp;
    hs_quad_params_default(&qp);
    hs_autopilot_params_for(ap, &qp);
}

/* Velocity loop, in the yaw frame: the force F [N] in W asked of the rotors, within the
 * thrust-vector limits (never push down, tilt at most tilt_max). rxy2 = cos^2(theta). */
static void velocity_loop(const hs_autopilot_params_t *ap, const hs_quad_params_t *qp, const double R[9],
                          const double v[3], const double u_sp_b[3], double w_sp_rad_s, double F[3], double *rxy2_out)
{
    const double m = qp->mass_kg;
    const double rxy2 = R[0] * R[0] + R[3] * R[3]; /* cos^2(theta) */
    const double rxy = sqrt(rxy2);
    const double cpsi = rxy > 1e-9 ? R[0] / rxy : 1.0;
    const double spsi = rxy > 1e-9 ? R[3] / rxy : 0.0;
    const double u0 = cpsi * v[0] + spsi * v[1];
    const double u1 = -spsi * v[0] + cpsi * v[1];
    /* the yaw rate rotates a constant yaw-frame setpoint in W: d/dt Rz u = Rz (w e3 x u) */
    const double a0 = ap->k_vel_xy_1_s * (u_sp_b[0] - u0) - w_sp_rad_s * u_sp_b[1];
    const double a1 = ap->k_vel_xy_1_s * (u_sp_b[1] - u1) + w_sp_rad_s * u_sp_b[0];
    const double a2 = ap->k_vel_z_1_s * (u_sp_b[2] - v[2]);
    F[0] = m * (cpsi * a0 - spsi * a1) + qp->c_drag_Ns_m * v[0];
    F[1] = m * (spsi * a0 + cpsi * a1) + qp->c_drag_Ns_m * v[1];
    F[2] = m * (a2 + qp->g_m_s2) + qp->c_drag_Ns_m * v[2];

    /* thrust-vector limits: never push down, tilt at most tilt_max */
    const double fz_min = ap->thrust_z_min_frac * m * qp->g_m_s2;
    if (F[2] < fz_min) { F[2] = fz_min; }
    const double fh = sqrt(F[0] * F[0] + F[1] * F[1]);
    const double fh_max = F[2] * tan(ap->tilt_max_rad);
    if (fh > fh_max) {
        F[0] *= fh_max / fh;
        F[1] *= fh_max / fh;
    }
    *rxy2_out = rxy2;
}

/* Attitude loop: tilt error as angle-axis, z_B -> F/|F|; the body-rate setpoint om_sp [rad/s]. */
static void attitude_loop(const hs_autopilot_params_t *ap, const double R[9], const double F[3], double rxy2,
                          double w_sp_rad_s, double om_sp[3])
{
    const double fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    const double bz[3] = {R[2], R[5], R[8]}; /* z_B in W */
    const double d[3] = {F[0] / fn, F[1] / fn, F[2] / fn};
    const double e_w[3] = {bz[1] * d[2] - bz[2] * d[1], bz[2] * d[0] - bz[0] * d[2], bz[0] * d[1] - bz[1] * d[0]};
    const double s_ang = sqrt(e_w[0] * e_w[0] + e_w[1] * e_w[1] + e_w[2] * e_w[2]);
    const double c_ang = bz[0] * d[0] + bz[1] * d[1] + bz[2] * d[2];
    /* angle/sin(angle) -> 1 as the angle -> 0 */
    const double scale = s_ang > 1e-12 ? atan2(s_ang, c_ang) / s_ang : 1.0;
    /* into B: R^T e_w (its z component is 0 since e_w is normal to z_B) */
    const double eb0 = scale * (R[0] * e_w[0] + R[3] * e_w[1] + R[6] * e_w[2]);
    const double eb1 = scale * (R[1] * e_w[0] + R[4] * e_w[1] + R[7] * e_w[2]);
    om_sp[0] = ap->k_att_1_s * eb0;
    om_sp[1] = ap->k_att_1_s * eb1;
    /* limit the tilt rate (PX4 MC_ROLLRATE_MAX, MC_PITCHRATE_MAX): with saturated torques, a
     * faster rotation could not be stopped at the target and the attitude would overshoot */
    const double om_xy = sqrt(om_sp[0] * om_sp[0] + om_sp[1] * om_sp[1]);
    if (om_xy > ap->rate_max_xy_rad_s) {
        om_sp[0] *= ap->rate_max_xy_rad_s / om_xy;
        om_sp[1] *= ap->rate_max_xy_rad_s / om_xy;
    }
    /* exact yaw kinematics (quad.h): psi' = (R33 w_z + R32 w_y) / (R11^2 + R21^2) */
    const double r33 = R[8] > 0.2 ? R[8] : 0.2;
    om_sp[2] = (w_sp_rad_s * rxy2 - R[7] * om_sp[1]) / r33;
}

/* Rate loop: the desired wrench w_sp = (thrust, torques) from the body-rate setpoint. */
static void rate_loop(const hs_autopilot_params_t *ap, const hs_quad_params_t *qp, const double om[3],
                      const double om_sp[3], double thrust, double w_sp[4])
{
    const double *J = qp->J_kgm2;
    const double al0 = ap->k_rate_xy_1_s * (om_sp[0] - om[0]);
    const double al1 = ap->k_rate_xy_1_s * (om_sp[1] - om[1]);
    const double al2 = ap->k_rate_yaw_1_s * (om_sp[2] - om[2]);
    const double h0 = J[0] * om[0], h1 = J[1] * om[1], h2 = J[2] * om[2];
    w_sp[0] = thrust;
    w_sp[1] = J[0] * al0 + (om[1] * h2 - om[2] * h1);
    w_sp[2] = J[1] * al1 + (om[2] * h0 - om[0] * h2);
    w_sp[3] = J[2] * al2 + (om[0] * h1 - om[1] * h0);
}

/* ---- wrench loop around the motor lag, then the mixer ----
 * Target wrench W_tgt = W + bw tau_m (W_sp - W) from the wrench W the rotors produce now;
 * its squared rotor speeds w2_tgt = A^-1 W_tgt. Rotor i obeys w_i' = (w_cmd_i - w_i)/tau_m,
 * i.e. (w_i^2)' = 2 w_i (w_cmd_i - w_i)/tau_m, so w_cmd_i = w_i + (w2_tgt_i - w_i^2)/(2 w_i)
 * gives (w^2)' = (w2_tgt - w^2)/tau_m and, unsaturated, exactly W' = bw (W_sp - W). */
static void wrench_mixer(const hs_autopilot_params_t *ap, const hs_quad_params_t *qp, const double x[HS_QUAD_NX],
                         const double w_sp[4], double rotor_cmd[4])
{
    double w_now[4];
    hs_quad_wrench(qp, &x[HS_QUAD_ROTOR_W], w_now);
    const double kt[4] = {ap->bw_thrust_rad_s * qp->tau_motor_s, ap->bw_torque_xy_rad_s * qp->tau_motor_s,
                          ap->bw_torque_xy_rad_s * qp->tau_motor_s, ap->bw_torque_z_rad_s * qp->tau_motor_s};
    double tgt[4];
    for (int k = 0; k < 4; ++k) { tgt[k] = w_now[k] + kt[k] * (w_sp[k] - w_now[k]); }
    /* Saturation (like PX4's mixer without airmode): roll/pitch first (scaled only if even
     * their spread does not fit), then the collective, shifted into the room left, then as
     * much yaw as fits. A quadrotor that cannot hold its attitude cannot hold anything. */
    const double lo = qp->w_min_rad_s * qp->w_min_rad_s, hi = qp->w_max_rad_s * qp->w_max_rad_s;
    double rp[4], yaw[4], w2[4];
    const double d_rp[4] = {0.0, tgt[1], tgt[2], 0.0}, d_y[4] = {0.0, 0.0, 0.0, tgt[3]};
    hs_quad_mix(qp, d_rp, rp);
    hs_quad_mix(qp, d_y, yaw);
    double rp_min = rp[0], rp_max = rp[0];
    for (int i = 1; i < 4; ++i) {
        rp_min = rp[i] < rp_min ? rp[i] : rp_min;
        rp_max = rp[i] > rp_max ? rp[i] : rp_max;
    }
    if (rp_max - rp_min > hi - lo) {
        const double s = (hi - lo) / (rp_max - rp_min);
        for (int i = 0; i < 4; ++i) { rp[i] *= s; }
        rp_min *= s;
        rp_max *= s;
    }
    double coll = tgt[0] / (4.0 * qp->k_f); /* the collective part is equal on all rotors */
    coll = coll < lo - rp_min ? lo - rp_min : coll;
    coll = coll > hi - rp_max ? hi - rp_max : coll;
    for (int i = 0; i < 4; ++i) { w2[i] = rp[i] + coll; }
    const double s_y = fit_scale(w2, yaw, lo, hi);
    for (int i = 0; i < 4; ++i) {
        const double w = x[HS_QUAD_ROTOR_W + i];
        /* below W_FLOOR the linearisation is ill-conditioned; there it is only a gain change */
        const double w_lin = w > W_FLOOR_RAD_S ? w : W_FLOOR_RAD_S;
        double c = w + (w2[i] + s_y * yaw[i] - w * w) / (2.0 * w_lin);
        c = c < qp->w_min_rad_s ? qp->w_min_rad_s : c;
        c = c > qp->w_max_rad_s ? qp->w_max_rad_s : c;
        rotor_cmd[i] = c;
    }
}

void hs_autopilot_rotor_cmd(const hs_autopilot_params_t *ap, const hs_quad_params_t *qp, const double x[HS_QUAD_NX],
                            const double u_sp_b[3], double w_sp_rad_s, double rotor_cmd[4])
{
    double R[9], F[3], rxy2, om_sp[3], w_sp[4];
    hs_quat_to_rot(&x[HS_QUAD_Q], R);
    velocity_loop(ap, qp, R, &x[HS_QUAD_V_W], u_sp_b, w_sp_rad_s, F, &rxy2);
    /* Collective thrust: the vertical force asked for, whatever the current tilt
     * (T = F_z / z_B,z): the vertical channel stays decoupled from the tilt transient, and
     * the horizontal force becomes F_z tan(tilt), the g theta of the linear design. */
    const double bzz = R[8] > 0.5 ? R[8] : 0.5;
    const double thrust = F[2] / bzz;
    attitude_loop(ap, R, F, rxy2, w_sp_rad_s, om_sp);
    rate_loop(ap, qp, &x[HS_QUAD_OMEGA_B], om_sp, thrust, w_sp);
    wrench_mixer(ap, qp, x, w_sp, rotor_cmd);
}
