/* The planner node over memq:// (LCM's in-process transport): it answers a
 * state with the next cycle's action and a status, answers a repeated state
 * from its cache, rejects states from the past and garbage, follows a
 * restarted world and allocates nothing once running. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "lcm/msg.h"
#include "lcm/pnode.h"
#include "lcm/terrain.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "support/alloc.h"
#include "support/lcm.h"
#include "support/world.h"

typedef struct fixture {
  tlcm_node n; /* the node, and what it published */
  tworld tw;
  mcp_world *world;
  const mcp_domain *dom;
  void *state;
  int64_t terrain_id;
  mcplan_robot_state_t msg;
  mcplan_terrain_t terrain;
  uint8_t buf[32768];
} fixture;

static int setup(void **ctx) {
  fixture *f = calloc(1, sizeof *f);
  assert_non_null(f);
  mlcm_pnode_cfg cfg = tlcm_pnode_cfg(NULL, "steps", MCP_PLANNER_MCDS, 2.0);
  cfg.opts.world.terrain_seed = 2;
  tlcm_node_open(&f->n, &cfg);
  assert_int_equal(tworld_open(&f->tw, "steps", 2), 0);
  f->world = f->tw.world;
  f->dom = f->tw.dom;
  f->state = f->tw.state;
  f->terrain_id = mlcm_terrain_fill(&f->terrain, f->world, "steps", 2, 5);
  *ctx = f;
  return 0;
}

static int teardown(void **ctx) {
  fixture *f = *ctx;
  tlcm_node_close(&f->n);
  tworld_free(&f->tw);
  free(f);
  return 0;
}

/* Publish state(cycle) of run `run` from f->state (advanced by the caller). */
static void send_state(fixture *f, int64_t run, int cycle, int executing) {
  assert_int_equal(mlcm_state_fill(&f->msg, f->dom, f->state, run, cycle,
                                   f->terrain_id, executing, 0.0),
                   MCP_OK);
  tlcm_publish_state(&f->n, &f->msg, f->buf, sizeof f->buf);
}

/* Let the node handle and plan, then deliver what it published to us. */
static int step(fixture *f) { return tlcm_node_step(&f->n); }

static void advance(fixture *f, int action) { tlcm_cycle(f->world, f->state, action); }

static void test_answers_next_cycle(void **ctx) {
  fixture *f = *ctx;
  send_state(f, 41, 0, f->dom->default_action);
  assert_int_equal(step(f), 1);
  assert_int_equal(f->n.actions, 1);
  assert_int_equal(f->n.statuses, 1);
  assert_int_equal(f->n.action.cycle, 1);
  assert_int_equal(f->n.action.run_id, 41);
  assert_int_equal(mlcm_action_check(&f->n.action, f->dom, 41, 1), MLCM_ACCEPT);
  assert_int_equal(f->n.status.cycle, 0);
  assert_int_equal(mlcm_status_check(&f->n.status, f->dom, 41, 0), MLCM_ACCEPT);
  assert_true(f->n.status.sim_seconds > 0 && f->n.status.sim_seconds <= 2.0 + 1e-9);
  assert_int_equal(f->n.status.planned, 1);
  assert_int_equal(f->n.status.action, f->n.action.action);

  /* The same state again: the cached answer, no second search. */
  int first = f->n.action.action;
  send_state(f, 41, 0, f->dom->default_action);
  assert_int_equal(step(f), 0);
  assert_int_equal(f->n.actions, 2);
  assert_int_equal(f->n.statuses, 1);
  assert_int_equal(f->n.action.action, first);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->resent, 1);

  /* The next cycles, then one from the past. */
  int a = first;
  for (int c = 1; c <= 3; c++) {
    advance(f, c == 1 ? f->dom->default_action : a);
    send_state(f, 41, c, c == 1 ? first : a);
    assert_int_equal(step(f), 1);
    assert_int_equal(f->n.action.cycle, c + 1);
    a = f->n.action.action;
  }
  int before = f->n.actions;
  send_state(f, 41, 1, first); /* f->state no longer matches t: still stale */
  assert_int_equal(step(f), 0);
  assert_int_equal(f->n.actions, before);
  assert_true(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)] >= 1);
}

static void test_follows_restarted_world(void **ctx) {
  fixture *f = *ctx;
  send_state(f, 41, 0, 0);
  assert_int_equal(step(f), 1);
  advance(f, 0);
  send_state(f, 41, 1, 0);
  assert_int_equal(step(f), 1);
  /* A new run from cycle 0: followed at once. */
  mcp_world_start(f->world, f->state);
  send_state(f, 99, 0, 0);
  assert_int_equal(step(f), 1);
  assert_int_equal(f->n.action.run_id, 99);
  assert_int_equal(f->n.action.cycle, 1);
  /* The same run id going back: a replayed old state never wins; a run
   * that moves on from there is followed on its third cycle. */
  for (int c = 1; c <= 5; c++) {
    advance(f, 0);
    send_state(f, 99, c, 0);
    assert_int_equal(step(f), 1);
  }
  mcp_world_start(f->world, f->state);
  int rej = mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)];
  for (int k = 0; k < 5; k++) {
    send_state(f, 99, 0, 0);
    assert_int_equal(step(f), 0);
  }
  advance(f, 0);
  send_state(f, 99, 1, 0);
  assert_int_equal(step(f), 0);
  advance(f, 0);
  send_state(f, 99, 2, 0);
  assert_int_equal(step(f), 1);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)], rej + 6);
  assert_int_equal(f->n.action.cycle, 3);
}

