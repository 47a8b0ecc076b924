/* Budget, pool, deadline, determinism, allocation and bad-input behaviour
 * of the planners, on toy domains. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/planner.h"
#include "support/alloc.h"
#include "support/toy.h"

static mcp_planner *make_cfg(const mcp_planner_cfg *cfg, toy *t) {
  int err = 99;
  mcp_planner *p = toy_planner_new(cfg, &t->dom, &err);
  assert_non_null(p);
  assert_int_equal(err, MCP_OK);
  return p;
}

static mcp_planner *make(mcp_planner_kind kind, toy *t, double budget,
                         uint64_t seed) {
  mcp_planner_cfg cfg = toy_cfg(kind, 1.5, budget, seed);
  return make_cfg(&cfg, t);
}

static void test_budget_never_exceeded(void **st) {
  (void)st;
  const double budgets[] = {0.3, 0.45, 1.0, 3.0, 7.7};
  TOY_FOR_SEARCHING(kind) {
    for (size_t b = 0; b < sizeof budgets / sizeof *budgets; b++) {
      toy t, w;
      toy_init(&t, TOY_HASH, 6);
      toy_init(&w, TOY_HASH, 6);
      mcp_planner *p = make(kind, &t, budgets[b], 17);
      int spent = 0, cap = 0;
      for (toy_loop l = toy_loop_begin(p, &t, &w); toy_loop_next(&l, 200);) {
        const mcp_cycle_stats *cs = &l.cs;
        assert_in_range(l.a, 0, 5);
        /* The toy sums its seconds in its own order: allow rounding. */
        assert_true(t.simulated <= budgets[b] + 1e-12);
        assert_true(cs->sim_seconds <= budgets[b]);
        assert_true(fabs(cs->sim_seconds - t.simulated) < 1e-9);
        assert_true(cs->end == MCP_END_BUDGET || cs->end == MCP_END_EXHAUSTED);
        spent += cs->end == MCP_END_BUDGET;
        if (l.cyc == 0) cap = cs->nodes_used + cs->nodes_free;
        assert_int_equal(cs->nodes_used + cs->nodes_free, cap);
        assert_true(cs->nodes_free > 0);
        assert_true(cs->high_water >= cs->nodes_used);
      }
      assert_true(spent > 100);
      toy_planner_free(p);
    }
  }
}

/* 0.3 s and 0.4 s pay for the prediction only (a segment is simulated
 * whole or not at all): the executing action comes back. 1.8 s adds
 * exactly one rollout to the horizon: from the start state executing 4,
 * the hash world's rollout of action 4 does not fall, so it needs all five
 * segments. */
static void test_tiny_budget(void **st) {
  (void)st;
  static const struct {
    double budget;
    int rollouts, best_len;
    long advances;
  } cases[] = {{0.3, 0, 0, 1}, {0.4, 0, 0, 1}, {1.8, 1, 5, 6}};
  TOY_FOR_SEARCHING_ON(kind, t, TOY_HASH, 6) {
    for (int c = 0; c < 3; c++) {
      mcp_planner *p = make(kind, &t, cases[c].budget, 1);
      toy_count_reset(&t);
      int a = -1;
      mcp_cycle_stats cs = toy_plan_start(p, 4, &a);
      assert_int_equal(cs.end, MCP_END_BUDGET);
      assert_int_equal(cs.rollouts, cases[c].rollouts);
      assert_int_equal(cs.best_len, cases[c].best_len);
      assert_int_equal(t.advances, cases[c].advances);
      assert_true(cs.sim_seconds <= cases[c].budget);
      if (cases[c].rollouts == 0) {
        assert_int_equal(a, 4);
        assert_true(cs.sim_seconds == 0.3);
      } else {
        assert_in_range(a, 0, 5);
      }
      toy_planner_free(p);
    }
  }
}

