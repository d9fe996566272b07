/* fuzz.h: what both harnesses share: a promise that must hold for every
 * input, else abort (libFuzzer then saves the input as crash-<sha1>). */
#ifndef CP_FUZZ_H
#define CP_FUZZ_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#define EXPECT(cond)                                                        \
  do {                                                                      \
    if (!(cond)) {                                                          \
      fprintf(stderr, "%s:%d: broken promise: %s\n", __FILE__, __LINE__, #cond); \
      abort();                                                              \
    }                                                                       \
  } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif
