/* Parallel rollouts: the same seed and batch give the same actions and
 * stats for any thread count (toy domains and biped2d), nothing allocates
 * per cycle with threads, thread configs are checked, and a budget
 * smaller than the horizon still avoids a known fall (cut plans). */
#include <math.h>
#include <setjmp.h>
#include <stdatomic.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/alloc.h"
#include "support/toy.h"

enum { MAX_T = TOY_MT };

/* Planners with 1, 2 and 3 threads in lockstep on the hash world, for
 * both planners, several batch sizes, with and without re-rooting. */
static void test_toy_threads_lockstep(void **st) {
  (void)st;
  const int batches[] = {1, 2, 4, 7};
  TOY_FOR_SEARCHING(kind) {
    for (size_t b = 0; b < sizeof batches / sizeof *batches; b++) {
      for (int reroot = 0; reroot <= (kind == MCP_PLANNER_UCT); reroot++) {
        mcp_planner_cfg cfg = toy_cfg((mcp_planner_kind)kind, 1.8, 6.1, 1234);
        cfg.reroot = reroot;
        cfg.batch = batches[b];
        long rollouts;
        assert_int_equal(toy_mt_lockstep(&cfg, TOY_HASH, 6, 99, 120, &rollouts), 0);
        assert_true(rollouts > 120);
      }
    }
  }
}

/* A cycle's thread figures are consistent: the batch model's span lies
 * between the work spread evenly and all of it on one thread (and is all
 * of it on one thread), the busiest thread's CPU is no more than all the
 * threads' and no less than an even share. */
static void check_thread_stats(const mcp_cycle_stats *c, int threads) {
  assert_true(c->batches >= 0);
  assert_true(c->span_seconds <= c->sim_seconds + 1e-9);
  assert_true(c->span_seconds >= c->sim_seconds / threads - 1e-9);
  if (threads == 1) assert_true(fabs(c->span_seconds - c->sim_seconds) < 1e-9);
  assert_true(c->cpu_seconds >= 0.0);
  assert_true(c->span_cpu_seconds <= c->cpu_seconds + 1e-9);
  assert_true(c->span_cpu_seconds >= c->cpu_seconds / threads - 1e-9);
}

/* Random configurations: two and three threads match one thread, and
 * the budget holds. */
static void test_random_threads(void **st) {
  (void)st;
  double sim_all = 0.0, span3 = 0.0;
  mcp_rng r;
  mcp_rng_seed(&r, 77);
  for (int trial = 0; trial < 60; trial++) {
    int n = 1 + (int)mcp_rng_below(&r, 7);
    uint64_t salt = mcp_rng_next(&r);
    mcp_planner_cfg cfg = toy_cfg((mcp_planner_kind)(1 + mcp_rng_below(&r, 2)), 0.3 * (1 + (int)mcp_rng_below(&r, 8)), mcp_rng_range(&r, 0.3, 10.0), 1);
    cfg.batch = 1 + (int)mcp_rng_below(&r, 8);
    cfg.reroot = (int)mcp_rng_below(&r, 2);
    cfg.seed = mcp_rng_next(&r);
    if (mcp_rng_below(&r, 3) == 0) cfg.max_nodes = 1 + n + (int)mcp_rng_below(&r, 60);
    toy_mt m[MAX_T];
    mcp_planner *p[MAX_T];
    for (int t = 0; t < MAX_T; t++) {
      toy_mt_init(&m[t], TOY_HASH, n, salt);
      cfg.threads = t + 1;
      p[t] = toy_planner_make(&cfg, &m[t].main.dom);
    }
    toy w;
    toy_state s;
    toy_world_start(&w, &s, TOY_HASH, n, salt);
    int exec = 0;
    for (int cyc = 0; cyc < 15; cyc++) {
      int a[MAX_T];
      mcp_cycle_stats cs[MAX_T];
      for (int t = 0; t < MAX_T; t++) {
        m[t].main.simulated = 0;
        for (int i = 0; i < MAX_T - 1; i++) m[t].extra[i].simulated = 0;
        assert_int_equal(mcp_planner_plan(p[t], &s, exec, NULL, &a[t], &cs[t]), MCP_OK);
        double sim = m[t].main.simulated;
        for (int i = 0; i < MAX_T - 1; i++) sim += m[t].extra[i].simulated;
        assert_true(sim <= cfg.budget + 1e-12);
        assert_true(cs[t].sim_seconds <= cfg.budget);
        assert_true(fabs(cs[t].sim_seconds - sim) < 1e-9);
        assert_in_range(a[t], 0, n - 1);
        if (cs[t].best_len > 0) assert_int_equal(cs[t].best_plan[0], a[t]);
        check_thread_stats(&cs[t], t + 1);
      }
      for (int t = 1; t < MAX_T; t++) {
        assert_int_equal(a[t], a[0]);
        assert_true(toy_stats_equal(&cs[t], &cs[0]));
        /* The batches do not depend on the threads; only who runs them. */
        assert_int_equal(cs[t].batches, cs[0].batches);
      }
      sim_all += cs[0].sim_seconds;
      span3 += cs[MAX_T - 1].span_seconds;
      toy_world_step(&w, &s, exec);
      exec = a[0];
    }
    for (int t = 0; t < MAX_T; t++) toy_planner_free(p[t]);
  }
  /* Batches of several rollouts do spread over three threads. */
  assert_true(span3 < 0.8 * sim_all);
}

