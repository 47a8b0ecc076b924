/* Fuzz targets (tests/fuzz/fuzz_<name>.c): each defines the libFuzzer entry
 * point below and nothing else global. The same source builds two ways
 * (mk/fuzz.mk):
 *   build/fuzz/fuzz_<name>    clang -fsanitize=fuzzer,address,undefined,
 *                             coverage-guided (make fuzz FUZZ_SECONDS=N);
 *   build/tests/fuzz_<name>   any compiler, linked with replay.c: a CMocka
 *                             test that feeds every file of the committed
 *                             corpus tests/fuzz/corpus/<name>/ (make test).
 * A target never prints and never exits: a crash, a sanitizer report or a
 * failed FUZZ_CHECK (an invariant of the code under test) is the finding.
 * To add one: write fuzz_<name>.c, put a few valid inputs in
 * tests/fuzz/corpus/<name>/ (the seeds), and nothing else: the build finds
 * it by name. Optional: LLVMFuzzerInitialize for one-time setup. */
#ifndef MCPLAN_FUZZ_H
#define MCPLAN_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

/* The parser under test accepted this input (call once per input, where
 * the target's parser said yes). The corpus replay (replay.c) defines
 * fuzz_accept and checks which inputs each target accepts against
 * tests/fuzz/accepted/<target>, so a parser that rejects (or accepts)
 * everything fails `make test`; under libFuzzer it is not defined. */
__attribute__((weak)) void fuzz_accept(void);
#define FUZZ_ACCEPT()       \
  do {                      \
    if (fuzz_accept) fuzz_accept(); \
  } while (0)

/* An invariant of the code under test: abort (a finding) if it fails. */
#define FUZZ_CHECK(cond)                                                     \
  do {                                                                       \
    if (!(cond)) {                                                           \
      fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed\n", __FILE__, __LINE__, \
              #cond);                                                        \
      abort();                                                               \
    }                                                                        \
  } while (0)

#endif
