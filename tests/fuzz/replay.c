/* Replays a fuzz target's committed corpus (tests/fuzz/corpus/<target>/)
 * as a CMocka test, so `make test` runs every target over every input that
 * once found new coverage, with whatever compiler and sanitizers the build
 * uses. FUZZ_TARGET (the directory name) is set by mk/fuzz.mk. An empty or
 * missing corpus fails: a replay of nothing would pass by accident. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "fuzz.h"

__attribute__((weak)) int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  return 0;
}

static void test_replay_corpus(void **st) {
  (void)st;
  const char *dir = "tests/fuzz/corpus/" FUZZ_TARGET;
  DIR *d = opendir(dir);
  if (!d) fail_msg("%s: no corpus (run from the repository root)", dir);
  int files = 0;
  size_t bytes = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    FILE *f = fopen(path, "rb");
    if (!f) fail_msg("%s: cannot read", path);
    static uint8_t buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    /* A copy of exactly n bytes, so ASan sees a read past the input. */
    uint8_t *in = malloc(n ? n : 1);
    assert_non_null(in);
    memcpy(in, buf, n);
    LLVMFuzzerTestOneInput(in, n);
    free(in);
    files++;
    bytes += n;
  }
  closedir(d);
  printf("%s: %d inputs, %zu bytes replayed\n", dir, files, bytes);
  assert_true(files > 0);
}

int main(int argc, char **argv) {
  LLVMFuzzerInitialize(&argc, &argv);
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay_corpus)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
