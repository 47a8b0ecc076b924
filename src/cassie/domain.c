#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "cassie/control.h"
#include "cassie/course.h"
#include "cassie/foreign.h"
#include "cassie/guard.h"
#include "cassie/step.h"
#include "mcplan/cassie.h"

#include "cassie/state.h"

static const double CAS_CYCLE = 0.3;
static const double CAS_GOAL_SPEED = 0.6;

int cas_terrain_parse(const char *name) {
  if (!name) return -1;
  if (!strcmp(name, "flat")) return CAS_TERRAIN_FLAT;
  if (!strcmp(name, "course")) return CAS_TERRAIN_COURSE;
  if (!strcmp(name, "field")) return CAS_TERRAIN_FIELD;
  if (!strcmp(name, "weave")) return CAS_TERRAIN_WEAVE;
  return -1;
}

int cas_trial_success(const cas_world *w, const mcp_features *acc) {
  if (acc->terminal) return 0;
  /* the start is at x = 0: progress is the pelvis x */
  if (w->terrain == CAS_TERRAIN_WEAVE) return acc->progress >= CAS_WEAVE_END_X;
  if (w->terrain != CAS_TERRAIN_FIELD) return 1;
  return acc->progress >= CAS_FIELD_PROGRESS * CAS_GOAL_SPEED * acc->time - 1e-9;
}

size_t cas_state_size(void) { return sizeof(cas_state); }

int cas_ctx_init(cas_ctx *c, const cas_world *w) {
  memset(c, 0, sizeof *c);
  c->w = w;
  if (c == &w->ctx0) {
    c->m = w->m;
  } else {
    c->m = mj_copyModel(NULL, w->m);
  }
  c->d = c->m ? mj_makeData(c->m) : NULL;
  c->jac = malloc(sizeof(double) * 12 * (size_t)w->m->nv);
  if (!c->d || !c->jac) {
    cas_ctx_free(c);
    return MCP_ERR_SIZE;
  }
  return MCP_OK;
}

void cas_ctx_free(cas_ctx *c) {
  if (c->d) mj_deleteData(c->d);
  if (c->m && c->w && c->m != c->w->m) mj_deleteModel(c->m);
  free(c->jac);
  memset(c, 0, sizeof *c);
}

static int fail(char *why, size_t n, int err, const char *msg) {
  if (why && n) snprintf(why, n, "%s", msg);
  return err;
}

/* Both entries: a layout from the seed (boxes NULL) or the given boxes. */
static int init(cas_world *w, const char *model_path, int terrain_kind,
                uint64_t seed, const cas_barrier *boxes, int n_boxes, char *why,
                size_t n);

int cas_world_init(cas_world *w, const char *model_path, int terrain_kind,
                   uint64_t seed, char *why, size_t n) {
  return init(w, model_path, terrain_kind, seed, NULL, 0, why, n);
}

int cas_world_init_boxes(cas_world *w, const char *model_path,
                         const cas_barrier *boxes, int n_boxes, char *why,
                         size_t n) {
  if (n_boxes < 0 || (n_boxes > 0 && !boxes))
    return fail(why, n, MCP_ERR_ARG, "no box list");
  return init(w, model_path, CAS_TERRAIN_FIELD, 0, boxes, n_boxes, why, n);
}

/* Init, stage by stage. Each returns MCP_OK or an MCP_ERR_* code with a
 * reason in `why`. */

/* The parts the domain names: the floor, the box pool, the soles, the
 * pelvis and the start. In our model by name; in a foreign one (see
 * cassie/foreign.h) what the loader added by name, the soles as the foot
 * bodies' colliding geoms, the pelvis as the free joint's body. */
