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
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

/* The parser under test accepted this input (call once per input, where
 * the target's parser said yes). The corpus replay (replay.c) defines
 * fuzz_accept and checks which inputs each target accepts against
 * tests/fuzz/accepted/<target>, so a parser that rejects (or accepts)
 * everything fails `make test`; under libFuzzer it is not defined. */
__attribute__((weak)) void fuzz_accept(void);
#define FUZZ_ACCEPT()               \
  do {                              \
    if (fuzz_accept) fuzz_accept(); \
  } while (0)

/* The input split at NUL bytes into argv, as a program gets its flags:
 * argv[0] "fuzz", then at most FUZZ_MAX_ARGS - 1 words (copied into buf),
 * argv[argc] NULL. Returns argc, or 0 when the input does not fit. */
enum { FUZZ_MAX_ARGS = 64 };
enum { FUZZ_MAX_INPUT = 4096 };
typedef struct fuzz_args {
  char buf[FUZZ_MAX_INPUT + 1];
  char *argv[FUZZ_MAX_ARGS + 1];
  int argc;
} fuzz_args;
static inline int fuzz_argv(fuzz_args *a, const uint8_t *data, size_t size) {
  if (size > FUZZ_MAX_INPUT) return a->argc = 0;
  memcpy(a->buf, data, size);
  a->buf[size] = '\0';
  a->argc = 0;
  a->argv[a->argc++] = "fuzz";
  for (size_t at = 0; at < size && a->argc < FUZZ_MAX_ARGS;) {
    a->argv[a->argc++] = a->buf + at;
    at += strlen(a->buf + at) + 1;
  }
  a->argv[a->argc] = NULL;
  return a->argc;
}

/* An invariant of the code under test: abort (a finding) if it fails. */
#define FUZZ_CHECK(cond)                                                    \
  do {                                                                      \
    if (!(cond)) {                                                          \
      fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed\n", __FILE__, __LINE__, \
              #cond);                                                       \
      abort();                                                              \
    }                                                                       \
  } while (0)

#endif
