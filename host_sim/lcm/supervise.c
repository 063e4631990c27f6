/*
 * supervise.c - the agent processes of an LCM run (see supervise.h).
 */
#include "supervise.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cleanup.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* child i was reaped (its status in child_status[i]): the signal cleanup forgets it */
static void reaped(hs_procs_t *p, int i)
{
    hs_cleanup_drop_child(p->pid[i]);
    p->pid[i] = 0;
}

int hs_procs_init(hs_procs_t *p, const char *agent_bin, const char *const *agent_args, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    p->agent_args = agent_args;
    if (agent_bin != NULL) {
        snprintf(p->agent_bin, sizeof p->agent_bin, "%s", agent_bin);
    } else {
        char self[PATH_MAX - 16];
        const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        char *slash;
        if (n <= 0) {
            snprintf(err, errlen, "cannot locate adse_agent (/proc/self/exe: %s)", strerror(errno));
            return -1;
        }
        self[n] = '\0';
        slash = strrchr(self, '/');
        if (slash) *slash = '\0';
        snprintf(p->agent_bin, sizeof p->agent_bin, "%s/adse_agent", self);
    }
    return 0;
}

int hs_procs_check(hs_procs_t *p, char *err, size_t errlen)
{
    int i;
    for (i = 0; i < p->n; ++i) {
        int stt;
        if (p->pid[i] <= 0) continue;
        if (waitpid(p->pid[i], &stt, WNOHANG) == p->pid[i]) {
            const pid_t pid = p->pid[i];
            reaped(p, i);
            p->child_status[i] = stt;
            if (WIFEXITED(stt))
                snprintf(err, errlen, "agent %d (pid %d) exited with status %d (its messages are above)", i, (int)pid,
                         WEXITSTATUS(stt));
            else
                snprintf(err, errlen, "agent %d (pid %d) was killed by signal %d", i, (int)pid,
                         WIFSIGNALED(stt) ? WTERMSIG(stt) : 0);
            return -1;
        }
    }
    return 0;
}

int hs_procs_spawn(hs_procs_t *p, int i, const char *url, int64_t run_id, char *err, size_t errlen)
{
    char id[16], rid[32];
    const char *argv[40];
    int a = 0, k;
    pid_t pid;
    snprintf(id, sizeof id, "%d", i);
    snprintf(rid, sizeof rid, "%lld", (long long)run_id);
    argv[a++] = p->agent_bin;
    argv[a++] = "--id";
    argv[a++] = id;
    argv[a++] = "--lcm-url";
    argv[a++] = url;
    argv[a++] = "--run-id";
    argv[a++] = rid;
    argv[a++] = "--parent";
    for (k = 0; p->agent_args && p->agent_args[k] && a < 38; ++k) argv[a++] = p->agent_args[k];
    argv[a] = NULL;
    if (access(p->agent_bin, X_OK) != 0) {
        snprintf(err, errlen, "cannot run the agent program %s (%s); build it with make", p->agent_bin,
                 strerror(errno));
        return -1;
    }
    fflush(NULL);
    pid = fork();
    if (pid < 0) {
        snprintf(err, errlen, "fork: %s", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        execv(p->agent_bin, (char *const *)argv);
        fprintf(stderr, "host_sim: exec %s: %s\n", p->agent_bin, strerror(errno));
        _exit(127);
    }
    p->pid[i] = pid;
    hs_cleanup_add_child(pid); /* SIGTERM from the signal cleanup if host_sim is interrupted */
    return 0;
}

int hs_procs_exited(hs_procs_t *p, int i, int *status)
{
    if (p->pid[i] > 0 && waitpid(p->pid[i], &p->child_status[i], WNOHANG) == p->pid[i]) {
        reaped(p, i);
        *status = p->child_status[i];
        return 1;
    }
    return 0;
}

bool hs_procs_gone(const hs_procs_t *p)
{
    int i;
    for (i = 0; i < p->n; ++i)
        if (p->pid[i] != 0) return false;
    return true;
}

void hs_procs_kill(hs_procs_t *p, double grace_s)
{
    int i, sig;
    for (sig = 0; sig < 2; ++sig) {
        const double t0 = now_s();
        bool any = false;
        for (i = 0; i < p->n; ++i)
            if (p->pid[i] > 0) {
                kill(p->pid[i], sig == 0 ? SIGTERM : SIGKILL);
                any = true;
            }
        while (any && now_s() - t0 < grace_s) {
            any = false;
            for (i = 0; i < p->n; ++i) {
                if (p->pid[i] > 0) {
                    if (waitpid(p->pid[i], &p->child_status[i], WNOHANG) == p->pid[i])
                        reaped(p, i);
                    else
                        any = true;
                }
            }
            if (any) nanosleep(&(struct timespec){0, 10000000L}, NULL);
        }
    }
    for (i = 0; i < p->n; ++i)
        if (p->pid[i] > 0) {
            (void)waitpid(p->pid[i], &p->child_status[i], 0);
            reaped(p, i);
        }
}
