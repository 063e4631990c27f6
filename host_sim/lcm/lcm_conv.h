/*
 * lcm_conv.h - the one place where the agent's C structs meet the LCM
 * transport types (host_sim/lcm/adse_transport.lcm): a tick's input
 * (adse_agent_input_t + the wire messages due) and a tick's output (the whole
 * adse_agent_output_t: command, message, telemetry).
 *
 * Reals travel as double, so float -> double -> float gives back the same
 * bits: the world's metrics see exactly what an in-process step produced.
 *
 * When adse_agent_telemetry_t (or adse_nbr_telemetry_t, adse_agent_output_t)
 * gains a field: add it to the .lcm type and to the TEL_* lists in
 * lcm_conv.c; conversion both ways, the finiteness check and the CSV
 * columns of adse_lcmlog2csv all follow from those lists. A size guard in
 * lcm_conv.c stops the build until that is done.
 */
#ifndef HS_LCM_CONV_H
#define HS_LCM_CONV_H

#include <stdio.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse_msg_lcm.h"
#include "rx.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"

/* The input of tick `tick` for agent in's owner, with the n_rx wire messages due to it. */
void hs_input_to_lcm(adse_tick_input *L, int64_t run_id, int agent_id, int64_t tick, const adse_agent_input_t *in,
                     const uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], const uint16_t *rx_len, int n_rx);

/*
 * The sensor part of *L into *in (messages: hs_rx_filter on L->rx). -1 with a
 * reason in *why when a count or id is out of range (nothing written).
 * Values (finiteness, unit bearings, times) are adse_agent_step's to judge.
 */
int hs_input_from_lcm(const adse_tick_input *L, int n_agents, adse_agent_input_t *in, const char **why);

void hs_output_to_lcm(adse_tick_output *L, const adse_agent_output_t *out);

/*
 * *L into *out. -1 with a reason in *why (nothing written) when a real is not
 * finite (or out of range of adse_real_t: "... is not finite", naming it), a
 * count or id is out of range or
 * the message does not decode. Message field validation (adse_msg_validate)
 * is the caller's.
 */
int hs_output_from_lcm(const adse_tick_output *L, int n_agents, adse_agent_output_t *out, const char **why);

/*
 * 0 when every real of *out is finite; else -1 and *why names the first one
 * ("tel.p_dot_x is not finite"). The world checks every step's output with
 * it, in either transport (adse_agent_step promises finite state).
 */
int hs_output_finite(const adse_agent_output_t *out, const char **why);

/* CSV: the column names (",u_cmd_x,...", with nbr slots 0..ADSE_MAX_NEIGHBORS-1) and one row's values. */
void hs_output_csv_header(FILE *f);
void hs_output_csv_row(FILE *f, const adse_agent_output_t *out);

#endif /* HS_LCM_CONV_H */
