/* The core library on embedded targets (mk/cross.mk): a planning episode
 * (tests/cross/episode.c: gaps terrain seed 7, MCDS at the paper's
 * defaults, seed 7, 40 cycles) cross-built for aarch64 and armhf, run under
 * qemu-user, against the same program built natively with the same flags.
 *
 * aarch64: bit-identical, every number printed with %a. armhf (32-bit):
 * the same actions, and every number within ARMHF_BOUND relative (of
 * max(1, |value|)): its C library's sin/cos/exp/pow round some results
 * differently from x86-64's and aarch64's (measured on 15 December 2026:
 * at most 4.9e-12 on a reward near 2.2, relative 2.2e-12; positions within
 * 4.3e-13 m, the distance walked 1.3e-13 m apart after 11.6 m), so the
 * bound has a margin of about 450 over what is seen. The first line (the planner's
 * buffer bytes: type sizes differ) is not compared. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "support/cli.h"

#define ARMHF_BOUND 1e-9
#define CYCLES 40
enum { OUT_CAP = 1 << 17 };

static char native[OUT_CAP], other[OUT_CAP];

/* Run `cmd` into `out`; fails the test unless it exits 0. */
static void run(const char *cmd, char *out) {
  int rc = cli_run(cmd, out, OUT_CAP);
  if (rc != 0) fail_msg(
      "'%s' exited %d (cross build or qemu-user missing? "
      "make test installs gcc-*-linux-gnu* and qemu-user)",
      cmd, rc);
}

/* The output past its first line (the buffer bytes). */
static const char *body(const char *out) {
  const char *nl = strchr(out, '\n');
  assert_non_null(nl);
  return nl + 1;
}

/* The native run is a complete, successful 40-cycle episode (so that two
 * empty or truncated outputs cannot compare equal). */
static void check_native(void) {
  run("build/cross/native/episode", native);
  int lines = 0;
  for (const char *p = native; (p = strstr(p, "\ncycle ")); p++) lines++;
  assert_int_equal(lines, CYCLES);
  assert_non_null(strstr(native, "result success 1 cycles 40 "));
}

static void test_aarch64_bit_identical(void **st) {
  (void)st;
  check_native();
  run("qemu-aarch64 build/cross/aarch64/episode", other);
  assert_string_equal(body(other), body(native));
}

static void test_armhf_same_actions_within_bound(void **st) {
  (void)st;
  check_native();
  run("qemu-arm build/cross/armhf/episode", other);
  /* Word by word: words that are not numbers (cycle, names of fields and
   * actions) must be equal; numbers within the bound. */
  char *sa, *sb;
  char *a = strtok_r((char *)body(native), " \n", &sa);
  char *b = strtok_r((char *)body(other), " \n", &sb);
  int words = 0, numbers = 0;
  double worst = 0;
  while (a && b) {
    char *ea, *eb;
    double x = strtod(a, &ea), y = strtod(b, &eb);
    if (*ea || *eb || ea == a || eb == b) {
      if (strcmp(a, b)) fail_msg("word %d: native '%s', armhf '%s'", words, a, b);
    } else {
      double rel = fabs(x - y) / fmax(1.0, fabs(x));
      if (!(rel <= ARMHF_BOUND))
        fail_msg("word %d: native %a, armhf %a: %g over the bound %g", words, x, y,
                 rel, ARMHF_BOUND);
      if (rel > worst) worst = rel;
      numbers++;
    }
    words++;
    a = strtok_r(NULL, " \n", &sa);
    b = strtok_r(NULL, " \n", &sb);
  }
  if (a || b) fail_msg("armhf output is %s than native's", a ? "shorter" : "longer");
  assert_true(numbers > CYCLES * 10);
  print_message("armhf: %d numbers, largest relative difference %.2g (bound %g)\n",
                numbers, worst, ARMHF_BOUND);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_aarch64_bit_identical),
      cmocka_unit_test(test_armhf_same_actions_within_bound),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
