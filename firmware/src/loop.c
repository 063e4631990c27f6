/*
 * loop.c - the fixed-rate adse loop. Contract in loop.h, HAL in adse_hal.h.
 *
 * Why the shape: adse_agent_input_t carries up to ADSE_MAX_NEIGHBORS whole
 * messages (about 1.6 KiB) and the agent state is several KiB, so every big
 * object lives in the single static instance below and the tick's own stack
 * stays a few hundred bytes.
 */
#include "loop.h"

#include <string.h>
#include "adse_hal.h"
#include "adse_msg_lcm.h"
#include "adse_sensor.h"

typedef struct {
    adse_params_t prm;
    adse_agent_t agent;
    adse_agent_input_t in;
    adse_agent_output_t out;
    adse_msg_t rx_msg;
    adse_hal_state_t st;
    adse_hal_frame_t frame;
    uint8_t rx_buf[ADSE_MSG_WIRE_SIZE + 1]; /* one spare byte: a longer frame is detected, not truncated */
    uint8_t tx_buf[ADSE_MSG_WIRE_SIZE];
    uint32_t hal_frames_dropped;
    adse_loop_counters_t cnt;
    adse_loop_report_t rep;
    bool ready;
} loop_t;

static loop_t L;

adse_status_t adse_loop_init(const adse_params_t *prm, const adse_agent_config_t *cfg)
{
    adse_status_t s;
    memset(&L, 0, sizeof L);
    if (prm == NULL || cfg == NULL) return ADSE_E_PARAM;
    L.prm = *prm;
    s = adse_agent_init(&L.agent, &L.prm, cfg);
    L.ready = (s == ADSE_OK);
    L.rep.status = ADSE_E_STATE;
    L.rep.out = &L.out;
    return s;
}

/*
 * Decode, screen and de-duplicate every frame waiting in the radio. A frame is
 * decoded straight into the next free slot of the step's input (no copy of the
 * ~300 B message per frame); only when every slot is taken (then the frame can
 * only supersede one: adse_agent_offer_msg) does it go to the scratch L.rx_msg.
 */
static void receive(int64_t now_us)
{
    int k;
    L.in.n_msgs = 0;
    for (k = 0; k < ADSE_LOOP_MAX_RX; ++k) {
        int n = adse_hal_radio_recv(L.rx_buf, sizeof L.rx_buf);
        adse_msg_t *m = L.in.n_msgs < ADSE_MAX_NEIGHBORS ? &L.in.msg[L.in.n_msgs] : &L.rx_msg;
        adse_status_t st;
        if (n == 0) break;
        L.cnt.n_rx++;
        if (n != ADSE_MSG_WIRE_SIZE) {
            L.cnt.n_rx_size++;
            continue;
        }
        if (adse_msg_decode(m, L.rx_buf, (size_t)n) != ADSE_WIRE_OK) {
            L.cnt.n_rx_decode++;
            continue;
        }
        /* lib's intake rule: one message per sender, the newest */
        st = adse_agent_offer_msg(&L.agent, &L.prm, &L.in, m, now_us);
        if (st == ADSE_E_DUPLICATE)
            L.cnt.n_rx_superseded++;
        else if (st != ADSE_OK)
            L.cnt.n_rx_invalid++;
    }
}

/* The new camera frame de-rotated into the step's input, or no frame (none arrived, or refused). */
static void camera(void)
{
    if (adse_hal_camera_poll(&L.frame, &L.hal_frames_dropped)) {
        L.cnt.n_frames_dropped = L.hal_frames_dropped;
        if (adse_sensor_frame_to_input(&L.in, &L.frame) == ADSE_SENSOR_OK) return;
        L.cnt.n_frame_bad++;
    }
    L.in.has_frame = false;
    L.in.n_bearings = 0;
}

static void command(const float u[3], float w)
{
    L.rep.u_cmd_y[0] = u[0];
    L.rep.u_cmd_y[1] = u[1];
    L.rep.u_cmd_y[2] = u[2];
    L.rep.w_cmd = w;
    adse_hal_setpoint(L.rep.u_cmd_y, w);
}

adse_status_t adse_loop_tick(void)
{
    static const float hover[3] = {0.0f, 0.0f, 0.0f};
    const int64_t now_us = adse_hal_time_us();
    adse_status_t s;
    float u[3];

    L.cnt.n_ticks++;
    L.rep.t_us = now_us;
    if (!L.ready) {
        L.rep.status = ADSE_E_STATE;
        command(hover, 0.0f);
        return ADSE_E_STATE;
    }
    receive(now_us);
    camera();
    if (!adse_hal_state_read(&L.st) || adse_sensor_state_to_input(&L.in, &L.st) != ADSE_SENSOR_OK) {
        L.cnt.n_state_invalid++;
        L.rep.status = ADSE_E_STATE;
        command(hover, 0.0f);
        return ADSE_E_STATE;
    }
    L.in.t_us = now_us;

    s = adse_agent_step(&L.agent, &L.prm, &L.in, &L.out);
    L.rep.status = s;
    if (s < 0) {
        /* Rejected input: the agent is unchanged and *out unspecified. Hover, send nothing. */
        L.cnt.n_steps_rejected++;
        command(hover, 0.0f);
        return s;
    }
    if (s == ADSE_OK)
        L.cnt.n_steps_ok++;
    else
        L.cnt.n_steps_warn++;
    u[0] = (float)L.out.u_cmd_b.x;
    u[1] = (float)L.out.u_cmd_b.y;
    u[2] = (float)L.out.u_cmd_b.z;
    command(u, (float)L.out.w_cmd);
    if (adse_msg_encode(L.tx_buf, sizeof L.tx_buf, &L.out.msg) != ADSE_MSG_WIRE_SIZE ||
        adse_hal_radio_send(L.tx_buf, ADSE_MSG_WIRE_SIZE) != 0) {
        L.cnt.n_tx_fail++;
    }
    return s;
}

const adse_loop_report_t *adse_loop_report(void) { return &L.rep; }
const adse_loop_counters_t *adse_loop_counters(void) { return &L.cnt; }
const adse_agent_t *adse_loop_agent(void) { return &L.agent; }
