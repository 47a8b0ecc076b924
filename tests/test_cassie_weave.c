/* The weave course (terrain "weave", src/cassie/weave.c): a layout is a
 * function of its seed, rows of barriers at regular spacing between side
 * walls; the generator's route exists and, replayed in MuJoCo, clears
 * every box and passes the end line (so a trial can succeed); holding any
 * one action touches a barrier; a trial's terminal cause tells a contact
 * from a fall; the planning model walks on its own longer step; bad
 * arguments are refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <mujoco/mujoco.h>

#include "cassie/course.h"
#include "cassie/state.h"
#include "mcplan/cassie.h"
#include "mcplan/runtime.h"
#include "support/cassie.h"
#include "support/cli.h"

static void test_layout_by_seed(void **st) {
  (void)st;
  static cas_world a, b, c;
  char why[256] = "";
  assert_int_equal(cas_terrain_parse("weave"), CAS_TERRAIN_WEAVE);
  assert_int_equal(cas_world_init(&a, TCAS_MODEL, CAS_TERRAIN_WEAVE, 7, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&b, TCAS_MODEL, CAS_TERRAIN_WEAVE, 7, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&c, TCAS_MODEL, CAS_TERRAIN_WEAVE, 8, why, sizeof why), MCP_OK);
  assert_int_equal(a.n_barriers, b.n_barriers);
  assert_memory_equal(a.barrier, b.barrier, sizeof a.barrier);
  assert_true(memcmp(a.barrier, c.barrier, sizeof a.barrier) != 0);
  assert_true(a.n_barriers > 12 && a.n_barriers <= CAS_WEAVE_BOXES);
  /* the layout is the generator's own */
  cas_barrier again[CAS_MAX_BARRIERS];
  assert_int_equal(cas_weave_layout(7, again, CAS_MAX_BARRIERS), a.n_barriers);
  assert_memory_equal(again, a.barrier, sizeof(cas_barrier) * (size_t)a.n_barriers);
  /* every box is a side wall or on one of the rows, inside the corridor;
   * the first row blocks the centre line (walking straight on hits it) */
  int on_row[CAS_WEAVE_ROWS] = {0}, first_blocks = 0;
  for (int i = 0; i < a.n_barriers; i++) {
    const cas_barrier *r = &a.barrier[i];
    if (fabs(fabs(r->y) - (CAS_WEAVE_HALF_WIDTH + 0.1)) < 1e-9 && r->hy < 0.11) continue;
    int row = (int)lround((r->x - CAS_WEAVE_X1) / CAS_WEAVE_SPACING);
    assert_true(row >= 0 && row < CAS_WEAVE_ROWS);
    assert_true(fabs(r->x - (CAS_WEAVE_X1 + CAS_WEAVE_SPACING * row)) < 1e-9);
    assert_true(fabs(r->y) + r->hy <= CAS_WEAVE_HALF_WIDTH + 1e-9);
    on_row[row]++;
    if (row == 0 && fabs(r->y) < r->hy - 0.2 + 1e-9) first_blocks = 1;
  }
  for (int k = 0; k < CAS_WEAVE_ROWS; k++) assert_true(on_row[k] >= 1 && on_row[k] <= 2);
  assert_true(first_blocks);
  /* the boxes are in the model */
  for (int i = 0; i < a.n_barriers; i++) {
    int g = a.barrier_geom0 + i;
    assert_true(fabs(a.m->geom_pos[3 * g] - a.barrier[i].x) < 1e-12);
    assert_true(fabs(a.m->geom_size[3 * g + 1] - a.barrier[i].hy) < 1e-12);
  }
  cas_world_free(&a);
  cas_world_free(&b);
  cas_world_free(&c);
}

/* The route of a few seeds, replayed in MuJoCo, clears every box and
 * passes the end line: the trial succeeds. It switches actions. */
