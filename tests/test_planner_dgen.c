/* The informed discrepancy generators (hazard, learned) and MCDS --reuse
 * (beyond the paper): thread-count determinism for each, no allocation in the
 * cycle, the exact budget with reuse, reuse only when the prediction
 * matches (noise: everything simulated again), the generators' picks
 * differ from uniform on a known case, and model files and flags are
 * checked with FILE:LINE and flag-naming errors. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "support/alloc.h"
#include "support/count.h"
#include "support/toy.h"

enum { MAX_T = TOY_MT };

/* A model by hand (not the trained file, so the tests do not move when it
 * is retrained): branch on the best plan just before its trouble. */
static const char model_text[] =
    "# test model\n"
    "mcplan-dgen-model 1\n"
    "actions 6\n"
    "w bias -2\nw depth 0.5\nw on_plan 1\nw before_trouble 2\nw plan_fell 0\n"
    "w hazard_ahead 0.5\nw own_hazard 0\nw own_speed_error 0\n"
    "w since_switch 0.3\nw plan_action -1\nw tried -0.5\n"
    "w action0 0\nw action1 0.1\nw action2 0.2\nw action3 0.3\nw action4 0\n"
    "w action5 -0.1\n";

static void set_gen(mcp_planner_cfg *cfg, int g) {
  cfg->dgen_kind = (mcp_dgen_kind)g;
  if (g == MCP_DGEN_LEARNED) {
    char why[256];
    assert_int_equal(mcp_dgen_model_parse(model_text, "test", &cfg->dgen_model,
                                          why, sizeof why),
                     MCP_OK);
  }
}

static mcp_world *gaps(uint64_t seed, int threads) {
  return toy_world_open("biped2d", "gaps", seed, threads);
}

/* biped2d on gaps: 1, 2 and 3 threads plan the same with each generator,
 * with and without reuse. */
static void test_threads_lockstep(void **st) {
  (void)st;
  mcp_world *w = gaps(3, MAX_T);
  for (int g = 0; g < MCP_DGEN__COUNT; g++)
    for (int reuse = 0; reuse <= 1; reuse++) {
      mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 3.0, 10, 5);
      cfg.reuse = reuse;
      set_gen(&cfg, g);
      assert_int_equal(toy_world_threads_alike(&cfg, w, MAX_T, 10, 1), 0);
    }
  mcp_world_free(w);
}

/* The same on the toy hash world, with threads as separate contexts, the
 * seconds counted by the toy (every thread's context), not the planner:
 * exactly what it reports, and within a budget of 6.1 s (not whole
 * segments: a 0.1 s crumb is left). */
static void test_toy_threads_lockstep(void **st) {
  (void)st;
  for (int g = 0; g < MCP_DGEN__COUNT; g++)
    for (int reuse = 0; reuse <= 1; reuse++) {
      mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 1.8, 6.1, 99);
      cfg.reuse = reuse;
      set_gen(&cfg, g);
      long rollouts;
      assert_int_equal(toy_mt_lockstep(&cfg, TOY_HASH, 6, 77, 80, &rollouts), 0);
      assert_true(rollouts > 80);
    }
}

