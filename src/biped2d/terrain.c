/* The planar terrains: platforms generated from a kind (flat, steps, gaps)
 * and a seed, and the queries the model and the pictures need (height under
 * x, distance to an edge, contact with a platform's top or face). A terrain
 * is a small fixed array, so worlds and planners copy it freely. */
#include <math.h>
#include <string.h>

#include "mcplan/biped2d.h"
#include "mcplan/rng.h"

static const char *const kind_names[B2D_TERRAIN_KINDS] = {"flat", "steps", "gaps"};

int b2d_terrain_parse_kind(const char *name) {
  if (!name) return -1;
  for (int k = 0; k < B2D_TERRAIN_KINDS; k++)
    if (strcmp(name, kind_names[k]) == 0) return k;
  return -1;
}

const char *b2d_terrain_kind_name(int kind) {
  if (kind < 0 || kind >= B2D_TERRAIN_KINDS) return NULL;
  return kind_names[kind];
}

int b2d_terrain_finish(b2d_terrain *t) {
  if (!t || t->n < 1 || t->n > B2D_MAX_PLATFORMS) return MCP_ERR_ARG;
  for (int i = 0; i < t->n; i++) {
    const b2d_platform *p = &t->p[i];
    if (!isfinite(p->x0) || !isfinite(p->x1) || !isfinite(p->h) || !(p->x1 > p->x0))
      return MCP_ERR_ARG;
    if (i > 0 && p->x0 < t->p[i - 1].x1) return MCP_ERR_ARG;
  }
  /* Cells no wider than the narrowest thing we generate keep the scan in
   * b2d_terrain_contact to a step or two. */
  double x0 = t->p[0].x0, x1 = t->p[t->n - 1].x1;
  t->grid_x0 = x0;
  t->ncell = B2D_GRID;
  t->grid_inv = B2D_GRID / (x1 - x0);
  int j = 0;
  for (int c = 0; c < B2D_GRID; c++) {
    double xc = x0 + c / t->grid_inv;
    while (j < t->n - 1 && t->p[j].x1 <= xc) j++;
    t->cell[c] = (uint16_t)j;
  }
  return MCP_OK;
}

int b2d_terrain_generate(b2d_terrain *t, int kind, uint64_t seed, double length) {
  if (!t || kind < 0 || kind >= B2D_TERRAIN_KINDS || isnan(length)) return MCP_ERR_ARG;
  if (length <= 0) length = 60.0;
  memset(t, 0, sizeof *t);
  t->kind = kind;
  t->seed = seed;
  t->length = length;
  mcp_rng r;
  mcp_rng_seed(&r, seed);
  t->p[0] = (b2d_platform){-2.0, 2.0, 0.0};
  t->n = 1;
  if (kind == B2D_TERRAIN_FLAT) {
    t->p[0].x1 = length + 10.0;
    return b2d_terrain_finish(t);
  }
  double x = 2.0, h = 0.0;
  while (x < length) {
    if (t->n >= B2D_MAX_PLATFORMS) return MCP_ERR_SIZE;
    /* Draw in a fixed order (gap, width, height) so a kind's stream is the
     * same whatever the length. */
    double gap = mcp_rng_range(&r, 0.1, 0.2);
    double w = mcp_rng_range(&r, 0.3, 1.0);
    h += mcp_rng_range(&r, -0.1, 0.1);
    if (kind == B2D_TERRAIN_STEPS) gap = 0.0;
    x += gap;
    t->p[t->n++] = (b2d_platform){x, x + w, h};
    x += w;
  }
  /* A last wide platform so a run that outlasts `length` does not end in a
   * cliff. */
  if (t->n >= B2D_MAX_PLATFORMS) return MCP_ERR_SIZE;
  double gap = kind == B2D_TERRAIN_GAPS ? 0.15 : 0.0;
  t->p[t->n] = (b2d_platform){x + gap, x + gap + 10.0, h};
  t->n++;
  return b2d_terrain_finish(t);
}

/* Index of the platform with x0 <= x < x1, or -1 (gap, or off the ends). */
static int platform_at(const b2d_terrain *t, double x) {
  double c = (x - t->grid_x0) * t->grid_inv;
  if (!(c >= 0.0) || c >= t->ncell) return -1;
  int j = t->cell[(int)c];
  while (j < t->n - 1 && t->p[j].x1 <= x) j++;
  const b2d_platform *p = &t->p[j];
  return (x >= p->x0 && x < p->x1) ? j : -1;
}

double b2d_terrain_edge_distance(const b2d_terrain *t, double x) {
  int i = platform_at(t, x);
  if (i < 0) return 0.0;
  const b2d_platform *p = &t->p[i];
  double d = INFINITY;
  if (!(i > 0 && t->p[i - 1].x1 >= p->x0)) d = x - p->x0;
  if (!(i + 1 < t->n && t->p[i + 1].x0 <= p->x1)) d = fmin(d, p->x1 - x);
  return d;
}

double b2d_terrain_height(const b2d_terrain *t, double x) {
  int i = platform_at(t, x);
  return i < 0 ? NAN : t->p[i].h;
}

/* Distance from (x, z) to the vertical segment at xf spanning zlo..zhi
 * (zlo may be -inf), with the direction towards its nearest point. */
static double face_dist(double x, double z, double xf, double zlo, double *nx,
                        double *nz) {
  double dx = xf - x;
  if (z >= zlo) {
    *nx = dx >= 0 ? 1.0 : -1.0;
    *nz = 0.0;
    return fabs(dx);
  }
  double dz = zlo - z, d = sqrt(dx * dx + dz * dz);
  *nx = dx / d;
  *nz = dz / d;
  return d;
}

/* The side face at xf down to zlo (exposed if zlo is below the top h),
 * taken as the contact if it is nearer than *best. */
static void nearer_face(double x, double z, double xf, double zlo, double h, double *best,
                        double *bx, double *bz) {
  if (!(zlo < h)) return;
  double fx, fz, d = face_dist(x, z, xf, zlo, &fx, &fz);
  if (d < *best) {
    *best = d;
    *bx = fx;
    *bz = fz;
  }
}

int b2d_terrain_contact(const b2d_terrain *t, double x, double z, double *depth,
                        double *nx, double *nz) {
  *depth = 0.0;
  *nx = 0.0;
  *nz = 1.0;
  int i = platform_at(t, x);
  if (i < 0) return 0;
  const b2d_platform *p = &t->p[i];
  double best = p->h - z;
  if (best <= 0.0) return 0;
  double bx = 0.0, bz = 1.0;
  /* A side face is exposed where the neighbour is lower or absent. */
  double lo_left = -INFINITY, lo_right = -INFINITY;
  if (i > 0 && t->p[i - 1].x1 >= p->x0) lo_left = t->p[i - 1].h;
  if (i + 1 < t->n && t->p[i + 1].x0 <= p->x1) lo_right = t->p[i + 1].h;
  nearer_face(x, z, p->x0, lo_left, p->h, &best, &bx, &bz);
  nearer_face(x, z, p->x1, lo_right, p->h, &best, &bx, &bz);
  *depth = best;
  *nx = bx;
  *nz = bz;
  return 1;
}
