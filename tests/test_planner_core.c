/* The planners' shared core: node pool, budget, plan reward, config
 * checks and names. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/budget.h"
#include "core/pool.h"
#include "mcplan/planner.h"
#include "mcplan/reward.h"
#include "mcplan/rng.h"
#include "support/toy.h"

static void test_pool_blocks(void **st) {
  (void)st;
  assert_int_equal(mcp_pool_capacity(0, 4), 0);
  assert_int_equal(mcp_pool_capacity(4, 4), 0);
  assert_int_equal(mcp_pool_capacity(5, 4), 5);
  assert_int_equal(mcp_pool_capacity(12, 4), 9);
  int cap = mcp_pool_capacity(13, 4);
  assert_int_equal(cap, 13);
  size_t bytes = mcp_pool_bytes(cap, 20);
  assert_true(bytes >= 13 * (sizeof(mcp_node) + 32));
  void *mem = aligned_alloc(16, (bytes + 15) / 16 * 16);
  mcp_pool pl;
  mcp_pool_lay(&pl, mem, cap, 4, 20);
  assert_int_equal(pl.stride, 32);
  assert_int_equal(((uintptr_t)mcp_pool_state(&pl, 1)) % 16, 0);

  assert_int_equal(mcp_pool_root(&pl), 0);
  assert_int_equal(pl.used, 1);
  int b1 = mcp_pool_block(&pl, 0);
  assert_int_equal(b1, 1);
  assert_int_equal(pl.node[0].child, 1);
  for (int a = 0; a < 4; a++) {
    assert_int_equal(pl.node[b1 + a].parent, 0);
    assert_int_equal(pl.node[b1 + a].action, a);
    assert_int_equal(pl.node[b1 + a].depth, 1);
    assert_int_equal(pl.node[b1 + a].flags, 0);
  }
  int b2 = mcp_pool_block(&pl, b1 + 2);
  int b3 = mcp_pool_block(&pl, b2);
  assert_int_equal(b2, 5);
  assert_int_equal(b3, 9);
  assert_int_equal(pl.node[b3].depth, 3);
  assert_int_equal(pl.used, 13);
  /* Full is a status. */
  assert_int_equal(mcp_pool_block(&pl, b3), -1);
  assert_int_equal(pl.used, 13);
  /* Freed blocks are reused first. */
  mcp_pool_release(&pl, b2);
  assert_int_equal(pl.used, 9);
  assert_int_equal(mcp_pool_block(&pl, b1), b2);
  assert_int_equal(pl.high_water, 13);
  /* A new root frees everything but keeps the high-water mark. */
  assert_int_equal(mcp_pool_root(&pl), 0);
  assert_int_equal(pl.used, 1);
  assert_int_equal(pl.high_water, 13);
  assert_int_equal(mcp_pool_block(&pl, 0), 1);
  free(mem);
}

static double fake_time;
static double fake_now(void *user) {
  (void)user;
  return fake_time;
}

static void test_budget(void **st) {
  (void)st;
  mcp_budget b;
  mcp_budget_start(&b, 1.0, 0.0, NULL);
  assert_true(mcp_budget_take(&b, 0.3) == 0.3);
  assert_true(mcp_budget_take(&b, 0.3) == 0.3);
  assert_true(mcp_budget_take(&b, 0.3) == 0.3);
  /* All or nothing: 0.1 s left does not pay for a 0.3 s segment. */
  assert_true(mcp_budget_take(&b, 0.3) == 0.0);
  assert_true(fabs(b.used - 0.9) < 1e-12);
  double last = mcp_budget_take(&b, 0.1);
  assert_true(fabs(last - 0.1) < 1e-12);
  assert_true(b.used <= 1.0 && b.used > 1.0 - 1e-12);
  assert_true(mcp_budget_take(&b, 0.3) == 0.0);
  /* Unused time comes back. */
  mcp_budget_settle(&b, last, 0.05);
  assert_true(fabs(b.used - 0.95) < 1e-12);
  assert_true(mcp_budget_take(&b, 0.3) == 0.0);
  assert_true(fabs(mcp_budget_take(&b, 0.05) - 0.05) < 1e-12);
  /* Crumbs below MCP_BUDGET_EPS count as spent. */
  mcp_budget_start(&b, 1.0, 0.0, NULL);
  mcp_budget_take(&b, 1.0 - 1e-12);
  assert_true(mcp_budget_take(&b, 0.3) == 0.0);
  /* Ten 0.3 s grants never add above 3.0. */
  mcp_budget_start(&b, 3.0, 0.0, NULL);
  int n = 0;
  while (mcp_budget_take(&b, 0.3) > 0.0) n++;
  assert_int_equal(n, 10);
  assert_true(b.used <= 3.0);
  assert_false(mcp_budget_late(&b));
  assert_true(mcp_budget_wall(&b) == 0.0);

  mcp_clock c = {fake_now, NULL};
  fake_time = 5.0;
  mcp_budget_start(&b, 1.0, 0.25, &c);
  assert_false(mcp_budget_late(&b));
  fake_time = 5.125;
  assert_false(mcp_budget_late(&b));
  assert_true(mcp_budget_wall(&b) == 0.125);
  fake_time = 5.25;
  assert_true(mcp_budget_late(&b));
  /* No deadline: the clock only measures. */
  mcp_budget_start(&b, 1.0, 0.0, &c);
  fake_time = 100.0;
  assert_false(mcp_budget_late(&b));
  assert_true(mcp_budget_wall(&b) == 94.75);
}

