/* The pure parts of experiments: statistics, results rows and files,
 * shards, the grid, merging, the worker pool. No trial is run here. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>
#include <glob.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"
#include "mcplan/rng.h"
#include "support/files.h"

static const double Z95 = 1.959963984540054;

/* Newcombe (1998), Table I, method 3 (Wilson score), to 4 places. */
static void test_wilson_known(void **st) {
  (void)st;
  const struct {
    long k, n;
    double lo, hi;
  } ref[] = {
      {81, 263, 0.2553, 0.3662}, {15, 148, 0.0624, 0.1605}, {0, 20, 0.0, 0.1611}, {1, 29, 0.0061, 0.1718}, {5, 10, 0.2366, 0.7634}, {29, 29, 0.8830, 1.0}};
  for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
    double lo, hi;
    mcp_exp_wilson(ref[i].k, ref[i].n, Z95, &lo, &hi);
    assert_true(fabs(lo - ref[i].lo) < 5e-5);
    assert_true(fabs(hi - ref[i].hi) < 5e-5);
  }
  double lo, hi;
  mcp_exp_wilson(0, 0, Z95, &lo, &hi);
  assert_true(isnan(lo) && isnan(hi));
  mcp_exp_wilson(3, 2, Z95, &lo, &hi);
  assert_true(isnan(lo));
}

static void test_t_quantiles(void **st) {
  (void)st;
  assert_true(fabs(mcp_exp_t975(1) - 12.706) < 1e-3);
  assert_true(fabs(mcp_exp_t975(30) - 2.042) < 1e-3);
  /* Beyond the table, the expansion: published values to 3 places. */
  assert_true(fabs(mcp_exp_t975(31) - 2.040) < 1e-3);
  assert_true(fabs(mcp_exp_t975(40) - 2.021) < 1e-3);
  assert_true(fabs(mcp_exp_t975(60) - 2.000) < 1e-3);
  assert_true(fabs(mcp_exp_t975(120) - 1.980) < 1e-3);
  assert_true(fabs(mcp_exp_t975(100000) - Z95) < 1e-4);
  assert_true(isnan(mcp_exp_t975(0)));
}

static void test_fmt_double_round_trips(void **st) {
  (void)st;
  char buf[40];
  mcp_exp_fmt_double(buf, sizeof buf, 0.6);
  assert_string_equal(buf, "0.6");
  mcp_exp_fmt_double(buf, sizeof buf, 30);
  assert_string_equal(buf, "30");
  mcp_exp_fmt_double(buf, sizeof buf, NAN);
  assert_string_equal(buf, "");
  mcp_rng r;
  mcp_rng_seed(&r, 3);
  for (int i = 0; i < 2000; i++) {
    double x = (mcp_rng_uniform(&r) - 0.5) * pow(10, mcp_rng_range(&r, -8, 8));
    mcp_exp_fmt_double(buf, sizeof buf, x);
    assert_true(strtod(buf, NULL) == x);
    assert_null(strchr(buf, ','));
  }
}

static mcp_exp_row sample_row(long trial, int planner, double horizon,
                              int success) {
  mcp_exp_row r;
  memset(&r, 0, sizeof r);
  strcpy(r.cfg.domain, "biped2d");
  strcpy(r.cfg.terrain, "gaps");
  r.cfg.planner = (mcp_planner_kind)planner;
  r.cfg.horizon = horizon;
  r.cfg.budget = 30;
  r.cfg.noise = 0.05;
  r.cfg.cp = 1.0 / 3.0;
  r.cfg.duration = 30;
  r.cfg.noise_share = 0.1; /* the planner's default re-check share */
  r.trial = trial;
  mcp_exp_trial_seeds(1, trial, &r.terrain_seed, &r.seed);
  r.success = success;
  r.fell_at = success ? NAN : 12.3 + 0.1 * (double)trial;
  r.cause = success ? MCP_EXP_CAUSE_NONE : MCP_EXP_CAUSE_FALL;
  r.rms_velocity_error = 0.1 + 0.01 * (double)trial;
  r.distance = 20.5;
  r.cycles = success ? 100 : 41;
  r.sim_mean = 29.9;
  r.sim_max = 30;
  r.rollouts_mean = 44.25;
  r.wall_ms_mean = 21.5;
  r.wall_ms_max = 40.125;
  return r;
}

static int rows_equal(const mcp_exp_row *a, const mcp_exp_row *b) {
  if (mcp_exp_row_cmp(a, b)) return 0;
  return a->terrain_seed == b->terrain_seed && a->seed == b->seed &&
         a->success == b->success &&
         (a->fell_at == b->fell_at || (isnan(a->fell_at) && isnan(b->fell_at))) &&
         a->rms_velocity_error == b->rms_velocity_error &&
         a->distance == b->distance && a->cycles == b->cycles &&
         a->sim_mean == b->sim_mean && a->sim_max == b->sim_max &&
         a->rollouts_mean == b->rollouts_mean &&
         a->wall_ms_mean == b->wall_ms_mean && a->wall_ms_max == b->wall_ms_max;
}

/* A row of this version as version v wrote it: the columns each version
 * added dropped (written out here from the file history, apart from the
 * code's table, so the two check each other). */
/* The summary CSV (header and one line) of a summary of configuration c
 * (malloc'd, *len bytes): its last columns are each version's own. */
static char *summary_csv_of(const mcp_exp_config *c, size_t *len) {
  mcp_exp_summary sm;
  memset(&sm, 0, sizeof sm);
  sm.cfg = *c;
  char *buf = NULL;
  *len = 0;
  FILE *mf = open_memstream(&buf, len);
  assert_non_null(mf);
  mcp_exp_summary_csv(mf, &sm, 1);
  fclose(mf);
  return buf;
}

static void as_version(const char *line, int v, char *out, size_t n) {
  static const int added[MCP_EXP_COLUMNS] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
                                             1, 1, 2, 2, 3, 4, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5,
                                             5, 5, 6, 6, 6, 6, 6, 6, 6, 7, 7, 7, 8, 9, 1, 1};
  size_t at = 0;
  const char *p = line;
  for (int c = 0; c < MCP_EXP_COLUMNS && *p; c++) {
    size_t len = strcspn(p, ",\n");
    if (added[c] <= v)
      at += (size_t)snprintf(out + at, n - at, "%s%.*s", at ? "," : "", (int)len, p);
    p += len;
    if (*p == ',') p++;
  }
  snprintf(out + at, n - at, "\n");
}

