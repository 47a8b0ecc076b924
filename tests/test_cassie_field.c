/* The obstacle field (terrain "field"): its layout is a list of boxes
 * placed into the model's reserved geoms, the blind walker fails on it,
 * a trial succeeds only with forward progress (holding a turn upright
 * does not), and MCDS plans Cassie through it for 10 s without falling or
 * touching a box. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/cassie.h"
#include "support/toy.h"

#define MODEL TCAS_MODEL

static void test_layout_is_placed(void **st) {
  (void)st;
  static cas_world a, b, c;
  char why[256] = "";
  assert_int_equal(cas_world_init(&a, MODEL, CAS_TERRAIN_FIELD, 5, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&b, MODEL, CAS_TERRAIN_FIELD, 5, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&c, MODEL, CAS_TERRAIN_FIELD, 6, why, sizeof why), MCP_OK);
  assert_int_equal(cas_terrain_parse("field"), CAS_TERRAIN_FIELD);
  assert_int_equal(a.n_barriers, 64);
  assert_memory_equal(a.barrier, b.barrier, sizeof a.barrier);
  assert_true(memcmp(a.barrier, c.barrier, sizeof a.barrier) != 0);
  int posts = 0, walls = 0, blocks = 0;
  for (int i = 0; i < a.n_barriers; i++) {
    const cas_barrier *r = &a.barrier[i];
    int g = a.barrier_geom0 + i;
    const mjModel *m = a.m;
    assert_true(fabs(m->geom_pos[3 * g] - r->x) < 1e-12);
    assert_true(fabs(m->geom_pos[3 * g + 1] - r->y) < 1e-12);
    assert_true(fabs(m->geom_pos[3 * g + 2] - r->hz) < 1e-12); /* on the floor */
    assert_true(fabs(m->geom_size[3 * g] - r->hx) < 1e-12);
    assert_true(fabs(m->geom_size[3 * g + 1] - r->hy) < 1e-12);
    assert_true(fabs(m->geom_quat[4 * g + 3] - sin(0.5 * r->yaw)) < 1e-12);
    /* the collision bound covers the box */
    assert_true(m->geom_rbound[g] >= sqrt(r->hx * r->hx + r->hy * r->hy + r->hz * r->hz) - 1e-12);
    assert_true(m->geom_conaffinity[g] != 0);
    /* nothing within 0.9 m of the start */
    double cu = cos(r->yaw), su = sin(r->yaw);
    double u = fabs(-cu * r->x - su * r->y), v = fabs(su * r->x - cu * r->y);
    assert_true(hypot(fmax(u - r->hx, 0), fmax(v - r->hy, 0)) > 0.89);
    if (r->hx < 0.16 && r->hy < 0.16) posts++;
    else if (r->hy >= 0.5 && r->hx < 0.1) walls++;
    else blocks++;
  }
  assert_true(posts > 5 && walls > 5 && blocks > 5);
  cas_world_free(&a);
  cas_world_free(&b);
  cas_world_free(&c);
}

/* Where holding walk (the blind walker) ends on field seed 1: it runs
 * into a box within a few metres (touching it rather than falling). */
static double blind_touch_x(void) {
  static cas_world w;
  mcp_domain dom;
  assert_int_equal(tcas_open(&w, &dom, CAS_TERRAIN_FIELD, 1), 0);
  void *s = tcas_new_state(&w, &dom);
  assert_non_null(s);
  mcp_features f = {0};
  for (int c = 0; c < 34 && !f.terminal; c++) dom.advance(dom.ctx, s, CAS_WALK, dom.cycle, &f);
  assert_true(f.terminal);
  mcp_obs o;
  dom.observe(dom.ctx, s, &o);
  assert_true(cas_touching_barrier(&w.ctx0, s));
  free(s);
  cas_world_free(&w);
  return o.x;
}

static void test_blind_walker_touches_a_box(void **st) {
  (void)st;
  double x = blind_touch_x();
  print_message("the blind walker touched a box at x = %.2f m\n", x);
  assert_true(x > 2.0 && x < 3.0); /* measured: 2.74 m */
}

/* The field's rule: upright and at least half the goal distance (0.6 m/s
 * x time) along +x; the course asks only for upright. */
