/* Noise-aware scoring (cfg.noise_samples), UCT's final-choice rules and
 * the predictive-sampling planner: a fragile deterministic best loses to
 * the robust plan under the planner's noise model, the budget holds
 * exactly with every sample counted, nothing allocates, any thread count
 * plans the same, and sampling replaces its nominal only with a better
 * plan. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/work.h"
#include "mcplan/planner.h"
#include "mcplan/reward.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "support/alloc.h"
#include "support/toy.h"

static const mcp_planner_kind searching[] = {MCP_PLANNER_UCT, MCP_PLANNER_MCDS,
                                             MCP_PLANNER_SAMPLING};
enum { N_SEARCHING = 3 };

/* Which use of the samples the tests run: re-checks of the whole plan (0),
 * in the tree (1), re-checks of the first 0.6 s (2). */
static int tree_mode;

static void noisy_cfg(mcp_planner_cfg *cfg, mcp_planner_kind kind, int k,
                      double sigma, double budget) {
  mcp_planner_cfg_default(cfg, kind);
  cfg->horizon = 1.5;
  cfg->budget = budget;
  cfg->seed = 21;
  cfg->noise_samples = k;
  cfg->plan_noise = sigma;
  cfg->noise_tree = tree_mode == 1;
  cfg->noise_window = tree_mode == 2 ? 0.6 : 0.0; /* 2: re-checks of 2 segments */
  cfg->noise_share = 0.5;
  cfg->sample_p = 0.3; /* sampling: a first-step switch within the budget */
  /* UCT's best mean would not do here: most plans below the safe first
   * action take a risky one later and fall, so its mean is as bad as a
   * risky child's (measured: -96.5 against -96.4). */
  cfg->uct_choice = MCP_UCT_BEST;
}

/* One cycle from the start with action 0 executing: the action chosen. */
static int first_choice(mcp_planner_kind kind, int k, double sigma) {
  toy t;
  toy_init(&t, TOY_NOISY, 3);
  mcp_planner_cfg cfg;
  noisy_cfg(&cfg, kind, k, sigma, 120.0);
  mcp_planner *p = toy_planner_make(&cfg, &t.dom);
  int a = -1;
  mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
  assert_true(cs.rollouts > 1);
  toy_planner_free(p);
  return a;
}

/* The toy's risky actions are better in the model and fall once the
 * drift passes 0.05. Without samples (or with a noise model of sigma 0)
 * every planner (UCT choosing its best plan) takes a risky action; with 4 samples of sigma 0.1 it
 * keeps the safe one. In a closed loop whose world has that noise, the
 * deterministic planners fall and the noise-aware ones walk. */
static void test_fragile_plan_loses_under_samples(void **st) {
  (void)st;
  for (tree_mode = 0; tree_mode <= 2; tree_mode++)
    for (int i = 0; i < N_SEARCHING; i++) {
      mcp_planner_kind kind = searching[i];
      assert_int_not_equal(first_choice(kind, 0, 0.0), 0);
      assert_int_not_equal(first_choice(kind, 4, 0.0), 0);
      assert_int_equal(first_choice(kind, 4, 0.1), 0);

      int falls[2] = {0, 0};
      for (int robust = 0; robust <= 1; robust++) {
        toy t, w;
        toy_init(&t, TOY_NOISY, 3);
        toy_init(&w, TOY_NOISY, 3);
        mcp_planner_cfg cfg;
        noisy_cfg(&cfg, kind, robust ? 8 : 0, 0.1, 60.0);
        mcp_planner *p = toy_planner_make(&cfg, &t.dom);
        mcp_rng world_noise;
        mcp_rng_seed(&world_noise, 7);
        toy_state s;
        toy_start(&s);
        int exec = 0;
        for (int cyc = 0; cyc < 30; cyc++) {
          int a = toy_plan(p, &s, exec, NULL);
          double dv = 0.1 * mcp_rng_normal(&world_noise);
          w.dom.perturb(&w, &s, &dv);
          mcp_features f = {0};
          assert_int_equal(w.dom.advance(&w, &s, exec, w.dom.cycle, &f), MCP_OK);
          if (s.fallen) {
            falls[robust]++;
            toy_start(&s);
          }
          exec = a;
        }
        toy_planner_free(p);
      }
      assert_true(falls[0] > 0);
      /* UCT's candidates are its first plan and its best ones by the model:
     * the safe plan, the worst by the model, is not always among them (1
     * fall in 30 cycles against 19, measured). */
      if (kind == MCP_PLANNER_UCT)
        assert_true(falls[1] * 5 <= falls[0]);
      else
        assert_int_equal(falls[1], 0);
    }
  tree_mode = 0;
}