static void test_rejects_garbage_and_forgeries(void **ctx) {
  fixture *f = *ctx;
  mcp_rng r;
  mcp_rng_seed(&r, 3);
  for (int k = 0; k < 50; k++) {
    int len = 1 + (int)mcp_rng_below(&r, 9000);
    for (int i = 0; i < len; i++) f->buf[i] = (uint8_t)mcp_rng_next(&r);
    lcm_publish(f->n.lcm, k % 2 ? MLCM_CH_STATE : MLCM_CH_TERRAIN, f->buf, len);
  }
  assert_int_equal(step(f), 0);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DECODE)], 50);
  assert_int_equal(f->n.actions, 0);
  /* A state on another terrain, a forged cycle (time does not follow). */
  send_state(f, 41, 0, 0);
  f->msg.terrain_id ^= 2;
  int n = mcplan_robot_state_t_encode(f->buf, 0, sizeof f->buf, &f->msg);
  lcm_publish(f->n.lcm, MLCM_CH_STATE, f->buf, n);
  assert_int_equal(step(f), 1); /* the genuine one */
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DOMAIN)], 1);
  send_state(f, 41, 7, 0);
  assert_int_equal(step(f), 0);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)], 1);
  /* A terrain message for our own terrain changes nothing; a corrupt one
   * is counted. */
  n = mcplan_terrain_t_encode(f->buf, 0, sizeof f->buf, &f->terrain);
  lcm_publish(f->n.lcm, MLCM_CH_TERRAIN, f->buf, n);
  f->terrain.z[1] = NAN;
  n = mcplan_terrain_t_encode(f->buf, 0, sizeof f->buf, &f->terrain);
  lcm_publish(f->n.lcm, MLCM_CH_TERRAIN, f->buf, n);
  step(f);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)], 1);
}

static void test_no_allocation_when_running(void **ctx) {
  fixture *f = *ctx;
  int a = f->dom->default_action;
  send_state(f, 5, 0, a);
  assert_int_equal(step(f), 1);
  test_alloc_counts t0 = test_alloc_get();
  int exec = a;
  for (int c = 1; c <= 15; c++) {
    advance(f, exec);
    exec = f->n.action.action;
    send_state(f, 5, c, exec);
    assert_int_equal(step(f), 1);
  }
  assert_int_equal(test_alloc_since(t0), 0);
}

/* A terrain message for another world: the node rebuilds its model from
 * it (the one path, mlcm_terrain_accept / mlcm_terrain_source) and plans
 * from states on that terrain, which it rejected before. */
static void test_follows_announced_terrain(void **ctx) {
  fixture *f = *ctx;
  tworld other;
  assert_int_equal(tworld_open(&other, "gaps", 3), 0);
  mcplan_terrain_t t;
  int64_t id = mlcm_terrain_fill(&t, other.world, "gaps", 3, 9);
  assert_true(id != f->terrain_id);
  /* Before: a state on that terrain is another domain's. */
  tworld mine = f->tw;
  f->tw = other;
  f->world = other.world;
  f->dom = other.dom;
  f->state = other.state;
  f->terrain_id = id;
  send_state(f, 9, 0, f->dom->default_action);
  assert_int_equal(step(f), 0);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DOMAIN)], 1);
  int n = mcplan_terrain_t_encode(f->buf, 0, sizeof f->buf, &t);
  assert_true(n > 0);
  lcm_publish(f->n.lcm, MLCM_CH_TERRAIN, f->buf, n);
  assert_int_equal(step(f), 0);
  send_state(f, 9, 1, f->dom->default_action);
  assert_int_equal(step(f), 1);
  assert_int_equal(f->n.actions, 1);
  assert_int_equal(f->n.action.cycle, 2);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DOMAIN)], 1);
  /* A malformed terrain (platforms out of order) is counted, not followed. */
  t.x0[1] = t.x0[0] - 1.0;
  n = mcplan_terrain_t_encode(f->buf, 0, sizeof f->buf, &t);
  lcm_publish(f->n.lcm, MLCM_CH_TERRAIN, f->buf, n);
  assert_int_equal(step(f), 0);
  assert_int_equal(mlcm_pnode_counts(f->n.node)->rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)], 1);
  f->tw = mine;
  tworld_free(&other);
}

/* Every test on a fresh fixture (setup, teardown above). */
#define WITH_FIXTURE(test) cmocka_unit_test_setup_teardown(test, setup, teardown)

int main(void) {
  const struct CMUnitTest tests[] = {
      WITH_FIXTURE(test_answers_next_cycle),
      WITH_FIXTURE(test_follows_restarted_world),
      WITH_FIXTURE(test_rejects_garbage_and_forgeries),
      WITH_FIXTURE(test_no_allocation_when_running),
      WITH_FIXTURE(test_follows_announced_terrain),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
