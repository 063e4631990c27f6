/*
 * host_sim/quad.h - 6-DOF quadrotor rigid-body model (host only).
 *
 * Frames and conventions
 *   World W: z up (ENU-like), gravity -g e3.  Body B: x forward, y left, z up (FLU),
 *   thrust along +z_B.  Yaw frame: Rz(psi), psi the Z-Y-X yaw of the attitude, as in
 *   the paper's model (1): u_b = Rz(psi)^T v_w.
 *   Quaternion q = (w, x, y, z), scalar first, rotates body vectors into the world:
 *   v_w = R(q) v_b.
 *
 * State, 17 doubles per vehicle (HS_QUAD_NX), in this order:
 *   [0..2]   p_w      position in W                       [m]
 *   [3..5]   v_w      velocity in W                       [m/s]
 *   [6..9]   q        attitude, body-to-world, unit norm  [-]
 *   [10..12] omega_b  angular velocity in B               [rad/s]
 *   [13..16] rotor_w  rotor speeds                        [rad/s]
 *
 * Rotors (X configuration, PX4 "quad x" numbering, arm length d, a = d/sqrt(2)):
 *   1 front-right (+a, -a)  CCW      2 rear-left  (-a, +a)  CCW
 *   3 front-left  (+a, +a)  CW       4 rear-right (-a, -a)  CW
 *   Thrust T_i = k_f w_i^2 along +z_B; drag (reaction) torque -s_i k_m w_i^2 about z_B,
 *   s_i = +1 for CCW (seen from above), so CCW rotors yaw the body clockwise.
 *
 * Dynamics (hs_quad_rhs):
 *   p_w'     = v_w
 *   m v_w'   = R(q) [0 0 sum T_i]^T - m g e3 - c_d v_w          (linear drag)
 *   q'       = 1/2 q (x) [0, omega_b] + k_q (1 - |q|^2) q
 *   J omega' = tau_b - omega_b x J omega_b
 *   w_i'     = (clip(cmd_i, w_min, w_max) - w_i) / tau_m          (first-order motor lag)
 *
 * Quaternion norm (the "norm-preserving formulation"): the forces use R(q/|q|), and
 *   q' = 1/2 q (x) [0, omega_b] + k_q (1 - |q|^2) q,   k_q = HS_QUAD_QNORM_GAIN_1_S.
 * The first term is tangent to |q| = const; the second is radial. Both leave the direction
 * q/|q| - the attitude - unchanged by any scaling of q, so |q| is a gauge: numerical drift in
 * it has no physical effect, and the weak radial term keeps it near 1 over arbitrarily long
 * runs. Consumers normalise (hs_fleet_state() returns unit quaternions).
 *
 * All functions are reentrant, allocation-free and cost O(1) (a few hundred flops).
 */
#ifndef HS_QUAD_H
#define HS_QUAD_H

#define HS_QUAD_NX 17
#define HS_QUAD_P_W 0
#define HS_QUAD_V_W 3
#define HS_QUAD_Q 6
#define HS_QUAD_OMEGA_B 10
#define HS_QUAD_ROTOR_W 13

/* Radial gain k_q pulling |q| back to 1 [1/s]; slow against the dynamics on purpose. */
#define HS_QUAD_QNORM_GAIN_1_S 1.0

typedef struct {
    double mass_kg;     /* m */
    double J_kgm2[3];   /* diagonal inertia, body axes */
    double arm_m;       /* rotor distance from the centre */
    double k_f;         /* thrust coefficient [N/(rad/s)^2] */
    double k_m;         /* drag-torque coefficient [N m/(rad/s)^2] */
    double tau_motor_s; /* rotor-speed first-order time constant */
    double w_min_rad_s; /* rotor speed limits (the command is clipped to them) */
    double w_max_rad_s;
    double c_drag_Ns_m; /* linear drag, force = -c_drag v_w */
    double g_m_s2;      /* gravity */
} hs_quad_params_t;

/*
 * Defaults: the PX4 SIH quadrotor (PX4-Autopilot src/modules/simulation/simulator_sih,
 * parameters SIH_MASS=1.0, SIH_IXX=SIH_IYY=0.025, SIH_IZZ=0.030, SIH_L_ROLL/PITCH=0.2,
 * SIH_T_MAX=5 N, SIH_Q_MAX=0.1 N m, SIH_T_TAU=0.05 s, SIH_KDV=1.0 N/(m/s)), see
 * design.md sect. 7. SIH commands thrust directly; we need rotor speeds, so we choose
 * w_max = 1000 rad/s (~9550 rpm, typical for a 10" prop on a 1 kg quad) and derive
 *   k_f = T_max / w_max^2 = 5e-6 N/(rad/s)^2,  k_m = Q_max / w_max^2 = 1e-7 N m/(rad/s)^2.
 * Hover: w_hover = sqrt(m g / (4 k_f)) = 700.4 rad/s (49 % of max thrust per rotor).
 * The motor lag of SIH acts on thrust; here it acts on rotor speed, which linearises to
 * the same 0.05 s thrust lag around any operating point. w_min = 0 (rotors may stop).
 */
void hs_quad_params_default(hs_quad_params_t *qp);

/* xdot = f(x, rotor_cmd). rotor_cmd [rad/s] is clipped to [w_min, w_max]. No allocation;
 * x and xdot must not alias. */
void hs_quad_rhs(const hs_quad_params_t *qp, const double x[HS_QUAD_NX], const double rotor_cmd[4],
                 double xdot[HS_QUAD_NX]);

/* Rotor speed that balances gravity with all four rotors equal [rad/s]. */
double hs_quad_hover_rotor_speed(const hs_quad_params_t *qp);

/* Body wrench [T (N), tau_x, tau_y, tau_z (N m)] produced by rotor speeds w[4]. */
void hs_quad_wrench(const hs_quad_params_t *qp, const double w_rad_s[4], double wrench[4]);

/* Inverse of hs_quad_wrench in w^2 (exact for the X layout): squared rotor speeds
 * [(rad/s)^2] that produce the wrench; may be negative or above w_max^2 (not clipped). */
void hs_quad_mix(const hs_quad_params_t *qp, const double wrench[4], double w_sq[4]);

/* ---- attitude helpers (q is normalised internally; any non-zero q is accepted) ---- */

/* Row-major R_w_b (v_w = R v_b) of q / |q|. */
void hs_quat_to_rot(const double q[4], double R_w_b[9]);
/* Z-Y-X yaw angle in (-pi, pi] [rad]. */
double hs_quat_yaw(const double q[4]);
/* Yaw-frame velocity u_b = Rz(psi)^T v_w. */
void hs_quad_u_b(const double x[HS_QUAD_NX], double u_b[3]);
/* Exact yaw rate d(psi)/dt [rad/s] from q and omega_b:
 *   psi_dot = (R33 omega_z + R32 omega_y) / (R11^2 + R21^2)
 * (= (cos(phi) omega_z + sin(phi) omega_y) / cos(theta)); singular at pitch +-90 deg. */
double hs_quad_yaw_rate(const double q[4], const double omega_b[3]);

#endif /* HS_QUAD_H */
