/* The planner's estimator (src/runtime/estimate.c) on the planar biped,
 * as the daemon drives it: its noise model is its own (--est-pos gives
 * the same estimates as the error it stands for, and none without either:
 * the report as it is), re-measured maps are fused to their mean and a
 * restart forgets them, a refused estimate keeps last cycle's state, a
 * cycle allocates nothing, what it cannot do on a world is refused by its
 * flag, and --edge-margin's map keeps its edges off the gaps but never
 * past a stance foot; --foot-fusion measures the ground under the feet
 * from the reports where the filtered estimate cannot. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/estimate.h"
#include "mcplan/portable.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"
#include "support/alloc.h"
#include "support/world.h"

/* The truth (its world, domain and state) and the planner's model. */
typedef struct rig {
  tworld t;
  mcp_world *model;
} rig;

/* The truth and the planner's model, both biped2d on flat ground, and
 * the truth's state at the start. */
static void rig_open(rig *r) {
  assert_int_equal(tworld_open(&r->t, "flat", 3), 0);
  char why[256];
  mcp_world_cfg wc = {"biped2d", "flat", 3, NULL};
  r->model = mcp_world_create(&wc, why, sizeof why);
  if (!r->model) fail_msg("%s", why);
}

static void rig_close(rig *r) {
  tworld_free(&r->t);
  mcp_world_free(r->model);
}

/* The estimator on the rig's model with `vc` and `map` (NULL: the
 * model's own), or the test fails with the reason. */
static mcp_est *est_open(rig *r, const mcp_view_cfg *vc, const mtf_terrain *map) {
  char why[256];
  mcp_est *e = mcp_est_open(r->model, vc, map, NULL, 0, why, sizeof why);
  if (!e) fail_msg("%s", why);
  return e;
}

/* A biped2d portable state's base moved by dx, dz (m) and dvx, dvz (m/s),
 * and the feet with it (q[0, 1] body x, z, q[3..6] the feet, mem[8, 9]
 * their grip points). */
static void shift_report(mcp_portable *p, double dx, double dz, double dvx, double dvz) {
  for (int i = 0; i < 2; i++) {
    p->q[3 + 2 * i] += dx;
    p->q[4 + 2 * i] += dz;
    p->v[3 + 2 * i] += dvx;
    p->v[4 + 2 * i] += dvz;
    if (p->nmem >= 10) p->mem[8 + i] += dx;
  }
  p->q[0] += dx;
  p->q[1] += dz;
  p->v[0] += dvx;
  p->v[1] += dvz;
}

/* The truth's state as a robot reports it: its base and feet moved by a
 * fixed, cycle-dependent error of about 1 cm and 0.05 m/s, so two runs
 * see the same reports. */
static void report(rig *r, int c, mcp_portable *p) {
  assert_int_equal(mcp_world_export(r->t.world, r->t.state, p), MCP_OK);
  shift_report(p, 0.004 * sin(c), 0.008 * cos(1.3 * c), 0.04 * cos(c), 0.03 * sin(2.1 * c));
}

/* N cycles of estimator `e` on the rig's walk (the default action); the
 * planner's states into out[c] (state_size bytes each). */
static void cycles(rig *r, mcp_est *e, int n, unsigned char *out) {
  mcp_world_start(r->t.world, r->t.state);
  int a = r->t.dom->default_action;
  for (int c = 0; c < n; c++) {
    mcp_portable p;
    report(r, c, &p);
    assert_true(mcp_est_report(e, &p, NULL) >= 0);
    assert_int_equal(mcp_est_commit(e, a), MCP_OK);
    memcpy(out + (size_t)c * r->t.dom->state_size, mcp_est_state(e), r->t.dom->state_size);
    mcp_features f;
    memset(&f, 0, sizeof f);
    assert_int_equal(r->t.dom->advance(r->t.dom->ctx, r->t.state, a, r->t.dom->cycle, &f), MCP_OK);
  }
}

enum { N = 8 };

/* --est-pos/--est-vel are the error flags' stand-in: the same estimates
 * bit for bit; with neither, the estimator has no noise model and its
 * contact base leaves the report as it is. */