static void test_row_round_trip(void **st) {
  (void)st;
  char line[MCP_EXP_LINE], why[160];
  for (int s = 0; s < 2; s++) {
    mcp_exp_row a = sample_row(7, MCP_PLANNER_MCDS, 0.6, s), b;
    int len = mcp_exp_row_format(&a, line, sizeof line);
    assert_true(len > 0 && line[len - 1] == '\n');
    assert_int_equal(mcp_exp_row_parse(line, &b, why, sizeof why), 0);
    assert_true(rows_equal(&a, &b));
  }
  /* The ablation keeps its own name and key. */
  mcp_exp_row a = sample_row(7, MCP_PLANNER_MCDS, 0.6, 1), b;
  a.cfg.no_seed = 1;
  assert_string_equal(mcp_exp_planner_name(&a.cfg), "mcds-noseed");
  assert_true(mcp_exp_row_format(&a, line, sizeof line) > 0);
  assert_non_null(strstr(line, ",mcds-noseed,"));
  assert_int_equal(mcp_exp_row_parse(line, &b, why, sizeof why), 0);
  assert_true(rows_equal(&a, &b));
  assert_int_equal(b.cfg.no_seed, 1);
  mcp_exp_row c = a;
  c.cfg.no_seed = 0;
  assert_false(mcp_exp_config_eq(&a.cfg, &c.cfg));
  mcp_planner_kind k;
  int ns;
  assert_int_equal(mcp_exp_planner_parse("mcds-noseed", &k, &ns), 0);
  assert_true(k == MCP_PLANNER_MCDS && ns == 1);
  assert_int_equal(mcp_exp_planner_parse("uct", &k, &ns), 0);
  assert_true(k == MCP_PLANNER_UCT && ns == 0);
  assert_int_equal(mcp_exp_planner_parse("uct-noseed", &k, &ns), MCP_ERR_ARG);
  /* The header names as many columns as a row has. */
  int commas = 0;
  for (const char *p = mcp_exp_header(); *p; p++) commas += *p == ',';
  assert_int_equal(commas + 1, MCP_EXP_COLUMNS);
}

static void test_row_parse_rejects(void **st) {
  (void)st;
  char line[MCP_EXP_LINE], why[160];
  mcp_exp_row a = sample_row(2, MCP_PLANNER_UCT, 1.2, 1), b;
  mcp_exp_row_format(&a, line, sizeof line);
  char bad[MCP_EXP_LINE];
  /* Too few fields (22 is no version's count: 24 would read as the third
   * version, 23 as the second, 21 as the first). */
  {
    const char *cut = line;
    for (int c = 0; c < 22; c++) cut = strchr(cut, ',') + 1;
    snprintf(bad, sizeof bad, "%.*s", (int)(cut - 1 - line), line);
  }
  assert_int_equal(mcp_exp_row_parse(bad, &b, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, "fields"));
  /* One field too many. */
  snprintf(bad, sizeof bad, "%.*s,1\n", (int)strcspn(line, "\n"), line);
  assert_int_equal(mcp_exp_row_parse(bad, &b, why, sizeof why), MCP_ERR_ARG);
  /* An unknown planner, a bad number, a success with a fall time. */
  const char *edits[][2] = {{",uct,", ",greedy,"}, {",1.2,", ",1.2x,"}, {",1,,", ",1,3.5,"}};
  for (int k = 0; k < 3; k++) {
    char *at = strstr(line, edits[k][0]);
    assert_non_null(at);
    snprintf(bad, sizeof bad, "%.*s%s%s", (int)(at - line), line, edits[k][1],
             at + strlen(edits[k][0]));
    assert_int_equal(mcp_exp_row_parse(bad, &b, why, sizeof why), MCP_ERR_ARG);
  }
}

static char *tmp_path(const char *name) {
  static char buf[16][256];
  static int k;
  char *p = buf[k++ % 16];
  snprintf(p, 256, "/tmp/mcp_test_exp_%ld_%s", (long)getpid(), name);
  unlink(p);
  return p;
}

/* A results file text of `n` rows of two configurations. */
static void file_text(char *buf, size_t cap, int n) {
  size_t len = (size_t)snprintf(buf, cap, "%s\n", mcp_exp_header());
  for (int t = 0; t < n; t++) {
    mcp_exp_row r = sample_row(t / 2, t % 2 ? MCP_PLANNER_UCT : MCP_PLANNER_MCDS,
                               1.8, t % 3 != 0);
    len += (size_t)mcp_exp_row_format(&r, buf + len, cap - len);
  }
}

static void test_load_partial_and_corrupt(void **st) {
  (void)st;
  char text[8192], why[512];
  file_text(text, sizeof text, 6);
  const char *p = tmp_path("load.csv");
  mcp_exp_rows rows = {0};
  long partial;

  assert_int_equal(tfile_write(p, text), 0);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), 0);
  assert_int_equal(rows.n, 6);
  assert_int_equal(partial, -1);
  mcp_exp_rows_free(&rows);

  /* A write cut short: the last row loses its tail. */
  size_t full = strlen(text);
  char cut[8192];
  memcpy(cut, text, full - 17);
  cut[full - 17] = '\0';
  assert_int_equal(tfile_write(p, cut), 0);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), 0);
  assert_int_equal(rows.n, 5);
  /* The offset of the cut-off line, where --resume truncates. */
  assert_int_equal(partial, (long)(strrchr(cut, '\n') - cut) + 1);
  mcp_exp_rows_free(&rows);

  /* A partial header only. */
  assert_int_equal(tfile_write(p, "domain,terr"), 0);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), 0);
  assert_int_equal(rows.n, 0);
  assert_int_equal(partial, 0);

  /* Damage inside the file, a foreign header, garbage at the end. */
  char bad[8192 + 16];
  snprintf(bad, sizeof bad, "%s", text);
  char *third = strchr(strchr(strchr(bad, '\n') + 1, '\n') + 1, '\n') + 1;
  third[3] = '#';
  assert_int_equal(tfile_write(p, bad), 0);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, ":4:"));
  mcp_exp_rows_free(&rows);
  assert_int_equal(tfile_write(p, "a,b,c\n"), 0);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), MCP_ERR_ARG);
  /* What cannot be read is another error than what is not a results file. */
  assert_int_equal(mcp_exp_load("/", &rows, &partial, why, sizeof why), MCP_ERR_IO);
  size_t len = strlen(text);
  assert_true(len + 5 <= sizeof bad);
  memcpy(bad, text, len);
  memcpy(bad + len, "\x7f\x01zz", 5);
  assert_int_equal(tfile_write(p, bad), 0);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), MCP_ERR_ARG);
  mcp_exp_rows_free(&rows);

  /* Absent: no rows, no error. */
  unlink(p);
  assert_int_equal(mcp_exp_load(p, &rows, &partial, why, sizeof why), 0);
  assert_int_equal(rows.n, 0);
}

