/* Cassie's portable state (include/mcplan/portable.h): MuJoCo qpos and
 * qvel in the order of models/cassie.xml, the walking controller's memory
 * and any pending push, to and from a snapshot.
 *
 * The snapshot also holds MuJoCo's warm-start accelerations
 * (qacc_warmstart), which no robot can report: an import recomputes them
 * by solving the forward dynamics of the imported pose (mj_forward, warm
 * started from zero, then once more from its own answer), so the first
 * step's constraint solver starts close to where the exact snapshot's
 * would. Newton converges to the model's 1e-8 tolerance from either start,
 * so what differs is within that tolerance and grows only as the contacts
 * amplify it (tests/test_cassie_portable.c measures it). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "cassie/guard.h"
#include "cassie/state.h"
#include "mcplan/cassie.h"
#include "mcplan/portable.h"

static const char *const mem_names[CAS_PORT_MEM_FULL] = {
    "t_step", "period", "cmd_vx", "cmd_vy", "cmd_yaw_rate",
    "yaw_des", "verr_int_x", "verr_int_y", "swing0_x", "swing0_y",
    "swing0_z", "stance", "tick", "ctrl0", "ctrl1",
    "ctrl2", "ctrl3", "ctrl4", "ctrl5", "ctrl6",
    "ctrl7", "ctrl8", "ctrl9"};

/* The portable order is models/cassie.xml's: its joints (the pelvis's
 * free joint first, then each leg, left first) and motors, by name. */
static const char *const leg_joints[] = {
    "hip-roll", "hip-yaw", "hip-pitch", "achilles-rod", "knee", "shin",
    "tarsus", "heel-spring", "foot-crank", "plantar-rod", "foot"};
enum { LEG_JOINTS = sizeof leg_joints / sizeof *leg_joints };
static const char *const leg_motors[] = {"hip-roll", "hip-yaw", "hip-pitch", "knee", "foot"};

/* models/cassie.xml's key "home" (the manufacturer's standing pose). */
const double cas_portable_home[CAS_NQ] = {
    0, 0, 1.0059301, 1, 0, 0, 0,
    0.00449956, 0, 0.497301, 0.97861, -0.0164104, 0.0177766, -0.204298, -1.1997, 0, 1.42671,
    -2.25907e-06, -1.52439, 1.50645, -1.59681,
    -0.00449956, 0, 0.497301, 0.97874, 0.0038687, -0.0151572, -0.204509, -1.1997, 0, 1.42671,
    0, -1.52439, 1.50645, -1.59681};

int cas_portable_map(cas_world *w, char *why, size_t n) {
  const mjModel *m = w->m;
  int kq = 0, kv = 0, ku = 0;
  /* the free joint: cas_world_init checked it is joint 0 at address 0 */
  for (int i = 0; i < 7; i++) w->port_q[kq++] = i;
  for (int i = 0; i < 6; i++) w->port_v[kv++] = i;
  static const char *const sides[2] = {"left-", "right-"};
  for (int l = 0; l < 2; l++) {
    for (int j = 0; j < LEG_JOINTS; j++) {
      char name[64];
      snprintf(name, sizeof name, "%s%s", sides[l], leg_joints[j]);
      int id = mj_name2id(m, mjOBJ_JOINT, name);
      int type = !strcmp(leg_joints[j], "achilles-rod") ? mjJNT_BALL : mjJNT_HINGE;
      if (id < 0 || m->jnt_type[id] != type) {
        snprintf(why, n,
                 "cassie model: no %s joint '%s' (the portable state's order "
                 "is models/cassie.xml's, by joint names)",
                 type == mjJNT_BALL ? "ball" : "hinge", name);
        return MCP_ERR_CONFIG;
      }
      int nq = type == mjJNT_BALL ? 4 : 1, nv = type == mjJNT_BALL ? 3 : 1;
      for (int i = 0; i < nq; i++) w->port_q[kq++] = m->jnt_qposadr[id] + i;
      for (int i = 0; i < nv; i++) w->port_v[kv++] = m->jnt_dofadr[id] + i;
    }
    for (int a = 0; a < CAS_M_N; a++) {
      char name[64];
      snprintf(name, sizeof name, "%s%s", sides[l], leg_motors[a]);
      int id = mj_name2id(m, mjOBJ_ACTUATOR, name);
      if (id < 0) {
        snprintf(why, n, "cassie model: no actuator '%s'", name);
        return MCP_ERR_CONFIG;
      }
      w->port_u[ku++] = id;
    }
  }
  w->port_identity = 1;
  for (int k = 0; k < CAS_NQ; k++) w->port_identity &= w->port_q[k] == k;
  for (int k = 0; k < CAS_NV; k++) w->port_identity &= w->port_v[k] == k;
  for (int k = 0; k < CAS_NU; k++) w->port_identity &= w->port_u[k] == k;
  return MCP_OK;
}

const char *cas_portable_mem_name(int k) {
  return k >= 0 && k < CAS_PORT_MEM_FULL ? mem_names[k] : NULL;
}

