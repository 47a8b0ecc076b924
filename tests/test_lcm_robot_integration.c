/* The robot-facing side over LCM, from `make test`: each scenario of
 * tools/lcm-robot-test.sh runs world and planner (and a Python client) as
 * separate processes in a private network namespace. */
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_python_client_decodes_every_cycle),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
