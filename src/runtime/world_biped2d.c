/* The planar biped's kind of world (mcp_world_kind_biped2d): opens a biped2d
 * domain on a generated terrain or on given platforms, and answers world.c's
 * hooks (start state, success, pictures, portable states, model error, a new
 * map). In libmcplan-core: it needs neither MuJoCo nor LCM. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/biped2d.h"
#include "mcplan/portable.h"
#include "mcplan/rng.h"
#include "mcplan/terrain_file.h"
#include "runtime/world_impl.h"

typedef struct b2d_world {
  b2d_terrain terrain;
  b2d_terrain scratch; /* set_terrain's check of a new map (fixed memory) */
  b2d_ctx ctx;
  b2d_params nominal; /* the parameters at open: set_params scales these */
  char label[17];     /* a world from lists: its label (cfg->terrain or "file") */
} b2d_world;

static void start(void *impl, void *state) {
  b2d_world *bw = impl;
  b2d_state_start(state, &bw->terrain);
}

static double ground(void *impl, double x) {
  b2d_world *bw = impl;
  return b2d_terrain_height(&bw->terrain, x);
}

static int terrain_data(void *impl, mtf_terrain *out) {
  b2d_world *bw = impl;
  const b2d_terrain *t = &bw->terrain;
  if (t->n > MTF_MAX_PLATFORMS) return MCP_ERR_SIZE;
  out->n_platforms = t->n;
  for (int i = 0; i < t->n; i++)
    out->platform[i] = (mtf_platform){t->p[i].x0, t->p[i].x1, t->p[i].h};
  out->n_boxes = 0;
  out->source[0] = '\0'; /* the world's, not a file's */
  return MCP_OK;
}

static int export_state(void *impl, const void *state, mcp_portable *out) {
  b2d_world *bw = impl;
  return b2d_portable_export(&bw->ctx, state, out);
}

static int import_state(void *impl, const mcp_portable *p, void *state) {
  b2d_world *bw = impl;
  return b2d_portable_import(&bw->ctx, p, state);
}

/* Why the start (x = 0) has no platform under it, and the platform to
 * name: the one before the gap it falls in, else the first. */
static int start_off(const mtf_terrain *d, char *why, size_t n) {
  int before = -1;
  for (int i = 0; i < d->n_platforms && d->platform[i].x1 <= 0.0; i++) before = i;
  int at = before >= 0 ? before : 0;
  char where[MTF_MAX_SOURCE + 16];
  mtf_where(d, 'p', at, where, sizeof where);
  if (before < 0)
    snprintf(why, n,
             "%sbiped2d terrain: no platform under the start (x = 0): the first "
             "platform starts at x = %g",
             where, d->platform[0].x0);
  else if (before == d->n_platforms - 1)
    snprintf(why, n,
             "%sbiped2d terrain: no platform under the start (x = 0): the last "
             "platform ends at x = %g",
             where, d->platform[before].x1);
  else
    snprintf(why, n,
             "%sbiped2d terrain: no platform under the start (x = 0): it falls "
             "in the gap from x = %g (this platform's end) to x = %g",
             where,
             d->platform[before].x1, d->platform[before + 1].x0);
  return MCP_ERR_ARG;
}

/* The terrain from lists: the platforms as they are (checked as a terrain
 * file's), the robot's start (x = 0) on one of them. A message about an
 * item of a file names the file and the item's line (mtf_where). */
static int from_data(b2d_terrain *t, const mtf_terrain *d, char *why, size_t n) {
  char reason[200], where[MTF_MAX_SOURCE + 16];
  if (mtf_check(d, reason, sizeof reason) != MCP_OK) {
    snprintf(why, n, "%sbiped2d terrain: %s", mtf_where(d, 0, 0, where, sizeof where), reason);
    return MCP_ERR_ARG;
  }
  if (d->n_boxes > 0) {
    snprintf(why, n, "%sbiped2d terrain: %d %s, but biped2d has no obstacles (platforms only)",
             mtf_where(d, 'b', 0, where, sizeof where), d->n_boxes,
             d->n_boxes == 1 ? "box" : "boxes");
    return MCP_ERR_ARG;
  }
  if (d->n_platforms < 1 || d->n_platforms > B2D_MAX_PLATFORMS) {
    snprintf(why, n, "%sbiped2d terrain: %d platforms (1 to %d)",
             mtf_where(d, 0, 0, where, sizeof where), d->n_platforms, B2D_MAX_PLATFORMS);
    return MCP_ERR_ARG;
  }
  memset(t, 0, sizeof *t);
  t->kind = -1;
  t->n = d->n_platforms;
  for (int i = 0; i < t->n; i++)
    t->p[i] = (b2d_platform){d->platform[i].x0, d->platform[i].x1, d->platform[i].z};
  t->length = t->p[t->n - 1].x1;
  if (b2d_terrain_finish(t) != MCP_OK) {
    snprintf(why, n, "%sbiped2d terrain: the platforms are not in order",
             mtf_where(d, 0, 0, where, sizeof where));
    return MCP_ERR_ARG;
  }
  if (isnan(b2d_terrain_height(t, 0.0))) return start_off(d, why, n);
  return MCP_OK;
}

