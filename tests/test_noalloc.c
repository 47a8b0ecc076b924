/* After init nothing allocates: the counter itself (every allocator the
 * project could call is counted), the planner daemon's cycle as it runs
 * over LCM (memq://: states, a repeated state, the periodic terrain
 * message, garbage) for both domains, and whole Cassie planning episodes
 * (MCDS and UCT, one thread and two; begin to end, with the caller's
 * wall-time buffer). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "lcm/msg.h"
#include "lcm/pnode.h"
#include "lcm/terrain.h"
#include "mcplan/rng.h"
#include "mcplan/terrain_file.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/alloc.h"
#include "support/count.h"
#include "support/toy.h"
#include "support/lcm.h"

/* Each allocator counts once per call; free counts only real pointers.
 * The pointers go through a volatile so the compiler keeps every call. */
static void test_counter_counts_every_allocator(void **st) {
  (void)st;
  void *volatile keep;
  char src[8] = "abcdef";
  test_alloc_counts c0 = test_alloc_get();
  keep = malloc(16);
  free(keep);
  keep = calloc(2, 8);
  free(keep);
  void *volatile none = NULL; /* realloc(NULL, n) would become malloc(n) */
  keep = realloc(none, 16);
  keep = realloc(keep, 32);
  free(keep);
  keep = aligned_alloc(64, 64);
  free(keep);
  void *pm = NULL;
  assert_int_equal(posix_memalign(&pm, 64, 64), 0);
  keep = pm;
  free(keep);
  keep = strdup(src);
  free(keep);
  keep = strndup(src, 3);
  assert_string_equal((char *)keep, "abc");
  free(keep);
  free(NULL);
  test_alloc_counts c = test_alloc_get();
  assert_int_equal(c.mallocs - c0.mallocs, 1);
  assert_int_equal(c.callocs - c0.callocs, 1);
  assert_int_equal(c.reallocs - c0.reallocs, 2);
  assert_int_equal(c.aligned - c0.aligned, 2);
  assert_int_equal(c.strdups - c0.strdups, 2);
  assert_int_equal(c.frees - c0.frees, 7);
  assert_int_equal(test_alloc_since(c0), 8);
}

/* ---- the planner daemon over memq:// ---- */

typedef struct daemon_rig {
  tlcm_node n;      /* the daemon, and the actions it published */
  mcp_world *world; /* the world's side, stepped by the test */
  const mcp_domain *dom;
  void *state;
  int64_t terrain_id;
  mcplan_robot_state_t msg;
  mcplan_terrain_t terrain;
  uint8_t buf[32768]; /* the terrain message is about 18.5 kB */
} daemon_rig;

static void publish_state(daemon_rig *r, int cycle, int executing) {
  assert_int_equal(mlcm_state_fill(&r->msg, r->dom, r->state, 7, cycle, r->terrain_id,
                                   executing, 0.0),
                   MCP_OK);
  tlcm_publish_state(&r->n, &r->msg, r->buf, sizeof r->buf);
}

static int pump(daemon_rig *r) { return tlcm_node_step(&r->n); }

/* The daemon for `domain` on `terrain`, planning with `kind` and `threads`
 * at a small budget: its first state (which may allocate: the planner is
 * set up for the run), then `cycles` more with everything a running world
 * sends, counted. */