static void test_shards_partition(void **st) {
  (void)st;
  for (int n = 1; n <= 7; n++)
    for (long u = 0; u < 200; u++) {
      int owners = 0;
      for (int k = 0; k < n; k++) owners += mcp_exp_spec_shard_has(u, k, n);
      assert_int_equal(owners, 1);
    }
  assert_false(mcp_exp_spec_shard_has(-1, 0, 1));
  assert_false(mcp_exp_spec_shard_has(3, 0, 0));
}

static void test_trial_seeds(void **st) {
  (void)st;
  uint64_t a, b, c, d;
  mcp_exp_trial_seeds(1, 0, &a, &b);
  mcp_exp_trial_seeds(1, 0, &c, &d);
  assert_true(a == c && b == d);
  assert_true(a != b);
  mcp_exp_trial_seeds(1, 1, &c, &d);
  assert_true(a != c && b != d);
  mcp_exp_trial_seeds(2, 0, &c, &d);
  assert_true(a != c && b != d);
}

/* A grid of MCDS (after the blind walker if `blind`) on gaps under both
 * presets, with a 1 cm position error. */
static void presets_spec(mcp_exp_spec *s, int blind) {
  mcp_exp_spec_default(s);
  s->n_planners = blind ? 2 : 1;
  s->planners[0] = MCP_PLANNER_BLIND;
  s->planners[blind ? 1 : 0] = MCP_PLANNER_MCDS;
  s->terrains[0] = "gaps";
  s->n_presets = 2;
  s->presets[0] = MCP_PRESET_PAPER;
  s->presets[1] = MCP_PRESET_ROBOT;
  s->n_state_pos = 1;
  s->state_pos[0] = 0.01;
}

static void test_grid(void **st) {
  (void)st;
  mcp_exp_spec s;
  mcp_exp_spec_default(&s);
  s.n_planners = 3;
  s.planners[0] = MCP_PLANNER_BLIND;
  s.planners[1] = MCP_PLANNER_UCT;
  s.planners[2] = MCP_PLANNER_MCDS;
  s.n_horizons = 3;
  s.horizons[1] = 1.2;
  s.horizons[2] = 4.5;
  s.n_budgets = 2;
  s.budgets[1] = 6;
  s.n_noises = 2;
  s.noises[1] = 0.1;
  s.terrains[0] = "gaps";
  mcp_exp_config *c;
  char why[256];
  long n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  /* Blind once per noise; the planners over 3 horizons x 2 budgets. */
  assert_int_equal(n, 2 * (1 + 2 * 3 * 2));
  int blind = 0;
  for (long k = 0; k < n; k++) {
    if (c[k].planner == MCP_PLANNER_BLIND) {
      blind++;
      assert_true(c[k].horizon == 0 && c[k].budget == 0 && c[k].cp == 0);
    }
    for (long j = 0; j < k; j++) assert_false(mcp_exp_config_eq(&c[j], &c[k]));
  }
  assert_int_equal(blind, 2);
  free(c);
  s.n_budgets = 0;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--budget"));
  s.n_budgets = 1;
  s.terrains[0] = "ga,ps";
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);

  /* Version 7's axes act through a Kalman filter: under a state error the
   * robot preset has one (its 2 gates x 2 grids run, the parameters on
   * the grid's), the paper's has none (once, with 0). */
  presets_spec(&s, 0);
  s.n_kalman_gates = 2;
  s.kalman_gates[1] = 22.5;
  s.n_model_id_grids = 2;
  s.model_id_grids[1] = 5;
  s.model_id_params = 1u | 4u;
  s.given |= 1u << MCP_EXP_GIVEN_STATE_KALMAN_GATE | 1u << MCP_EXP_GIVEN_MODEL_ID_GRID |
             1u << MCP_EXP_GIVEN_MODEL_ID_PARAMS;
  n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  assert_int_equal(n, 1 + 2 * 2);
  int gated = 0, grids = 0;
  for (long k = 0; k < n; k++) {
    const mcp_view_cfg *v = &c[k].view;
    if (c[k].preset == MCP_PRESET_PAPER)
      assert_true(v->state_kalman == 0 && v->state_kalman_gate == 0 && v->model_id_grid == 0 &&
                  v->model_id_params == 0);
    else
      assert_true(v->state_kalman > 0);
    gated += v->state_kalman_gate == 22.5;
    grids += v->model_id_grid == 5;
    assert_int_equal(v->model_id_params, v->model_id_grid ? 5u : 0u);
  }
  assert_int_equal(gated, 2);
  assert_int_equal(grids, 2);
  free(c);
  /* Asked for where no configuration has a filter: refused, not dropped. */
  s.n_presets = 1;
  n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  assert_int_equal(n, MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--state-kalman-gate needs --state-kalman"));
  s.n_kalman_gates = 0;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--model-id-grid needs --state-kalman"));
  s.n_model_id_grids = 0;
  s.state_kalman = 0.3;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--model-id-params needs --model-id-grid"));
}

/* Version 9's --margin-shrink: the axis varies where a fresh map is fused
 * under a margin (the paper's planner given both), is 0 elsewhere, and is
 * refused where no configuration can take it. */
static void test_grid_margin_shrink(void **st) {
  (void)st;
  mcp_exp_spec s;
  mcp_exp_spec_default(&s);
  s.n_planners = 2;
  s.planners[0] = MCP_PLANNER_BLIND;
  s.planners[1] = MCP_PLANNER_MCDS;
  s.terrains[0] = "gaps";
  s.n_terrain_errors = 1;
  s.terrain_errors[0] = 0.05;
  s.terrain_fresh = 1;
  s.n_map_fusions = 2;
  s.map_fusions[0] = 0;
  s.map_fusions[1] = 1;
  s.given |= 1u << MCP_EXP_GIVEN_MAP_FUSION;
  s.n_edge_margins = 1;
  s.edge_margins[0] = 0.1;
  s.given |= 1u << MCP_EXP_GIVEN_EDGE_MARGIN;
  s.n_margin_shrinks = 2;
  s.margin_shrinks[0] = 0;
  s.margin_shrinks[1] = 1;
  s.given |= 1u << MCP_EXP_GIVEN_MARGIN_SHRINK;
  mcp_exp_config *c;
  char why[256];
  /* blind once; MCDS without fusion once (0), with fusion 0 and 1 */
  long n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  if (n < 0) fail_msg("%s", why);
  assert_int_equal(n, 1 + 1 + 2);
  int on = 0;
  for (long k = 0; k < n; k++) {
    if (!c[k].view.map_fusion) assert_int_equal(c[k].view.margin_shrink, 0);
    on += c[k].view.margin_shrink;
  }
  assert_int_equal(on, 1);
  free(c);
  /* no margin to shrink: refused, not dropped */
  s.edge_margins[0] = 0;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--margin-shrink needs --map-fusion and --edge-margin"));
  /* only 0 and 1, named */
  s.edge_margins[0] = 0.1;
  s.margin_shrinks[1] = 2;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--margin-shrink"));
}