/* The re-check counters (mcp_cycle_stats.checked ...): on the toy's first
 * cycle the search's best is risky; under 4 samples of sigma 0.1 the
 * re-check sees it fall and replaces it with another first action, under
 * sigma 0 it checks candidates, none falls and nothing is replaced, and
 * without re-checks (no samples, or samples in the tree) the counters
 * stay 0. */
static void one_cycle_counters(mcp_planner_kind kind, int k, double sigma, mcp_cycle_stats *cs,
                               int *a) {
  toy t;
  toy_init(&t, TOY_NOISY, 3);
  mcp_planner_cfg cfg;
  noisy_cfg(&cfg, kind, k, sigma, 120.0);
  mcp_planner *p = toy_planner_make(&cfg, &t.dom);
  *cs = toy_plan_start(p, 0, a);
  toy_planner_free(p);
}

static void test_recheck_counters(void **st) {
  (void)st;
  for (tree_mode = 0; tree_mode <= 2; tree_mode++)
    for (int i = 0; i < N_SEARCHING; i++) {
      mcp_cycle_stats cs;
      int a;
      one_cycle_counters(searching[i], 0, 0.1, &cs, &a);
      assert_int_equal(cs.checked + cs.checked_fell + cs.check_switched + cs.check_switched_first, 0);
      one_cycle_counters(searching[i], 4, 0.0, &cs, &a);
      if (tree_mode == 1) {
        assert_int_equal(cs.checked, 0);
      } else {
        assert_true(cs.checked >= 2);
        assert_int_equal(cs.checked_fell, 0);
        assert_int_equal(cs.check_switched, 0);
      }
      assert_int_equal(cs.check_switched_first, 0);
      one_cycle_counters(searching[i], 4, 0.1, &cs, &a);
      assert_int_equal(a, 0);
      if (tree_mode == 1) {
        assert_int_equal(cs.checked + cs.checked_fell + cs.check_switched, 0);
        continue;
      }
      assert_true(cs.checked_fell >= 1 && cs.checked_fell < cs.checked);
      assert_int_equal(cs.check_switched, 1);
      assert_int_equal(cs.check_switched_first, 1);
    }
  tree_mode = 0;
}

/* Every sample's segments count: the budget is never exceeded, what the
 * toy simulated (prediction and all samples) is what the stats say, and
 * a cycle ends on the budget only when less than one segment of every
 * sample (K cycles) is left. */
static void test_samples_budget_exact(void **st) {
  (void)st;
  const double budgets[] = {0.3, 1.0, 3.0, 7.7};
  const int ks[] = {1, 3};
  for (tree_mode = 0; tree_mode <= 2; tree_mode++)
    for (int i = 0; i < N_SEARCHING; i++)
      for (size_t b = 0; b < sizeof budgets / sizeof *budgets; b++)
        for (size_t q = 0; q < sizeof ks / sizeof *ks; q++) {
          toy t, w;
          toy_init(&t, TOY_NOISY, 4);
          toy_init(&w, TOY_NOISY, 4);
          mcp_planner_cfg cfg;
          noisy_cfg(&cfg, searching[i], ks[q], 0.03, budgets[b]);
          mcp_planner *p = toy_planner_make(&cfg, &t.dom);
          int on_budget = 0;
          for (toy_loop l = toy_loop_begin(p, &t, &w); toy_loop_next(&l, 60);) {
            assert_true(l.cs.sim_seconds <= budgets[b]);
            assert_true(fabs(l.cs.sim_seconds - t.simulated) < 1e-9);
            if (l.cs.end == MCP_END_BUDGET) {
              on_budget++;
              /* In the tree a segment costs K cycles. (Re-checks may leave
             * budget over when the candidates run out.) */
              if (tree_mode == 1)
                assert_true(budgets[b] - l.cs.sim_seconds < 0.3 * ks[q] + 1e-9);
            }
          }
          assert_true(on_budget > 0);
          toy_planner_free(p);
        }
  tree_mode = 0;
}

/* 100 closed-loop cycles allocate nothing, with and without samples. */
static void test_no_allocation_noise_sampling(void **st) {
  (void)st;
  for (tree_mode = 0; tree_mode <= 2; tree_mode++)
    for (int i = 0; i < N_SEARCHING; i++)
      for (int k = 0; k <= 3; k += 3) {
        toy t, w;
        toy_init(&t, TOY_NOISY, 4);
        toy_init(&w, TOY_NOISY, 4);
        mcp_planner_cfg cfg;
        noisy_cfg(&cfg, searching[i], k, 0.03, 10.0);
        mcp_planner *p = toy_planner_make(&cfg, &t.dom);
        test_alloc_counts before = test_alloc_get();
        assert_int_equal(toy_walk(p, &w, 100), MCP_OK);
        assert_int_equal(test_alloc_since(before), 0);
        toy_planner_free(p);
      }
  tree_mode = 0;
}