static int find_parts(cas_world *w, char *why, size_t n) {
  const mjModel *m = w->m;
  if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE || m->jnt_qposadr[0] != 0) {
    fail(why, n, MCP_ERR_CONFIG, "cassie model: the pelvis's free joint must come first");
    return MCP_ERR_CONFIG;
  }
  w->floor_geom = mj_name2id(m, mjOBJ_GEOM, "floor");
  w->barrier_geom0 = mj_name2id(m, mjOBJ_GEOM, "barrier0");
  w->foot_geom[0] = mj_name2id(m, mjOBJ_GEOM, "left-sole");
  w->foot_geom[1] = mj_name2id(m, mjOBJ_GEOM, "right-sole");
  w->pelvis_body = mj_name2id(m, mjOBJ_BODY, "pelvis");
  w->home_key = mj_name2id(m, mjOBJ_KEY, "home");
  if (w->foreign) {
    for (int g = 0; w->floor_geom < 0 && g < m->ngeom; g++)
      if (m->geom_bodyid[g] == 0 && m->geom_type[g] == mjGEOM_PLANE) w->floor_geom = g;
    static const char *const feet[2] = {"left-foot", "right-foot"};
    for (int l = 0; l < 2; l++) {
      int b = mj_name2id(m, mjOBJ_BODY, feet[l]);
      for (int g = 0; w->foot_geom[l] < 0 && b >= 0 && g < m->ngeom; g++)
        if (m->geom_bodyid[g] == b && (m->geom_contype[g] || m->geom_conaffinity[g]))
          w->foot_geom[l] = g;
    }
    if (w->pelvis_body < 0) w->pelvis_body = m->jnt_bodyid[0];
  }
  if (w->floor_geom < 0 || w->barrier_geom0 < 0 || w->foot_geom[0] < 0 ||
      w->foot_geom[1] < 0 || w->pelvis_body < 0 || (!w->foreign && w->home_key < 0)) {
    fail(why, n, MCP_ERR_CONFIG, "cassie model lacks floor, barrier0, soles, pelvis or home key");
    return MCP_ERR_CONFIG;
  }
  /* The pool is consecutive geoms barrier0..barrierK. */
  w->n_pool = 0;
  for (int i = 0; i < CAS_MAX_BARRIERS; i++) {
    char name[32];
    snprintf(name, sizeof name, "barrier%d", i);
    if (mj_name2id(m, mjOBJ_GEOM, name) != w->barrier_geom0 + i) break;
    w->n_pool++;
  }
  w->pool_contype = m->geom_contype[w->barrier_geom0];
  w->pool_conaffinity = m->geom_conaffinity[w->barrier_geom0];
  return MCP_OK;
}

/* The boxes: a list from outside as it is, or a layout from the seed. */
static int lay_out(cas_world *w, int terrain_kind, uint64_t seed,
                   const cas_barrier *boxes, int n_boxes, char *why, size_t n) {
  int pool = w->n_pool;
  if (boxes) {
    /* A list from outside (a terrain file or message): as it is. */
    if (n_boxes > pool) {
      if (why && n)
        snprintf(why, n, "cassie: %d boxes, but the model reserves %d box geoms",
                 n_boxes, pool);
      return MCP_ERR_CONFIG;
    }
    memcpy(w->barrier, boxes, sizeof *boxes * (size_t)n_boxes);
    w->n_barriers = n_boxes;
  } else {
    w->n_barriers = terrain_kind == CAS_TERRAIN_COURSE  ? cas_course_layout(seed, w->barrier, pool)
                    : terrain_kind == CAS_TERRAIN_FIELD ? cas_field_layout(seed, w->barrier, pool)
                    : terrain_kind == CAS_TERRAIN_WEAVE ? cas_weave_layout(seed, w->barrier, pool)
                                                        : 0;
  }
  if (!boxes && terrain_kind == CAS_TERRAIN_WEAVE && w->n_barriers == 0)
    return fail(why, n, MCP_ERR_CONFIG,
                "cassie weave: the model has too few box geoms, or no feasible layout");
  if (!boxes && terrain_kind == CAS_TERRAIN_FIELD && w->n_barriers == 0)
    return fail(why, n, MCP_ERR_CONFIG,
                "cassie field: the model has too few box geoms, or no passable layout");
  return MCP_OK;
}

/* The model's time constants (for cas_world_set_rates' floor) and joint
 * damping. Joint damping makes MuJoCo's Euler step factorize M + h D a
 * second time each step; on our model cas_advance applies it instead (see
 * damp()). A foreign model keeps MuJoCo's own (the world simulates it as
 * written; its 0.5 ms step needs no help). */
