#include "lcm/terrain.h"

#include <math.h>
#include <string.h>

#include "lcm/msg.h"

/* Same level (or the same gap) at both points. */
static int same(double a, double b) {
  if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
  return fabs(a - b) < 1e-9;
}

/* The edge between xa (ground ga) and xb, where the ground stops being ga. */
static double edge(const mcp_world *w, double xa, double ga, double xb) {
  for (int k = 0; k < 40; k++) {
    double m = 0.5 * (xa + xb);
    if (same(mcp_world_ground(w, m), ga))
      xa = m;
    else
      xb = m;
  }
  return xb;
}

int mlcm_terrain_scan(const mcp_world *w, double x0, double x1, double *px0,
                      double *px1, double *pz, int max) {
  int n = 0;
  long steps = lround((x1 - x0) / MLCM_TERRAIN_DX);
  double start = x0, prev = x0, level = mcp_world_ground(w, x0);
  for (long i = 1; i <= steps && n < max; i++) {
    double x = i == steps ? x1 : x0 + (double)i * MLCM_TERRAIN_DX;
    double g = mcp_world_ground(w, x);
    if (same(g, level)) {
      prev = x;
      continue;
    }
    /* The level changes inside (prev, x]: a platform (or a gap) ends. */
    double e = edge(w, prev, level, x);
    if (!isnan(level) && e > start) {
      px0[n] = start;
      px1[n] = e;
      pz[n] = level;
      n++;
    }
    start = e;
    prev = x;
    level = g;
  }
  if (n < max && !isnan(level) && x1 > start) {
    px0[n] = start;
    px1[n] = x1;
    pz[n] = level;
    n++;
  }
  return n;
}

static uint64_t fnv(uint64_t h, uint64_t v) {
  for (int b = 0; b < 8; b++) {
    h ^= (v >> (8 * b)) & 0xff;
    h *= 1099511628211ULL;
  }
  return h;
}

int64_t mlcm_terrain_id(const mcplan_terrain_t *m) {
  uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < 16; i++) h = fnv(h, m->domain[i]);
  for (int i = 0; i < 16; i++) h = fnv(h, m->kind[i]);
  h = fnv(h, (uint64_t)m->terrain_seed);
  int n = m->n_platforms < 0 ? 0 : m->n_platforms > MCPLAN_TERRAIN_T_MAX_PLATFORMS
                                        ? MCPLAN_TERRAIN_T_MAX_PLATFORMS : m->n_platforms;
  h = fnv(h, (uint64_t)n);
  for (int i = 0; i < n; i++) {
    h = fnv(h, (uint64_t)llround(m->x0[i] * 1e4));
    h = fnv(h, (uint64_t)llround(m->x1[i] * 1e4));
    h = fnv(h, (uint64_t)llround(m->z[i] * 1e4));
  }
  return h ? (int64_t)h : 1;
}

int64_t mlcm_terrain_fill(mcplan_terrain_t *m, const mcp_world *w,
                          const char *kind, uint64_t seed, int64_t run_id) {
  memset(m, 0, sizeof *m);
  const mcp_domain *d = mcp_world_domain(w);
  m->utime = mlcm_utime_now();
  m->run_id = run_id;
  mlcm_name_put(m->domain, d->name);
  mlcm_name_put(m->kind, kind);
  m->terrain_seed = (int64_t)seed;
  m->cycle = d->cycle;
  m->n_platforms = mlcm_terrain_scan(w, MLCM_TERRAIN_X0, MLCM_TERRAIN_X1, m->x0,
                                     m->x1, m->z, MCPLAN_TERRAIN_T_MAX_PLATFORMS);
  m->terrain_id = mlcm_terrain_id(m);
  return m->terrain_id;
}

int mlcm_terrain_check(const mcplan_terrain_t *m) {
  if (m->n_platforms < 0 || m->n_platforms > MCPLAN_TERRAIN_T_MAX_PLATFORMS)
    return MLCM_REJ_VALUE;
  if (!isfinite(m->cycle) || !(m->cycle > 0) || m->run_id == 0)
    return MLCM_REJ_VALUE;
  for (int i = 0; i < m->n_platforms; i++) {
    if (!isfinite(m->x0[i]) || !isfinite(m->x1[i]) || !isfinite(m->z[i]) ||
        !(m->x0[i] < m->x1[i]) || (i > 0 && m->x0[i] < m->x1[i - 1]))
      return MLCM_REJ_VALUE;
  }
  if (mlcm_terrain_id(m) != m->terrain_id)
    return MLCM_REJ_VALUE;
  return MLCM_ACCEPT;
}

int mlcm_terrain_accept(const void *buf, int len, const mcp_domain *d,
                        mcplan_terrain_t *m) {
  int r = mlcm_terrain_parse(buf, len, m);
  if (r == MLCM_ACCEPT) r = mlcm_terrain_check(m);
  if (r == MLCM_ACCEPT && !mlcm_name_eq(m->domain, d->name)) r = MLCM_REJ_DOMAIN;
  return r;
}

void mlcm_terrain_source(const mcplan_terrain_t *m, mlcm_terrain_src *src) {
  mlcm_name_get(m->kind, src->kind);
  src->seed = (uint64_t)m->terrain_seed;
  src->id = m->terrain_id;
}

void mlcm_terrain_world_cfg(const mlcm_terrain_src *src, mcp_world_cfg *wc) {
  wc->terrain = src->kind;
  wc->terrain_seed = src->seed;
}
