/*
 * cleanup.c - the signal cleanup of the host_sim programs (see cleanup.h).
 */
#include "cleanup.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define MSG_MAX 1024

/* Written by the program, read by the handler: a slot's path is complete before its flag is set. */
static char g_path[HS_CLEANUP_FILES][PATH_MAX];
static volatile sig_atomic_t g_used[HS_CLEANUP_FILES]; /* 0 free, 1 a file, 2 a folder */
static volatile pid_t g_child[HS_CLEANUP_CHILDREN];
static char g_head[MSG_MAX], g_tail[MSG_MAX];
static volatile sig_atomic_t g_soft, g_stop;
static pid_t g_owner; /* a forked child before its exec has the table too, and leaves it alone */

static void put(const char *s)
{
    size_t n = strlen(s);
    while (n > 0) {
        const ssize_t w = write(STDERR_FILENO, s, n);
        if (w <= 0) return;
        s += w;
        n -= (size_t)w;
    }
}

const char *hs_signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

void hs_cleanup_exit(int sig)
{
    int k;
    if (getpid() == g_owner) {
        for (k = 0; k < HS_CLEANUP_CHILDREN; ++k)
            if (g_child[k] > 0) (void)kill(g_child[k], SIGTERM);
        for (k = 0; k < HS_CLEANUP_FILES; ++k) {
            if (g_used[k] == 1) (void)unlink(g_path[k]);
        }
        for (k = HS_CLEANUP_FILES - 1; k >= 0; --k) /* folders after their files */
            if (g_used[k] == 2) (void)rmdir(g_path[k]);
        put(g_head);
        put(hs_signal_name(sig));
        put(g_tail);
        put("\n");
    }
    _exit(128 + sig);
}

static void on_signal(int sig)
{
    if (g_soft && !g_stop) {
        g_stop = sig;
        return;
    }
    hs_cleanup_exit(sig);
}

static void copy(char *dst, const char *src, size_t n)
{
    const size_t k = strlen(src) < n - 1 ? strlen(src) : n - 1;
    memcpy(dst, src, k);
    dst[k] = '\0';
}

void hs_cleanup_message(const char *head, const char *tail)
{
    copy(g_head, head, sizeof g_head);
    copy(g_tail, tail, sizeof g_tail);
}

void hs_cleanup_install(const char *prog)
{
    struct sigaction sa;
    char head[MSG_MAX];
    g_owner = getpid();
    snprintf(head, sizeof head, "%.*s: interrupted by ", (int)sizeof head - 32, prog);
    hs_cleanup_message(head, ": its temporary files removed");
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT); /* the handler is not interrupted by the other one */
    sigaddset(&sa.sa_mask, SIGTERM);
    sa.sa_flags = 0; /* no SA_RESTART: a blocking wait returns (EINTR) and a soft stop is seen at once */
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);
}

int hs_cleanup_add(const char *path, bool dir)
{
    int k;
    if (strlen(path) >= PATH_MAX) return -1;
    for (k = 0; k < HS_CLEANUP_FILES; ++k) {
        if (g_used[k] == 0) {
            memcpy(g_path[k], path, strlen(path) + 1);
            g_used[k] = dir ? 2 : 1;
            return k;
        }
    }
    return -1;
}

void hs_cleanup_drop(int slot)
{
    if (slot >= 0 && slot < HS_CLEANUP_FILES) g_used[slot] = 0;
}

void hs_cleanup_add_child(pid_t pid)
{
    int k;
    for (k = 0; k < HS_CLEANUP_CHILDREN; ++k) {
        if (g_child[k] <= 0) {
            g_child[k] = pid;
            return;
        }
    }
}

void hs_cleanup_drop_child(pid_t pid)
{
    int k;
    for (k = 0; k < HS_CLEANUP_CHILDREN; ++k)
        if (g_child[k] == pid) g_child[k] = 0;
}

void hs_cleanup_soft(bool on) { g_soft = on ? 1 : 0; }

const volatile sig_atomic_t *hs_cleanup_stop_flag(void) { return &g_stop; }

int hs_cleanup_stopped(void) { return (int)g_stop; }

static sigset_t stop_signals(void)
{
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    return s;
}

int hs_cleanup_hold(void)
{
    sigset_t s = stop_signals(), pend;
    (void)sigprocmask(SIG_BLOCK, &s, NULL);
    if (g_stop) return (int)g_stop;
    sigemptyset(&pend);
    if (sigpending(&pend) != 0) return 0;
    return sigismember(&pend, SIGINT) == 1 ? SIGINT : sigismember(&pend, SIGTERM) == 1 ? SIGTERM : 0;
}

void hs_cleanup_release(void)
{
    sigset_t s = stop_signals();
    g_soft = 0;
    (void)sigprocmask(SIG_UNBLOCK, &s, NULL);
}
