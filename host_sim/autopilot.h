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
 *                   tilt of F_w limited to tilt_max; T_sp = F_w . z_B
 *   attitude loop   reduced (tilt-only) attitude error: the rotation taking z_B onto
 *                   F_w/|F_w|, angle-axis in B -> omega_sp_x,y = k_att * angle * axis;
 *                   omega_sp_z chosen so that the exact yaw-rate kinematics
 *                   psi' = (R33 w_z + R32 w_y)/(R11^2 + R21^2) give psi' = w_sp.
 *   rate loop       alpha_sp = k_rate (omega_sp - omega_b),
 *                   tau_sp = J alpha_sp + omega_b x J omega_b
 *   wrench loop     the wrench actually produced, W = A w^2 from the measured rotor speeds
 *                   (ESC rpm telemetry), is driven to W_sp with bandwidth bw:
 *                   W_cmd = W + bw tau_motor (W_sp - W). With bw = 1/tau_motor this is the
 *                   plain open-loop mixer; larger bw overdrives the motors (lag compensation).
 *   mixer           w_cmd^2 = A^-1 W_cmd, clipped to [w_min^2, w_max^2], w_cmd = sqrt.
 *
 * Gains: placed from the small-angle linearisation, where each horizontal axis is the chain
 * v -> theta -> theta' -> tau with closed-loop polynomial
 *   s^4 + bw s^3 + bw k_rate s^2 + bw k_rate k_att s + bw k_rate k_att K_v,
 * and the vertical and yaw channels are s^2 + bw s + bw K. The defaults put all poles of a
 * channel at one real value (no overshoot in the linear model):
 *   horizontal (s + 16)^4: bw = 64, k_rate = 24, k_att = 10.67, K_v_xy = 4   [1/s]
 *   vertical   (s + 16)^2: bw = 32, K_v_z = 8;   yaw rate (s + 12)^2: bw = 24, k_yaw = 6.
 * Measured on the default quadrotor (tests/host/test_quad.c): a 0.7 m/s step settles to 2 %
 * in about 0.51 s (horizontal) with < 1 % overshoot; see the test for the asserted bounds.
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
    double thrust_z_min_frac;  /* vertical force floor, fraction of m g (never push down) */
} hs_autopilot_params_t;

/* Gains placed for the given vehicle (its drag rate c_drag / m enters the polynomials). */
void hs_autopilot_params_default(hs_autopilot_params_t *ap, const hs_quad_params_t *qp);

/*
 * Rotor speed commands [rad/s] (within [w_min, w_max]) for state x (quad.h layout) and the
 * setpoint (u_sp_b [m/s] in the yaw frame, w_sp [rad/s] yaw rate). Stateless, reentrant,
 * allocation-free, continuous in (x, setpoint) (so it may run inside an ODE right-hand side).
 */
void hs_autopilot_rotor_cmd(const hs_autopilot_params_t *ap, const hs_quad_params_t *qp,
                            const double x[HS_QUAD_NX], const double u_sp_b[3], double w_sp_rad_s,
                            double rotor_cmd[4]);

#endif /* HS_AUTOPILOT_H */
