/*
 * transport_end.c - the end of an LCM run (see transport.h): STOP until every agent
 * reports DONE (and, when the world spawned them, exits cleanly), then the report.
 */
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "transport_int.h"
#include "adse_sim_ctrl.h"

int hs_lcm_world_close(hs_lcm_world_t *t, bool ok, FILE *report, char *err, size_t errlen)
{
    int i, rc = 0;
    if (t == NULL) return 0;
    if (t->n > 0) {
        if (!ok) t->last_tick = -1;
        if (ok) {
            const double t0 = now_s();
            double next = 0.0;
            for (;;) {
                bool all = true, gone = true;
                for (i = 0; i < t->n; ++i) all &= t->done[i];
                gone = hs_procs_gone(&t->procs);
                if (all && (t->wait_agents || gone)) break;
                if (now_s() - t0 > CLOSE_S) {
                    char miss[64];
                    hs_lcm_list_missing(t, t->done, miss, sizeof miss);
                    snprintf(err, errlen, "after STOP: no DONE from agent(s) %s within %.0f s", miss, CLOSE_S);
                    rc = -1;
                    break;
                }
                if (now_s() >= next) {
                    (void)hs_lcm_publish_ctrl(t, ADSE_SIM_CTRL_STOP);
                    next = now_s() + HELLO_MS * 1e-3;
                }
                (void)lcm_handle_timeout(t->lcm, 10);
                for (i = 0; i < t->n; ++i) {
                    int stt;
                    if (hs_procs_exited(&t->procs, i, &stt) && !(WIFEXITED(stt) && WEXITSTATUS(stt) == 0) && rc == 0) {
                        snprintf(err, errlen, "agent %d did not exit cleanly after STOP (status %d)", i, stt);
                        rc = -1;
                    }
                }
            }
        } else {
            (void)hs_lcm_publish_ctrl(t, ADSE_SIM_CTRL_STOP);
        }
        hs_procs_kill(&t->procs, ok ? 1.0 : 0.5);
        if (report != NULL) {
            (void)hs_print_rejects(report, "lcm: world", t->rej);
            fprintf(report, "\nlcm: world: %llu duplicate replies, %llu inputs sent again, %llu events logged\n",
                    t->n_dup_replies, t->n_resent, t->log.n_events);
            for (i = 0; i < t->n && ok; ++i) {
                char who[32];
                snprintf(who, sizeof who, "lcm: agent %d", i);
                (void)hs_print_rejects(report, who, t->agent_rej[i]);
                fprintf(report, "\n");
            }
        }
    }
    if (hs_evlog_close(&t->log) != 0 && ok && rc == 0) {
        snprintf(err, errlen, "writing the LCM log failed (%s)", hs_evlog_error(&t->log));
        rc = -1;
    }
    lcm_destroy(t->lcm);
    free(t);
    return rc;
}
