/* The hand-over (mcp_episode_cfg.hand_to / hand_cycle, mcplan-run
 * --hand-over): handed over at cycle 0 the run is the second planner's run
 * from the start, bit for bit (every cycle's action, statistics and body
 * position, and the result); handed over past the last cycle it is the
 * first planner's; handed over midway it is the first planner's run up to
 * the cycle and, from there, what stepping the episode by hand with the
 * second planner (reset at the cycle) gives; on biped2d, through a view,
 * and on a short Cassie weave run; nothing allocated in the cycles; a
 * negative cycle refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/alloc.h"
#include "support/toy.h"

/* A run's cycles: toy_record (tests/support/toy.h). */
enum { MAX_CYC = TOY_MAX_CYC };

typedef struct run {
  mcp_episode_result res;
  toy_record rec;
  size_t allocs;
} run;

/* How an episode is run. */
enum { BY_CFG, /* the hand-over through mcp_episode_cfg */
       BY_HAND /* stepped by hand: source p1 up to the cycle, then p2 reset */ };

/* An episode of `seconds` on `domain` `terrain` seed `tseed`, planned by a
 * planner of kind `first` with config `pc`, handed over at cycle `hand`
 * (-1: none) to one of kind `to` (the same config otherwise), on the world
 * or through a view with a map error of `terrain_error`. On the world it
 * is stepped with the caller's wall-time buffer, so the allocations
 * counted are the cycles' own. */
static void episode(run *out, const char *domain, const char *terrain, uint64_t tseed,
                    mcp_planner_cfg pc, mcp_planner_kind first, int hand, mcp_planner_kind to,
                    double seconds, double terrain_error, int how) {
  memset(out, 0, sizeof *out);
  mcp_world_cfg wc = {domain, terrain, tseed, NULL};
  char why[256];
  mcp_world *w = mcp_world_create(&wc, why, sizeof why);
  if (!w) fail_msg("world: %s", why);
  mcp_view *v = NULL;
  if (terrain_error > 0) {
    mcp_view_cfg vc;
    memset(&vc, 0, sizeof vc);
    vc.err.terrain = terrain_error;
    vc.seed = 77;
    v = mcp_view_open(w, &wc, NULL, &vc, why, sizeof why);
    if (!v) fail_msg("view: %s", why);
  }
  mcp_world *pw = v ? mcp_view_world(v) : w;
  const mcp_domain *d = mcp_world_domain(pw);
  assert_int_equal(mcp_world_threads(pw, pc.threads), MCP_OK);
  pc.kind = first;
  mcp_planner *p1 = toy_planner_make(&pc, d);
  pc.kind = to;
  mcp_planner *p2 = hand >= 0 ? toy_planner_make(&pc, d) : NULL;
  void *state = toy_state_alloc(d);
  mcp_episode_cfg ec = toy_episode_cfg(seconds, 0, 0);
  if (how == BY_CFG && p2) {
    ec.hand_to = p2;
    ec.hand_cycle = hand;
  }
  if (v) {
    assert_int_equal(how, BY_CFG);
    test_alloc_counts t0 = test_alloc_get();
    assert_int_equal(mcp_view_episode(&ec, v, p1, state, toy_record_cycle, NULL, &out->rec, &out->res),
                     MCP_OK);
    out->allocs = test_alloc_since(t0); /* the episode's wall-time buffer: 1 */
  } else {
    static double wall[MAX_CYC];
    mcp_episode ep;
    mcp_episode_planner ps1, ps2;
    test_alloc_counts t0 = test_alloc_get();
    assert_int_equal(
        mcp_episode_begin(&ep, &ec, w, state, wall, MAX_CYC, toy_record_cycle, NULL, &out->rec),
        MCP_OK);
    mcp_planner_reset(p1);
    mcp_action_source src1 = mcp_episode_planner_source(&ps1, p1);
    mcp_action_source src2 = src1;
    if (how == BY_HAND && p2) src2 = mcp_episode_planner_source(&ps2, p2);
    while (!mcp_episode_done(&ep)) {
      if (how == BY_HAND && p2 && ep.cycle == hand) mcp_planner_reset(p2);
      const mcp_action_source *src = how == BY_HAND && p2 && ep.cycle >= hand ? &src2 : &src1;
      assert_int_equal(mcp_episode_step(&ep, src), MCP_OK);
    }
    mcp_episode_end(&ep, &out->res);
    out->allocs = test_alloc_since(t0);
  }
  toy_planner_free(p1);
  toy_planner_free(p2);
  free(state);
  mcp_view_free(v);
  mcp_world_free(w);
}