static mcp_features feat(double time, double e2, double tilt2, int terminal) {
  mcp_features f = {time, e2, tilt2, 0.0, terminal, 0.0};
  return f;
}

static void test_reward_terms(void **st) {
  (void)st;
  mcp_reward_cfg w;
  mcp_reward_cfg_default(&w);
  assert_true(w.w_speed == 1.0 && w.speed_tol == 0.25 && w.w_tilt == 1.0 &&
              w.w_terminal == 100.0 && w.w_short == 10.0);
  mcp_features f = feat(3.0, 0.0, 0.0, 0);
  assert_true(fabs(mcp_reward_plan(&w, &f, 3.0) - 3.0) < 1e-12);
  /* RMS error equal to the tolerance halves the speed reward. */
  f = feat(3.0, 3.0 * 0.25 * 0.25, 0.0, 0);
  assert_true(fabs(mcp_reward_plan(&w, &f, 3.0) - 1.5) < 1e-12);
  f = feat(3.0, 0.0, 0.5, 0);
  assert_true(fabs(mcp_reward_plan(&w, &f, 3.0) - 2.5) < 1e-12);
  /* Falling at 1 s: the speed term, the penalty, 2 s short. */
  f = feat(1.0, 0.0, 0.0, 1);
  assert_true(fabs(mcp_reward_plan(&w, &f, 3.0) - (1.0 - 100.0 - 20.0)) < 1e-12);
  f = feat(0.0, 0.0, 0.0, 0);
  assert_true(mcp_reward_plan(&w, &f, 3.0) == 0.0);

  mcp_features acc = feat(1.0, 2.0, 3.0, 0), seg = feat(0.5, 0.25, 0.125, 1);
  acc.progress = 1.0;
  seg.progress = 0.5;
  mcp_reward_add(&acc, &seg);
  assert_true(acc.time == 1.5 && acc.vel_err2 == 2.25 && acc.tilt2 == 3.125 &&
              acc.progress == 1.5 && acc.terminal == 1);
}

/* --fall-tau: a fall's penalty times exp(-t / tau); 0 keeps the paper's
 * reward bit for bit; a late fall can then outrank a poor survivor, an
 * early one still cannot; a negative or NaN tau is refused. */
static void test_reward_fall_tau(void **st) {
  (void)st;
  mcp_reward_cfg w;
  mcp_reward_cfg_default(&w);
  assert_true(w.fall_tau == 0.0);
  mcp_features late = feat(2.7, 0.0, 0.0, 1), early = feat(0.3, 0.0, 0.0, 1);
  double paper_late = mcp_reward_plan(&w, &late, 3.0);
  assert_true(fabs(paper_late - (2.7 - (100.0 + 10.0 * (3.0 - 2.7)))) < 1e-12);
  w.fall_tau = 0.5;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_OK);
  double g = exp(-2.7 / 0.5);
  assert_true(fabs(mcp_reward_plan(&w, &late, 3.0) -
                   (2.7 - g * (100.0 + 10.0 * (3.0 - 2.7)))) < 1e-12);
  /* A survivor pitching hard (penalty 2.9) against the late and the early
   * fall. */
  mcp_features poor = feat(3.0, 0.0, 2.9, 0);
  double rp = mcp_reward_plan(&w, &poor, 3.0);
  assert_true(mcp_reward_plan(&w, &late, 3.0) > rp);
  assert_true(mcp_reward_plan(&w, &early, 3.0) < rp);
  /* Surviving plans do not change. */
  mcp_features up = feat(3.0, 0.1, 0.2, 0);
  mcp_reward_cfg p;
  mcp_reward_cfg_default(&p);
  assert_true(mcp_reward_plan(&w, &up, 3.0) == mcp_reward_plan(&p, &up, 3.0));
  w.fall_tau = -0.1;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_ERR_CONFIG);
  w.fall_tau = NAN;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_ERR_CONFIG);
}

