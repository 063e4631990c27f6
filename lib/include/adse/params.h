/*
 * adse/params.h - the team-wide parameters of the agent step: ONE table.
 *
 * Every scalar parameter is one row of ADSE_PARAMS_TABLE below. From the rows
 * come: the members of adse_params_t (group `top`; the other groups are the
 * leaf modules' parameter structs, whose members the rows name), the defaults
 * (adse_params_default), the range checks (adse_params_check), the leaf
 * defaults functions (adse_loc_params_paper, ...), and, through the
 * descriptors (adse_param_desc), the scenario JSON keys and `show` output of
 * host_sim, the replay stream's parameter block (codec/replay) and the
 * parameter tables of the READMEs (`host_sim params --markdown`).
 *
 * Adding a parameter: one row here (and, for a leaf group, the member in the
 * leaf's struct: a build-time check catches a member without a row), plus its
 * use. Nothing else is edited by hand.
 *
 * Row: X(group, type, name, key, default, min, max, unit, doc)
 *   group    top | loc | sfm | active | cons | cons_outer | nullspace: where the member lives
 *   type     U8 | BOOL | MOTION | INT | I64 | REAL (the C type of the member)
 *   key      the scenario JSON key (in "params") and the replay field name
 *   default  the paper's value (Sect. V) where the paper has one, else adse's choice (the
 *            comment above the row says why)
 *   min,max  the accepted range, both ends included; cross-field conditions (max_dt_us >=
 *            tick_us, chi_min < chi_max, E_lo < E_hi, Euler stability, the physical bounds
 *            above the commanded motion) are in adse_params_check
 *   unit     SI unit ("-" for none)
 *
 * Reentrant, no allocation. adse_params_check costs one pass over the rows
 * plus the cross-field conditions (init time only, never per tick).
 */
#ifndef ADSE_PARAMS_H
#define ADSE_PARAMS_H

#include "adse/config.h"
#include "adse/status.h"
#include "adse/consensus.h"
#include "adse/formation.h"
#include "adse/localize.h"
#include "adse/observ.h"
#include "adse/sfm.h"

/* What the agent does with its velocity (adse/motion.h: one file per mode). */
typedef enum {
    ADSE_MOTION_HOLD = 0,            /* command zero velocity (localize only) */
    ADSE_MOTION_ACTIVE = 1,          /* unconstrained active law (12), paper case 1 */
    ADSE_MOTION_RANDOM = 2,          /* random direction at constant |u| = sqrt(2 nu*), paper case 2 */
    ADSE_MOTION_FORMATION = 3,       /* bearing formation control (u^F, w^F), paper case 3 */
    ADSE_MOTION_FORMATION_ACTIVE = 4 /* formation + null-space active law (13)-(16), paper case 4 */
} adse_motion_t;
#define ADSE_MOTION_COUNT 5

