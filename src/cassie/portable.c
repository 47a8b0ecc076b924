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
    "t_step",     "period",     "cmd_vx",     "cmd_vy",     "cmd_yaw_rate",
    "yaw_des",    "verr_int_x", "verr_int_y", "swing0_x",   "swing0_y",
    "swing0_z",   "stance",     "tick",       "ctrl0",      "ctrl1",
    "ctrl2",      "ctrl3",      "ctrl4",      "ctrl5",      "ctrl6",
    "ctrl7",      "ctrl8",      "ctrl9"};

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
  int within = 0, j = joint_of(m, k, vel, &within);
  if (j < 0) return MCP_ERR_ARG;
  const char *name = mj_id2name(m, mjOBJ_JOINT, j);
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
  memcpy(p->q, s->qpos, sizeof s->qpos);
  memcpy(p->v, s->qvel, sizeof s->qvel);
  const cas_ctrl_state *cs = &s->cs;
  const double mem[CAS_PORT_MEM_MIN] = {
      cs->t_step,      cs->period,      cs->cmd[0],      cs->cmd[1],
      cs->cmd[2],      cs->yaw_des,     cs->verr_int[0], cs->verr_int[1],
      cs->swing0[0],   cs->swing0[1],   cs->swing0[2],   (double)cs->stance,
      (double)s->tick};
  memcpy(p->mem, mem, sizeof mem);
  memcpy(p->mem + CAS_PORT_MEM_MIN, s->ctrl, sizeof s->ctrl);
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
  for (int j = 0; j < m->njnt; j++) {
    const double *q = p->q + m->jnt_qposadr[j];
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
  const cas_world *w = c->w;
  /* stance and tick are small integers carried as doubles */
  if ((mem[11] != 0 && mem[11] != 1) || mem[12] != floor(mem[12]) ||
      mem[12] < 0 || mem[12] >= w->ctrl_every || !(mem[1] > 0) || mem[0] < 0)
    return MCP_ERR_STATE;

  cas_state n;
  memset(&n, 0, sizeof n);
  n.time = p->t;
  memcpy(n.qpos, p->q, sizeof n.qpos);
  memcpy(n.qvel, p->v, sizeof n.qvel);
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
  if (p->nmem == CAS_PORT_MEM_FULL) memcpy(n.ctrl, mem + CAS_PORT_MEM_MIN, sizeof n.ctrl);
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