/* Any plan that falls scores below any plan that does not, over random
 * features including absurd pitch, for the defaults and random valid
 * weights. */
static void test_reward_falls_rank_last(void **st) {
  (void)st;
  mcp_rng r;
  mcp_rng_seed(&r, 99);
  for (int trial = 0; trial < 200; trial++) {
    mcp_reward_cfg w;
    mcp_reward_cfg_default(&w);
    double h = 3.0;
    if (trial > 0) {
      h = mcp_rng_range(&r, 0.3, 10.0);
      w.w_speed = mcp_rng_range(&r, 0.0, 5.0);
      w.speed_tol = mcp_rng_range(&r, 0.01, 1.0);
      w.w_tilt = mcp_rng_range(&r, 0.0, 50.0);
      w.w_short = mcp_rng_range(&r, 0.0, 20.0);
      w.w_terminal = 2.0 * w.w_speed * h * mcp_rng_range(&r, 1.001, 3.0) + 1e-6;
    }
    assert_int_equal(mcp_reward_check(&w, h), MCP_OK);
    double worst_up = HUGE_VAL, best_down = -HUGE_VAL;
    for (int i = 0; i < 200; i++) {
      double t = mcp_rng_range(&r, 0.0, h);
      double e2 = mcp_rng_range(&r, 0.0, 4.0) * t;
      double tilt = mcp_rng_range(&r, 0.0, 1e3);
      mcp_features up = feat(t, e2, tilt, 0);
      mcp_features down = feat(t, 0.0, 0.0, 1);
      double ru = mcp_reward_plan(&w, &up, h), rd = mcp_reward_plan(&w, &down, h);
      if (ru < worst_up) worst_up = ru;
      if (rd > best_down) best_down = rd;
    }
    assert_true(best_down < worst_up);
  }
  mcp_reward_cfg w;
  mcp_reward_cfg_default(&w);
  w.w_terminal = 6.0;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_ERR_CONFIG);
  mcp_reward_cfg_default(&w);
  w.speed_tol = 0.0;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_ERR_CONFIG);
  mcp_reward_cfg_default(&w);
  w.w_tilt = NAN;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_ERR_CONFIG);
  mcp_reward_cfg_default(&w);
  w.w_short = -1.0;
  assert_int_equal(mcp_reward_check(&w, 3.0), MCP_ERR_CONFIG);
}

static void test_names(void **st) {
  (void)st;
  assert_string_equal(mcp_planner_name(MCP_PLANNER_BLIND), "blind");
  assert_string_equal(mcp_planner_name(MCP_PLANNER_UCT), "uct");
  assert_string_equal(mcp_planner_name(MCP_PLANNER_MCDS), "mcds");
  assert_string_equal(mcp_planner_name(MCP_PLANNER__COUNT), "unknown");
  for (int k = 0; k < MCP_PLANNER__COUNT; k++)
    assert_int_equal(mcp_planner_parse(mcp_planner_name(k)), k);
  assert_int_equal(mcp_planner_parse("UCT"), -1);
  assert_int_equal(mcp_planner_parse(NULL), -1);
  assert_string_equal(mcp_end_name(MCP_END_BUDGET), "budget");
  assert_string_equal(mcp_end_name(MCP_END_DEADLINE), "deadline");
  assert_string_equal(mcp_end_name(MCP_END_POOL_FULL), "pool_full");
  assert_string_equal(mcp_end_name(MCP_END_EXHAUSTED), "exhausted");
  assert_string_equal(mcp_end_name(MCP_END__COUNT), "unknown");
}

