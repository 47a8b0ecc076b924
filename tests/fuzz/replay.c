/* Replays a fuzz target's committed corpus (tests/fuzz/corpus/<target>/)
 * as a CMocka test, so `make test` runs every target over every input that
 * once found new coverage, with whatever compiler and sanitizers the build
 * uses. FUZZ_TARGET (the directory name) is set by mk/fuzz.mk. An empty or
 * missing corpus fails: a replay of nothing would pass by accident.
 *
 * Which inputs the target's parser accepts (FUZZ_ACCEPT) is checked too,
 * so that a parser that rejects everything, or accepts everything, fails:
 * every seed (an input named seed-*, valid by construction) must be
 * accepted, but for a seed-bad* (a deliberate refusal), which must not;
 * and of the other inputs exactly those named in
 * tests/fuzz/accepted/<target> (one name a line). A new corpus file is
 * either a seed-* or listed there when valid; after a deliberate change
 * of what a parser accepts, FUZZ_WRITE_ACCEPTED=1 rewrites the list from
 * the replay (then read the diff). */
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

static int accepted;
void fuzz_accept(void) { accepted++; }

#define ACCEPTED_FILE "tests/fuzz/accepted/" FUZZ_TARGET
enum { MAX_LISTED = 4096,
       NAME_LEN = 256 };
static char listed[MAX_LISTED][NAME_LEN];
static int n_listed;

static void read_listed(void) {
  FILE *f = fopen(ACCEPTED_FILE, "r");
  if (!f) return; /* no list: only the seeds are accepted */
  char line[NAME_LEN];
  while (n_listed < MAX_LISTED && fgets(line, sizeof line, f)) {
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0] && line[0] != '#') snprintf(listed[n_listed++], NAME_LEN, "%s", line);
  }
  fclose(f);
}

static int expect_accept(const char *name) {
  if (!strncmp(name, "seed-bad", 8)) return 0;
  if (!strncmp(name, "seed-", 5)) return 1;
  for (int i = 0; i < n_listed; i++)
    if (!strcmp(listed[i], name)) return 1;
  return 0;
}

static int by_name(const void *a, const void *b) {
  return strcmp((const char *)a, (const char *)b);
}

static void test_replay_corpus(void **st) {
  (void)st;
  const char *dir = "tests/fuzz/corpus/" FUZZ_TARGET;
  DIR *d = opendir(dir);
  if (!d) fail_msg("%s: no corpus (run from the repository root)", dir);
  read_listed();
  int write = getenv("FUZZ_WRITE_ACCEPTED") != NULL;
  static char took[MAX_LISTED][NAME_LEN];
  int files = 0, n_took = 0, seeds = 0, wrong = 0;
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
    int before = accepted;
    LLVMFuzzerTestOneInput(in, n);
    free(in);
    int took_it = accepted > before, seed = !strncmp(e->d_name, "seed-", 5);
    seeds += seed;
    if (took_it && !seed && n_took < MAX_LISTED)
      snprintf(took[n_took++], NAME_LEN, "%s", e->d_name);
    if (!write && took_it != expect_accept(e->d_name)) {
      printf("%s: %s %s\n", path, took_it ? "accepted, but it is not a seed-* and not in" : "rejected, but it is a seed-* or in",
             ACCEPTED_FILE);
      wrong++;
    }
    files++;
    bytes += n;
  }
  closedir(d);
  printf("%s: %d inputs, %zu bytes replayed; %d accepted (%d seeds, %d listed)\n", dir,
         files, bytes, accepted, seeds, n_took);
  assert_true(files > 0);
  assert_true(seeds > 0);
  if (write) {
    qsort(took, (size_t)n_took, NAME_LEN, by_name);
    FILE *f = fopen(ACCEPTED_FILE, "w");
    if (!f) fail_msg("%s: cannot write", ACCEPTED_FILE);
    for (int i = 0; i < n_took; i++) fprintf(f, "%s\n", took[i]);
    fclose(f);
    printf("%s: %d names written\n", ACCEPTED_FILE, n_took);
    return;
  }
  assert_int_equal(wrong, 0);
}

int main(int argc, char **argv) {
  LLVMFuzzerInitialize(&argc, &argv);
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay_corpus)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
