/*
 * make_stream.c - synthetic replay input stream for the on-target test, until
 * host_sim records a paper-1 run (the lead switches test-target to it with
 * FW_STREAM=...).
 *
 *   make_stream OUT.adri [N_TICKS [seed]]
 *
 * Three agents on smooth prescribed trajectories (agent 0, the recorded one,
 * flies a slow loop; 1 and 2 drift), every pair reciprocal. Agent 0's record
 * per tick: body-frame velocity, roll/pitch/yaw with consistent body rates, a
 * 50 Hz camera frame (exposure 4 ms before the tick) with body-frame bearings
 * of 1 and 2, and the messages 1 and 2 sent at the previous tick, encoded with
 * the real LCM codec (their bearings, bearing rates, poses in a shared frame,
 * chi_hat on the edge 1-2 that 1 owns). The stream is open loop: agent 0's
 * motion does not follow its commands - it exercises the loop, not the
 * paper's closed-loop result.
 *
 * Hostile traffic at fixed ticks exercises every drop path and a rejected
 * step: a truncated message, a radio frame and one cut short, a message with a broken fingerprint, a message from
 * an unknown sender, an older duplicate of a sender in the same tick, a NaN
 * velocity and a tick without a state estimate.
 * Deterministic (no RNG): same binary, same bytes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "adse/agent.h"
#include "adse_frame.h"
#include "adse_msg_lcm.h"
#include "replay_write.h"

#define N_AG 3
#define TICK_US 2000
#define FRAME_EVERY 10
#define FRAME_LAG_US 4000

typedef struct {
    double x, y, z;
} v3;

static v3 mk(double x, double y, double z)
{
    v3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}
static v3 sub(v3 a, v3 b) { return mk(a.x - b.x, a.y - b.y, a.z - b.z); }
static double nrm(v3 a) { return sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
static v3 scl(v3 a, double s) { return mk(a.x * s, a.y * s, a.z * s); }
static v3 rotz_t(double psi, v3 a) /* Rz(psi)^T a */
{
    const double c = cos(psi), s = sin(psi);
    return mk(c * a.x + s * a.y, -s * a.x + c * a.y, a.z);
}

/* World position [m] and yaw [rad] of agent i at t [s]. */
static v3 pos(int i, double t)
{
    switch (i) {
    case 0: return mk(0.6 * sin(0.9 * t), 0.5 * (1.0 - cos(0.7 * t)), 1.0 + 0.1 * sin(1.3 * t));
    case 1: return mk(2.0 + 0.2 * sin(0.5 * t + 1.0), 0.3 + 0.15 * t / (1.0 + 0.1 * t), 1.4);
    default: return mk(0.8 - 0.1 * sin(0.4 * t), 2.1 + 0.2 * cos(0.6 * t), 0.7 + 0.05 * t / (1.0 + t));
    }
}
static double yaw(int i, double t) { return 0.3 * (double)i - 0.4 + 0.2 * sin(0.3 * t + (double)i); }
static double roll0(double t) { return 0.05 * sin(6.283185307179586 * 0.7 * t); }
static double pitch0(double t) { return 0.04 * sin(6.283185307179586 * 0.5 * t + 1.0); }

static const double H = 1e-4; /* central differences [s] */
static v3 vel_w(int i, double t) { return scl(sub(pos(i, t + H), pos(i, t - H)), 0.5 / H); }
static double yaw_rate(int i, double t) { return (yaw(i, t + H) - yaw(i, t - H)) * 0.5 / H; }
/* Bearing from i to j in i's yaw frame. */
static v3 bearing_y(int i, int j, double t)
{
    const v3 d = sub(pos(j, t), pos(i, t));
    return rotz_t(yaw(i, t), scl(d, 1.0 / nrm(d)));
}
static v3 bearing_rate_y(int i, int j, double t)
{
    return scl(sub(bearing_y(i, j, t + H), bearing_y(i, j, t - H)), 0.5 / H);
}
static adse_vec3_t rv(v3 a) { return adse_v3((adse_real_t)a.x, (adse_real_t)a.y, (adse_real_t)a.z); }