static int keep_parameters(cas_world *w, char *why, size_t n) {
  mjModel *m = w->m;
  w->solref0 = malloc(sizeof(double) * (size_t)(m->ngeom + m->neq + m->npair));
  w->damping = calloc((size_t)m->nv, sizeof(double));
  if (!w->solref0 || !w->damping) return fail(why, n, MCP_ERR_SIZE, "out of memory");
  for (int i = 0; i < m->ngeom; i++) w->solref0[i] = m->geom_solref[mjNREF * i];
  for (int i = 0; i < m->neq; i++) w->solref0[m->ngeom + i] = m->eq_solref[mjNREF * i];
  for (int i = 0; i < m->npair; i++)
    w->solref0[m->ngeom + m->neq + i] = m->pair_solref[mjNREF * i];
  if (!w->foreign) {
    memcpy(w->damping, m->dof_damping, sizeof(double) * (size_t)m->nv);
    memset(m->dof_damping, 0, sizeof(double) * (size_t)m->nv);
  }
  return MCP_OK;
}

/* The lowest point of the soles above the floor in d's pose (kinematics
 * done): capsule ends less the radius. */
static double sole_clearance(const cas_world *w, const mjData *d) {
  const mjModel *m = w->m;
  double low = INFINITY;
  for (int l = 0; l < 2; l++) {
    int g = w->foot_geom[l];
    const double *p = d->geom_xpos + 3 * g, *R = d->geom_xmat + 9 * g;
    double half = m->geom_type[g] == mjGEOM_CAPSULE ? m->geom_size[3 * g + 1] : 0;
    double r = m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_SPHERE
                   ? m->geom_size[3 * g]
                   : m->geom_rbound[g];
    for (int e = -1; e <= 1; e += 2) {
      double z = p[2] + e * half * R[8] - r;
      if (z < low) low = z;
    }
  }
  return low - m->geom_pos[3 * w->floor_geom + 2];
}

/* A standing start for a model without the key "home": models/cassie.xml's
 * standing pose mapped by joint names, lowered or raised so that the soles
 * touch the floor. */
static int compute_start(cas_world *w, char *why, size_t n) {
  const mjModel *m = w->m;
  w->start_qpos = malloc(sizeof(double) * CAS_NQ);
  mjData *d = mj_makeData(m);
  if (!w->start_qpos || !d) {
    if (d) mj_deleteData(d);
    return fail(why, n, MCP_ERR_SIZE, "out of memory");
  }
  for (int k = 0; k < CAS_NQ; k++) w->start_qpos[w->port_q[k]] = cas_portable_home[k];
  memcpy(d->qpos, w->start_qpos, sizeof(double) * CAS_NQ);
  mj_kinematics(m, d);
  w->start_qpos[2] -= sole_clearance(w, d);
  mj_deleteData(d);
  return MCP_OK;
}

/* What a foreign model was given, on stderr once and in w->note. */
static void say_adapted(cas_world *w, const char *model_path) {
  char extra[160];
  snprintf(extra, sizeof extra, "; %s", w->home_key >= 0 ? "start: its key 'home'" : "start: computed (mcplan's standing pose by joint names, soles on the floor)");
  size_t used = strlen(w->note);
  if (used + 1 < sizeof w->note)
    snprintf(w->note + used, sizeof w->note - used, "%s%s", used ? "" : "nothing added", extra);
  fprintf(stderr,
          "cassie: %s is not mcplan's model: MuJoCo's own collision and joint "
          "damping; added %s\n",
          model_path, w->note);
}

