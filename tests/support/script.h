/* Test cases that run a scenario of a test script (tools/lcm-test.sh and
 * the like): TEST_SCRIPT_CASE(NAME, "SCRIPT SCENARIO") runs
 * `bash SCRIPT SCENARIO BUILD` ($BUILD, or build), which prints what it
 * measured and must exit 0. Exit status 77 means it could not run here (no
 * network namespace): the test then skips, saying so (support/skip.h). */
#ifndef MCPLAN_TEST_SCRIPT_H
#define MCPLAN_TEST_SCRIPT_H

/* *state: "SCRIPT SCENARIO". */
void test_script_case(void **state);
#define TEST_SCRIPT_CASE(name, script_scenario) \
  { name, test_script_case, NULL, NULL, (void *)(script_scenario) }

#endif