static void test_noise_model_is_its_own(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  size_t sz = r.t.dom->state_size;
  /* Four runs' states: told, own, none and the raw imports. */
  unsigned char *a = malloc(4 * N * sz), *b = a + N * sz, *c = b + N * sz, *raw = c + N * sz;
  assert_non_null(a);
  mcp_view_cfg told = {.seed = 4, .contact_base = 1, .leg_velocity = 1, .state_kalman = 0.3};
  told.err.state_pos = 0.01;
  told.err.state_vel = 0.05;
  mcp_view_cfg own = {.seed = 4, .contact_base = 1, .leg_velocity = 1, .state_kalman = 0.3};
  own.est_pos = 0.01;
  own.est_vel = 0.05;
  mcp_est *ea = est_open(&r, &told, NULL);
  cycles(&r, ea, N, a);
  mcp_est_stats sa;
  mcp_est_stats_get(ea, &sa);
  mcp_est_free(ea);
  mcp_est *eb = est_open(&r, &own, NULL);
  cycles(&r, eb, N, b);
  mcp_est_free(eb);
  assert_int_equal(memcmp(a, b, N * sz), 0);
  print_message("estimates: %d cycles, %d Kalman updates, %d base fixes, %d velocity fixes\n",
                sa.cycles, sa.kalman_updates, sa.base_fixes, sa.velocity_fixes);
  assert_int_equal(sa.cycles, N);
  assert_true(sa.kalman_updates >= N - 1);
  assert_true(sa.base_fixes > 0);
  /* The estimator acted: the same reports without it import as they are. */
  mcp_view_cfg none = {.seed = 4, .contact_base = 1};
  mcp_est *ec = est_open(&r, &none, NULL);
  cycles(&r, ec, N, c);
  mcp_est_stats sc;
  mcp_est_stats_get(ec, &sc);
  mcp_est_free(ec);
  mcp_world_start(r.t.world, r.t.state);
  for (int k = 0; k < N; k++) {
    mcp_portable p;
    report(&r, k, &p);
    assert_int_equal(mcp_world_import(r.model, &p, raw + (size_t)k * sz), MCP_OK);
    mcp_features f;
    memset(&f, 0, sizeof f);
    r.t.dom->advance(r.t.dom->ctx, r.t.state, r.t.dom->default_action, r.t.dom->cycle, &f);
  }
  assert_int_equal(memcmp(c, raw, N * sz), 0);
  assert_int_equal(sc.base_fixes, 0);
  assert_true(memcmp(a, raw, N * sz) != 0);
  free(a);
  rig_close(&r);
}

/* Fusion: the planner's map is the mean of the maps measured since the
 * run's first; a restart starts it anew; the model takes the map at the
 * commit. Nothing allocated by maps, reports or commits. */
static void test_fusion_and_restart(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  mtf_terrain truth, m1, m2, got;
  assert_int_equal(mcp_world_terrain_data(r.t.world, &truth), MCP_OK);
  m1 = truth;
  m2 = truth;
  for (int i = 0; i < truth.n_platforms; i++) {
    m1.platform[i].z += 0.01;
    m2.platform[i].z -= 0.01;
  }
  mcp_view_cfg vc = {.seed = 4, .map_fusion = 1, .err.terrain = 0.01, .err.terrain_fresh = 1};
  mcp_est *e = est_open(&r, &vc, &truth);
  mcp_portable p;
  assert_int_equal(mcp_world_export(r.t.world, r.t.state, &p), MCP_OK);
  test_alloc_counts t0 = test_alloc_get();
  assert_int_equal(mcp_est_map(e, &m1), MCP_OK);
  assert_int_equal(mcp_est_map(e, &m2), MCP_OK);
  const mtf_terrain *seen = mcp_est_seen(e);
  for (int i = 0; i < truth.n_platforms; i++)
    assert_true(fabs(seen->platform[i].z - truth.platform[i].z) < 1e-12);
  assert_true(mcp_est_report(e, &p, NULL) >= 0);
  assert_int_equal(mcp_est_commit(e, r.t.dom->default_action), MCP_OK);
  assert_int_equal(test_alloc_since(t0), 0);
  assert_int_equal(mcp_world_terrain_data(r.model, &got), MCP_OK);
  for (int i = 0; i < truth.n_platforms; i++)
    assert_true(fabs(got.platform[i].z - truth.platform[i].z) < 1e-12);
  /* A new run on m1: the sums forgotten, the next map is its own mean. */
  assert_int_equal(mcp_est_restart(e, &m1), MCP_OK);
  assert_int_equal(mcp_est_map(e, &m2), MCP_OK);
  seen = mcp_est_seen(e);
  for (int i = 0; i < truth.n_platforms; i++)
    assert_true(seen->platform[i].z == m2.platform[i].z);
  mcp_est_free(e);
  rig_close(&r);
}

/* Fusion of a map with boxes (Cassie's obstacles, measured off): each box's
 * centre and heading is the mean of its measurements, its sizes the map's;
 * a map with another number of boxes is another layout, fused anew. */
