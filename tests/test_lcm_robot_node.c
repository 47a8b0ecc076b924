/* The planner node as a robot's planner, over memq://: it builds its model
 * from the terrain message's lists (here a hand-made course no generator
 * makes, while its own flags name another terrain), plans from portable
 * states without a snapshot, rejects and counts malformed lists and
 * portable states, and allocates nothing in its cycle after the first
 * state (biped2d and Cassie). */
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
#include "lcm/robot.h"
#include "lcm/terrain.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"
#include "mcplan/runtime_cassie.h"
#include "support/alloc.h"
#include "support/lcm.h"

typedef struct fixture {
  tlcm_node n;      /* the planner, and what it published */
  mcp_world *world; /* the robot's side */
  const mcp_domain *dom;
  void *state;
  int64_t terrain_id;
  mcplan_robot_state_t msg;
  mcplan_terrain_t terrain;
  mtf_terrain lists;
  uint8_t buf[1 << 16];
} fixture;

static void publish_terrain(fixture *f) {
  tlcm_publish_terrain(&f->n, &f->terrain, f->buf, sizeof f->buf);
}

/* A planner whose flags say `domain` on its default terrain, and a robot
 * world on the lists of `file` (NULL: the domain's own course `course`
 * with seed 3, the same lists either way for the robot). */
static fixture *make(const char *domain, const char *file, double budget,
                     uint64_t seed) {
  fixture *f = calloc(1, sizeof *f);
  assert_non_null(f);
  mlcm_pnode_cfg cfg = tlcm_pnode_cfg(domain, NULL, MCP_PLANNER_MCDS, budget);
  cfg.opts.planner.horizon = 1.5;
  tlcm_node_open(&f->n, &cfg);
  char why[256];
  mcp_world_cfg wc = {0};
  wc.domain = domain;
  wc.terrain_seed = seed;
  if (file) {
    assert_int_equal(mtf_load(file, &f->lists, why, sizeof why), MCP_OK);
    f->world = mcp_world_create_on(&wc, &f->lists, why, sizeof why);
  } else {
    f->world = mcp_world_create(&wc, why, sizeof why);
  }
  if (!f->world) fail_msg("%s", why);
  f->dom = mcp_world_domain(f->world);
  f->state = aligned_alloc(64, (f->dom->state_size + 63) / 64 * 64);
  mcp_world_start(f->world, f->state);
  assert_int_equal(mcp_world_terrain_data(f->world, &f->lists), MCP_OK);
  f->terrain_id = mlcm_terrain_fill_data(&f->terrain, f->dom->name, f->dom->cycle,
                                         &f->lists, "measured", 0, 7);
  return f;
}

static void unmake(fixture *f) {
  tlcm_node_close(&f->n);
  mcp_world_free(f->world);
  free(f->state);
  free(f);
}

/* What a robot sends: no snapshot. `mutate` changes the message first. */
static void send_state(fixture *f, int cycle, int executing, int mutate) {
  assert_int_equal(mlcm_state_fill_world(&f->msg, f->world, f->state, 7, cycle,
                                         f->terrain_id, executing, 0),
                   MCP_OK);
  assert_int_equal(f->msg.state_size, 0);
  /* the world's contact sensing, as it observes its state */
  mcp_obs o;
  f->dom->observe(f->dom->ctx, f->state, &o);
  assert_int_equal(f->msg.n_contacts, MLCM_FEET);
  assert_int_equal(f->msg.contact[0], o.contact[0]);
  assert_int_equal(f->msg.contact[1], o.contact[1]);
  switch (mutate) {
    case 1: f->msg.layout = 2; break;   /* another layout: domain */
    case 2: f->msg.nq = 10; break;      /* not biped2d's: value */
    case 3: f->msg.mem[0] = 1.5; break; /* phase out of range: value */
    case 4: f->msg.x += 0.1; break;     /* named field disagrees */
    case 5:
      f->msg.v[0] = NAN;
      break; /* NaN: value */
    /* contact flags: a count other than 0 or the feet, a flag not 0 / 1 */
    case 6: f->msg.n_contacts = 3; break;
    case 7: f->msg.n_contacts = -1; break;
    case 8: f->msg.n_contacts = 1; break;
    case 9: f->msg.contact[1] = 2; break;
  }
  tlcm_publish_state(&f->n, &f->msg, f->buf, sizeof f->buf);
}

static int step(fixture *f) { return tlcm_node_step(&f->n); }

static void advance(fixture *f, int action) {
  assert_false(tlcm_cycle(f->world, f->state, action).terminal);
}

static const mlcm_pcounts *counts(fixture *f) { return mlcm_pnode_counts(f->n.node); }

