/* The planner's view of a world (src/runtime/view.c) on the planar biped:
 * a view with nothing wrong plans exactly as on the world itself; errors
 * are seeded and deterministic and change the run; the robust options do
 * what they say (the ground fix corrects the map under a stance foot, map
 * fusion needs a re-measured map); a cycle allocates nothing the plain
 * episode does not; bad configurations are refused by their flag. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"
#include "support/alloc.h"
#include "support/toy.h"
#include "support/view.h"

/* A short MCDS episode on gap terrain seed 3, on the world itself (view
 * NULL config) or through a view with `vc`. */
typedef tview_run run;

/* biped2d base coordinates as the axes flags number them (0 x, 1 z, 2
 * pitch, 3 vx, 4 vz, 5 pitch rate: --state-error-axes). */
enum { AX_X = 1 << 0,
       AX_Z = 1 << 1,
       AX_VX = 1 << 3,
       AX_VZ = 1 << 4 };

static run episode(const mcp_view_cfg *vc, double seconds) {
  mcp_planner_cfg pc = toy_cfg(MCP_PLANNER_MCDS, 3.0, 6, 11);
  return tview_episode("gaps", 3, vc, &pc, seconds);
}

static int same_result(const mcp_episode_result *a, const mcp_episode_result *b) {
  return a->success == b->success && a->fell_at == b->fell_at && a->distance == b->distance &&
         a->rms_velocity_error == b->rms_velocity_error && a->cycles == b->cycles &&
         a->rollouts_per_cycle_mean == b->rollouts_per_cycle_mean;
}

/* Nothing wrong: the view plans exactly as on the world (bit for bit),
 * and with --diagnose its one-cycle prediction is exact. */
static void test_exact_view_is_the_world(void **st) {
  (void)st;
  run plain = episode(NULL, 4.5);
  mcp_view_cfg vc = {.seed = 5, .diagnose = 1};
  run viewed = episode(&vc, 4.5);
  assert_int_equal(plain.rc, MCP_OK);
  assert_int_equal(viewed.rc, MCP_OK);
  assert_true(same_result(&plain.res, &viewed.res));
  assert_int_equal(viewed.vs.cycles, plain.res.cycles);
  assert_int_equal(viewed.vs.predicted, plain.res.cycles);
  assert_true(viewed.vs.pred_x_rms == 0 && viewed.vs.pred_vx_rms == 0);
  /* Loaded feet rest ~1.5 mm in the ground; none starts 5 mm off it. */
  assert_int_equal(viewed.vs.contact_inside + viewed.vs.contact_above, 0);
  /* The exact map under the feet is left alone by the fix. */
  vc.ground_fix = 1;
  run fixed = episode(&vc, 4.5);
  assert_int_equal(fixed.vs.est.height_fixes + fixed.vs.est.edge_fixes, 0);
  assert_true(same_result(&plain.res, &fixed.res));
}

/* Each error is drawn from the seed: the same seed, the same run; another
 * seed, another; and each error changes the run (it reaches the planner). */
static void test_errors_are_seeded(void **st) {
  (void)st;
  run plain = episode(NULL, 3);
  const mcp_error_cfg cases[] = {
      {.terrain = 0.02}, {.state_pos = 0.01}, {.state_vel = 0.05}, {.model = 0.2}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    mcp_view_cfg vc = {.err = cases[k], .seed = 21};
    run a = episode(&vc, 3), b = episode(&vc, 3);
    vc.seed = 22;
    run c = episode(&vc, 3);
    assert_true(same_result(&a.res, &b.res));
    if (same_result(&a.res, &plain.res)) fail_msg("error case %zu did not change the run", k);
    if (same_result(&a.res, &c.res)) fail_msg("error case %zu: the seed changed nothing", k);
  }
}

/* The ground fix: under a 2 cm map error the stance feet start inside or
 * above the planner's ground unless the map under them is corrected. */
