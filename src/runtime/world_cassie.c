/* Cassie's kind of world (mcp_world_kind_cassie): opens the MuJoCo model on
 * a course, a field or given boxes, makes the per-thread contexts, and
 * answers world.c's hooks. In libmcplan-cassie, with MuJoCo; a program hands
 * it in through mcp_world_use (mcplan/runtime_cassie.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/cassie.h"
#include "mcplan/portable.h"
#include "mcplan/runtime_cassie.h"
#include "mcplan/rng.h"
#include "mcplan/terrain_file.h"
#include "runtime/model_path.h"
#include "runtime/world_impl.h"

static void start(void *impl, void *state) { cas_state_start(impl, state); }

static int success(void *impl, const mcp_features *acc) {
  return cas_trial_success(impl, acc);
}

static double ground(void *impl, double x) {
  (void)impl;
  (void)x;
  return 0.0;
}

/* The course or field seen from above: the boxes, turned by their yaw. */
static void svg_course(void *impl, FILE *f, double x0, double x1, double ytop,
                       double scale) {
  cas_world *w = impl;
  fputs("<g fill=\"#8c564b\" fill-opacity=\"0.8\" stroke=\"#3b2a24\">\n", f);
  for (int i = 0; i < w->n_barriers; i++) {
    const cas_barrier *b = &w->barrier[i];
    double r = sqrt(b->hx * b->hx + b->hy * b->hy);
    if (b->x + r < x0 || b->x - r > x1) continue;
    /* SVG y points down: a yaw turns the other way on the page */
    fprintf(f,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
            "transform=\"rotate(%.2f %.1f %.1f)\"/>\n",
            (b->x - b->hx - x0) * scale, (ytop - b->y - b->hy) * scale,
            2 * b->hx * scale, 2 * b->hy * scale, -b->yaw * 180 / 3.14159265358979323846,
            (b->x - x0) * scale, (ytop - b->y) * scale);
  }
  fputs("</g>\n", f);
}

/* The floor as the one platform the terrain message has always shown for
 * Cassie (the scan's extent), the barriers as boxes. */
#define CAS_FLOOR_X0 (-5.0)
#define CAS_FLOOR_X1 200.0

static int terrain_data(void *impl, mtf_terrain *out) {
  const cas_world *w = impl;
  out->source[0] = '\0'; /* the world's, not a file's */
  out->n_platforms = 1;
  out->platform[0] = (mtf_platform){CAS_FLOOR_X0, CAS_FLOOR_X1, 0.0};
  if (w->n_barriers > MTF_MAX_BOXES) return MCP_ERR_SIZE;
  out->n_boxes = w->n_barriers;
  for (int i = 0; i < w->n_barriers; i++) {
    const cas_barrier *b = &w->barrier[i];
    out->box[i] = (mtf_box){b->x, b->y, b->yaw, b->hx, b->hy, b->hz};
  }
  return MCP_OK;
}

static int export_state(void *impl, const void *state, mcp_portable *out) {
  const cas_world *w = impl;
  return cas_portable_export(&w->ctx0, state, out);
}

/* The floating base of a portable state (the pelvis's free joint, first in
 * the portable order: x y z qw qx qy qz, then vx vy vz wx wy wz): what a
 * state estimator gets wrong; the joints (encoders) are exact and the rest
 * of the robot follows the pelvis through the kinematic tree. Positions,
 * the orientation as roll, pitch, yaw, then the six rates. */
static int base(void *impl, const mcp_portable *p, double *b) {
  (void)impl;
  if (p->nq < 7 || p->nv < 6) return MCP_ERR_STATE;
  b[0] = p->q[0];
  b[1] = p->q[1];
  b[2] = p->q[2];
  cas_quat_rpy(p->q + 3, b + 3);
  for (int k = 0; k < 6; k++) b[6 + k] = p->v[k];
  return 12;
}

/* The base moved by d: the position by d[0..2], the orientation turned by
 * the small world-frame rotation (d[3], d[4], d[5]) (roll, pitch, yaw
 * axes), the six rates by d[6..11]. */
static int shift_base(void *impl, mcp_portable *p, const double *d) {
  (void)impl;
  if (p->nq < 7 || p->nv < 6) return MCP_ERR_STATE;
  for (int k = 0; k < 3; k++) p->q[k] += d[k];
  double ang = sqrt(d[3] * d[3] + d[4] * d[4] + d[5] * d[5]);
  if (ang > 0) {
    double s = sin(0.5 * ang) / ang, r[4] = {cos(0.5 * ang), d[3] * s, d[4] * s, d[5] * s};
    const double *q = &p->q[3];
    double o[4] = {r[0] * q[0] - r[1] * q[1] - r[2] * q[2] - r[3] * q[3],
                   r[0] * q[1] + r[1] * q[0] + r[2] * q[3] - r[3] * q[2],
                   r[0] * q[2] - r[1] * q[3] + r[2] * q[0] + r[3] * q[1],
                   r[0] * q[3] + r[1] * q[2] - r[2] * q[1] + r[3] * q[0]};
    for (int k = 0; k < 4; k++) p->q[3 + k] = o[k];
  }
  for (int k = 0; k < 6; k++) p->v[k] += d[6 + k];
  return MCP_OK;
}

static int import_state(void *impl, const mcp_portable *p, void *state) {
  cas_world *w = impl;
  return cas_portable_import(&w->ctx0, p, state);
}

/* What a Cassie world can be built on from lists: its flat floor (no
 * platform, or platforms all at z = 0) and boxes. */
