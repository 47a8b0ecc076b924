/* A test case that runs a scenario of a test script (tools/lcm-test.sh and
 * the like) and fails with its output, or skips with the reason when the
 * script says it cannot run here (exit 77). */
#include "script.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <cmocka.h>

#include "skip.h"

void test_script_case(void **state) {
  const char *what = *state;
  char cmd[512];
  const char *b = getenv("BUILD");
  snprintf(cmd, sizeof cmd, "bash %s %s", what, b ? b : "build");
  fflush(stdout);
  int rc = system(cmd);
  assert_true(WIFEXITED(rc));
  if (WEXITSTATUS(rc) == 77)
    TEST_SKIP("%s: no private network namespace on this machine", what);
  assert_int_equal(WEXITSTATUS(rc), 0);
}
