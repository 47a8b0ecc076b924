/* Faults a robot network has, with real processes in a private network
 * namespace (tools/lcm-faults-test.sh): two planners on one world (lockstep
 * and real time), the followed one dying, lost, late, duplicated and
 * reordered messages, a stalled planner, a restarted world. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support/script.h"

int main(void) {
  const struct CMUnitTest tests[] = {
      TEST_SCRIPT_CASE("test_two_planners_lockstep", "tools/lcm-faults-test.sh two-lockstep"),
      TEST_SCRIPT_CASE("test_two_planners_real_time", "tools/lcm-faults-test.sh two-realtime"),
      TEST_SCRIPT_CASE("test_followed_planner_dies", "tools/lcm-faults-test.sh failover"),
      TEST_SCRIPT_CASE("test_lossy_network", "tools/lcm-faults-test.sh faults"),
      TEST_SCRIPT_CASE("test_stalled_planner", "tools/lcm-faults-test.sh stall"),
      TEST_SCRIPT_CASE("test_restarted_world", "tools/lcm-faults-test.sh world-restart"),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