static int check_data(const mtf_terrain *d, char *why, size_t n) {
  char reason[200], where[MTF_MAX_SOURCE + 16];
  if (mtf_check(d, reason, sizeof reason) != MCP_OK) {
    snprintf(why, n, "%scassie terrain: %s", mtf_where(d, 0, 0, where, sizeof where), reason);
    return MCP_ERR_ARG;
  }
  for (int i = 0; i < d->n_platforms; i++)
    if (d->platform[i].z != 0) {
      snprintf(why, n,
               "%scassie terrain: platform %d is at z = %g; Cassie walks "
               "on a flat floor (z = 0): obstacles are boxes",
               mtf_where(d, 'p', i, where, sizeof where), i, d->platform[i].z);
      return MCP_ERR_ARG;
    }
  return 0;
}

/* A Cassie world and the contexts of its extra planner threads. The
 * world is the first member: impl is also a cas_world *. */
typedef struct cas_backend {
  cas_world w;
  int n_extra;
  cas_ctx extra[MCP_MAX_THREADS - 1];
  void *extra_ptr[MCP_MAX_THREADS - 1];
} cas_backend;

static void free_impl(void *impl) {
  cas_backend *b = impl;
  for (int i = 0; i < b->n_extra; i++) cas_ctx_free(&b->extra[i]);
  cas_world_free(&b->w);
  free(b);
}

/* Each extra thread gets its own mjData and scratch; contexts made for an
 * earlier, larger count are kept. */
static int threads(mcp_world *w, int n) {
  cas_backend *b = w->impl;
  while (b->n_extra < n - 1) {
    int rc = cas_ctx_init(&b->extra[b->n_extra], &b->w);
    if (rc != MCP_OK) return rc;
    b->extra_ptr[b->n_extra] = &b->extra[b->n_extra];
    b->n_extra++;
  }
  w->dom.worker_ctx = b->extra_ptr;
  w->dom.n_worker_ctx = b->n_extra;
  return MCP_OK;
}

/* Model error: the world's model, then any planner-thread copies. */
static int perturb(void *impl, double f, struct mcp_rng *rng, char *why, size_t n) {
  cas_backend *b = impl;
  int rc = cas_world_perturb(&b->w, f, rng, why, n);
  for (int i = 0; rc == MCP_OK && i < b->n_extra; i++) cas_ctx_sync_model(&b->extra[i]);
  return rc;
}

/* A new map in place: the boxes into the reserved box geoms, nothing
 * allocated (the floor stays the floor: platforms must be at z = 0). */
static int set_terrain(void *impl, const mtf_terrain *t, char *why, size_t n) {
  cas_backend *b = impl;
  if (check_data(t, why, n)) return MCP_ERR_ARG;
  cas_barrier boxes[MTF_MAX_BOXES];
  for (int i = 0; i < t->n_boxes; i++) {
    const mtf_box *x = &t->box[i];
    boxes[i] = (cas_barrier){x->x, x->y, x->hx, x->hy, x->hz, x->yaw};
  }
  int rc = cas_world_set_boxes(&b->w, boxes, t->n_boxes, why, n);
  for (int i = 0; rc == MCP_OK && i < b->n_extra; i++) cas_ctx_sync_model(&b->extra[i]);
  return rc;
}

static int open_world(mcp_world *w, const mcp_world_cfg *cfg, char *why,
                      size_t n) {
  const char *name = cfg->terrain ? cfg->terrain : "course";
  int kind = cas_terrain_parse(name);
  if (w->terrain_in) {
    int bad = check_data(w->terrain_in, why, n);
    if (bad) return bad;
    kind = CAS_TERRAIN_FIELD;
  }
  if (kind < 0) {
    snprintf(why, n, "unknown cassie terrain '%s' (flat, course, field or weave)", name);
    return MCP_ERR_CONFIG;
  }
  cas_backend *b = mcp_world_zalloc(sizeof *b, why, n);
  if (!b) return MCP_ERR_SIZE;
  cas_world *cw = &b->w;
  /* The model: --model, else $MCPLAN_MODEL_DIR, else the source tree's or
   * the installed tree's copy (runtime/model_path.h). */
  char path[1024];
  int rc = mcp_model_path(cfg->model, "cassie.xml", path, sizeof path, why, n);
  if (!rc && w->terrain_in) {
    /* The boxes as listed, into the model's reserved box geoms. */
    const mtf_terrain *t = w->terrain_in;
    cas_barrier boxes[MTF_MAX_BOXES];
    for (int i = 0; i < t->n_boxes; i++) {
      const mtf_box *x = &t->box[i];
      boxes[i] = (cas_barrier){x->x, x->y, x->hx, x->hy, x->hz, x->yaw};
    }
    rc = cas_world_init_boxes(cw, path, boxes, t->n_boxes, why, n);
  } else if (!rc) {
    rc = cas_world_init(cw, path, kind, cfg->terrain_seed, why, n);
  }
  if (rc) {
    free(b);
    return rc < 0 ? rc : MCP_ERR_CONFIG; /* open must return a negative code */
  }
  cas_domain(cw, &w->dom);
  w->impl = b;
  w->threads = threads;
  w->terrain = w->terrain_in               ? "file"
               : kind == CAS_TERRAIN_FLAT  ? "flat"
               : kind == CAS_TERRAIN_FIELD ? "field"
               : kind == CAS_TERRAIN_WEAVE ? "weave"
                                           : "course";
  w->terrain_data = terrain_data;
  w->export_state = export_state;
  w->import_state = import_state;
  w->base = base;
  w->shift_base = shift_base;
  w->free_impl = free_impl;
  w->start = start;
  w->ground = ground;
  w->success = success;
  w->svg_terrain = svg_course;
  w->perturb = perturb;
  w->set_terrain = set_terrain;
  return 0;
}

const mcp_world_kind mcp_world_kind_cassie = {"cassie", "flat, course, field or weave", open_world};
