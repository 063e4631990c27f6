/*
 * fuzz_agent.c - libFuzzer target: the agent step's inputs, structured.
 * The bytes choose a built-in scenario (paper-1..4) and an agent of it, then
 * a run of ticks: each tick's time step, measured velocity and yaw rate, a
 * camera frame (bearings: neighbour id and a direction, usually normalised)
 * and received messages (sender, time, every field), each value either small
 * and plausible or raw IEEE bits (NaN, inf, huge). Each tick is stepped on a
 * configured agent. Contract (adse/agent.h): a rejected input (negative
 * status) leaves the agent byte-for-byte unchanged; an accepted one gives
 * finite commands, message and telemetry.
 * ADSE_FUZZ_AGENT_FINITE=0 in the environment turns the finiteness check off
 * (it found accepted ticks that drove the estimate to 1e37 and the commands to
 * inf/NaN until lib bounded its inputs physically, issue 16; tests/fuzz/known/
 * keeps them). A tick beyond max_dt_us is a resume (ADSE_W_RESUMED), stepped
 * as one nominal tick. ADSE_FUZZ_TRACE=1 prints every tick.
 */
#include <math.h>
#include <string.h>

#include "adse/agent.h"
#include "agents.h"
#include "fuzz.h"
#include "fuzz_src.h"
#include "scenario.h"

/* One tick's input at the agent's next time; 0 when the bytes run out. */
static int tick_input(src_t *s, adse_agent_input_t *in, int64_t *t)
{
    int k;
    if (s->n == 0) return 0;
    memset(in, 0, sizeof *in);
    *t += (u8(s) & 1) ? 2000 : (int64_t)u16(s) - 1000;
    in->t_us = *t;
    in->u_b = vec(s);
    in->w = real(s);
    in->has_frame = u8(s) & 1;
    in->frame_t_us = *t - (int64_t)u16(s);
    in->n_bearings = u8(s) % (ADSE_MAX_NEIGHBORS + 2);
    for (k = 0; k < ADSE_MAX_NEIGHBORS && k < in->n_bearings; ++k) {
        in->bearing[k].id = u8(s) % (ADSE_MAX_AGENTS + 1);
        in->bearing[k].beta = unit(s);
    }
    in->n_msgs = u8(s) % 4;
    for (k = 0; k < in->n_msgs; ++k) message(s, &in->msg[k], *t);
    return 1;
}

static int finite3(adse_vec3_t v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static void check_output(const adse_agent_output_t *o)
{
    const adse_agent_telemetry_t *t = &o->tel;
    int k;
    FUZZ_CHECK(finite3(o->u_cmd_b) && isfinite(o->w_cmd), "accepted input: finite commands");
    FUZZ_CHECK(finite3(o->msg.pose.p) && isfinite(o->msg.pose.psi) && finite3(o->msg.p_dot) && isfinite(o->msg.psi_dot),
               "accepted input: finite outgoing pose and rates");
    for (k = 0; k < ADSE_CONS_CHANNELS; ++k)
        FUZZ_CHECK(isfinite(o->msg.cons[k].x) && isfinite(o->msg.cons[k].z), "accepted input: finite consensus");
    FUZZ_CHECK(isfinite(t->lambda_bar) && isfinite(t->energy) && isfinite(t->k_E) && isfinite(t->w_lambda) &&
                   finite3(t->u_F_b) && isfinite(t->w_F),
               "accepted input: finite telemetry");
    for (k = 0; k < t->n_nbrs && k < ADSE_MAX_NEIGHBORS; ++k)
        FUZZ_CHECK(isfinite(t->nbr[k].chi_hat) && isfinite(t->nbr[k].lambda) && isfinite(t->nbr[k].energy) &&
                       isfinite(t->nbr[k].psi_ij),
                   "accepted input: finite neighbour telemetry");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const names[] = {"paper-1", "paper-2", "paper-3", "paper-4"};
    static hs_scenario_t sc[4];
    static int loaded;
    static adse_agent_t ag, before;
    static adse_agent_input_t in;
    static adse_agent_output_t out;
    src_t s = {data, size};
    adse_agent_config_t cfg;
    const hs_scenario_t *c;
    int64_t t = INT64_C(1000000);
    char err[256];
    int k;
    const char *fin = getenv("ADSE_FUZZ_AGENT_FINITE");
    const int trace = getenv("ADSE_FUZZ_TRACE") != NULL, finite_on = fin == NULL || strcmp(fin, "0") != 0;
    if (!loaded) {
        for (k = 0; k < 4; ++k)
            if (hs_scenario_load_builtin(&sc[k], names[k], err, sizeof err) != 0) abort();
        loaded = 1;
    }
    c = &sc[u8(&s) % 4];
    hs_agent_config(c, u8(&s) % c->n_agents, &cfg);
    FUZZ_CHECK(adse_agent_init(&ag, &c->params, &cfg) == ADSE_OK, "a built-in agent initialises");
    for (k = 0; k < 64 && tick_input(&s, &in, &t); ++k) {
        adse_status_t st;
        memcpy(&before, &ag, sizeof ag);
        st = adse_agent_step(&ag, &c->params, &in, &out);
        if (trace)
            fprintf(stderr, "tick %d t_us %lld n_msgs %d status %d u_cmd %g %g %g w_cmd %g pose %g %g %g %g\n", k,
                    (long long)in.t_us, in.n_msgs, (int)st, (double)out.u_cmd_b.x, (double)out.u_cmd_b.y,
                    (double)out.u_cmd_b.z, (double)out.w_cmd, (double)out.msg.pose.p.x, (double)out.msg.pose.p.y,
                    (double)out.msg.pose.p.z, (double)out.msg.pose.psi);
        if (st < 0)
            FUZZ_CHECK(memcmp(&before, &ag, sizeof ag) == 0, "rejected input: the agent byte-for-byte unchanged");
        else if (finite_on)
            check_output(&out);
    }
    return 0;
}