/* The joint owning qpos (or qvel) address k, and k's place within it. */
static int joint_of(const mjModel *m, int k, int vel, int *within) {
  for (int j = m->njnt - 1; j >= 0; j--) {
    int adr = vel ? m->jnt_dofadr[j] : m->jnt_qposadr[j];
    if (adr <= k) {
      *within = k - adr;
      return j;
    }
  }
  return -1;
}

int cas_portable_coord_name(const cas_world *w, int k, int vel, char *buf,
                            size_t n) {
  if (!w || !w->m || !buf || n == 0) return MCP_ERR_ARG;
  const mjModel *m = w->m;
  if (k < 0 || k >= (vel ? m->nv : m->nq)) return MCP_ERR_ARG;
  /* portable entry k is the model's entry port_q[k] (port_v[k]) */
  int adr = vel ? w->port_v[k] : w->port_q[k];
  int within = 0, j = joint_of(m, adr, vel, &within);
  if (j < 0) return MCP_ERR_ARG;
  const char *name = mj_id2name(m, mjOBJ_JOINT, j);
  /* models/cassie.xml names the free joint; a model from elsewhere may not */
  if (!name && m->jnt_type[j] == mjJNT_FREE) name = "root";
  static const char *const freepos[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  static const char *const freevel[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  static const char *const ballpos[4] = {"qw", "qx", "qy", "qz"};
  static const char *const ballvel[3] = {"wx", "wy", "wz"};
  const char *part = NULL;
  switch (m->jnt_type[j]) {
    case mjJNT_FREE: part = vel ? freevel[within] : freepos[within]; break;
    case mjJNT_BALL: part = vel ? ballvel[within] : ballpos[within]; break;
    default: part = NULL;
  }
  if (part)
    snprintf(buf, n, "%s.%s", name ? name : "?", part);
  else
    snprintf(buf, n, "%s", name ? name : "?");
  return MCP_OK;
}

int cas_portable_export(const cas_ctx *c, const void *state, mcp_portable *p) {
  if (!c || !state || !p) return MCP_ERR_ARG;
  const cas_state *s = state;
  memset(p, 0, sizeof *p);
  p->layout = MCP_PORTABLE_LAYOUT;
  p->t = s->time;
  p->nq = CAS_NQ;
  p->nv = CAS_NV;
  const cas_world *w = c->w;
  for (int k = 0; k < CAS_NQ; k++) p->q[k] = s->qpos[w->port_q[k]];
  for (int k = 0; k < CAS_NV; k++) p->v[k] = s->qvel[w->port_v[k]];
  const cas_ctrl_state *cs = &s->cs;
  const double mem[CAS_PORT_MEM_MIN] = {
      cs->t_step, cs->period, cs->cmd[0], cs->cmd[1],
      cs->cmd[2], cs->yaw_des, cs->verr_int[0], cs->verr_int[1],
      cs->swing0[0], cs->swing0[1], cs->swing0[2], (double)cs->stance,
      (double)s->tick};
  memcpy(p->mem, mem, sizeof mem);
  for (int k = 0; k < CAS_NU; k++) p->mem[CAS_PORT_MEM_MIN + k] = s->ctrl[w->port_u[k]];
  p->nmem = CAS_PORT_MEM_FULL;
  memcpy(p->push, s->push, sizeof s->push);
  p->push_left = s->push_left;
  p->fallen = s->terminal != 0;
  return MCP_OK;
}

/* What a state from outside may hold: beyond these it is not Cassie's
 * (and MuJoCo would stop on it). */
#define CAS_PORT_MAX_XY 1e4     /* m, the terrain data's extent */
#define CAS_PORT_MAX_Z 1e2      /* m */
#define CAS_PORT_MAX_ANGLE 12.6 /* rad, two turns */
#define CAS_PORT_MAX_RATE 1e3   /* m/s, rad/s */
#define CAS_PORT_MAX_MEM 1e4    /* controller memory, any unit */
#define CAS_PORT_MAX_PUSH 1e5   /* N */

static int all_finite(const double *v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* A quaternion a robot reports is normalized to about its float
 * precision; further off than this is not a rotation. */
static int unit_quat(const double *q) {
  double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  return fabs(n - 1) < 1e-3;
}

/* mj_forward from the pose, warm started from zero and then from its own
 * answer; the answer is the warm start. */
static void warm_start(cas_ctx *c, cas_state *n) {
  const mjModel *m = c->m;
  mjData *d = c->d;
  d->time = n->time;
  memcpy(d->qpos, n->qpos, sizeof n->qpos);
  memcpy(d->qvel, n->qvel, sizeof n->qvel);
  memcpy(d->ctrl, n->ctrl, sizeof n->ctrl);
  memset(d->qfrc_applied, 0, sizeof(double) * (size_t)m->nv);
  memset(d->xfrc_applied, 0, sizeof(double) * 6 * (size_t)m->nbody);
  memset(d->qacc_warmstart, 0, sizeof(double) * (size_t)m->nv);
  memset(d->warning, 0, sizeof d->warning);
  for (int pass = 0; pass < 2; pass++) {
    mj_forward(m, d);
    memcpy(d->qacc_warmstart, d->qacc, sizeof(double) * (size_t)m->nv);
  }
  memcpy(n->qacc_warmstart, d->qacc, sizeof n->qacc_warmstart);
}

int cas_portable_import(cas_ctx *c, const mcp_portable *p, void *state) {
  if (!c || !c->m || !c->d || !p || !state) return MCP_ERR_ARG;
  const mjModel *m = c->m;
  if (p->layout != MCP_PORTABLE_LAYOUT || p->nq != CAS_NQ || p->nv != CAS_NV ||
      (p->nmem != CAS_PORT_MEM_MIN && p->nmem != CAS_PORT_MEM_FULL))
    return MCP_ERR_STATE;
  if (!isfinite(p->t) || p->t < 0 || !all_finite(p->q, CAS_NQ) ||
      !all_finite(p->v, CAS_NV) || !all_finite(p->mem, p->nmem) ||
      !all_finite(p->push, 3) || !isfinite(p->push_left) || p->push_left < 0)
    return MCP_ERR_STATE;
  /* into this model's order (the same for models/cassie.xml) */
  const cas_world *w = c->w;
  double qm[CAS_NQ];
  for (int k = 0; k < CAS_NQ; k++) qm[w->port_q[k]] = p->q[k];
  for (int j = 0; j < m->njnt; j++) {
    const double *q = qm + m->jnt_qposadr[j];
    switch (m->jnt_type[j]) {
      case mjJNT_FREE:
        /* on the map (the terrain's 10 km) and near the floor */
        if (fabs(q[0]) > CAS_PORT_MAX_XY || fabs(q[1]) > CAS_PORT_MAX_XY ||
            fabs(q[2]) > CAS_PORT_MAX_Z || !unit_quat(q + 3))
          return MCP_ERR_STATE;
        break;
      case mjJNT_BALL:
        if (!unit_quat(q)) return MCP_ERR_STATE;
        break;
      default:
        /* a hinge two turns round is no joint of Cassie's (MuJoCo stops on
         * such states) */
        if (fabs(q[0]) > CAS_PORT_MAX_ANGLE) return MCP_ERR_STATE;
    }
  }
  for (int k = 0; k < CAS_NV; k++)
    if (fabs(p->v[k]) > CAS_PORT_MAX_RATE) return MCP_ERR_STATE;
  for (int k = 0; k < p->nmem; k++)
    if (fabs(p->mem[k]) > CAS_PORT_MAX_MEM) return MCP_ERR_STATE;
  for (int k = 0; k < 3; k++)
    if (fabs(p->push[k]) > CAS_PORT_MAX_PUSH) return MCP_ERR_STATE;
  const double *mem = p->mem;
  /* stance and tick are small integers carried as doubles */
  if ((mem[11] != 0 && mem[11] != 1) || mem[12] != floor(mem[12]) ||
      mem[12] < 0 || mem[12] >= w->ctrl_every || !(mem[1] > 0) || mem[0] < 0)
    return MCP_ERR_STATE;

  cas_state n;
  memset(&n, 0, sizeof n);
  n.time = p->t;
  memcpy(n.qpos, qm, sizeof n.qpos);
  for (int k = 0; k < CAS_NV; k++) n.qvel[w->port_v[k]] = p->v[k];
  cas_ctrl_state *cs = &n.cs;
  cs->t_step = mem[0];
  cs->period = mem[1];
  for (int i = 0; i < 3; i++) cs->cmd[i] = mem[2 + i];
  cs->yaw_des = mem[5];
  cs->verr_int[0] = mem[6];
  cs->verr_int[1] = mem[7];
  for (int i = 0; i < 3; i++) cs->swing0[i] = mem[8 + i];
  cs->stance = (int)mem[11];
  n.tick = (int)mem[12];
  /* Held motor commands: left out, zero; the controller writes them before
   * the next step whenever tick is 0 (always at the default rates). */
  if (p->nmem == CAS_PORT_MEM_FULL)
    for (int k = 0; k < CAS_NU; k++) n.ctrl[w->port_u[k]] = mem[CAS_PORT_MEM_MIN + k];
  memcpy(n.push, p->push, sizeof n.push);
  n.push_left = p->push_left;
  n.terminal = p->fallen ? 1 : 0;

  /* The unobservable part: warm-start accelerations from the pose. A pose
   * MuJoCo cannot handle (mju_error) is a bad state, not the end of the
   * process (src/cassie/guard.h). */
  jmp_buf jb;
  jmp_buf *outer = cas_guard_arm(&jb);
  if (setjmp(jb)) {
    cas_guard_disarm(outer);
    cas_guard_recover(c->d);
    return MCP_ERR_STATE;
  }
  warm_start(c, &n);
  cas_guard_disarm(outer);
  if (!all_finite(n.qacc_warmstart, CAS_NV)) return MCP_ERR_STATE;
  memcpy(state, &n, sizeof n);
  return MCP_OK;
}