static int init(cas_world *w, const char *model_path, int terrain_kind,
                uint64_t seed, const cas_barrier *boxes, int n_boxes, char *why,
                size_t n) {
  if (!w || !model_path) return fail(why, n, MCP_ERR_ARG, "no world or model path");
  memset(w, 0, sizeof *w);
  cas_guard_install();
  if (terrain_kind != CAS_TERRAIN_FLAT && terrain_kind != CAS_TERRAIN_COURSE &&
      terrain_kind != CAS_TERRAIN_FIELD && terrain_kind != CAS_TERRAIN_WEAVE)
    return fail(why, n, MCP_ERR_CONFIG, "cassie terrain must be flat, course, field or weave");
  char dummy[8];
  if (!why) {
    why = dummy;
    n = sizeof dummy;
  }
  w->m = cas_model_load(model_path, &w->foreign, w->note, sizeof w->note, why, n);
  if (!w->m) return MCP_ERR_CONFIG;
  mjModel *m = w->m;
  int rc = MCP_ERR_CONFIG;
  if (m->nq != CAS_NQ || m->nv != CAS_NV || m->nu != CAS_NU || m->na != 0) {
    fail(why, n, rc, "cassie model sizes differ from models/cassie.xml");
    goto bad;
  }
  w->terrain = terrain_kind;
  w->seed = seed;
  if ((rc = find_parts(w, why, n)) != MCP_OK) goto bad;
  if ((rc = cas_portable_map(w, why, n)) != MCP_OK) goto bad;
  if ((rc = lay_out(w, terrain_kind, seed, boxes, n_boxes, why, n)) != MCP_OK) goto bad;
  if ((rc = cas_step_init(w, why, n)) != MCP_OK) goto bad;
  cas_course_place(m, w->barrier_geom0, w->n_pool, w->barrier, w->n_barriers);

  w->ctrl_every = 1;
  w->ctrl_dt = m->opt.timestep * w->ctrl_every;
  w->fall_z = 0.65;
  w->fall_tilt = 0.6;
  cas_ctrl_cfg *cfg = malloc(sizeof *cfg);
  if (!cfg) {
    rc = fail(why, n, MCP_ERR_SIZE, "out of memory");
    goto bad;
  }
  w->ctrl_cfg = cfg;
  if ((rc = keep_parameters(w, why, n)) != MCP_OK) goto bad;
  if ((rc = cas_ctrl_cfg_init(cfg, m, w->ctrl_dt, why, n)) != MCP_OK) goto bad;
  /* a model file may declare a step longer than 4 ms for itself (the
   * planning models: models/cassie-plan.xml, which has no stiff springs,
   * and models/cassie-plan-soft.xml, whose springs carry armature) */
  w->dt_max = fmax(4e-3, m->opt.timestep);
  /* the model's own step gets the same time-constant floor as any other */
  if ((rc = cas_world_set_rates(w, m->opt.timestep, 1)) != MCP_OK) {
    fail(why, n, rc, "cassie model timestep below 0.1 ms");
    goto bad;
  }
  if (w->home_key < 0 && (rc = compute_start(w, why, n)) != MCP_OK) goto bad;
  if ((rc = cas_ctx_init(&w->ctx0, w)) != MCP_OK) {
    fail(why, n, rc, "out of memory");
    goto bad;
  }
  if (w->foreign) say_adapted(w, model_path);
  return MCP_OK;
bad:
  cas_world_free(w);
  return rc;
}

int cas_world_set_rates(cas_world *w, double dt, int ctrl_every) {
  if (!w || !w->m || !isfinite(dt) || dt < 1e-4 || dt > w->dt_max + 1e-12 ||
      ctrl_every < 1 || dt * ctrl_every > w->dt_max + 1e-12)
    return MCP_ERR_CONFIG;
  mjModel *m = w->m;
  m->opt.timestep = dt;
  for (int i = 0; i < m->ngeom; i++)
    m->geom_solref[mjNREF * i] = fmax(w->solref0[i], 2 * dt);
  for (int i = 0; i < m->neq; i++)
    m->eq_solref[mjNREF * i] = fmax(w->solref0[m->ngeom + i], 2 * dt);
  for (int i = 0; i < w->npair_full; i++)
    m->pair_solref[mjNREF * i] = fmax(w->solref0[m->ngeom + m->neq + i], 2 * dt);
  w->ctrl_every = ctrl_every;
  w->ctrl_dt = dt * w->ctrl_every;
  ((cas_ctrl_cfg *)w->ctrl_cfg)->dt = w->ctrl_dt;
  return MCP_OK;
}

void cas_world_free(cas_world *w) {
  if (!w) return;
  if (w->ctx0.d) cas_ctx_free(&w->ctx0);
  free(w->ctrl_cfg);
  free(w->solref0);
  free(w->damping);
  free(w->start_qpos);
  if (w->m) mj_deleteModel(w->m);
  memset(w, 0, sizeof *w);
}