static void test_no_allocation(void **st) {
  (void)st;
  for (int g = 0; g < MCP_DGEN__COUNT; g++)
    for (int reuse = 0; reuse <= 1; reuse++) {
      toy t;
      toy_init(&t, TOY_HASH, 6);
      mcp_planner_cfg cfg;
      mcp_planner_cfg_default(&cfg, MCP_PLANNER_MCDS);
      cfg.reuse = reuse;
      set_gen(&cfg, g);
      mcp_planner *p = toy_planner_make(&cfg, &t.dom);
      toy_walk_noalloc(p, TOY_HASH, 6, 100);
      toy_planner_free(p);
    }
  /* biped2d too (its states are the ones reuse copies). */
  mcp_world *wd = gaps(2, 1);
  const mcp_domain *d = mcp_world_domain(wd);
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 3.0, 6, 1);
  cfg.reuse = 1;
  set_gen(&cfg, MCP_DGEN_LEARNED);
  mcp_planner *p = toy_planner_make(&cfg, d);
  unsigned char *state = malloc(d->state_size);
  mcp_world_start(wd, state);
  int exec = d->default_action;
  test_alloc_counts before = test_alloc_get();
  for (int cyc = 0; cyc < 20; cyc++) {
    int a;
    mcp_cycle_stats cs;
    assert_int_equal(mcp_planner_plan(p, state, exec, NULL, &a, &cs), MCP_OK);
    mcp_features f = {0};
    d->advance(d->ctx, state, exec, d->cycle, &f);
    exec = a;
  }
  assert_int_equal(test_alloc_since(before), 0);
  free(state);
  toy_planner_free(p);
  mcp_world_free(wd);
}

/* Reuse keeps the budget exact: never over it, and a cycle that ends on
 * the budget spent it to within one segment. When the world does what the
 * model said, the kept plan is not paid for again, so more rollouts fit;
 * when noise moved the state, nothing is kept and the cycle is the one
 * without reuse (same action, rollouts, time and plan). */
static void test_reuse_budget_and_noise(void **st) {
  (void)st;
  mcp_world *w = gaps(4, 1);
  /* The planners simulate through a counting wrapper (the world's own
   * domain steps the world): their seconds as the domain ran them. */
  static count_domain cd;
  count_domain_init(&cd, mcp_world_domain(w), 1);
  const mcp_domain *d = &cd.dom;
  const double budget = 3.1; /* ten segments and a crumb */
  for (int noisy = 0; noisy <= 1; noisy++) {
    mcp_planner *p[2];
    for (int r = 0; r < 2; r++) {
      mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 3.0, budget, 11);
      cfg.reuse = r;
      p[r] = toy_planner_make(&cfg, d);
    }
    unsigned char *s0 = malloc(d->state_size);
    mcp_world_start(w, s0);
    int exec = d->default_action;
    long more = 0, equal_cycles = 0;
    mcp_rng rng;
    mcp_rng_seed(&rng, 3);
    for (int cyc = 0; cyc < 16; cyc++) {
      int a[2];
      mcp_cycle_stats cs[2];
      for (int r = 0; r < 2; r++) {
        count_domain_reset(&cd);
        assert_int_equal(mcp_planner_plan(p[r], s0, exec, NULL, &a[r], &cs[r]), MCP_OK);
        double ran = count_domain_seconds(&cd);
        assert_true(fabs(ran - cs[r].sim_seconds) < 1e-9);
        assert_true(ran <= budget + 1e-9);
        if (cs[r].end == MCP_END_BUDGET)
          assert_true(cs[r].sim_seconds > budget - d->cycle - 1e-9);
      }
      if (noisy) {
        /* Nothing matches: reuse changes nothing but the pool's size. */
        assert_int_equal(a[1], a[0]);
        assert_int_equal(cs[1].rollouts, cs[0].rollouts);
        assert_true(cs[1].sim_seconds == cs[0].sim_seconds);
        assert_true(cs[1].best_reward == cs[0].best_reward);
        equal_cycles++;
      } else if (cyc > 0) {
        more += cs[1].rollouts > cs[0].rollouts;
      }
      mcp_features f = {0};
      /* The world follows the reuse planner: both plan from its states. */
      const mcp_domain *wd = mcp_world_domain(w);
      assert_int_equal(wd->advance(wd->ctx, s0, exec, wd->cycle, &f), MCP_OK);
      if (f.terminal) break;
      if (noisy) {
        double dv[8];
        for (int k = 0; k < d->n_noise && k < 8; k++) dv[k] = mcp_rng_normal(&rng) * 0.01;
        wd->perturb(wd->ctx, s0, dv);
      }
      exec = a[1];
    }
    if (noisy) assert_true(equal_cycles >= 8);
    else assert_true(more >= 8);
    free(s0);
    toy_planner_free(p[0]);
    toy_planner_free(p[1]);
  }
  mcp_world_free(w);
}

