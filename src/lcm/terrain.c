#include "lcm/terrain.h"

#include <math.h>
#include <string.h>

#include "lcm/msg.h"
#include "lcm/robot.h"
#include "mcplan/terrain_file.h"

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

/* The exact bits of a coordinate (-0 counts as 0). */
static uint64_t bits(double v) {
  if (v == 0) v = 0;
  uint64_t u;
  memcpy(&u, &v, sizeof u);
  return u;
}

int64_t mlcm_terrain_id(const mcplan_terrain_t *m) {
  uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < 16; i++) h = fnv(h, m->domain[i]);
  int n = m->n_platforms < 0 ? 0 : m->n_platforms > MCPLAN_TERRAIN_T_MAX_PLATFORMS ? MCPLAN_TERRAIN_T_MAX_PLATFORMS
                                                                                   : m->n_platforms;
  h = fnv(h, (uint64_t)n);
  for (int i = 0; i < n; i++) {
    h = fnv(h, bits(m->x0[i]));
    h = fnv(h, bits(m->x1[i]));
    h = fnv(h, bits(m->z[i]));
  }
  int nb = m->n_boxes < 0 ? 0 : m->n_boxes > MCPLAN_TERRAIN_T_MAX_BOXES ? MCPLAN_TERRAIN_T_MAX_BOXES
                                                                        : m->n_boxes;
  h = fnv(h, (uint64_t)nb);
  for (int i = 0; i < nb; i++) {
    const double v[6] = {m->box_x[i], m->box_y[i], m->box_yaw[i],
                         m->box_hx[i], m->box_hy[i], m->box_hz[i]};
    for (int k = 0; k < 6; k++) h = fnv(h, bits(v[k]));
  }
  return h ? (int64_t)h : 1;
}

int64_t mlcm_terrain_fill_data(mcplan_terrain_t *m, const char *domain,
                               double cycle, const mtf_terrain *t,
                               const char *kind, uint64_t seed, int64_t run_id) {
  memset(m, 0, sizeof *m);
  m->utime = mlcm_utime_now();
  m->run_id = run_id;
  mlcm_name_put(m->domain, domain);
  mlcm_name_put(m->kind, kind);
  m->terrain_seed = (int64_t)seed;
  m->cycle = cycle;
  mlcm_terrain_put(m, t);
  m->terrain_id = mlcm_terrain_id(m);
  return m->terrain_id;
}

int64_t mlcm_terrain_fill(mcplan_terrain_t *m, const mcp_world *w,
                          const char *kind, uint64_t seed, int64_t run_id) {
  const mcp_domain *d = mcp_world_domain(w);
  mtf_terrain t;
  if (mcp_world_terrain_data(w, &t) == MCP_OK)
    return mlcm_terrain_fill_data(m, d->name, d->cycle, &t, kind, seed, run_id);
  /* A world that cannot list its terrain: its ground profile, scanned. */
  memset(m, 0, sizeof *m);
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
  if (m->n_boxes < 0 || m->n_boxes > MCPLAN_TERRAIN_T_MAX_BOXES)
    return MLCM_REJ_VALUE;
  /* The rules of a terrain file (mtf_check), on the message in place. */
  for (int i = 0; i < m->n_platforms; i++) {
    if (!isfinite(m->x0[i]) || !isfinite(m->x1[i]) || !isfinite(m->z[i]) ||
        fabs(m->x0[i]) > MTF_MAX_COORD || fabs(m->x1[i]) > MTF_MAX_COORD ||
        fabs(m->z[i]) > MTF_MAX_COORD ||
        !(m->x0[i] < m->x1[i]) || (i > 0 && m->x0[i] < m->x1[i - 1]))
      return MLCM_REJ_VALUE;
  }
  for (int i = 0; i < m->n_boxes; i++) {
    const double v[6] = {m->box_x[i], m->box_y[i], m->box_yaw[i],
                         m->box_hx[i], m->box_hy[i], m->box_hz[i]};
    for (int k = 0; k < 6; k++)
      if (!isfinite(v[k]) || fabs(v[k]) > MTF_MAX_COORD || (k >= 3 && !(v[k] > 0)))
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
  /* Checked by mlcm_terrain_accept already: this cannot fail then. */
  if (mlcm_terrain_get(m, &src->data) != MLCM_ACCEPT) src->data.n_platforms = 0;
}

void mlcm_terrain_world_cfg(const mlcm_terrain_src *src, mcp_world_cfg *wc) {
  wc->terrain = src->kind[0] ? src->kind : NULL;
  wc->terrain_seed = src->seed;
}
