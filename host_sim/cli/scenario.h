/*
 * scenario.h - what a host_sim run is made of, and how it is read.
 *
 * Scenarios are JSON documents (parsed with jansson); the built-in ones
 * (paper-1, paper-2, ...) are compiled in and go through the same parser, so a
 * custom file has exactly the built-ins' format. See host_sim/README.md.
 */
#ifndef HS_SCENARIO_H
#define HS_SCENARIO_H

#include <stddef.h>
#include <stdint.h>
#include <jansson.h>
#include <stdbool.h>

#include "adse/agent.h"
#include "adse/rigidity.h"

#define HS_MAX_EDGES (ADSE_MAX_AGENTS * ADSE_MAX_NEIGHBORS)
#define HS_LINK_LATENCY_MAX 50 /* link.latency_ticks (the bus sizes its inbox from the longest delay: world/bus.c) */

typedef struct {
    double p_w[3];    /* true initial position [m] */
    double psi_rad;   /* true initial yaw */
    double p_hat0[3]; /* initial estimate, shared estimation frame */
    double psi_hat0_rad;
    double p_des[3];    /* desired formation (formation motions): position [m] */
    double psi_des_rad; /* ... and yaw; only the bearings they define matter */
} hs_agent_init_t;

#define HS_MAX_LINK_EVENTS 16

/* link.frame_mtu when a scenario does not say (issue 12: a wire frame of <= 64 B by default) */
#define HS_FRAME_MTU_DEFAULT 64

/* The link model (world/link.h; host_sim/README.md "Link model"). */
typedef struct {
    int latency_ticks;         /* the scenario's latency_ticks (>= 1), 0 when latency_s was given */
    int64_t latency_us;        /* mean one-way delay: latency_ticks * tick_us, or latency_s */
    int64_t jitter_us;         /* delay uniform in [latency - jitter, latency + jitter], jitter <= latency */
    double loss;               /* probability a frame is dropped on a link, [0, 1) (the long-run rate under bursts) */
    double burst_loss;         /* mean loss burst length in frames (Gilbert-Elliott), 0: independent losses */
    double duplicate;          /* probability a frame is delivered twice, [0, 1) */
    int64_t bandwidth_Bps;     /* per sending agent, 0: unlimited */
    int64_t bandwidth_burst_B; /* token bucket depth, 0: two frames */
    int frame_mtu; /* 0: the whole message (LCM, ADSE_MSG_WIRE_SIZE: 299 B); else radio frames of at most this (adse_frame.h) */
    int n_outages;
    struct {
        int agent;
        int64_t from_us, until_us; /* silent during [from, until) */
    } outage[HS_MAX_LINK_EVENTS];
    int n_reboots;
    struct {
        int agent;
        int64_t at_us, up_us; /* down during [at, up), re-initialised at the first tick >= up */
    } reboot[HS_MAX_LINK_EVENTS];
} hs_link_t;

#define HS_MAX_OCCLUSIONS 16

typedef struct {
    char name[64];
    char description[256];
    int n_agents;
    hs_agent_init_t agent[ADSE_MAX_AGENTS];
    int n_edges;
    adse_edge_t edge[HS_MAX_EDGES]; /* directed sensing edges (i measures j) */
    bool has_formation;             /* agent[].p_des / psi_des_rad are set */
    double duration_s;
    uint64_t seed;
    int64_t tick_us;  /* control/communication tick (2000) */
    int64_t frame_us; /* camera period (20000) */
    int log_every;    /* timeseries row every N ticks */
    /* how often the metrics' global diagnostics are computed (host_sim/README.md, "Metrics and their cost"):
     * lambda_6^B every global_every ticks, the all-pairs scale error every scale_every ticks (and on every row) */
    int global_every, scale_every;
    double bearing_noise_rad;  /* std of angular bearing noise on the sphere */
    double velocity_noise_mps; /* std of velocity noise per axis */
    double fov_half_angle_rad; /* 0: omnidirectional */
    /* a real camera (issue 11): each detection replaced by a random direction with probability
     * outlier_fraction; every robot in view detected (detect_all: also those that are not sensing
     * neighbours, with their ids); whole frames lost with probability frame_dropout; occlusions */
    double outlier_fraction;
    bool detect_all;
    double frame_dropout;
    int n_occlusions;
    struct {
        int agent, target;         /* target is out of agent's view */
        int64_t from_us, until_us; /* during [from, until) */
    } occlusion[HS_MAX_OCCLUSIONS];
    /* seeded randomisation of the initial estimate (per agent, from the run's seed) */
    double p_hat0_sigma_m;     /* N(0, sigma^2) on each component of p_hat0 */
    double psi_hat0_sigma_rad; /* N(0, sigma^2) on psi_hat0 */
    /* every agent's own clock (scenario "clocks", host_sim/world/clock.h): spread of offset and drift */
    double clock_offset_s, clock_drift_ppm;
    double rtol, atol; /* CVODE tolerances */
    hs_link_t link;
    adse_params_t params; /* agent parameters (paper defaults + overrides) */
} hs_scenario_t;

/* Names of the built-in scenarios, NULL-terminated. */
const char *const *hs_scenario_builtin_names(void);
const char *hs_scenario_builtin_description(const char *name);

/*
 * Load a built-in by name, or a JSON file by path. On error returns -1 and
 * writes a message naming the source, the field, the value and what was
 * expected into err.
 */
int hs_scenario_load_builtin(hs_scenario_t *sc, const char *name, char *err, size_t errlen);
int hs_scenario_load_file(hs_scenario_t *sc, const char *path, char *err, size_t errlen);
int hs_scenario_load_string(hs_scenario_t *sc, const char *json, const char *source, char *err, size_t errlen);

/* 1 and the reason in msg when link.frame_mtu's frames make some item older than
 * params.max_msg_age_us at its receivers (scenario_link.c), else 0. A warning, not an error. */
int hs_link_age_warning(const hs_scenario_t *sc, char *msg, size_t n);

/* The JSON document of a built-in (for `host_sim show`; the caller's to json_decref), NULL if unknown. */
json_t *hs_scenario_builtin_doc(const char *name);

#endif /* HS_SCENARIO_H */
