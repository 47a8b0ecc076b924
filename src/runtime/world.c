/* Worlds of any kind: the calls every backend answers through its hooks
 * (world_impl.h), and the one cycle every program steps a world with. */
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "mcplan/rng.h"
#include "runtime/world_impl.h"

void *mcp_world_zalloc(size_t size, char *why, size_t n) {
  void *p = calloc(1, size);
  if (!p) snprintf(why, n, "out of memory");
  return p;
}

mcp_world *mcp_world_open(const mcp_world_kind *kind, const mcp_world_cfg *cfg,
                          char *why, size_t n) {
  return mcp_world_open_on(kind, cfg, NULL, why, n);
}

mcp_world *mcp_world_open_on(const mcp_world_kind *kind, const mcp_world_cfg *cfg,
                             const struct mtf_terrain *terrain, char *why,
                             size_t n) {
  char dummy[8];
  if (!why) {
    why = dummy;
    n = sizeof dummy;
  }
  if (!kind || !kind->open || !cfg) {
    snprintf(why, n, "no world kind given");
    return NULL;
  }
  mcp_world *w = mcp_world_zalloc(sizeof *w, why, n);
  if (!w) return NULL;
  w->terrain_in = terrain;
  if (kind->open(w, cfg, why, n) < 0) {
    free(w);
    return NULL;
  }
  w->terrain_in = NULL;
  w->kind = kind;
  return w;
}

void mcp_world_free(mcp_world *w) {
  if (!w) return;
  if (w->free_impl) w->free_impl(w->impl);
  free(w);
}

const mcp_world_kind *mcp_world_kind_of(const mcp_world *w) { return w->kind; }

const char *mcp_world_terrain(const mcp_world *w) { return w->terrain; }

int mcp_world_threads(mcp_world *w, int threads) {
  if (!w || threads < 1 || threads > MCP_MAX_THREADS) return MCP_ERR_CONFIG;
  return w->threads ? w->threads(w, threads) : MCP_OK;
}

const mcp_domain *mcp_world_domain(const mcp_world *w) { return &w->dom; }

void mcp_world_start(const mcp_world *w, void *state) { w->start(w->impl, state); }

void mcp_world_svg_terrain(const mcp_world *w, FILE *f, double x0, double x1,
                           double ztop, double scale) {
  if (w->svg_terrain) w->svg_terrain(w->impl, f, x0, x1, ztop, scale);
}

int mcp_world_success(const mcp_world *w, const mcp_features *acc) {
  if (acc->terminal) return 0;
  return w->success ? w->success(w->impl, acc) : 1;
}

double mcp_world_ground(const mcp_world *w, double x) {
  return w->ground ? w->ground(w->impl, x) : 0.0;
}

int mcp_world_terrain_data(const mcp_world *w, struct mtf_terrain *out) {
  if (!w || !out) return MCP_ERR_ARG;
  return w->terrain_data ? w->terrain_data(w->impl, out) : MCP_ERR_CONFIG;
}

int mcp_world_perturb(mcp_world *w, double f, uint64_t seed, char *why,
                      size_t n) {
  if (!w || !isfinite(f) || f < 0 || f > 0.9) return MCP_ERR_ARG;
  if (f == 0) return MCP_OK;
  mcp_rng r;
  mcp_rng_seed(&r, seed);
  if (w->set_params) {
    /* The factors in the parameters' order, then set in place. */
    double factor[MCP_MAX_PARAMS];
    int rc = mcp_world_model_factors(w, f, seed, factor);
    return rc ? rc : w->set_params(w->impl, factor, why, n);
  }
  if (!w->perturb) {
    if (why) snprintf(why, n, "%s has no model parameters to perturb", w->dom.name);
    return MCP_ERR_CONFIG;
  }
  return w->perturb(w->impl, f, &r, why, n);
}

int mcp_world_params(const mcp_world *w) { return w && w->set_params ? w->n_params : 0; }

const char *mcp_world_param_name(const mcp_world *w, int k) {
  return k >= 0 && k < mcp_world_params(w) ? w->param_names[k] : NULL;
}

int mcp_world_model_factors(const mcp_world *w, double f, uint64_t seed, double *factor) {
  int np = mcp_world_params(w);
  if (np <= 0 || !factor || !isfinite(f) || f < 0 || f > 0.9) return MCP_ERR_ARG;
  mcp_rng r;
  mcp_rng_seed(&r, seed);
  for (int k = 0; k < np; k++) factor[k] = 1.0 + f * (2.0 * mcp_rng_uniform(&r) - 1.0);
  return MCP_OK;
}

int mcp_world_set_params(mcp_world *w, const double *factor, char *why, size_t n) {
  if (!w || !factor) return MCP_ERR_ARG;
  if (!w->set_params) {
    if (why) snprintf(why, n, "%s cannot set its model parameters in place", w->dom.name);
    return MCP_ERR_CONFIG;
  }
  return w->set_params(w->impl, factor, why, n);
}

int mcp_world_has_estimator(const mcp_world *w) {
  return w && w->base && w->shift_base;
}

int mcp_world_estimate(const mcp_world *w, struct mcp_portable *p, double pos,
                       double vel, mcp_rng *rng) {
  if (!w || !p || !rng) return MCP_ERR_ARG;
  if (!mcp_world_has_estimator(w)) return MCP_ERR_CONFIG;
  /* As view.c's estimate: one draw per base coordinate, positions first. */
  double b[MCP_MAX_BASE], d[MCP_MAX_BASE];
  int nb = w->base(w->impl, p, b);
  if (nb < 0 || nb > MCP_MAX_BASE) return MCP_ERR_STATE;
  for (int k = 0; k < nb; k++) d[k] = (k < nb / 2 ? pos : vel) * mcp_rng_normal(rng);
  return w->shift_base(w->impl, p, d);
}

