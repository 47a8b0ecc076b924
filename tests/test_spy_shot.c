/* The lcm-spy plan view, run from `make test`: tools/spy-shot.sh starts
 * lcm-spy under xvfb with the plugin jar on a lockstep run (private
 * network namespace), opens the plugin the way lcm-spy's channel menu
 * does, screenshots it and checks that the ground, the robot and the plan
 * are drawn where the messages put them (and that the same checks fail on
 * an empty picture). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <cmocka.h>

#include "support/skip.h"

static void test_plan_view_draws_ground_robot_and_plan(void **st) {
  (void)st;
  const char *b = getenv("BUILD");
  if (!b || !*b) b = "build";
  char cmd[512];
  snprintf(cmd, sizeof cmd, "bash tools/spy-shot.sh '%s' '%s/spy-plan-test.png'", b, b);
  fflush(stdout);
  int rc = system(cmd);
  assert_true(WIFEXITED(rc));
  /* 77: no network namespace on this machine (the script says so). */
  if (WEXITSTATUS(rc) == 77)
    TEST_SKIP("tools/spy-shot.sh: no network namespace here (it needs unshare -n)");
  assert_int_equal(WEXITSTATUS(rc), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plan_view_draws_ground_robot_and_plan),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