static void restore(cas_ctx *c, const cas_state *s) {
  mjData *d = c->d;
  d->time = s->time;
  memcpy(d->qpos, s->qpos, sizeof s->qpos);
  memcpy(d->qvel, s->qvel, sizeof s->qvel);
  memcpy(d->qacc_warmstart, s->qacc_warmstart, sizeof s->qacc_warmstart);
  memcpy(d->ctrl, s->ctrl, sizeof s->ctrl);
  memset(d->qfrc_applied, 0, sizeof(double) * CAS_NV);
  memset(d->warning, 0, sizeof d->warning);
  memset(d->xfrc_applied, 0, sizeof(double) * 6 * (size_t)c->m->nbody);
  /* a reset after a diverged step clears them; 2 % of a 0.3 s advance */
  cas_pose_boxes(c);
}

static void save(const cas_ctx *c, cas_state *s) {
  const mjData *d = c->d;
  s->time = d->time;
  memcpy(s->qpos, d->qpos, sizeof s->qpos);
  memcpy(s->qvel, d->qvel, sizeof s->qvel);
  memcpy(s->qacc_warmstart, d->qacc_warmstart, sizeof s->qacc_warmstart);
  memcpy(s->ctrl, d->ctrl, sizeof s->ctrl);
}

void cas_quat_rpy(const double q[4], double out[3]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  out[0] = atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  double sp = 2 * (w * y - z * x);
  out[1] = asin(sp > 1 ? 1 : sp < -1 ? -1
                                     : sp);
  out[2] = atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

static int barrier_contact(const cas_ctx *c) {
  const cas_world *w = c->w;
  const mjData *d = c->d;
  if (w->n_barriers == 0) return 0;
  /* more robot-box sphere overlaps than pair slots: deep among the boxes,
   * counted as touching rather than missed */
  if (c->pair_overflow) return 1;
  int lo = w->barrier_geom0, hi = w->barrier_geom0 + w->n_barriers;
  for (int i = 0; i < d->ncon; i++) {
    int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    if ((g1 >= lo && g1 < hi) || (g2 >= lo && g2 < hi)) return 1;
  }
  return 0;
}

static int fallen(const cas_world *w, const double *qpos) {
  double e[3];
  cas_quat_rpy(qpos + 3, e);
  return qpos[2] < w->fall_z || fabs(e[0]) > w->fall_tilt ||
         fabs(e[1]) > w->fall_tilt;
}

static int state_ok(const cas_world *w, const cas_state *s) {
  /* every double up to the controller's flags must be finite */
  const double *p = (const double *)s;
  size_t nd = (offsetof(cas_state, cs) + offsetof(cas_ctrl_state, stance)) /
              sizeof(double);
  for (size_t i = 0; i < nd; i++)
    if (!isfinite(p[i])) return 0;
  const cas_ctrl_state *cs = &s->cs;
  if (cs->stance != 0 && cs->stance != 1) return 0;
  if (cs->period <= 0 || cs->t_step < 0) return 0;
  if (s->tick < 0 || s->tick >= w->ctrl_every || s->push_left < 0) return 0;
  return 1;
}

/* The model's joint damping as an applied force, implicit per dof: each
 * dof's own velocity decays as MuJoCo's implicit damping would decay it
 * alone (b / (1 + h b / M_ii)), which stays stable on the light rods where
 * explicit damping at 4 ms would not. Needs qM (after mj_step1). */
static void damp(const cas_world *w, const mjModel *m, mjData *d) {
  const double h = m->opt.timestep;
  for (int i = 0; i < m->nv; i++) {
    double b = w->damping[i];
    if (b > 0) {
      double mii = d->qM[m->dof_Madr[i]];
      d->qfrc_applied[i] = -b / (1 + h * b / mii) * d->qvel[i];
    }
  }
}

static int advance(cas_ctx *c, cas_state *s, int action, double seconds,
                   mcp_features *acc) {
  const cas_world *w = c->w;
  const mjModel *m = c->m;
  mjData *d = c->d;
  const cas_ctrl_cfg *cfg = w->ctrl_cfg;
  const double *params = cas_action_table[action];
  const double dt = m->opt.timestep;
  long steps = lround(seconds / dt);

  restore(c, s);
  double x0 = d->qpos[0];
  double *xf = d->xfrc_applied + 6 * w->pelvis_body;
  for (long k = 0; k < steps; k++) {
    cas_step1(c);
    damp(w, m, d);
    if (s->tick == 0) cas_ctrl_update(cfg, &s->cs, params, m, d, c->jac);
    s->tick = (s->tick + 1) % w->ctrl_every;
    if (s->push_left > 0) {
      memcpy(xf, s->push, sizeof s->push);
      s->push_left -= dt;
      if (s->push_left < 0.5 * dt) s->push_left = 0;
    } else {
      xf[0] = xf[1] = xf[2] = 0;
    }
    mj_step2(m, d);

    double e[3];
    cas_quat_rpy(d->qpos + 3, e);
    double dv = d->qvel[0] - CAS_GOAL_SPEED;
    acc->time += dt;
    acc->vel_err2 += dv * dv * dt;
    acc->tilt2 += (e[0] * e[0] + e[1] * e[1]) * dt;
    /* MuJoCo resets the data when the simulation diverges: that is a
     * failure, not a fresh start */
    int diverged = d->warning[mjWARN_BADQPOS].number ||
                   d->warning[mjWARN_BADQVEL].number ||
                   d->warning[mjWARN_BADQACC].number;
    /* a fall when it fell (or diverged), whatever else it touched */
    int fell = diverged || fallen(w, d->qpos);
    if (fell || barrier_contact(c)) {
      s->terminal = fell ? MCP_TERMINAL_FALL : MCP_TERMINAL_CONTACT;
      acc->terminal = s->terminal;
      break;
    }
  }
  acc->progress += d->qpos[0] - x0;
  save(c, s);
  return MCP_OK;
}

int cas_advance(cas_ctx *c, void *state, int action, double seconds,
                mcp_features *acc) {
  if (!c || !state || !acc || !isfinite(seconds) || seconds < 0)
    return MCP_ERR_ARG;
  if (action < 0 || action >= CAS_N_ACTIONS) return MCP_ERR_ACTION;
  cas_state *s = state;
  if (!state_ok(c->w, s)) return MCP_ERR_STATE;
  if (s->terminal) {
    acc->terminal = s->terminal;
    return MCP_OK;
  }
  /* A state MuJoCo cannot simulate (it calls mju_error) is an invalid
   * state, not the end of the process: the planner counts it as a fall in
   * a rollout and refuses it as a start (src/cassie/guard.h). */
  jmp_buf jb;
  jmp_buf *outer = cas_guard_arm(&jb);
  if (setjmp(jb)) {
    cas_guard_disarm(outer);
    cas_guard_recover(c->d);
    s->terminal = 1;
    acc->terminal = 1;
    return MCP_ERR_STATE;
  }
  int rc = advance(c, s, action, seconds, acc);
  cas_guard_disarm(outer);
  return rc;
}

void cas_state_push(void *state, const double force[3], double duration) {
  cas_state *s = state;
  memcpy(s->push, force, sizeof s->push);
  s->push_left = duration > 0 ? duration : 0;
}

void cas_state_translate(void *state, double dx, double dy) {
  cas_state *s = state;
  s->qpos[0] += dx;
  s->qpos[1] += dy;
  s->cs.swing0[0] += dx;
  s->cs.swing0[1] += dy;
}

void cas_state_start(cas_world *w, void *state) {
  cas_state *s = state;
  memset(s, 0, sizeof *s);
  const mjModel *m = w->m;
  mjData *d = w->ctx0.d;
  if (w->home_key >= 0) {
    mj_resetDataKeyframe(m, d, w->home_key);
  } else {
    mj_resetData(m, d);
    memcpy(d->qpos, w->start_qpos, sizeof(double) * CAS_NQ);
  }
  mj_forward(m, d);
  cas_ctrl_reset(w->ctrl_cfg, &s->cs, d);
  save(&w->ctx0, s);
}

double cas_realtime_factor(cas_world *w, double seconds) {
  if (!w || !w->m || !isfinite(seconds) || seconds <= 0) return -1;
  cas_state s;
  cas_state_start(w, &s);
  mcp_features f = {0};
  struct timespec t0, t1;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0)) return -1;
  if (cas_advance(&w->ctx0, &s, CAS_WALK, seconds, &f) != MCP_OK) return -1;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1)) return -1;
  double cpu = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  return cpu > 0 ? f.time / cpu : -1;
}