static void test_ground_fix_meets_the_feet(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err.terrain = 0.02, .seed = 9, .diagnose = 1};
  run off = episode(&vc, 6);
  vc.ground_fix = 1;
  run fixed = episode(&vc, 6);
  print_message("contact gap max %.4f m without the fix, %.4f m with it (%d fixes)\n",
                off.vs.contact_gap_max, fixed.vs.contact_gap_max, fixed.vs.est.height_fixes);
  assert_true(off.vs.contact_inside + off.vs.contact_above > 0);
  assert_int_equal(fixed.vs.contact_inside + fixed.vs.contact_above, 0);
  assert_true(fixed.vs.est.height_fixes > 0);
  assert_true(fabs(fixed.vs.contact_gap_max) < fabs(off.vs.contact_gap_max));
}

/* A state error on the chosen coordinates only (--state-error-axes, a
 * diagnosis): the others are estimated exactly. */
static void test_state_error_axes(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err = {.state_pos = 0.01, .state_vel = 0.05}, .diagnose = 1, .seed = 7};
  vc.state_error_axes = AX_VX;
  run r = episode(&vc, 4.5);
  assert_int_equal(r.rc, MCP_OK);
  print_message("est rms %g %g %g %g %g %g\n", r.vs.est_rms[0], r.vs.est_rms[1], r.vs.est_rms[2],
                r.vs.est_rms[3], r.vs.est_rms[4], r.vs.est_rms[5]);
  for (int k = 0; k < 6; k++)
    if (k != 3) assert_true(r.vs.est_rms[k] < 1e-12);
  assert_true(r.vs.est_rms[3] > 0.02 && r.vs.est_rms[3] < 0.1);
}

/* --contact-base: a 1 cm height error puts stance feet inside or above
 * the planner's ground; the contact-consistent base puts them on it (the
 * estimate's z error falls with it). With a map error alone (the estimate
 * exact) it moves nothing: the map's part is the ground fix's. */
static void test_contact_base_rests_the_feet(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err.state_pos = 0.01, .state_error_axes = AX_Z, .diagnose = 1, .seed = 9};
  run off = episode(&vc, 4.5);
  vc.contact_base = 1;
  run on = episode(&vc, 4.5);
  print_message(
      "feet off the ground: %d of %d cycles raw, %d with the fix (%d fixes); "
      "z error %.4f -> %.4f m\n",
      off.vs.contact_inside + off.vs.contact_above, off.vs.cycles,
      on.vs.contact_inside + on.vs.contact_above, on.vs.est.base_fixes, off.vs.est_rms[1],
      on.vs.est_rms[1]);
  assert_true(off.vs.contact_inside + off.vs.contact_above > 3);
  assert_int_equal(on.vs.contact_inside + on.vs.contact_above, 0);
  assert_true(on.vs.est.base_fixes > on.vs.cycles / 2);
  assert_true(on.vs.est_rms[1] < 0.5 * off.vs.est_rms[1]);
  vc = (mcp_view_cfg){.err.terrain = 0.02, .ground_fix = 1, .seed = 9};
  run map = episode(&vc, 4.5);
  vc.contact_base = 1;
  run map_cb = episode(&vc, 4.5);
  assert_int_equal(map_cb.vs.est.base_fixes, 0);
  assert_true(same_result(&map.res, &map_cb.res));
}

/* --leg-velocity: with a velocity error on vx and vz, a stance foot that
 * stands still gives them back far better than the report. */
static void test_leg_velocity(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err.state_vel = 0.05, .state_error_axes = AX_VX | AX_VZ, .diagnose = 1};
  vc.seed = 3;
  run off = episode(&vc, 4.5);
  vc.leg_velocity = 1;
  run on = episode(&vc, 4.5);
  print_message("vz error %.4f -> %.4f m/s (%d fixes), vx %.4f -> %.4f\n", off.vs.est_rms[4],
                on.vs.est_rms[4], on.vs.est.velocity_fixes, off.vs.est_rms[3], on.vs.est_rms[3]);
  assert_true(on.vs.est.velocity_fixes > on.vs.cycles / 2);
  assert_true(on.vs.est_rms[4] < 0.7 * off.vs.est_rms[4]);
}