/* Until the lists arrive, the robot's states are on another terrain. */
static void test_plans_from_lists_and_portable_states(void **st) {
  (void)st;
  fixture *f = make("biped2d", "models/worlds/quarry.terrain", 3.0, 3);
  int a = f->dom->default_action;
  send_state(f, 0, a, 0);
  assert_int_equal(step(f), 0);
  assert_int_equal(counts(f)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DOMAIN)], 1);
  publish_terrain(f);
  send_state(f, 0, a, 0);
  assert_int_equal(step(f), 1);
  assert_int_equal(f->n.actions, 1);
  assert_int_equal(counts(f)->from_portable, 1);
  /* malformed portable states, each counted by its reason */
  static const struct { int mutate, reason; } bad[] = {
      {1, MLCM_REJ_DOMAIN}, {2, MLCM_REJ_VALUE}, {3, MLCM_REJ_VALUE}, {4, MLCM_REJ_VALUE}, {5, MLCM_REJ_VALUE}, {6, MLCM_REJ_VALUE}, {7, MLCM_REJ_VALUE}, {8, MLCM_REJ_VALUE}, {9, MLCM_REJ_VALUE}};
  advance(f, a);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    int before = counts(f)->rejected[MLCM_REJ_SLOT(bad[i].reason)];
    send_state(f, 1, f->n.action.action, bad[i].mutate);
    assert_int_equal(step(f), 0);
    assert_int_equal(counts(f)->rejected[MLCM_REJ_SLOT(bad[i].reason)], before + 1);
  }
  send_state(f, 1, f->n.action.action, 0);
  assert_int_equal(step(f), 1);
  assert_int_equal(counts(f)->from_portable, 2);
  /* An older sender's state (message version 2: no contact flags, its
   * own fingerprint) is planned from as well; a version 2 state cut
   * short is not. */
  advance(f, f->n.action.action);
  assert_int_equal(mlcm_state_fill_world(&f->msg, f->world, f->state, 7, 2, f->terrain_id,
                                         f->n.action.action, 0),
                   MCP_OK);
  int dec = counts(f)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DECODE)];
  static mcplan_robot_state_v2_t old;
  mlcm_state_to_v2(&old, &f->msg);
  int len = mcplan_robot_state_v2_t_encode(f->buf, 0, sizeof f->buf, &old);
  assert_true(len > 0);
  lcm_publish(f->n.lcm, MLCM_CH_STATE, f->buf, len - 1);
  assert_int_equal(step(f), 0);
  assert_int_equal(counts(f)->rejected[MLCM_REJ_SLOT(MLCM_REJ_DECODE)], dec + 1);
  tlcm_publish_state_v2(&f->n, &f->msg, f->buf, sizeof f->buf);
  assert_int_equal(step(f), 1);
  assert_int_equal(counts(f)->from_portable, 3);
  unmake(f);
}

static void test_rejects_malformed_lists(void **st) {
  (void)st;
  fixture *f = make("biped2d", "models/worlds/quarry.terrain", 2.0, 3);
  mcplan_terrain_t good = f->terrain;
  int before = counts(f)->rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)];
  for (int k = 0; k < 5; k++) {
    f->terrain = good;
    switch (k) {
      case 0: f->terrain.x0[3] = f->terrain.x1[2] - 0.05; break; /* overlap */
      case 1: f->terrain.z[4] = NAN; break;
      case 2: f->terrain.n_boxes = 200; break;
      case 3:
        f->terrain.n_boxes = 1;
        f->terrain.box_hx[0] = -1;
        f->terrain.box_hy[0] = f->terrain.box_hz[0] = 1;
        break;
      case 4: f->terrain.x1[5] = f->terrain.x0[5]; break; /* empty */
    }
    f->terrain.terrain_id = mlcm_terrain_id(&f->terrain);
    publish_terrain(f);
    step(f);
  }
  assert_int_equal(counts(f)->rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)], before + 5);
  /* well formed, but boxes for biped2d: not a world it can build; its
   * states stay rejected instead of being planned on other ground */
  f->terrain = good;
  f->terrain.n_boxes = 1;
  f->terrain.box_hx[0] = f->terrain.box_hy[0] = f->terrain.box_hz[0] = 0.2;
  f->terrain.terrain_id = mlcm_terrain_id(&f->terrain);
  publish_terrain(f);
  step(f);
  int64_t keep = f->terrain_id;
  f->terrain_id = f->terrain.terrain_id;
  send_state(f, 0, f->dom->default_action, 0);
  assert_int_equal(step(f), 0);
  assert_int_equal(counts(f)->planned, 0);
  f->terrain = good;
  f->terrain_id = keep;
  publish_terrain(f);
  send_state(f, 0, f->dom->default_action, 0);
  assert_int_equal(step(f), 1);
  unmake(f);
}

static void no_allocation(const char *domain, const char *file, double budget,
                          uint64_t seed, int cycles) {
  fixture *f = make(domain, file, budget, seed);
  publish_terrain(f);
  int a = f->dom->default_action;
  send_state(f, 0, a, 0);
  assert_int_equal(step(f), 1);
  test_alloc_counts t0 = test_alloc_get();
  int exec = a;
  for (int c = 1; c <= cycles; c++) {
    advance(f, exec);
    exec = f->n.action.action;
    send_state(f, c, exec, 0);
    assert_int_equal(step(f), 1);
  }
  assert_int_equal(test_alloc_since(t0), 0);
  assert_int_equal(counts(f)->from_portable, cycles + 1);
  unmake(f);
}

static void test_no_allocation_biped2d(void **st) {
  (void)st;
  no_allocation("biped2d", "models/worlds/quarry.terrain", 3.0, 3, 15);
}

/* Cassie: the robot's course (seed 3) is not the planner's own (seed 1):
 * it rebuilds its model from the box list, then imports each portable
 * state (mj_forward for the warm start). */
static void test_no_allocation_cassie(void **st) {
  (void)st;
  no_allocation("cassie", NULL, 0.9, 3, 4);
}

/* The hand-made Cassie yard, through the message alone. */
static void test_cassie_box_file(void **st) {
  (void)st;
  fixture *f = make("cassie", "models/worlds/yard.terrain", 0.6, 1);
  publish_terrain(f);
  send_state(f, 0, f->dom->default_action, 0);
  assert_int_equal(step(f), 1);
  assert_int_equal(counts(f)->from_portable, 1);
  unmake(f);
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plans_from_lists_and_portable_states),
      cmocka_unit_test(test_rejects_malformed_lists),
      cmocka_unit_test(test_no_allocation_biped2d),
      cmocka_unit_test(test_no_allocation_cassie),
      cmocka_unit_test(test_cassie_box_file),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
