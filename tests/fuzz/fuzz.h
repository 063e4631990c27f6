/*
 * fuzz.h - shared by the libFuzzer targets of tests/fuzz/ (mk/fuzz.mk).
 * FUZZ_CHECK fails the run (abort: libFuzzer saves the input) with a message.
 */
#ifndef ADSE_FUZZ_H
#define ADSE_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_CHECK(cond, what)                                                                                         \
    do {                                                                                                               \
        if (!(cond)) {                                                                                                 \
            fprintf(stderr, "fuzz: %s:%d: contract broken: %s (%s)\n", __FILE__, __LINE__, what, #cond);               \
            abort();                                                                                                   \
        }                                                                                                              \
    } while (0)

#endif /* ADSE_FUZZ_H */