/* Kinematics and contacts of a state in the context's scratch data. */
static int pose(cas_ctx *c, const cas_state *s) {
  jmp_buf jb;
  jmp_buf *outer = cas_guard_arm(&jb);
  if (setjmp(jb)) {
    cas_guard_disarm(outer);
    cas_guard_recover(c->d);
    c->d->ncon = 0;
    return MCP_ERR_STATE;
  }
  restore(c, s);
  cas_fwd_position(c);
  cas_guard_disarm(outer);
  return MCP_OK;
}

int cas_touching_barrier(cas_ctx *c, const void *state) {
  if (pose(c, state) != MCP_OK) return 0;
  return barrier_contact(c);
}

static int dom_advance(void *ctx, void *state, int action, double seconds,
                       mcp_features *acc) {
  return cas_advance(ctx, state, action, seconds, acc);
}

static int dom_terminal(void *ctx, const void *state) {
  const cas_ctx *c = ctx;
  const cas_state *s = state;
  return s->terminal || fallen(c->w, s->qpos);
}

static void dom_perturb(void *ctx, void *state, const double *dv) {
  (void)ctx;
  cas_state *s = state;
  if (!dv) return;
  s->qvel[0] += dv[0];
  s->qvel[1] += dv[1];
}

static void dom_observe(void *ctx, const void *state, mcp_obs *o) {
  cas_ctx *c = ctx;
  const cas_state *s = state;
  const cas_ctrl_cfg *cfg = c->w->ctrl_cfg;
  memset(o, 0, sizeof *o);
  int posed = pose(c, s) == MCP_OK;
  o->t = s->time;
  o->x = s->qpos[0];
  o->y = s->qpos[1];
  o->z = s->qpos[2];
  double e[3];
  cas_quat_rpy(s->qpos + 3, e);
  o->roll = e[0];
  o->pitch = e[1];
  o->yaw = e[2];
  o->vx = s->qvel[0];
  o->vy = s->qvel[1];
  const mjData *d = c->d;
  /* feet and contacts only when MuJoCo could pose the state */
  for (int l = 0; posed && l < 2; l++) {
    memcpy(o->foot[l], d->site_xpos + 3 * cfg->leg[l].site, 3 * sizeof(double));
    for (int i = 0; i < d->ncon; i++) {
      int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
      int f = c->w->foot_geom[l];
      if ((g1 == f || g2 == f) && (g1 == c->w->floor_geom || g2 == c->w->floor_geom))
        o->contact[l] = 1;
    }
  }
  o->ground = 0;
}