static void test_fusion_of_boxes(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  mtf_terrain truth, m[3];
  assert_int_equal(mcp_world_terrain_data(r.t.world, &truth), MCP_OK);
  truth.n_boxes = 2;
  truth.box[0] = (mtf_box){3.0, 0.5, 0.3, 0.2, 0.4, 0.5};
  truth.box[1] = (mtf_box){6.0, -0.5, -1.0, 0.3, 0.3, 0.5};
  /* three measurements whose errors sum to zero */
  const double d[3][3] = {{0.05, -0.02, 0.1}, {-0.03, 0.06, -0.04}, {-0.02, -0.04, -0.06}};
  for (int k = 0; k < 3; k++) {
    m[k] = truth;
    for (int i = 0; i < 2; i++) {
      m[k].box[i].x += d[k][0];
      m[k].box[i].y += d[k][1];
      m[k].box[i].yaw += d[k][2];
      m[k].box[i].hx += 0.01 * k; /* a size the map gives: not averaged */
    }
  }
  mcp_view_cfg vc = {.seed = 4, .map_fusion = 1, .err.terrain = 0.05, .err.terrain_fresh = 1};
  mcp_est *e = est_open(&r, &vc, &truth);
  test_alloc_counts t0 = test_alloc_get();
  assert_int_equal(mcp_est_map(e, &m[0]), MCP_OK);
  const mtf_terrain *seen = mcp_est_seen(e);
  assert_true(seen->box[0].x == m[0].box[0].x);
  assert_int_equal(mcp_est_map(e, &m[1]), MCP_OK);
  assert_true(fabs(seen->box[1].y - (truth.box[1].y + 0.02)) < 1e-12);
  assert_int_equal(mcp_est_map(e, &m[2]), MCP_OK);
  assert_int_equal(test_alloc_since(t0), 0);
  for (int i = 0; i < 2; i++) {
    assert_true(fabs(seen->box[i].x - truth.box[i].x) < 1e-12);
    assert_true(fabs(seen->box[i].y - truth.box[i].y) < 1e-12);
    assert_true(fabs(seen->box[i].yaw - truth.box[i].yaw) < 1e-12);
    assert_true(seen->box[i].hx == m[2].box[i].hx);
  }
  /* one box fewer: another layout, its own mean */
  mtf_terrain other = m[0];
  other.n_boxes = 1;
  assert_int_equal(mcp_est_map(e, &other), MCP_OK);
  assert_true(seen->box[0].x == other.box[0].x && seen->n_boxes == 1);
  mcp_est_free(e);
  rig_close(&r);
}

/* --margin-shrink: the margin covers the fused map's error, which falls as
 * 1 / sqrt(n) with n maps averaged; without it the margin stays the one
 * sized for one measurement; without fusion and a margin it is refused. */
static void test_margin_shrinks_with_fusion(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  mtf_terrain truth;
  assert_int_equal(mcp_world_terrain_data(r.t.world, &truth), MCP_OK);
  mcp_view_cfg vc = {.seed = 4,
                     .map_fusion = 1,
                     .edge_margin = 0.1,
                     .margin_shrink = 1,
                     .err.terrain = 0.05,
                     .err.terrain_fresh = 1};
  mcp_view_cfg fixed = vc;
  fixed.margin_shrink = 0;
  mcp_est *e = est_open(&r, &vc, &truth), *f = est_open(&r, &fixed, &truth);
  assert_true(mcp_est_margin(e) == 0.1); /* no map fused yet */
  test_alloc_counts t0 = test_alloc_get();
  for (int k = 1; k <= 9; k++) {
    assert_int_equal(mcp_est_map(e, &truth), MCP_OK);
    assert_int_equal(mcp_est_map(f, &truth), MCP_OK);
    assert_true(fabs(mcp_est_margin(e) - 0.1 / sqrt((double)k)) < 1e-15);
    assert_true(mcp_est_margin(f) == 0.1);
  }
  assert_int_equal(test_alloc_since(t0), 0);
  assert_true(fabs(mcp_est_margin(e) - 0.1 / 3.0) < 1e-15);
  /* a new run forgets the maps: the margin is one measurement's again */
  assert_int_equal(mcp_est_restart(e, &truth), MCP_OK);
  assert_true(mcp_est_margin(e) == 0.1);
  mcp_est_free(e);
  mcp_est_free(f);
  char why[256];
  for (int k = 0; k < 2; k++) {
    mcp_view_cfg bad = vc;
    if (k == 0) bad.map_fusion = 0;
    if (k == 1) bad.edge_margin = 0;
    assert_null(mcp_est_open(r.model, &bad, &truth, NULL, 0, why, sizeof why));
    assert_non_null(strstr(why, "--margin-shrink needs --map-fusion and --edge-margin"));
  }
  rig_close(&r);
}