/* 1, 2 and 3 threads in lockstep: sampling and noise samples, several
 * batch sizes. */
static void test_threads_lockstep_noise_sampling(void **st) {
  (void)st;
  const int batches[] = {1, 4, 7};
  for (tree_mode = 0; tree_mode <= 2; tree_mode++)
    for (int i = 0; i < N_SEARCHING; i++)
      for (int k = 0; k <= 3; k += 3)
        for (size_t b = 0; b < sizeof batches / sizeof *batches; b++) {
          if (searching[i] != MCP_PLANNER_SAMPLING && k == 0) continue;
          mcp_planner_cfg cfg;
          noisy_cfg(&cfg, searching[i], k, 0.03, 12.0);
          cfg.batch = batches[b];
          long rollouts;
          assert_int_equal(toy_mt_lockstep(&cfg, TOY_NOISY, 4, 99, 60, &rollouts), 0);
          assert_true(rollouts > 60);
        }
  tree_mode = 0;
}

/* biped2d on gaps: sampling, and MCDS with 2 noise samples, plan the same
 * with 1, 2 and 3 threads. */
static void test_biped2d_threads_noise_sampling(void **st) {
  (void)st;
  mcp_world *w = toy_world_open("biped2d", "gaps", 3, 3);
  for (int v = 0; v < 2; v++) {
    mcp_planner_cfg cfg = toy_cfg(v ? MCP_PLANNER_MCDS : MCP_PLANNER_SAMPLING, 3.0, 10.0, 5);
    cfg.noise_samples = v ? 2 : 0;
    cfg.plan_noise = 0.015;
    assert_int_equal(toy_world_threads_alike(&cfg, w, 3, 8, 0), 0);
  }
  mcp_world_free(w);
}

/* The bandit where action 2 has no speed error: the nominal (repeat the
 * executing 0) is rolled out first, a perturbed plan with action 2 in it
 * replaces it, and the next cycle's first rollout follows that plan
 * shifted by one. With every action alike, the nominal is kept (ties). */
static void test_sampling_replaces_nominal(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_BANDIT, 4);
  t.err[0] = t.err[1] = t.err[3] = 0.4;
  t.err[2] = 0.0;
  int log[4096];
  t.log = log;
  t.log_cap = 4096;
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_SAMPLING, 1.5, 9.0, 1);
  cfg.batch = 1;
  cfg.seed = 3;
  mcp_planner *p = toy_planner_make(&cfg, &t.dom);
  int a = -1;
  mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
  /* log[0] is the prediction; the nominal's five segments follow. */
  for (int k = 1; k <= 5; k++) assert_int_equal(log[k], 0);
  assert_int_equal(cs.best_len, 5);
  int twos = 0;
  for (int k = 0; k < 5; k++) twos += cs.best_plan[k] == 2;
  assert_true(twos > 0);
  mcp_features nominal = {0};
  nominal.time = 1.5;
  nominal.vel_err2 = 0.4 * 0.4 * 1.5;
  assert_true(cs.best_reward > mcp_reward_plan(&cfg.reward, &nominal, 1.5));
  int plan[MCP_MAX_PLAN];
  memcpy(plan, cs.best_plan, sizeof plan);

  t.n_log = 0;
  int b = -1;
  cs = toy_plan_start(p, a, &b); /* the same state again */
  for (int k = 1; k <= 4; k++) assert_int_equal(log[k], plan[k]);
  assert_int_equal(log[5], plan[4]);
  assert_true(cs.rollouts > 1);
  toy_planner_free(p);

  /* Ties: every action alike, the nominal stays. */
  toy_init(&t, TOY_BANDIT, 4);
  for (int k = 0; k < 4; k++) t.err[k] = 0.2;
  p = toy_planner_make(&cfg, &t.dom);
  cs = toy_plan_start(p, 1, &a);
  assert_true(cs.rollouts > 1);
  assert_int_equal(a, 1);
  for (int k = 0; k < cs.best_len; k++) assert_int_equal(cs.best_plan[k], 1);
  toy_planner_free(p);
}

