/*
 * main.c - the host_sim command line.
 *
 *   host_sim run (--scenario NAME | --scenario-file FILE) [--seed N] [--duration S] [--out DIR]
 *                [--transport inproc|lcm [--lcm-url URL] [--spawn-agents|--wait-agents] [--lcm-log FILE]]
 *   host_sim list
 *   host_sim show NAME
 *   host_sim --help
 *
 * Exit codes: 0 success, 1 the run failed (integration, agent rejected input),
 * 2 bad usage or input (flags, scenario, output folder). Outputs are written
 * to temporary files and renamed into place only when complete: a failed run
 * leaves nothing behind.
 */
#include <errno.h>
#include <jansson.h>
#include <limits.h>

#define HS_PATH_MAX 4096
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "replay.h"
#include "scenario.h"
#include "transport.h"
#include "world.h"

#define EXIT_USAGE 2

#ifndef HS_CLI_NO_MAIN
static void usage(FILE *f)
{
    fprintf(f,
            "usage: host_sim run (--scenario NAME | --scenario-file FILE) [--seed N] [--duration S] [--out DIR]\n"
            "       host_sim list\n"
            "       host_sim show NAME\n"
            "       host_sim --help\n"
            "\n"
            "Simulates a team of quadrotors (6-DOF, SUNDIALS CVODE) running adse, the active\n"
            "decentralized scale estimation of Spica & Robuffo Giordano (IROS 2016).\n"
            "\n"
            "run options:\n"
            "  --scenario NAME       a built-in scenario (see 'host_sim list')\n"
            "  --scenario-file FILE  a scenario JSON file (format: 'host_sim show paper-1', host_sim/README.md)\n"
            "  --seed N              random seed, integer in [0, 4294967295] (default: the scenario's)\n"
            "  --duration S          simulated seconds, in (0, 3600] (default: the scenario's)\n"
            "  --out DIR             output folder (default: out/NAME); created if missing\n"
            "  --record-agent I      also record agent I's input stream for the firmware replay\n"
            "                        (DIR/replay_agent_I.adri)\n"
            "  --transport T         inproc (default): agents step inside host_sim;\n"
            "                        lcm: one adse_agent process per agent over LCM, lockstep on simulated\n"
            "                        time, same results (channels: host_sim/README.md, 'LCM channels')\n"
            "  --lcm-url URL         LCM URL (default: udpm://239.255.76.67:PORT?ttl=0, a port of this run's own)\n"
            "  --spawn-agents        start the agents as child processes (default with --transport lcm)\n"
            "  --wait-agents         wait for agents started elsewhere: adse_agent --id I --lcm-url URL\n"
            "                        --scenario NAME --seed N (on this host or another on the same network)\n"
            "  --agent-timeout S     how long to wait for the agents' READY and for each tick (default 10)\n"
            "  --agent-bin PATH      the agent program to spawn (default: adse_agent next to host_sim)\n"
            "  --lcm-log FILE        LCM event log of every channel (lcm-logplayer, lcm-spy, adse_lcmlog2csv,\n"
            "                        adse_replay)\n"
            "  --replay-log FILE     no simulation: the agents offline over FILE's inputs (what adse_replay runs)\n"
            "\n"
            "outputs in DIR: timeseries.csv (columns: host_sim/README.md), summary.json (metrics).\n"
            "exit codes: 0 ok, 1 run failed, 2 bad usage or input.\n");
}
#endif

static int parse_u32(const char *s, unsigned long long max, unsigned long long *out)
{
    char *end;
    unsigned long long v;
    if (s == NULL || *s == '\0' || *s == '-') return -1;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0' || v > max) return -1;
    *out = v;
    return 0;
}

static int parse_seconds(const char *s, double *out)
{
    char *end;
    double v;
    if (s == NULL || *s == '\0') return -1;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || *end != '\0' || !isfinite(v) || v <= 0.0 || v > 3600.0) return -1;
    *out = v;
    return 0;
}

