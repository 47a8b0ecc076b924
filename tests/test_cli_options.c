/* Every planner option reaches the planner through the programs. A unit
 * test of the planner shows what an option does; only a run of the program
 * shows that the flag is handed on (deleting the line that passed
 * --fall-tau to experiment trials once left every test green). So:
 *  - mcplan-run: each planner flag of `mcplan-run --help` changes the run's
 *    trace (actions, plan rewards, rollouts, nodes: the plans) against the
 *    same command without it, except --threads, which must not (plans do
 *    not depend on it); a flag in --help with no case here fails;
 *  - mcplan-experiment: each grid axis, given two values, gives two rows
 *    whose results differ.
 * Biped2d on gap terrain seed 1 for 6 s: a fraction of a second a run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "support/cli.h"
#include "support/files.h"

#define COMMON "--terrain-seed 1 --duration 6 --budget 10"

/* One planner flag: `base` (after COMMON) with and without `with`, whose
 * first word is the flag. */
typedef struct run_case {
  const char *base;
  const char *with;
} run_case;

/* The flags that must not change the trace: plans do not depend on the
 * thread count, and a diagnosis only reports. */
static const char *const same_run[] = {"--threads", "--diagnose"};

static const run_case run_cases[] = {
    {"--planner blind", "--planner mcds"},
    {"--planner blind", "--action long"},
    {"--planner mcds", "--horizon 1.5"},
    {"--planner mcds", "--budget 6"},
    {"--planner uct --budget 30", "--cp 5"},
    {"--planner uct", "--reroot"},
    {"--planner mcds", "--no-seed"},
    {"--planner uct", "--uct-choice visits"},
    {"--planner uct", "--uct-seed"},
    {"--planner mcds --plan-noise 0.1", "--noise-samples 4"},
    {"--planner mcds --noise-samples 4 --noise-share 0.5 --plan-noise 0.01", "--plan-noise 1"},
    {"--planner mcds --noise-samples 4 --plan-noise 0.1", "--noise-share 0.5"},
    {"--planner mcds --noise-samples 4 --noise-share 0.5 --plan-noise 0.1", "--noise-window 0"},
    {"--planner mcds --noise-samples 4 --noise-share 0.5 --plan-noise 0.1", "--noise-rank mean"},
    {"--planner mcds --noise-samples 4 --plan-noise 0.1", "--noise-tree"},
    {"--planner mcds --budget 3", "--fall-tau 0.5"},
    {"--planner sampling", "--samples 3"},
    {"--planner sampling", "--sample-p 0.5"},
    {"--planner mcds", "--dgen hazard"},
    {"--planner mcds --dgen learned", "--dgen-model build/test-cli-flat.model"},
    {"--planner mcds", "--reuse"},
    /* 1 us: every cycle ends on its deadline after a segment or so. */
    {"--planner mcds", "--deadline-ms 0.001"},
    {"--planner mcds", "--nodes 30"},
    {"--planner mcds", "--batch 1"},
    {"--planner mcds", "--seed 2"},
    {"--planner uct --budget 30", "--threads 2"},
    {"--planner mcds", "--preset robot"},
    /* The imperfect model: what the planner is told, and the robust
     * options on it; diagnosing must not change a plan. */
    {"--planner mcds", "--terrain-error 0.02"},
    {"--planner mcds --terrain-error 0.02", "--terrain-error-fresh"},
    {"--planner mcds", "--state-error-pos 0.01"},
    {"--planner mcds", "--state-error-vel 0.05"},
    {"--planner blind", "--model-error 0.2"},
    {"--domain cassie --planner blind", "--world-model models/menagerie/cassie.xml"},
    {"--planner mcds --terrain-error 0.02", "--ground-fix"},
    {"--planner mcds --terrain-error 0.02 --terrain-error-fresh", "--map-fusion"},
    {"--planner mcds", "--edge-margin 0.05"},
    {"--planner mcds --terrain-error 0.02 --terrain-error-fresh --map-fusion --edge-margin 0.05",
     "--margin-shrink"},
    {"--planner mcds --terrain-error 0.02", "--world-samples 2"},
    {"--planner mcds --terrain-error 0.02", "--diagnose"},
    {"--planner mcds --terrain-error 0.02", "--exact-near 1"},
    {"--planner mcds --model-error 0.2", "--model-id 8"},
    {"--planner mcds --model-error 0.2 --model-id 8", "--model-id-sigma 0.02"},
    {"--planner mcds --model-error 0.2 --model-id 8", "--model-id-jitter 0.2"},
    {"--planner mcds --model-error 0.2 --model-id 8", "--model-id-best"},
    {"--planner mcds --model-error 0.2 --model-id 8", "--model-id-pf"},
    {"--planner blind --model-error 0.2", "--model-error-only 1"},
    {"--planner mcds --model-error 0.2", "--model-known"},
    {"--planner mcds --state-error-vel 0.05", "--state-filter 0.5"},
    {"--planner mcds --state-error-vel 0.05 --state-filter 0.5", "--state-filter-axes vx"},
    {"--planner mcds --state-error-pos 0.01 --state-error-vel 0.05", "--state-error-axes x"},
    {"--planner mcds --state-error-pos 0.01", "--contact-base"},
    {"--planner mcds --state-error-vel 0.05", "--leg-velocity"},
    {"--planner mcds --state-error-vel 0.05", "--state-kalman 0.3"},
    {"--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 --state-kalman 0.3",
     "--state-kalman-bias 0.1"},
    {"--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 --state-kalman 0.3",
     "--state-kalman-gate 4"},
    {"--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.2 "
     "--state-kalman 0.3",
     "--model-id-grid 3"},
    {"--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.2 "
     "--state-kalman 0.3 --model-id-grid 3",
     "--model-id-params 1"},
    {"--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 --terrain-error 0.02 "
     "--terrain-error-fresh --map-fusion --ground-fix --contact-base --state-kalman 0.3",
     "--foot-fusion"},
    /* The estimator's own noise model, against the error's. */
    {"--planner mcds --state-error-pos 0.01 --terrain-error 0.02 --contact-base", "--est-pos 0.03"},
    {"--planner mcds --state-error-vel 0.05 --leg-velocity", "--est-vel 0.5"},
    {"--planner mcds --terrain-error 0.02 --state-error-pos 0.01 --contact-base",
     "--est-terrain 0.002"},
    {"--planner mcds --model-error 0.2 --model-id 8", "--est-model 0.05"},
};
enum { N_RUN_CASES = sizeof run_cases / sizeof run_cases[0] };