/* biped2d on gaps at the paper's defaults: its context is shared by the
 * threads (read-only); 1, 2 and 3 threads plan the same. */
static void test_biped2d_threads_lockstep(void **st) {
  (void)st;
  mcp_world *w = toy_world_open("biped2d", "gaps", 3, MAX_T);
  TOY_FOR_SEARCHING(kind) {
    mcp_planner_cfg cfg;
    mcp_planner_cfg_default(&cfg, (mcp_planner_kind)kind);
    cfg.seed = 5;
    assert_int_equal(toy_world_threads_alike(&cfg, w, MAX_T, 12, 1), 0);
  }
  mcp_world_free(w);
}

/* Cassie: every thread has its own mjData; 1 and 2 threads plan the same
 * (a small budget keeps the test quick). */
static void test_cassie_threads_lockstep(void **st) {
  (void)st;
  mcp_world *w = toy_world_open("cassie", "course", 1, 2);
  assert_int_equal(mcp_world_domain(w)->n_worker_ctx, 1);
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 1.5, 4.5, 1);
  assert_int_equal(toy_world_threads_alike(&cfg, w, 2, 3, 0), 0);
  mcp_world_free(w);
}


/* Every worker runs rollouts. In the first cycle each context's first
 * rollout segment waits (up to 10 s) until every context has reached its
 * own (the caller's skips its prediction), so a batch of at least as many
 * rollouts as threads must reach all of them; then every context,
 * workers included, has advanced states, and the plans still match one
 * thread's. A planner that ran everything on the caller's thread would
 * leave the meeting one short and the workers' counts at zero. */
static void test_every_worker_advances(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(kind) {
    for (int threads = 2; threads <= MAX_T; threads++) {
      toy_mt m, one;
      toy_mt_init(&m, TOY_HASH, 6, 5);
      toy_mt_init(&one, TOY_HASH, 6, 5);
      toy_meet meet = {threads, 0};
      /* Sampling's batches wait on the plan they branch from (the nominal
       * runs alone first), so no batch need reach every thread at once:
       * no meeting for it (without one, which threads run is up to the
       * scheduler), only the plans matching one thread's. */
      int meets = kind != MCP_PLANNER_SAMPLING;
      m.main.meet = meets ? &meet : NULL;
      m.main.meet_skip = 1;
      for (int i = 0; i < threads - 1; i++) m.extra[i].meet = meets ? &meet : NULL;
      mcp_planner_cfg cfg = toy_cfg((mcp_planner_kind)kind, 1.8, 9.0, 1);
      cfg.batch = 4;
      cfg.threads = threads;
      mcp_planner *p = toy_planner_make(&cfg, &m.main.dom);
      cfg.threads = 1;
      mcp_planner *q = toy_planner_make(&cfg, &one.main.dom);
      toy w;
      toy_state s;
      toy_world_start(&w, &s, TOY_HASH, 6, 5);
      int exec = 0;
      for (int cyc = 0; cyc < 10; cyc++) {
        mcp_cycle_stats cs, cq;
        int a = toy_plan(p, &s, exec, &cs);
        assert_int_equal(toy_plan(q, &s, exec, &cq), a);
        assert_true(toy_stats_equal(&cs, &cq));
        if (cyc == 0 && meets) assert_int_equal(atomic_load(&meet.arrived), threads);
        toy_world_step(&w, &s, exec);
        exec = a;
      }
      assert_true(m.main.advances > 10);
      for (int i = 0; i < threads - 1; i++) {
        assert_int_equal(m.extra[i].met, meets);
        if (meets) assert_true(m.extra[i].advances > 0);
      }
      for (int i = threads - 1; i < MAX_T - 1; i++) assert_int_equal(m.extra[i].advances, 0);
      toy_planner_free(p);
      toy_planner_free(q);
    }
  }
}

static void test_no_allocation_threads(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(kind) {
    toy_mt m;
    toy_mt_init(&m, TOY_HASH, 6, 12345);
    mcp_planner_cfg cfg;
    mcp_planner_cfg_default(&cfg, (mcp_planner_kind)kind);
    cfg.threads = MAX_T;
    mcp_planner *p = toy_planner_make(&cfg, &m.main.dom);
    toy_walk_noalloc(p, TOY_HASH, 6, 100);
    toy_planner_free(p);
  }
}