static void test_cfg_default(void **st) {
  (void)st;
  mcp_planner_cfg c;
  mcp_planner_cfg_default(&c, MCP_PLANNER_MCDS);
  assert_int_equal(c.kind, MCP_PLANNER_MCDS);
  assert_true(c.horizon == 3.0 && c.budget == 30.0 && c.deadline == 0.0);
  assert_true(c.cp == 1.0);
  assert_int_equal(c.max_nodes, 0);
  assert_int_equal(c.blind_action, -1);
  assert_int_equal(c.reroot, 0);
  assert_null(c.dgen);
  assert_true(c.reward.w_terminal == 100.0);
}

/* The blind planner runs the domain's default action unless told
 * otherwise, and simulates nothing. */
static void test_blind(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 6);
  t.dom.default_action = 4;
  mcp_planner_cfg c;
  mcp_planner_cfg_default(&c, MCP_PLANNER_BLIND);
  for (int which = 0; which < 2; which++) {
    c.blind_action = which ? 2 : -1;
    mcp_planner *p = toy_planner_new(&c, &t.dom, NULL);
    assert_non_null(p);
    assert_int_equal(mcp_planner_cfg_of(p)->kind, MCP_PLANNER_BLIND);
    int a = -1;
    mcp_cycle_stats cs = toy_plan_start(p, 1, &a);
    assert_int_equal(a, which ? 2 : 4);
    assert_int_equal(cs.end, MCP_END_EXHAUSTED);
    assert_true(cs.sim_seconds == 0.0);
    assert_int_equal(cs.rollouts, 0);
    assert_int_equal(t.advances, 0);
    toy_planner_free(p);
  }
}

static void expect_config_error(const mcp_planner_cfg *c, const mcp_domain *d) {
  assert_int_equal(mcp_planner_size(c, d), 0);
  static _Alignas(16) unsigned char buf[1 << 16];
  int err = 0;
  assert_null(mcp_planner_init(c, d, buf, sizeof buf, &err));
  assert_int_equal(err, MCP_ERR_CONFIG);
}

static void test_bad_config(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 6);
  for (int kind = 0; kind < MCP_PLANNER__COUNT; kind++) {
    mcp_planner_cfg c;
#define BAD(stmt)                      \
  do {                                 \
    mcp_planner_cfg_default(&c, kind); \
    stmt;                              \
    expect_config_error(&c, &t.dom);   \
  } while (0)
    BAD(c.horizon = NAN);
    BAD(c.horizon = 0.2);
    BAD(c.horizon = 0.3 * (MCP_MAX_PLAN + 1));
    BAD(c.budget = 0.0);
    BAD(c.budget = -1.0);
    BAD(c.budget = INFINITY);
    BAD(c.deadline = -0.1);
    BAD(c.cp = NAN);
    BAD(c.cp = -1.0);
    BAD(c.blind_action = 6);
    BAD(c.blind_action = -2);
    BAD(c.max_nodes = -1);
    BAD(c.reward.w_terminal = 1.0);
    BAD(c.kind = MCP_PLANNER__COUNT);
    if (kind != MCP_PLANNER_BLIND) {
      BAD(c.budget = 0.29);
      BAD(c.max_nodes = 6);
      BAD(c.budget = 1e9);
    }
#undef BAD
  }
  mcp_planner_cfg c;
  mcp_planner_cfg_default(&c, MCP_PLANNER_UCT);
  mcp_domain d = t.dom;
  d.n_actions = 0;
  expect_config_error(&c, &d);
  d = t.dom;
  d.n_actions = MCP_MAX_ACTIONS + 1;
  expect_config_error(&c, &d);
  d = t.dom;
  d.cycle = NAN;
  expect_config_error(&c, &d);
  d = t.dom;
  d.advance = NULL;
  expect_config_error(&c, &d);
  mcp_dgen nopick = {"none", NULL, NULL};
  c.kind = MCP_PLANNER_MCDS;
  c.dgen = &nopick;
  expect_config_error(&c, &t.dom);

  /* Size and alignment of the caller's buffer. */
  mcp_planner_cfg_default(&c, MCP_PLANNER_MCDS);
  size_t n = mcp_planner_size(&c, &t.dom);
  assert_true(n > 0);
  unsigned char *buf = aligned_alloc(16, n + 16);
  int err = 0;
  assert_null(mcp_planner_init(&c, &t.dom, buf, n - 1, &err));
  assert_int_equal(err, MCP_ERR_SIZE);
  assert_null(mcp_planner_init(&c, &t.dom, buf + 8, n, &err));
  assert_int_equal(err, MCP_ERR_ARG);
  assert_null(mcp_planner_init(NULL, &t.dom, buf, n, &err));
  assert_int_equal(err, MCP_ERR_ARG);
  assert_null(mcp_planner_init(&c, NULL, buf, n, &err));
  assert_int_equal(err, MCP_ERR_ARG);
  assert_non_null(mcp_planner_init(&c, &t.dom, buf, n, &err));
  assert_int_equal(err, MCP_OK);
  free(buf);
}