/* A case's flag: the first word of its `with`. */
static void flag_of(const run_case *c, char *flag, size_t cap) {
  snprintf(flag, cap, "%.*s", (int)strcspn(c->with, " "), c->with);
}

/* 1 if `flag` must leave the trace as it is (same_run). */
static int same_expected(const char *flag) {
  for (size_t k = 0; k < sizeof same_run / sizeof same_run[0]; k++)
    if (!strcmp(same_run[k], flag)) return 1;
  return 0;
}

/* A learned model whose weights are all zero: a plan other than the
 * trained model's. */
static void write_flat_model(void) {
  char text[4096];
  size_t n = (size_t)snprintf(text, sizeof text, "mcplan-dgen-model 1\nactions 6\n");
  static const char *const names[] = {"bias", "depth", "on_plan", "before_trouble",
                                      "plan_fell", "hazard_ahead", "own_hazard",
                                      "own_speed_error", "since_switch", "plan_action",
                                      "tried", "action0", "action1", "action2",
                                      "action3", "action4", "action5"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
    n += (size_t)snprintf(text + n, sizeof text - n, "w %s 0\n", names[k]);
  assert_int_equal(tfile_write("build/test-cli-flat.model", text), 0);
}

/* The trace of one run (free() it). */
static char *trace_of(const char *flags) {
  char cmd[1024];
  static char out[4096];
  snprintf(cmd, sizeof cmd, "%s " COMMON " %s --trace build/test-cli-opt.csv 2>&1",
           cli_program("mcplan-run"), flags);
  int rc = cli_run(cmd, out, sizeof out);
  if (rc != 0) fail_msg("%s: exit %d: %s", cmd, rc, out);
  char *t = tfile_read("build/test-cli-opt.csv");
  assert_non_null(t);
  assert_true(tfile_lines(t) > 5);
  return t;
}

static void test_every_planner_flag_changes_the_run(void **st) {
  (void)st;
  write_flat_model();
  int wrong = 0;
  for (int k = 0; k < N_RUN_CASES; k++) {
    const run_case *c = &run_cases[k];
    char with[512], flag[64];
    snprintf(with, sizeof with, "%s %s", c->base, c->with);
    flag_of(c, flag, sizeof flag);
    char *a = trace_of(c->base), *b = trace_of(with);
    int same = !strcmp(a, b);
    print_message("%-16s %s -> %s\n", flag, c->with, same ? "same run" : "another run");
    if (same != same_expected(flag)) {
      print_message("FAILED %s: '%s' then '%s': the traces are %s\n", flag, c->base,
                    with, same ? "the same (the flag did not reach the planner)" : "different (they must not be)");
      wrong++;
    }
    free(a);
    free(b);
  }
  assert_int_equal(wrong, 0);
}

/* Every flag of --help's planner section has a case above. */
static void test_every_planner_flag_has_a_case(void **st) {
  (void)st;
  static char help[32768];
  char cmd[512];
  snprintf(cmd, sizeof cmd, "%s --help 2>&1", cli_program("mcplan-run"));
  cli_run(cmd, help, sizeof help);
  char *from = strstr(help, "planner:\n");
  if (!from) fail_msg("mcplan-run --help has no 'planner:' section:\n%s", help);
  char *to = strstr(from, "episode:\n");
  if (!to) fail_msg("mcplan-run --help: no 'episode:' section after 'planner:'");
  int flags = 0;
  for (char *p = from; p && p < to; p = strchr(p + 1, '\n')) {
    char flag[64];
    if (sscanf(p, "\n  %63[-a-z]", flag) != 1 || strncmp(flag, "--", 2)) continue;
    int found = 0;
    for (int k = 0; k < N_RUN_CASES; k++) {
      char of[64];
      flag_of(&run_cases[k], of, sizeof of);
      found |= !strcmp(of, flag);
    }
    if (!found) fail_msg("%s (mcplan-run --help, planner:) has no case in run_cases", flag);
    flags++;
  }
  print_message("%d planner flags in --help, %d cases\n", flags, N_RUN_CASES);
  assert_int_equal(flags, N_RUN_CASES);
}

/* The results of one row of a results file: the columns a plan moves. */
static int column(const char *header, const char *name) {
  int k = 0;
  size_t n = strlen(name);
  for (const char *p = header; *p && *p != '\n'; k++) {
    if (!strncmp(p, name, n) && (p[n] == ',' || p[n] == '\n')) return k;
    p = strpbrk(p, ",\n");
    if (!p || *p == '\n') break;
    p++;
  }
  return -1;
}

static void field(const char *line, int k, char *out, size_t cap) {
  for (int i = 0; i < k && line; i++) {
    line = strchr(line, ',');
    if (line) line++;
  }
  size_t n = line ? strcspn(line, ",\n") : 0;
  snprintf(out, cap, "%.*s", (int)(n < cap ? n : cap - 1), line ? line : "");
}

/* One grid axis: `flags` with two values of it give two rows, which
 * differ in their results. */
typedef struct axis_case {
  const char *axis;
  const char *flags;
} axis_case;

static const axis_case axis_cases[] = {
    {"--planner", "--planner mcds,mcds-noseed"},
    {"--planner", "--planner uct,uct-visits --budget 20"},
    {"--planner", "--planner uct,uct-best --budget 20"},
    {"--planner", "--planner uct,uct-reroot"},
    {"--planner", "--planner mcds,mcds-tree --noise-samples 4 --noise 0.05"},
    {"--noise-samples", "--planner mcds --noise-samples 0,4 --noise 0.05"},
    {"--horizon", "--planner mcds --horizon 1.5,3"},
    {"--budget", "--planner mcds --budget 6,10"},
    {"--noise", "--planner mcds --noise 0,0.05"},
    {"--cp", "--planner uct --budget 30 --cp 1,5"},
    {"--dgen", "--planner mcds --dgen uniform,hazard"},
    {"--reuse", "--planner mcds --reuse 0,1"},
    {"--fall-tau", "--planner mcds --budget 3 --fall-tau 0,0.5"},
    {"--preset", "--planner mcds --preset paper,robot"},
    {"--terrain-error", "--planner mcds --terrain-error 0,0.02"},
    {"--state-error-pos", "--planner mcds --state-error-pos 0,0.01"},
    {"--state-error-vel", "--planner mcds --state-error-vel 0,0.05"},
    {"--model-error", "--planner blind --model-error 0,0.2"},
    {"--ground-fix", "--planner mcds --terrain-error 0.02 --ground-fix 0,1"},
    {"--map-fusion", "--planner mcds --terrain-error 0.02 --terrain-error-fresh --map-fusion 0,1"},
    {"--foot-fusion",
     "--planner mcds --state-error-pos 0.01 --terrain-error 0.02 --foot-fusion 0,1"},
    {"--edge-margin", "--planner mcds --edge-margin 0,0.05"},
    {"--margin-shrink",
     "--planner mcds --terrain-error 0.02 --terrain-error-fresh --map-fusion 1 "
     "--edge-margin 0.05 --margin-shrink 0,1"},
    {"--world-samples", "--planner mcds --terrain-error 0.02 --world-samples 0,2"},
    {"--noise-share", "--planner mcds --noise-samples 4 --noise 0.05 --noise-share 0.1,0.5"},
    {"--model-id", "--planner mcds --model-error 0.2 --model-id 0,8"},
    {"--model-id-sigma", "--planner mcds --model-error 0.2 --model-id 8 --model-id-sigma 0,0.02"},
    {"--state-kalman-gate",
     "--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 "
     "--state-kalman 0.3 --state-kalman-gate 0,4"},
    {"--model-id-grid",
     "--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 "
     "--model-error 0.2 --state-kalman 0.3 --model-id-grid 0,3"},
};

static void test_every_grid_axis_changes_the_rows(void **st) {
  (void)st;
  int wrong = 0;
  static const char *const results[] = {"success", "fell_at", "rms_velocity_error",
                                        "distance", "cycles", "sim_s_mean",
                                        "rollouts_mean"};
  for (size_t k = 0; k < sizeof axis_cases / sizeof axis_cases[0]; k++) {
    const axis_case *c = &axis_cases[k];
    remove("build/test-cli-axis.csv");
    char cmd[1024];
    static char out[8192];
    snprintf(cmd, sizeof cmd,
             "%s --out build/test-cli-axis.csv --trials 1 --duration 6 --budget 10 "
             "--quiet %s 2>&1",
             cli_program("mcplan-experiment"), c->flags);
    int rc = cli_run(cmd, out, sizeof out);
    if (rc != 0) fail_msg("%s: exit %d: %s", cmd, rc, out);
    char *csv = tfile_read("build/test-cli-axis.csv");
    assert_non_null(csv);
    if (tfile_lines(csv) != 3) fail_msg("%s: not a header and two rows:\n%s", cmd, csv);
    char *r1 = strchr(csv, '\n') + 1, *r2 = strchr(r1, '\n') + 1;
    int differ = 0;
    for (size_t j = 0; j < sizeof results / sizeof results[0]; j++) {
      int col = column(csv, results[j]);
      if (col < 0) fail_msg("no column %s in the results header", results[j]);
      char a[64], b[64];
      field(r1, col, a, sizeof a);
      field(r2, col, b, sizeof b);
      differ += strcmp(a, b) != 0;
    }
    print_message("%-16s %s: %d of the result columns differ\n", c->axis, c->flags, differ);
    if (!differ) {
      print_message(
          "FAILED %s: both rows have the same results (the axis did not reach "
          "the trials):\n%s",
          c->flags, csv);
      wrong++;
    }
    free(csv);
  }
  assert_int_equal(wrong, 0);
}

/* --model-id-params is one set a file, not an axis: two files, one with
 * parameter 1 on the grid and one with parameter 3, have their masks (1
 * and 4) in the column and differ in their results. */
static void test_model_id_params_reaches_the_rows(void **st) {
  (void)st;
  static const char *const sets[2] = {"1", "3"};
  static const char *const masks[2] = {"1", "4"};
  static const char *const results[] = {"success", "fell_at", "rms_velocity_error", "distance",
                                        "cycles", "sim_s_mean", "rollouts_mean"};
  char rows[2][1024];
  char *csv[2];
  for (int k = 0; k < 2; k++) {
    remove("build/test-cli-params.csv");
    char cmd[1024];
    static char out[8192];
    snprintf(cmd, sizeof cmd,
             "%s --out build/test-cli-params.csv --trials 1 --duration 6 --budget 10 --quiet "
             "--planner mcds --state-error-pos 0.01 --state-error-vel 0.05 --model-error 0.2 "
             "--state-kalman 0.3 --model-id-grid 3 --model-id-params %s 2>&1",
             cli_program("mcplan-experiment"), sets[k]);
    int rc = cli_run(cmd, out, sizeof out);
    if (rc != 0) fail_msg("%s: exit %d: %s", cmd, rc, out);
    csv[k] = tfile_read("build/test-cli-params.csv");
    assert_non_null(csv[k]);
    if (tfile_lines(csv[k]) != 2) fail_msg("%s: not a header and one row:\n%s", cmd, csv[k]);
    snprintf(rows[k], sizeof rows[k], "%s", strchr(csv[k], '\n') + 1);
    char m[16];
    int col = column(csv[k], "model_id_params");
    assert_true(col >= 0);
    field(rows[k], col, m, sizeof m);
    assert_string_equal(m, masks[k]);
  }
  int differ = 0;
  for (size_t j = 0; j < sizeof results / sizeof results[0]; j++) {
    int col = column(csv[0], results[j]);
    assert_true(col >= 0);
    char a[64], b[64];
    field(rows[0], col, a, sizeof a);
    field(rows[1], col, b, sizeof b);
    differ += strcmp(a, b) != 0;
  }
  print_message("--model-id-params 1 / 3: %d of the result columns differ\n", differ);
  assert_true(differ > 0);
  free(csv[0]);
  free(csv[1]);
  remove("build/test-cli-params.csv");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_every_planner_flag_has_a_case),
      cmocka_unit_test(test_every_planner_flag_changes_the_run),
      cmocka_unit_test(test_every_grid_axis_changes_the_rows),
      cmocka_unit_test(test_model_id_params_reaches_the_rows),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
