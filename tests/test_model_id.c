/* Model error's planner side on the planar biped: the world's parameters
 * set in place (mcp_world_set_params) agree with model error's draws and
 * allocate nothing; the diagnoses (--model-error-only, --model-known) do
 * what they say; the online identification (--model-id,
 * src/runtime/model_id.c) makes the planner's one-cycle prediction better,
 * is deterministic, allocates nothing a cycle and is refused by its flag
 * where it cannot run. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/planner.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "runtime/model_id.h"
#include "support/alloc.h"
#include "support/view.h"

static mcp_world *open_gaps(void) {
  mcp_world_cfg wc = {"biped2d", "gaps", 3, NULL};
  return tview_world(&wc);
}

/* The state after `cycles` cycles of walking from the start. */
static void walk(mcp_world *w, int cycles, void *state) {
  const mcp_domain *d = mcp_world_domain(w);
  mcp_world_start(w, state);
  for (int c = 0; c < cycles; c++) {
    mcp_features f;
    memset(&f, 0, sizeof f);
    assert_int_equal(d->advance(d->ctx, state, d->default_action, d->cycle, &f), MCP_OK);
  }
}

static _Alignas(64) unsigned char sa[4096], sb[4096];

/* Set in place: all factors 1 is the nominal model bit for bit; model
 * error's factors set by hand give the perturbed world bit for bit;
 * refused factors leave the world as it was; nothing is allocated. */
static void test_set_params_in_place(void **st) {
  (void)st;
  mcp_world *a = open_gaps(), *b = open_gaps();
  size_t n = mcp_world_domain(a)->state_size;
  assert_int_equal(mcp_world_params(a), 9);
  assert_string_equal(mcp_world_param_name(a, 0), "body mass");
  assert_string_equal(mcp_world_param_name(a, 8), "friction");
  assert_null(mcp_world_param_name(a, 9));
  double one[MCP_MAX_PARAMS], f[MCP_MAX_PARAMS];
  for (int k = 0; k < MCP_MAX_PARAMS; k++) one[k] = 1.0;
  char why[256];
  test_alloc_counts before = test_alloc_get();
  assert_int_equal(mcp_world_set_params(b, one, why, sizeof why), MCP_OK);
  assert_int_equal(test_alloc_since(before), 0);
  walk(a, 10, sa);
  walk(b, 10, sb);
  assert_memory_equal(sa, sb, n);
  /* mcp_world_perturb draws exactly these factors. */
  assert_int_equal(mcp_world_model_factors(b, 0.2, 77, f), MCP_OK);
  for (int k = 0; k < 9; k++) assert_true(f[k] >= 0.8 && f[k] <= 1.2 && f[k] != 1.0);
  assert_int_equal(mcp_world_perturb(a, 0.2, 77, why, sizeof why), MCP_OK);
  assert_int_equal(mcp_world_set_params(b, f, why, sizeof why), MCP_OK);
  walk(a, 10, sa);
  walk(b, 10, sb);
  assert_memory_equal(sa, sb, n);
  /* ... and differ from the nominal walk. */
  mcp_world *c = open_gaps();
  static _Alignas(64) unsigned char sc[4096];
  walk(c, 10, sc);
  assert_memory_not_equal(sa, sc, n);
  /* A refused factor changes nothing. */
  double bad[MCP_MAX_PARAMS];
  memcpy(bad, one, sizeof bad);
  bad[2] = 0.0;
  assert_int_equal(mcp_world_set_params(b, bad, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "leg length stiffness"));
  bad[2] = NAN;
  assert_int_equal(mcp_world_set_params(b, bad, why, sizeof why), MCP_ERR_CONFIG);
  walk(b, 10, sb);
  assert_memory_equal(sa, sb, n);
  /* Back to nominal: the nominal walk again. */
  assert_int_equal(mcp_world_set_params(b, one, why, sizeof why), MCP_OK);
  walk(b, 10, sb);
  assert_memory_equal(sb, sc, n);
  mcp_world_free(a);
  mcp_world_free(b);
  mcp_world_free(c);
}

