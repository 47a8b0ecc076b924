/* UCT and MCDS on toy domains whose best plans are known. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "core/work.h"
#include "mcplan/planner.h"
#include "mcplan/reward.h"
#include "planners/uct.h"
#include "support/toy.h"

static int pool_nodes; /* max_nodes for make(); 0 = derived */
static int no_seed;    /* cfg.no_seed for make() */

/* Rollouts per batch for make(); 0 = the default. */
static int batch_size = 0;

static mcp_planner *make(mcp_planner_kind kind, toy *t, double horizon,
                         double budget, uint64_t seed, const mcp_dgen *dgen,
                         int reroot) {
  mcp_planner_cfg cfg = toy_cfg(kind, horizon, budget, seed);
  cfg.max_nodes = pool_nodes;
  cfg.dgen = dgen;
  cfg.reroot = reroot;
  cfg.batch = batch_size;
  cfg.no_seed = no_seed;
  int err = 99;
  mcp_planner *p = toy_planner_new(&cfg, &t->dom, &err);
  assert_non_null(p);
  assert_int_equal(err, MCP_OK);
  return p;
}

static void bandit(toy *t) {
  static const double err[5] = {0.4, 0.3, 0.05, 0.2, 0.35};
  toy_init(t, TOY_BANDIT, 5);
  memcpy(t->err, err, sizeof err);
}

static void chain(toy *t) {
  toy_init(t, TOY_CHAIN, 3);
  t->err[0] = 0.1;
  t->err[1] = 0.0;
  t->err[2] = 0.2;
}

/* Plan-and-assert cases: one cycle of every searching kind on a toy with
 * a known answer; what each asserts is in its row (-1: not asserted).
 *  - the bandit, one step of lookahead: every arm tried once, the best
 *    returned, the tree then exhausted (the prediction and five
 *    segments);
 *  - the bandit, three steps: the best plan repeats the best arm, each of
 *    the 5 + 25 + 125 segments simulated once, plus the prediction: for
 *    the tree searches only (sampling is a local search around its
 *    nominal plan, which one cycle need not carry to the optimum: it
 *    returns arm 1 here);
 *  - the chain's trap, five seeds: only 1,2,0 survives step 3 and those
 *    actions look worst; MCDS reports its single best plan, which
 *    survives the horizon and then repeats the best action (5 long). */
typedef struct search_case {
  const char *name;
  void (*domain)(toy *t);
  double horizon, budget;
  uint64_t seed_lo, seed_hi;
  int exec, action, end, rollouts, best_len;
  int min_len;   /* best_len >= this (the chain: at least the trap) */
  int plan[3];   /* the plan's first actions (best_len of them, at most 3) */
  double sim;    /* sim_seconds, -1 = any */
  int tree_only; /* the case is for the tree kinds (uct, mcds) only */
  int mcds_len;  /* MCDS's best_len (-1 = as best_len) */
} search_case;

static const search_case search_cases[] = {
    {"bandit, one step", bandit, 0.3, 30.0, 3, 3, 0, 2, MCP_END_EXHAUSTED, 5, 1, 1, {2}, 6 * 0.3, 0, -1},
    {"bandit, three steps", bandit, 0.9, 60.0, 5, 5, 4, 2, MCP_END_EXHAUSTED, -1, 3, 3, {2, 2, 2}, 156 * 0.3, 1, -1},
    {"chain trap", chain, 1.5, 90.0, 1, 5, 0, 1, -1, -1, -1, 3, {1, 2, 0}, -1, 0, 5},
};