/* The derived pool holds a whole cycle's worth of segments, so the
 * default config never reports a full pool. */
static void test_derived_pool(void **st) {
  (void)st;
  TOY_FOR_SEARCHING_ON(kind, t, TOY_HASH, 6) {
    mcp_planner_cfg c;
    mcp_planner_cfg_default(&c, kind);
    mcp_planner *p = toy_planner_new(&c, &t.dom, NULL);
    toy_state s;
    toy_start(&s);
    int a = 0;
    for (int cyc = 0; cyc < 20; cyc++) {
      mcp_cycle_stats cs;
      assert_int_equal(mcp_planner_plan(p, &s, a, NULL, &a, &cs), MCP_OK);
      assert_int_equal(cs.nodes_used + cs.nodes_free, 1 + 6 * 101);
      assert_true(cs.end != MCP_END_POOL_FULL);
      assert_true(cs.sim_seconds <= 30.0);
      assert_true(cs.sim_seconds > 29.0 || cs.end == MCP_END_EXHAUSTED);
    }
    toy_planner_free(p);
  }
}


/* The memory report adds up to the buffer, for every kind. */
static void test_memory_report(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 6);
  size_t stride = (sizeof(toy_state) + 15) / 16 * 16;
  for (int kind = 0; kind < MCP_PLANNER__COUNT; kind++) {
    for (int reroot = 0; reroot <= 1; reroot++) {
      mcp_planner_cfg c;
      mcp_planner_cfg_default(&c, kind);
      c.reroot = reroot;
      mcp_planner_mem m;
      assert_int_equal(mcp_planner_memory(&c, &t.dom, &m), MCP_OK);
      assert_int_equal(m.buffer_bytes, mcp_planner_size(&c, &t.dom));
      int nodes = kind == MCP_PLANNER_BLIND ? 0
                                            : 1 + 6 * 101 * (kind == MCP_PLANNER_UCT && reroot ? 2 : 1);
      assert_int_equal(m.pool_nodes, nodes);
      assert_int_equal(m.arena_bytes, stride * (size_t)nodes);
      assert_true(m.pool_bytes >= m.arena_bytes + sizeof(mcp_node) * (size_t)nodes);
      assert_true(m.own_bytes > 0);
      assert_true(m.pool_bytes + m.own_bytes < m.buffer_bytes);
      /* The planner runs in exactly that many bytes. */
      mcp_planner *p = toy_planner_new(&c, &t.dom, NULL);
      assert_non_null(p);
      int a;
      mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
      assert_int_equal(cs.nodes_used + cs.nodes_free, nodes);
      toy_planner_free(p);
    }
  }
  mcp_planner_cfg c;
  mcp_planner_cfg_default(&c, MCP_PLANNER_MCDS);
  c.budget = -1.0;
  mcp_planner_mem m;
  memset(&m, 0xff, sizeof m);
  assert_int_equal(mcp_planner_memory(&c, &t.dom, &m), MCP_ERR_CONFIG);
  assert_int_equal(m.buffer_bytes, 0);
  assert_int_equal(m.pool_nodes, 0);
  assert_int_equal(mcp_planner_memory(&c, &t.dom, NULL), MCP_ERR_ARG);
  assert_int_equal(mcp_planner_memory(NULL, &t.dom, &m), MCP_ERR_ARG);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pool_blocks),
      cmocka_unit_test(test_budget),
      cmocka_unit_test(test_reward_terms),
      cmocka_unit_test(test_reward_falls_rank_last),
      cmocka_unit_test(test_reward_fall_tau),
      cmocka_unit_test(test_names),
      cmocka_unit_test(test_cfg_default),
      cmocka_unit_test(test_blind),
      cmocka_unit_test(test_bad_config),
      cmocka_unit_test(test_derived_pool),
      cmocka_unit_test(test_memory_report),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