/* --model-error-only K: model error's draw for parameter K alone. */
static void test_one_parameter_alone(void **st) {
  (void)st;
  mcp_world *a = open_gaps(), *b = open_gaps();
  double f[MCP_MAX_PARAMS], all[MCP_MAX_PARAMS];
  int np = 0;
  char why[256];
  assert_int_equal(mcp_mid_perturb_truth(a, 0.2, 5, 3, f, &np, why, sizeof why), MCP_OK);
  assert_int_equal(np, 9);
  assert_int_equal(mcp_world_model_factors(b, 0.2, 5, all), MCP_OK);
  for (int k = 0; k < np; k++) assert_true(f[k] == (k == 2 ? all[2] : 1.0));
  assert_int_equal(mcp_world_set_params(b, f, why, sizeof why), MCP_OK);
  size_t n = mcp_world_domain(a)->state_size;
  walk(a, 8, sa);
  walk(b, 8, sb);
  assert_memory_equal(sa, sb, n);
  /* Every parameter (only 0) is mcp_world_perturb's world. */
  mcp_world *c = open_gaps(), *d = open_gaps();
  assert_int_equal(mcp_mid_perturb_truth(c, 0.2, 5, 0, f, &np, why, sizeof why), MCP_OK);
  for (int k = 0; k < np; k++) assert_true(f[k] == all[k]);
  assert_int_equal(mcp_world_perturb(d, 0.2, 5, why, sizeof why), MCP_OK);
  walk(c, 8, sa);
  walk(d, 8, sb);
  assert_memory_equal(sa, sb, n);
  assert_int_equal(mcp_mid_perturb_truth(c, 0.2, 5, 10, f, &np, why, sizeof why),
                   MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--model-error-only"));
  mcp_world_free(a);
  mcp_world_free(b);
  mcp_world_free(c);
  mcp_world_free(d);
}

/* An episode of `kind` on a terrain (gaps seed 3, or flat where the blind
 * walker must not fall) through a view with `vc`. */
typedef tview_run run;

static run episode_on(const char *terrain, uint64_t tseed, const mcp_view_cfg *vc,
                      mcp_planner_kind kind, double seconds) {
  mcp_planner_cfg pc;
  mcp_planner_cfg_default(&pc, kind);
  pc.budget = 6;
  pc.seed = 11;
  return tview_episode(terrain, tseed, vc, &pc, seconds);
}

static run episode(const mcp_view_cfg *vc, mcp_planner_kind kind, double seconds) {
  return episode_on("gaps", 3, vc, kind, seconds);
}

/* --model-known: the planner's one-cycle prediction is exact again. */
static void test_known_model_predicts_exactly(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err.model = 0.2, .seed = 8, .diagnose = 1};
  run off = episode(&vc, MCP_PLANNER_BLIND, 6);
  vc.model_known = 1;
  run known = episode(&vc, MCP_PLANNER_BLIND, 6);
  print_message("prediction x %.2e m, vx %.2e m/s nominal; %.2e, %.2e told the world's\n",
                off.vs.pred_x_rms, off.vs.pred_vx_rms, known.vs.pred_x_rms,
                known.vs.pred_vx_rms);
  assert_true(off.vs.pred_x_rms > 1e-4);
  assert_true(known.vs.pred_x_rms == 0 && known.vs.pred_vx_rms == 0);
}

/* --model-id: the ensemble moved toward what the robot did brings the
 * planner's one-cycle prediction closer to the world's than the nominal
 * model's (here 8x closer in x, 10x in speed; 2x required), and its estimate
 * closer to the world's factors than the prior's spread (F / sqrt 3 RMS);
 * the same seeds give the same run; a cycle allocates nothing the plain
 * view does not; its simulation is counted. The particle filter
 * (--model-id-pf) runs too, and resamples. */
