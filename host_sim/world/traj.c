/*
 * traj.c - trajectories.csv (see traj.h).
 */
#include "traj.h"

void hs_traj_header(FILE *f, int n_agents)
{
    int i;
    fprintf(f, "t_s");
    for (i = 0; i < n_agents; ++i) fprintf(f, ",x_%d,y_%d,z_%d,psi_%d", i, i, i, i);
    for (i = 0; i < n_agents; ++i) fprintf(f, ",xh_%d,yh_%d,zh_%d,psih_%d", i, i, i, i);
    fprintf(f, "\n");
}

void hs_traj_row(FILE *f, const hs_tick_t *io)
{
    int i;
    fprintf(f, "%.3f", (double)io->t_us * 1e-6);
    for (i = 0; i < io->n; ++i) {
        const double *p = io->truth.p_w[i];
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g", p[0], p[1], p[2], io->truth.psi[i]);
    }
    for (i = 0; i < io->n; ++i) {
        const adse_pose_t *q = &io->out[i].tel.pose;
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g", (double)q->p.x, (double)q->p.y, (double)q->p.z, (double)q->psi);
    }
    fprintf(f, "\n");
}
