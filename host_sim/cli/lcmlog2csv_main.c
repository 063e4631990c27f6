/*
 * lcmlog2csv_main.c - adse_lcmlog2csv: an LCM log of an adse run as CSV files (lcm/log2csv.h).
 *
 *   adse_lcmlog2csv [--unverified] [--key-file PATH] LOG DIR
 *
 * Exit: 0 ok, 1 failed, 2 bad usage, a corrupt log or an output folder that
 * cannot be written (or another run holds), 130 / 143 interrupted by SIGINT /
 * SIGTERM (cleanup.h: its temporary files removed).
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cleanup.h"
#include "lcm_auth.h"
#include "log2csv.h"
#include "opts.h"

int main(int argc, char **argv)
{
    bool unverified = false;
    const char *key_file = NULL;
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    char err[512];
    static const char USAGE[] = "usage: adse_lcmlog2csv [--unverified] [--key-file PATH] LOG DIR   (an LCM log of "
                                "host_sim run --transport lcm --lcm-log LOG)\n";
    const hs_opt_t o[] = {
        {"--help", HS_OPT_HELP, NULL, NULL, NULL, "this text (DIR gets events.csv, inputs.csv, outputs.csv, world.csv)",
         NULL, 0, 0, NULL},
        {"--unverified", HS_OPT_FLAG, &unverified, NULL, NULL,
         "accept a log without the integrity record of host_sim --lcm-log (one of lcm-logger)", NULL, 0, 0, NULL},
        {"--key-file", HS_OPT_STRING, &key_file, NULL, "PATH",
         "the log of a signed run: its team key (host_sim/README.md, 'Signed packets'); every packet is verified", NULL,
         0, 0, NULL},
    };
    const char *pos[2];
    hs_opts_t t;
    int n_pos = 0, rc;
    hs_cleanup_install("adse_lcmlog2csv");
    memset(&t, 0, sizeof t);
    t.prog = t.who = "adse_lcmlog2csv";
    t.unknown = t.incomplete = "unknown option '%s' (see --help)";
    t.usage = USAGE;
    t.opt = o;
    t.n_opt = (int)(sizeof o / sizeof o[0]);
    t.pos = pos;
    t.max_pos = 2;
    rc = hs_opts_parse(&t, argc - 1, argv + 1, &n_pos);
    if (rc != HS_OPTS_OK) return rc == HS_OPTS_HELP ? 0 : HS_EXIT_USAGE;
    if (n_pos != 2) {
        fputs(USAGE, stderr);
        return HS_EXIT_USAGE;
    }
    if (key_file != NULL && hs_key_load(key_file, key, err, sizeof err) != 0) {
        fprintf(stderr, "adse_lcmlog2csv: %s\n", err);
        return HS_EXIT_USAGE;
    }
    return hs_log2csv(pos[0], pos[1], unverified, key_file != NULL ? key : NULL);
}
