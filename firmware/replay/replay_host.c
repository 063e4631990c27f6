/*
 * replay_host.c - run a replay input stream through the firmware loop on the
 * host (float libadse.a) and write the output stream, byte-compatible with
 * what the QEMU image writes.
 *
 *   replay_host IN.adri OUT.adro [AUTH]
 *
 * AUTH: "signed" or "signed:KIND:FROM:N" (replay_hal.h, adse_replay_hal_auth);
 * none = unsigned. Prints the loop's counters, then one line of the signing
 * figures (the signed-replay test reads both).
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

static void print_auth(const adse_loop_counters_t *c)
{
    const adse_replay_auth_stats_t *a = adse_replay_hal_auth_stats();
    printf("replay_host: signing %d unsigned %llu bad-tag %llu replayed %llu unknown %llu tx-verified %u tx-bad %u "
           "tx-digest %016llx tx-max %u frame-mtu %d\n",
           adse_loop_signing() ? 1 : 0, (unsigned long long)c->n_rx_unsigned, (unsigned long long)c->n_rx_bad_tag,
           (unsigned long long)c->n_rx_replayed, (unsigned long long)c->n_rx_unknown, (unsigned)a->n_tx_ok,
           (unsigned)a->n_tx_bad, (unsigned long long)a->tx_digest, (unsigned)adse_replay_hal_tx_max(),
           ADSE_LOOP_FRAME_MTU);
}

/* The stream's header read and the loop initialised from it: the stream, or NULL with the
 * exit code in *rc (1: not a stream of this build; 2: its parameters refused, the one named). */
static FILE *open_stream(const char *path, adse_params_t *prm, adse_agent_config_t *cfg, int *rc)
{
    uint8_t hdr[ADSE_REPLAY_IN_HDR_SIZE];
    adse_status_t s;
    adse_param_id_t id;
    FILE *fi = fopen(path, "rb");
    *rc = 1;
    if (fi == NULL || fread(hdr, 1, sizeof hdr, fi) != sizeof hdr) {
        fprintf(stderr, "replay_host: %s: cannot read a %d-byte replay input header\n", path,
                (int)ADSE_REPLAY_IN_HDR_SIZE);
        if (fi != NULL) fclose(fi);
        return NULL;
    }
    if (adse_replay_get_in_header(prm, cfg, hdr) != ADSE_REPLAY_OK) {
        fprintf(stderr,
                "replay_host: %s: not a replay input stream of version %u (magic, sizes or LCM type differ; "
                "the file says version %u)\n",
                path, ADSE_REPLAY_VERSION, (unsigned)adse_replay_version(hdr));
        fclose(fi);
        return NULL;
    }
    s = adse_loop_init(prm, cfg);
    if (s == ADSE_OK) return fi;
    if (s == ADSE_E_PARAM && adse_params_check_field(prm, &id) != ADSE_OK)
        fprintf(stderr, "replay_host: %s: the stream's parameter %s is out of its range (adse/params.h): %s\n", path,
                adse_param_desc(id)->key, adse_params_relation(id));
    else
        fprintf(stderr, "replay_host: adse_loop_init: %s\n", adse_status_str(s));
    fclose(fi);
    *rc = 2;
    return NULL;
}

int main(int argc, char **argv)
{
    uint8_t ohdr[ADSE_REPLAY_OUT_HDR_SIZE];
    uint8_t obuf[ADSE_REPLAY_OUT_REC_SIZE];
    adse_params_t prm;
    adse_agent_config_t cfg;
    adse_replay_out_t o;
    FILE *fi, *fo;
    int rc;
    uint32_t n = 0;
    size_t got;

    if (argc != 3 && argc != 4) {
        fprintf(stderr, "usage: %s IN.adri OUT.adro [signed[:KIND:FROM:N]]\n", argv[0]);
        return 1;
    }
    if (adse_replay_hal_auth(argc == 4 ? argv[3] : NULL) != 0) {
        fprintf(stderr, "replay_host: signing option '%s': expected signed or signed:KIND:FROM:N (replay_hal.h)\n",
                argv[3]);
        return 1;
    }
    fi = open_stream(argv[1], &prm, &cfg, &rc);
    if (fi == NULL) return rc;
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
        print_auth(c);
    }
    return 0;
}