static void test_searches_find_the_known_answer(void **st) {
  (void)st;
  for (size_t c = 0; c < sizeof search_cases / sizeof search_cases[0]; c++) {
    const search_case *x = &search_cases[c];
    TOY_FOR_SEARCHING(kind) {
      int tree = kind == MCP_PLANNER_UCT || kind == MCP_PLANNER_MCDS;
      if (x->tree_only && !tree) continue;
      for (uint64_t seed = x->seed_lo; seed <= x->seed_hi; seed++) {
        toy t;
        x->domain(&t);
        mcp_planner *p = make(kind, &t, x->horizon, x->budget, seed, NULL, 0);
        toy_state s;
        toy_start(&s);
        int a = -1;
        mcp_cycle_stats cs;
        print_message("%s, %s, seed %d\n", x->name, mcp_planner_name(kind), (int)seed);
        assert_int_equal(mcp_planner_plan(p, &s, x->exec, NULL, &a, &cs), MCP_OK);
        assert_int_equal(a, x->action);
        if (x->end >= 0) assert_int_equal(cs.end, x->end);
        if (x->rollouts >= 0) assert_int_equal(cs.rollouts, x->rollouts);
        int len = kind == MCP_PLANNER_MCDS && x->mcds_len >= 0 ? x->mcds_len : x->best_len;
        if (len >= 0) assert_int_equal(cs.best_len, len);
        assert_true(cs.best_len >= x->min_len);
        for (int i = 0; i < x->min_len; i++) assert_int_equal(cs.best_plan[i], x->plan[i]);
        if (x->sim >= 0) assert_true(fabs(cs.sim_seconds - x->sim) < 1e-9);
        if (kind == MCP_PLANNER_MCDS && c == 2) assert_true(cs.best_reward > 0.0);
        toy_planner_free(p);
      }
    }
  }
}

/* Closed loop: the planner's choices keep the world up; blind falls. */
static void test_chain_episode(void **st) {
  (void)st;
  for (int kind = 0; kind < MCP_PLANNER__COUNT; kind++) {
    toy t;
    chain(&t);
    mcp_planner *p = make(kind, &t, 1.5, 90.0, 9, NULL, 0);
    toy_state s;
    toy_start(&s);
    int exec = 0;
    for (int cyc = 0; cyc < 8; cyc++) {
      int a = toy_plan(p, &s, exec, NULL);
      mcp_features f = {0};
      t.dom.advance(t.dom.ctx, &s, exec, t.dom.cycle, &f);
      exec = a;
    }
    assert_int_equal(s.fallen, kind == MCP_PLANNER_BLIND);
    toy_planner_free(p);
  }
}

/* A generator that checks what it is shown, then defers to the uniform
 * one, or ends the search when switched off. */
typedef struct probe {
  int on;
  int calls;
  int bad_pick;
} probe;

static int probe_pick(void *user, const mcp_planner *p, mcp_rng *rng, int *node,
                      int *action) {
  probe *pr = user;
  pr->calls++;
  if (!pr->on) return 1;
  if (pr->bad_pick) {
    *node = 100000;
    *action = 0;
    return 0;
  }
  for (int d = 0; d < mcp_dgen_depths(p); d++) {
    for (int i = 0; i < mcp_dgen_open_count(p, d); i++) {
      int id = mcp_dgen_open_node(p, d, i), depth = -1, parent = -2, act = -2;
      assert_int_equal(mcp_dgen_node(p, id, &act, &parent, &depth, NULL), MCP_OK);
      assert_int_equal(depth, d);
      assert_true(d == 0 ? parent == -1 && act == -1 : parent >= 0 && act >= 0);
      int acts[MCP_MAX_ACTIONS];
      assert_true(mcp_dgen_untried(p, id, acts) > 0);
    }
  }
  assert_int_equal(mcp_dgen_open_node(p, 0, 99), -1);
  assert_int_equal(mcp_dgen_node(p, -5, NULL, NULL, NULL, NULL), MCP_ERR_ARG);
  return mcp_dgen_uniform.pick(mcp_dgen_uniform.user, p, rng, node, action);
}

/* The chain's first MCDS cycle with the probe generator, one rollout a
 * batch (a batch asks the generator again after it ran); then the state is
 * advanced a cycle and the generator switched off, so the second cycle runs
 * only its first rollout. */
typedef struct seeded {
  toy t;
  probe pr;
  mcp_dgen dg;
  mcp_planner *p;
  toy_state s;
  int a;
  int plan[MCP_MAX_PLAN];
} seeded;

