/*
 * traj.h - trajectories.csv: every agent's true and estimated pose, one row
 * every log_every ticks (the rows of timeseries.csv, same t_s).
 *
 * Columns (host_sim/README.md, "trajectories.csv"): t_s, then per agent i
 *   x_i, y_i, z_i, psi_i           true position [m] and yaw [rad], world frame W
 *   xh_i, yh_i, zh_i, psih_i       agent i's estimate q_hat_i: position [m] and yaw
 *                                  [rad] in the team's common estimate frame, which
 *                                  is W only up to a translation, a yaw and the scale
 *                                  the team estimates (tools/plot_traj.py aligns it)
 */
#ifndef HS_TRAJ_H
#define HS_TRAJ_H

#include <stdio.h>
#include "runner.h"

void hs_traj_header(FILE *f, int n_agents);
void hs_traj_row(FILE *f, const hs_tick_t *io);

#endif /* HS_TRAJ_H */
