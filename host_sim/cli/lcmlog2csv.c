/*
 * lcmlog2csv.c - adse_lcmlog2csv: an LCM log of an adse run as CSV files.
 *
 *   adse_lcmlog2csv LOG DIR
 *
 * DIR/events.csv   every event: index, receive time, channel, bytes, what it is
 *                  (the adse type, or why it is not one: size, fingerprint)
 * DIR/inputs.csv   ADSE_IN_<i>: tick, agent, sensor input (bearings), messages carried
 * DIR/outputs.csv  ADSE_OUT_<i>: tick, agent, status, message counts, command and the
 *                  whole telemetry (columns from host_sim/lcm_conv.c)
 * DIR/world.csv    ADSE_WORLD: tick, true positions and yaws, link counters
 * Packets that do not decode are listed in events.csv only. Files are written
 * to temporaries and renamed when complete. Exit: 0 ok, 1 failed, 2 bad usage.
 */
#include <errno.h>
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "lcm_conv.h"
#include "node.h"
#include "adse_agent_status.h"
#include "adse_sim_ctrl.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"
#include "adse_world_state.h"

enum { F_EVENTS, F_INPUTS, F_OUTPUTS, F_WORLD, F_N };
static const char *const fname[F_N] = { "events.csv", "inputs.csv", "outputs.csv", "world.csv" };

static const char *classify(const lcm_eventlog_event_t *ev, int64_t hash, int size, const char *name)
{
    const int r = hs_lcm_check(ev->data, (size_t)ev->datalen, hash, size);
    return r == 0 ? name : r == HS_REJ_FINGERPRINT ? "bad-fingerprint" : "bad-size";
}