/* clang-format off */
#define ADSE_PARAMS_TABLE(X) \
    X(top, INT,    n_agents,         "n_agents",         6,      2,     65535, "-",       "team size N (agent ids 0 .. N-1)") \
    X(top, MOTION, motion,           "motion",           1,      0,     4,     "-",         "motion mode (adse_motion_t; scenario: active, random, formation, formation-active, hold)") \
    X(top, I64,    tick_us,          "tick_us",          2000,   100,   1e6,   "us",        "nominal tick, dt of the first tick (paper: 2 ms)") \
    X(top, I64,    max_dt_us,        "max_dt_us",        100000, 100,   1e7,   "us",        "a tick later than this after the previous one resumes (ADSE_W_RESUMED)") \
    X(top, I64,    max_msg_age_us,   "max_msg_age_us",   100000, 1,     1e7,   "us",        "neighbour data older than this is not used") \
    X(top, I64,    link_latency_us,  "link_latency_us",  2000,   0,     1e7,   "us",        "stated least one-way latency of a message, added to the age the receiver measures (adse/agent.h, 'Clocks'; default: one tick)") \
    X(top, I64,    broadcast_period_us, "broadcast_period_us", 2000, 100, 1e6, "us",        "the agent broadcasts its message this often (adse/agent.h, 'Broadcast'; default: every tick; at most max_msg_age_us)") \
    X(top, REAL,   clock_drift_ppm,  "clock_drift_ppm",  400.0,  0,     1e5,   "ppm",       "bound on the drift of two agents' clocks against each other (2 x 200 ppm crystals)") \
    X(top, REAL,   bearing_norm_tol, "bearing_norm_tol", 1e-3,   1e-7,  0.25,  "-",         "| |beta| - 1 | accepted on input bearings") \
    X(top, REAL,   bearing_zero,     "bearing_zero",     1e-3,   1e-7,  0.25,  "-",         "|beta| below this is a zero bearing") \
    X(top, REAL,   max_speed_mps,    "max_speed_mps",    50.0,   0.1,   1e3,   "m/s",       "own and neighbours' measured speed above this is not physical: input rejected (racing quadrotors reach ~40 m/s); at least twice the speed the motion laws command, max(sqrt(2 nu_star), u_F_max)") \
    X(top, REAL,   max_rate_rad_s,   "max_rate_rad_s",   50.0,   2,     1e3,   "rad/s",     "own and neighbours' measured yaw rate above this is not physical: input rejected; at least 2 (the airframe's own yaw reaches 0.5 rad/s in paper-1, 1.5 in paper-4, with commands below 0.6) and 3 (w_lambda_max + k_yaw_fov camera_fov_half_angle_rad), the commanded yaw rate") \
    X(top, REAL,   max_pos_m,        "max_pos_m",        1e5,    1.0,   1e7,   "m",         "a neighbour's estimated position beyond this in any axis is rejected (radio range)") \
    X(top, REAL,   max_est_rate,     "max_est_rate",     1e4,    1.0,   1e6,   "m/s",       "a neighbour's estimate or bearing rate beyond this is rejected (the filter's k_L/d_min per edge is 1e3)") \
    X(top, REAL,   relyaw_min_xy,    "relyaw_min_xy",    0.05,   1e-4,  0.99,  "-",         "least horizontal norm of a bearing for the relative yaw (Sect. III-C)") \
    X(top, REAL,   bearing_gate_rad, "bearing_gate_rad", 0.03,   0,     3.2,   "rad",       "outlier gate at no stated noise: a detection farther than sqrt(this^2 + (3.5 bearing_sigma_rad)^2) from the predicted bearing (7) is not used (0: off)") \
    X(top, U8,     bearing_reacquire, "bearing_reacquire", 5,    1,     200,   "frames",    "after this many gated detections in a row the next one is taken (the prediction is lost)") \
    X(top, BOOL,   predict_bearings, "predict_bearings", 1,      0,     1,     "-",         "propagate held bearings with (7) between camera frames (else hold them)") \
    X(top, REAL,   camera_fov_rad,   "camera_fov_half_angle_rad", 0.0, 0, 3.1416, "rad",    "stated half-angle of the camera's view around body x (default: sensors.fov_half_angle_deg); > 0: the agent also yaws toward its sensed neighbours (adse/agent.h, 'Field of view'); 0: omnidirectional, the paper's") \
    X(top, REAL,   k_yaw_fov,        "k_yaw_fov",        1.0,    0,     100,   "1/s",       "gain of that yaw law: w_cmd += k_yaw_fov x (the azimuth of the middle of the smallest arc holding the sensed neighbours' bearings, saturated at camera_fov_half_angle_rad)") \
    X(top, REAL,   p,                "p",                -5.0,     -50,   -0.1,  "-",         "exponent of the p-norm (11)") \
    X(top, REAL,   lambda_floor,     "lambda_floor",     1e-2,   1e-12, 1,     "m^2/s^2",   "floor of lambda_ij before the negative power of (11)") \
    X(top, I64,    energy_window_us, "energy_window_us", 1e6,    1e3,   1e9,   "us",        "window T of the innovation energy (10), a multiple of 50 us") \
    X(top, REAL,   random_turn,      "random_turn",      1.0,      0,     100,   "rad/sqrt(s)", "direction diffusion of the random motion (case 2)") \
    X(top, REAL,   k_F,              "k_F",              4.0,      1e-6,  1e3,   "m/s",       "gain of the bearing formation law (not in the paper)") \
    X(top, REAL,   u_F_max,          "u_F_max",          2.0,      1e-3,  100,   "m/s",       "speed bound of the formation input (not in the paper)") \
    X(top, REAL,   E_lo,             "E_lo",             1e-4,   0,     1e3,   "-",         "lower threshold of k_E (16)") \
    X(top, REAL,   E_hi,             "E_hi",             1e-3,   1e-12, 1e3,   "-",         "upper threshold of k_E (16), above E_lo") \
    X(loc, REAL,   k_L,              "k_L",              100.0,    0,     1e4,   "1/s",       "bearing gain of the localization filter (6)") \
    X(loc, REAL,   k_d,              "k_d",              1.0,      0,     1e3,   "1/(m^2 s)", "distance gain of (6)") \
    X(loc, REAL,   d_min,            "d_min",            0.1,    1e-3,  100,   "m",         "estimated distances are floored here in 1/d") \
    X(loc, INT,    max_substeps,     "loc_max_substeps", 16,     1,     1000,  "-",         "most automatic sub-steps of one step of (6)") \
    X(sfm, REAL,   alpha,            "alpha",            10.0,     1e-6,  1e4,   "-",         "gain alpha of the SfM observer (8)") \
    X(sfm, REAL,   h,                "h",                10.0,     1e-6,  1e4,   "1/s",       "the two free eigenvalues of H in (8); h * tick_us below 2 (explicit Euler of (8); paper-1 diverges from h = 1200 at 2 ms)") \
    X(sfm, REAL,   chi_min,          "chi_min",          0.01,   1e-6,  100,   "1/m",       "lower bound of chi_hat (100 m: beyond any camera's range)") \
    X(sfm, REAL,   chi_max,          "chi_max",          10.0,     1e-6,  1e3,   "1/m",       "upper bound of chi_hat (0.1 m: closer than two airframes can be)") \
    X(sfm, REAL,   lambda_floor,     "sfm_lambda_floor", 1e-6,   1e-12, 1,     "m^2/s^2",   "lambda at or below this: H = h I in (8)") \
    X(sfm, REAL,   sigma_b,          "bearing_sigma_rad", 0.0,   0,     0.2,   "rad",       "stated bearing noise of a detection (1-sigma angle, as sensors.bearing_noise_deg; default: that value); > 0: the gains of (8) from its covariance (adse/sfm.h; 0: the paper's constant gains)") \
    X(sfm, REAL,   sigma_u,          "sfm_sigma_u",      0.002,  0,     10,    "m/s/sqrt(Hz)", "error density of u_ij in (8) and (7) under noise (velocity, relative yaw; 0.5 deg of relative-yaw noise at 0.7 m/s is ~0.001)") \
    X(sfm, REAL,   chi0_sigma,       "sfm_chi0_sigma",   1.0,    1e-3,  100,   "-",         "1-sigma error of chi_hat(t0) relative to it, under noise") \
    X(active, REAL, k_nu,            "k_nu",             10.0,     1e-6,  1e3,   "1/s",       "speed-norm gain of (12)") \
    X(active, REAL, nu_star,         "nu_star",          0.25,   1e-4,  100,   "m^2/s^2",   "desired nu = |u|^2/2 of (12)") \
    X(active, REAL, k_lambda,        "k_lambda",         15.0,     0,     1e3,   "-",         "gradient gain k_lambda of (12)") \
    X(cons, REAL,  gamma,            "consensus_gamma",  100.0,    1e-3,  1e3,   "1/s",       "input tracking gain of the consensus [31] of lambda^p and the barycenter") \
    X(cons, REAL,  k_p,              "consensus_k_p",    10.0,     0,     1e3,   "1/s",       "proportional coupling of that consensus") \
    X(cons, REAL,  k_i,              "consensus_k_i",    10.0,     0,     1e3,   "1/s",       "integral coupling of that consensus") \
    X(cons_outer, REAL, gamma,       "consensus_gamma_outer", 20.0, 1e-3, 1e3,   "1/s",       "input tracking gain of the consensus of E and the sum (14)") \
    X(cons_outer, REAL, k_p,         "consensus_k_p_outer", 10.0,  0,     1e3,   "1/s",       "proportional coupling of that consensus") \
    X(cons_outer, REAL, k_i,         "consensus_k_i_outer", 10.0,  0,     1e3,   "1/s",       "integral coupling of that consensus") \
    X(nullspace, REAL, k_w,          "k_w",              1.0,      1e-6,  1e3,   "1/s",       "damping k_w of (15)") \
    X(nullspace, REAL, gamma,        "gamma",            0.05,   1e-9,  1e3,   "m^2/s^2",   "gamma of (15)") \
    X(nullspace, REAL, k_lambda,     "k_lambda_w",       2.0,      1e-9,  1e3,   "-",         "k'_lambda of (15)") \
    X(nullspace, REAL, w_max,        "w_lambda_max",     0.6,    1e-6,  100,   "rad/s",     "bound of |w_lambda| (not in the paper)") \
    X(nullspace, REAL, w0,           "w_lambda0",        0.0,      -100,  100,   "rad/s",     "w_lambda(t0), |w0| <= w_lambda_max") \
    X(nullspace, REAL, k_x,          "k_w_excite",       20.0,     0,     1e3,   "1/s",       "rate at which |w_lambda| is raised toward k_E w_lambda_max while (16) is open (not in the paper; 0: (15) as printed)")