/* Seven segments and a crumb of budget with reuse on a deterministic
 * world: the prediction and six segments, never more, in every cycle, as
 * the toy counts them. */
static void test_reuse_budget_exact_toy(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_BANDIT, 4);
  for (int a = 0; a < 4; a++) t.err[a] = 0.1 * (a + 1);
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 3.0, 2.2, 1); /* seven segments and 0.1 s */
  cfg.reuse = 1;
  mcp_planner *p = toy_planner_make(&cfg, &t.dom);
  int kept = 0;
  for (toy_loop l = toy_loop_begin(p, &t, &t); toy_loop_next(&l, 30);) {
    assert_true(t.advances <= 7);
    assert_true(t.simulated <= 2.1 + 1e-9);
    assert_true(fabs(t.simulated - l.cs.sim_seconds) < 1e-9);
    /* Without reuse the 3 s plan cannot be re-simulated in 2.2 s: only
     * cut plans (6 segments). With it, the kept plan completes. */
    kept += !l.cs.best_cut && l.cs.best_len == 10 && l.cs.rollouts >= 1;
  }
  assert_true(kept >= 25);
  toy_planner_free(p);
}

/* Every pick a generator makes, with the features at that moment. */
typedef struct rec {
  const mcp_dgen *inner;
  int n, before, on_plan, differ;
  int node[4096], act[4096];
} rec;

static int rec_pick(void *user, const mcp_planner *p, mcp_rng *rng, int *node,
                    int *action) {
  rec *r = user;
  int rc = r->inner->pick(r->inner->user, p, rng, node, action);
  if (rc == 0 && r->n < 4096) {
    double x[MCP_DGEN_MAX_FEATURES];
    assert_int_equal(mcp_dgen_features(p, *node, *action, x), MCP_OK);
    r->before += x[3] > 0;
    r->on_plan += x[2] > 0;
    r->node[r->n] = *node;
    r->act[r->n++] = *action;
  }
  return rc;
}

/* A known case: MCDS on gap terrain 3, where the best plans meet gaps.
 * Hazard and learned put far more discrepancies just before the best
 * plan's trouble segment, and on the best plan, than uniform does. The
 * learned one must also beat its own rule with a score that ignores the
 * features (every weight zero, so the first candidate wins: the best
 * plan's shallowest open node), which alone already lands near the
 * trouble often; what the weights add is the margin over it. */
#define ON_PLAN_RATIO 1.15 /* measured: hazard 1.30, learned 1.66 */
#define CONSTANT_RATIO 1.6 /* measured: 2.3 (78 % against 34 %) */
enum { G_UNIFORM,
       G_HAZARD,
       G_LEARNED,
       G_CONSTANT,
       G_COUNT };