static void seeded_first_cycle(seeded *x, int without_seed) {
  chain(&x->t);
  x->pr = (probe){1, 0, 0};
  x->dg = (mcp_dgen){"probe", probe_pick, &x->pr};
  batch_size = 1;
  no_seed = without_seed;
  x->p = make(MCP_PLANNER_MCDS, &x->t, 1.5, 90.0, 2, &x->dg, 0);
  batch_size = 0;
  no_seed = 0;
  toy_start(&x->s);
  x->a = -1;
  mcp_cycle_stats cs;
  assert_int_equal(mcp_planner_plan(x->p, &x->s, 0, NULL, &x->a, &cs), MCP_OK);
  assert_true(x->pr.calls > 10);
  /* the first cycle has no seed either way */
  assert_int_equal(x->a, 1);
  memcpy(x->plan, cs.best_plan, sizeof x->plan);
  mcp_features f = {0};
  x->t.dom.advance(x->t.dom.ctx, &x->s, 0, x->t.dom.cycle, &f);
  x->pr.on = 0;
  x->pr.calls = 0;
}

/* One cycle from `s` executing `exec` has a single rollout, the rollout
 * policy's (repeat `exec`), and chooses `exec`; then frees the planner. */
static void check_one_repeat(mcp_planner *p, const toy_state *s, int exec) {
  int a = exec;
  mcp_cycle_stats cs;
  assert_int_equal(mcp_planner_plan(p, s, exec, NULL, &a, &cs), MCP_OK);
  assert_int_equal(cs.rollouts, 1);
  for (int i = 0; i < cs.best_len; i++) assert_int_equal(cs.best_plan[i], exec);
  assert_int_equal(a, exec);
  toy_planner_free(p);
}

/* The next cycle's first rollout follows the seed (the rest of the last
 * best plan) and appends one rollout-policy action; a seed made for
 * another executing action is dropped. */
static void test_mcds_seed(void **st) {
  (void)st;
  seeded x;
  seeded_first_cycle(&x, 0);
  toy_state s1 = x.s;
  int a = x.a;
  mcp_cycle_stats cs;
  assert_int_equal(mcp_planner_plan(x.p, &x.s, a, NULL, &a, &cs), MCP_OK);
  assert_int_equal(x.pr.calls, 1);
  assert_int_equal(cs.rollouts, 1);
  assert_int_equal(cs.end, MCP_END_EXHAUSTED);
  assert_int_equal(cs.best_len, 5);
  for (int i = 0; i < 4; i++) assert_int_equal(cs.best_plan[i], x.plan[i + 1]);
  assert_int_equal(cs.best_plan[4], x.plan[4]);
  assert_int_equal(a, 2);
  assert_true(cs.best_reward > 0.0);

  /* Executing something else than the seed assumed: repeat that instead. */
  check_one_repeat(x.p, &s1, 0);
}

/* The ablation: with no_seed the second cycle's first rollout is the
 * rollout policy (repeat the executing action), not last cycle's plan. */
static void test_mcds_no_seed(void **st) {
  (void)st;
  seeded x;
  seeded_first_cycle(&x, 1);
  check_one_repeat(x.p, &x.s, x.a);
}

/* A seed that falls from the new prediction is only a bad first plan: the
 * planner still searches and returns an action. */
static void test_mcds_seed_that_falls(void **st) {
  (void)st;
  toy t;
  chain(&t);
  mcp_planner *p = make(MCP_PLANNER_MCDS, &t, 1.5, 9.0, 4, NULL, 0);
  toy_state s; /* the start, moved on below */
  toy_start(&s);
  int a = -1;
  mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
  /* The world missed the key at step 1: everything now falls at step 3. */
  s.k = 1;
  s.t = 0.3;
  s.bad = 1;
  assert_int_equal(mcp_planner_plan(p, &s, a, NULL, &a, &cs), MCP_OK);
  assert_in_range(a, 0, 2);
  assert_true(cs.rollouts > 1);
  assert_true(cs.best_reward < -50.0);
  assert_true(cs.best_len >= 1);
  toy_planner_free(p);
}

static void test_mcds_bad_generator_ends_search(void **st) {
  (void)st;
  toy t;
  chain(&t);
  probe pr = {1, 0, 1};
  mcp_dgen dg = {"bad", probe_pick, &pr};
  mcp_planner *p = make(MCP_PLANNER_MCDS, &t, 1.5, 30.0, 4, &dg, 0);
  int a = -1;
  mcp_cycle_stats cs = toy_plan_start(p, 2, &a);
  assert_int_equal(cs.end, MCP_END_EXHAUSTED);
  assert_int_equal(cs.rollouts, 1);
  assert_int_equal(a, 2);
  toy_planner_free(p);
}