/* sample_n bounds the perturbed plans of a cycle: 0 uses the budget. */
static void test_sampling_count(void **st) {
  (void)st;
  for (int n = 0; n <= 3; n += 3) {
    toy t;
    toy_init(&t, TOY_HASH, 6);
    mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_SAMPLING, 1.5, 30.0, 1);
    cfg.sample_n = n;
    cfg.sample_p = 0.3;
    mcp_planner *p = toy_planner_make(&cfg, &t.dom);
    int a;
    mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
    if (n) {
      assert_true(cs.rollouts <= 1 + n);
      assert_int_equal(cs.end, MCP_END_EXHAUSTED);
    } else {
      assert_true(cs.rollouts > 10);
      assert_int_equal(cs.end, MCP_END_BUDGET);
    }
    toy_planner_free(p);
  }
}

/* The final-choice rules, read against the tree the cycle left: the
 * best mean, the most visits, the first step of the best plan. */
static void test_uct_choice_rules(void **st) {
  (void)st;
  int differ = 0;
  for (uint64_t seed = 1; seed <= 12; seed++)
    for (int rule = 0; rule < MCP_UCT_CHOICE__COUNT; rule++) {
      toy t;
      toy_init(&t, TOY_HASH, 5);
      t.salt = seed;
      mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_UCT, 1.5, 12.0, seed);
      cfg.uct_choice = rule;
      mcp_planner *p = toy_planner_make(&cfg, &t.dom);
      int a;
      mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
      const mcp_node *root = &p->pool.node[0];
      if (root->child < 0) { /* the prediction fell: nothing to choose */
        assert_int_equal(cs.rollouts, 0);
        toy_planner_free(p);
        continue;
      }
      int best_mean = -1, most = -1;
      for (int k = 0; k < 5; k++) {
        const mcp_node *c = &p->pool.node[root->child + k];
        if (c->visits == 0) continue;
        double m = c->value / c->visits;
        if (best_mean < 0 ||
            m > p->pool.node[root->child + best_mean].value /
                    p->pool.node[root->child + best_mean].visits)
          best_mean = k;
        if (most < 0 || c->visits > p->pool.node[root->child + most].visits)
          most = k;
      }
      if (cs.best_cut) {
        toy_planner_free(p);
        continue;
      }
      if (rule == MCP_UCT_MEAN) assert_int_equal(a, best_mean);
      if (rule == MCP_UCT_VISITS)
        assert_int_equal(p->pool.node[root->child + a].visits,
                         p->pool.node[root->child + most].visits);
      if (rule == MCP_UCT_BEST) {
        assert_int_equal(a, cs.best_plan[0]);
        assert_true(cs.best_reward == p->best_reward);
        /* No root child's mean beats the best single plan. */
        assert_true(cs.best_reward >=
                    p->pool.node[root->child + best_mean].value /
                        p->pool.node[root->child + best_mean].visits);
        differ += a != best_mean;
      }
      toy_planner_free(p);
    }
  /* On some of these trees the rules disagree, or the test shows nothing. */
  assert_true(differ > 0);
}

/* Bad values are refused (whatever the kind): sample counts, the noise
 * model, a domain without noise, re-rooting with samples, the rule and
 * sampling's options. */
static void test_config_checks(void **st) {
  (void)st;
  toy t, h;
  toy_init(&t, TOY_NOISY, 3);
  toy_init(&h, TOY_HASH, 3);
  for (int kind = MCP_PLANNER_BLIND; kind < MCP_PLANNER__COUNT; kind++) {
    mcp_planner_cfg c;
    mcp_planner_cfg_default(&c, (mcp_planner_kind)kind);
    assert_true(mcp_planner_size(&c, &t.dom) > 0);
    mcp_planner_cfg x = c;
    x.noise_samples = MCP_MAX_SAMPLES + 1;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x = c;
    x.noise_samples = -1;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x = c;
    x.noise_samples = 2;
    x.plan_noise = NAN;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.plan_noise = -0.1;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.plan_noise = 0.1;
    assert_true(mcp_planner_size(&x, &t.dom) > 0);
    assert_int_equal(mcp_planner_size(&x, &h.dom), 0); /* n_noise 0 */
    x.noise_share = 0.0;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.noise_share = 1.0;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.noise_share = 0.5;
    x.noise_tree = 2;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.noise_tree = 0;
    x.noise_window = -0.3;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.noise_window = NAN;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.noise_window = 0.6;
    assert_true(mcp_planner_size(&x, &t.dom) > 0);
    x.noise_tree = 1;
    x.reroot = 1;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x = c;
    x.uct_choice = MCP_UCT_CHOICE__COUNT;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x = c;
    x.sample_p = 1.5;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x.sample_p = NAN;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
    x = c;
    x.sample_n = -1;
    assert_int_equal(mcp_planner_size(&x, &t.dom), 0);
  }
  assert_string_equal(mcp_planner_name(MCP_PLANNER_SAMPLING), "sampling");
  assert_int_equal(mcp_planner_parse("sampling"), MCP_PLANNER_SAMPLING);
}