/* Two runs alike over cycles [from, to) (to -1: all, and the results). */
static void assert_same_cycles(const run *a, const run *b, int from, int to) {
  if (to < 0) assert_int_equal(a->rec.n, b->rec.n);
  int end = to < 0 ? a->rec.n : to;
  assert_true(end <= a->rec.n && end <= b->rec.n);
  for (int c = from; c < end; c++) {
    assert_int_equal(a->rec.action[c], b->rec.action[c]);
    if (!toy_stats_equal(&a->rec.st[c], &b->rec.st[c])) fail_msg("cycle %d: other statistics", c);
    assert_memory_equal(&a->rec.x[c], &b->rec.x[c], sizeof(double));
  }
}

static void assert_same_run(const run *a, const run *b) {
  assert_same_cycles(a, b, 0, -1);
  mcp_episode_result x = a->res, y = b->res;
  x.wall_ms_per_cycle_mean = y.wall_ms_per_cycle_mean = 0;
  x.wall_ms_per_cycle_p99 = y.wall_ms_per_cycle_p99 = 0;
  x.wall_ms_per_cycle_max = y.wall_ms_per_cycle_max = 0;
  assert_memory_equal(&x, &y, sizeof x);
}

/* Whether some cycle in [from, n) differs in its statistics. */
static int differ_after(const run *a, const run *b, int from) {
  int n = a->rec.n < b->rec.n ? a->rec.n : b->rec.n;
  if (a->rec.n != b->rec.n) return 1;
  for (int c = from; c < n; c++)
    if (!toy_stats_equal(&a->rec.st[c], &b->rec.st[c])) return 1;
  return 0;
}

#define UCT MCP_PLANNER_UCT
#define MCDS MCP_PLANNER_MCDS

/* biped2d gaps: at cycle 0 the run is the second planner's, both ways. */
static void test_biped_at_zero_is_the_second(void **st) {
  (void)st;
  mcp_planner_cfg pc = toy_cfg(UCT, 3.0, 30.0, 11);
  run *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  for (int k = 0; k < 2; k++) {
    mcp_planner_kind x = k ? UCT : MCDS, y = k ? MCDS : UCT;
    episode(a, "biped2d", "gaps", 1, pc, x, -1, x, 12.0, 0, BY_CFG);
    episode(b, "biped2d", "gaps", 1, pc, y, 0, x, 12.0, 0, BY_CFG);
    printf("biped2d gaps 1: %s from cycle 0 after %s: %d cycles, distance %.3f, %zu allocations\n",
           mcp_planner_name(x), mcp_planner_name(y), b->res.cycles, b->res.distance, b->allocs);
    assert_true(a->rec.n > 10);
    assert_same_run(a, b);
    assert_int_equal(b->allocs, 0);
    assert_int_equal(a->allocs, 0);
  }
  free(a);
  free(b);
}

/* Past the last cycle (the last cycle itself is planned too, so one past
 * it, and far past it): the first planner's run. */
static void test_biped_past_the_end_is_the_first(void **st) {
  (void)st;
  mcp_planner_cfg pc = toy_cfg(UCT, 3.0, 30.0, 11);
  run *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  episode(a, "biped2d", "gaps", 2, pc, UCT, -1, UCT, 9.0, 0, BY_CFG);
  int past[] = {a->res.cycles, 1000000};
  for (int k = 0; k < 2; k++) {
    episode(b, "biped2d", "gaps", 2, pc, UCT, past[k], MCDS, 9.0, 0, BY_CFG);
    assert_same_run(a, b);
    assert_int_equal(b->allocs, 0);
  }
  free(a);
  free(b);
}

/* Midway: the first planner's cycles up to the hand-over, then the run
 * stepped by hand with the second (fresh at the cycle); not the first
 * planner's run after it (nor, to a fresh planner of the same kind, the
 * run without a hand-over: a new tree). */