/* The message agent j broadcast at tick time t [s]. */
static void message(adse_msg_t *m, int j, int64_t t_us, uint32_t seq)
{
    const double t = (double)t_us * 1e-6;
    int k, n = 0, c;
    memset(m, 0, sizeof *m);
    m->sender = (adse_id_t)j;
    m->seq = seq;
    m->t_us = t_us;
    /* Estimation frame = world shifted by 0.1 m (no common frame is assumed anyway). */
    m->pose.p = rv(sub(pos(j, t), mk(0.1, -0.1, 0.0)));
    m->pose.psi = (adse_real_t)yaw(j, t);
    m->p_dot = rv(vel_w(j, t));
    m->psi_dot = (adse_real_t)yaw_rate(j, t);
    m->u_b = rv(rotz_t(yaw(j, t), vel_w(j, t)));
    m->w = (adse_real_t)yaw_rate(j, t);
    for (k = 0; k < N_AG; ++k) {
        if (k == j) continue;
        m->bearing_id[n] = (uint8_t)k;
        m->bearing[n] = rv(bearing_y(j, k, t));
        m->bearing_rate[n] = rv(bearing_rate_y(j, k, t));
        /* the lower id owns the edge: 1 owns 1-2 and reports 1/d (slightly off) */
        m->chi_hat[n] = (j < k) ? (adse_real_t)(0.95 / nrm(sub(pos(k, t), pos(j, t)))) : ADSE_R(0.0);
        n++;
    }
    m->n_bearings = (uint8_t)n;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        m->cons[c].x = (adse_real_t)(0.01 * (double)(c + 1) * (1.0 + 0.1 * sin(t + (double)j)));
        m->cons[c].z = (adse_real_t)(0.001 * (double)j * t);
    }
}

static void add_msg(adse_replay_in_t *r, const adse_msg_t *m)
{
    uint8_t buf[ADSE_MSG_WIRE_SIZE];
    if (adse_msg_encode(buf, sizeof buf, m) != ADSE_MSG_WIRE_SIZE || adse_replay_in_add_rx(r, buf, sizeof buf) != 0) {
        fprintf(stderr, "make_stream: encode/add failed\n");
        exit(1);
    }
}

/* The camera frame of tick t_us: agent 0's bearings of the others, exposed FRAME_LAG_US before. */
static void camera_frame(adse_replay_in_t *r, int64_t t_us)
{
    int j;
    const int64_t te_us = t_us > FRAME_LAG_US ? t_us - FRAME_LAG_US : t_us;
    const double te = (double)te_us * 1e-6;
    int n = 0;
    r->has_frame = true;
    r->frame.t_us = te_us;
    r->frame.roll_rad = (float)roll0(te);
    r->frame.pitch_rad = (float)pitch0(te);
    for (j = 1; j < N_AG; ++j) {
        const v3 b = bearing_y(0, j, te);
        r->frame.b[n].id = (uint8_t)j;
        adse_sensor_rotate_to_body(r->frame.b[n].beta_b, adse_v3((adse_real_t)b.x, (adse_real_t)b.y, (adse_real_t)b.z),
                                   r->frame.roll_rad, r->frame.pitch_rad);
        n++;
    }
    r->frame.n = (uint8_t)n;
}

/* The messages the team sent at the previous tick (an occasional loss of sender 2's). */
static void team_messages(adse_replay_in_t *r, long k, int64_t t_us)
{
    adse_msg_t m;
    int j;
    for (j = 1; j < N_AG; ++j) {
        if (k % 97 == 13 && j == 2) continue; /* occasional loss */
        message(&m, j, t_us - TICK_US, (uint32_t)k);
        add_msg(r, &m);
    }
}

/* The hostile traffic of tick k (t_us): every drop path of the loop. 0, or -1 if a frame
 * could not be encoded. */
static int hostile(adse_replay_in_t *r, long k, int64_t t_us)
{
    adse_msg_t m;
    if (k == 200) { /* truncated message: 200 B is neither a whole message nor a radio frame */
        message(&m, 1, t_us - TICK_US, (uint32_t)k);
        {
            uint8_t buf[ADSE_MSG_WIRE_SIZE];
            (void)adse_msg_encode(buf, sizeof buf, &m);
            (void)adse_replay_in_add_rx(r, buf, 200);
        }
    }
    if (k == 250 || k == 260) { /* a radio frame (codec/frame) of sender 3, then one cut short */
        adse_frame_tx_t tx;
        uint8_t buf[ADSE_FRAME_MAX];
        int n;
        message(&m, 3, t_us - TICK_US / 2, (uint32_t)k);
        adse_frame_tx_init(&tx, ADSE_FRAME_ALL_CHANNELS);
        n = adse_frame_encode(&tx, buf, 64, &m);
        if (n <= 0) {
            fprintf(stderr, "make_stream: frame encoding failed (%d)\n", n);
            return -1;
        }
        (void)adse_replay_in_add_rx(r, buf, (size_t)(k == 250 ? n : n - 5));
    }
    if (k == 300) { /* broken fingerprint */
        uint8_t buf[ADSE_MSG_WIRE_SIZE];
        message(&m, 2, t_us - TICK_US, (uint32_t)k);
        (void)adse_msg_encode(buf, sizeof buf, &m);
        buf[0] ^= 0x5Au;
        (void)adse_replay_in_add_rx(r, buf, sizeof buf);
    }
    if (k == 400) { /* unknown sender */
        message(&m, 1, t_us - TICK_US, (uint32_t)k);
        m.sender = 7;
        add_msg(r, &m);
    }
    if (k == 500) { /* a second, older message of sender 1 in the same tick (newer than the last accepted) */
        message(&m, 1, t_us - TICK_US - 1000, (uint32_t)k);
        add_msg(r, &m);
    }
    if (k == 550) { /* a stale message of sender 2 (older than the one accepted last tick) */
        message(&m, 2, t_us - 3 * TICK_US, (uint32_t)k - 2u);
        add_msg(r, &m);
    }
    return 0;
}

