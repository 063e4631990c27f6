/*
 * fuzz_replay.c - libFuzzer target: the firmware replay streams (codec/replay)
 * read as a stream: a header, then records, each with its expected index, as
 * firmware/replay does. The first byte picks the input or the output stream.
 * Contract: any bytes are read or refused (E_FORMAT, E_FIELD) without a
 * sanitizer report; what is read writes back (put_*) to bytes that read again
 * to the same bytes (put(get(put(get(b)))) == put(get(b))).
 */
#include <string.h>

#include "adse_replay.h"
#include "fuzz.h"

static adse_replay_in_t in, in2;
static adse_replay_out_t out, out2;
static uint8_t b1[ADSE_REPLAY_IN_REC_SIZE + ADSE_REPLAY_OUT_REC_SIZE],
    b2[ADSE_REPLAY_IN_REC_SIZE + ADSE_REPLAY_OUT_REC_SIZE];

static void in_stream(const uint8_t *p, size_t n)
{
    adse_params_t prm, prm2;
    adse_agent_config_t cfg, cfg2;
    static uint8_t h1[ADSE_REPLAY_IN_HDR_SIZE], h2[ADSE_REPLAY_IN_HDR_SIZE];
    uint32_t k;
    if (n < ADSE_REPLAY_IN_HDR_SIZE || adse_replay_get_in_header(&prm, &cfg, p) != ADSE_REPLAY_OK) return;
    adse_replay_put_in_header(h1, &prm, &cfg);
    FUZZ_CHECK(adse_replay_get_in_header(&prm2, &cfg2, h1) == ADSE_REPLAY_OK, "a written header reads");
    adse_replay_put_in_header(h2, &prm2, &cfg2);
    FUZZ_CHECK(memcmp(h1, h2, sizeof h1) == 0, "header: put(get(put(get))) == put(get)");
    p += ADSE_REPLAY_IN_HDR_SIZE;
    n -= ADSE_REPLAY_IN_HDR_SIZE;
    for (k = 0; n >= ADSE_REPLAY_IN_REC_SIZE; ++k, p += ADSE_REPLAY_IN_REC_SIZE, n -= ADSE_REPLAY_IN_REC_SIZE) {
        if (adse_replay_get_in(&in, p, k) != ADSE_REPLAY_OK) return;
        FUZZ_CHECK(in.n_rx <= ADSE_REPLAY_MAX_RX, "a read record's count is in range");
        adse_replay_put_in(b1, &in);
        FUZZ_CHECK(adse_replay_get_in(&in2, b1, k) == ADSE_REPLAY_OK, "a written record reads");
        adse_replay_put_in(b2, &in2);
        FUZZ_CHECK(memcmp(b1, b2, ADSE_REPLAY_IN_REC_SIZE) == 0, "input record: put(get(put(get))) == put(get)");
    }
}

static void out_stream(const uint8_t *p, size_t n)
{
    adse_id_t id;
    uint8_t n_nbrs, h[ADSE_REPLAY_OUT_HDR_SIZE];
    uint32_t k;
    if (n < ADSE_REPLAY_OUT_HDR_SIZE || adse_replay_get_out_header(&id, &n_nbrs, p) != ADSE_REPLAY_OK) return;
    adse_replay_put_out_header(h, id, n_nbrs);
    FUZZ_CHECK(memcmp(h, p, sizeof h) == 0, "an output header writes back to its bytes");
    p += ADSE_REPLAY_OUT_HDR_SIZE;
    n -= ADSE_REPLAY_OUT_HDR_SIZE;
    for (k = 0; n >= ADSE_REPLAY_OUT_REC_SIZE; ++k, p += ADSE_REPLAY_OUT_REC_SIZE, n -= ADSE_REPLAY_OUT_REC_SIZE) {
        if (adse_replay_get_out(&out, p) != ADSE_REPLAY_OK) return;
        FUZZ_CHECK(out.n_nbrs <= ADSE_MAX_NEIGHBORS, "a read record's count is in range");
        adse_replay_put_out(b1, &out);
        FUZZ_CHECK(adse_replay_get_out(&out2, b1) == ADSE_REPLAY_OK, "a written record reads");
        adse_replay_put_out(b2, &out2);
        FUZZ_CHECK(memcmp(b1, b2, ADSE_REPLAY_OUT_REC_SIZE) == 0, "output record: put(get(put(get))) == put(get)");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    if (data[0] & 1)
        out_stream(data + 1, size - 1);
    else
        in_stream(data + 1, size - 1);
    return 0;
}