static void daemon_cycles_est(const char *domain, const char *terrain, uint64_t tseed,
                              mcp_planner_kind kind, int threads, double budget,
                              double horizon, int cycles, double fresh_map,
                              const mcp_view_cfg *est) {
  daemon_rig *r = calloc(1, sizeof *r);
  assert_non_null(r);
  mlcm_pnode_cfg cfg = tlcm_pnode_cfg(domain, terrain, kind, budget);
  cfg.opts.world.terrain_seed = tseed;
  cfg.opts.planner.horizon = horizon;
  cfg.opts.planner.threads = threads;
  if (est) cfg.opts.view = *est;
  tlcm_node_open(&r->n, &cfg);
  assert_int_equal(mlcm_pnode_estimating(r->n.node), est != NULL);
  char why[256];
  mcp_world_cfg wc = {domain, terrain, tseed, NULL};
  r->world = mcp_world_create(&wc, why, sizeof why);
  if (!r->world) fail_msg("world: %s", why);
  r->dom = mcp_world_domain(r->world);
  r->state = aligned_alloc(64, (r->dom->state_size + 63) / 64 * 64);
  assert_non_null(r->state);
  mcp_world_start(r->world, r->state);
  r->terrain_id = mlcm_terrain_fill(&r->terrain, r->world, terrain, tseed, 7);
  tlcm_publish_terrain(&r->n, &r->terrain, r->buf, sizeof r->buf);

  int exec = r->dom->default_action;
  publish_state(r, 0, exec);
  assert_int_equal(pump(r), 1);
  assert_int_equal(r->n.actions, 1);

  /* fresh_map > 0: a robot that re-measures its map sends a new one (this
   * error in m on every edge and height) before every state. */
  static mtf_terrain truth, seen;
  mcp_rng mr;
  mcp_rng_seed(&mr, 99);
  if (fresh_map > 0) assert_int_equal(mcp_world_terrain_data(r->world, &truth), MCP_OK);
  test_alloc_counts t0 = test_alloc_get();
  int planned = 0;
  for (int c = 1; c <= cycles; c++) {
    mcp_features acc = {0};
    int next = r->n.action.action;
    assert_int_equal(mcp_world_cycle(r->world, r->state, exec, 0, NULL, &acc, 0, NULL,
                                     NULL),
                     MCP_OK);
    exec = next;
    if (acc.terminal) break;
    if (fresh_map > 0) {
      seen = truth;
      assert_int_equal(mtf_jitter(&seen, fresh_map, &mr), MCP_OK);
      r->terrain_id = mlcm_terrain_fill_data(&r->terrain, r->dom->name, r->dom->cycle, &seen,
                                             "measured", 0, 7);
      tlcm_publish_terrain(&r->n, &r->terrain, r->buf, sizeof r->buf);
    }
    publish_state(r, c, exec);
    planned += pump(r);
    /* What else a running world and a hostile network send: the same
     * state again (answered from the cache), the periodic terrain
     * message, and bytes that are no message. */
    publish_state(r, c, exec);
    int n = mcplan_terrain_t_encode(r->buf, 0, sizeof r->buf, &r->terrain);
    lcm_publish(r->n.lcm, MLCM_CH_TERRAIN, r->buf, n);
    memset(r->buf, 0xa5, 64);
    lcm_publish(r->n.lcm, MLCM_CH_STATE, r->buf, 64);
    pump(r);
  }
  size_t allocs = test_alloc_since(t0);
  const mlcm_pcounts *pc = mlcm_pnode_counts(r->n.node);
  printf(
      "%s %s threads %d: %d cycles planned after the first, %d resent, "
      "%d rejected as garbage, %zu allocations\n",
      domain, mcp_planner_name(kind), threads, planned, pc->resent,
      pc->rejected[MLCM_REJ_SLOT(MLCM_REJ_DECODE)], allocs);
  assert_int_equal(allocs, 0);
  assert_true(planned >= 3);
  if (fresh_map > 0) {
    /* Every new map taken in place, none rebuilt, every state planned on
     * its own map. */
    printf("  a fresh map before every state: %d taken in place, %d rebuilt\n",
           pc->terrains_in_place, pc->terrains_rebuilt);
    assert_true(pc->terrains_in_place >= planned);
    assert_int_equal(pc->terrains_rebuilt, 0);
    assert_int_equal(pc->rejected[MLCM_REJ_SLOT(MLCM_REJ_DOMAIN)], 0);
  }
  assert_true(pc->resent >= planned);
  assert_true(pc->rejected[MLCM_REJ_SLOT(MLCM_REJ_DECODE)] >= planned);
  if (est) {
    /* The estimator ran every planned cycle, and did something. */
    printf(
        "  the estimator: %d cycles, %d base fixes, %d Kalman updates, %d map fixes, "
        "%d identification updates, %d refused\n",
        pc->est_cycles, pc->est_base_fixes, pc->est_kalman_updates, pc->est_map_fixes,
        pc->est_id_updates, pc->est_refused);
    assert_int_equal(pc->est_cycles, planned + 1);
    assert_true(pc->est_kalman_updates >= planned - 1);
    assert_true(pc->est_id_updates >= planned - 1);
  }
  tlcm_node_close(&r->n);
  mcp_world_free(r->world);
  free(r->state);
  free(r);
}

static void daemon_cycles_map(const char *domain, const char *terrain, uint64_t tseed,
                              mcp_planner_kind kind, int threads, double budget,
                              double horizon, int cycles, double fresh_map) {
  daemon_cycles_est(domain, terrain, tseed, kind, threads, budget, horizon, cycles, fresh_map,
                    NULL);
}

static void daemon_cycles(const char *domain, const char *terrain, uint64_t tseed,
                          mcp_planner_kind kind, int threads, double budget, double horizon,
                          int cycles) {
  daemon_cycles_map(domain, terrain, tseed, kind, threads, budget, horizon, cycles, 0);
}