/* Version 8's --foot-fusion: not the robot preset's (measured, no gain:
 * docs/results/imperfect.md), so off unless given; the axis is 0 where a
 * position or a map error is missing (the estimator weighs the two), and
 * refused where none can take it. */
static void test_grid_foot_fusion(void **st) {
  (void)st;
  mcp_exp_spec s;
  presets_spec(&s, 1);
  s.n_terrain_errors = 2;
  s.terrain_errors[1] = 0.02;
  mcp_exp_config *c;
  char why[256];
  /* Not given: off, the robot preset's configurations too. */
  long n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  assert_int_equal(n, 1 + 2 * 2);
  for (long k = 0; k < n; k++) assert_int_equal(c[k].view.foot_fusion, 0);
  free(c);
  /* The axis: 0,1 for every planned configuration with both errors (the
   * paper's and the robot's), once with 0 elsewhere. */
  s.n_foot_fusions = 2;
  s.foot_fusions[0] = 0;
  s.foot_fusions[1] = 1;
  s.given |= 1u << MCP_EXP_GIVEN_FOOT_FUSION;
  n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  assert_int_equal(n, 1 + 2 * (1 + 2));
  int on = 0;
  for (long k = 0; k < n; k++) {
    if (c[k].planner == MCP_PLANNER_BLIND || c[k].view.err.terrain == 0)
      assert_int_equal(c[k].view.foot_fusion, 0);
    on += c[k].view.foot_fusion;
    for (long j = 0; j < k; j++) assert_false(mcp_exp_config_eq(&c[j], &c[k]));
  }
  assert_int_equal(on, 2);
  free(c);
  /* An explicit 0: no configuration fuses. */
  s.n_foot_fusions = 1;
  s.foot_fusions[0] = 0;
  n = mcp_exp_spec_configs(&s, &c, why, sizeof why);
  assert_int_equal(n, 1 + 2 * 2);
  for (long k = 0; k < n; k++) assert_int_equal(c[k].view.foot_fusion, 0);
  free(c);
  /* Asked for where no configuration can take it (a velocity-only state
   * error: no foot heights): refused, not dropped. */
  s.state_pos[0] = 0;
  s.n_state_vel = 1;
  s.state_vel[0] = 0.05;
  s.n_foot_fusions = 2;
  s.foot_fusions[1] = 1;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--foot-fusion needs a position error and a map error"));
  /* Only 0 and 1, named. */
  s.state_pos[0] = 0.01;
  s.foot_fusions[1] = 2;
  assert_int_equal(mcp_exp_spec_configs(&s, &c, why, sizeof why), MCP_ERR_CONFIG);
  assert_non_null(strstr(why, "--foot-fusion: 0 or 1, not 2"));
}

static void test_summary(void **st) {
  (void)st;
  mcp_exp_rows rows = {0};
  /* Four trials of one configuration, three successful. */
  const double vel[4] = {0.2, 0.3, 0.4, 0.9};
  for (int t = 0; t < 4; t++) {
    mcp_exp_row r = sample_row(t, MCP_PLANNER_UCT, 3, t != 3);
    r.rms_velocity_error = vel[t];
    assert_int_equal(mcp_exp_rows_push(&rows, &r), 0);
  }
  mcp_exp_row other = sample_row(0, MCP_PLANNER_MCDS, 3, 1);
  mcp_exp_rows_push(&rows, &other);
  assert_int_equal(mcp_exp_rows_sort(&rows, NULL), MCP_OK);
  mcp_exp_summary *s;
  long m = mcp_exp_summarize(&rows, &s);
  assert_int_equal(m, 2);
  const mcp_exp_summary *u = s[0].cfg.planner == MCP_PLANNER_UCT ? &s[0] : &s[1];
  assert_int_equal(u->n, 4);
  assert_int_equal(u->successes, 3);
  assert_true(fabs(u->rate - 0.75) < 1e-12);
  assert_int_equal(u->n_vel, 3);
  assert_true(fabs(u->vel_mean - 0.3) < 1e-12);
  /* sd 0.1, t(2) = 4.303: half width 0.1 * 4.303 / sqrt(3). */
  assert_true(fabs(u->vel_hi - u->vel_mean - 0.4303 / sqrt(3)) < 1e-9);
  const mcp_exp_summary *o = u == &s[0] ? &s[1] : &s[0];
  assert_int_equal(o->n_vel, 1);
  assert_true(isnan(o->vel_lo));
  free(s);
  /* A duplicate key is found. */
  mcp_exp_rows_push(&rows, &other);
  long dup = -1;
  assert_int_equal(mcp_exp_rows_sort(&rows, &dup), MCP_ERR_ARG);
  assert_true(dup >= 1);
  mcp_exp_rows_free(&rows);
}