static void test_identification_predicts_better(void **st) {
  (void)st;
  mcp_view_cfg vc = {.err.model = 0.2};
  /* mcplan-run --terrain flat --terrain-seed 4 --seed 4's world (the
   * errors' seed stream of opts.c). */
  vc.seed = mcp_rng_derive(4, 3);
  vc.diagnose = 1;
  run off = episode_on("flat", 4, &vc, MCP_PLANNER_BLIND, 15);
  vc.model_id = 16;
  run id = episode_on("flat", 4, &vc, MCP_PLANNER_BLIND, 15);
  run again = episode_on("flat", 4, &vc, MCP_PLANNER_BLIND, 15);
  vc.model_id_pf = 1;
  run pf = episode_on("flat", 4, &vc, MCP_PLANNER_BLIND, 15);
  vc.model_id_pf = 0;
  print_message(
      "prediction x %.2e m, vx %.2e m/s nominal; %.2e, %.2e identified "
      "(estimate off by %.3f RMS, %.3f at most; %.1f s simulated); particle "
      "filter %.2e, %.2e (%d resamplings)\n",
      off.vs.pred_x_rms, off.vs.pred_vx_rms, id.vs.pred_x_rms, id.vs.pred_vx_rms,
      id.vs.id_err_rms, id.vs.id_err_max, id.vs.est.id_sim_seconds, pf.vs.pred_x_rms,
      pf.vs.pred_vx_rms, pf.vs.est.id_resamples);
  assert_int_equal(id.rc, MCP_OK);
  assert_true(id.res.success);
  assert_true(id.vs.pred_x_rms < 0.5 * off.vs.pred_x_rms);
  assert_true(id.vs.pred_vx_rms < 0.5 * off.vs.pred_vx_rms);
  assert_true(id.vs.id_err_rms < 0.2 / sqrt(3.0));
  assert_int_equal(id.vs.est.id_updates, id.res.cycles - 1);
  assert_true(fabs(id.vs.est.id_sim_seconds - 16 * 0.3 * id.vs.est.id_updates) < 1e-6);
  assert_int_equal(id.vs.est.id_resamples, 0);
  assert_int_equal(id.allocs, off.allocs);
  assert_true(id.res.distance == again.res.distance && id.vs.id_err_rms == again.vs.id_err_rms);
  assert_int_equal(pf.rc, MCP_OK);
  assert_true(pf.vs.est.id_resamples > 0);
  assert_true(pf.vs.pred_x_rms < off.vs.pred_x_rms);
  assert_int_equal(pf.allocs, off.allocs);
  /* Velocity noise allowed for (the planner's noise model) widens the
   * comparison: another estimate, another prediction. */
  vc.model_id_noise = 0.015;
  run noisy = episode_on("flat", 4, &vc, MCP_PLANNER_BLIND, 15);
  vc.model_id_noise = 0;
  assert_true(noisy.vs.id_err_rms != id.vs.id_err_rms);
  assert_true(noisy.vs.pred_x_rms != id.vs.pred_x_rms);
  /* The planner on the estimate, and sampled worlds drawn from the bank. */
  vc.world_samples = 2;
  run mcds = episode(&vc, MCP_PLANNER_MCDS, 3);
  assert_int_equal(mcds.rc, MCP_OK);
  mcp_view_cfg plain = {.err.model = 0.2, .seed = 8, .diagnose = 1, .world_samples = 2};
  assert_int_equal(mcds.allocs, episode(&plain, MCP_PLANNER_MCDS, 3).allocs);
}

/* Refusals name the flag. */
static void test_refusals(void **st) {
  (void)st;
  mcp_world *w = open_gaps();
  mcp_world_cfg wc = {"biped2d", "gaps", 3, NULL};
  tview_refused(w, &wc, (mcp_view_cfg){.model_id = MCP_MID_MAX + 1}, "--model-id");
  tview_refused(w, &wc, (mcp_view_cfg){.model_known = 1}, "--model-known");
  tview_refused(w, &wc, (mcp_view_cfg){.model_only = 2}, "--model-error-only");
  mcp_world_free(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_set_params_in_place),
      cmocka_unit_test(test_one_parameter_alone),
      cmocka_unit_test(test_known_model_predicts_exactly),
      cmocka_unit_test(test_identification_predicts_better),
      cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