static void test_route_clears_in_mujoco(void **st) {
  (void)st;
  static const uint64_t seeds[] = {1, 2, 3};
  for (size_t k = 0; k < sizeof seeds / sizeof seeds[0]; k++) {
    static cas_world w;
    mcp_domain dom;
    assert_int_equal(tcas_open(&w, &dom, CAS_TERRAIN_WEAVE, seeds[k]), 0);
    int acts[CAS_WEAVE_ROUTE_CYCLES];
    int len = cas_weave_route(w.barrier, w.n_barriers, CAS_WEAVE_CLEARANCE, acts,
                              CAS_WEAVE_ROUTE_CYCLES);
    assert_true(len > 0 && len <= CAS_WEAVE_ROUTE_CYCLES);
    int switches = 0;
    for (int c = 1; c < len; c++) switches += acts[c] != acts[c - 1];
    assert_true(switches >= 2);
    /* under the model it clears the boxes at the stated clearance */
    double x;
    assert_int_equal(cas_weave_replay_model(w.barrier, w.n_barriers, acts, len,
                                            CAS_WEAVE_CLEARANCE, &x),
                     -1);
    assert_true(x >= CAS_WEAVE_END);
    void *s = tcas_new_state(&w, &dom);
    assert_non_null(s);
    mcp_features f = {0};
    int cycles = (int)lround(30.0 / dom.cycle);
    for (int c = 0; c < cycles && !f.terminal; c++)
      assert_int_equal(dom.advance(dom.ctx, s, c < len ? acts[c] : CAS_WALK, dom.cycle, &f),
                       MCP_OK);
    assert_int_equal(f.terminal, 0);
    assert_true(((cas_state *)s)->qpos[0] >= CAS_WEAVE_END_X);
    assert_true(cas_trial_success(&w, &f));
    free(s);
    cas_world_free(&w);
  }
}

/* Any one action held from the start touches a barrier (not a fall). */
static void test_held_action_touches(void **st) {
  (void)st;
  static cas_world w;
  mcp_domain dom;
  assert_int_equal(tcas_open(&w, &dom, CAS_TERRAIN_WEAVE, 4), 0);
  void *s = tcas_new_state(&w, &dom);
  assert_non_null(s);
  for (int a = 0; a < CAS_N_ACTIONS; a++) {
    cas_state_start(&w, s);
    mcp_features f = {0};
    for (int c = 0; c < 100 && !f.terminal; c++) dom.advance(dom.ctx, s, a, dom.cycle, &f);
    assert_int_equal(f.terminal, MCP_TERMINAL_CONTACT);
    assert_true(cas_touching_barrier(&w.ctx0, s));
    assert_false(cas_trial_success(&w, &f));
  }
  /* upright and clear but short of the end line is no success either */
  mcp_features part = {.time = 30, .progress = CAS_WEAVE_END_X - 0.01};
  assert_false(cas_trial_success(&w, &part));
  part.progress = CAS_WEAVE_END_X;
  assert_true(cas_trial_success(&w, &part));
  free(s);
  cas_world_free(&w);
}

/* The blind walker through mcplan-run: it fails by touching a barrier,
 * and --json says so; a full-length run is needed for a success. */
static void test_blind_run_cause(void **st) {
  (void)st;
  cli_expect("mcplan-run", "--domain cassie --planner blind --terrain weave --terrain-seed 1 --json",
             0, "\"terrain\": \"weave\"", "\"success\": false",
             "\"terminal_cause\": \"contact\"", NULL);
  cli_expect("mcplan-run",
             "--domain cassie --planner blind --terrain weave --terrain-seed 1 --duration 0.3 --json",
             0, "\"terminal_cause\": \"short\"", NULL);
  /* the planar biped knows only falls: the blind walker falls into a gap */
  cli_expect("mcplan-run", "--domain biped2d --planner blind --terrain gaps --json", 0,
             "\"success\": false", "\"terminal_cause\": \"fall\"", NULL);
  assert_string_equal(mcp_cause_name(MCP_CAUSE_NONE), "none");
  assert_string_equal(mcp_cause_name(MCP_CAUSE_FALL), "fall");
  assert_null(mcp_cause_name(MCP_CAUSE__COUNT));
  assert_null(mcp_cause_name(-1));
}

