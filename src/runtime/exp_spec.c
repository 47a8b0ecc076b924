/* The grid of an experiment: its defaults, its configurations, the units
 * of a shard and the ones a results file does not hold yet. Pure: no
 * files, no output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"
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
      snprintf(why, wn, "terrain file name '%s' is not a results name "
               "(letters, digits, _ - .)", s->terrain_label);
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

long mcp_exp_spec_configs(const mcp_exp_spec *s, mcp_exp_config **out,
                          char *why, size_t wn) {
  *out = NULL;
  const struct { const char *flag; int n; } lists[] = {
      {"--planner", s->n_planners}, {"--horizon", s->n_horizons},
      {"--budget", s->n_budgets},   {"--noise", s->n_noises},
      {"--terrain", s->n_terrains}, {"--noise-samples", s->n_ksamples},
      {"--fall-tau", s->n_fall_taus}};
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
  for (int g = 0; g < s->n_reuses; g++)
    if (s->reuses[g] != 0 && s->reuses[g] != 1) {
      snprintf(why, wn, "--reuse: 0 or 1, not %d", s->reuses[g]);
      return MCP_ERR_CONFIG;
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
  /* No list given: the paper's uniform generator, no reuse. */
  static const mcp_dgen_kind uniform_only[1] = {MCP_DGEN_UNIFORM};
  static const int no_reuse[1] = {0};
  const mcp_dgen_kind *dgens = s->n_dgens ? s->dgens : uniform_only;
  const int *reuses = s->n_reuses ? s->reuses : no_reuse;
  int n_dgens = s->n_dgens ? s->n_dgens : 1;
  int n_reuses = s->n_reuses ? s->n_reuses : 1;
  size_t cap = (size_t)s->n_terrains * (size_t)s->n_noises *
               (size_t)s->n_planners * (size_t)s->n_horizons *
               (size_t)s->n_budgets * (size_t)(s->n_cps ? s->n_cps : 1) *
               (size_t)s->n_ksamples * (size_t)n_dgens * (size_t)n_reuses *
               (size_t)s->n_fall_taus;
  mcp_exp_config *c = calloc(cap, sizeof *c);
  if (!c) {
    snprintf(why, wn, "out of memory");
    return MCP_ERR_SIZE;
  }
  long n = 0;
  for (int t = 0; t < s->n_terrains; t++)
    for (int z = 0; z < s->n_noises; z++)
      for (int p = 0; p < s->n_planners; p++) {
        mcp_planner_kind kind = s->planners[p];
        int blind = kind == MCP_PLANNER_BLIND;
        mcp_planner_cfg def;
        mcp_planner_cfg_default(&def, kind);
        int nh = blind ? 1 : s->n_horizons, nb = blind ? 1 : s->n_budgets;
        int nc = blind || !s->n_cps ? 1 : s->n_cps;
        int nk = blind ? 1 : s->n_ksamples, nf = blind ? 1 : s->n_fall_taus;
        /* Generators and reuse are MCDS's: other planners run once. */
        int mcds = kind == MCP_PLANNER_MCDS;
        int ng = mcds ? n_dgens : 1, nr = mcds ? n_reuses : 1;
        for (int h = 0; h < nh; h++)
          for (int b = 0; b < nb; b++)
            for (int k = 0; k < nc; k++)
            for (int q = 0; q < nk; q++)
              for (int g = 0; g < ng; g++)
                for (int u = 0; u < nr; u++)
                  for (int w = 0; w < nf; w++) {
              mcp_exp_config x;
              memset(&x, 0, sizeof x);
              snprintf(x.domain, sizeof x.domain, "%s", s->domain);
              snprintf(x.terrain, sizeof x.terrain, "%s", s->terrains[t]);
              x.planner = kind;
              x.no_seed = kind == MCP_PLANNER_MCDS && s->planner_no_seed[p];
              x.uct_choice = kind == MCP_PLANNER_UCT ? s->planner_uct_choice[p] : 0;
              x.reroot = kind == MCP_PLANNER_UCT && s->planner_reroot[p];
              x.noise_tree = kind == MCP_PLANNER_MCDS && s->planner_noise_tree[p];
              x.noise_samples = blind ? 0 : s->ksamples[q];
              if (x.reroot && x.noise_samples) continue; /* see uct.c */
              x.dgen = mcds ? dgens[g] : MCP_DGEN_UNIFORM;
              x.reuse = mcds ? reuses[u] : 0;
              x.fall_tau = blind ? 0.0 : s->fall_taus[w];
              x.noise = s->noises[z];
              x.duration = s->duration;
              if (!blind) {
                x.horizon = s->horizons[h];
                x.budget = s->budgets[b];
                x.cp = s->n_cps ? s->cps[k] : def.cp;
              }
              /* A value repeated in a list would run twice under one key. */
              int dup = 0;
              for (long j = 0; j < n && !dup; j++)
                dup = mcp_exp_config_eq(&c[j], &x);
              if (!dup) c[n++] = x;
            }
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