/* --state-filter-axes: the filter acts on the coordinates named, and
 * leaves the others as reported. An x error alone (x hardly changes the
 * dynamics, so the model predicts it well): filtered on x its error falls,
 * filtered on vz only it stays the report's. */
static void test_state_filter_axes(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err.state_pos = 0.01, .state_error_axes = AX_X, .diagnose = 1, .seed = 5};
  vc.state_filter = 0.8;
  vc.state_filter_axes = AX_VZ; /* not the one in error */
  run other = episode(&vc, 4.5);
  vc.state_filter_axes = AX_X;
  run on_x = episode(&vc, 4.5);
  print_message("x error %.4f filtered elsewhere, %.4f filtered on x\n", other.vs.est_rms[0],
                on_x.vs.est_rms[0]);
  assert_true(other.vs.est_rms[0] > 0.007);
  assert_true(on_x.vs.est_rms[0] < 0.7 * other.vs.est_rms[0]);
  /* Filtered elsewhere, the other coordinates stay within what the
   * filter's own (exact) prediction moves them: z, pitch exact. */
  assert_true(other.vs.est_rms[1] < 1e-9 && other.vs.est_rms[2] < 1e-9);
}

/* --state-kalman: under the full state error (1 cm, 0.01 rad; 0.05 m/s,
 * rad/s) the filter's estimate of the base beats the report several
 * times over on the coordinates that cost runs (vx, pitch; z with the
 * contact-consistent base), every cycle after the first. */
static void test_state_kalman(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err = {.state_pos = 0.01, .state_vel = 0.05}, .contact_base = 1};
  vc.diagnose = 1;
  vc.seed = 12;
  run raw = episode(&vc, 6);
  vc.state_kalman = 0.3;
  run kf = episode(&vc, 6);
  print_message("vx %.4f -> %.4f m/s, pitch %.4f -> %.4f rad, z %.4f -> %.4f m (%d updates, %d cycles)\n",
                raw.vs.est_rms[3], kf.vs.est_rms[3], raw.vs.est_rms[2], kf.vs.est_rms[2],
                raw.vs.est_rms[1], kf.vs.est_rms[1], kf.vs.est.kalman_updates, kf.vs.cycles);
  assert_int_equal(kf.rc, MCP_OK);
  assert_int_equal(raw.vs.est.kalman_updates, 0);
  assert_true(kf.vs.est.kalman_updates >= kf.vs.cycles - 2);
  assert_true(kf.vs.est_rms[3] < 0.6 * raw.vs.est_rms[3]);
  assert_true(kf.vs.est_rms[2] < 0.6 * raw.vs.est_rms[2]);
  /* Deterministic: the same seed, the same estimate. */
  run again = episode(&vc, 6);
  assert_true(same_result(&kf.res, &again.res));
  assert_true(again.vs.est_rms[3] == kf.vs.est_rms[3]);
}

/* A cycle allocates nothing: with every option on, the view's episode
 * allocates what the plain episode does (its wall-time storage), no more. */
static void test_cycles_allocate_nothing(void **st) {
  (void)st;
  run plain = episode(NULL, 3);
  mcp_view_cfg vc = {
      .err = {.terrain = 0.02, .terrain_fresh = 1, .state_pos = 0.005, .state_vel = 0.02, .model = 0.1},
      .map_fusion = 1,
      .ground_fix = 1,
      .edge_margin = 0.02,
      .world_samples = 2,
      .state_filter = 0.5,
      .state_filter_axes = AX_X | AX_VX | AX_VZ,
      .contact_base = 1,
      .leg_velocity = 1,
      .state_kalman = 0.3,
      .diagnose = 1,
      .seed = 4,
  };
  run all = episode(&vc, 3);
  assert_int_equal(all.rc, MCP_OK);
  assert_true(all.vs.cycles == all.res.cycles && all.res.cycles > 3);
  assert_int_equal(all.allocs, plain.allocs);
}

