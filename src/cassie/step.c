#include "cassie/step.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Distance from the pelvis origin that no point of the robot's geom `g`
 * can exceed in any pose: the lengths of the links from the pelvis down
 * to the geom's body (joint offsets counted twice: a hinge off the body
 * origin moves it by up to twice that), plus the geom's own offset and
 * bounding sphere (triangle inequality). */
static double reach_of(const mjModel *m, int g, int pelvis) {
  double r = sqrt(m->geom_pos[3 * g] * m->geom_pos[3 * g] +
                  m->geom_pos[3 * g + 1] * m->geom_pos[3 * g + 1] +
                  m->geom_pos[3 * g + 2] * m->geom_pos[3 * g + 2]) +
             m->geom_rbound[g] + m->geom_margin[g];
  for (int b = m->geom_bodyid[g]; b != pelvis && b > 0; b = m->body_parentid[b]) {
    const double *p = m->body_pos + 3 * b;
    r += sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int j = 0; j < m->body_jntnum[b]; j++) {
      const double *q = m->jnt_pos + 3 * (m->body_jntadr[b] + j);
      r += 2 * sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    }
  }
  return r;
}

int cas_step_init(cas_world *w, char *why, size_t n) {
  mjModel *m = w->m;
  if (w->foreign) {
    /* MuJoCo's own collision (all pairs by contype / conaffinity): the
     * floor and boxes the loader added collide with the robot's geoms */
    if (m->opt.collision == mjCOL_PAIR) {
      snprintf(why, n,
               "a cassie model of our own kind needs its pair table; a foreign "
               "one must not use collision=\"predefined\"");
      return MCP_ERR_CONFIG;
    }
    w->n_fixed_pairs = 0;
    w->npair_full = m->npair;
    return MCP_OK;
  }
  if (m->opt.collision != mjCOL_PAIR) {
    snprintf(why, n, "cassie model must use collision=\"predefined\" (explicit pairs)");
    return MCP_ERR_CONFIG;
  }
  /* Two pairs put the soles on the floor; MuJoCo's compiler orders the
   * pair table, so they are moved to the head here. Every other pair is
   * a slot for a robot geom and a box, so all must share one set of
   * contact parameters. */
  int nf = 0;
  for (int i = 0; i < m->npair; i++)
    if (m->pair_geom1[i] == w->floor_geom || m->pair_geom2[i] == w->floor_geom) nf++;
  int same = m->npair > 2;
  for (int i = 1; i < m->npair && same; i++)
    same = m->pair_dim[i] == m->pair_dim[0] &&
           !memcmp(m->pair_friction + 5 * i, m->pair_friction, 5 * sizeof(mjtNum)) &&
           !memcmp(m->pair_solref + mjNREF * i, m->pair_solref, mjNREF * sizeof(mjtNum)) &&
           !memcmp(m->pair_solimp + mjNIMP * i, m->pair_solimp, mjNIMP * sizeof(mjtNum)) &&
           m->pair_margin[i] == m->pair_margin[0] && m->pair_gap[i] == m->pair_gap[0];
  if (nf != 2 || !same) {
    snprintf(why, n,
             "cassie model needs two sole-floor pairs and box slot pairs, "
             "all with the same contact parameters");
    return MCP_ERR_CONFIG;
  }
  nf = 2;
  for (int l = 0; l < 2; l++) {
    m->pair_geom1[l] = w->foot_geom[l];
    m->pair_geom2[l] = w->floor_geom;
  }
  w->n_fixed_pairs = nf;
  w->npair_full = m->npair;
  w->n_robot_geom = 0;
  w->robot_reach = 0;
  /* (called before the boxes are placed: barrier0 still has its class's
   * collision bits) */
  int box = w->barrier_geom0;
  for (int g = 0; g < m->ngeom; g++) {
    if (m->body_weldid[m->geom_bodyid[g]] == 0) continue; /* static */
    if (!(m->geom_contype[g] & m->geom_conaffinity[box]) &&
        !(m->geom_contype[box] & m->geom_conaffinity[g]))
      continue;
    if (w->n_robot_geom == CAS_MAX_ROBOT_GEOMS) {
      snprintf(why, n, "cassie model has more than %d geoms that touch boxes",
               CAS_MAX_ROBOT_GEOMS);
      return MCP_ERR_CONFIG;
    }
    w->robot_geom[w->n_robot_geom++] = g;
    double r = reach_of(m, g, w->pelvis_body);
    if (r > w->robot_reach) w->robot_reach = r;
  }
  /* The boxes are the tail of the geom list on a static body at the
   * origin: then cas_fwd_position poses only the robot's geoms. */
  for (int g = box; g < m->ngeom && g < box + CAS_MAX_BARRIERS; g++)
    if (m->geom_type[g] != mjGEOM_BOX && m->geom_bodyid[g] == m->geom_bodyid[box]) {
      snprintf(why, n, "cassie model: the box pool must hold boxes only");
      return MCP_ERR_CONFIG;
    }
  int bb = m->geom_bodyid[box];
  w->box_tail = m->body_weldid[bb] == 0 && m->body_parentid[bb] == 0 &&
                m->body_geomadr[bb] == box && box + m->body_geomnum[bb] == m->ngeom;
  for (int i = 0; i < 3 && w->box_tail; i++)
    w->box_tail = m->body_pos[3 * bb + i] == 0 && m->body_quat[4 * bb + i + 1] == 0;
  /* until a step fills them, the slots test nothing (plane-plane has no
   * collision function, so MuJoCo returns at once) */
  for (int i = nf; i < m->npair; i++) m->pair_geom1[i] = m->pair_geom2[i] = w->floor_geom;
  return MCP_OK;
}