/* cfg.uct_seed: the plan UCT reported last cycle, shifted by the cycle
 * that ran, is this cycle's first rollout: its path is in the tree, first
 * child of the root simulated. Plans are the same for 1, 2 and 3 threads,
 * and nothing is allocated. Without the seed the path is not always
 * there (else the test would show nothing). */
static void test_uct_seed(void **st) {
  (void)st;
  int missing_without = 0, checked = 0;
  for (int with = 0; with <= 1; with++)
    for (uint64_t seed = 1; seed <= 8; seed++) {
      toy t, w;
      toy_init(&t, TOY_HASH, 5);
      toy_init(&w, TOY_HASH, 5);
      t.salt = w.salt = seed;
      mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_UCT, 1.5, 4.0, seed);
      cfg.uct_seed = with;
      mcp_planner *p = toy_planner_make(&cfg, &t.dom);
      int plan[MCP_MAX_PLAN] = {0}, len = 0;
      for (toy_loop l = toy_loop_begin(p, NULL, &w); toy_loop_next(&l, 6);) {
        const mcp_node *root = &p->pool.node[0];
        if (l.cyc > 0 && len > 1 && plan[0] == l.exec && root->child >= 0) {
          /* Last cycle's plan from its second step, as far as it got. */
          int n = root->child + plan[1], ok = (p->pool.node[n].flags & MCP_NODE_SIM) != 0;
          for (int k = 2; ok && k < len && p->pool.node[n].child >= 0; k++) {
            n = p->pool.node[n].child + plan[k];
            ok = (p->pool.node[n].flags & MCP_NODE_SIM) != 0;
          }
          if (with) assert_true(ok), checked++;
          else missing_without += !ok;
        }
        len = l.cs.best_len;
        memcpy(plan, l.cs.best_plan, sizeof plan);
      }
      toy_planner_free(p);
    }
  assert_true(missing_without > 0);
  assert_true(checked >= 20); /* 8 seeds x 5 cycles, most with a plan */

  /* Threads and allocations, on the noisy toy. */
  toy_mt m[TOY_MT];
  mcp_planner *p[TOY_MT];
  for (int t = 0; t < TOY_MT; t++) {
    toy_mt_init(&m[t], TOY_NOISY, 4, 99);
    mcp_planner_cfg cfg;
    noisy_cfg(&cfg, MCP_PLANNER_UCT, 0, 0.0, 12.0);
    cfg.uct_choice = MCP_UCT_MEAN;
    cfg.uct_seed = 1;
    cfg.threads = t + 1;
    p[t] = toy_planner_make(&cfg, &m[t].main.dom);
  }
  toy w;
  toy_state s;
  toy_world_start(&w, &s, TOY_NOISY, 4, 99);
  int exec = 0;
  test_alloc_counts before = test_alloc_get();
  for (int cyc = 0; cyc < 40; cyc++) {
    int a;
    mcp_cycle_stats cs;
    assert_int_equal(toy_plan_alike(p, TOY_MT, &s, exec, &a, &cs), 0);
    toy_world_step(&w, &s, exec);
    exec = a;
  }
  assert_int_equal(test_alloc_since(before), 0);
  for (int t = 0; t < TOY_MT; t++) toy_planner_free(p[t]);

  /* Re-rooting already keeps last cycle's subtree: the two are refused together. */
  mcp_planner_cfg x;
  mcp_planner_cfg_default(&x, MCP_PLANNER_UCT);
  x.uct_seed = 1;
  assert_true(mcp_planner_size(&x, &w.dom) > 0);
  x.reroot = 1;
  assert_int_equal(mcp_planner_size(&x, &w.dom), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fragile_plan_loses_under_samples),
      cmocka_unit_test(test_recheck_counters),
      cmocka_unit_test(test_samples_budget_exact),
      cmocka_unit_test(test_no_allocation_noise_sampling),
      cmocka_unit_test(test_threads_lockstep_noise_sampling),
      cmocka_unit_test(test_biped2d_threads_noise_sampling),
      cmocka_unit_test(test_sampling_replaces_nominal),
      cmocka_unit_test(test_sampling_count),
      cmocka_unit_test(test_uct_choice_rules),
      cmocka_unit_test(test_uct_seed),
      cmocka_unit_test(test_config_checks),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