/* clang-format on */

/* The C type of each table type. */
#define ADSE_PT_CTYPE_U8 uint8_t
#define ADSE_PT_CTYPE_BOOL bool
#define ADSE_PT_CTYPE_MOTION adse_motion_t
#define ADSE_PT_CTYPE_INT int
#define ADSE_PT_CTYPE_I64 int64_t
#define ADSE_PT_CTYPE_REAL adse_real_t

/* Member path of a row inside adse_params_t. */
#define ADSE_PARAM_PATH(group, name) ADSE_PARAM_PATH_##group(name)
#define ADSE_PARAM_PATH_top(name) name
#define ADSE_PARAM_PATH_loc(name) loc.name
#define ADSE_PARAM_PATH_sfm(name) sfm.name
#define ADSE_PARAM_PATH_active(name) active.name
#define ADSE_PARAM_PATH_cons(name) cons.name
#define ADSE_PARAM_PATH_cons_outer(name) cons_outer.name
#define ADSE_PARAM_PATH_nullspace(name) nullspace.name

#define ADSE_PARAM_MEMBER_top(type, name) ADSE_PT_CTYPE_##type name;
#define ADSE_PARAM_MEMBER_loc(type, name)
#define ADSE_PARAM_MEMBER_sfm(type, name)
#define ADSE_PARAM_MEMBER_active(type, name)
#define ADSE_PARAM_MEMBER_cons(type, name)
#define ADSE_PARAM_MEMBER_cons_outer(type, name)
#define ADSE_PARAM_MEMBER_nullspace(type, name)
#define ADSE_PARAM_MEMBER(g, t, n, k, d, lo, hi, u, doc) ADSE_PARAM_MEMBER_##g(t, n)

