/* LCM integration, run from `make test`: world and planner as two
 * processes in a private network namespace (tools/lcm-test.sh): a lockstep
 * run equals mcplan-run's, both survive a fuzzer on every channel, and a
 * planner killed with -9 and restarted is followed within one cycle, and
 * an lcm-logger recording turns into mcplan-run's picture; lcm-spy starts
 * headless with the types jar and finds our types. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <cmocka.h>
#include "support/skip.h"

static void run_scenario(const char *name) {
  char cmd[256];
  snprintf(cmd, sizeof cmd, "bash tools/lcm-test.sh %s", name);
  fflush(stdout);
  int rc = system(cmd);
  assert_true(WIFEXITED(rc));
  /* 77: no network namespace on this machine (the script says so). */
  if (WEXITSTATUS(rc) == 77)
    TEST_SKIP("lcm-test.sh %s: no private network namespace on this machine", name);
  assert_int_equal(WEXITSTATUS(rc), 0);
}

static void test_lockstep_equals_in_process(void **st) {
  (void)st;
  run_scenario("lockstep");
}

static void test_cassie_lockstep_equals_in_process(void **st) {
  (void)st;
  run_scenario("cassie");
}

static void test_fuzzing_every_channel(void **st) {
  (void)st;
  run_scenario("fuzz");
}

static void test_planner_killed_and_restarted(void **st) {
  (void)st;
  run_scenario("restart");
}

static void test_log_to_picture(void **st) {
  (void)st;
  run_scenario("log");
}

static void test_spy_finds_types(void **st) {
  (void)st;
  run_scenario("spy");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lockstep_equals_in_process),
      cmocka_unit_test(test_cassie_lockstep_equals_in_process),
      cmocka_unit_test(test_fuzzing_every_channel),
      cmocka_unit_test(test_planner_killed_and_restarted),
      cmocka_unit_test(test_log_to_picture),
      cmocka_unit_test(test_spy_finds_types),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
