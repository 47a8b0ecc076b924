/* The robot-facing side over LCM, from `make test`: each scenario of
 * tools/lcm-robot-test.sh runs world and planner (and a Python client) as
 * separate processes in a private network namespace: the Python client
 * decodes every cycle, MCDS walks a hand-made terrain file the planner
 * knows only from the terrain message where blind falls (and the same for
 * Cassie's box file), and lockstep runs
 * from portable states equal the in-process run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <cmocka.h>

static void run_scenario(const char *name) {
  char cmd[256];
  const char *b = getenv("BUILD");
  snprintf(cmd, sizeof cmd, "bash tools/lcm-robot-test.sh %s %s", name, b ? b : "build");
  fflush(stdout);
  int rc = system(cmd);
  assert_true(WIFEXITED(rc));
  /* 77: no network namespace on this machine (the script says so). */
  if (WEXITSTATUS(rc) == 77) skip();
  assert_int_equal(WEXITSTATUS(rc), 0);
}

static void test_python_client_decodes_every_cycle(void **st) {
  (void)st;
  run_scenario("python");
}

static void test_hand_made_file_through_messages(void **st) {
  (void)st;
  run_scenario("file");
}

static void test_cassie_box_file_through_messages(void **st) {
  (void)st;
  run_scenario("yard");
}

static void test_portable_lockstep_equals_in_process(void **st) {
  (void)st;
  run_scenario("portable");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_python_client_decodes_every_cycle),
      cmocka_unit_test(test_hand_made_file_through_messages),
      cmocka_unit_test(test_cassie_box_file_through_messages),
      cmocka_unit_test(test_portable_lockstep_equals_in_process),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
