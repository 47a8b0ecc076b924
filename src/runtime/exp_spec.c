/* The grid of an experiment: its defaults, its configurations, the units
 * of a shard and the ones a results file does not hold yet. Pure: no
 * files, no output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"
#include "mcplan/runtime.h"

void mcp_exp_spec_default(mcp_exp_spec *s) {
  memset(s, 0, sizeof *s);
  s->domain = "biped2d";
  s->n_planners = 1;
  s->planners[0] = MCP_PLANNER_BLIND;
  s->n_horizons = 1;
  s->horizons[0] = 3.0;
  s->n_budgets = 1;
  s->budgets[0] = 30.0;
  s->n_noises = 1;
  s->noises[0] = 0.0;
  s->n_terrains = 1;
  s->terrains[0] = NULL; /* the domain's default */
  s->n_ksamples = 1;
  s->ksamples[0] = 0;
  s->n_fall_taus = 1;
  s->fall_taus[0] = 0.0;
  s->trials = 10;
  s->seed = 1;
  s->duration = 30.0;
  s->shard_n = 1;
  s->jobs = 1;
  s->n_dgens = 1;
  s->dgens[0] = MCP_DGEN_UNIFORM;
  s->n_reuses = 1;
  s->reuses[0] = 0;
}


int mcp_exp_spec_shard_has(long u, int k, int n) {
  return n > 0 && u >= 0 && u % n == k;
}

