/*
 * fuzz_msg.c - libFuzzer target: the agent message off the wire
 * (codec/lcm adse_msg_decode) and its validation (adse_msg_validate).
 * Contract: any bytes decode or are refused without a sanitizer report; a
 * decoded message encodes back to exactly the bytes it came from (the wire
 * decoded message encodes to bytes that decode and encode to themselves again
 * (wire doubles become adse_real_t once, then stay), and validation is a pure
 * function returning OK or an error (same status twice, every team size).
 */
#include <string.h>

#include "adse/msg.h"
#include "adse_msg_lcm.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t enc[ADSE_MSG_WIRE_SIZE], enc2[ADSE_MSG_WIRE_SIZE];
    adse_msg_t m, m2;
    int n, k;
    if (adse_msg_decode(&m, data, size) != ADSE_WIRE_OK) return 0;
    n = adse_msg_encode(enc, sizeof enc, &m);
    FUZZ_CHECK(n == (int)size, "a decoded message encodes to a whole message");
    FUZZ_CHECK(adse_msg_decode(&m2, enc, (size_t)n) == ADSE_WIRE_OK, "an encoded message decodes");
    FUZZ_CHECK(adse_msg_encode(enc2, sizeof enc2, &m2) == n && memcmp(enc, enc2, (size_t)n) == 0,
               "encode(decode(encode(m))) == encode(m)");
    for (k = 0; k <= ADSE_MAX_AGENTS + 1; ++k) {
        const adse_real_t tol = (adse_real_t)(k % 3 == 0 ? 0.01 : k % 3 == 1 ? 1e-6 : 0.5);
        const adse_status_t a = adse_msg_validate(&m, k, tol), b = adse_msg_validate(&m, k, tol);
        FUZZ_CHECK(a == b && a <= 0, "validation is pure and returns OK or an error");
    }
    return 0;
}
