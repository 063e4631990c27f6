/*
 * cleanup.h - what a host_sim program removes when SIGINT or SIGTERM ends it
 * (host_sim run, adse_replay, adse_lcmlog2csv).
 *
 * Every temporary output file and folder lock (outfile.h) is listed in a static
 * table while it exists, and so are the agent processes of an LCM run
 * (lcm/supervise.c). The handler does only what is async-signal-safe: SIGTERM to
 * the children, unlink/rmdir of the table's paths, the program's message on
 * stderr (write), _exit(128 + signal): 130 for SIGINT, 143 for SIGTERM.
 *
 * A run may ask for a soft stop (hs_cleanup_soft): while it is on, the first
 * signal only sets the flag hs_cleanup_stop_flag() points at (the world stops
 * before its next tick, tells its agents, removes its files and exits 128 +
 * signal itself); a second signal, or one at any other time, ends the program
 * at once as above.
 *
 * Outputs are renamed into place with the signals held (hs_cleanup_hold): a
 * signal that comes before that point places nothing; one that comes while the
 * files are renamed waits, and is dropped when the program ends 0 with them.
 * The table's paths are copied in: the caller's buffers may go away.
 */
#ifndef HS_CLEANUP_H
#define HS_CLEANUP_H

#include <signal.h>
#include <stdbool.h>
#include <sys/types.h>

#define HS_CLEANUP_FILES 16 /* temporary files and locks at once (a run has at most 7) */
#define HS_CLEANUP_CHILDREN 16

/* Catch SIGINT and SIGTERM from now on; prog names the program in the default message. */
void hs_cleanup_install(const char *prog);

/* The message of a signal: head, "SIGINT" or "SIGTERM", tail, a line break (each cut at 1 KiB). */
void hs_cleanup_message(const char *head, const char *tail);

/* Remove path (rmdir when dir) on a signal: its slot, or -1 when the table is full. */
int hs_cleanup_add(const char *path, bool dir);
/* The slot's path is no longer removed (slot -1: nothing). */
void hs_cleanup_drop(int slot);

/* SIGTERM to pid on a signal; forget it once reaped. */
void hs_cleanup_add_child(pid_t pid);
void hs_cleanup_drop_child(pid_t pid);

/* on: the next signal only sets the stop flag (see above); off: signals end the program. */
void hs_cleanup_soft(bool on);
const volatile sig_atomic_t *hs_cleanup_stop_flag(void);
/* The signal that asked for the stop (0: none) and the name of a signal ("SIGINT"). */
int hs_cleanup_stopped(void);
const char *hs_signal_name(int sig);

/* Hold SIGINT and SIGTERM in this thread: returns the signal that came meanwhile, the
 * soft stop's included (0: none). hs_cleanup_release lets a held signal end the program. */
int hs_cleanup_hold(void);
void hs_cleanup_release(void);

/* End the program as a signal would (the files removed, the message, 128 + sig). */
void hs_cleanup_exit(int sig);

#endif /* HS_CLEANUP_H */