static void test_informed_picks_differ(void **st) {
  (void)st;
  mcp_world *w = gaps(3, 1);
  const mcp_domain *d = mcp_world_domain(w);
  static rec r[G_COUNT];
  const mcp_dgen *gens[G_COUNT] = {&mcp_dgen_uniform, &mcp_dgen_hazard,
                                   &mcp_dgen_learned, &mcp_dgen_learned};
  const char *names[G_COUNT] = {"uniform", "hazard", "learned", "constant score"};
  for (int g = 0; g < G_COUNT; g++) {
    memset(&r[g], 0, sizeof r[g]);
    r[g].inner = gens[g];
    mcp_dgen dg = {"rec", rec_pick, &r[g]};
    mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 3.0, 30, 8);
    cfg.batch = 1;
    set_gen(&cfg, MCP_DGEN_LEARNED); /* the model the learned pick reads */
    if (g == G_CONSTANT)
      for (int k = 0; k < MCP_DGEN_MAX_FEATURES; k++) cfg.dgen_model.w[k] = 0.0;
    cfg.dgen = &dg;
    mcp_planner *p = toy_planner_make(&cfg, d);
    unsigned char *state = malloc(d->state_size);
    mcp_world_start(w, state);
    /* The same states for every generator: the world walks blind. */
    for (int cyc = 0; cyc < 12; cyc++) {
      int a;
      mcp_cycle_stats cs;
      assert_int_equal(mcp_planner_plan(p, state, d->default_action, NULL, &a, &cs),
                       MCP_OK);
      mcp_planner_reset(p); /* no seed: every cycle from the same start */
      mcp_features f = {0};
      d->advance(d->ctx, state, d->default_action, d->cycle, &f);
      if (f.terminal) break;
    }
    free(state);
    toy_planner_free(p);
  }
  mcp_world_free(w);
  double before[G_COUNT], on_plan[G_COUNT];
  for (int g = 0; g < G_COUNT; g++) {
    assert_true(r[g].n > 50);
    before[g] = (double)r[g].before / r[g].n;
    on_plan[g] = (double)r[g].on_plan / r[g].n;
    print_message("%s: %d picks, %.0f %% before trouble, %.0f %% on the plan\n",
                  names[g], r[g].n, 100 * before[g], 100 * on_plan[g]);
  }
  for (int g = G_HAZARD; g <= G_LEARNED; g++) {
    assert_true(before[g] > 1.5 * before[G_UNIFORM]);
    assert_true(before[g] > 0.2);
    assert_true(on_plan[g] > ON_PLAN_RATIO * on_plan[G_UNIFORM]);
  }
  assert_true(before[G_LEARNED] > CONSTANT_RATIO * before[G_CONSTANT]);
}

static void test_model_parse(void **st) {
  (void)st;
  mcp_dgen_model m;
  char why[256];
  assert_int_equal(mcp_dgen_model_parse(model_text, "m.txt", &m, why, sizeof why), MCP_OK);
  assert_int_equal(m.n_actions, 6);
  assert_true(m.w[0] == -2 && m.w[3] == 2 && m.w[16] == -0.1);
  struct {
    const char *text, *want;
  } bad[] = {
      {"mcplan-dgen-model 2\n",
       "m.txt:1: expected 'mcplan-dgen-model 1' (not a model file of this version)"},
      {"# c\n\nmcplan-dgen-model 1\nactions 0\n", "m.txt:4: expected 'actions N', N in [1, 16]"},
      {"mcplan-dgen-model 1\nactions 6\nw depth 1\n", "m.txt:3: expected 'w bias VALUE'"},
      {"mcplan-dgen-model 1\nactions 6\nw bias nan\n",
       "m.txt:3: weight of bias is not a finite number"},
      {"mcplan-dgen-model 1\nactions 6\nw bias 1x\n",
       "m.txt:3: weight of bias is not a finite number"},
      {"mcplan-dgen-model 1\nactions 6\nw bias 1\n", "m.txt:3: ends after 1 of 17 weights"},
      {"", "m.txt: empty: not a model file"},
      {"mcplan-dgen-model 1\n", "m.txt:1: ends before 'actions N'"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    memset(&m, 0x55, sizeof m);
    assert_int_equal(mcp_dgen_model_parse(bad[k].text, "m.txt", &m, why, sizeof why),
                     MCP_ERR_CONFIG);
    assert_string_equal(why, bad[k].want);
    assert_int_equal(m.n_actions, 0);
  }
  /* One weight too many. */
  char more[2048];
  snprintf(more, sizeof more, "%sw extra 1\n", model_text);
  assert_int_equal(mcp_dgen_model_parse(more, "m.txt", &m, why, sizeof why), MCP_ERR_CONFIG);
  assert_string_equal(why, "m.txt:21: more weights than features");
  /* The feature names are the file's. */
  assert_string_equal(mcp_dgen_feature_name(0, 6), "bias");
  assert_string_equal(mcp_dgen_feature_name(16, 6), "action5");
  assert_null(mcp_dgen_feature_name(17, 6));
}

/* The trained model in models/ parses, and is made for biped2d. */
static void test_trained_model_file(void **st) {
  (void)st;
  mcp_dgen_model m;
  char why[512];
  assert_int_equal(mcp_opts_load_dgen_model("models/dgen-learned.txt", &m, why, sizeof why), 0);
  assert_int_equal(m.n_actions, 6);
  assert_int_equal(mcp_opts_load_dgen_model("models/no-such-model.txt", &m, why, sizeof why),
                   MCP_ERR_IO);
  assert_non_null(strstr(why, "--dgen-model models/no-such-model.txt: cannot read"));
}

static void test_config_checks(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 6);
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_MCDS);
  cfg.dgen_kind = MCP_DGEN_LEARNED; /* no model */
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  set_gen(&cfg, MCP_DGEN_LEARNED);
  assert_true(mcp_planner_size(&cfg, &t.dom) > 0);
  toy t4;
  toy_init(&t4, TOY_HASH, 4); /* a model for 6 actions */
  assert_int_equal(mcp_planner_size(&cfg, &t4.dom), 0);
  cfg.dgen_model.w[2] = NAN;
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_UCT);
  cfg.dgen_kind = (mcp_dgen_kind)7; /* checked whatever the kind */
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  cfg.dgen_kind = MCP_DGEN_HAZARD;
  cfg.reuse = 2;
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  /* Reuse makes room for a kept plan; without it the memory is as before. */
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_MCDS);
  mcp_planner_mem m0, m1;
  assert_int_equal(mcp_planner_memory(&cfg, &t.dom, &m0), MCP_OK);
  cfg.dgen_kind = MCP_DGEN_HAZARD;
  assert_int_equal(mcp_planner_memory(&cfg, &t.dom, &m1), MCP_OK);
  assert_int_equal(m1.buffer_bytes, m0.buffer_bytes);
  cfg.reuse = 1;
  assert_int_equal(mcp_planner_memory(&cfg, &t.dom, &m1), MCP_OK);
  assert_true(m1.pool_nodes > m0.pool_nodes);
  assert_true(m1.own_bytes > m0.own_bytes);
}