static void test_merge(void **st) {
  (void)st;
  char why[512];
  /* Twelve rows, shuffled into three shard files. */
  mcp_exp_rows all = {0};
  for (int t = 0; t < 12; t++) {
    mcp_exp_row r = sample_row(t / 3, t % 3, t % 3 ? 2.4 : 0, t % 4 != 1);
    mcp_exp_rows_push(&all, &r);
  }
  const char *shard[3] = {tmp_path("s1.csv"), tmp_path("s2.csv"),
                          tmp_path("s3.csv")};
  for (int k = 0; k < 3; k++) {
    mcp_exp_rows part = {0};
    for (long u = 11; u >= 0; u--)
      if (mcp_exp_spec_shard_has(u, k, 3)) mcp_exp_rows_push(&part, &all.v[u]);
    /* Shard files need not be sorted (an interrupted -j run is not). */
    FILE *f = fopen(shard[k], "w");
    fprintf(f, "%s\n", mcp_exp_header());
    char line[MCP_EXP_LINE];
    for (size_t j = 0; j < part.n; j++) {
      mcp_exp_row_format(&part.v[j], line, sizeof line);
      fputs(line, f);
    }
    fclose(f);
    mcp_exp_rows_free(&part);
  }
  const char *single = tmp_path("single.csv");
  assert_int_equal(mcp_exp_rows_sort(&all, NULL), MCP_OK);
  assert_int_equal(mcp_exp_write_atomic(single, &all, why, sizeof why), 0);
  const char *merged = tmp_path("merged.csv");
  assert_int_equal(mcp_exp_merge(merged, shard, 3, why, sizeof why), 0);
  char *a = tfile_read(single), *b = tfile_read(merged);
  assert_string_equal(a, b);
  free(b);

  /* Never over existing results; the file stays as it was. */
  assert_int_equal(mcp_exp_merge(merged, shard, 3, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, "not overwriting"));
  b = tfile_read(merged);
  assert_string_equal(a, b);
  free(b);
  /* The same shard twice: duplicate trials. */
  unlink(merged);
  const char *twice[2] = {shard[0], shard[0]};
  assert_int_equal(mcp_exp_merge(merged, twice, 2, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, "twice"));
  assert_null(tfile_read(merged));
  /* A shard made with another base seed. */
  mcp_exp_rows other = {0};
  mcp_exp_row r = all.v[0];
  r.cfg.noise = 0.2;
  mcp_exp_trial_seeds(99, r.trial, &r.terrain_seed, &r.seed);
  mcp_exp_rows_push(&other, &r);
  const char *foreign = tmp_path("foreign.csv");
  mcp_exp_write_atomic(foreign, &other, why, sizeof why);
  const char *mixed[2] = {shard[1], foreign};
  assert_int_equal(mcp_exp_merge(merged, mixed, 2, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, "seed"));
  free(a);
  for (int k = 0; k < 3; k++) unlink(shard[k]);
  unlink(single);
  unlink(foreign);
  mcp_exp_rows_free(&other);
  mcp_exp_rows_free(&all);
}

/* The worker pool: every unit's line reaches the sink once, in process or
 * from forked workers; a worker's failure comes back with its code and
 * reason (nothing printed), and the sink's failure stops the pool. */
typedef struct pool_probe {
  long fail_at;   /* unit whose work fails, or -1 */
  int sink_fails; /* the sink refuses its first line */
  long seen[64];  /* how often each unit's line arrived */
  long lines;
} pool_probe;

static int probe_work(void *user, long q, char *line, size_t n, char *why,
                      size_t wn) {
  pool_probe *p = user;
  if (q == p->fail_at) {
    snprintf(why, wn, "unit %ld refused", q);
    return MCP_ERR_STATE;
  }
  snprintf(line, n, "%ld\n", q);
  return MCP_OK;
}

static int probe_sink(void *user, const char *line, char *why, size_t wn) {
  pool_probe *p = user;
  if (p->sink_fails) {
    snprintf(why, wn, "disk full");
    return MCP_ERR_IO;
  }
  long q = strtol(line, NULL, 10);
  assert_true(q >= 0 && q < 64);
  p->seen[q]++;
  p->lines++;
  return MCP_OK;
}

static void test_pool(void **st) {
  (void)st;
  for (int jobs = 1; jobs <= 3; jobs++) {
    pool_probe p;
    memset(&p, 0, sizeof p);
    p.fail_at = -1;
    mcp_exp_pool_ops ops = {probe_work, probe_sink, NULL, &p};
    char why[256] = "";
    assert_int_equal(mcp_exp_pool_run(jobs, 40, &ops, why, sizeof why), MCP_OK);
    assert_int_equal(p.lines, 40);
    for (int q = 0; q < 40; q++) assert_int_equal(p.seen[q], 1);

    memset(&p, 0, sizeof p);
    p.fail_at = 7;
    assert_int_equal(mcp_exp_pool_run(jobs, 40, &ops, why, sizeof why),
                     MCP_ERR_STATE);
    assert_string_equal(why, "unit 7 refused");
    assert_int_equal(p.seen[7], 0);
    for (int q = 0; q < 40; q++) assert_true(p.seen[q] <= 1);

    memset(&p, 0, sizeof p);
    p.fail_at = -1;
    p.sink_fails = 1;
    assert_int_equal(mcp_exp_pool_run(jobs, 40, &ops, why, sizeof why),
                     MCP_ERR_IO);
    assert_string_equal(why, "disk full");
  }
  mcp_exp_pool_ops none = {NULL, probe_sink, NULL, NULL};
  char why[64];
  assert_int_equal(mcp_exp_pool_run(2, 3, &none, why, sizeof why), MCP_ERR_ARG);
}

/* `path` written as a results file: `header` and one row, `row`. */
static void file_of(const char *path, const char *header, const char *row) {
  char text[2 * MCP_EXP_LINE + 16];
  snprintf(text, sizeof text, "%s\n%s", header, row);
  assert_int_equal(tfile_write(path, text), 0);
}

/* The rows of `path`, which loads with `n` of them (the caller frees
 * them). */
static mcp_exp_rows loaded(const char *path, size_t n) {
  mcp_exp_rows rows = {0};
  long partial;
  char why[512];
  assert_int_equal(mcp_exp_load(path, &rows, &partial, why, sizeof why), 0);
  assert_int_equal(rows.n, n);
  return rows;
}

/* A results file of an older version (`header` and one row, `row`, which
 * must read as `want`) written at `path`: it is old and loads; the row
 * read. */
static mcp_exp_row old_read(const char *path, const char *header, const char *row,
                            const mcp_exp_row *want) {
  file_of(path, header, row);
  assert_int_equal(mcp_exp_file_old(path), 1);
  mcp_exp_rows rows = loaded(path, 1);
  assert_true(rows_equal(&rows.v[0], want));
  mcp_exp_row r = rows.v[0];
  mcp_exp_rows_free(&rows);
  return r;
}

/* The old file at `path` (holding `older`) merged with a file of this
 * version holding `line` (the row `newer`, after `older` in key order):
 * one file of this version with both, sorted. */
static void merged_with(const char *path, const char *line, const mcp_exp_row *older,
                        const mcp_exp_row *newer) {
  char now[300], merged[300], why[512];
  snprintf(now, sizeof now, "%s.now.csv", path);
  snprintf(merged, sizeof merged, "%s.merged.csv", path);
  file_of(now, mcp_exp_header(), line);
  const char *both[2] = {now, path};
  assert_int_equal(mcp_exp_merge(merged, both, 2, why, sizeof why), 0);
  assert_int_equal(mcp_exp_file_old(merged), 0);
  mcp_exp_rows rows = loaded(merged, 2);
  assert_true(rows_equal(&rows.v[0], older));
  assert_true(rows_equal(&rows.v[1], newer));
  mcp_exp_rows_free(&rows);
  unlink(now);
  unlink(merged);
}

/* A results file of an older version (`header` and one row, `row`)
 * resumed: it holds one row done, and is rewritten in this version first;
 * its text now (the caller frees it). */