/* Team-wide parameters (the same for every agent); members and units: the table. */
typedef struct {
    ADSE_PARAMS_TABLE(ADSE_PARAM_MEMBER)
    adse_loc_params_t loc;              /* (6) */
    adse_sfm_params_t sfm;              /* (8) */
    adse_active_params_t active;        /* (12) */
    adse_consensus_params_t cons;       /* [31] for lambda^p and the barycenter */
    adse_consensus_params_t cons_outer; /* [31] for E and the sum (14), which feed only (15)-(16) */
    adse_nullspace_params_t nullspace;  /* (15) */
} adse_params_t;

/* Row ids: ADSE_PARAM_<group>_<name>, in table order. */
#define ADSE_PARAM_ID(g, t, n, k, d, lo, hi, u, doc) ADSE_PARAM_##g##_##n,
typedef enum { ADSE_PARAMS_TABLE(ADSE_PARAM_ID) ADSE_PARAM_COUNT } adse_param_id_t;
#undef ADSE_PARAM_ID

typedef enum { ADSE_PT_U8, ADSE_PT_BOOL, ADSE_PT_MOTION, ADSE_PT_INT, ADSE_PT_I64, ADSE_PT_REAL } adse_param_type_t;

/* What the step needs of a row: where it is and its range (no strings: firmware). */
typedef struct {
    uint16_t offset;      /* offsetof(adse_params_t, <path>) */
    uint8_t type;         /* adse_param_type_t */
    adse_real_t min, max; /* accepted range, both included */
} adse_param_info_t;

