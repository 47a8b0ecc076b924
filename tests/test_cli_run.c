/* mcplan-run as a user meets it: flags, errors, JSON, traces, pictures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "support/cli.h"

static char out[65536], out2[65536];

static void test_bad_flags_exit_2(void **st) {
  (void)st;
  const char *bad[] = {"--bogus", "--horizon nan", "--planner greedy",
                       "--budget -3", "--terrain moon", "--domain mars",
                       "--action fly", "--seed x", "--duration"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s %s 2>&1", cli_program("mcplan-run"), bad[i]);
    assert_int_equal(cli_run(cmd, out, sizeof out), 2);
    assert_non_null(strstr(out, "mcplan-run: "));
  }
}

/* The messages a user sees for a value out of range, and for a planner
 * configuration the planner refuses, name the flag and the range. */
static void test_bad_values_say_the_range(void **st) {
  (void)st;
  static const char *const cases[][2] = {
      {"--duration 1e9", "bad value '1e9' for --duration: expected seconds in [0.3, 100000]"},
      {"--planner mcds --nodes 1",
       "planner (mcds): --nodes 1: a tree needs at least 7 (the root and one per action)"},
      {"--planner uct --budget 0.2", "planner (uct): --budget 0.2: below one cycle"},
      /* an estimator option alone, with nothing for it to do, is refused
       * by name, not silently ignored (--map-fusion alone once was) */
      {"--planner mcds --map-fusion",
       "--map-fusion needs --terrain-error-fresh: a map measured once has nothing to fuse"},
      {"--planner mcds --terrain-error 0.02 --map-fusion",
       "--map-fusion needs --terrain-error-fresh: a map measured once has nothing to fuse"},
      /* and --margin-shrink has nothing to shrink without both */
      {"--planner mcds --margin-shrink",
       "--margin-shrink needs --map-fusion and --edge-margin"},
      {"--planner mcds --terrain-error 0.02 --terrain-error-fresh --map-fusion --margin-shrink",
       "--margin-shrink needs --map-fusion and --edge-margin"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s %s 2>&1", cli_program("mcplan-run"), cases[i][0]);
    assert_int_equal(cli_run(cmd, out, sizeof out), 2);
    if (!strstr(out, cases[i][1])) fail_msg("%s: got \"%s\"", cases[i][0], out);
  }
}

static void test_list_actions(void **st) {
  (void)st;
  char cmd[512];
  snprintf(cmd, sizeof cmd, "%s --list-actions", cli_program("mcplan-run"));
  assert_int_equal(cli_run(cmd, out, sizeof out), 0);
  int lines = 0;
  for (char *p = out; *p; p++) lines += *p == '\n';
  assert_int_equal(lines, 6);
  assert_non_null(strstr(out, "walk\n"));
}

static void test_json_fields_and_determinism(void **st) {
  (void)st;
  char cmd[512];
  snprintf(cmd, sizeof cmd,
           "%s --planner mcds --terrain gaps --terrain-seed 4 --seed 9 "
           "--duration 6 --budget 10 --json",
           cli_program("mcplan-run"));
  assert_int_equal(cli_run(cmd, out, sizeof out), 0);
  const char *keys[] = {"\"success\": ", "\"fell_at\": ", "\"duration\": ",
                        "\"distance\": ", "\"rms_velocity_error\": ",
                        "\"cycles\": ", "\"terrain\": \"gaps\"",
                        "\"terrain_seed\": 4", "\"seed\": 9",
                        "\"planner\": \"mcds\"", "\"action\": \"walk\"",
                        "\"sim_seconds_per_cycle_mean\": ",
                        "\"sim_seconds_per_cycle_max\": ",
                        "\"rollouts_per_cycle_mean\": ",
                        "\"wall_ms_per_cycle_mean\": ",
                        "\"wall_ms_per_cycle_p99\": ",
                        "\"wall_ms_per_cycle_max\": ", "\"pool_high_water\": ",
                        "\"end_budget\": "};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
    if (!strstr(out, keys[i])) fail_msg("missing %s in %s", keys[i], out);
  /* Exactly one JSON object on stdout. */
  assert_int_equal(out[0], '{');
  assert_non_null(strstr(out, "}\n"));
  assert_string_equal(strstr(out, "}\n"), "}\n");
  assert_int_equal(cli_run(cmd, out2, sizeof out2), 0);
  static char a[65536], b[65536];
  cli_strip_wall(out, a, sizeof a);
  cli_strip_wall(out2, b, sizeof b);
  assert_null(strstr(a, "wall"));
  assert_string_equal(a, b);
  /* Another planner seed gives another run. */
  snprintf(cmd, sizeof cmd,
           "%s --planner mcds --terrain gaps --terrain-seed 4 --seed 10 "
           "--duration 6 --budget 10 --json",
           cli_program("mcplan-run"));
  assert_int_equal(cli_run(cmd, out2, sizeof out2), 0);
  cli_strip_wall(out2, b, sizeof b);
  assert_string_not_equal(a, b);
}

static void test_trace_and_svg(void **st) {
  (void)st;
  char cmd[1024];
  snprintf(cmd, sizeof cmd,
           "%s --planner uct --budget 5 --terrain gaps --terrain-seed 2 "
           "--duration 3 --trace build/test-cli.csv --svg build/test-cli.svg",
           cli_program("mcplan-run"));
  assert_int_equal(cli_run(cmd, out, sizeof out), 0);
  FILE *f = fopen("build/test-cli.csv", "r");
  assert_non_null(f);
  char line[1024];
  assert_non_null(fgets(line, sizeof line, f));
  assert_non_null(strstr(line, "cycle,time,action,x,y,"));
  assert_non_null(strstr(line, "pitch,vx,status,best_reward"));
  int rows = 0;
  while (fgets(line, sizeof line, f)) rows++;
  fclose(f);
  assert_in_range(rows, 1, 10);
  f = fopen("build/test-cli.svg", "r");
  assert_non_null(f);
  size_t n = fread(out, 1, sizeof out - 1, f);
  out[n] = 0;
  fclose(f);
  assert_non_null(strstr(out, "<svg"));
  assert_non_null(strstr(out, "<polyline"));
  assert_non_null(strstr(out, "</svg>"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_flags_exit_2),
      cmocka_unit_test(test_bad_values_say_the_range),
      cmocka_unit_test(test_list_actions),
      cmocka_unit_test(test_json_fields_and_determinism),
      cmocka_unit_test(test_trace_and_svg),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