static void test_daemon_cycle_biped2d(void **st) {
  (void)st;
  /* The robot-side estimator on (the daemon told a state error and a map
   * re-measured with 1 cm): every method of the biped's, either
   * identification too, on a fresh map a cycle. */
  mcp_view_cfg est;
  memset(&est, 0, sizeof est);
  est.err.state_pos = 0.01;
  est.err.state_vel = 0.05;
  est.err.terrain = 0.01;
  est.err.terrain_fresh = 1;
  est.err.model = 0.1;
  est.contact_base = est.leg_velocity = est.ground_fix = est.map_fusion = 1;
  est.state_kalman = 0.3;
  est.edge_margin = 0.02;
  est.model_id = 8;
  daemon_cycles_est("biped2d", "gaps", 7, MCP_PLANNER_MCDS, 1, 3.0, 3.0, 12, 0.01, &est);
  /* The identification for a noisy report instead: the grid on the
   * filter's innovations, with its gate; and the reports' feet fused
   * into the map. */
  est.model_id = 0;
  est.model_id_grid = 5;
  est.state_kalman_gate = 22.5;
  est.foot_fusion = 1;
  daemon_cycles_est("biped2d", "gaps", 7, MCP_PLANNER_MCDS, 1, 3.0, 3.0, 12, 0.01, &est);
  daemon_cycles_map("biped2d", "gaps", 7, MCP_PLANNER_MCDS, 1, 3.0, 3.0, 12, 0.01);
  daemon_cycles("biped2d", "gaps", 7, MCP_PLANNER_MCDS, 1, 3.0, 3.0, 12);
  daemon_cycles("biped2d", "gaps", 7, MCP_PLANNER_UCT, 2, 3.0, 3.0, 12);
}

static void test_daemon_cycle_cassie(void **st) {
  (void)st;
  daemon_cycles("cassie", "course", 3, MCP_PLANNER_MCDS, 1, 1.5, 1.5, 5);
}

/* ---- whole Cassie planning episodes ---- */

static void cassie_episode(mcp_planner_kind kind, int threads) {
  mcp_world *w = toy_world_open("cassie", "course", 3, threads);
  /* The planner simulates through a counter of the world's domain. */
  static count_domain cd;
  count_domain_init(&cd, mcp_world_domain(w), threads);
  const mcp_domain *d = &cd.dom;
  mcp_planner_cfg cfg = toy_cfg(kind, 1.5, 3.1, 3); /* a budget of no whole segments */
  cfg.blind_action = d->default_action;
  cfg.threads = threads;
  mcp_planner *p = toy_planner_make(&cfg, d);
  void *state = toy_state_alloc(d);
  mcp_episode_cfg ec = toy_episode_cfg(3, 0.05, 3);
  mcp_episode_result res;
  /* The episode as mcp_episode_run steps it, but with the caller's buffer
   * for the wall times (mcp_episode_run allocates that one at its start),
   * so from begin to end nothing at all may allocate. */
  static double wall[64];
  mcp_episode ep;
  mcp_episode_planner ps;
  test_alloc_counts t0 = test_alloc_get();
  assert_int_equal(mcp_episode_begin(&ep, &ec, w, state, wall, 64, NULL, NULL, NULL), MCP_OK);
  mcp_planner_reset(p);
  mcp_action_source src = mcp_episode_planner_source(&ps, p);
  while (!mcp_episode_done(&ep)) assert_int_equal(mcp_episode_step(&ep, &src), MCP_OK);
  mcp_episode_end(&ep, &res);
  size_t allocs = test_alloc_since(t0);
  printf(
      "cassie episode, %s threads %d: %d cycles, %.0f rollouts a cycle, %zu "
      "allocations\n",
      mcp_planner_name(kind), threads, res.cycles,
      res.rollouts_per_cycle_mean, allocs);
  assert_int_equal(allocs, 0);
  assert_true(res.cycles >= 5);
  /* It planned: every cycle spent its budget's whole segments in
   * rollouts, as the domain counted them, and never more. */
  assert_true(res.rollouts_per_cycle_mean >= 1);
  double ran = count_domain_seconds(&cd);
  assert_true(fabs(ran - res.sim_seconds_per_cycle_mean * res.cycles) < 1e-9 * (1 + ran));
  assert_true(res.sim_seconds_per_cycle_max <= cfg.budget + 1e-9);
  assert_true(res.sim_seconds_per_cycle_mean > cfg.budget - d->cycle);
  toy_planner_free(p);
  free(state);
  mcp_world_free(w);
}

static void test_cassie_episode_mcds(void **st) {
  (void)st;
  cassie_episode(MCP_PLANNER_MCDS, 1);
}

static void test_cassie_episode_uct_two_threads(void **st) {
  (void)st;
  cassie_episode(MCP_PLANNER_UCT, 2);
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_counter_counts_every_allocator),
      cmocka_unit_test(test_daemon_cycle_biped2d),
      cmocka_unit_test(test_daemon_cycle_cassie),
      cmocka_unit_test(test_cassie_episode_mcds),
      cmocka_unit_test(test_cassie_episode_uct_two_threads),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