/* Records the depth of every uniform pick. */
static int depth_hist[MCP_MAX_PLAN];
static int hist_pick(void *user, const mcp_planner *p, mcp_rng *rng, int *node,
                     int *action) {
  (void)user;
  int rc = mcp_dgen_uniform.pick(NULL, p, rng, node, action);
  int depth = -1;
  if (rc == 0 && mcp_dgen_node(p, *node, NULL, NULL, &depth, NULL) == MCP_OK)
    depth_hist[depth]++;
  return rc;
}

/* The paper's generator: depth first, uniformly, whatever the number of
 * nodes at each depth (here 1 at depth 0, hundreds deeper). */
static void test_mcds_uniform_depths(void **st) {
  (void)st;
  memset(depth_hist, 0, sizeof depth_hist);
  toy t;
  toy_init(&t, TOY_BANDIT, 8);
  mcp_dgen dg = {"hist", hist_pick, NULL};
  /* 30.1 s: a hundred segments and a crumb that pays for none. */
  mcp_planner *p = make(MCP_PLANNER_MCDS, &t, 1.5, 30.1, 8, &dg, 0);
  toy_state s;
  toy_start(&s);
  int a = 0, picks = 0;
  for (int cyc = 0; cyc < 200; cyc++) {
    mcp_cycle_stats cs;
    a = toy_plan_counted(p, &t, &s, a, &cs);
    assert_int_equal(cs.end, MCP_END_BUDGET);
    /* The budget as the domain ran it: what the planner reports, and no
     * more than the budget's whole segments. */
    assert_true(fabs(t.simulated - cs.sim_seconds) < 1e-9);
    assert_true(fabs(t.simulated - 30.0) < 1e-9);
  }
  for (int d = 0; d < 5; d++) picks += depth_hist[d];
  for (int d = 5; d < MCP_MAX_PLAN; d++) assert_int_equal(depth_hist[d], 0);
  for (int d = 0; d < 5; d++)
    assert_true(fabs((double)depth_hist[d] / picks - 0.2) < 0.03);
  toy_planner_free(p);
}

/* Re-rooting keeps the chosen subtree: the next cycle re-simulates less
 * and reaches the same answer. */
static void test_uct_reroot(void **st) {
  (void)st;
  double sim[3];
  int act[3];
  for (int run = 0; run < 3; run++) {
    toy t;
    chain(&t);
    /* Run 2: a pool with room for one cycle (668 segments of 0.3 s) and
     * little more, so keeping the subtree is declined. */
    pool_nodes = run == 2 ? 1 + 3 * 668 + 3 * 5 : 0;
    mcp_planner *p = make(MCP_PLANNER_UCT, &t, 1.5, 200.0, 6, NULL, run >= 1);
    pool_nodes = 0;
    toy_state s; /* the start, moved on below */
    toy_start(&s);
    int a = -1;
    mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
    assert_int_equal(cs.end, MCP_END_EXHAUSTED);
    assert_int_equal(a, 1);
    mcp_features f = {0};
    t.dom.advance(t.dom.ctx, &s, 0, t.dom.cycle, &f);
    assert_int_equal(mcp_planner_plan(p, &s, a, NULL, &a, &cs), MCP_OK);
    assert_int_equal(cs.end, MCP_END_EXHAUSTED);
    sim[run] = cs.sim_seconds;
    act[run] = a;
    toy_planner_free(p);
  }
  for (int run = 0; run < 3; run++) assert_int_equal(act[run], 2);
  assert_true(fabs(sim[2] - 15.6) < 1e-9);
  /* 52 segments fresh (15.6 s), 28 with the kept subtree. */
  assert_true(fabs(sim[0] - 15.6) < 1e-9);
  assert_true(fabs(sim[1] - 8.4) < 1e-9);
}