int main(int argc, char **argv)
{
    char tmp[F_N][4096], path[F_N][4096];
    FILE *f[F_N];
    lcm_eventlog_t *log;
    lcm_eventlog_event_t *ev;
    static adse_tick_input in;
    static adse_tick_output out;
    static adse_world_state ws;
    int k, rc = 0;
    if (argc != 3) {
        fprintf(stderr, "usage: adse_lcmlog2csv LOG DIR   (an LCM log of host_sim run --transport lcm --lcm-log LOG)\n");
        return 2;
    }
    log = lcm_eventlog_create(argv[1], "r");
    if (log == NULL) { fprintf(stderr, "adse_lcmlog2csv: %s: cannot read it as an LCM log\n", argv[1]); return 2; }
    if (mkdir(argv[2], 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "adse_lcmlog2csv: %s: cannot create this folder (%s)\n", argv[2], strerror(errno));
        return 2;
    }
    for (k = 0; k < F_N; ++k) {
        snprintf(path[k], sizeof path[k], "%s/%s", argv[2], fname[k]);
        snprintf(tmp[k], sizeof tmp[k], "%s/.%s.tmp", argv[2], fname[k]);
        f[k] = fopen(tmp[k], "w");
        if (f[k] == NULL) { fprintf(stderr, "adse_lcmlog2csv: cannot write %s (%s)\n", tmp[k], strerror(errno)); return 2; }
    }
    fprintf(f[F_EVENTS], "event,utime_us,channel,bytes,decoded_as\n");
    fprintf(f[F_INPUTS], "run_id,tick,t_us,agent,u_b_x,u_b_y,u_b_z,w,has_frame,frame_t_us,n_bearings");
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) fprintf(f[F_INPUTS], ",b%d_id,b%d_x,b%d_y,b%d_z", k, k, k, k);
    fprintf(f[F_INPUTS], ",n_rx\n");
    fprintf(f[F_OUTPUTS], "run_id,tick,t_us,agent,status,rx_delivered,rx_rejected,msg_seq");
    hs_output_csv_header(f[F_OUTPUTS]);
    fprintf(f[F_OUTPUTS], "\n");
    fprintf(f[F_WORLD], "run_id,tick,t_us,msgs_sent,msgs_lost,msgs_duplicated");
    for (k = 0; k < ADSE_MAX_AGENTS; ++k) fprintf(f[F_WORLD], ",p_w_%d_x,p_w_%d_y,p_w_%d_z,psi_%d", k, k, k, k);
    fprintf(f[F_WORLD], "\n");
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        const char *what = "other";
        if (strcmp(ev->channel, "ADSE_CTRL") == 0) {
            what = classify(ev, __adse_sim_ctrl_get_hash(), HS_LCM_SIZE(adse_sim_ctrl), "adse.sim_ctrl");
        } else if (strncmp(ev->channel, "ADSE_STATUS_", 12) == 0) {
            what = classify(ev, __adse_agent_status_get_hash(), HS_LCM_SIZE(adse_agent_status), "adse.agent_status");
        } else if (strncmp(ev->channel, "ADSE_IN_", 8) == 0) {
            what = classify(ev, __adse_tick_input_get_hash(), HS_LCM_SIZE(adse_tick_input), "adse.tick_input");
            if (what[0] == 'a' && adse_tick_input_decode(ev->data, 0, ev->datalen, &in) == ev->datalen) {
                fprintf(f[F_INPUTS], "%lld,%lld,%lld,%d,%.17g,%.17g,%.17g,%.17g,%d,%lld,%d", (long long)in.run_id,
                        (long long)in.tick, (long long)in.t_us, in.agent_id, in.u_b[0], in.u_b[1], in.u_b[2], in.w,
                        in.has_frame ? 1 : 0, (long long)in.frame_t_us, in.n_bearings);
                for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k)
                    fprintf(f[F_INPUTS], ",%d,%.17g,%.17g,%.17g", in.bearing_id[k], in.bearing[k][0], in.bearing[k][1],
                            in.bearing[k][2]);
                fprintf(f[F_INPUTS], ",%d\n", in.n_rx);
            }
        } else if (strncmp(ev->channel, "ADSE_OUT_", 9) == 0) {
            what = classify(ev, __adse_tick_output_get_hash(), HS_LCM_SIZE(adse_tick_output), "adse.tick_output");
            if (what[0] == 'a' && adse_tick_output_decode(ev->data, 0, ev->datalen, &out) == ev->datalen) {
                adse_agent_output_t o;
                const char *why = "";
                if (out.status >= 0 && hs_output_from_lcm(&out, ADSE_MAX_AGENTS, &o, &why) == 0) {
                    fprintf(f[F_OUTPUTS], "%lld,%lld,%lld,%d,%d,%d,%d,%d", (long long)out.run_id, (long long)out.tick,
                            (long long)out.t_us, out.agent_id, out.status, out.rx_delivered, out.rx_rejected, out.msg.seq);
                    hs_output_csv_row(f[F_OUTPUTS], &o);
                    fprintf(f[F_OUTPUTS], "\n");
                } else {
                    what = out.status < 0 ? "adse.tick_output(refused input)" : "adse.tick_output(invalid)";
                }
            }
        } else if (strcmp(ev->channel, "ADSE_WORLD") == 0) {
            what = classify(ev, __adse_world_state_get_hash(), HS_LCM_SIZE(adse_world_state), "adse.world_state");
            if (what[0] == 'a' && adse_world_state_decode(ev->data, 0, ev->datalen, &ws) == ev->datalen) {
                fprintf(f[F_WORLD], "%lld,%lld,%lld,%lld,%lld,%lld", (long long)ws.run_id, (long long)ws.tick,
                        (long long)ws.t_us, (long long)ws.msgs_sent, (long long)ws.msgs_lost, (long long)ws.msgs_duplicated);
                for (k = 0; k < ADSE_MAX_AGENTS; ++k)
                    fprintf(f[F_WORLD], ",%.17g,%.17g,%.17g,%.17g", ws.p_w[k][0], ws.p_w[k][1], ws.p_w[k][2], ws.psi[k]);
                fprintf(f[F_WORLD], "\n");
            }
        }
        fprintf(f[F_EVENTS], "%lld,%lld,%s,%d,%s\n", (long long)ev->eventnum, (long long)ev->timestamp, ev->channel,
                ev->datalen, what);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    for (k = 0; k < F_N; ++k) if (fclose(f[k]) != 0) rc = 1;
    for (k = 0; k < F_N && rc == 0; ++k) if (rename(tmp[k], path[k]) != 0) rc = 1;
    if (rc != 0) {
        for (k = 0; k < F_N; ++k) remove(tmp[k]);
        fprintf(stderr, "adse_lcmlog2csv: writing the CSV files in %s failed\n", argv[2]);
        return 1;
    }
    return 0;
}
