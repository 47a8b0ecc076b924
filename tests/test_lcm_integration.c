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
#include <cmocka.h>

#include "support/script.h"

int main(void) {
  const struct CMUnitTest tests[] = {
      TEST_SCRIPT_CASE("test_lockstep_equals_in_process",
                       "tools/lcm-test.sh lockstep"),
      TEST_SCRIPT_CASE("test_cassie_lockstep_equals_in_process",
                       "tools/lcm-test.sh cassie"),
      TEST_SCRIPT_CASE("test_fuzzing_every_channel",
                       "tools/lcm-test.sh fuzz"),
      TEST_SCRIPT_CASE("test_planner_killed_and_restarted",
                       "tools/lcm-test.sh restart"),
      TEST_SCRIPT_CASE("test_log_to_picture",
                       "tools/lcm-test.sh log"),
      TEST_SCRIPT_CASE("test_spy_finds_types",
                       "tools/lcm-test.sh spy"),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