static void test_flags(void **st) {
  (void)st;
  mcp_opts o;
  mcp_opts_default(&o);
  char err[256];
  char *argv[] = {"x", "--dgen", "hazard", "--reuse", "--dgen", "bogus", "--dgen-model", "f"};
  int i = 1;
  assert_int_equal(mcp_opts_parse_one(&o, 8, argv, &i, err, sizeof err), 1);
  assert_int_equal(o.planner.dgen_kind, MCP_DGEN_HAZARD);
  i = 3;
  assert_int_equal(mcp_opts_parse_one(&o, 8, argv, &i, err, sizeof err), 1);
  assert_int_equal(o.planner.reuse, 1);
  i = 4;
  assert_int_equal(mcp_opts_parse_one(&o, 8, argv, &i, err, sizeof err), MCP_ERR_ARG);
  assert_string_equal(err, "bad value 'bogus' for --dgen: expected uniform, hazard or learned");
  i = 6;
  assert_int_equal(mcp_opts_parse_one(&o, 8, argv, &i, err, sizeof err), 1);
  assert_string_equal(o.dgen_model, "f");
  /* resolve reads the model and names it in errors. */
  mcp_world *w = gaps(1, 1);
  o.planner.dgen_kind = MCP_DGEN_LEARNED;
  o.dgen_model = "tests/no-such-model.txt";
  assert_int_equal(mcp_opts_resolve(&o, mcp_world_domain(w), err, sizeof err), MCP_ERR_IO);
  assert_non_null(strstr(err, "--dgen-model tests/no-such-model.txt: cannot read"));
  o.dgen_model = NULL; /* models/dgen-learned.txt */
  assert_int_equal(mcp_opts_resolve(&o, mcp_world_domain(w), err, sizeof err), 0);
  assert_int_equal(o.planner.dgen_model.n_actions, 6);
  mcp_world_free(w);
}