static void test_pool_full(void **st) {
  (void)st;
  TOY_FOR_SEARCHING_ON(kind, t, TOY_HASH, 6) {
    mcp_planner_cfg cfg = toy_cfg(kind, 1.5, 30.0, 1);
    cfg.max_nodes = 1 + 12 * 6 + 5; /* rounds down to twelve blocks */
    mcp_planner *p = make_cfg(&cfg, &t);
    int a = -1;
    mcp_cycle_stats cs = toy_plan_start(p, 1, &a);
    assert_int_equal(cs.end, MCP_END_POOL_FULL);
    assert_in_range(a, 0, 5);
    assert_int_equal(cs.nodes_used, 73);
    assert_int_equal(cs.nodes_free, 0);
    assert_int_equal(cs.high_water, 73);
    assert_true(cs.rollouts >= 1);
    assert_true(cs.sim_seconds < cfg.budget);
    /* Again next cycle: a full pool is not a lasting state. */
    cs = toy_plan_start(p, a, &a); /* the same state */
    assert_int_equal(cs.end, MCP_END_POOL_FULL);
    toy_planner_free(p);
  }
}

/* Same seed: identical actions and stats over 100 cycles. Another seed:
 * some difference (the hash world has many near-equal plans). */
static void test_lockstep_determinism(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(kind) {
    toy t1, t2, t3, w1, w3;
    toy_init(&t1, TOY_HASH, 6);
    toy_init(&t2, TOY_HASH, 6);
    toy_init(&t3, TOY_HASH, 6);
    toy_init(&w1, TOY_HASH, 6);
    toy_init(&w3, TOY_HASH, 6);
    mcp_planner *p1 = make(kind, &t1, 4.0, 77);
    mcp_planner *p2 = make(kind, &t2, 4.0, 77);
    mcp_planner *p3 = make(kind, &t3, 4.0, 78);
    toy_state s1, s3;
    toy_start(&s1);
    toy_start(&s3);
    int e1 = 0, e3 = 0, differ = 0;
    for (int cyc = 0; cyc < 100; cyc++) {
      int a1, a2, a3;
      mcp_cycle_stats c1, c2, c3;
      toy_state s2 = s1;
      assert_int_equal(mcp_planner_plan(p1, &s1, e1, NULL, &a1, &c1), MCP_OK);
      assert_int_equal(mcp_planner_plan(p2, &s2, e1, NULL, &a2, &c2), MCP_OK);
      assert_int_equal(a1, a2);
      assert_true(toy_stats_equal(&c1, &c2));
      assert_int_equal(mcp_planner_plan(p3, &s3, e3, NULL, &a3, &c3), MCP_OK);
      differ += a1 != a3 || !toy_stats_equal(&c1, &c3);
      toy_world_step(&w1, &s1, e1);
      toy_world_step(&w3, &s3, e3);
      e1 = a1;
      e3 = a3;
    }
    assert_true(differ > 0);
    /* Reset replays the first cycle exactly. */
    mcp_planner_reset(p1);
    mcp_planner_reset(p2);
    toy_start(&s1);
    int a1, a2;
    mcp_cycle_stats c1, c2;
    assert_int_equal(mcp_planner_plan(p1, &s1, 0, NULL, &a1, &c1), MCP_OK);
    mcp_planner *p4 = make(kind, &t2, 4.0, 77);
    assert_int_equal(mcp_planner_plan(p4, &s1, 0, NULL, &a2, &c2), MCP_OK);
    assert_int_equal(a1, a2);
    c2.high_water = c1.high_water; /* p1 remembers earlier cycles */
    assert_true(toy_stats_equal(&c1, &c2));
    toy_planner_free(p1);
    toy_planner_free(p2);
    toy_planner_free(p3);
    toy_planner_free(p4);
  }
}

/* Each simulator call moves the simulated clock by 1/1024 s: a deadline
 * of 10/1024 s allows exactly ten calls, the prediction included. */