/* A report the model cannot hold is refused (1), counted, and the state
 * stays last cycle's. */
static void test_refused_keeps_the_last(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  mcp_view_cfg vc = {.seed = 4, .state_kalman = 0.3, .est_pos = 0.01};
  mcp_est *e = est_open(&r, &vc, NULL);
  mcp_portable p;
  assert_int_equal(mcp_world_export(r.t.world, r.t.state, &p), MCP_OK);
  assert_int_equal(mcp_est_report(e, &p, NULL), 0);
  assert_int_equal(mcp_est_commit(e, r.t.dom->default_action), MCP_OK);
  size_t sz = r.t.dom->state_size;
  unsigned char *keep = malloc(sz);
  assert_non_null(keep);
  memcpy(keep, mcp_est_state(e), sz);
  mcp_portable bad = p;
  bad.mem[0] = 2.0; /* a gait phase outside [0, 1) */
  assert_int_equal(mcp_est_report(e, &bad, NULL), 1);
  assert_int_equal(memcmp(keep, mcp_est_state(e), sz), 0);
  mcp_est_stats s;
  mcp_est_stats_get(e, &s);
  assert_int_equal(s.import_refused, 1);
  free(keep);
  mcp_est_free(e);
  rig_close(&r);
}

/* Each method that needs what a world lacks is refused by its flag. */
static void test_refusals_name_the_flag(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  static const struct {
    mcp_view_cfg vc;
    const char *flag;
  } refused[] = {
      {{.seed = 4, .state_filter = 1.5}, "--state-filter"},
      {{.seed = 4, .model_known = 1, .err.model = 0.1}, "--model-known"},
      {{.seed = 4, .model_only = 1}, "--model-error-only"},
  };
  for (size_t k = 0; k < sizeof refused / sizeof refused[0]; k++) {
    char why[256] = "";
    assert_null(mcp_est_open(r.model, &refused[k].vc, NULL, NULL, 0, why, sizeof why));
    if (!strstr(why, refused[k].flag)) fail_msg("%s: \"%s\"", refused[k].flag, why);
  }
  mcp_view_cfg ok = {.seed = 4, .ground_fix = 1};
  assert_true(mcp_est_needed(&ok));
  mcp_view_cfg off = {.seed = 4, .err.state_pos = 0.01};
  assert_false(mcp_est_needed(&off));
  mcp_est_free(est_open(&r, &ok, NULL));
  char why[256] = "";
  /* Bias states belong to the Kalman filter. */
  mcp_view_cfg kb = {.seed = 4, .state_kalman_bias = 0.1};
  kb.err.state_vel = 0.05;
  assert_null(mcp_est_open(r.model, &kb, NULL, NULL, 0, why, sizeof why));
  assert_non_null(strstr(why, "--state-kalman-bias needs --state-kalman"));
  kb.state_kalman = 0.3;
  kb.state_kalman_bias = 11;
  assert_null(mcp_est_open(r.model, &kb, NULL, NULL, 0, why, sizeof why));
  assert_non_null(strstr(why, "--state-kalman-bias"));
  /* The gate and the grid belong to the Kalman filter; the grid is one
   * identification, on a few parameters of the world's. */
  static const struct {
    mcp_view_cfg vc;
    const char *why;
  } kalman_only[] = {
      {{.seed = 4, .state_kalman_gate = 22.5}, "--state-kalman-gate needs --state-kalman"},
      {{.seed = 4, .model_id_grid = 5}, "--model-id-grid needs --state-kalman"},
      {{.seed = 4, .model_id_params = 1}, "--model-id-params needs --model-id-grid"},
      {{.seed = 4, .state_kalman = 0.3, .model_id_grid = 5, .model_id = 8},
       "--model-id-grid not with --model-id"},
      {{.seed = 4, .state_kalman = 0.3, .model_id_grid = 1}, "--model-id-grid 1: 2 to 9"},
      {{.seed = 4, .state_kalman = 0.3, .model_id_grid = 9, .model_id_params = 7},
       "at most 128 hypotheses"},
      {{.seed = 4, .state_kalman = 0.3, .model_id_grid = 3, .model_id_params = 1u << 12},
       "--model-id-params: biped2d has parameters 1 to 9"},
  };
  for (size_t k = 0; k < sizeof kalman_only / sizeof kalman_only[0]; k++) {
    mcp_view_cfg vc = kalman_only[k].vc;
    vc.err.state_vel = 0.05;
    why[0] = '\0';
    assert_null(mcp_est_open(r.model, &vc, NULL, NULL, 0, why, sizeof why));
    if (!strstr(why, kalman_only[k].why)) fail_msg("want \"%s\": \"%s\"", kalman_only[k].why, why);
  }
  rig_close(&r);
}