static int mkdir_p(const char *path)
{
    char buf[HS_PATH_MAX];
    size_t k, n = strlen(path);
    if (n == 0 || n >= sizeof buf) return -1;
    memcpy(buf, path, n + 1);
    for (k = 1; k <= n; ++k) {
        if (buf[k] == '/' || buf[k] == '\0') {
            const char c = buf[k];
            buf[k] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            buf[k] = c;
        }
    }
    return 0;
}

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int write_summary(const char *path, const hs_scenario_t *sc, uint64_t seed, const hs_result_t *r)
{
    json_t *o = json_object(), *chi = json_object();
    int e, rc;
    json_object_set_new(o, "scenario", json_string(sc->name));
    json_object_set_new(o, "seed", json_integer((json_int_t)seed));
    json_object_set_new(o, "duration_s", json_real(r->sim_s));
    json_object_set_new(o, "t_conv_s", r->t_conv_s >= 0.0 ? json_real(r->t_conv_s) : json_null());
    json_object_set_new(o, "lambda_bar_mean", num_or_null(r->lambda_bar_mean));
    json_object_set_new(o, "lambda_min_mean", num_or_null(r->lambda_min_mean));
    json_object_set_new(o, "e_L_final", num_or_null(r->e_L_final));
    json_object_set_new(o, "e_F_final", num_or_null(r->e_F_final));
    json_object_set_new(o, "k_E_final_max", json_real(r->k_E_final_max));
    json_object_set_new(o, "w_lambda_final_max", json_real(r->w_lambda_final_max));
    {
        json_t *ce = json_object();
        json_object_set_new(ce, "lambda_bar", num_or_null(r->cons_err_lambda_bar));
        json_object_set_new(ce, "E", num_or_null(r->cons_err_E));
        json_object_set_new(ce, "barycenter", num_or_null(r->cons_err_barycenter));
        json_object_set_new(ce, "grad_w", num_or_null(r->cons_err_grad_w));
        json_object_set_new(o, "consensus_err_final", ce);
    }
    json_object_set_new(o, "lambda6B_min", num_or_null(r->lambda6B_min));
    json_object_set_new(o, "scale_err_final", num_or_null(r->scale_err_final));
    json_object_set_new(o, "wall_s", json_real(r->wall_s));
    json_object_set_new(o, "rtf", json_real(r->rtf));
    for (e = 0; e < r->n_recip; ++e) json_object_set_new(chi, r->edge_name[e], json_real(r->chi_tilde_final[e]));
    json_object_set_new(o, "chi_tilde_final", chi);
    json_object_set_new(o, "frames", json_integer((json_int_t)r->n_frames));
    json_object_set_new(o, "msgs_sent", json_integer((json_int_t)r->n_msgs_sent));
    json_object_set_new(o, "msgs_lost", json_integer((json_int_t)r->n_msgs_lost));
    json_object_set_new(o, "msgs_duplicated", json_integer((json_int_t)r->n_msgs_duplicated));
    json_object_set_new(o, "msgs_rejected", json_integer((json_int_t)r->n_msgs_rejected));
    json_object_set_new(o, "msgs_delivered", json_integer((json_int_t)r->n_msgs_delivered));
    json_object_set_new(o, "msg_age_min_us", json_integer((json_int_t)r->msg_age_min_us));
    json_object_set_new(o, "msg_age_max_us", json_integer((json_int_t)r->msg_age_max_us));
    json_object_set_new(o, "warning_ticks", json_integer((json_int_t)r->n_warn_ticks));
    rc = json_dump_file(o, path, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(9));
    json_decref(o);
    return rc;
}