static void test_deadline_exact(void **st) {
  (void)st;
  TOY_FOR_SEARCHING_ON(kind, t, TOY_HASH, 6) {
    t.per_advance = 1.0 / 1024;
    mcp_planner_cfg cfg = toy_cfg(kind, 1.5, 30.0, 1);
    cfg.deadline = 10.0 / 1024;
    mcp_planner *p = make_cfg(&cfg, &t);
    mcp_clock clock = toy_clock(&t);
    toy_state s;
    toy_start(&s);
    for (int cyc = 0; cyc < 3; cyc++) {
      toy_count_reset(&t);
      int a = -1;
      mcp_cycle_stats cs;
      assert_int_equal(mcp_planner_plan(p, &s, 0, &clock, &a, &cs), MCP_OK);
      assert_int_equal(cs.end, MCP_END_DEADLINE);
      assert_int_equal(t.advances, 10);
      assert_true(cs.wall_seconds == 10.0 / 1024);
      assert_true(fabs(cs.sim_seconds - t.simulated) < 1e-12);
      assert_in_range(a, 0, 5);
      assert_true(cs.rollouts >= 1);
    }
    /* Without the clock the same config runs to its budget. */
    mcp_cycle_stats cs;
    toy_plan_counted(p, &t, &s, 0, &cs);
    assert_true(cs.end != MCP_END_DEADLINE);
    assert_true(t.advances > 10);
    assert_true(cs.wall_seconds == 0.0);
    toy_planner_free(p);
  }
}

/* A clock that ticks on every read: the planner reads it at the start,
 * before each segment and at the end. */
static double tick_now(void *user) {
  double *t = user;
  double now = *t;
  *t += 1.0 / 64;
  return now;
}

static void test_deadline_ticking_clock(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 6);
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 1.5, 30.0, 1);
  cfg.deadline = 5.0 / 64;
  /* One rollout a batch: each rollout of a batch reads the clock once
   * more when it finds the deadline passed. */
  cfg.batch = 1;
  mcp_planner *p = make_cfg(&cfg, &t);
  double now = 0.0;
  mcp_clock clock = {tick_now, &now};
  toy_state s;
  toy_start(&s);
  int a;
  mcp_cycle_stats cs;
  assert_int_equal(mcp_planner_plan(p, &s, 0, &clock, &a, &cs), MCP_OK);
  assert_int_equal(cs.end, MCP_END_DEADLINE);
  /* Reads at 0 (start), 1..4/64 (four segments), 5/64 (stop), 6/64 (end). */
  assert_int_equal(t.advances, 1 + 4);
  assert_true(cs.wall_seconds == 6.0 / 64);
  toy_planner_free(p);
}

static void test_no_allocation(void **st) {
  (void)st;
  for (int kind = 0; kind < MCP_PLANNER__COUNT; kind++) {
    for (int reroot = 0; reroot <= 1; reroot++) {
      toy t, w;
      toy_init(&t, TOY_HASH, 6);
      toy_init(&w, TOY_HASH, 6);
      mcp_planner_cfg cfg;
      mcp_planner_cfg_default(&cfg, kind);
      cfg.reroot = reroot;
      mcp_planner *p = make_cfg(&cfg, &t);
      test_alloc_counts before = test_alloc_get();
      assert_int_equal(toy_walk(p, &w, 100), MCP_OK);
      assert_int_equal(test_alloc_since(before), 0);
      toy_planner_free(p);
    }
  }
}

/* Errors leave the planner exactly as it was: a twin that never saw the
 * bad calls stays in lockstep. */