/* Refusals name the flag. */
static void test_bad_views_are_refused(void **st) {
  (void)st;
  mcp_world_cfg wc = {"biped2d", "gaps", 3, NULL};
  char why[256];
  mcp_world *w = tview_world(&wc);
  /* nothing to fuse without a fresh map error */
  tview_refused(w, &wc, (mcp_view_cfg){.map_fusion = 1}, "--map-fusion");
  tview_refused(w, &wc, (mcp_view_cfg){.err.model = 1.5}, "--model-error");
  tview_refused(w, &wc, (mcp_view_cfg){.world_samples = MCP_MAX_SAMPLES + 1}, "--world-samples");
  tview_refused(w, &wc, (mcp_view_cfg){.state_filter = 1}, "--state-filter");
  tview_refused(w, &wc, (mcp_view_cfg){.state_kalman = -1}, "--state-kalman");
  /* A world that refused a map keeps its old one. */
  /* Zeroed first: the lists' unused tails are compared too. */
  static mtf_terrain t, back;
  memset(&t, 0, sizeof t);
  memset(&back, 0, sizeof back);
  assert_int_equal(mcp_world_terrain_data(w, &t), MCP_OK);
  static mtf_terrain bad;
  bad = t;
  bad.platform[1].x0 = bad.platform[0].x0 - 1; /* out of order */
  assert_int_not_equal(mcp_world_set_terrain(w, &bad, why, sizeof why), MCP_OK);
  assert_int_equal(mcp_world_terrain_data(w, &back), MCP_OK);
  assert_memory_equal(&t, &back, sizeof t);
  assert_false(mcp_view_needed(&(mcp_view_cfg){0}));
  mcp_world_free(w);
}

/* Model error: f = 0 changes nothing, the same seed the same world, and a
 * perturbed world walks differently; out of range is refused. */
static void test_perturb(void **st) {
  (void)st;
  mcp_world_cfg wc = {"biped2d", "flat", 1, NULL};
  char why[256];
  mcp_world *w = tview_world(&wc);
  assert_int_equal(mcp_world_perturb(w, 0, 7, why, sizeof why), MCP_OK);
  assert_int_equal(mcp_world_perturb(w, 0.95, 7, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(mcp_world_perturb(w, NAN, 7, why, sizeof why), MCP_ERR_ARG);
  double x[3];
  for (int k = 0; k < 3; k++) {
    mcp_world *u = tview_world(&wc);
    if (k) assert_int_equal(mcp_world_perturb(u, 0.3, 7, why, sizeof why), MCP_OK);
    const mcp_domain *d = mcp_world_domain(u);
    static _Alignas(64) unsigned char s[4096];
    mcp_world_start(u, s);
    mcp_features f;
    memset(&f, 0, sizeof f);
    assert_int_equal(d->advance(d->ctx, s, d->default_action, 1.2, &f), MCP_OK);
    mcp_obs o;
    d->observe(d->ctx, s, &o);
    x[k] = o.x;
    mcp_world_free(u);
  }
  assert_true(x[1] == x[2]); /* the same seed, the same world */
  assert_true(x[0] != x[1]); /* and not the nominal one */
  mcp_world_free(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_view_is_the_world),
      cmocka_unit_test(test_errors_are_seeded),
      cmocka_unit_test(test_ground_fix_meets_the_feet),
      cmocka_unit_test(test_state_error_axes),
      cmocka_unit_test(test_contact_base_rests_the_feet),
      cmocka_unit_test(test_leg_velocity),
      cmocka_unit_test(test_state_filter_axes),
      cmocka_unit_test(test_state_kalman),
      cmocka_unit_test(test_cycles_allocate_nothing),
      cmocka_unit_test(test_bad_views_are_refused),
      cmocka_unit_test(test_perturb),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