int mcp_world_set_terrain(mcp_world *w, const struct mtf_terrain *t,
                          char *why, size_t n) {
  if (!w || !t) return MCP_ERR_ARG;
  if (!w->set_terrain) {
    if (why) snprintf(why, n, "%s cannot take a new terrain in place", w->dom.name);
    return MCP_ERR_CONFIG;
  }
  return w->set_terrain(w->impl, t, why, n);
}

int mcp_world_export(const mcp_world *w, const void *state,
                     struct mcp_portable *out) {
  if (!w || !state || !out) return MCP_ERR_ARG;
  return w->export_state ? w->export_state(w->impl, state, out) : MCP_ERR_CONFIG;
}

int mcp_world_import(const mcp_world *w, const struct mcp_portable *p,
                     void *state) {
  if (!w || !p || !state) return MCP_ERR_ARG;
  return w->import_state ? w->import_state(w->impl, p, state) : MCP_ERR_CONFIG;
}

int mcp_world_cycle(mcp_world *w, void *state, int action, double noise,
                    mcp_rng *rng, mcp_features *acc, double sample_dt,
                    mcp_sample_cb on_sample, void *user) {
  const mcp_domain *d = &w->dom;
  if (action < 0 || action >= d->n_actions) return MCP_ERR_ACTION;
  /* The paper's stochastic world: an impulse on the velocities before each
   * simulator call. The planner's model never sees it. */
  if (noise > 0) {
    double dv[64];
    int n = d->n_noise < 64 ? d->n_noise : 64;
    for (int k = 0; k < n; k++) dv[k] = noise * mcp_rng_normal(rng);
    d->perturb(d->ctx, state, dv);
  }
  if (!on_sample || sample_dt <= 0 || sample_dt >= d->cycle)
    return d->advance(d->ctx, state, action, d->cycle, acc);
  int chunks = (int)lround(d->cycle / sample_dt);
  double step = d->cycle / chunks;
  for (int k = 0; k < chunks && !acc->terminal; k++) {
    int rc = d->advance(d->ctx, state, action, step, acc);
    if (rc) return rc;
    mcp_obs obs;
    d->observe(d->ctx, state, &obs);
    on_sample(user, &obs);
  }
  return MCP_OK;
}

/* By name, over the list the program handed in (mcp_world_use): one
 * pointer, written at start before any thread, read by every lookup. Core
 * knows only its own kind; a library above it (Cassie's) offers its list
 * as a function, so no list is defined twice and no link order picks
 * one. */
static const mcp_world_kind *const core_kinds[] = {&mcp_world_kind_biped2d, NULL};
static const mcp_world_kind *const *kinds_in_use = core_kinds;

const mcp_world_kind *const *mcp_world_kinds_core(void) { return core_kinds; }

static const mcp_world_kind *kind_find_in(const mcp_world_kind *const *kinds,
                                          const char *name) {
  for (int k = 0; name && kinds[k]; k++)
    if (!strcmp(kinds[k]->name, name)) return kinds[k];
  return NULL;
}

int mcp_world_use(const mcp_world_kind *const *kinds) {
  if (!kinds) kinds = core_kinds;
  if (!kinds[0]) return MCP_ERR_ARG;
  for (int k = 0; kinds[k]; k++) {
    if (!kinds[k]->name || !kinds[k]->open) return MCP_ERR_ARG;
    for (int j = 0; j < k; j++)
      if (!strcmp(kinds[j]->name, kinds[k]->name)) return MCP_ERR_ARG;
  }
  kinds_in_use = kinds;
  return MCP_OK;
}

const mcp_world_kind *const *mcp_world_kinds(void) { return kinds_in_use; }

static mcp_world *create_in(const mcp_world_kind *const *kinds,
                            const mcp_world_cfg *cfg,
                            const struct mtf_terrain *terrain, char *why,
                            size_t n) {
  if (!why) n = 0; /* snprintf writes nothing then; mcp_world_open_on has its own */
  if (!cfg || !cfg->domain) {
    snprintf(why, n, "no domain given");
    return NULL;
  }
  const mcp_world_kind *kind = kind_find_in(kinds, cfg->domain);
  if (!kind) {
    size_t used = (size_t)snprintf(why, n, "unknown domain '%s' (", cfg->domain);
    for (int k = 0; kinds[k] && used < n; k++)
      used += (size_t)snprintf(why + used, n - used, "%s%s",
                               k ? (kinds[k + 1] ? ", " : " or ") : "",
                               kinds[k]->name);
    if (used < n) snprintf(why + used, n - used, ")");
    return NULL;
  }
  return mcp_world_open_on(kind, cfg, terrain, why, n);
}

const mcp_world_kind *mcp_world_kind_find(const char *name) {
  return kind_find_in(mcp_world_kinds(), name);
}

mcp_world *mcp_world_create(const mcp_world_cfg *cfg, char *why, size_t n) {
  return create_in(mcp_world_kinds(), cfg, NULL, why, n);
}

mcp_world *mcp_world_create_on(const mcp_world_cfg *cfg,
                               const struct mtf_terrain *terrain, char *why,
                               size_t n) {
  return create_in(mcp_world_kinds(), cfg, terrain, why, n);
}