static void test_bad_inputs(void **st) {
  (void)st;
  for (int kind = 0; kind < MCP_PLANNER__COUNT; kind++) {
    toy t1, t2;
    toy_init(&t1, TOY_HASH, 6);
    toy_init(&t2, TOY_HASH, 6);
    mcp_planner *p1 = make(kind, &t1, 3.0, 5);
    mcp_planner *p2 = make(kind, &t2, 3.0, 5);
    toy_state s;
    toy_start(&s);
    int a1 = 99, a2;
    mcp_cycle_stats c1, c2;
    assert_int_equal(mcp_planner_plan(p1, &s, 0, NULL, &a1, &c1), MCP_OK);
    assert_int_equal(mcp_planner_plan(p2, &s, 0, NULL, &a2, &c2), MCP_OK);

    toy_state bad = s;
    bad.t = NAN;
    int a = 77;
    assert_int_equal(mcp_planner_plan(p1, &bad, a1, NULL, &a, &c1), MCP_ERR_STATE);
    assert_int_equal(a, 77);
    assert_int_equal(mcp_planner_plan(p1, &s, -1, NULL, &a, &c1), MCP_ERR_ACTION);
    assert_int_equal(mcp_planner_plan(p1, &s, 6, NULL, &a, &c1), MCP_ERR_ACTION);
    assert_int_equal(mcp_planner_plan(NULL, &s, 0, NULL, &a, &c1), MCP_ERR_ARG);
    assert_int_equal(mcp_planner_plan(p1, NULL, 0, NULL, &a, &c1), MCP_ERR_ARG);
    assert_int_equal(mcp_planner_plan(p1, &s, 0, NULL, NULL, &c1), MCP_ERR_ARG);
    if (kind != MCP_PLANNER_BLIND) {
      /* The domain failing on the prediction is reported, not planned on. */
      t1.fail_advance = 1;
      assert_int_equal(mcp_planner_plan(p1, &s, a1, NULL, &a, &c1), MCP_ERR_STATE);
      t1.fail_advance = 0;
    }
    assert_int_equal(a, 77);

    for (int cyc = 0; cyc < 5; cyc++) {
      assert_int_equal(mcp_planner_plan(p1, &s, a1, NULL, &a1, &c1), MCP_OK);
      assert_int_equal(mcp_planner_plan(p2, &s, a2, NULL, &a2, &c2), MCP_OK);
      assert_int_equal(a1, a2);
      assert_true(toy_stats_equal(&c1, &c2));
    }
    toy_planner_free(p1);
    toy_planner_free(p2);
  }
}

/* Stats are usable without asking for them. */
static void test_null_stats(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 6);
  mcp_planner *p = make(MCP_PLANNER_MCDS, &t, 3.0, 5);
  toy_state s;
  toy_start(&s);
  int a = -1;
  assert_int_equal(mcp_planner_plan(p, &s, 0, NULL, &a, NULL), MCP_OK);
  assert_in_range(a, 0, 5);
  toy_planner_free(p);
}

/* A fallen prediction leaves nothing to plan: an action still comes back. */
static void test_fallen_prediction(void **st) {
  (void)st;
  TOY_FOR_SEARCHING_ON(kind, t, TOY_HASH, 6) {
    mcp_planner *p = make(kind, &t, 3.0, 5);
    toy_state s;
    toy_start(&s);
    s.fallen = 1;
    int a = -1;
    mcp_cycle_stats cs;
    assert_int_equal(mcp_planner_plan(p, &s, 3, NULL, &a, &cs), MCP_OK);
    assert_int_equal(a, 3);
    assert_int_equal(cs.end, MCP_END_EXHAUSTED);
    assert_int_equal(cs.rollouts, 0);
    assert_int_equal(cs.best_len, 0);
    toy_planner_free(p);
  }
}

/* A cut rollout never beats a complete plan that lived longer: in a chain
 * where every plan falls at depth 3, a cut 1- or 2-segment rollout scored
 * as non-terminal would beat them all on reward. Whatever the budget, the
 * reported plan is a complete one that falls. */
static void test_cut_rollouts_are_not_plans(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(kind) {
    int scored = 0;
    for (int k = 4; k <= 40; k++) {
      toy t;
      toy_init(&t, TOY_CHAIN, 3);
      mcp_planner *p = make(kind, &t, 0.3 * k, 3);
      toy_state s;
      toy_start(&s);
      s.bad = 1; /* already off the key: everything falls at step 3 */
      int a = -1;
      mcp_cycle_stats cs;
      assert_int_equal(mcp_planner_plan(p, &s, 0, NULL, &a, &cs), MCP_OK);
      assert_in_range(a, 0, 2);
      if (cs.rollouts > 0) {
        scored++;
        assert_false(cs.best_cut);
        assert_true(cs.best_reward < -50.0);
        assert_true(cs.best_len >= 1 && cs.best_len <= 3);
      } else {
        assert_int_equal(cs.best_len, 0);
      }
      toy_planner_free(p);
    }
    assert_true(scored > 30);
  }
}