static void test_success_needs_progress(void **st) {
  (void)st;
  static cas_world f, c;
  char why[256] = "";
  assert_int_equal(cas_world_init(&f, MODEL, CAS_TERRAIN_FIELD, 2, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&c, MODEL, CAS_TERRAIN_COURSE, 2, why, sizeof why), MCP_OK);
  mcp_features a = {0};
  a.time = 30.0;
  a.progress = 9.0;
  assert_true(cas_trial_success(&f, &a));
  a.progress = 8.99;
  assert_false(cas_trial_success(&f, &a));
  assert_true(cas_trial_success(&c, &a));
  a.progress = -1.0;
  assert_true(cas_trial_success(&c, &a));
  a.progress = 20.0;
  a.terminal = 1;
  assert_false(cas_trial_success(&f, &a));
  assert_false(cas_trial_success(&c, &a));
  cas_world_free(&f);
  cas_world_free(&c);
}

/* On field 2, holding turn-left for 30 s walks circles around the start:
 * it neither falls nor touches a box, and the episode (what mcplan-run and
 * the experiments report) is not a success. */
static void test_held_turn_is_no_success(void **st) {
  (void)st;
  mcp_world_cfg wc = {"cassie", "field", 2, MODEL};
  char why[256] = "";
  mcp_world *w = mcp_world_create(&wc, why, sizeof why);
  assert_non_null(w);
  const mcp_domain *d = mcp_world_domain(w);
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_BLIND);
  cfg.blind_action = CAS_TURN_LEFT;
  mcp_planner *p = toy_planner_make(&cfg, d);
  void *s = toy_state_alloc(d);
  mcp_episode_cfg ec = toy_episode_cfg(30.0, 0, 0);
  ec.first_action = CAS_TURN_LEFT;
  mcp_episode_result r;
  assert_int_equal(mcp_episode_run(&ec, w, p, s, NULL, NULL, NULL, &r), MCP_OK);
  assert_true(r.fell_at < 0); /* upright all 30 s */
  assert_int_equal(r.cycles, 100);
  assert_true(fabs(r.distance) < 3.0); /* circles, not progress */
  assert_false(r.success);
  toy_planner_free(p);
  free(s);
  mcp_world_free(w);
}

/* MCDS through the same field for 10.2 s (34 cycles): a 4.5 s horizon and
 * a 15 s budget on one thread, the cheapest setting that got through the
 * first seeds tried (a 3 s horizon at 10 s did not). */
static void test_mcds_through_field(void **st) {
  (void)st;
  static cas_world w;
  mcp_domain dom;
  assert_int_equal(tcas_open(&w, &dom, CAS_TERRAIN_FIELD, 1), 0);
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 4.5, 15, 1);
  cfg.blind_action = dom.default_action;
  mcp_planner *p = toy_planner_make(&cfg, &dom);
  void *s = aligned_alloc(64, (dom.state_size + 63) / 64 * 64);
  assert_non_null(s);
  cas_state_start(&w, s);
  int action = dom.default_action, switches = 0;
  mcp_features acc = {0};
  mcp_obs o;
  for (int c = 0; c < 34; c++) {
    mcp_cycle_stats cs;
    int next;
    assert_int_equal(mcp_planner_plan(p, s, action, NULL, &next, &cs), MCP_OK);
    assert_int_equal(dom.advance(dom.ctx, s, action, dom.cycle, &acc), MCP_OK);
    assert_false(acc.terminal);
    assert_false(cas_touching_barrier(&w.ctx0, s));
    dom.observe(dom.ctx, s, &o);
    assert_true(o.z > w.fall_z);
    switches += next != action;
    action = next;
  }
  assert_true(fabs(acc.time - 10.2) < 1e-9);
  /* it went forward, 1.5 m past where walking straight on touched a box
   * (measured here, not assumed: 4.45 m against 2.74 m) */
  double touch = blind_touch_x();
  print_message("MCDS reached x = %.2f m; the blind walker touched a box at %.2f m\n",
                o.x, touch);
  assert_true(o.x > touch + 1.5);
  assert_true(switches > 0);
  toy_planner_free(p);
  free(s);
  cas_world_free(&w);
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_layout_is_placed),
      cmocka_unit_test(test_blind_walker_touches_a_box),
      cmocka_unit_test(test_success_needs_progress),
      cmocka_unit_test(test_held_turn_is_no_success),
      cmocka_unit_test(test_mcds_through_field),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