/* The estimate's mean error in vx (m/s) over cycles 20..n of a walk on
 * the rig whose world has a body 20 % heavier than the model's, reported
 * with N(0, 1 cm) / N(0, 5 cm/s) noise on the base (a fixed seed), by an
 * estimator configured `vc`; and its RMS. No allocation after the first
 * cycle. */
static double heavy_bias(rig *r, const mcp_view_cfg *vc, int n, double *rms) {
  char why[256];
  double f[16];
  int np = mcp_world_params(r->t.world);
  assert_true(np >= 1 && np <= 16);
  for (int k = 0; k < np; k++) f[k] = 1.0;
  f[0] = 1.2; /* body mass */
  assert_int_equal(mcp_world_set_params(r->t.world, f, why, sizeof why), MCP_OK);
  mcp_est *e = est_open(r, vc, NULL);
  mcp_rng g;
  mcp_rng_seed(&g, 77);
  mcp_world_start(r->t.world, r->t.state);
  int a = r->t.dom->default_action;
  double sum = 0, sum2 = 0;
  int m = 0;
  test_alloc_counts t0 = test_alloc_get();
  for (int c = 0; c < n; c++) {
    mcp_portable p, t;
    assert_int_equal(mcp_world_export(r->t.world, r->t.state, &t), MCP_OK);
    p = t;
    double dx = 0.01 * mcp_rng_normal(&g), dz = 0.01 * mcp_rng_normal(&g);
    double dvx = 0.05 * mcp_rng_normal(&g), dvz = 0.05 * mcp_rng_normal(&g);
    shift_report(&p, dx, dz, dvx, dvz);
    assert_true(mcp_est_report(e, &p, NULL) >= 0);
    assert_int_equal(mcp_est_commit(e, a), MCP_OK);
    if (c == 0) t0 = test_alloc_get();
    mcp_portable got;
    assert_int_equal(mcp_world_export(r->model, mcp_est_state(e), &got), MCP_OK);
    if (c >= 20) {
      double d = got.v[0] - t.v[0];
      sum += d;
      sum2 += d * d;
      m++;
    }
    mcp_features ft;
    memset(&ft, 0, sizeof ft);
    assert_int_equal(r->t.dom->advance(r->t.dom->ctx, r->t.state, a, r->t.dom->cycle, &ft), MCP_OK);
    assert_false(ft.terminal);
  }
  assert_int_equal(test_alloc_since(t0), 0);
  mcp_est_free(e);
  *rms = sqrt(sum2 / m);
  return sum / m;
}

/* --state-kalman-bias: with a model whose error pushes the same way every
 * cycle (a heavier body), the bias states take most of the estimate's
 * bias in vx away (QB = 0 is the plain filter: its code path is the one
 * from before the bias states, checked byte for byte on mcplan-run --json). */
static void test_bias_states_take_a_model_bias(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  mcp_view_cfg plain = {.seed = 4, .contact_base = 1, .state_kalman = 0.3};
  plain.est_pos = 0.01;
  plain.est_vel = 0.05;
  mcp_view_cfg with = plain;
  with.state_kalman_bias = 0.1;
  double r0, r1;
  double b0 = heavy_bias(&r, &plain, 100, &r0);
  double b1 = heavy_bias(&r, &with, 100, &r1);
  print_message("vx bias %.4f m/s (RMS %.4f) plain, %.4f (RMS %.4f) with bias states\n", b0, r0,
                b1, r1);
  assert_true(fabs(b0) > 0.004); /* the model error shows as a bias */
  assert_true(fabs(b1) < 0.5 * fabs(b0));
  rig_close(&r);
}

/* The RMS miss (m/s) of the model's one-cycle prediction of the forward
 * speed against the rig's world over its next n cycles of walking, each
 * from the world's own state, with parameters `th` (NULL: nominal); the
 * model is left nominal. */
