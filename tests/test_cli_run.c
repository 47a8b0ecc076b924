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
      /* --hand-over CYCLE:KIND (a cycle >= 0, a planner's name) */
      {"--planner uct --hand-over abc",
       "bad value 'abc' for --hand-over: expected CYCLE:KIND, a decision cycle in [0, 1000000] "
       "and blind, uct, mcds or sampling"},
      {"--planner uct --hand-over -1:mcds", "bad value '-1:mcds' for --hand-over: expected"},
      {"--planner uct --hand-over 5:nope", "bad value '5:nope' for --hand-over: expected"},
      {"--planner uct --hand-over 5:", "bad value '5:' for --hand-over: expected"},
      {"--planner uct --hand-over", "--hand-over needs a value"},
      /* the second planner's configuration is checked as the first's */
      {"--planner blind --nodes 1 --hand-over 3:mcds",
       "--hand-over: planner (mcds): --nodes 1: a tree needs at least 7"},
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

/* The run's members from "success" up to the memory figures (wall times
 * stripped): what two runs of the same planner on the same seeds share. */
static void run_part(const char *args, char *part, size_t cap) {
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "%s %s --json", cli_program("mcplan-run"), args);
  assert_int_equal(cli_run(cmd, out, sizeof out), 0);
  cli_strip_wall(out, out2, sizeof out2);
  const char *a = strstr(out2, "\"success\""), *b = strstr(out2, ", \"buffer_bytes\"");
  assert_non_null(a);
  assert_non_null(b);
  assert_true(b > a && (size_t)(b - a) < cap);
  memcpy(part, a, (size_t)(b - a));
  part[b - a] = '\0';
}

/* --hand-over: the JSON names the cycle and both planners; at cycle 0 the
 * run is the second planner's from the start, past the last cycle the
 * first planner's, midway neither. */
static void test_hand_over(void **st) {
  (void)st;
  static char uct[8192], mcds[8192], h[8192];
  const char *w = "--terrain gaps --terrain-seed 4 --seed 9 --duration 6 --budget 10";
  char args[512];
  snprintf(args, sizeof args, "--planner uct %s", w);
  run_part(args, uct, sizeof uct);
  snprintf(args, sizeof args, "--planner mcds %s", w);
  run_part(args, mcds, sizeof mcds);
  assert_string_not_equal(uct, mcds);
  snprintf(args, sizeof args, "--planner uct %s --hand-over 0:mcds", w);
  run_part(args, h, sizeof h);
  assert_string_equal(h, mcds);
  assert_non_null(
      strstr(out, "\"hand_over\": {\"cycle\": 0, \"from\": \"uct\", \"to\": \"mcds\", \"reached\": 1}"));
  assert_non_null(strstr(out, "\"planner\": \"uct\""));
  /* 6 s: cycles 0..19; 20 is never planned. */
  snprintf(args, sizeof args, "--planner uct %s --hand-over 20:mcds", w);
  run_part(args, h, sizeof h);
  assert_string_equal(h, uct);
  assert_non_null(strstr(out, "\"reached\": 0}"));
  snprintf(args, sizeof args, "--planner uct %s --hand-over 10:mcds", w);
  run_part(args, h, sizeof h);
  assert_string_not_equal(h, uct);
  assert_string_not_equal(h, mcds);
  /* The text report says it too. */
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "%s --planner uct %s --hand-over 10:mcds", cli_program("mcplan-run"), w);
  assert_int_equal(cli_run(cmd, out, sizeof out), 0);
  assert_non_null(strstr(out, "hand-over at cycle 10: uct to mcds (reached)"));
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
      cmocka_unit_test(test_hand_over),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