/* Model error and identification: the parameters the issue of imperfect
 * models names, in the order model error draws their factors (so a seed
 * means the same world on any machine), each the nominal value (the
 * world's at open) times its factor. The context is laid out anew on a
 * copy (b2d_domain_init derives the reflected inertias and limits from
 * the parameters), so refused factors leave the world as it was. Nothing
 * allocates: the planner's model takes an estimate this way each cycle. */
static const char *const param_names[] = {
    "body mass", "pitch inertia", "leg length stiffness", "leg length damping",
    "leg angle stiffness", "leg angle damping", "ground stiffness", "ground damping",
    "friction"};
enum { N_PARAMS = sizeof param_names / sizeof param_names[0] };
_Static_assert(N_PARAMS <= MCP_MAX_PARAMS, "the parameters fit a factor vector");

static int set_params(void *impl, const double *factor, char *why, size_t n) {
  b2d_world *bw = impl;
  b2d_params prm = bw->nominal;
  double *scaled[N_PARAMS] = {&prm.m_body, &prm.i_body, &prm.k_len, &prm.b_len, &prm.k_ang,
                              &prm.b_ang, &prm.k_ground, &prm.b_ground, &prm.mu};
  for (int k = 0; k < N_PARAMS; k++) {
    if (!(factor[k] > 0) || !isfinite(factor[k])) {
      snprintf(why, n, "biped2d: %s factor %g: not a positive number", param_names[k],
               factor[k]);
      return MCP_ERR_CONFIG;
    }
    *scaled[k] *= factor[k];
  }
  b2d_ctx c;
  mcp_domain d;
  int rc = b2d_domain_init(&d, &c, &bw->terrain, &prm);
  if (rc) {
    snprintf(why, n, "biped2d: perturbed parameters refused: %s", mcp_strerror(rc));
    return rc;
  }
  bw->ctx = c;
  return MCP_OK;
}

/* A new map in place: checked into the world's scratch copy first (made
 * with the world: nothing allocates here, and no static is shared between
 * worlds), so a refused one leaves the old terrain; the context keeps
 * pointing at bw->terrain. */
static int set_terrain(void *impl, const mtf_terrain *t, char *why, size_t n) {
  b2d_world *bw = impl;
  if (from_data(&bw->scratch, t, why, n)) return MCP_ERR_CONFIG;
  bw->terrain = bw->scratch;
  return MCP_OK;
}

/* The floating base (body x, z, pitch, then their rates): what a real
 * state estimator gets wrong; the joint encoders (leg lengths and angles)
 * are exact, so the feet move rigidly with the body. */
static int base(void *impl, const mcp_portable *p, double *b) {
  (void)impl;
  if (p->nq != B2D_NQ || p->nv != B2D_NQ) return MCP_ERR_STATE;
  const double v[6] = {p->q[B2D_X], p->q[B2D_Z], p->q[B2D_TH],
                       p->v[B2D_X], p->v[B2D_Z], p->v[B2D_TH]};
  memcpy(b, v, sizeof v);
  return 6;
}

/* The base moved by d (dx, dz, dpitch, dvx, dvz, dpitch rate) and the feet
 * with it: shifted by the position change, turned about the body by the
 * pitch change, their velocities by the base's; the grip points (where
 * each foot gripped) move as their feet do. */
static int shift_base(void *impl, mcp_portable *p, const double *d) {
  (void)impl;
  if (p->nq != B2D_NQ || p->nv != B2D_NQ) return MCP_ERR_STATE;
  double dx = d[0], dz = d[1], dth = d[2], dvx = d[3], dvz = d[4], dw = d[5];
  double bx = p->q[B2D_X], bz = p->q[B2D_Z];
  double c = cos(dth), sn = sin(dth);
  for (int i = 0; i < 2; i++) {
    int fx = B2D_F0X + 2 * i, fz = fx + 1;
    double rx = p->q[fx] - bx, rz = p->q[fz] - bz;
    /* The leg's world angle is atan2(rx, -rz) = encoder angle + pitch
     * (model.c), so a pitch change turns r by dth that way; a pitch-rate
     * change moves the foot at dw (-rz, rx). */
    double nx = c * rx - sn * rz, nz = sn * rx + c * rz;
    double old_x = p->q[fx];
    p->q[fx] = bx + dx + nx;
    p->q[fz] = bz + dz + nz;
    p->v[fx] += dvx - dw * nz;
    p->v[fz] += dvz + dw * nx;
    if (p->nmem >= B2D_PORT_MEM_FULL) p->mem[8 + i] += p->q[fx] - old_x;
  }
  p->q[B2D_X] += dx;
  p->q[B2D_Z] += dz;
  p->q[B2D_TH] += dth;
  p->v[B2D_X] += dvx;
  p->v[B2D_Z] += dvz;
  p->v[B2D_TH] += dw;
  return MCP_OK;
}

