/*
 * replay_host.c - run a replay input stream through the firmware loop on the
 * host (float libadse.a) and write the output stream, byte-compatible with
 * what the QEMU image writes.
 *
 *   replay_host IN.adri OUT.adro
 *
 * Exit 0 on success, 1 on a usage/format/I-O error, 2 when the loop failed to
 * initialise.
 */
#include <stdio.h>
#include <stdlib.h>
#include "adse_replay.h"
#include "loop.h"
#include "replay_hal.h"

static uint8_t inbuf[ADSE_REPLAY_IN_REC_SIZE];
static adse_replay_in_t rec;

int main(int argc, char **argv)
{
    uint8_t hdr[ADSE_REPLAY_IN_HDR_SIZE];
    uint8_t ohdr[ADSE_REPLAY_OUT_HDR_SIZE];
    uint8_t obuf[ADSE_REPLAY_OUT_REC_SIZE];
    adse_params_t prm;
    adse_agent_config_t cfg;
    adse_replay_out_t o;
    adse_status_t s;
    FILE *fi, *fo;
    uint32_t n = 0;
    size_t got;

    if (argc != 3) {
        fprintf(stderr, "usage: %s IN.adri OUT.adro\n", argv[0]);
        return 1;
    }
    fi = fopen(argv[1], "rb");
    if (fi == NULL || fread(hdr, 1, sizeof hdr, fi) != sizeof hdr) {
        fprintf(stderr, "replay_host: %s: cannot read a %d-byte replay input header\n", argv[1],
                (int)ADSE_REPLAY_IN_HDR_SIZE);
        return 1;
    }
    if (adse_replay_get_in_header(&prm, &cfg, hdr) != ADSE_REPLAY_OK) {
        fprintf(stderr,
                "replay_host: %s: not a replay input stream of version %u (magic, sizes or LCM type differ; "
                "the file says version %u)\n",
                argv[1], ADSE_REPLAY_VERSION, (unsigned)adse_replay_version(hdr));
        return 1;
    }
    s = adse_loop_init(&prm, &cfg);
    if (s != ADSE_OK) {
        fprintf(stderr, "replay_host: adse_loop_init: %s\n", adse_status_str(s));
        return 2;
    }
    fo = fopen(argv[2], "wb");
    if (fo == NULL) {
        perror(argv[2]);
        return 1;
    }
    adse_replay_put_out_header(ohdr, cfg.id, cfg.n_nbrs);
    if (fwrite(ohdr, 1, sizeof ohdr, fo) != sizeof ohdr) return 1;
    while ((got = fread(inbuf, 1, sizeof inbuf, fi)) == sizeof inbuf) {
        if (adse_replay_get_in(&rec, inbuf, n) != ADSE_REPLAY_OK) {
            fprintf(stderr, "replay_host: record %u: bad record\n", (unsigned)n);
            return 1;
        }
        adse_replay_hal_feed(&rec);
        (void)adse_loop_tick();
        adse_replay_out_fill(&o, n);
        adse_replay_put_out(obuf, &o);
        if (fwrite(obuf, 1, sizeof obuf, fo) != sizeof obuf) return 1;
        n++;
    }
    if (got != 0) {
        fprintf(stderr, "replay_host: trailing partial record (%zu bytes)\n", got);
        return 1;
    }
    fclose(fi);
    if (fclose(fo) != 0) return 1;
    {
        const adse_loop_counters_t *c = adse_loop_counters();
        printf("replay_host: %u ticks, %llu ok, %llu warn, %llu rejected, rx %llu (dropped %llu)\n", (unsigned)n,
               (unsigned long long)c->n_steps_ok, (unsigned long long)c->n_steps_warn,
               (unsigned long long)c->n_steps_rejected, (unsigned long long)c->n_rx,
               (unsigned long long)c->n_rx_size + (unsigned long long)c->n_rx_decode +
                   (unsigned long long)c->n_rx_invalid + (unsigned long long)c->n_rx_superseded);
    }
    return 0;
}
