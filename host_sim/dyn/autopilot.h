/*
 * host_sim/autopilot.h - low-level controller of one simulated quadrotor (host only).
 *
 * Tracks the paper's inputs of model (1): the yaw-frame velocity u_b [m/s] and the yaw
 * rate w = d(psi)/dt [rad/s]. A cascade like a real autopilot (PX4 mc_pos_control ->
 * mc_att_control -> mc_rate_control -> mixer), stateless (no integrators: the model's mass,
 * drag and rotor coefficients are known exactly, so feed-forward removes the steady error):
 *
 *   velocity loop   a_y = K_v (u_sp - u_b) + w_sp e3 x u_sp            (yaw frame)
 *                   F_w = m Rz(psi) a_y + c_drag v_w + m g e3           (drag, gravity ff)
 *                   tilt of F_w limited to tilt_max; T_sp = F_w,z / z_B,z (vertical first)
 *   attitude loop   reduced (tilt-only) attitude error: the rotation taking z_B onto
 *                   F_w/|F_w|, angle-axis in B -> omega_sp_x,y = k_att * angle * axis, limited
 *                   to rate_max_xy; omega_sp_z chosen so that the exact yaw-rate kinematics
 *                   psi' = (R33 w_z + R32 w_y)/(R11^2 + R21^2) give psi' = w_sp.
 *   rate loop       alpha_sp = k_rate (omega_sp - omega_b),
 *                   tau_sp = J alpha_sp + omega_b x J omega_b
 *   wrench loop     the wrench actually produced, W = A w^2 from the measured rotor speeds
 *                   (ESC rpm telemetry), is driven to W_sp = (T_sp, tau_sp) with bandwidth bw
 *                   per axis: target W_tgt = W + bw tau_motor (W_sp - W), w2_tgt = A^-1 W_tgt,
 *                   and w_cmd = w + (w2_tgt - w^2)/(2 w), which makes the motor lag exactly
 *                   W' = bw (W_sp - W) in thrust space (w' = (w_cmd - w)/tau_motor).
 *   mixer/limits    roll/pitch first (scaled only if their spread exceeds the rotor range),
 *                   the collective shifted into the room left, then as much yaw as fits;
 *                   w_cmd clipped to [w_min, w_max].
 *
 * Gains: placed from the small-angle linearisation with the drag rate c = c_drag / m. Each
 * horizontal axis is the chain v -> theta -> theta' -> tau (v' = g theta - c v, the drag
 * feed-forward in F_w uses the measured v) with closed-loop polynomial
 *   s^4 + (bw + c) s^3 + bw (k_rate + c) s^2 + bw k_rate (k_att + c) s + bw k_rate k_att K_v,
 * the vertical channel s^2 + (bw + c) s + bw K_v_z, yaw rate s^2 + bw s + bw k_yaw.
 * hs_autopilot_params_for() puts all poles of a channel at one real value (no overshoot in
 * the linear model); for the default vehicle (c = 1/s):
 *   horizontal (s + 16)^4: bw = 63, k_rate = 23.38, k_att = 10.12, K_v_xy = 4.395   [1/s]
 *   vertical   (s + 16)^2: bw = 31, K_v_z = 8.258;  yaw rate (s + 12)^2: bw = 24, k_yaw = 6.
 * Linear 2 % settling: 9.08/16 = 0.57 s (horizontal), 5.83/16 = 0.36 s (vertical),
 * 5.83/12 = 0.49 s (yaw rate). Measured on the default quadrotor (tests/host/test_quad.c,
 * 0.7 m/s steps): 0.59 s horizontal and 0.36 s vertical, overshoot < 0.01 %, cross-axis
 * coupling < 1 cm/s; the residual gap is the tilt-rate limit and rotor saturation. While
 * yawing, the yaw-frame velocity has a steady error of ~1 % (no attitude feed-forward).
 */
#ifndef HS_AUTOPILOT_H
#define HS_AUTOPILOT_H

#include "quad.h"

typedef struct {
    double k_vel_xy_1_s;       /* K_v, horizontal yaw-frame velocity */
    double k_vel_z_1_s;        /* K_v, vertical velocity */
    double k_att_1_s;          /* tilt error [rad] -> body rate [rad/s] */
    double k_rate_xy_1_s;      /* roll/pitch rate error -> angular acceleration */
    double k_rate_yaw_1_s;     /* yaw rate error -> angular acceleration */
    double bw_thrust_rad_s;    /* wrench-loop bandwidth, collective thrust */
    double bw_torque_xy_rad_s; /* wrench-loop bandwidth, roll/pitch torque */
    double bw_torque_z_rad_s;  /* wrench-loop bandwidth, yaw torque */
    double tilt_max_rad;       /* limit on the thrust-vector tilt */
    double rate_max_xy_rad_s;  /* limit on the roll/pitch rate setpoint */
    double thrust_z_min_frac;  /* vertical force floor, fraction of m g (never push down) */
} hs_autopilot_params_t;

/* Gains placed for the given vehicle (its drag rate c_drag / m enters the polynomials). */
void hs_autopilot_params_for(hs_autopilot_params_t *ap, const hs_quad_params_t *qp);
/* hs_autopilot_params_for() the default vehicle (hs_quad_params_default). */
void hs_autopilot_params_default(hs_autopilot_params_t *ap);

/*
 * Rotor speed commands [rad/s] (within [w_min, w_max]) for state x (quad.h layout) and the
 * setpoint (u_sp_b [m/s] in the yaw frame, w_sp [rad/s] yaw rate). Stateless, reentrant,
 * allocation-free, continuous in (x, setpoint) (so it may run inside an ODE right-hand side).
 */
void hs_autopilot_rotor_cmd(const hs_autopilot_params_t *ap, const hs_quad_params_t *qp, const double x[HS_QUAD_NX],
                            const double u_sp_b[3], double w_sp_rad_s, double rotor_cmd[4]);

#endif /* HS_AUTOPILOT_H */