/* Results rows: the dgen and reuse columns, and first-version rows. */
static void test_results_columns(void **st) {
  (void)st;
  mcp_exp_row r;
  char why[160], line[MCP_EXP_LINE];
  const char *v1 =
      "biped2d,gaps,mcds,3,3,0,1,30,4,11,12,1,,0.25,29.5,100,2.9,3,2.5,1.5,4.5\n";
  assert_int_equal(mcp_exp_row_parse(v1, &r, why, sizeof why), 0);
  assert_int_equal(r.cfg.dgen, MCP_DGEN_UNIFORM);
  assert_int_equal(r.cfg.reuse, 0);
  assert_true(r.wall_ms_mean == 1.5 && r.wall_ms_max == 4.5);
  r.cfg.dgen = MCP_DGEN_HAZARD;
  r.cfg.reuse = 1;
  assert_true(mcp_exp_row_format(&r, line, sizeof line) > 0);
  /* K 0, tau 0, the paper's preset, no error, a success: no cause; no
   * state estimator, no identification (version 6), no gate, no grid
   * (version 7), no foot fusion (version 8), no shrinking margin (version
   * 9). */
  assert_non_null(strstr(
      line, ",2.5,hazard,1,0,0,paper,0,0,0,0,0,,0,0,0,0,0.1,none,0,0,0,0,0,0,0,0,0,0,0,0,1.5,4.5\n"));
  mcp_exp_row b;
  assert_int_equal(mcp_exp_row_parse(line, &b, why, sizeof why), 0);
  assert_int_equal(b.cfg.dgen, MCP_DGEN_HAZARD);
  assert_int_equal(b.cfg.reuse, 1);
  assert_int_equal(mcp_exp_row_cmp(&r, &b), 0);
  assert_false(mcp_exp_config_eq(&b.cfg, &(mcp_exp_config){0}));
  char lab[48];
  assert_string_equal(mcp_exp_config_label(&b.cfg, lab, sizeof lab), "mcds/hazard+reuse");
  /* Generators and reuse are MCDS's only. */
  const char *uct =
      "biped2d,gaps,uct,3,3,0,1,30,4,11,12,1,,0.25,29.5,100,2.9,3,2.5,"
      "learned,0,1.5,4.5\n";
  assert_int_equal(mcp_exp_row_parse(uct, &b, why, sizeof why), MCP_ERR_ARG);
  assert_string_equal(why, "bad dgen 'learned'");
  const char *bad =
      "biped2d,gaps,mcds,3,3,0,1,30,4,11,12,1,,0.25,29.5,100,2.9,3,2.5,"
      "mcds,0,1.5,4.5\n";
  assert_int_equal(mcp_exp_row_parse(bad, &b, why, sizeof why), MCP_ERR_ARG);
  assert_string_equal(why, "bad dgen 'mcds'");
  const char *v1bad =
      "biped2d,gaps,mcds,3,3,0,1,30,4,11,12,1,,0.25,29.5,100,2.9,3,2.5,x,4.5\n";
  assert_int_equal(mcp_exp_row_parse(v1bad, &b, why, sizeof why), MCP_ERR_ARG);
  assert_string_equal(why, "bad wall_ms_mean 'x'");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_model_parse),
      cmocka_unit_test(test_trained_model_file),
      cmocka_unit_test(test_config_checks),
      cmocka_unit_test(test_flags),
      cmocka_unit_test(test_results_columns),
      cmocka_unit_test(test_no_allocation),
      cmocka_unit_test(test_reuse_budget_exact_toy),
      cmocka_unit_test(test_reuse_budget_and_noise),
      cmocka_unit_test(test_informed_picks_differ),
      cmocka_unit_test(test_toy_threads_lockstep),
      cmocka_unit_test(test_threads_lockstep),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
