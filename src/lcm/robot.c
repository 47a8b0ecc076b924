#include "lcm/robot.h"

#include <math.h>
#include <string.h>

/* A count from the sender, within 0..max (what fits the message). */
static int clamp_count(int n, int max) { return n < 0 ? 0 : n > max ? max
                                                                    : n; }

void mlcm_portable_put(mcplan_robot_state_t *m, const mcp_portable *p) {
  m->layout = (int16_t)p->layout;
  m->nq = (int16_t)p->nq;
  m->nv = (int16_t)p->nv;
  m->n_mem = (int16_t)p->nmem;
  memset(m->q, 0, sizeof m->q);
  memset(m->v, 0, sizeof m->v);
  memset(m->mem, 0, sizeof m->mem);
  int nq = clamp_count(p->nq, MCPLAN_ROBOT_STATE_T_MAX_Q);
  int nv = clamp_count(p->nv, MCPLAN_ROBOT_STATE_T_MAX_V);
  int nm = clamp_count(p->nmem, MCPLAN_ROBOT_STATE_T_MAX_MEM);
  memcpy(m->q, p->q, sizeof(double) * (size_t)nq);
  memcpy(m->v, p->v, sizeof(double) * (size_t)nv);
  memcpy(m->mem, p->mem, sizeof(double) * (size_t)nm);
  memcpy(m->push, p->push, sizeof m->push);
  m->push_left = p->push_left;
  m->fallen = p->fallen ? 1 : 0;
}