static double predict_miss(rig *r, const double *th, int n) {
  char why[256];
  double one[16];
  for (int k = 0; k < 16; k++) one[k] = 1.0;
  assert_int_equal(mcp_world_set_params(r->model, th ? th : one, why, sizeof why), MCP_OK);
  const mcp_domain *dm = mcp_world_domain(r->model);
  void *s = aligned_alloc(64, (dm->state_size + 63) / 64 * 64);
  unsigned char *save = malloc(r->t.dom->state_size);
  assert_non_null(s);
  assert_non_null(save);
  memcpy(save, r->t.state, r->t.dom->state_size);
  int a = r->t.dom->default_action;
  double sum2 = 0;
  for (int c = 0; c < n; c++) {
    mcp_portable p, q, t;
    assert_int_equal(mcp_world_export(r->t.world, r->t.state, &p), MCP_OK);
    assert_int_equal(mcp_world_import(r->model, &p, s), MCP_OK);
    mcp_features f;
    memset(&f, 0, sizeof f);
    assert_int_equal(dm->advance(dm->ctx, s, a, dm->cycle, &f), MCP_OK);
    memset(&f, 0, sizeof f);
    assert_int_equal(r->t.dom->advance(r->t.dom->ctx, r->t.state, a, r->t.dom->cycle, &f), MCP_OK);
    assert_int_equal(mcp_world_export(r->model, s, &q), MCP_OK);
    assert_int_equal(mcp_world_export(r->t.world, r->t.state, &t), MCP_OK);
    sum2 += (q.v[0] - t.v[0]) * (q.v[0] - t.v[0]);
  }
  memcpy(r->t.state, save, r->t.dom->state_size);
  free(save);
  free(s);
  assert_int_equal(mcp_world_set_params(r->model, one, why, sizeof why), MCP_OK);
  return sqrt(sum2 / n);
}

/* --model-id-grid and --state-kalman-gate on the rig whose world has a
 * body 15 % heavier than the model's (between two of the grid's values,
 * 1.1 and 1.2), reported with N(0, 1 cm) / N(0, 5 cm/s) noise on the base:
 * one report is kicked by 0.5 m/s (cycle 60). With the gate it is taken
 * as it is (the filter restarts from it, the grid does not weigh it);
 * without it the kick is filtered (the estimate pulled back toward the
 * prediction) and weighed as evidence. After 100 cycles of walking the
 * grid's model predicts the world's forward speed a cycle ahead at least
 * four times as well as the nominal model, either way (walking on flat
 * ground shows the ratio of leg stiffness to mass better than either:
 * the grid takes some of the heavier body for a softer leg). No
 * allocation after the first cycle. */
static void test_grid_identifies_under_noise(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  char why[256];
  double f[16];
  int np = mcp_world_params(r.t.world);
  for (int k = 0; k < np; k++) f[k] = 1.0;
  f[0] = 1.15;
  assert_int_equal(mcp_world_set_params(r.t.world, f, why, sizeof why), MCP_OK);
  for (int gate = 0; gate <= 1; gate++) {
    mcp_view_cfg vc = {.seed = 4, .state_kalman = 0.3, .model_id_grid = 5, .est_model = 0.2};
    vc.est_pos = 0.01;
    vc.est_vel = 0.05;
    vc.state_kalman_gate = gate ? 22.5 : 0;
    mcp_est *e = est_open(&r, &vc, NULL);
    assert_int_equal(mcp_est_id_params(e), np);
    mcp_rng g;
    mcp_rng_seed(&g, 77);
    mcp_world_start(r.t.world, r.t.state);
    int a = r.t.dom->default_action;
    test_alloc_counts t0 = test_alloc_get();
    for (int c = 0; c < 100; c++) {
      mcp_portable p;
      assert_int_equal(mcp_world_export(r.t.world, r.t.state, &p), MCP_OK);
      double kick = c == 60 ? 0.5 : 0.0;
      shift_report(&p, 0.01 * mcp_rng_normal(&g), 0.01 * mcp_rng_normal(&g),
                   0.05 * mcp_rng_normal(&g) + kick, 0.05 * mcp_rng_normal(&g));
      double vx = p.v[0]; /* the report is filtered in place */
      assert_true(mcp_est_report(e, &p, NULL) >= 0);
      if (c == 60) {
        mcp_portable got;
        assert_int_equal(mcp_world_export(r.model, mcp_est_state(e), &got), MCP_OK);
        double off = fabs(got.v[0] - vx);
        print_message("gate %d: the kicked report's vx %.3f, the estimate %.3f\n", gate, vx,
                      got.v[0]);
        if (gate)
          assert_true(off < 1e-9);
        else
          assert_true(off > 0.1);
      }
      assert_int_equal(mcp_est_commit(e, a), MCP_OK);
      if (c == 0) t0 = test_alloc_get();
      mcp_features ft;
      memset(&ft, 0, sizeof ft);
      assert_int_equal(r.t.dom->advance(r.t.dom->ctx, r.t.state, a, r.t.dom->cycle, &ft), MCP_OK);
      assert_false(ft.terminal);
    }
    assert_int_equal(test_alloc_since(t0), 0);
    const double *th = mcp_est_id_estimate(e);
    mcp_est_stats es;
    mcp_est_stats_get(e, &es);
    print_message(
        "gate %d: body mass %.3f (world 1.15), leg stiffness %.3f (world 1); "
        "%d gated, %d weighings, %.1f s simulated\n",
        gate, th[0], th[2], es.kalman_gated, es.id_updates, es.id_sim_seconds);
    /* What the planner gets from it: the next 20 cycles predicted from
     * the world's own state, with the grid's parameters and with the
     * nominal ones, against the world. */
    double est[16];
    memcpy(est, th, sizeof(double) * (size_t)np);
    double miss = predict_miss(&r, est, 20), nominal = predict_miss(&r, NULL, 20);
    print_message("gate %d: the forward speed a cycle ahead %.1f mm/s off (nominal %.1f)\n",
                  gate, 1e3 * miss, 1e3 * nominal);
    assert_true(th[0] > 1.05); /* heavier, as the world is */
    assert_true(miss < 0.25 * nominal);
    /* The kick, and the next report against the prediction from it. */
    if (gate)
      assert_true(es.kalman_gated >= 1 && es.kalman_gated <= 2);
    else
      assert_int_equal(es.kalman_gated, 0);
    assert_true(es.id_updates >= 90);
    /* A new run starts from the nominal model. */
    assert_int_equal(mcp_est_reset(e), MCP_OK);
    assert_true(mcp_est_id_estimate(e)[0] == 1.0);
    mcp_est_free(e);
  }
  rig_close(&r);
}

