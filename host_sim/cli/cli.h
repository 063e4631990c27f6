/*
 * cli.h - the `host_sim run` command, shared with adse_replay (replay_main.c).
 */
#ifndef HS_CLI_H
#define HS_CLI_H

/* `host_sim run ARGS...` (argv without the program and command names); returns the exit code. */
int hs_cli_run(int argc, char **argv);

/* Program name in messages ("host_sim", "adse_replay"); defined by the program's main file. */
extern const char *hs_cli_name;

#endif /* HS_CLI_H */