/* The pair table for this step (returns its length): the sole-floor
 * pairs, then every robot
 * geom whose bounding sphere reaches a placed box (so the contacts are the
 * ones all-pairs collision would find, tested far less often). Boxes
 * beyond the robot's reach from the pelvis are skipped after one test. */
static int set_pairs(cas_ctx *c) {
  const cas_world *w = c->w;
  mjModel *m = c->m;
  const mjData *d = c->d;
  int np = w->n_fixed_pairs;
  c->pair_overflow = 0;
  const double *pel = d->xpos + 3 * w->pelvis_body;
  for (int i = 0; i < w->n_barriers; i++) {
    int g = w->barrier_geom0 + i;
    const double *bx = d->geom_xpos + 3 * g;
    double rb = m->geom_rbound[g], dx = bx[0] - pel[0], dy = bx[1] - pel[1];
    double far = rb + w->robot_reach;
    if (dx * dx + dy * dy > far * far) continue;
    const double *R = d->geom_xmat + 9 * g, *hs = m->geom_size + 3 * g;
    for (int k = 0; k < w->n_robot_geom; k++) {
      int h = w->robot_geom[k];
      const double *p = d->geom_xpos + 3 * h;
      double e[3] = {p[0] - bx[0], p[1] - bx[1], p[2] - bx[2]};
      double s = m->geom_rbound[h] + m->geom_margin[h] + m->geom_margin[g];
      if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] > (rb + s) * (rb + s)) continue;
      /* the geom's bounding sphere against the box itself (in its frame):
       * tighter than MuJoCo's sphere-sphere test for long walls, and
       * still never misses a contact */
      double out2 = 0;
      for (int a = 0; a < 3; a++) {
        double u = fabs(R[a] * e[0] + R[3 + a] * e[1] + R[6 + a] * e[2]) - hs[a];
        if (u > 0) out2 += u * u;
      }
      if (out2 > s * s) continue;
      if (np == w->npair_full) {
        c->pair_overflow++;
        continue;
      }
      m->pair_geom1[np] = h;
      m->pair_geom2[np] = g;
      np++;
    }
  }
  return np;
}

void cas_pose_boxes(const cas_ctx *c) {
  const mjModel *m = c->m;
  mjData *d = c->d;
  for (int g = c->w->barrier_geom0; g < m->ngeom; g++) {
    memcpy(d->geom_xpos + 3 * g, m->geom_pos + 3 * g, 3 * sizeof(mjtNum));
    mju_quat2Mat(d->geom_xmat + 9 * g, m->geom_quat + 4 * g);
  }
}

void cas_fwd_position(cas_ctx *c) {
  mjModel *m = c->m;
  mjData *d = c->d;
  if (c->w->foreign) {
    mj_fwdPosition(m, d);
    return;
  }
  if (c->w->box_tail) {
    /* the static boxes keep the poses cas_pose_boxes gave them */
    int ng = m->ngeom;
    m->ngeom = c->w->barrier_geom0;
    mj_kinematics(m, d);
    m->ngeom = ng;
  } else {
    mj_kinematics(m, d);
  }
  mj_comPos(m, d);
  mj_tendon(m, d);
  mj_transmission(m, d);
  mj_crb(m, d);
  mj_factorM(m, d);
  /* only the pairs in use are tested; the pair count goes back at once,
   * so the model looks unchanged to anyone copying it (extra contexts,
   * renderers) */
  m->npair = set_pairs(c);
  mj_collision(m, d);
  m->npair = c->w->npair_full;
  mj_makeConstraint(m, d);
  mj_projectConstraint(m, d); /* nothing for Newton */
}

void cas_step1(cas_ctx *c) {
  const mjModel *m = c->m;
  mjData *d = c->d;
  if (c->w->foreign) {
    mj_step1(m, d);
    return;
  }
  mj_checkPos(m, d);
  mj_checkVel(m, d);
  cas_fwd_position(c);
  mj_sensorPos(m, d);
  mj_energyPos(m, d);
  mj_fwdVelocity(m, d);
  mj_sensorVel(m, d);
  mj_energyVel(m, d);
}
