/* The robot-facing side over LCM, from `make test`: each scenario of
 * tools/lcm-robot-test.sh runs world and planner (and a Python client) as
 * separate processes in a private network namespace: the Python client
 * decodes every cycle, MCDS walks a hand-made terrain file the planner
 * knows only from the terrain message where blind falls (and the same for
 * Cassie's box file), and lockstep runs
 * from portable states equal the in-process run, with the world side's
 * errors (map, state estimate, model) too, and with the daemon running the
 * robot-side estimation as mcplan-run does. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support/script.h"

int main(void) {
  const struct CMUnitTest tests[] = {
      TEST_SCRIPT_CASE("test_python_client_decodes_every_cycle",
                       "tools/lcm-robot-test.sh python"),
      TEST_SCRIPT_CASE("test_hand_made_file_through_messages",
                       "tools/lcm-robot-test.sh file"),
      TEST_SCRIPT_CASE("test_cassie_box_file_through_messages",
                       "tools/lcm-robot-test.sh yard"),
      TEST_SCRIPT_CASE("test_portable_lockstep_equals_in_process",
                       "tools/lcm-robot-test.sh portable"),
      TEST_SCRIPT_CASE("test_world_errors_lockstep_equal_in_process",
                       "tools/lcm-robot-test.sh errors"),
      TEST_SCRIPT_CASE("test_estimator_lockstep_equals_in_process",
                       "tools/lcm-robot-test.sh estimator"),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
