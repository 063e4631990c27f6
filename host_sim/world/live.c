/*
 * live.c - the simulated world as a truth source (see live.h).
 */
#include "live.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "agents.h"
#include "autopilot.h"
#include "bus.h"
#include "fleet.h"
#include "quad.h"
#include "recorder.h"
#include "rng.h"
#include "sensors.h"

typedef struct {
    const hs_scenario_t *sc;
    int n;
    hs_fleet_t *fleet;
    rng_t sensor_rng[ADSE_MAX_AGENTS];
    hs_clocks_t clocks; /* each agent's own clock (clock.h) */
    hs_bus_t bus;
    hs_recorder_t rec;
} live_t;

static void read_truth(const live_t *w, hs_truth_t *tr)
{
    int i, k;
    for (i = 0; i < w->n; ++i) {
        const double *x = hs_fleet_state(w->fleet, i);
        for (k = 0; k < 3; ++k) {
            tr->p_w[i][k] = x[HS_QUAD_P_W + k];
            tr->v_w[i][k] = x[HS_QUAD_V_W + k];
        }
        hs_quat_to_rot(x + HS_QUAD_Q, tr->R_w_b[i]);
        tr->psi[i] = hs_quat_yaw(x + HS_QUAD_Q);
    }
}

/* Truth at t, every agent's sensors, the messages due; the recorded agent's record. */
static int live_sense(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    live_t *w = self;
    int i;
    read_truth(w, &io->truth);
    io->n_outliers = 0;
    hs_recorder_begin(&w->rec, hs_clock_agent(&w->clocks, w->rec.agent >= 0 ? w->rec.agent : 0, io->t_us));
    for (i = 0; i < w->n; ++i) {
        adse_agent_input_t *in = &io->in[i];
        adse_sensor_state_t st;
        adse_sensor_frame_t f;
        const int64_t t_i = hs_clock_agent(&w->clocks, i, io->t_us); /* what agent i's clock reads */
        if (hs_sense_motion(w->sc, &io->truth, i, hs_fleet_state(w->fleet, i), io->t_us, &w->sensor_rng[i], &st, in)) {
            snprintf(err, errlen,
                     "t = %.3f s: agent %d: attitude beyond the sensor adapter's range (|pitch| >= %.0f deg)",
                     (double)io->t_us * 1e-6, i, (double)ADSE_SENSOR_PITCH_MAX_RAD * 57.29577951308232);
            return -1;
        }
        st.t_us = t_i; /* the agent reads its own clock */
        in->t_us = t_i;
        in->has_frame = false;
        in->n_bearings = 0;
        {
            const bool frame = io->frame && !hs_sense_frame_lost(w->sc, &w->sensor_rng[i]);
            if (frame) {
                io->n_outliers += hs_sense_camera(w->sc, &io->truth, i, io->t_us, &w->sensor_rng[i], &f, in);
                f.t_us = t_i; /* the exposure, by the agent's clock */
                in->frame_t_us = t_i;
            }
            hs_recorder_sensed(&w->rec, i, &st, frame ? &f : NULL);
        }
        hs_bus_due(&w->bus, i, io->t_us, io->rx[i], io->rx_len[i], &io->n_rx[i], &io->link);
        hs_recorder_rx(&w->rec, i, (const uint8_t(*)[ADSE_MSG_WIRE_SIZE])io->rx[i], io->rx_len[i], io->n_rx[i]);
    }
    return hs_recorder_tick(&w->rec, err, errlen);
}

/* The agents' messages onto the bus, their velocity / yaw-rate commands to the autopilots. */
static int live_act(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    live_t *w = self;
    int i;
    for (i = 0; i < w->n; ++i) {
        double u[3];
        /* only the ticks it broadcasts at (adse/agent.h, 'Broadcast') */
        if (io->out[i].send && hs_bus_send(&w->bus, i, io->t_us, &io->out[i].msg, &io->link, err, errlen) != 0)
            return -1;
        u[0] = (double)io->out[i].u_cmd_b.x;
        u[1] = (double)io->out[i].u_cmd_b.y;
        u[2] = (double)io->out[i].u_cmd_b.z;
        hs_fleet_set_setpoint(w->fleet, i, u, (double)io->out[i].w_cmd);
    }
    return 0;
}

static int live_advance(void *self, const hs_tick_t *io, char *err, size_t errlen)
{
    live_t *w = self;
    if (hs_fleet_advance(w->fleet, io->t_us + w->sc->tick_us) != 0) {
        snprintf(err, errlen, "t = %.3f s: CVODE failed to integrate the fleet", (double)io->t_us * 1e-6);
        return -1;
    }
    return 0;
}

static int live_close(void *self, bool ok, char *err, size_t errlen)
{
    live_t *w = self;
    char cerr[512];
    int rc = 0;
    if (w == NULL) return 0;
    if (hs_recorder_close(&w->rec, cerr, sizeof cerr) != 0 && ok) {
        snprintf(err, errlen, "%s", cerr);
        rc = -1;
    }
    hs_fleet_destroy(w->fleet);
    hs_bus_free(&w->bus);
    free(w);
    return rc;
}

static hs_fleet_t *create_fleet(const hs_scenario_t *sc, char *err, size_t errlen)
{
    hs_quad_params_t qp;
    hs_autopilot_params_t ap;
    double x0[ADSE_MAX_AGENTS * HS_QUAD_NX];
    int i;
    hs_quad_params_default(&qp);
    hs_autopilot_params_default(&ap);
    memset(x0, 0, sizeof x0);
    for (i = 0; i < sc->n_agents; ++i) {
        double *x = x0 + i * HS_QUAD_NX;
        const double h = hs_quad_hover_rotor_speed(&qp);
        int r;
        memcpy(x + HS_QUAD_P_W, sc->agent[i].p_w, sizeof(double) * 3);
        x[HS_QUAD_Q + 0] = cos(sc->agent[i].psi_rad / 2.0);
        x[HS_QUAD_Q + 3] = sin(sc->agent[i].psi_rad / 2.0);
        for (r = 0; r < 4; ++r) x[HS_QUAD_ROTOR_W + r] = h;
    }
    return hs_fleet_create(sc->n_agents, &qp, &ap, x0, sc->rtol, sc->atol, err, errlen);
}

void *hs_live_open(const hs_scenario_t *sc, double duration_s, const char *record_path, int record_agent,
                   hs_truth_src_t *src, char *err, size_t errlen)
{
    live_t *w = calloc(1, sizeof *w);
    adse_agent_config_t cfg;
    int i;
    if (w == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    w->sc = sc;
    w->n = sc->n_agents;
    for (i = 0; i < w->n; ++i) w->sensor_rng[i] = rng_stream(sc->seed, 1, (uint64_t)i, 0);
    hs_clocks_init(&w->clocks, sc);
    if (hs_bus_init(&w->bus, sc, err, errlen) != 0) {
        free(w);
        return NULL;
    }
    hs_agent_config(sc, record_path != NULL ? record_agent : 0, &cfg);
    if (hs_recorder_open(&w->rec, record_path, record_agent, &sc->params, &cfg, err, errlen) != 0) {
        hs_bus_free(&w->bus);
        free(w);
        return NULL;
    }
    w->fleet = create_fleet(sc, err, errlen);
    if (w->fleet == NULL) {
        (void)live_close(w, false, err, errlen);
        return NULL;
    }
    *src = (hs_truth_src_t){
        w,
        (int64_t)llround((duration_s > 0.0 ? duration_s : sc->duration_s) * 1e6 / (double)sc->tick_us),
        live_sense,
        live_act,
        live_advance,
        live_close};
    return w;
}
