/* The world's model changed after init: model error (cas_world_perturb)
 * and a new box list in place (cas_world_set_boxes). Neither allocates. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "cassie/course.h"
#include "cassie/state.h"
#include "mcplan/cassie.h"
#include "mcplan/rng.h"

static double factor(mcp_rng *r, double f) {
  return 1 + f * (2 * mcp_rng_uniform(r) - 1);
}

int cas_world_perturb(cas_world *w, double f, mcp_rng *rng, char *why, size_t n) {
  if (!w || !w->m || !rng || !isfinite(f) || f < 0 || f > 0.9) {
    if (why && n) snprintf(why, n, "cassie model error must be 0 <= f <= 0.9");
    return MCP_ERR_ARG;
  }
  if (f == 0) return MCP_OK;
  mjModel *m = w->m;
  /* masses, the inertia with them (the same shape, denser or lighter) */
  for (int b = 1; b < m->nbody; b++) {
    double k = factor(rng, f);
    m->body_mass[b] *= k;
    for (int i = 0; i < 3; i++) m->body_inertia[3 * b + i] *= k;
  }
  /* joint damping: ours is applied by cas_advance (w->damping), a
   * foreign model's by MuJoCo (dof_damping); the other is zero */
  for (int j = 0; j < m->njnt; j++) {
    double k = factor(rng, f);
    int nd = m->jnt_type[j] == mjJNT_FREE ? 6 : m->jnt_type[j] == mjJNT_BALL ? 3
                                                                             : 1;
    for (int i = m->jnt_dofadr[j]; i < m->jnt_dofadr[j] + nd; i++) {
      w->damping[i] *= k;
      m->dof_damping[i] *= k;
    }
  }
  for (int j = 0; j < m->njnt; j++) m->jnt_stiffness[j] *= factor(rng, f);
  for (int g = 0; g < m->ngeom; g++) {
    double k = factor(rng, f);
    for (int i = 0; i < 3; i++) m->geom_friction[3 * g + i] *= k;
  }
  /* predefined pairs override the geoms' friction: the sole-floor pairs
   * one factor each, the box slots (filled anew every step) one for all */
  for (int p = 0; p < w->n_fixed_pairs; p++) {
    double k = factor(rng, f);
    for (int i = 0; i < 5; i++) m->pair_friction[5 * p + i] *= k;
  }
  if (w->npair_full > w->n_fixed_pairs) {
    double k = factor(rng, f);
    for (int p = w->n_fixed_pairs; p < w->npair_full; p++)
      for (int i = 0; i < 5; i++) m->pair_friction[5 * p + i] *= k;
  }
  /* the constants MuJoCo derives from the masses (the constraint
   * solver's inverse weights, the mean inertia) */
  mj_setConst(m, w->ctx0.d);
  return MCP_OK;
}

int cas_world_set_boxes(cas_world *w, const cas_barrier *boxes, int n_boxes,
                        char *why, size_t n) {
  if (!w || !w->m || n_boxes < 0 || (n_boxes > 0 && !boxes)) {
    if (why && n) snprintf(why, n, "no box list");
    return MCP_ERR_ARG;
  }
  if (n_boxes > w->n_pool) {
    if (why && n)
      snprintf(why, n, "cassie: %d boxes, but the model reserves %d box geoms",
               n_boxes, w->n_pool);
    return MCP_ERR_SIZE;
  }
  for (int i = 0; i < n_boxes; i++) {
    const cas_barrier *b = &boxes[i];
    double v[6] = {b->x, b->y, b->hx, b->hy, b->hz, b->yaw};
    for (int k = 0; k < 6; k++)
      if (!isfinite(v[k]) || (k >= 2 && k < 5 && (v[k] <= 0 || v[k] > 50))) {
        if (why && n)
          snprintf(why, n, "cassie: box %d: %s", i,
                   k < 2 || k == 5 ? "not finite" : "half size must be in (0, 50] m");
        return MCP_ERR_ARG;
      }
  }
  mjModel *m = w->m;
  memmove(w->barrier, boxes, sizeof *boxes * (size_t)n_boxes);
  w->n_barriers = n_boxes;
  /* a slot parked before collides again once it holds a box */
  for (int i = 0; i < n_boxes; i++) {
    m->geom_contype[w->barrier_geom0 + i] = w->pool_contype;
    m->geom_conaffinity[w->barrier_geom0 + i] = w->pool_conaffinity;
  }
  cas_course_place(m, w->barrier_geom0, w->n_pool, w->barrier, w->n_barriers);
  return MCP_OK;
}

void cas_ctx_sync_model(cas_ctx *c) {
  if (!c || !c->m || !c->w || c->m == c->w->m) return;
  const mjModel *s = c->w->m;
  mjModel *m = c->m;
#define COPY(field, count) memcpy(m->field, s->field, sizeof *m->field *(size_t)(count))
  COPY(body_mass, m->nbody);
  COPY(body_inertia, 3 * m->nbody);
  COPY(body_invweight0, 2 * m->nbody);
  COPY(dof_damping, m->nv);
  COPY(dof_invweight0, m->nv);
  COPY(jnt_stiffness, m->njnt);
  COPY(geom_friction, 3 * m->ngeom);
  COPY(geom_pos, 3 * m->ngeom);
  COPY(geom_quat, 4 * m->ngeom);
  COPY(geom_size, 3 * m->ngeom);
  COPY(geom_rbound, m->ngeom);
  COPY(geom_contype, m->ngeom);
  COPY(geom_conaffinity, m->ngeom);
  COPY(pair_friction, 5 * s->npair);
  COPY(tendon_invweight0, m->ntendon);
#undef COPY
  m->stat = s->stat;
}