static void test_thread_config(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_HASH, 4);
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_MCDS);
  int err = 0;
  /* The plain toy has one context and does not share it. */
  cfg.threads = 2;
  assert_null(toy_planner_new(&cfg, &t.dom, &err));
  assert_int_equal(err, MCP_ERR_CONFIG);
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  t.dom.ctx_shared = 1;
  mcp_planner *p = toy_planner_new(&cfg, &t.dom, &err);
  assert_non_null(p);
  toy_planner_free(p);
  cfg.threads = MCP_MAX_THREADS + 1;
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  cfg.threads = -1;
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  cfg.threads = 1;
  cfg.batch = MCP_MAX_BATCH + 1;
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  cfg.batch = -2;
  assert_int_equal(mcp_planner_size(&cfg, &t.dom), 0);
  /* Zero reads as the default. */
  cfg.batch = 0;
  cfg.threads = 0;
  assert_true(mcp_planner_size(&cfg, &t.dom) > 0);
  /* The blind planner runs no rollouts: threads do not matter to it. */
  t.dom.ctx_shared = 0;
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_BLIND);
  cfg.threads = 4;
  p = toy_planner_new(&cfg, &t.dom, &err);
  assert_non_null(p);
  toy_planner_free(p);
  mcp_planner_stop(NULL);
}

/* --threads and --batch, shared by every program. */
static void test_thread_flags(void **st) {
  (void)st;
  char *argv[] = {"x", "--threads", "3", "--batch", "2", "--threads", "0", "--batch", "65"};
  mcp_opts o;
  mcp_opts_default(&o);
  assert_int_equal(o.planner.threads, 1);
  assert_int_equal(o.planner.batch, MCP_DEFAULT_BATCH);
  char err[128];
  int i = 1;
  assert_int_equal(mcp_opts_parse_one(&o, 9, argv, &i, err, sizeof err), 1);
  i++;
  assert_int_equal(mcp_opts_parse_one(&o, 9, argv, &i, err, sizeof err), 1);
  assert_int_equal(o.planner.threads, 3);
  assert_int_equal(o.planner.batch, 2);
  i++;
  assert_int_equal(mcp_opts_parse_one(&o, 9, argv, &i, err, sizeof err), MCP_ERR_ARG);
  i++;
  assert_int_equal(mcp_opts_parse_one(&o, 9, argv, &i, err, sizeof err), MCP_ERR_ARG);
  assert_int_equal(o.planner.threads, 3);
  assert_int_equal(o.planner.batch, 2);
}

/* A chain one step from its end: from the root, action 0 lives and the
 * others fall at the end of their first segment. The budget (1.5 s: the
 * prediction and four segments) is below the 3 s horizon, so no rollout
 * of action 0 completes; the falls are complete but short. The cut plan
 * that lives longest wins. */
static void test_small_budget_avoids_fall(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(kind) {
    for (int batch = 1; batch <= 4; batch += 3) {
      for (uint64_t seed = 1; seed <= 8; seed++) {
        toy t;
        toy_init(&t, TOY_CHAIN, 3);
        mcp_planner_cfg cfg = toy_cfg((mcp_planner_kind)kind, 3.0, 1.5, seed);
        cfg.batch = batch;
        mcp_planner *p = toy_planner_make(&cfg, &t.dom);
        toy_state s;
        toy_start(&s);
        s.k = 2; /* the prediction runs step 2: executing its key keeps it */
        int a = -1;
        mcp_cycle_stats cs;
        assert_int_equal(mcp_planner_plan(p, &s, t.key[1], NULL, &a, &cs), MCP_OK);
        assert_int_equal(a, t.key[2]);
        assert_true(cs.best_cut);
        assert_true(cs.best_len >= 1 && cs.best_len < 10);
        assert_int_equal(cs.best_plan[0], a);
        assert_true(cs.best_reward > 0.0);
        assert_true(cs.sim_seconds <= 1.5);
        assert_int_equal(cs.end, MCP_END_BUDGET);
        toy_planner_free(p);
      }
    }
  }
}

/* With room for complete plans, a complete surviving plan beats every cut
 * one, and no cut plan is reported. */
static void test_complete_plans_first(void **st) {
  (void)st;
  TOY_FOR_SEARCHING_ON(kind, t, TOY_CHAIN, 3) {
    mcp_planner_cfg cfg = toy_cfg((mcp_planner_kind)kind, 1.5, 7.0, 1);
    mcp_planner *p = toy_planner_make(&cfg, &t.dom);
    toy_state s;
    toy_start(&s);
    s.k = 2;
    int a = -1;
    mcp_cycle_stats cs;
    assert_int_equal(mcp_planner_plan(p, &s, t.key[1], NULL, &a, &cs), MCP_OK);
    assert_int_equal(a, t.key[2]);
    assert_false(cs.best_cut);
    assert_true(cs.rollouts >= 1);
    assert_int_equal(cs.best_len, 5);
    toy_planner_free(p);
  }
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_toy_threads_lockstep),
      cmocka_unit_test(test_random_threads),
      cmocka_unit_test(test_biped2d_threads_lockstep),
      cmocka_unit_test(test_cassie_threads_lockstep),
      cmocka_unit_test(test_every_worker_advances),
      cmocka_unit_test(test_no_allocation_threads),
      cmocka_unit_test(test_thread_config),
      cmocka_unit_test(test_thread_flags),
      cmocka_unit_test(test_small_budget_avoids_fall),
      cmocka_unit_test(test_complete_plans_first),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