static char *resumed(const char *path, const char *header, const char *row) {
  char why[256];
  file_of(path, header, row);
  mcp_exp_spec s;
  mcp_exp_spec_default(&s);
  s.out = path;
  s.resume = 1;
  mcp_exp_rows done = {0};
  int fresh = 1;
  assert_int_equal(mcp_exp_resume_check(&s, &done, &fresh, NULL, NULL, why, sizeof why), MCP_OK);
  assert_int_equal(fresh, 0);
  assert_int_equal(done.n, 1);
  mcp_exp_rows_free(&done);
  assert_int_equal(mcp_exp_file_old(path), 0);
  char *now = tfile_read(path);
  assert_non_null(now);
  assert_true(!strncmp(now, mcp_exp_header(), strlen(mcp_exp_header())));
  return now;
}

/* The variants and noise samples are part of the key and round-trip; a
 * results file of the previous version (21 columns, no noise_samples)
 * still loads, its rows with 0, and resuming rewrites it in this format
 * with the same rows. */
static void test_variants_and_old_files(void **st) {
  (void)st;
  char line[MCP_EXP_LINE], why[512];
  const char *names[] = {"uct-visits", "uct-best", "uct-reroot", "sampling",
                         "mcds-noseed", "uct", "mcds"};
  for (size_t k = 0; k < sizeof names / sizeof *names; k++) {
    mcp_exp_row a = sample_row(3, MCP_PLANNER_UCT, 3, 1), b;
    assert_int_equal(mcp_exp_planner_parse_cfg(names[k], &a.cfg), 0);
    a.cfg.noise_samples = (int)k;
    a.cfg.fall_tau = 0.25 * (double)k;
    assert_true(mcp_exp_row_format(&a, line, sizeof line) > 0);
    assert_int_equal(mcp_exp_row_parse(line, &b, why, sizeof why), 0);
    assert_true(rows_equal(&a, &b));
    assert_int_equal(b.cfg.noise_samples, (int)k);
    assert_true(b.cfg.fall_tau == 0.25 * (double)k);
    mcp_exp_row d = a;
    d.cfg.fall_tau += 0.5;
    assert_int_not_equal(mcp_exp_row_cmp(&a, &d), 0);
    assert_string_equal(mcp_exp_planner_name(&b.cfg), names[k]);
    mcp_exp_row c = a;
    c.cfg.noise_samples = (int)k + 1;
    assert_int_not_equal(mcp_exp_row_cmp(&a, &c), 0);
  }
  mcp_exp_config x;
  assert_int_equal(mcp_exp_planner_parse_cfg("uct-median", &x), MCP_ERR_ARG);
  /* A row of this version has 22 fields: 21 is refused. */
  mcp_exp_row a = sample_row(2, MCP_PLANNER_MCDS, 3, 0), b;
  mcp_exp_row_format(&a, line, sizeof line);
  char old[MCP_EXP_LINE];
  /* The same row as the first version wrote it: no dgen, reuse,
   * noise_samples, fall_tau and version 5's columns. */
  as_version(line, 1, old, sizeof old);
  /* A row alone reads in any version's layout, with the defaults (an old
   * row's cause is not known: it failed, the row says no more). */
  assert_int_equal(mcp_exp_row_parse(old, &b, why, sizeof why), 0);
  assert_true(rows_equal(&b, &a));
  assert_int_equal(b.cause, MCP_EXP_CAUSE_UNKNOWN);
  /* As the third version wrote it: all but fall_tau (23), read as 0. */
  {
    char v3[MCP_EXP_LINE];
    as_version(line, 3, v3, sizeof v3);
    assert_int_equal(mcp_exp_row_parse(v3, &b, why, sizeof why), 0);
    assert_true(rows_equal(&b, &a));
    assert_true(b.cfg.fall_tau == 0.0);
    /* A negative or non-number tau, or one on the blind walker, is refused
     * and named. */
    mcp_exp_row t = a;
    t.cfg.fall_tau = 0.5;
    char tl[MCP_EXP_LINE];
    mcp_exp_row_format(&t, tl, sizeof tl);
    char *at = strstr(tl, ",0.5,");
    assert_non_null(at);
    const char *repl[] = {",-0.5,", ",x,", ",nan,"};
    for (int k = 0; k < 3; k++) {
      char badl[MCP_EXP_LINE];
      snprintf(badl, sizeof badl, "%.*s%s%s", (int)(at - tl), tl, repl[k], at + 5);
      assert_int_equal(mcp_exp_row_parse(badl, &b, why, sizeof why), MCP_ERR_ARG);
      assert_non_null(strstr(why, "fall_tau"));
    }
    mcp_exp_row bl = sample_row(2, MCP_PLANNER_BLIND, 0, 0);
    bl.cfg.fall_tau = 0.5;
    mcp_exp_row_format(&bl, tl, sizeof tl);
    assert_int_equal(mcp_exp_row_parse(tl, &b, why, sizeof why), MCP_ERR_ARG);
    assert_non_null(strstr(why, "fall_tau"));
  }

  char dir[] = "/tmp/mcplan-exp-old-XXXXXX";
  assert_non_null(mkdtemp(dir));
  char path[256], text[2 * MCP_EXP_LINE];
  snprintf(path, sizeof path, "%s/old.csv", dir);
  assert_int_equal(old_read(path, mcp_exp_header_v1(), old, &a).cfg.noise_samples, 0);
  mcp_exp_rows rows = {0};
  long partial;
  /* A version-4 file reads too, and its columns say the paper's preset and
   * no error. */
  {
    char v4[MCP_EXP_LINE];
    as_version(line, 4, v4, sizeof v4);
    snprintf(text, sizeof text, "%s\n%s", mcp_exp_header_v4(), v4);
    assert_int_equal(tfile_write(path, text), 0);
    assert_int_equal(mcp_exp_load(path, &rows, &partial, why, sizeof why), 0);
    assert_int_equal(rows.n, 1);
    assert_true(rows_equal(&rows.v[0], &a));
    assert_int_equal(rows.v[0].cfg.preset, 0);
    assert_true(rows.v[0].cfg.view.err.terrain == 0 && rows.v[0].cfg.view.err.model == 0);
    mcp_exp_rows_free(&rows);
  }
  /* A version-6 file reads too, its rows with no gate and no grid, and
   * merges with a file of this version into one of this version. */
  {
    char v6[MCP_EXP_LINE];
    as_version(line, 6, v6, sizeof v6);
    mcp_exp_row r6 = old_read(path, mcp_exp_header_v6(), v6, &a);
    const mcp_view_cfg *v = &r6.cfg.view;
    assert_true(v->state_kalman_gate == 0 && v->model_id_grid == 0 && v->model_id_params == 0);
    /* This version's row with a gate and a grid: its own key. */
    mcp_exp_row g = a;
    g.cfg.view.err.state_pos = 0.01;
    g.cfg.view.state_kalman = 0.3;
    g.cfg.view.state_kalman_gate = 22.5;
    g.cfg.view.model_id_grid = 5;
    g.cfg.view.model_id_params = 1u | 4u;
    char gl[MCP_EXP_LINE];
    assert_true(mcp_exp_row_format(&g, gl, sizeof gl) > 0);
    assert_non_null(strstr(gl, ",22.5,5,5,"));
    assert_int_equal(mcp_exp_row_parse(gl, &b, why, sizeof why), 0);
    assert_true(rows_equal(&b, &g));
    assert_true(b.cfg.view.state_kalman_gate == 22.5 && b.cfg.view.model_id_grid == 5 &&
                b.cfg.view.model_id_params == 5u);
    assert_false(mcp_exp_config_eq(&a.cfg, &g.cfg));
    char lab[160];
    mcp_exp_config_errors(&g.cfg, lab, sizeof lab);
    assert_non_null(strstr(lab, " gate=22.5 idgrid=5 idp=1+3"));
    merged_with(path, gl, &a, &g); /* sorted: no gate first */
    /* A gate or a grid without the filter, parameters without a grid, or
     * any of them on the blind walker is not a row the grid makes. */
    for (int k = 0; k < 4; k++) {
      mcp_exp_row w = k == 3 ? sample_row(2, MCP_PLANNER_BLIND, 0, 0) : g;
      if (k == 0) w.cfg.view.state_kalman = 0, w.cfg.view.model_id_grid = 0;
      if (k == 0) w.cfg.view.model_id_params = 0;
      if (k == 1) w.cfg.view.state_kalman = 0, w.cfg.view.state_kalman_gate = 0;
      if (k == 2) w.cfg.view.model_id_grid = 0;
      if (k == 3) w.cfg.view.state_kalman_gate = 4;
      char wl[MCP_EXP_LINE];
      assert_true(mcp_exp_row_format(&w, wl, sizeof wl) > 0);
      assert_int_equal(mcp_exp_row_parse(wl, &b, why, sizeof why), MCP_ERR_ARG);
      static const char *const col[4] = {"state_kalman_gate", "model_id_grid",
                                         "model_id_params", "terrain_error"};
      assert_non_null(strstr(why, col[k]));
    }
    /* A version-6 file resumed: rewritten in this version first. */
    char *now6 = resumed(path, mcp_exp_header_v6(), v6);
    assert_non_null(strstr(now6, line));
    free(now6);
  }
  /* A version-7 file reads too, its rows without foot fusion, merges with
   * a file of this version, and resumes as one of this version. */
  {
    char v7[MCP_EXP_LINE];
    as_version(line, 7, v7, sizeof v7);
    assert_int_equal(old_read(path, mcp_exp_header_v7(), v7, &a).cfg.view.foot_fusion, 0);
    /* A row alone in version 7's layout (48 fields) too. */
    assert_int_equal(mcp_exp_row_parse(v7, &b, why, sizeof why), 0);
    assert_int_equal(b.cfg.view.foot_fusion, 0);
    /* This version's row with foot fusion: the column just before the
     * wall times, its own key, its label. */
    mcp_exp_row ff = a;
    ff.cfg.view.err.state_pos = 0.01;
    ff.cfg.view.err.terrain = 0.02;
    ff.cfg.view.foot_fusion = 1;
    char fl[MCP_EXP_LINE], wall[64];
    assert_true(mcp_exp_row_format(&ff, fl, sizeof fl) > 0);
    snprintf(wall, sizeof wall, ",0,0,1,0,21.5,40.125\n");
    assert_non_null(strstr(fl, wall));
    assert_int_equal(mcp_exp_row_parse(fl, &b, why, sizeof why), 0);
    assert_true(rows_equal(&b, &ff));
    assert_int_equal(b.cfg.view.foot_fusion, 1);
    mcp_exp_row ff0 = ff;
    ff0.cfg.view.foot_fusion = 0;
    assert_false(mcp_exp_config_eq(&ff.cfg, &ff0.cfg));
    assert_true(mcp_exp_row_cmp(&ff0, &ff) < 0);
    char lab[160];
    mcp_exp_config_errors(&ff.cfg, lab, sizeof lab);
    assert_non_null(strstr(lab, " te=0.02 sp=0.01 +ffuse"));
    mcp_exp_config_errors(&ff0.cfg, lab, sizeof lab);
    assert_null(strstr(lab, "ffuse"));
    /* The summary CSV's last column. */
    size_t blen;
    char *buf = summary_csv_of(&ff.cfg, &blen);
    assert_non_null(strstr(buf, ",model_id_params,foot_fusion,margin_shrink\n"));
    assert_int_equal(buf[blen - 1], '\n');
    assert_true(blen >= 5 && !strcmp(buf + blen - 5, ",1,0\n"));
    free(buf);
    /* Foot fusion without a position error or without a map error, or
     * on the blind walker, is not a row the grid makes. */
    for (int k = 0; k < 3; k++) {
      mcp_exp_row w = k == 2 ? sample_row(2, MCP_PLANNER_BLIND, 0, 0) : ff;
      if (k == 0) w.cfg.view.err.state_pos = 0, w.cfg.view.err.state_vel = 0.05;
      if (k == 1) w.cfg.view.err.terrain = 0;
      if (k == 2) w.cfg.view.foot_fusion = 1;
      char wl[MCP_EXP_LINE];
      assert_true(mcp_exp_row_format(&w, wl, sizeof wl) > 0);
      assert_int_equal(mcp_exp_row_parse(wl, &b, why, sizeof why), MCP_ERR_ARG);
      assert_non_null(strstr(why, k == 2 ? "terrain_error" : "foot_fusion"));
    }
    /* Merged with a version-7 file: one file of this version, sorted. */
    merged_with(path, fl, &a, &ff);
    /* A version-7 file resumed: rewritten in this version first. */
    char *now7 = resumed(path, mcp_exp_header_v7(), v7);
    assert_non_null(strstr(now7, line));
    free(now7);
  }
  /* A version-8 file reads too, its rows without a shrinking margin,
   * merges with a file of this version, and resumes as one of this
   * version. */
  {
    char v8[MCP_EXP_LINE];
    as_version(line, 8, v8, sizeof v8);
    assert_int_equal(old_read(path, mcp_exp_header_v8(), v8, &a).cfg.view.margin_shrink, 0);
    /* A row alone in version 8's layout (49 fields) too. */
    assert_int_equal(mcp_exp_row_parse(v8, &b, why, sizeof why), 0);
    assert_int_equal(b.cfg.view.margin_shrink, 0);
    /* This version's row with a shrinking margin: the column just before
     * the wall times, its own key, its label. */
    mcp_exp_row ms = a;
    ms.cfg.view.err.terrain = 0.05;
    ms.cfg.view.err.terrain_fresh = 1;
    ms.cfg.view.map_fusion = 1;
    ms.cfg.view.edge_margin = 0.1;
    ms.cfg.view.margin_shrink = 1;
    char ml[MCP_EXP_LINE], wall[64];
    assert_true(mcp_exp_row_format(&ms, ml, sizeof ml) > 0);
    snprintf(wall, sizeof wall, ",0,1,21.5,40.125\n");
    assert_non_null(strstr(ml, wall));
    assert_int_equal(mcp_exp_row_parse(ml, &b, why, sizeof why), 0);
    assert_true(rows_equal(&b, &ms));
    assert_int_equal(b.cfg.view.margin_shrink, 1);
    mcp_exp_row ms0 = ms;
    ms0.cfg.view.margin_shrink = 0;
    assert_false(mcp_exp_config_eq(&ms.cfg, &ms0.cfg));
    assert_true(mcp_exp_row_cmp(&ms0, &ms) < 0);
    char lab[160];
    mcp_exp_config_errors(&ms.cfg, lab, sizeof lab);
    assert_non_null(strstr(lab, " +fusion margin=0.1 +shrink"));
    mcp_exp_config_errors(&ms0.cfg, lab, sizeof lab);
    assert_null(strstr(lab, "shrink"));
    /* The summary CSV's last column. */
    size_t blen;
    char *buf = summary_csv_of(&ms.cfg, &blen);
    assert_true(blen >= 5 && !strcmp(buf + blen - 5, ",0,1\n"));
    free(buf);
    /* A shrinking margin without fusion, without a margin, or on the
     * blind walker is not a row the grid makes. */
    for (int k = 0; k < 3; k++) {
      mcp_exp_row w = k == 2 ? sample_row(2, MCP_PLANNER_BLIND, 0, 0) : ms;
      if (k == 0) w.cfg.view.map_fusion = 0;
      if (k == 1) w.cfg.view.edge_margin = 0;
      if (k == 2) w.cfg.view.margin_shrink = 1;
      char wl[MCP_EXP_LINE];
      assert_true(mcp_exp_row_format(&w, wl, sizeof wl) > 0);
      assert_int_equal(mcp_exp_row_parse(wl, &b, why, sizeof why), MCP_ERR_ARG);
      assert_non_null(strstr(why, k == 2 ? "terrain_error" : "margin_shrink"));
    }
    /* Merged with a version-8 file: one file of this version, sorted. */
    merged_with(path, ml, &a, &ms);
    /* A version-8 file resumed: rewritten in this version first. */
    char *now8 = resumed(path, mcp_exp_header_v8(), v8);
    assert_non_null(strstr(now8, line));
    free(now8);
    /* A file of this version resumes as it is. */
    char *now9 = resumed(path, mcp_exp_header(), ml);
    snprintf(text, sizeof text, "%s\n%s", mcp_exp_header(), ml);
    assert_string_equal(now9, text);
    free(now9);
  }
  /* A new row in an old file is damage. */
  snprintf(text, sizeof text, "%s\n%s", mcp_exp_header_v1(), line);
  assert_int_equal(tfile_write(path, text), 0);
  assert_int_equal(mcp_exp_load(path, &rows, &partial, why, sizeof why), MCP_ERR_ARG);
  mcp_exp_rows_free(&rows);

  char *now = resumed(path, mcp_exp_header_v1(), old);
  /* Rewritten in this version: the old row's failure has an unknown cause. */
  mcp_exp_row u = a;
  u.cause = MCP_EXP_CAUSE_UNKNOWN;
  char uline[MCP_EXP_LINE];
  mcp_exp_row_format(&u, uline, sizeof uline);
  snprintf(text, sizeof text, "%s\n%s", mcp_exp_header(), uline);
  assert_string_equal(now, text);
  free(now);
  unlink(path);
  rmdir(dir);
}