int hs_cli_run(int argc, char **argv)
{
    const char *name = NULL, *file = NULL, *out = NULL;
    unsigned long long seed = 0, rec = 0;
    bool have_seed = false, have_rec = false;
    double duration = 0.0;
    char err[HS_PATH_MAX + 1024], outbuf[HS_PATH_MAX], csv_tmp[HS_PATH_MAX], csv_path[HS_PATH_MAX], sum_tmp[HS_PATH_MAX], sum_path[HS_PATH_MAX];
    char rec_tmp[HS_PATH_MAX], rec_path[HS_PATH_MAX];
    hs_scenario_t *sc = calloc(1, sizeof *sc);
    hs_result_t res;
    hs_run_opts_t opt;
    FILE *csv = NULL;
    int k, rc;
    const char *transport = "inproc", *lcm_url = NULL, *lcm_log = NULL, *agent_bin = NULL, *replay_log = NULL;
    bool spawn_flag = false, wait_flag = false;
    double agent_timeout = 10.0;
    char seed_str[32], log_tmp[HS_PATH_MAX];
    const char *agent_args[8];
    hs_lcm_opts_t lo;
    hs_lcm_world_t *lcm = NULL;
    hs_replay_t *replay = NULL;

    if (sc == NULL) { fprintf(stderr, "host_sim: out of memory\n"); return 1; }
    for (k = 0; k < argc; ++k) {
        const char *a = argv[k];
        const char *v = k + 1 < argc ? argv[k + 1] : NULL;
        if (strcmp(a, "--scenario") == 0 && v) { name = v; ++k; }
        else if (strcmp(a, "--scenario-file") == 0 && v) { file = v; ++k; }
        else if (strcmp(a, "--out") == 0 && v) { out = v; ++k; }
        else if (strcmp(a, "--seed") == 0 && v) {
            if (parse_u32(v, 4294967295ULL, &seed) != 0) {
                fprintf(stderr, "host_sim: --seed '%s': expected an integer in [0, 4294967295]\n", v);
                free(sc);
                return EXIT_USAGE;
            }
            have_seed = true;
            ++k;
        } else if (strcmp(a, "--duration") == 0 && v) {
            if (parse_seconds(v, &duration) != 0) {
                fprintf(stderr, "host_sim: --duration '%s': expected seconds in (0, 3600]\n", v);
                free(sc);
                return EXIT_USAGE;
            }
            ++k;
        } else if (strcmp(a, "--record-agent") == 0 && v) {
            if (parse_u32(v, ADSE_MAX_AGENTS - 1, &rec) != 0) {
                fprintf(stderr, "host_sim: --record-agent '%s': expected an agent id in [0, %d]\n", v, ADSE_MAX_AGENTS - 1);
                free(sc);
                return EXIT_USAGE;
            }
            have_rec = true;
            ++k;
        } else if (strcmp(a, "--transport") == 0 && v) {
            if (strcmp(v, "inproc") != 0 && strcmp(v, "lcm") != 0) {
                fprintf(stderr, "host_sim: --transport '%s': expected inproc or lcm\n", v);
                free(sc);
                return EXIT_USAGE;
            }
            transport = v;
            ++k;
        } else if (strcmp(a, "--agent-timeout") == 0 && v) {
            if (parse_seconds(v, &agent_timeout) != 0) {
                fprintf(stderr, "host_sim: --agent-timeout '%s': expected seconds in (0, 3600]\n", v);
                free(sc);
                return EXIT_USAGE;
            }
            ++k;
        } else if (strcmp(a, "--lcm-url") == 0 && v) { lcm_url = v; ++k; }
        else if (strcmp(a, "--lcm-log") == 0 && v) { lcm_log = v; ++k; }
        else if (strcmp(a, "--agent-bin") == 0 && v) { agent_bin = v; ++k; }
        else if (strcmp(a, "--replay-log") == 0 && v) { replay_log = v; ++k; }
        else if (strcmp(a, "--spawn-agents") == 0) spawn_flag = true;
        else if (strcmp(a, "--wait-agents") == 0) wait_flag = true;
        else {
            fprintf(stderr, "host_sim run: unknown or incomplete option '%s' (see 'host_sim --help')\n", a);
            free(sc);
            return EXIT_USAGE;
        }
    }
    if ((name == NULL) == (file == NULL)) {
        fprintf(stderr, "host_sim run: give exactly one of --scenario NAME or --scenario-file FILE\n");
        free(sc);
        return EXIT_USAGE;
    }
    rc = name ? hs_scenario_load_builtin(sc, name, err, sizeof err) : hs_scenario_load_file(sc, file, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "host_sim: %s\n", err);
        free(sc);
        return EXIT_USAGE;
    }
    if (have_seed) sc->seed = seed;
    if (strcmp(transport, "lcm") != 0 && (lcm_url || lcm_log || agent_bin || spawn_flag || wait_flag)) {
        fprintf(stderr, "host_sim run: --lcm-url, --lcm-log, --agent-bin, --spawn-agents and --wait-agents need --transport lcm\n");
        free(sc);
        return EXIT_USAGE;
    }
    if (spawn_flag && wait_flag) {
        fprintf(stderr, "host_sim run: give at most one of --spawn-agents and --wait-agents\n");
        free(sc);
        return EXIT_USAGE;
    }
    if (replay_log != NULL && (strcmp(transport, "lcm") == 0 || have_rec || duration > 0.0)) {
        fprintf(stderr, "host_sim run: a replay takes its transport and duration from the log (no --transport, --duration, --record-agent)\n");
        free(sc);
        return EXIT_USAGE;
    }
    if (have_rec && (int)rec >= sc->n_agents) {
        fprintf(stderr, "host_sim: --record-agent %llu: the scenario has agents 0 to %d\n", rec, sc->n_agents - 1);
        free(sc);
        return EXIT_USAGE;
    }
    if (out == NULL) {
        snprintf(outbuf, sizeof outbuf, "out/%s", sc->name);
        out = outbuf;
    }
    if (mkdir_p(out) != 0 || access(out, W_OK) != 0) {
        fprintf(stderr, "host_sim: --out '%s': cannot create or write to this folder (%s)\n", out, strerror(errno));
        free(sc);
        return EXIT_USAGE;
    }
    snprintf(csv_path, sizeof csv_path, "%s/timeseries.csv", out);
    snprintf(csv_tmp, sizeof csv_tmp, "%s/.timeseries.csv.tmp", out);
    snprintf(sum_path, sizeof sum_path, "%s/summary.json", out);
    snprintf(sum_tmp, sizeof sum_tmp, "%s/.summary.json.tmp", out);
    snprintf(rec_path, sizeof rec_path, "%s/replay_agent_%llu.adri", out, rec);
    snprintf(rec_tmp, sizeof rec_tmp, "%s/.replay_agent_%llu.adri.tmp", out, rec);
    csv = fopen(csv_tmp, "w");
    if (csv == NULL) {
        fprintf(stderr, "host_sim: --out '%s': cannot write %s (%s)\n", out, csv_tmp, strerror(errno));
        free(sc);
        return EXIT_USAGE;
    }
    memset(&opt, 0, sizeof opt);
    if (replay_log != NULL) {
        replay = hs_replay_open(replay_log, sc, err, sizeof err);
        if (replay == NULL) {
            fprintf(stderr, "%s: %s\n", hs_cli_name, err);
            fclose(csv);
            remove(csv_tmp);
            free(sc);
            return EXIT_USAGE;
        }
    }
    if (strcmp(transport, "lcm") == 0) {
        snprintf(seed_str, sizeof seed_str, "%llu", (unsigned long long)sc->seed);
        agent_args[0] = name ? "--scenario" : "--scenario-file";
        agent_args[1] = name ? name : file;
        agent_args[2] = "--seed";
        agent_args[3] = seed_str;
        agent_args[4] = NULL;
        memset(&lo, 0, sizeof lo);
        lo.url = lcm_url;
        lo.wait_agents = wait_flag;
        lo.agent_bin = agent_bin;
        lo.agent_args = agent_args;
        lo.timeout_s = agent_timeout;
        if (lcm_log != NULL) {
            snprintf(log_tmp, sizeof log_tmp, "%s.tmp", lcm_log);
            lo.log_path = log_tmp;
        }
        lcm = hs_lcm_world_open(&lo, err, sizeof err);
        if (lcm == NULL) {
            fprintf(stderr, "host_sim: %s\n", err);
            fclose(csv);
            remove(csv_tmp);
            free(sc);
            return EXIT_USAGE;
        }
        if (wait_flag)
            fprintf(stderr, "host_sim: waiting for %d agents on %s (adse_agent --id I --lcm-url '%s' %s %s --seed %s)\n",
                    sc->n_agents, hs_lcm_world_url(lcm), hs_lcm_world_url(lcm), agent_args[0], agent_args[1], seed_str);
    }
    opt.lcm = lcm;
    opt.replay = replay;
    opt.csv = csv;
    opt.record_path = have_rec ? rec_tmp : NULL;
    opt.record_agent = (int)rec;
    opt.duration_s = duration;
    rc = hs_world_run(sc, &opt, &res, err, sizeof err);
    if (lcm != NULL) {
        char cerr[512];
        if (hs_lcm_world_close(lcm, rc == 0, stderr, cerr, sizeof cerr) != 0 && rc == 0) {
            snprintf(err, sizeof err, "%s", cerr);
            rc = -1;
        }
        if (lcm_log != NULL && rc == 0 && rename(log_tmp, lcm_log) != 0) {
            snprintf(err, sizeof err, "--lcm-log '%s': cannot rename %s into place (%s)", lcm_log, log_tmp, strerror(errno));
            rc = -1;
        }
        if (lcm_log != NULL && rc != 0) remove(log_tmp);
    }
    if (replay != NULL) hs_replay_close(replay, stderr);
    if (fclose(csv) != 0 && rc == 0) { snprintf(err, sizeof err, "writing %s failed", csv_tmp); rc = -1; }
    if (rc == 0 && write_summary(sum_tmp, sc, sc->seed, &res) != 0) {
        snprintf(err, sizeof err, "writing %s failed", sum_tmp);
        rc = -1;
    }
    if (rc == 0 && (rename(csv_tmp, csv_path) != 0 || rename(sum_tmp, sum_path) != 0 ||
                    (have_rec && rename(rec_tmp, rec_path) != 0))) {
        snprintf(err, sizeof err, "renaming outputs into %s failed (%s)", out, strerror(errno));
        remove(csv_path);
        rc = -1;
    }
    if (rc != 0) {
        remove(csv_tmp);
        remove(sum_tmp);
        if (have_rec) remove(rec_tmp);
        fprintf(stderr, "%s: %s: %s\n", hs_cli_name, sc->name, err);
        free(sc);
        return 1;
    }
    printf("%s seed %llu: t_conv_s %s%.3f, lambda_bar_mean %.4g, e_L_final %.3g, scale_err_final %.3g, "
           "lambda6B_min %.3g, rtf %.0fx -> %s\n",
           sc->name, (unsigned long long)sc->seed, res.t_conv_s < 0 ? "never " : "", res.t_conv_s < 0 ? 0.0 : res.t_conv_s,
           res.lambda_bar_mean, res.e_L_final, res.scale_err_final, res.lambda6B_min, res.rtf, out);
    free(sc);
    return 0;
}

#ifndef HS_CLI_NO_MAIN
const char *hs_cli_name = "host_sim";

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "list") == 0) {
        const char *const *n = hs_scenario_builtin_names();
        if (argc != 2) { fprintf(stderr, "host_sim list: takes no arguments\n"); return EXIT_USAGE; }
        for (; *n; ++n) printf("%-10s %s\n", *n, hs_scenario_builtin_description(*n));
        return 0;
    }
    if (strcmp(argv[1], "show") == 0) {
        const char *j = argc == 3 ? hs_scenario_builtin_json(argv[2]) : NULL;
        if (j == NULL) {
            fprintf(stderr, "host_sim show: expected one built-in scenario name (see 'host_sim list')\n");
            return EXIT_USAGE;
        }
        printf("%s\n", j);
        free((void *)j);
        return 0;
    }
    if (strcmp(argv[1], "run") == 0) return hs_cli_run(argc - 2, argv + 2);
    fprintf(stderr, "host_sim: unknown command '%s' (expected run, list, show or --help)\n", argv[1]);
    return EXIT_USAGE;
}
#endif /* HS_CLI_NO_MAIN */