/* Random configurations, invariants every cycle: the budget holds, the
 * action and plan are in range, the pool adds up, a fully budgeted cycle
 * says why it stopped. Run under SANITIZE=1 this also hunts memory bugs
 * in re-rooting and the open lists. */
static void test_random_configs(void **st) {
  (void)st;
  mcp_rng r;
  mcp_rng_seed(&r, 2024);
  for (int trial = 0; trial < 300; trial++) {
    int n = 1 + (int)mcp_rng_below(&r, 8);
    toy t, w;
    toy_init(&t, TOY_HASH, n);
    toy_init(&w, TOY_HASH, n);
    t.salt = w.salt = mcp_rng_next(&r);
    mcp_planner_cfg cfg;
    mcp_planner_cfg_default(&cfg, (mcp_planner_kind)(1 + mcp_rng_below(&r, 2)));
    int depth = 1 + (int)mcp_rng_below(&r, 8);
    cfg.horizon = 0.3 * depth + mcp_rng_range(&r, 0.0, 0.29);
    cfg.budget = mcp_rng_range(&r, 0.3, 12.0);
    cfg.reroot = (int)mcp_rng_below(&r, 2);
    cfg.seed = mcp_rng_next(&r);
    cfg.cp = mcp_rng_range(&r, 0.0, 5.0);
    if (mcp_rng_below(&r, 2)) cfg.max_nodes = 1 + n + (int)mcp_rng_below(&r, 60);
    if (mcp_rng_below(&r, 4) == 0) {
      cfg.deadline = mcp_rng_below(&r, 20) / 1024.0;
      t.per_advance = 1.0 / 1024;
    }
    mcp_planner *p = make_cfg(&cfg, &t);
    mcp_clock clock = toy_clock(&t);
    toy_state s;
    toy_start(&s);
    int exec = (int)mcp_rng_below(&r, (uint32_t)n), cap = -1;
    for (int cyc = 0; cyc < 20; cyc++) {
      toy_count_reset(&t);
      int a = -1;
      mcp_cycle_stats cs;
      assert_int_equal(mcp_planner_plan(p, &s, exec, &clock, &a, &cs), MCP_OK);
      assert_in_range(a, 0, n - 1);
      assert_true(cs.sim_seconds <= cfg.budget);
      assert_true(t.simulated <= cfg.budget + 1e-12);
      if (cap < 0) cap = cs.nodes_used + cs.nodes_free;
      assert_int_equal(cs.nodes_used + cs.nodes_free, cap);
      assert_in_range(cs.nodes_used, 1, cap);
      assert_true(cs.high_water >= cs.nodes_used && cs.high_water <= cap);
      assert_in_range(cs.best_len, 0, depth);
      for (int i = 0; i < cs.best_len; i++) assert_in_range(cs.best_plan[i], 0, n - 1);
      if (cs.best_len > 0) assert_int_equal(cs.best_plan[0], a);
      assert_in_range(cs.end, 0, MCP_END__COUNT - 1);
      if (cs.end == MCP_END_DEADLINE) assert_true(cs.wall_seconds >= cfg.deadline);
      if (cs.end == MCP_END_BUDGET) assert_true(cs.sim_seconds > cfg.budget - 0.3);
      assert_true(isfinite(cs.best_reward));
      toy_world_step(&w, &s, exec);
      exec = a;
    }
    toy_planner_free(p);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_budget_never_exceeded),
      cmocka_unit_test(test_tiny_budget),
      cmocka_unit_test(test_pool_full),
      cmocka_unit_test(test_lockstep_determinism),
      cmocka_unit_test(test_deadline_exact),
      cmocka_unit_test(test_deadline_ticking_clock),
      cmocka_unit_test(test_no_allocation),
      cmocka_unit_test(test_bad_inputs),
      cmocka_unit_test(test_null_stats),
      cmocka_unit_test(test_fallen_prediction),
      cmocka_unit_test(test_cut_rollouts_are_not_plans),
      cmocka_unit_test(test_random_configs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
