/*
 * commands.h - the host_sim commands, one file each: run (cmd_run.c), list
 * and show (cmd_scenarios.c), params (cmd_params.c). Each takes its arguments (without the program
 * and command names) and returns the exit code (0, 1 failed, 2 bad usage).
 */
#ifndef HS_COMMANDS_H
#define HS_COMMANDS_H

int hs_cmd_run_main(int argc, char **argv);
int hs_cmd_list(int argc, char **argv);
int hs_cmd_show(int argc, char **argv);
int hs_cmd_params(int argc, char **argv);

#endif /* HS_COMMANDS_H */