static int finite_all(const double *v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

int mlcm_portable_get(const mcplan_robot_state_t *m, mcp_portable *p) {
  if (m->layout != MCP_PORTABLE_LAYOUT) return MLCM_REJ_DOMAIN;
  if (m->nq < 0 || m->nq > MCPLAN_ROBOT_STATE_T_MAX_Q || m->nv < 0 ||
      m->nv > MCPLAN_ROBOT_STATE_T_MAX_V || m->n_mem < 0 ||
      m->n_mem > MCPLAN_ROBOT_STATE_T_MAX_MEM)
    return MLCM_REJ_VALUE;
  if (!isfinite(m->t) || m->t < 0 || !finite_all(m->q, m->nq) ||
      !finite_all(m->v, m->nv) || !finite_all(m->mem, m->n_mem) ||
      !finite_all(m->push, 3) || !isfinite(m->push_left) || m->push_left < 0 ||
      (m->fallen != 0 && m->fallen != 1))
    return MLCM_REJ_VALUE;
  memset(p, 0, sizeof *p);
  p->layout = m->layout;
  p->t = m->t;
  p->nq = m->nq;
  p->nv = m->nv;
  p->nmem = m->n_mem;
  memcpy(p->q, m->q, sizeof(double) * (size_t)m->nq);
  memcpy(p->v, m->v, sizeof(double) * (size_t)m->nv);
  memcpy(p->mem, m->mem, sizeof(double) * (size_t)m->n_mem);
  memcpy(p->push, m->push, sizeof p->push);
  p->push_left = m->push_left;
  p->fallen = m->fallen;
  return MLCM_ACCEPT;
}

void mlcm_terrain_put(mcplan_terrain_t *m, const mtf_terrain *t) {
  memset(m->x0, 0, sizeof m->x0);
  memset(m->x1, 0, sizeof m->x1);
  memset(m->z, 0, sizeof m->z);
  memset(m->box_x, 0, sizeof m->box_x);
  memset(m->box_y, 0, sizeof m->box_y);
  memset(m->box_yaw, 0, sizeof m->box_yaw);
  memset(m->box_hx, 0, sizeof m->box_hx);
  memset(m->box_hy, 0, sizeof m->box_hy);
  memset(m->box_hz, 0, sizeof m->box_hz);
  int np = clamp_count(t->n_platforms, MCPLAN_TERRAIN_T_MAX_PLATFORMS);
  int nb = clamp_count(t->n_boxes, MCPLAN_TERRAIN_T_MAX_BOXES);
  m->n_platforms = np;
  for (int i = 0; i < np; i++) {
    m->x0[i] = t->platform[i].x0;
    m->x1[i] = t->platform[i].x1;
    m->z[i] = t->platform[i].z;
  }
  m->n_boxes = nb;
  for (int i = 0; i < nb; i++) {
    const mtf_box *b = &t->box[i];
    m->box_x[i] = b->x;
    m->box_y[i] = b->y;
    m->box_yaw[i] = b->yaw;
    m->box_hx[i] = b->hx;
    m->box_hy[i] = b->hy;
    m->box_hz[i] = b->hz;
  }
}

int mlcm_terrain_get(const mcplan_terrain_t *m, mtf_terrain *t) {
  if (m->n_platforms < 0 || m->n_platforms > MCPLAN_TERRAIN_T_MAX_PLATFORMS ||
      m->n_platforms > MTF_MAX_PLATFORMS || m->n_boxes < 0 ||
      m->n_boxes > MCPLAN_TERRAIN_T_MAX_BOXES || m->n_boxes > MTF_MAX_BOXES)
    return MLCM_REJ_VALUE;
  t->source[0] = '\0'; /* a message's, not a file's */
  t->n_platforms = m->n_platforms;
  for (int i = 0; i < m->n_platforms; i++)
    t->platform[i] = (mtf_platform){m->x0[i], m->x1[i], m->z[i]};
  t->n_boxes = m->n_boxes;
  for (int i = 0; i < m->n_boxes; i++)
    t->box[i] = (mtf_box){m->box_x[i], m->box_y[i], m->box_yaw[i],
                          m->box_hx[i], m->box_hy[i], m->box_hz[i]};
  return mtf_check(t, NULL, 0) == MCP_OK ? MLCM_ACCEPT : MLCM_REJ_VALUE;
}

int mlcm_state_fill_world(mcplan_robot_state_t *m, const mcp_world *w,
                          const void *state, int64_t run_id, int cycle,
                          int64_t terrain_id, int executing, int snapshot) {
  const mcp_domain *d = mcp_world_domain(w);
  mcp_obs o;
  d->observe(d->ctx, state, &o);
  int rc = mlcm_state_fill(m, d, state, run_id, cycle, terrain_id, executing,
                           mcp_world_ground(w, o.x));
  if (rc != MCP_OK) return rc;
  mcp_portable p;
  rc = mcp_world_export(w, state, &p);
  if (rc != MCP_OK) return rc;
  mlcm_portable_put(m, &p);
  if (!snapshot) {
    m->state_size = 0;
    memset(m->state, 0, sizeof m->state);
  }
  return MCP_OK;
}

int mlcm_state_check_world(const mcplan_robot_state_t *m, const mcp_world *w,
                           int64_t terrain_id, int portable_only, void *scratch) {
  const mcp_domain *d = mcp_world_domain(w);
  if (!portable_only && m->state_size == (int32_t)d->state_size)
    return mlcm_state_check(m, d, terrain_id, scratch);
  if (!mlcm_name_eq(m->domain, d->name)) return MLCM_REJ_DOMAIN;
  if (m->terrain_id != terrain_id) return MLCM_REJ_DOMAIN;
  if (m->state_size < 0 || m->state_size > MCPLAN_ROBOT_STATE_T_MAX_STATE_BYTES)
    return MLCM_REJ_VALUE;
  int r = mlcm_state_check_fields(m, d);
  if (r != MLCM_ACCEPT) return r;
  mcp_portable p;
  r = mlcm_portable_get(m, &p);
  if (r != MLCM_ACCEPT) return r;
  if (mcp_world_import(w, &p, scratch) != MCP_OK) return MLCM_REJ_VALUE;
  if (d->validate(d->ctx, scratch) != MCP_OK) return MLCM_REJ_VALUE;
  mcp_obs o;
  d->observe(d->ctx, scratch, &o);
  const double own[] = {o.x, o.z, o.pitch, o.vx};
  const double sent[] = {m->x, m->z, m->pitch, m->vx};
  for (size_t i = 0; i < sizeof own / sizeof own[0]; i++)
    if (fabs(own[i] - sent[i]) > 1e-9 * (1 + fabs(own[i]))) return MLCM_REJ_VALUE;
  if (fabs(o.t - m->t) > 1e-3) return MLCM_REJ_VALUE;
  return MLCM_ACCEPT;
}
