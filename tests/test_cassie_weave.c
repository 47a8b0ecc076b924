/* The weave course (terrain "weave", src/cassie/weave.c): a layout is a
 * function of its seed, rows of barriers at regular spacing between side
 * walls; the generator's route exists and, replayed in MuJoCo, clears
 * every box and passes the end line (so a trial can succeed); holding any
 * one action touches a barrier; a trial's terminal cause tells a contact
 * from a fall; the planning models walk on their own longer steps (the
 * soft one keeps the springs and predicts the full model within a few
 * millimetres a cycle, from states carried over as portable states); bad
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
#include "mcplan/portable.h"
#include "mcplan/rng.h"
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

/* The soft planning model (models/cassie-plan-soft.xml) has the full
 * model's joints in the same order under the same names, keeps the shin
 * and heel springs' stiffness (with armature on them), closes the achilles
 * rods as the full model does, takes 36 steps a 0.3 s cycle (a step the
 * full model refuses), and, from states of the full model walking that
 * cross as portable states, predicts the next cycle's pelvis position
 * within 4 mm on average (7 mm for the rigid-legged models/cassie-plan.xml
 * on the same states) and 1 cm at most; it walks 30 s upright. */
static void test_plan_soft_model(void **st) {
  (void)st;
  static cas_world w, full;
  char why[256] = "";
  assert_int_equal(cas_world_init(&w, "models/cassie-plan-soft.xml", CAS_TERRAIN_FLAT, 1, why,
                                  sizeof why),
                   MCP_OK);
  assert_int_equal(cas_world_init(&full, TCAS_MODEL, CAS_TERRAIN_FLAT, 1, why, sizeof why),
                   MCP_OK);
  const mjModel *m = w.m, *f = full.m;
  assert_true(fabs(m->opt.timestep * 36 - 0.3) < 1e-12);
  assert_int_equal(cas_world_set_rates(&full, m->opt.timestep, 1), MCP_ERR_CONFIG);
  assert_int_equal(m->nq, f->nq);
  assert_int_equal(m->nv, f->nv);
  assert_int_equal(m->njnt, f->njnt);
  for (int j = 0; j < m->njnt; j++) {
    assert_string_equal(mj_id2name(m, mjOBJ_JOINT, j), mj_id2name(f, mjOBJ_JOINT, j));
    assert_int_equal(m->jnt_qposadr[j], f->jnt_qposadr[j]);
    assert_int_equal(m->jnt_type[j], f->jnt_type[j]);
  }
  static const char *const springs[] = {"left-shin", "left-heel-spring", "right-shin",
                                        "right-heel-spring"};
  for (int i = 0; i < 4; i++) {
    int j = mj_name2id(m, mjOBJ_JOINT, springs[i]);
    assert_true(j >= 0);
    assert_true(m->jnt_stiffness[j] > 1000);
    assert_true(m->jnt_stiffness[j] == f->jnt_stiffness[j]);
    assert_true(m->dof_armature[m->jnt_dofadr[j]] > 0);
  }
  /* the two achilles connects, the plantar chains as four joint rows */
  int connects = 0, joints = 0;
  for (int i = 0; i < m->neq; i++) {
    connects += m->eq_type[i] == mjEQ_CONNECT;
    joints += m->eq_type[i] == mjEQ_JOINT;
  }
  assert_int_equal(connects, 2);
  assert_int_equal(joints, 4);

  mcp_domain dw, dp;
  cas_domain(&full, &dw);
  cas_domain(&w, &dp);
  void *walker = tcas_new_state(&full, &dw), *a = malloc(dw.state_size),
       *b = tcas_new_state(&w, &dp);
  assert_non_null(walker);
  assert_non_null(a);
  assert_non_null(b);
  mcp_rng r;
  mcp_rng_seed(&r, 5);
  double sum = 0, worst = 0;
  int n = 0;
  while (n < 12) {
    mcp_features fw = {0};
    assert_int_equal(dw.advance(dw.ctx, walker, (int)mcp_rng_below(&r, CAS_N_ACTIONS), dw.cycle,
                                &fw),
                     MCP_OK);
    assert_int_equal(fw.terminal, 0);
    if (((cas_state *)walker)->time < 1.5) continue; /* past the first steps */
    int act = (int)mcp_rng_below(&r, CAS_N_ACTIONS);
    mcp_portable sent;
    assert_int_equal(cas_portable_export(&full.ctx0, walker, &sent), MCP_OK);
    assert_int_equal(cas_portable_import(&w.ctx0, &sent, b), MCP_OK);
    memcpy(a, walker, dw.state_size);
    mcp_features fa = {0}, fb = {0};
    assert_int_equal(dw.advance(dw.ctx, a, act, dw.cycle, &fa), MCP_OK);
    assert_int_equal(dp.advance(dp.ctx, b, act, dp.cycle, &fb), MCP_OK);
    assert_int_equal(fa.terminal, 0);
    assert_int_equal(fb.terminal, 0);
    mcp_obs oa, ob;
    dw.observe(dw.ctx, a, &oa);
    dp.observe(dp.ctx, b, &ob);
    double e = hypot(ob.x - oa.x, ob.y - oa.y);
    sum += e;
    worst = fmax(worst, e);
    n++;
  }
  printf("soft planning model: next-cycle pelvis position error mean %.4f max %.4f m\n", sum / n,
         worst);
  assert_true(sum / n < 0.004);
  assert_true(worst < 0.01);

  cas_state_start(&w, b);
  mcp_features fs = {0};
  for (int c = 0; c < 100 && !fs.terminal; c++)
    assert_int_equal(dp.advance(dp.ctx, b, c % 20 < 10 ? CAS_WALK : CAS_SIDE_LEFT, dp.cycle, &fs),
                     MCP_OK);
  assert_int_equal(fs.terminal, 0);
  assert_true(fabs(fs.time - 30.0) < 1e-9);
  assert_true(fs.progress > 12.0);
  free(walker);
  free(a);
  free(b);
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
      cmocka_unit_test(test_plan_soft_model),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
