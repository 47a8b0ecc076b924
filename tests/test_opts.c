#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "mcplan/opts.h"
#include "mcplan/version.h"
#include "support/files.h"

static const char *const names[] = {"walk", "jump"};
static const char *const names5[] = {"a", "b", "c", "d", "e"};

static int parse(mcp_opts *o, int argc, char **argv, char *err, size_t n) {
  for (int i = 1; i < argc; i++) {
    int rc = mcp_opts_parse_one(o, argc, argv, &i, err, n);
    if (rc <= 0) return rc == 0 ? -2 : -1;
  }
  return 0;
}

/* Options from argv (a preset among them) with the preset applied. */
static void preset_on(mcp_opts *o, int argc, char **argv) {
  char err[256];
  mcp_opts_default(o);
  assert_int_equal(parse(o, argc, argv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(o, err, sizeof err), MCP_OK);
}

static void test_good_flags(void **st) {
  (void)st;
  mcp_opts o;
  mcp_opts_default(&o);
  char *argv[] = {"x", "--planner", "mcds", "--horizon", "4.5", "--budget",
                  "12.5", "--seed", "99", "--terrain", "steps", "--json",
                  "--noise", "0.05", "--terrain-seed", "3", "--deadline-ms", "250"};
  char err[256];
  assert_int_equal(parse(&o, 18, argv, err, sizeof err), 0);
  assert_int_equal(o.planner.kind, MCP_PLANNER_MCDS);
  assert_true(o.planner.horizon == 4.5);
  assert_true(o.planner.budget == 12.5);
  assert_true(o.seed == 99);
  assert_string_equal(o.world.terrain, "steps");
  assert_true(o.json);
  assert_true(o.episode.noise == 0.05);
  assert_true(o.world.terrain_seed == 3);
  assert_true(fabs(o.planner.deadline - 0.25) < 1e-12);
  assert_true(o.planner.reward.fall_tau == 0.0);
  char *more[] = {"x", "--fall-tau", "0.5"};
  int i = 1;
  assert_int_equal(mcp_opts_parse_one(&o, 3, more, &i, err, sizeof err), 1);
  assert_true(o.planner.reward.fall_tau == 0.5);
}

static void expect_bad(const char *flag, const char *value, const char *in_msg) {
  mcp_opts o;
  mcp_opts_default(&o);
  char *argv[] = {"x", (char *)flag, (char *)value};
  char err[256] = "";
  int i = 1;
  assert_int_equal(mcp_opts_parse_one(&o, value ? 3 : 2, argv, &i, err, sizeof err), MCP_ERR_ARG);
  assert_non_null(strstr(err, in_msg));
}

static void test_bad_values_are_named(void **st) {
  (void)st;
  expect_bad("--horizon", "nan", "--horizon");
  expect_bad("--horizon", "inf", "--horizon");
  expect_bad("--horizon", "0.1", "--horizon");
  expect_bad("--budget", "-1", "--budget");
  expect_bad("--budget", "3x", "--budget");
  expect_bad("--seed", "-4", "--seed");
  expect_bad("--seed", "", "--seed");
  expect_bad("--planner", "greedy", "blind, uct, mcds or sampling");
  expect_bad("--noise-samples", "33", "--noise-samples");
  expect_bad("--noise-samples", "-1", "--noise-samples");
  expect_bad("--noise-samples", "2.5", "--noise-samples");
  expect_bad("--plan-noise", "-0.1", "--plan-noise");
  expect_bad("--plan-noise", "nan", "--plan-noise");
  expect_bad("--uct-choice", "median", "mean, visits or best");
  expect_bad("--samples", "-3", "--samples");
  expect_bad("--sample-p", "1.5", "--sample-p");
  expect_bad("--fall-tau", "-0.5", "--fall-tau");
  expect_bad("--fall-tau", "nan", "--fall-tau");
  expect_bad("--fall-tau", "0.5s", "--fall-tau");
  expect_bad("--noise", "-0.1", "--noise");
  expect_bad("--state-kalman-bias", "11", "--state-kalman-bias");
  expect_bad("--state-kalman-bias", "-0.1", "--state-kalman-bias");
  expect_bad("--nodes", "1.5", "--nodes");
  expect_bad("--duration", NULL, "needs a value");
}

/* Every numeric flag's message names the flag and the range it checks
 * (both bounds, as the parser applies them). */
static void test_messages_give_the_range(void **st) {
  (void)st;
  static const char *const cases[][3] = {
      {"--horizon", "19.5", "--horizon: expected seconds in [0.3, 19.2]"},
      {"--budget", "1e7", "--budget: expected simulated seconds per cycle in [1e-06, 1000000]"},
      {"--cp", "-1", "--cp: expected an exploration constant in [0, 1000000000]"},
      {"--deadline-ms", "2e6", "--deadline-ms: expected milliseconds (0 = none) in [0, 1000000]"},
      {"--nodes", "1e9", "--nodes: expected a node count (0 = derived), a whole number in [0, 100000000]"},
      {"--threads", "65", "--threads: expected a thread count, a whole number in [1, 64]"},
      {"--batch", "0", "--batch: expected rollouts per batch, a whole number in [1, 64]"},
      {"--duration", "1e9", "--duration: expected seconds in [0.3, 100000]"},
      {"--duration", "0.2", "--duration: expected seconds in [0.3, 100000]"},
      {"--noise", "101", "--noise: expected a standard deviation in m/s in [0, 100]"},
      {"--seed", "-1", "--seed: expected a whole number in [0, 18446744073709551615]"},
      {"--terrain-seed", "1.5", "--terrain-seed: expected a whole number in [0, 18446744073709551615]"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char want[256];
    snprintf(want, sizeof want, "bad value '%s' for %s", cases[k][1], cases[k][2]);
    mcp_opts o;
    mcp_opts_default(&o);
    char *argv[] = {"x", (char *)cases[k][0], (char *)cases[k][1]};
    char err[256] = "";
    int i = 1;
    assert_int_equal(mcp_opts_parse_one(&o, 3, argv, &i, err, sizeof err), MCP_ERR_ARG);
    if (strcmp(err, want)) fail_msg("got \"%s\", want \"%s\"", err, want);
  }
}

static int toy_advance(void *ctx, void *state, int action, double seconds,
                       mcp_features *f) {
  (void)ctx, (void)state, (void)action, (void)seconds, (void)f;
  return MCP_OK;
}

/* A configuration the planner refuses is explained in the flags' words. */
static void test_planner_refusal_names_the_flag(void **st) {
  (void)st;
  mcp_domain d = {.name = "toy", .n_actions = 5, .action_names = names5, .state_size = 8, .cycle = 0.3, .advance = toy_advance};
  mcp_opts o;
  mcp_opts_default(&o);
  char err[256];
  o.planner.kind = MCP_PLANNER_MCDS;
  assert_int_equal(mcp_opts_planner_why(&o.planner, &d, err, sizeof err), MCP_OK);
  o.planner.max_nodes = 1;
  assert_int_equal(mcp_opts_planner_why(&o.planner, &d, err, sizeof err), MCP_ERR_CONFIG);
  assert_string_equal(err,
                      "planner (mcds): --nodes 1: a tree needs at least 6 (the root "
                      "and one per action)");
  o.planner.max_nodes = 0;
  o.planner.kind = MCP_PLANNER_UCT;
  o.planner.budget = 0.1;
  assert_int_equal(mcp_opts_planner_why(&o.planner, &d, err, sizeof err), MCP_ERR_CONFIG);
  assert_non_null(strstr(err, "planner (uct): --budget 0.1: below one cycle"));
  o.planner.budget = 30;
  o.planner.threads = 2; /* the toy has no worker contexts */
  assert_int_equal(mcp_opts_planner_why(&o.planner, &d, err, sizeof err), MCP_ERR_CONFIG);
  assert_non_null(strstr(err, "--threads 2: the toy domain has contexts for 1"));
}

static void test_unknown_flag_not_consumed(void **st) {
  (void)st;
  mcp_opts o;
  mcp_opts_default(&o);
  char *argv[] = {"x", "--bogus", "1"};
  char err[64];
  int i = 1;
  assert_int_equal(mcp_opts_parse_one(&o, 3, argv, &i, err, sizeof err), 0);
  assert_int_equal(i, 1);
}

static void test_strict_numbers(void **st) {
  (void)st;
  double d;
  uint64_t u;
  long l;
  assert_int_equal(mcp_opts_double("1e3", 0, 1e4, &d), 0);
  assert_true(d == 1000);
  assert_int_equal(mcp_opts_double("1e5", 0, 1e4, &d), MCP_ERR_ARG);
  assert_int_equal(mcp_opts_double(" ", 0, 1, &d), MCP_ERR_ARG);
  assert_int_equal(mcp_opts_u64("18446744073709551615", &u), 0);
  assert_int_equal(mcp_opts_u64("18446744073709551616", &u), MCP_ERR_ARG);
  assert_int_equal(mcp_opts_int("12", 0, 10, &l), MCP_ERR_ARG);
  assert_int_equal(mcp_opts_int("7", 0, 10, &l), 0);
  assert_int_equal(l, 7);
}


static void test_resolve_action(void **st) {
  (void)st;
  mcp_domain d = {.name = "toy", .n_actions = 2, .action_names = names, .default_action = 0};
  mcp_opts o;
  mcp_opts_default(&o);
  char err[256];
  o.action = "jump";
  assert_int_equal(mcp_opts_resolve(&o, &d, err, sizeof err), 0);
  assert_int_equal(o.planner.blind_action, 1);
  assert_int_equal(o.episode.first_action, 1);
  assert_true(o.planner.seed != o.episode.noise_seed);
  o.action = "fly";
  assert_int_equal(mcp_opts_resolve(&o, &d, err, sizeof err), MCP_ERR_ARG);
  assert_non_null(strstr(err, "unknown action 'fly'"));
  assert_non_null(strstr(err, "walk jump"));
}

/* --help is made from the flag table: every flag it lists is one the
 * parser takes (a flag in the help that parsing forgot, or the reverse
 * for the flags named here, fails). */
static void test_help_is_the_table(void **st) {
  (void)st;
  const char *u = mcp_opts_usage();
  int listed = 0;
  for (const char *l = u; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
    if (strncmp(l, "  --", 4)) continue;
    char flag[64];
    size_t len = strcspn(l + 2, " \n");
    assert_true(len < sizeof flag);
    memcpy(flag, l + 2, len);
    flag[len] = '\0';
    mcp_opts o;
    mcp_opts_default(&o);
    char *argv[] = {"x", flag};
    char err[256] = "";
    int i = 1;
    int rc = mcp_opts_parse_one(&o, 2, argv, &i, err, sizeof err);
    if (rc == 0) fail_msg("%s is in --help but not parsed", flag);
    if (rc < 0 && !strstr(err, "needs a value")) fail_msg("%s: %s", flag, err);
    listed++;
  }
  static const char *const must[] = {"--terrain-error", "--state-error-pos", "--state-error-vel",
                                     "--model-error", "--world-model", "--preset", "--version",
                                     "--fall-tau", "--noise-samples", "--reuse", "--dgen"};
  for (size_t k = 0; k < sizeof must / sizeof must[0]; k++) {
    char pat[64];
    snprintf(pat, sizeof pat, "  %s ", must[k]);
    if (!strstr(u, pat)) fail_msg("%s missing from --help", must[k]);
  }
  assert_true(listed >= 45);
  /* The bounds the help and the refusal show are the checked ones. */
  expect_bad("--noise-samples", "33", "[0, 32]");
  expect_bad("--model-error", "0.95", "--model-error: expected a fraction in [0, 0.9]");
  expect_bad("--terrain-error", "-0.01", "--terrain-error");
  expect_bad("--preset", "lab", "paper or robot");
}

/* A terrain file's refusal names the flag (a fuzz_opts finding: the bare
 * path did not), and each options struct keeps its own terrain. */
static void test_terrain_file_per_opts(void **st) {
  (void)st;
  char a[] = "/tmp/mcplan-opts-a-XXXXXX", b[] = "/tmp/mcplan-opts-b-XXXXXX";
  int fa = mkstemp(a), fb = mkstemp(b);
  assert_true(fa >= 0 && fb >= 0);
  close(fa);
  close(fb);
  assert_int_equal(tfile_write(a, "platform -1 5 0\n"), 0);
  assert_int_equal(tfile_write(b, "platform -1 5 0\nplatform 5.5 9 0.1\n"), 0);
  mcp_opts oa, ob;
  mcp_opts_default(&oa);
  mcp_opts_default(&ob);
  char *va[] = {"x", "--terrain-file", a}, *vb[] = {"x", "--terrain-file", b};
  char err[512] = "";
  int i = 1;
  assert_int_equal(mcp_opts_parse_one(&oa, 3, va, &i, err, sizeof err), 1);
  i = 1;
  assert_int_equal(mcp_opts_parse_one(&ob, 3, vb, &i, err, sizeof err), 1);
  assert_int_equal(oa.terrain_data->n_platforms, 1);
  assert_int_equal(ob.terrain_data->n_platforms, 2);
  unlink(a);
  unlink(b);
  char *bad[] = {"x", "--terrain-seed", "2", "--terrain-file", "1"};
  i = 3;
  err[0] = '\0';
  assert_int_equal(mcp_opts_parse_one(&oa, 5, bad, &i, err, sizeof err), MCP_ERR_ARG);
  assert_non_null(strstr(err, "--terrain-file"));
  assert_int_equal(oa.terrain_data->n_platforms, 1);
}

/* --preset robot sets only what was not given, whatever the order; its
 * expansion says what it set; paper sets nothing. */
static void test_preset(void **st) {
  (void)st;
  mcp_opts o;
  mcp_opts_default(&o);
  char *argv[] = {"x", "--fall-tau", "0.25", "--preset", "robot", "--planner", "mcds"};
  char err[256] = "";
  assert_int_equal(parse(&o, 7, argv, err, sizeof err), 0);
  assert_int_equal(o.preset, MCP_PRESET_ROBOT);
  assert_int_equal(mcp_opts_apply_preset(&o, err, sizeof err), MCP_OK);
  assert_int_equal(o.planner.dgen_kind, MCP_DGEN_LEARNED);
  assert_int_equal(o.planner.reuse, 1);
  assert_true(o.planner.reward.fall_tau == 0.25);
  char ex[256];
  assert_int_equal(mcp_opts_preset_expansion(&o, ex, sizeof ex), MCP_OK);
  assert_string_equal(ex, "--dgen learned --reuse --ground-fix");
  assert_int_equal(o.view.model_id, 0); /* no model error said: nothing to identify */
  /* A model error said (in process, or the estimator's --est-model): the
   * ensemble identification on the exact report. */
  for (int k = 0; k < 2; k++) {
    mcp_opts m;
    mcp_opts_default(&m);
    char *mv[] = {"x", "--preset", "robot", "--planner", "mcds",
                  k ? "--est-model" : "--model-error", "0.1"};
    assert_int_equal(parse(&m, 7, mv, err, sizeof err), 0);
    assert_int_equal(mcp_opts_apply_preset(&m, err, sizeof err), MCP_OK);
    assert_int_equal(mcp_opts_preset_expansion(&m, ex, sizeof ex), MCP_OK);
    assert_string_equal(ex,
                        "--dgen learned --reuse --fall-tau 0.5 --ground-fix --model-id 16 "
                        "--model-id-sigma 0.001");
  }
  /* UCT gets the discount only. */
  mcp_opts u;
  mcp_opts_default(&u);
  char *uv[] = {"x", "--preset", "robot", "--planner", "uct"};
  assert_int_equal(parse(&u, 5, uv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&u, err, sizeof err), MCP_OK);
  assert_int_equal(u.planner.dgen_kind, MCP_DGEN_UNIFORM);
  assert_int_equal(u.planner.reuse, 0);
  assert_true(u.planner.reward.fall_tau == 0.5);
  mcp_opts p;
  mcp_opts_default(&p);
  char *pv[] = {"x", "--preset", "paper", "--planner", "mcds"};
  assert_int_equal(parse(&p, 5, pv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&p, err, sizeof err), MCP_OK);
  assert_int_equal(p.planner.dgen_kind, MCP_DGEN_UNIFORM);
  assert_true(p.planner.reward.fall_tau == 0.0);
  assert_int_equal(mcp_opts_preset_expansion(&p, ex, sizeof ex), MCP_OK);
  assert_string_equal(ex, "");
  /* With a state error on the planar biped, the estimator too (its noise
   * model is the configured error); a Kalman weight given wins. */
  mcp_opts e;
  mcp_opts_default(&e);
  char *ev[] = {"x", "--preset", "robot", "--planner", "mcds", "--state-error-vel", "0.05",
                "--state-kalman", "0.5"};
  assert_int_equal(parse(&e, 9, ev, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&e, err, sizeof err), MCP_OK);
  assert_int_equal(e.view.contact_base, 1);
  assert_true(e.view.state_kalman == 0.5);
  assert_int_equal(mcp_opts_preset_expansion(&e, ex, sizeof ex), MCP_OK);
  assert_string_equal(ex,
                      "--dgen learned --reuse --fall-tau 0.5 --ground-fix --contact-base "
                      "--state-kalman-gate 22.5");
  assert_int_equal(e.view.model_id, 0);      /* no ensemble on a noisy report */
  assert_int_equal(e.view.model_id_grid, 0); /* and no grid: no model error said */
  /* A model said to be off too: the grid on the filter's innovations; a
   * --model-id given instead is the identification, without the grid. */
  char *mv[] = {"x", "--preset", "robot", "--planner", "mcds", "--state-error-vel", "0.05",
                "--est-model", "0.1"};
  preset_on(&e, 9, mv);
  assert_int_equal(e.view.model_id_grid, 5);
  assert_true(e.view.state_kalman_gate == 22.5 && e.view.state_kalman == 0.3);
  char *iv[] = {"x", "--preset", "robot", "--planner", "mcds", "--state-error-vel", "0.05",
                "--model-error", "0.1", "--model-id", "16"};
  preset_on(&e, 11, iv);
  assert_int_equal(e.view.model_id_grid, 0);
  assert_int_equal(e.view.model_id, 16);
  assert_int_equal(e.view.foot_fusion, 0); /* no map error said */
  /* Foot fusion is not the preset's (measured, no gain): a map said to
   * be off with a noisy report leaves it off. */
  char *fv[] = {"x", "--preset", "robot", "--planner", "mcds", "--state-error-pos", "0.01",
                "--est-terrain", "0.02"};
  preset_on(&e, 9, fv);
  assert_int_equal(e.view.foot_fusion, 0);
  assert_int_equal(mcp_opts_preset_expansion(&e, ex, sizeof ex), MCP_OK);
  assert_string_equal(ex,
                      "--dgen learned --reuse --fall-tau 0.5 --ground-fix --contact-base "
                      "--state-kalman 0.3 --state-kalman-gate 22.5");
  /* Cassie's MCDS: reuse and the discount, not the biped's learned
   * generator (its model has the biped's six actions, Cassie has seven). */
  mcp_opts c;
  mcp_opts_default(&c);
  char *cv[] = {"x", "--domain", "cassie", "--preset", "robot", "--planner", "mcds"};
  assert_int_equal(parse(&c, 7, cv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&c, err, sizeof err), MCP_OK);
  assert_int_equal(c.planner.dgen_kind, MCP_DGEN_UNIFORM);
  assert_int_equal(c.planner.reuse, 1);
  assert_int_equal(mcp_opts_preset_expansion(&c, ex, sizeof ex), MCP_OK);
  assert_string_equal(ex, "--reuse --fall-tau 0.5");
  /* Cassie with its boxes measured off: the planner's boxes 10 cm larger;
   * an explicit margin wins. */
  mcp_opts cb;
  mcp_opts_default(&cb);
  char *cbv[] = {"x", "--domain", "cassie", "--preset", "robot", "--terrain-error", "0.05"};
  assert_int_equal(parse(&cb, 7, cbv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&cb, err, sizeof err), MCP_OK);
  assert_true(cb.view.edge_margin == 0.1);
  char *cmv[] = {"x", "--domain", "cassie", "--preset", "robot", "--terrain-error", "0.05",
                 "--edge-margin", "0.02"};
  mcp_opts_default(&cb);
  assert_int_equal(parse(&cb, 9, cmv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&cb, err, sizeof err), MCP_OK);
  assert_true(cb.view.edge_margin == 0.02);
  /* Under action noise: two noise samples and the shorter discount. */
  mcp_opts q;
  mcp_opts_default(&q);
  char *qv[] = {"x", "--preset", "robot", "--planner", "mcds", "--noise", "0.015"};
  assert_int_equal(parse(&q, 7, qv, err, sizeof err), 0);
  assert_int_equal(mcp_opts_apply_preset(&q, err, sizeof err), MCP_OK);
  assert_int_equal(q.planner.noise_samples, 2);
  assert_true(q.planner.reward.fall_tau == 0.25);
}

static void test_version(void **st) {
  (void)st;
  char *argv[] = {"x", "--seed", "3", "--version"};
  assert_true(mcp_opts_version_asked(4, argv));
  assert_false(mcp_opts_version_asked(3, argv));
  char buf[64] = "";
  FILE *f = fmemopen(buf, sizeof buf, "w");
  assert_non_null(f);
  assert_int_equal(mcp_opts_print_version(f, "mcplan-run"), 0);
  fclose(f);
  assert_string_equal(buf, "mcplan-run " MCP_VERSION "\n");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_good_flags),
      cmocka_unit_test(test_bad_values_are_named),
      cmocka_unit_test(test_messages_give_the_range),
      cmocka_unit_test(test_planner_refusal_names_the_flag),
      cmocka_unit_test(test_unknown_flag_not_consumed),
      cmocka_unit_test(test_strict_numbers),
      cmocka_unit_test(test_resolve_action),
      cmocka_unit_test(test_help_is_the_table),
      cmocka_unit_test(test_terrain_file_per_opts),
      cmocka_unit_test(test_preset),
      cmocka_unit_test(test_version),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