static void test_biped_midway(void **st) {
  (void)st;
  mcp_planner_cfg pc = toy_cfg(UCT, 3.0, 30.0, 11);
  run *plain = calloc(1, sizeof *plain), *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  const int C = 8;
  episode(plain, "biped2d", "gaps", 1, pc, UCT, -1, UCT, 12.0, 0, BY_CFG);
  assert_true(plain->rec.n > C + 4);
  for (int k = 0; k < 2; k++) {
    mcp_planner_kind to = k ? UCT : MCDS;
    episode(a, "biped2d", "gaps", 1, pc, UCT, C, to, 12.0, 0, BY_CFG);
    episode(b, "biped2d", "gaps", 1, pc, UCT, C, to, 12.0, 0, BY_HAND);
    assert_same_run(a, b);
    assert_same_cycles(a, plain, 0, C);
    assert_true(differ_after(a, plain, C));
    assert_int_equal(a->allocs, 0);
    printf("biped2d gaps 1: uct to %s at cycle %d: distance %.3f (uct alone %.3f)\n",
           mcp_planner_name(to), C, a->res.distance, plain->res.distance);
  }
  free(plain);
  free(a);
  free(b);
}

/* Through a view with a map error (the planner plans on its estimate):
 * the same at cycle 0; nothing allocated but the episode's wall-time
 * buffer, as without a hand-over. */
static void test_view_at_zero_is_the_second(void **st) {
  (void)st;
  mcp_planner_cfg pc = toy_cfg(UCT, 3.0, 30.0, 5);
  run *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  episode(a, "biped2d", "gaps", 4, pc, MCDS, -1, MCDS, 6.0, 0.03, BY_CFG);
  episode(b, "biped2d", "gaps", 4, pc, UCT, 0, MCDS, 6.0, 0.03, BY_CFG);
  assert_same_run(a, b);
  assert_int_equal(a->allocs, 1);
  assert_int_equal(b->allocs, 1);
  free(a);
  free(b);
}

/* Cassie on weave, a short run at a small budget: at cycle 0 the second
 * planner's run, midway the run stepped by hand, nothing allocated. */
static void test_cassie_weave(void **st) {
  (void)st;
  mcp_planner_cfg pc = toy_cfg(UCT, 1.5, 3.0, 2);
  run *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  episode(a, "cassie", "weave", 1, pc, MCDS, -1, MCDS, 1.8, 0, BY_CFG);
  episode(b, "cassie", "weave", 1, pc, UCT, 0, MCDS, 1.8, 0, BY_CFG);
  printf("cassie weave 1: mcds from cycle 0 after uct: %d cycles, distance %.4f, %zu allocations\n",
         b->res.cycles, b->res.distance, b->allocs);
  assert_int_equal(a->rec.n, 6);
  assert_same_run(a, b);
  assert_int_equal(b->allocs, 0);
  episode(a, "cassie", "weave", 1, pc, UCT, 3, MCDS, 1.8, 0, BY_CFG);
  episode(b, "cassie", "weave", 1, pc, UCT, 3, MCDS, 1.8, 0, BY_HAND);
  assert_same_run(a, b);
  assert_int_equal(a->allocs, 0);
  free(a);
  free(b);
}

/* A negative cycle is refused by begin (nothing run); without a second
 * planner the cycle is not read. */
static void test_refuses_negative_cycle(void **st) {
  (void)st;
  mcp_world_cfg wc = {"biped2d", "gaps", 1, NULL};
  mcp_world *w = mcp_world_create(&wc, NULL, 0);
  assert_non_null(w);
  const mcp_domain *d = mcp_world_domain(w);
  mcp_planner_cfg pc = toy_cfg(UCT, 3.0, 30.0, 1);
  mcp_planner *p = toy_planner_make(&pc, d);
  void *state = toy_state_alloc(d);
  mcp_episode_cfg ec = toy_episode_cfg(0.6, 0, 0);
  ec.hand_to = p;
  ec.hand_cycle = -1;
  mcp_episode_result res;
  assert_int_equal(mcp_episode_run(&ec, w, p, state, NULL, NULL, NULL, &res), MCP_ERR_ARG);
  ec.hand_to = NULL;
  assert_int_equal(mcp_episode_run(&ec, w, p, state, NULL, NULL, NULL, &res), MCP_OK);
  toy_planner_free(p);
  free(state);
  mcp_world_free(w);
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_refuses_negative_cycle),
      cmocka_unit_test(test_biped_at_zero_is_the_second),
      cmocka_unit_test(test_biped_past_the_end_is_the_first),
      cmocka_unit_test(test_biped_midway),
      cmocka_unit_test(test_view_at_zero_is_the_second),
      cmocka_unit_test(test_cassie_weave),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