static int dom_validate(void *ctx, const void *state) {
  const cas_ctx *c = ctx;
  return state && state_ok(c->w, state) ? MCP_OK : MCP_ERR_STATE;
}

static int dom_action_params(void *ctx, int action, double *params, int max) {
  (void)ctx;
  if (action < 0 || action >= CAS_N_ACTIONS || !params) return 0;
  int n = max < CAS_N_PARAMS ? max : CAS_N_PARAMS;
  for (int i = 0; i < n; i++) params[i] = cas_action_table[action][i];
  return n;
}

void cas_domain(cas_world *w, mcp_domain *dom) {
  memset(dom, 0, sizeof *dom);
  dom->name = "cassie";
  dom->state_size = sizeof(cas_state);
  dom->n_actions = CAS_N_ACTIONS;
  dom->action_names = cas_action_names;
  dom->default_action = CAS_WALK;
  dom->cycle = CAS_CYCLE;
  dom->goal_speed = CAS_GOAL_SPEED;
  dom->n_noise = 2;
  dom->ctx = &w->ctx0;
  dom->advance = dom_advance;
  dom->terminal = dom_terminal;
  dom->perturb = dom_perturb;
  dom->observe = dom_observe;
  dom->validate = dom_validate;
  dom->action_params = dom_action_params;
}