/* --edge-margin's map (mcp_est_margin_map): an edge that borders a gap
 * moves M inward, a step's shared edge stays, a short platform keeps
 * 2 cm, an edge never moves past a foot the robot stands on (it stops
 * 2 cm beyond it; a swing foot does not count), and a box grows by M on
 * every side. */
static void test_margin_keeps_off_the_gaps(void **st) {
  (void)st;
  mtf_terrain in;
  memset(&in, 0, sizeof in);
  in.n_platforms = 5;
  in.platform[0] = (mtf_platform){-1.0, 2.0, 0.0};
  in.platform[1] = (mtf_platform){2.0, 3.0, 0.1}; /* a step up, then a gap */
  in.platform[2] = (mtf_platform){3.5, 5.0, 0.0};
  in.platform[3] = (mtf_platform){5.5, 5.53, 0.0}; /* 3 cm between two gaps */
  in.platform[4] = (mtf_platform){6.0, 7.0, 0.0};
  in.n_boxes = 1;
  in.box[0] = (mtf_box){.x = 4.0, .hx = 0.1, .hy = 0.2, .hz = 0.05};
  const double m = 0.05;
  mtf_terrain out;
  mcp_est_margin_map(&in, m, NULL, NULL, &out);
  const double want[5][2] = {
      {-1.0, 2.0}, {2.0, 3.0 - m}, {3.5 + m, 5.0 - m}, {5.505, 5.525}, {6.0 + m, 7.0}};
  for (int i = 0; i < 5; i++) {
    assert_true(fabs(out.platform[i].x0 - want[i][0]) < 1e-12);
    assert_true(fabs(out.platform[i].x1 - want[i][1]) < 1e-12);
    assert_true(out.platform[i].z == in.platform[i].z);
  }
  assert_true(fabs(out.box[0].hx - 0.15) < 1e-12 && fabs(out.box[0].hy - 0.25) < 1e-12);
  assert_true(out.box[0].hz == in.box[0].hz && out.box[0].x == in.box[0].x);
  /* A stance foot 4 cm from the gap keeps the edge 2 cm past it; the
   * same place under a swing foot does not. */
  mcp_obs so;
  memset(&so, 0, sizeof so);
  so.foot[0][0] = 2.96;
  so.foot[1][0] = 3.53;
  int stance[2] = {1, 0};
  mcp_est_margin_map(&in, m, &so, stance, &out);
  assert_true(fabs(out.platform[1].x1 - 2.98) < 1e-12);
  assert_true(fabs(out.platform[2].x0 - (3.5 + m)) < 1e-12);
  stance[0] = 0;
  stance[1] = 1;
  mcp_est_margin_map(&in, m, &so, stance, &out);
  assert_true(fabs(out.platform[1].x1 - (3.0 - m)) < 1e-12);
  assert_true(fabs(out.platform[2].x0 - 3.51) < 1e-12);
}