/* The strings of a row (host tools; not linked into firmware that does not call it). */
typedef struct {
    const char *key;  /* scenario JSON key / replay field name */
    const char *path; /* member path, e.g. "loc.k_L" */
    const char *unit;
    const char *doc;
} adse_param_desc_t;

/* The paper's parameter set (Sect. V), dt = 2 ms, paper-1 motion. */
void adse_params_default(adse_params_t *prm);

/*
 * ADSE_OK, or ADSE_E_PARAM when a field is out of its range or a cross-field
 * condition fails; then *bad_id (may be NULL) names the row to blame (for a
 * cross-field condition, the second field of the relation).
 */
adse_status_t adse_params_check_field(const adse_params_t *prm, adse_param_id_t *bad_id);
/* adse_params_check_field without the row. */
adse_status_t adse_params_check(const adse_params_t *prm);

/*
 * The largest age of neighbour data, in ticks, at which the consensus [31] is
 * still stable for both gain sets (cons, cons_outer): the largest K such that
 * the held-state check (adse/consensus.h) passes for every hold 1..K, scanned
 * up to ceil(max_msg_age_us / tick_us) (data older are not used). The step
 * warns (ADSE_W_STALE, adse/agent.h 'Latency') when it uses data older than
 * this. The check models a hold; a latency on top of it is covered by taking
 * the age (hold + latency) as the hold, validated against the full delayed
 * map (tools/consensus_hold.py validate-delay: 300 random graphs, holds 1-10,
 * latencies 0-25 ticks, none accepted and unstable). 0 when params fail
 * adse_params_check. Cost: one hold check (128 x ADSE_MAX_NEIGHBORS modes)
 * per gain set and tick of the result: for init, not for the tick.
 */
int adse_params_cons_hold_max(const adse_params_t *prm);

/* Row id in [0, ADSE_PARAM_COUNT) -> its info / its strings. */
const adse_param_info_t *adse_param_info(adse_param_id_t id);
const adse_param_desc_t *adse_param_desc(adse_param_id_t id);
/* What row id must satisfy, in words: its range, and for the rows that
 * adse_params_check_field blames for a cross-field condition, that condition. */
const char *adse_params_relation(adse_param_id_t id);
/* The row whose key is key, or ADSE_PARAM_COUNT. */
adse_param_id_t adse_param_find(const char *key);

/* A row's value as a double / set from a double: integer rows truncate toward zero
 * and saturate at their C type's limits (NaN: the lower limit), so any v is defined;
 * no range check (adse_params_check does that). Host-side helpers. */
double adse_param_get(const adse_params_t *prm, adse_param_id_t id);
void adse_param_set(adse_params_t *prm, adse_param_id_t id, double v);

/* The leaf modules' defaults, from the table (one source for lib and tests). */
adse_loc_params_t adse_loc_params_paper(void);
adse_sfm_params_t adse_sfm_params_paper(void);
adse_active_params_t adse_active_params_paper(void);
adse_consensus_params_t adse_consensus_params_paper(void);       /* the `cons` row set */
adse_consensus_params_t adse_consensus_outer_params_paper(void); /* the `cons_outer` row set */
adse_nullspace_params_t adse_nullspace_params_paper(void);

#endif /* ADSE_PARAMS_H */