/* The feet for the estimator: positions and velocities as reported, the
 * load each leg's length spring carries (k_len (motor length - leg
 * length), from the encoders alone), stance when it is more than a fifth
 * of the body's weight, and the depth the ground holds a foot at under
 * the vertical part of that load (the foot's own weight left out: 0.02 mm). */
static int feet(void *impl, const mcp_portable *p, double pos[][2], double vel[][2],
                double *load, int *stance, double *rest) {
  b2d_world *bw = impl;
  const b2d_params *prm = &bw->ctx.prm;
  if (p->nq != B2D_NQ || p->nv != B2D_NQ) return MCP_ERR_STATE;
  for (int i = 0; i < 2; i++) {
    int fx = B2D_F0X + 2 * i, fz = fx + 1, le = B2D_LE0 + 2 * i;
    double rx = p->q[fx] - p->q[B2D_X], rz = p->q[fz] - p->q[B2D_Z];
    double l = sqrt(rx * rx + rz * rz);
    pos[i][0] = p->q[fx];
    pos[i][1] = p->q[fz];
    vel[i][0] = p->v[fx];
    vel[i][1] = p->v[fz];
    load[i] = prm->k_len * (p->q[le] - l);
    stance[i] = load[i] > 0.2 * prm->m_body * prm->gravity;
    double down = l > 0 ? load[i] * -rz / l : 0;
    rest[i] = down > 0 && prm->k_ground > 0 ? down / prm->k_ground : 0;
  }
  return 2;
}

/* Platforms as solid blocks reaching below the picture; gaps stay white. */
static void svg_terrain(void *impl, FILE *f, double x0, double x1, double ztop,
                        double scale) {
  b2d_world *bw = impl;
  const b2d_terrain *t = &bw->terrain;
  fputs("<g fill=\"#c8b99a\" stroke=\"#6b5b3e\" stroke-width=\"1\">\n", f);
  for (int i = 0; i < t->n; i++) {
    const b2d_platform *p = &t->p[i];
    double a = fmax(p->x0, x0), b = fmin(p->x1, x1);
    if (b <= a) continue;
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/>\n",
            (a - x0) * scale, (ztop - p->h) * scale, (b - a) * scale, 2.0 * scale);
  }
  fputs("</g>\n", f);
}

static int open_world(mcp_world *w, const mcp_world_cfg *cfg, char *why,
                      size_t n) {
  const char *name = cfg->terrain ? cfg->terrain : "gaps";
  int kind = b2d_terrain_parse_kind(name);
  if (kind < 0 && !w->terrain_in) {
    snprintf(why, n, "unknown biped2d terrain '%s' (flat, steps or gaps)", name);
    return MCP_ERR_CONFIG;
  }
  b2d_world *bw = mcp_world_zalloc(sizeof *bw, why, n);
  if (!bw) return MCP_ERR_SIZE;
  int rc;
  if (w->terrain_in) {
    rc = from_data(&bw->terrain, w->terrain_in, why, n);
    if (rc) {
      free(bw);
      return rc;
    }
  } else {
    rc = b2d_terrain_generate(&bw->terrain, kind, cfg->terrain_seed, 0);
  }
  if (!rc) rc = b2d_domain_init(&w->dom, &bw->ctx, &bw->terrain, NULL);
  if (rc) {
    snprintf(why, n, "biped2d: %s", mcp_strerror(rc));
    free(bw);
    return rc < 0 ? rc : MCP_ERR_CONFIG; /* open must return a negative code */
  }
  /* advance() only reads the context: any number of threads share it. */
  w->dom.ctx_shared = 1;
  w->impl = bw;
  /* A world from lists keeps the label it was given ("file" if none). */
  snprintf(bw->label, sizeof bw->label, "%s",
           cfg->terrain && *cfg->terrain ? cfg->terrain : "file");
  w->terrain = w->terrain_in ? bw->label : b2d_terrain_kind_name(kind);
  w->terrain_data = terrain_data;
  w->export_state = export_state;
  w->import_state = import_state;
  w->free_impl = free;
  w->start = start;
  w->ground = ground;
  w->svg_terrain = svg_terrain;
  bw->nominal = bw->ctx.prm;
  w->n_params = N_PARAMS;
  w->param_names = param_names;
  w->set_params = set_params;
  w->set_terrain = set_terrain;
  w->base = base;
  w->shift_base = shift_base;
  w->feet = feet;
  return 0;
}

const mcp_world_kind mcp_world_kind_biped2d = {"biped2d", "flat, steps or gaps", open_world};