static int name_valid(const char *s) {
  size_t n = s ? strlen(s) : 0;
  if (n == 0 || n >= MCP_EXP_NAME) return 0;
  for (size_t k = 0; k < n; k++) {
    char c = s[k];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
          (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return 0;
  }
  return 1;
}

int mcp_exp_spec_resolve(mcp_exp_spec *s, mcp_exp_names *names, char *why,
                         size_t wn) {
  if (!s->out) {
    snprintf(why, wn, "no results file (--out FILE.csv)");
    return MCP_ERR_CONFIG;
  }
  if (s->trials < 1 || s->shard_n < 1 || s->shard_k < 0 ||
      s->shard_k >= s->shard_n || s->jobs < 1 || s->jobs > MCP_EXP_MAX_JOBS) {
    snprintf(why, wn, "bad trials, shard or jobs");
    return MCP_ERR_CONFIG;
  }
  if (s->terrain_data) {
    /* One terrain: the file's. */
    if (s->n_terrains != 1 || s->terrains[0]) {
      snprintf(why, wn, "--terrain-file and --terrain exclude each other");
      return MCP_ERR_CONFIG;
    }
    if (!name_valid(s->terrain_label)) {
      snprintf(why, wn,
               "terrain file name '%s' is not a results name "
               "(letters, digits, _ - .)",
               s->terrain_label);
      return MCP_ERR_CONFIG;
    }
    s->terrains[0] = s->terrain_label;
    return MCP_OK;
  }
  for (int t = 0; t < s->n_terrains && t < MCP_EXP_MAX_LIST; t++) {
    if (s->terrains[t]) continue;
    mcp_world_cfg wc = {s->domain, NULL, 1, s->model};
    mcp_world *w = mcp_world_create(&wc, why, wn);
    if (!w) return MCP_ERR_CONFIG;
    snprintf(names->v[t], MCP_EXP_NAME, "%s", mcp_world_terrain(w));
    mcp_world_free(w);
    s->terrains[t] = names->v[t];
  }
  return MCP_OK;
}

/* A robot-preset configuration gets what --preset robot stands for
 * (mcp_opts_apply_preset: the one list of it), except for the axes the
 * grid gave explicitly (spec->given). */
static void expand_preset(const mcp_exp_spec *s, mcp_exp_config *x) {
  mcp_opts o;
  mcp_opts_default(&o);
  o.planner.kind = x->planner;
  o.world.domain = s->domain;
  o.view.err = x->view.err; /* what the preset's rows depend on */
  o.episode.noise = x->noise;
  o.preset = MCP_PRESET_ROBOT;
  static const char *const flag[MCP_EXP_GIVEN__COUNT] = {
      "--dgen", "--reuse", "--fall-tau", "--ground-fix",
      "--world-samples", "--noise-share", "--map-fusion", "--edge-margin",
      "--contact-base", "--leg-velocity", "--state-filter", "--state-kalman",
      "--model-id", "--model-id-sigma", "--noise-samples", "--state-kalman-gate",
      "--model-id-grid", "--model-id-params", "--foot-fusion", "--margin-shrink"};
  for (int k = 0; k < MCP_EXP_GIVEN__COUNT; k++)
    if (s->given & (1u << k)) mcp_opts_mark_given(&o, flag[k]);
  /* What a preset row reads of the given axes (--margin-shrink's row asks
   * whether the map is fused under a margin). */
  if (s->given & (1u << MCP_EXP_GIVEN_MAP_FUSION)) o.view.map_fusion = x->view.map_fusion;
  if (s->given & (1u << MCP_EXP_GIVEN_EDGE_MARGIN)) o.view.edge_margin = x->view.edge_margin;
  char why[128];
  if (mcp_opts_apply_preset(&o, why, sizeof why) != MCP_OK) return;
  if (!(s->given & (1u << MCP_EXP_GIVEN_DGEN)) && x->planner == MCP_PLANNER_MCDS)
    x->dgen = o.planner.dgen_kind;
  if (!(s->given & (1u << MCP_EXP_GIVEN_REUSE)) && x->planner == MCP_PLANNER_MCDS)
    x->reuse = o.planner.reuse;
  if (!(s->given & (1u << MCP_EXP_GIVEN_FALL_TAU))) x->fall_tau = o.planner.reward.fall_tau;
  if (!(s->given & (1u << MCP_EXP_GIVEN_NOISE_SAMPLES)) && x->noise > 0)
    x->noise_samples = o.planner.noise_samples;
  if (!(s->given & (1u << MCP_EXP_GIVEN_GROUND_FIX))) x->view.ground_fix = o.view.ground_fix;
  if (!(s->given & (1u << MCP_EXP_GIVEN_WORLD_SAMPLES)) && x->view.err.terrain > 0)
    x->view.world_samples = o.view.world_samples;
  if (!(s->given & (1u << MCP_EXP_GIVEN_NOISE_SHARE)) &&
      (x->view.world_samples || x->noise_samples))
    x->noise_share = o.planner.noise_share;
  if (!(s->given & (1u << MCP_EXP_GIVEN_MAP_FUSION)) && x->view.err.terrain_fresh)
    x->view.map_fusion = o.view.map_fusion;
  if (!(s->given & (1u << MCP_EXP_GIVEN_EDGE_MARGIN))) x->view.edge_margin = o.view.edge_margin;
  if (!(s->given & (1u << MCP_EXP_GIVEN_CONTACT_BASE))) x->view.contact_base = o.view.contact_base;
  if (!(s->given & (1u << MCP_EXP_GIVEN_LEG_VELOCITY))) x->view.leg_velocity = o.view.leg_velocity;
  if (!(s->given & (1u << MCP_EXP_GIVEN_STATE_FILTER))) {
    x->view.state_filter = o.view.state_filter;
    x->view.state_filter_axes = o.view.state_filter > 0 ? o.view.state_filter_axes : 0;
  }
  if (!(s->given & (1u << MCP_EXP_GIVEN_STATE_KALMAN))) x->view.state_kalman = o.view.state_kalman;
  if (!(s->given & (1u << MCP_EXP_GIVEN_MODEL_ID))) x->view.model_id = o.view.model_id;
  if (!(s->given & (1u << MCP_EXP_GIVEN_MODEL_ID_SIGMA)) && x->view.model_id)
    x->view.model_id_sigma = o.view.model_id_sigma;
  if (!(s->given & (1u << MCP_EXP_GIVEN_STATE_KALMAN_GATE)))
    x->view.state_kalman_gate = o.view.state_kalman_gate;
  if (!(s->given & (1u << MCP_EXP_GIVEN_MODEL_ID_GRID))) x->view.model_id_grid = o.view.model_id_grid;
  if (!(s->given & (1u << MCP_EXP_GIVEN_MODEL_ID_PARAMS)))
    x->view.model_id_params = o.view.model_id_params;
  if (!(s->given & (1u << MCP_EXP_GIVEN_FOOT_FUSION))) x->view.foot_fusion = o.view.foot_fusion;
  if (!(s->given & (1u << MCP_EXP_GIVEN_MARGIN_SHRINK))) x->view.margin_shrink = o.view.margin_shrink;
}

/* Stage 1a: the grid's main lists in range, every name a results name. */
static int spec_check_lists(const mcp_exp_spec *s, char *why, size_t wn) {
  const struct {
    const char *flag;
    int n;
  } lists[] = {
      {"--planner", s->n_planners}, {"--horizon", s->n_horizons}, {"--budget", s->n_budgets}, {"--noise", s->n_noises}, {"--terrain", s->n_terrains}, {"--noise-samples", s->n_ksamples}, {"--fall-tau", s->n_fall_taus}};
  for (size_t k = 0; k < sizeof lists / sizeof lists[0]; k++)
    if (lists[k].n < 1 || lists[k].n > MCP_EXP_MAX_LIST) {
      snprintf(why, wn, "%s: needs 1 to %d values", lists[k].flag,
               MCP_EXP_MAX_LIST);
      return MCP_ERR_CONFIG;
    }
  if (s->n_cps < 0 || s->n_cps > MCP_EXP_MAX_LIST) {
    snprintf(why, wn, "--cp: at most %d values", MCP_EXP_MAX_LIST);
    return MCP_ERR_CONFIG;
  }
  if (!name_valid(s->domain)) {
    snprintf(why, wn, "bad domain name '%s'", s->domain ? s->domain : "");
    return MCP_ERR_CONFIG;
  }
  for (int t = 0; t < s->n_terrains; t++)
    if (!name_valid(s->terrains[t])) {
      snprintf(why, wn, "bad terrain name '%s'",
               s->terrains[t] ? s->terrains[t] : "");
      return MCP_ERR_CONFIG;
    }
  for (int p = 0; p < s->n_planners; p++)
    if ((int)s->planners[p] < 0 || s->planners[p] >= MCP_PLANNER__COUNT) {
      snprintf(why, wn, "unknown planner %d", (int)s->planners[p]);
      return MCP_ERR_CONFIG;
    }
  return MCP_OK;
}

/* Stage 1b: the values of the other axes. */
static int spec_check_values(const mcp_exp_spec *s, char *why, size_t wn) {
  if (s->n_dgens < 0 || s->n_dgens > MCP_MAX_LIST_DGEN || s->n_reuses < 0 ||
      s->n_reuses > 2) {
    snprintf(why, wn, "--dgen: at most %d values, --reuse at most 2",
             MCP_MAX_LIST_DGEN);
    return MCP_ERR_CONFIG;
  }
  for (int g = 0; g < s->n_dgens; g++)
    if ((unsigned)s->dgens[g] >= MCP_DGEN__COUNT) {
      snprintf(why, wn, "unknown generator %d", (int)s->dgens[g]);
      return MCP_ERR_CONFIG;
    }
  /* The 0/1 lists (two values at most: each once). */
  const struct {
    const char *flag;
    int n;
    const int *v;
  } bits[] = {{"--reuse", s->n_reuses, s->reuses},
              {"--ground-fix", s->n_ground_fixes, s->ground_fixes},
              {"--map-fusion", s->n_map_fusions, s->map_fusions},
              {"--foot-fusion", s->n_foot_fusions, s->foot_fusions},
              {"--margin-shrink", s->n_margin_shrinks, s->margin_shrinks}};
  for (size_t b = 0; b < sizeof bits / sizeof bits[0]; b++) {
    if (bits[b].n < 0 || bits[b].n > 2) {
      snprintf(why, wn, "%s: 0, 1 or 0,1", bits[b].flag);
      return MCP_ERR_CONFIG;
    }
    for (int k = 0; k < bits[b].n; k++)
      if (bits[b].v[k] != 0 && bits[b].v[k] != 1) {
        snprintf(why, wn, "%s: 0 or 1, not %d", bits[b].flag, bits[b].v[k]);
        return MCP_ERR_CONFIG;
      }
  }
  for (int k = 0; k < s->n_fall_taus; k++)
    if (!isfinite(s->fall_taus[k]) || s->fall_taus[k] < 0) {
      snprintf(why, wn, "--fall-tau: seconds >= 0, not %g", s->fall_taus[k]);
      return MCP_ERR_CONFIG;
    }
  if (!(s->duration > 0) || !isfinite(s->duration)) {
    snprintf(why, wn, "--duration must be > 0");
    return MCP_ERR_CONFIG;
  }
  for (int k = 0; k < s->n_presets; k++)
    if (s->presets[k] != MCP_PRESET_PAPER && s->presets[k] != MCP_PRESET_ROBOT) {
      snprintf(why, wn, "--preset: paper or robot, not %d", s->presets[k]);
      return MCP_ERR_CONFIG;
    }
  const struct {
    const char *flag;
    int n;
    const double *v;
    double lo, hi;
  } errs[] = {{"--terrain-error", s->n_terrain_errors, s->terrain_errors, 0, 1},
              {"--state-error-pos", s->n_state_pos, s->state_pos, 0, 1},
              {"--state-error-vel", s->n_state_vel, s->state_vel, 0, 10},
              {"--model-error", s->n_model_errors, s->model_errors, 0, 0.9}};
  for (size_t e = 0; e < sizeof errs / sizeof errs[0]; e++) {
    if (errs[e].n < 0 || errs[e].n > MCP_EXP_MAX_LIST) {
      snprintf(why, wn, "%s: at most %d values", errs[e].flag, MCP_EXP_MAX_LIST);
      return MCP_ERR_CONFIG;
    }
    for (int k = 0; k < errs[e].n; k++)
      if (!(errs[e].v[k] >= errs[e].lo && errs[e].v[k] <= errs[e].hi)) {
        snprintf(why, wn, "%s: %g is not in [%g, %g]", errs[e].flag, errs[e].v[k], errs[e].lo,
                 errs[e].hi);
        return MCP_ERR_CONFIG;
      }
  }
  if (s->world_model && !name_valid(s->world_model_label)) {
    snprintf(why, wn,
             "--world-model: the file's name '%s' is not a results name "
             "(letters, digits, _ - .)",
             s->world_model_label);
    return MCP_ERR_CONFIG;
  }
  return MCP_OK;
}

/* The grid after terrain, noise and planner, as axes of an odometer, the
 * last fastest. Each axis is a list of values (an absent list: its one
 * default); `axis_scope` says which planners it varies for (the others run
 * it once, at the key's 0). */
enum { ALL,
       PLANNED,
       MCDS_ONLY };
enum { AX_H,
       AX_B,
       AX_CP,
       AX_K,
       AX_G,
       AX_U,
       AX_TAU,
       AX_PRESET,
       AX_TE,
       AX_SP,
       AX_SV,
       AX_ME,
       AX_GF,
       AX_WS,
       AX_NS,
       AX_MF,
       AX_EM,
       AX_MID,
       AX_MIS,
       AX_KG,
       AX_MIG,
       AX_FF,
       AX_MS,
       AX__N };
static const int axis_scope[AX__N] = {PLANNED, PLANNED, PLANNED, PLANNED, MCDS_ONLY,
                                      MCDS_ONLY, PLANNED, PLANNED, PLANNED, PLANNED,
                                      PLANNED, ALL, PLANNED, PLANNED, PLANNED, PLANNED,
                                      PLANNED, PLANNED, PLANNED, PLANNED, PLANNED, PLANNED,
                                      PLANNED};
typedef struct axes {
  double vals[AX__N][MCP_EXP_MAX_LIST];
  int nv[AX__N];
} axes;

/* Stage 2: the axes' values from the spec; the grid's size. */
static size_t spec_axes(const mcp_exp_spec *s, axes *g) {
  const struct {
    int n;
    const double *d;
    const int *i;
    double def;
  } src[AX__N] = {{s->n_horizons, s->horizons, NULL, 0},
                  {s->n_budgets, s->budgets, NULL, 0},
                  {s->n_cps, s->cps, NULL, NAN}, /* NAN: the planner's default */
                  {s->n_ksamples, NULL, s->ksamples, 0},
                  {s->n_dgens, NULL, (const int *)s->dgens, MCP_DGEN_UNIFORM},
                  {s->n_reuses, NULL, s->reuses, 0},
                  {s->n_fall_taus, s->fall_taus, NULL, 0},
                  {s->n_presets, NULL, s->presets, MCP_PRESET_PAPER},
                  {s->n_terrain_errors, s->terrain_errors, NULL, 0},
                  {s->n_state_pos, s->state_pos, NULL, 0},
                  {s->n_state_vel, s->state_vel, NULL, 0},
                  {s->n_model_errors, s->model_errors, NULL, 0},
                  {s->n_ground_fixes, NULL, s->ground_fixes, 0},
                  {s->n_world_samples, NULL, s->world_samples, 0},
                  {s->n_noise_shares, s->noise_shares, NULL, 0.1},
                  {s->n_map_fusions, NULL, s->map_fusions, 0},
                  {s->n_edge_margins, s->edge_margins, NULL, 0},
                  {s->n_model_ids, NULL, s->model_ids, 0},
                  {s->n_model_id_sigmas, s->model_id_sigmas, NULL, 0},
                  {s->n_kalman_gates, s->kalman_gates, NULL, 0},
                  {s->n_model_id_grids, NULL, s->model_id_grids, 0},
                  {s->n_foot_fusions, NULL, s->foot_fusions, 0},
                  {s->n_margin_shrinks, NULL, s->margin_shrinks, 0}};
  size_t cap = (size_t)s->n_terrains * (size_t)s->n_noises * (size_t)s->n_planners;
  for (int a = 0; a < AX__N; a++) {
    g->nv[a] = src[a].n ? src[a].n : 1;
    for (int k = 0; k < g->nv[a]; k++)
      g->vals[a][k] = !src[a].n ? src[a].def : src[a].d ? src[a].d[k]
                                                        : (double)src[a].i[k];
    cap *= (size_t)g->nv[a];
  }
  return cap;
}

/* Stage 3: the configuration at terrain t, noise z, planner p and the
 * odometer's position `at` (the values a planner does not take stay 0). */
static void config_at(const mcp_exp_spec *s, const axes *g, int t, int z, int p, const int *at,
                      mcp_exp_config *x) {
  const double(*vals)[MCP_EXP_MAX_LIST] = g->vals;
  mcp_planner_kind kind = s->planners[p];
  int blind = kind == MCP_PLANNER_BLIND, mcds = kind == MCP_PLANNER_MCDS;
  mcp_planner_cfg def;
  mcp_planner_cfg_default(&def, kind);
  memset(x, 0, sizeof *x);
  snprintf(x->domain, sizeof x->domain, "%s", s->domain);
  snprintf(x->terrain, sizeof x->terrain, "%s", s->terrains[t]);
  x->planner = kind;
  x->no_seed = mcds && s->planner_no_seed[p];
  x->uct_choice = kind == MCP_PLANNER_UCT ? s->planner_uct_choice[p] : 0;
  x->reroot = kind == MCP_PLANNER_UCT && s->planner_reroot[p];
  x->noise_tree = mcds && s->planner_noise_tree[p];
  x->noise = s->noises[z];
  x->duration = s->duration;
  x->view.err.model = vals[AX_ME][at[AX_ME]];
  if (s->world_model) snprintf(x->world_model, sizeof x->world_model, "%s",
                               s->world_model_label);
  if (!blind) {
    x->horizon = vals[AX_H][at[AX_H]];
    x->budget = vals[AX_B][at[AX_B]];
    double cp = vals[AX_CP][at[AX_CP]];
    x->cp = isnan(cp) ? def.cp : cp;
    x->noise_samples = (int)vals[AX_K][at[AX_K]];
    x->fall_tau = vals[AX_TAU][at[AX_TAU]];
    x->preset = (int)vals[AX_PRESET][at[AX_PRESET]];
    x->view.err.terrain = vals[AX_TE][at[AX_TE]];
    x->view.err.terrain_fresh = x->view.err.terrain > 0 && s->terrain_fresh;
    x->view.err.state_pos = vals[AX_SP][at[AX_SP]];
    x->view.err.state_vel = vals[AX_SV][at[AX_SV]];
    x->view.ground_fix = (int)vals[AX_GF][at[AX_GF]];
    x->view.world_samples = (int)vals[AX_WS][at[AX_WS]];
    x->noise_share = vals[AX_NS][at[AX_NS]];
    /* Fusion has something to fuse only with a fresh map error. */
    x->view.map_fusion = x->view.err.terrain_fresh ? (int)vals[AX_MF][at[AX_MF]] : 0;
    x->view.edge_margin = vals[AX_EM][at[AX_EM]];
    x->view.contact_base = s->contact_base;
    x->view.leg_velocity = s->leg_velocity;
    x->view.state_filter = s->state_filter;
    x->view.state_filter_axes = s->state_filter > 0 ? (unsigned)s->state_filter_axes : 0;
    x->view.state_kalman = s->state_kalman;
    x->view.model_id = (int)vals[AX_MID][at[AX_MID]];
    /* A sigma means something only to an identification. */
    x->view.model_id_sigma = x->view.model_id ? vals[AX_MIS][at[AX_MIS]] : 0;
    /* Version 7's: kept or dropped once the preset has said whether there
     * is a Kalman filter (mcp_exp_spec_configs). */
    x->view.state_kalman_gate = vals[AX_KG][at[AX_KG]];
    x->view.model_id_grid = (int)vals[AX_MIG][at[AX_MIG]];
    x->view.model_id_params = s->model_id_params;
    /* Version 8's: kept or dropped once the preset has said its part
     * (mcp_exp_spec_configs). */
    x->view.foot_fusion = (int)vals[AX_FF][at[AX_FF]];
    x->view.margin_shrink = (int)vals[AX_MS][at[AX_MS]];
  } else {
    x->noise_share = 0.1;
  }
  if (mcds) {
    x->dgen = (mcp_dgen_kind)(int)vals[AX_G][at[AX_G]];
    x->reuse = (int)vals[AX_U][at[AX_U]];
  }
}

/* The whole grid, stage by stage: the spec checked, its axes, then every
 * combination in order (stage 4: the odometer), a repeat kept once. */
long mcp_exp_spec_configs(const mcp_exp_spec *s, mcp_exp_config **out,
                          char *why, size_t wn) {
  *out = NULL;
  int rc = spec_check_lists(s, why, wn);
  if (!rc) rc = spec_check_values(s, why, wn);
  if (rc) return rc;
  axes g;
  size_t cap = spec_axes(s, &g);
  if (cap > ((size_t)1 << 24)) {
    snprintf(why, wn, "a grid of %zu configurations: too large", cap);
    return MCP_ERR_CONFIG;
  }
  mcp_exp_config *c = calloc(cap ? cap : 1, sizeof *c);
  if (!c) {
    snprintf(why, wn, "out of memory");
    return MCP_ERR_SIZE;
  }
  long n = 0;
  for (int t = 0; t < s->n_terrains; t++)
    for (int z = 0; z < s->n_noises; z++)
      for (int p = 0; p < s->n_planners; p++) {
        mcp_planner_kind kind = s->planners[p];
        int blind = kind == MCP_PLANNER_BLIND, mcds = kind == MCP_PLANNER_MCDS;
        int len[AX__N], at[AX__N] = {0};
        for (int a = 0; a < AX__N; a++)
          len[a] = (axis_scope[a] == PLANNED && blind) || (axis_scope[a] == MCDS_ONLY && !mcds)
                       ? 1
                       : g.nv[a];
        for (;;) {
          mcp_exp_config x;
          config_at(s, &g, t, z, p, at, &x);
          int keep = !(x.reroot && x.noise_samples); /* see uct.c */
          if (keep && x.preset == MCP_PRESET_ROBOT) expand_preset(s, &x);
          /* --state-kalman-bias: for the configurations whose base is
           * Kalman filtered (not a column of the results file: one value
           * a file). */
          if (x.view.state_kalman > 0) x.view.state_kalman_bias = s->state_kalman_bias;
          /* A gate and a grid act only through a Kalman filter, the
           * parameters only on a grid (as a sigma only with --model-id):
           * without, the configuration runs once, with them 0. */
          if (!(x.view.state_kalman > 0)) {
            x.view.state_kalman_gate = 0;
            x.view.model_id_grid = 0;
          }
          if (!x.view.model_id_grid) x.view.model_id_params = 0;
          /* Foot fusion weighs the map's error against the report's
           * position error (estimate.c refuses it without both): without,
           * the configuration runs once, with 0. */
          if (!(x.view.err.state_pos > 0 && x.view.err.terrain > 0)) x.view.foot_fusion = 0;
          /* A margin shrinks only as maps are fused (estimate.c refuses it
           * without fusion and a margin): without, it runs once, with 0. */
          if (!(x.view.map_fusion && x.view.edge_margin > 0)) x.view.margin_shrink = 0;
          /* A value repeated in a list would run twice under one key. */
          for (long j = 0; keep && j < n; j++)
            if (mcp_exp_config_eq(&c[j], &x)) keep = 0;
          if (keep) c[n++] = x;
          /* The next combination: the last axis turns fastest. */
          int a = AX__N - 1;
          while (a >= 0 && ++at[a] == len[a]) at[a--] = 0;
          if (a < 0) break;
        }
      }
  /* A gate, a grid, grid parameters or foot fusion asked for that no
   * configuration can take would vanish from the results unsaid: refused,
   * in mcplan-run's words. */
  int kalman_any = 0, grid_any = 0, ffuse_any = 0, shrink_any = 0;
  for (long j = 0; j < n; j++) {
    kalman_any |= c[j].view.state_kalman > 0;
    grid_any |= c[j].view.model_id_grid > 0;
    ffuse_any |= c[j].view.foot_fusion;
    shrink_any |= c[j].view.margin_shrink;
  }
  const char *unused = NULL;
  for (int k = 0; k < s->n_kalman_gates && !kalman_any && !unused; k++)
    if (s->kalman_gates[k] > 0) unused = "--state-kalman-gate needs --state-kalman";
  for (int k = 0; k < s->n_model_id_grids && !kalman_any && !unused; k++)
    if (s->model_id_grids[k] > 0)
      unused = "--model-id-grid needs --state-kalman (it weighs the filter's innovations)";
  if (!unused && s->model_id_params && !grid_any)
    unused = "--model-id-params needs --model-id-grid";
  for (int k = 0; k < s->n_foot_fusions && !ffuse_any && !unused; k++)
    if (s->foot_fusions[k])
      unused =
          "--foot-fusion needs a position error and a map error (--state-error-pos and "
          "--terrain-error above 0)";
  for (int k = 0; k < s->n_margin_shrinks && !shrink_any && !unused; k++)
    if (s->margin_shrinks[k])
      unused = "--margin-shrink needs --map-fusion and --edge-margin (a fresh map error fused, a margin)";
  if (unused) {
    free(c);
    snprintf(why, wn, "%s", unused);
    return MCP_ERR_CONFIG;
  }
  *out = c;
  return n;
}

static int cmp_row(const void *a, const void *b) {
  return mcp_exp_row_cmp(a, b);
}

long mcp_exp_spec_pending(const mcp_exp_spec *s, const mcp_exp_config *cfgs,
                          long n_cfg, const mcp_exp_rows *done, long **out,
                          long *n_slice) {
  long total = n_cfg * s->trials;
  long *pending = malloc(sizeof *pending * (size_t)(total / s->shard_n + 1));
  *out = pending;
  *n_slice = 0;
  if (!pending) return MCP_ERR_SIZE;
  long n = 0;
  for (long u = 0; u < total; u++) {
    if (!mcp_exp_spec_shard_has(u, s->shard_k, s->shard_n)) continue;
    (*n_slice)++;
    mcp_exp_row key;
    memset(&key, 0, sizeof key);
    key.cfg = cfgs[u % n_cfg];
    key.trial = u / n_cfg;
    if (done && done->n &&
        bsearch(&key, done->v, done->n, sizeof key, cmp_row))
      continue;
    pending[n++] = u;
  }
  return n;
}