int main(int argc, char **argv)
{
    adse_params_t prm;
    adse_agent_config_t cfg;
    adse_replay_writer_t w;
    static adse_replay_in_t r;
    long n_ticks = argc > 2 ? strtol(argv[2], NULL, 10) : 3000;
    long k;

    if (argc < 2 || n_ticks <= 0) {
        fprintf(stderr, "usage: %s OUT.adri [N_TICKS [seed]]\n", argv[0]);
        return 1;
    }
    adse_params_default(&prm);
    prm.n_agents = N_AG;
    memset(&cfg, 0, sizeof cfg);
    cfg.id = 0;
    cfg.n_nbrs = 2;
    cfg.nbr[0].id = 1;
    cfg.nbr[0].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    cfg.nbr[1].id = 2;
    cfg.nbr[1].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    /* initial estimate: off the truth by a scale (the thing to estimate) */
    cfg.pose0.p = rv(scl(sub(pos(0, 0.0), mk(0.1, -0.1, 0.0)), 1.0));
    cfg.pose0.psi = (adse_real_t)yaw(0, 0.0);
    cfg.seed = 42u;
    /*
     * u0 explicit: a zero u0 draws the direction with rng_unit, whose three
     * rng_normal() calls sit in one argument list (unspecified evaluation order:
     * x86-64 and Cortex-M gcc differ). Pass "seed" as 3rd argument to test that path.
     */
    if (!(argc > 3 && strcmp(argv[3], "seed") == 0)) cfg.u0_b = adse_v3(ADSE_R(0.3), ADSE_R(-0.2), ADSE_R(0.05));
    if (adse_replay_writer_open(&w, argv[1], &prm, &cfg) != 0) {
        perror(argv[1]);
        return 1;
    }
    for (k = 0; k < n_ticks; ++k) {
        const int64_t t_us = (int64_t)(k + 1) * TICK_US;
        const double t = (double)t_us * 1e-6;
        const v3 u_y = rotz_t(yaw(0, t), vel_w(0, t));
        const double ph = roll0(t), th = pitch0(t), ps_dot = yaw_rate(0, t);
        const double ph_dot = (roll0(t + H) - roll0(t - H)) * 0.5 / H;
        const double th_dot = (pitch0(t + H) - pitch0(t - H)) * 0.5 / H;

        adse_replay_in_clear(&r, t_us);
        r.state_valid = true;
        r.state.t_us = t_us;
        adse_sensor_rotate_to_body(r.state.v_b, adse_v3((adse_real_t)u_y.x, (adse_real_t)u_y.y, (adse_real_t)u_y.z),
                                   (float)ph, (float)th);
        r.state.roll_rad = (float)ph;
        r.state.pitch_rad = (float)th;
        r.state.yaw_rad = (float)yaw(0, t);
        /* Euler-rate -> body-rate kinematics (inverse of the loop's yaw-rate map) */
        r.state.rate_b[0] = (float)(ph_dot - ps_dot * sin(th));
        r.state.rate_b[1] = (float)(th_dot * cos(ph) + ps_dot * cos(th) * sin(ph));
        r.state.rate_b[2] = (float)(-th_dot * sin(ph) + ps_dot * cos(th) * cos(ph));

        if (k % FRAME_EVERY == 0) camera_frame(&r, t_us);
        if (k > 0) team_messages(&r, k, t_us);
        if (hostile(&r, k, t_us) != 0) return 1; /* hostile traffic */
        if (k == 600) r.state.v_b[0] = nanf(""); /* rejected step: ADSE_E_VEL_NONFINITE */
        if (k == 700) r.state_valid = false;     /* no estimate: step skipped */
        if (adse_replay_writer_tick(&w, &r) != 0) {
            fprintf(stderr, "make_stream: write failed\n");
            return 1;
        }
    }
    if (adse_replay_writer_close(&w) != 0) {
        fprintf(stderr, "make_stream: close failed\n");
        return 1;
    }
    printf("make_stream: %ld ticks -> %s\n", n_ticks, argv[1]);
    return 0;
}