/* The top under the stance foot of a map 1.5 cm too low, the report off
 * by N(0, 1 cm) in height each cycle (0.05 m/s in speed), the estimator
 * of --preset robot (Kalman filter, contact base, ground fix): without
 * --foot-fusion the filter's estimate stands on the map and the ground
 * fix finds little to fix (a deadband of 3 mm against an estimate that
 * leans on the map), so the top stays more than 5 mm off; with it the
 * reported feet average the top to within 4 mm.
 * Returns the planner's top under the truth's first foot minus the
 * truth's after n cycles; the cycles allocate nothing. */
static double top_error(rig *r, int foot_fusion, int n, mcp_est_stats *out) {
  mtf_terrain truth, low;
  assert_int_equal(mcp_world_terrain_data(r->t.world, &truth), MCP_OK);
  low = truth;
  for (int i = 0; i < low.n_platforms; i++) low.platform[i].z -= 0.015;
  mcp_view_cfg vc = {.seed = 4, .contact_base = 1, .ground_fix = 1, .state_kalman = 0.3, .state_kalman_gate = 22.5, .foot_fusion = foot_fusion};
  vc.err.state_pos = 0.01;
  vc.err.state_vel = 0.05;
  vc.err.terrain = 0.02;
  mcp_est *e = est_open(r, &vc, &low);
  mcp_rng rng;
  mcp_rng_seed(&rng, 77);
  mcp_world_start(r->t.world, r->t.state);
  int a = r->t.dom->default_action;
  test_alloc_counts t0 = test_alloc_get();
  for (int c = 0; c < n; c++) {
    mcp_portable p;
    assert_int_equal(mcp_world_export(r->t.world, r->t.state, &p), MCP_OK);
    shift_report(&p, 0.01 * mcp_rng_normal(&rng), 0.01 * mcp_rng_normal(&rng),
                 0.05 * mcp_rng_normal(&rng), 0.05 * mcp_rng_normal(&rng));
    assert_true(mcp_est_report(e, &p, NULL) >= 0);
    assert_int_equal(mcp_est_commit(e, a), MCP_OK);
    mcp_features f;
    memset(&f, 0, sizeof f);
    assert_int_equal(r->t.dom->advance(r->t.dom->ctx, r->t.state, a, r->t.dom->cycle, &f), MCP_OK);
  }
  assert_int_equal(test_alloc_since(t0), 0);
  mcp_obs o;
  r->t.dom->observe(r->t.dom->ctx, r->t.state, &o);
  double err = mcp_world_ground(r->model, o.foot[0][0]) - mcp_world_ground(r->t.world, o.foot[0][0]);
  mcp_est_stats_get(e, out);
  mcp_est_free(e);
  return err;
}

static void test_foot_fusion_measures_the_ground(void **st) {
  (void)st;
  rig r;
  rig_open(&r);
  mcp_est_stats s0, s1;
  double e0 = top_error(&r, 0, 30, &s0), e1 = top_error(&r, 1, 30, &s1);
  print_message(
      "top under the foot after 30 cycles: %.1f mm off without --foot-fusion "
      "(%d height fixes), %.1f mm with it (%d foot heights fused)\n",
      1e3 * e0, s0.height_fixes, 1e3 * e1, s1.foot_fusions);
  assert_true(fabs(e0) > 0.005);
  assert_true(fabs(e1) < 0.004);
  assert_int_equal(s0.foot_fusions, 0);
  assert_true(s1.foot_fusions >= 30);
  /* It needs both noise models: the map's and the report's. */
  char why[256] = "";
  mcp_view_cfg no_map = {.seed = 4, .foot_fusion = 1};
  no_map.err.state_pos = 0.01;
  assert_null(mcp_est_open(r.model, &no_map, NULL, NULL, 0, why, sizeof why));
  assert_non_null(strstr(why, "--foot-fusion: needs the map's error"));
  mcp_view_cfg no_report = {.seed = 4, .foot_fusion = 1};
  no_report.err.terrain = 0.02;
  assert_null(mcp_est_open(r.model, &no_report, NULL, NULL, 0, why, sizeof why));
  assert_non_null(strstr(why, "--foot-fusion: needs the report's error"));
  rig_close(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_foot_fusion_measures_the_ground),
      cmocka_unit_test(test_margin_shrinks_with_fusion),
      cmocka_unit_test(test_noise_model_is_its_own),
      cmocka_unit_test(test_fusion_and_restart),
      cmocka_unit_test(test_fusion_of_boxes),
      cmocka_unit_test(test_refused_keeps_the_last),
      cmocka_unit_test(test_refusals_name_the_flag),
      cmocka_unit_test(test_margin_keeps_off_the_gaps),
      cmocka_unit_test(test_bias_states_take_a_model_bias),
      cmocka_unit_test(test_grid_identifies_under_noise),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