/* UCB1 on a tree laid by hand: the root's three children were all tried
 * (visits n, summed values v), each still has untried actions, and the
 * root has N visits. UCB1 is mean + 2 Cp sqrt(ln N / n), with a batch's
 * virtual visits counted in N and n but not in the mean:
 *
 *   child  n   v    mean   Cp=0.5 (N=17)        Cp=0.1 (N=17)
 *   c0     10  6.0  0.6    0.6+0.5323 = 1.1323  0.6+0.1065 = 0.7065
 *   c1     2   0.8  0.4    0.4+1.1902 = 1.5902  0.4+0.2380 = 0.6380
 *   c2     5   3.5  0.7    0.7+0.7528 = 1.4528  0.7+0.1506 = 0.8506
 *
 * so Cp 0.5 explores c1 (the greedy choice is c2, the most visited c0)
 * and Cp 0.1 takes c2. With Cp 0.5 and three virtual visits through c1
 * (N = 20, n1 = 5): c0 1.1473, c1 0.4+0.7740 = 1.1740, c2 1.4740: c2. A
 * random choice passes all three with odds 1 in 27; a greedy or a
 * most-visited one fails. The rollout starts at the chosen child, whose
 * untried action it takes, and the pick adds a virtual visit to its path. */
static void lay_ucb_tree(mcp_planner *p, int root_vv, int c1_vv) {
  static const int visits[3] = {10, 2, 5};
  static const double value[3] = {6.0, 0.8, 3.5};
  mcp_tree_root(p, 0);
  mcp_node *root = &p->pool.node[0];
  int first = mcp_pool_block(&p->pool, 0);
  assert_int_equal(first, 1);
  root->visits = 17;
  root->vvisits = root_vv;
  root->tried = 3;
  for (int a = 0; a < 3; a++) {
    mcp_node *c = &p->pool.node[first + a];
    c->flags = MCP_NODE_SIM;
    c->visits = visits[a];
    c->value = value[a];
    c->tried = 1;
  }
  p->pool.node[first + 1].vvisits = c1_vv;
}

static void test_uct_ucb1_by_hand(void **st) {
  (void)st;
  const double cps[3] = {0.5, 0.1, 0.5};
  const int vv[3] = {0, 0, 3};
  const int want[3] = {2, 3, 3}; /* slots: c0 = 1, c1 = 2, c2 = 3 */
  for (int i = 0; i < 3; i++) {
    toy t;
    toy_init(&t, TOY_BANDIT, 3);
    mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_UCT, 1.5, 30.0, 1);
    cfg.cp = cps[i];
    mcp_planner *p = toy_planner_new(&cfg, &t.dom, NULL);
    assert_non_null(p);
    lay_ucb_tree(p, vv[i], vv[i]);
    mcp_job j;
    memset(&j, 0, sizeof j);
    assert_int_equal(mcp_uct_select(p, &j), 0);
    assert_int_equal(j.start, want[i]);
    assert_int_equal(j.n_want, 4);
    assert_int_equal(p->pool.node[want[i]].tried, 2);
    assert_int_equal(p->pool.node[want[i]].vvisits, 1 + (want[i] == 2 ? vv[i] : 0));
    assert_int_equal(p->pool.node[0].vvisits, vv[i] + 1);
    for (int k = 1; k < j.n_want; k++) assert_int_equal(j.acts[k], j.acts[0]);
    toy_planner_free(p);
  }
}

/* MCDS, not a UCT under its name. The chain's first cycle (best plan
 * 1,2,0,1,1), the world one cycle on, then a second cycle executing 1:
 * from its root (step 2) only plans starting 2,0 survive.
 * (1) The incumbent is kept through a cycle where search runs: with a
 * budget of two rollouts or so, the first is last cycle's plan (2,0,1,1
 * and one more 1), which survives; a UCT has no such plan and its
 * rollouts repeat one action, so all it can find from there falls.
 * (2) Ties keep the earlier plan: with every tail action free of error,
 * all surviving plans score the same (exactly: the tails add zeros) and
 * MCDS keeps the seed's tail 1,1,1 through a full search, where a UCT
 * reports the lowest-index child on ties (0,0,0). */