/* Every results file committed under docs/figures (the rows the pages
 * quote) reads with this version's reader, whatever version wrote it, so
 * `--report`, `--resume` and `--merge` work on each; summaries and other
 * CSVs (no `trial` column after `duration`) are not results files. */
static void test_committed_results_read(void **st) {
  (void)st;
  static const char *const pattern[] = {"docs/figures/*.csv", "docs/figures/*/*.csv"};
  int files = 0, bad = 0;
  for (int k = 0; k < 2; k++) {
    glob_t g;
    if (glob(pattern[k], 0, NULL, &g) != 0) continue;
    for (size_t i = 0; i < g.gl_pathc; i++) {
      FILE *f = fopen(g.gl_pathv[i], "r");
      char line[1024] = "";
      if (!f) continue;
      if (!fgets(line, sizeof line, f)) line[0] = '\0';
      fclose(f);
      if (strncmp(line, "domain,terrain,planner,", 23) || !strstr(line, ",duration,trial,"))
        continue;
      mcp_exp_rows rows = {0};
      long partial = -1;
      char why[512];
      if (mcp_exp_load(g.gl_pathv[i], &rows, &partial, why, sizeof why) != MCP_OK) {
        print_message("FAILED %s\n", why);
        bad++;
      } else if (partial >= 0) {
        print_message("FAILED %s: a last line cut short\n", g.gl_pathv[i]);
        bad++;
      }
      mcp_exp_rows_free(&rows);
      files++;
    }
    globfree(&g);
  }
  print_message("%d committed results files read, %d did not\n", files, bad);
  assert_true(files >= 40);
  assert_int_equal(bad, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_wilson_known),
      cmocka_unit_test(test_t_quantiles),
      cmocka_unit_test(test_fmt_double_round_trips),
      cmocka_unit_test(test_row_round_trip),
      cmocka_unit_test(test_row_parse_rejects),
      cmocka_unit_test(test_load_partial_and_corrupt),
      cmocka_unit_test(test_shards_partition),
      cmocka_unit_test(test_trial_seeds),
      cmocka_unit_test(test_grid),
      cmocka_unit_test(test_grid_foot_fusion),
      cmocka_unit_test(test_grid_margin_shrink),
      cmocka_unit_test(test_summary),
      cmocka_unit_test(test_merge),
      cmocka_unit_test(test_pool),
      cmocka_unit_test(test_variants_and_old_files),
      cmocka_unit_test(test_committed_results_read),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