/* The planning model (models/cassie-plan.xml) loads as a Cassie world
 * with the same state, takes its own 7.5 ms step (the full model refuses
 * a step past 4 ms) and walks 30 s upright. */
static void test_plan_model_walks(void **st) {
  (void)st;
  static cas_world w, full;
  char why[256] = "";
  assert_int_equal(cas_world_init(&w, "models/cassie-plan.xml", CAS_TERRAIN_FLAT, 1, why,
                                  sizeof why),
                   MCP_OK);
  assert_int_equal(cas_world_init(&full, TCAS_MODEL, CAS_TERRAIN_FLAT, 1, why, sizeof why),
                   MCP_OK);
  assert_true(fabs(w.m->opt.timestep - 0.0075) < 1e-12);
  assert_int_equal(w.m->nq, full.m->nq);
  assert_int_equal(w.m->nv, full.m->nv);
  /* one-row joint couplings (10 rows) for the four 3-row connects (12) */
  for (int i = 0; i < w.m->neq; i++) assert_int_equal(w.m->eq_type[i], mjEQ_JOINT);
  for (int i = 0; i < full.m->neq; i++) assert_int_equal(full.m->eq_type[i], mjEQ_CONNECT);
  assert_int_equal(w.m->neq, 10);
  assert_int_equal(full.m->neq, 4);
  assert_int_equal(cas_world_set_rates(&full, 0.0075, 1), MCP_ERR_CONFIG);
  assert_int_equal(cas_world_set_rates(&w, 0.01, 1), MCP_ERR_CONFIG);
  assert_int_equal(cas_world_set_rates(&w, 0.0075, 1), MCP_OK);
  mcp_domain dom;
  cas_domain(&w, &dom);
  void *s = tcas_new_state(&w, &dom);
  assert_non_null(s);
  mcp_features f = {0};
  for (int c = 0; c < 100 && !f.terminal; c++)
    assert_int_equal(dom.advance(dom.ctx, s, c % 20 < 10 ? CAS_WALK : CAS_SIDE_LEFT, dom.cycle, &f),
                     MCP_OK);
  assert_int_equal(f.terminal, 0);
  assert_true(fabs(f.time - 30.0) < 1e-9);
  assert_true(f.progress > 12.0);
  free(s);
  cas_world_free(&w);
  cas_world_free(&full);
}

/* Bad names, sizes and arguments are refused with a reason. */
static void test_bad_input(void **st) {
  (void)st;
  assert_int_equal(cas_terrain_parse("weaves"), -1);
  assert_int_equal(cas_terrain_parse("Weave"), -1);
  cas_barrier few[CAS_WEAVE_BOXES - 1];
  assert_int_equal(cas_weave_layout(1, few, CAS_WEAVE_BOXES - 1), 0);
  assert_int_equal(cas_weave_draw(1, 0, few, CAS_WEAVE_BOXES - 1), 0);
  int acts[4];
  assert_int_equal(cas_weave_route(few, 0, 0.1, acts, 0), 0);
  /* a route too short to reach the end line is none */
  assert_int_equal(cas_weave_route(few, 0, 0.1, acts, 4), 0);
  cli_expect("mcplan-run", "--domain cassie --terrain weeve --duration 0.3", CLI_FAILS, "weave",
             NULL);
  cli_expect("mcplan-run", "--domain cassie --terrain weave --terrain-seed x", CLI_FAILS,
             "terrain-seed", NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_layout_by_seed),
      cmocka_unit_test(test_route_clears_in_mujoco),
      cmocka_unit_test(test_held_action_touches),
      cmocka_unit_test(test_blind_run_cause),
      cmocka_unit_test(test_plan_model_walks),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