static void test_mcds_keeps_incumbent(void **st) {
  (void)st;
  const int first[5] = {1, 2, 0, 1, 1}, want[5] = {2, 0, 1, 1, 1};
  for (int run = 0; run < 2; run++) {
    toy t;
    chain(&t);
    mcp_planner *p = make(MCP_PLANNER_MCDS, &t, 1.5, 90.0, 2, NULL, 0);
    toy_state s; /* the start, moved on below */
    toy_start(&s);
    int a;
    mcp_cycle_stats cs = toy_plan_start(p, 0, &a);
    assert_int_equal(cs.best_len, 5);
    assert_memory_equal(cs.best_plan, first, sizeof first);
    mcp_features f = {0};
    t.dom.advance(t.dom.ctx, &s, 0, t.dom.cycle, &f);
    if (run == 0) {
      /* The prediction and ten segments, and 0.2 s that pays for none;
       * the pool stays as laid. */
      p->cfg.budget = 0.3 * 11 + 0.2;
    } else {
      for (int i = 0; i < 3; i++) t.err[i] = 0.0;
    }
    a = toy_plan_counted(p, &t, &s, a, &cs);
    assert_true(fabs(t.simulated - cs.sim_seconds) < 1e-9);
    if (run == 0) assert_true(fabs(t.simulated - 0.3 * 11) < 1e-9);
    assert_int_equal(a, 2);
    assert_int_equal(cs.best_len, 5);
    assert_memory_equal(cs.best_plan, want, sizeof want);
    assert_true(cs.best_reward > 0.0);
    assert_false(cs.best_cut);
    assert_true(cs.rollouts >= (run == 0 ? 2 : 20));
    toy_planner_free(p);
  }
}

/* Records each pick and where the toy's log of advanced actions stood. */
typedef struct pick_log {
  toy *t;
  int n;
  int node[512], action[512], at[512];
} pick_log;

static int log_pick(void *user, const mcp_planner *p, mcp_rng *rng, int *node,
                    int *action) {
  pick_log *l = user;
  int rc = mcp_dgen_uniform.pick(NULL, p, rng, node, action);
  if (rc == 0 && l->n < 512) {
    l->node[l->n] = *node;
    l->action[l->n] = *action;
    l->at[l->n] = l->t->n_log;
    l->n++;
  }
  return rc;
}

/* (3) A rollout after a discrepancy repeats the discrepancy's action to
 * the horizon (or a fall): one rollout a batch, so the segments advanced
 * between two picks are the earlier pick's rollout. */
static void test_mcds_rollouts_repeat_discrepancy(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 5);
  static int log[8192];
  t.log = log;
  t.log_cap = 8192;
  pick_log pl = {&t, 0, {0}, {0}, {0}};
  mcp_dgen dg = {"log", log_pick, &pl};
  batch_size = 1;
  mcp_planner *p = make(MCP_PLANNER_MCDS, &t, 1.8, 30.0, 11, &dg, 0);
  batch_size = 0;
  toy_state s;
  toy_start(&s);
  int a = 0, checked = 0;
  for (int cyc = 0; cyc < 5; cyc++) {
    pl.n = 0;
    t.n_log = 0;
    mcp_cycle_stats cs;
    assert_int_equal(mcp_planner_plan(p, &s, a, NULL, &a, &cs), MCP_OK);
    assert_true(pl.n > 10);
    for (int i = 0; i < pl.n; i++) {
      int end = i + 1 < pl.n ? pl.at[i + 1] : t.n_log, depth = -1;
      assert_int_equal(mcp_dgen_node(p, pl.node[i], NULL, NULL, &depth, NULL), MCP_OK);
      /* Only the cycle's last pick can go unsimulated (the budget). */
      if (i + 1 < pl.n) assert_true(end > pl.at[i]);
      assert_true(end - pl.at[i] <= 6 - depth);
      for (int k = pl.at[i]; k < end; k++) assert_int_equal(log[k], pl.action[i]);
      checked += end - pl.at[i];
    }
    toy_world_step(&t, &s, a);
  }
  assert_true(checked > 100);
  toy_planner_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_searches_find_the_known_answer),
      cmocka_unit_test(test_chain_episode),
      cmocka_unit_test(test_mcds_seed),
      cmocka_unit_test(test_mcds_no_seed),
      cmocka_unit_test(test_mcds_seed_that_falls),
      cmocka_unit_test(test_mcds_bad_generator_ends_search),
      cmocka_unit_test(test_mcds_uniform_depths),
      cmocka_unit_test(test_uct_reroot),
      cmocka_unit_test(test_uct_ucb1_by_hand),
      cmocka_unit_test(test_mcds_keeps_incumbent),
      cmocka_unit_test(test_mcds_rollouts_repeat_discrepancy),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
