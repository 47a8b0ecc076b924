#include "cassie/control.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mcplan/domain.h"

#define CAS_PI 3.14159265358979323846

const char *const cas_action_names[CAS_N_ACTIONS] = {
    "walk", "faster", "slower", "side-left", "side-right", "turn-left",
    "turn-right"};

/* vx (m/s), vy (m/s), yaw rate (rad/s), step period (s). The course needs
 * forward progress while moving sideways, so sidesteps and turns keep a
 * forward component. */
const double cas_action_table[CAS_N_ACTIONS][CAS_N_PARAMS] = {
    {0.6, 0.0, 0.0, 0.35},  /* walk */
    {0.9, 0.0, 0.0, 0.33},  /* faster */
    {0.3, 0.0, 0.0, 0.37},  /* slower */
    {0.4, 0.3, 0.0, 0.35},  /* side-left */
    {0.4, -0.3, 0.0, 0.35}, /* side-right */
    {0.5, 0.0, 0.4, 0.35},  /* turn-left */
    {0.5, 0.0, -0.4, 0.35}, /* turn-right */
};

static const char *const leg_joint_names[CAS_J_N] = {
    "hip-roll", "hip-yaw", "hip-pitch", "knee", "shin", "tarsus", "foot"};
static const char *const leg_motor_names[CAS_M_N] = {
    "hip-roll", "hip-yaw", "hip-pitch", "knee", "foot"};

static int find(const mjModel *m, int type, const char *side, const char *name,
                char *why, size_t n) {
  char full[64];
  snprintf(full, sizeof full, "%s%s", side, name);
  int id = mj_name2id(m, type, full);
  if (id < 0 && why) snprintf(why, n, "cassie model has no '%s'", full);
  return id;
}

int cas_ctrl_cfg_init(cas_ctrl_cfg *c, const mjModel *m, double dt, char *why,
                      size_t n) {
  memset(c, 0, sizeof *c);
  static const char *const sides[2] = {"left-", "right-"};
  for (int l = 0; l < 2; l++) {
    cas_leg *leg = &c->leg[l];
    leg->side = l == 0 ? 1.0 : -1.0;
    for (int j = 0; j < CAS_J_N; j++) {
      int id = find(m, mjOBJ_JOINT, sides[l], leg_joint_names[j], why, n);
      if (id < 0) return MCP_ERR_CONFIG;
      leg->jnt[j] = id;
      leg->dof[j] = m->jnt_dofadr[id];
      leg->qadr[j] = m->jnt_qposadr[id];
    }
    for (int a = 0; a < CAS_M_N; a++) {
      int id = find(m, mjOBJ_ACTUATOR, sides[l], leg_motor_names[a], why, n);
      if (id < 0) return MCP_ERR_CONFIG;
      leg->act[a] = id;
    }
    if ((leg->site = find(m, mjOBJ_SITE, sides[l], "foot", why, n)) < 0 ||
        (leg->foot_body = find(m, mjOBJ_BODY, sides[l], "foot", why, n)) < 0)
      return MCP_ERR_CONFIG;
  }
  /* the pelvis: by name, else (a model from elsewhere) the free joint's body */
  c->pelvis_body = mj_name2id(m, mjOBJ_BODY, "pelvis");
  if (c->pelvis_body < 0 && m->njnt > 0 && m->jnt_type[0] == mjJNT_FREE)
    c->pelvis_body = m->jnt_bodyid[0];
  if (c->pelvis_body < 0 && (find(m, mjOBJ_BODY, "", "pelvis", why, n), 1))
    return MCP_ERR_CONFIG;
  c->nv = m->nv;
  c->mass = mj_getTotalmass(m);
  c->gravity = -m->opt.gravity[2];
  c->dt = dt;
  /* The sole capsule runs heel (first point) to toe in the foot frame. */
  double u[3] = {0.069746 + 0.052821, -0.010224 - 0.092622, 0.0};
  double len = sqrt(u[0] * u[0] + u[1] * u[1]);
  for (int i = 0; i < 3; i++) c->foot_dir[i] = u[i] / len;
  c->foot_z = 0.02;

  cas_gains *g = &c->g;
  g->height = 0.95;
  g->kp_z = 2500;
  g->kd_z = 200;
  g->kp_roll = 640;
  g->kd_roll = 50;
  g->kp_pitch = 400;
  g->kd_pitch = 50;
  g->kp_yaw = 60;
  g->kd_yaw = 12.8;
  g->kp_swing = 1500;
  g->kd_swing = 60;
  g->kp_swing_yaw = 60;
  g->kd_swing_yaw = 2.4;
  g->kp_foot = 40;
  g->kd_foot = 1.0;
  g->width = 0.12;
  g->clearance = 0.06;
  g->blend = 0.15;
  g->ki_place_x = 0.03;
  g->ki_place_y = 0.02;
  g->hlip = 0.4;
  g->lat_drift = 0.35;
  g->max_step = 0.4;
  g->min_width = 0.04;
  g->max_width = 0.45;
  g->early = 0.08;
  g->late = 0.25;
  g->cmd_tau = 0.25;
  g->pitch_ref = 0.0;
  return MCP_OK;
}

void cas_ctrl_reset(const cas_ctrl_cfg *c, cas_ctrl_state *s, const mjData *d) {
  memset(s, 0, sizeof *s);
  const double *R = d->xmat + 9 * c->pelvis_body;
  s->yaw_des = atan2(R[3], R[0]);
  s->period = 0.35;
  s->stance = 0;
  memcpy(s->swing0, d->site_xpos + 3 * c->leg[1].site, sizeof s->swing0);
}

static double clamp(double x, double lo, double hi) {
  return x < lo ? lo : x > hi ? hi
                              : x;
}

/* Into [-pi, pi]. remainder() is exact, so for the angles a walk produces
 * (|a| < 4 pi) it gives the same bits as subtracting 2 pi; a loop would
 * never end on a huge angle from a hostile state message (found by
 * tests/fuzz/fuzz_state). */
static double wrap(double a) {
  if (a > CAS_PI || a < -CAS_PI) a = remainder(a, 2 * CAS_PI);
  return a;
}

static double dot3(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Column `dof` of a 3 x nv Jacobian. */
static void jcol(const double *J, int nv, int dof, double out[3]) {
  out[0] = J[dof];
  out[1] = J[nv + dof];
  out[2] = J[2 * nv + dof];
}

/* J * qvel for a 3 x nv Jacobian. */
static void jmul(const double *J, int nv, const double *qvel, double out[3]) {
  for (int r = 0; r < 3; r++) {
    double s = 0;
    for (int k = 0; k < nv; k++) s += J[r * nv + k] * qvel[k];
    out[r] = s;
  }
}

/* Joint torques (roll, pitch, knee) that make the foot point push with
 * force f: J^T f, with the knee column taking the tarsus along
 * (the achilles rod keeps knee + tarsus constant when springs are rigid). */
static void leg_jt(const cas_leg *leg, const double *jacp, int nv,
                   const double f[3], double tau[CAS_M_N]) {
  double col[3], colt[3];
  jcol(jacp, nv, leg->dof[CAS_J_ROLL], col);
  tau[0] += dot3(col, f);
  jcol(jacp, nv, leg->dof[CAS_J_PITCH], col);
  tau[2] += dot3(col, f);
  jcol(jacp, nv, leg->dof[CAS_J_KNEE], col);
  jcol(jacp, nv, leg->dof[CAS_J_TARSUS], colt);
  for (int i = 0; i < 3; i++) col[i] -= colt[i];
  tau[3] += dot3(col, f);
}

/* Foot-levelling torque from the heel-to-toe direction in the world. */
static double foot_level(const cas_ctrl_cfg *c, const cas_leg *leg,
                         const mjData *d, const double *jacr, double kp,
                         double kd) {
  const double *R = d->xmat + 9 * leg->foot_body;
  double u[3];
  for (int r = 0; r < 3; r++)
    u[r] = R[3 * r] * c->foot_dir[0] + R[3 * r + 1] * c->foot_dir[1] +
           R[3 * r + 2] * c->foot_dir[2];
  double w[3];
  jmul(jacr, c->nv, d->qvel, w);
  const double *a = d->xaxis + 3 * leg->jnt[CAS_J_FOOT];
  /* z-rate of u per unit joint rate, and actual z-rate of u */
  double gain_z = a[0] * u[1] - a[1] * u[0];
  double udot_z = w[0] * u[1] - w[1] * u[0];
  double e = asin(clamp(u[2], -1, 1));
  double sgn = gain_z >= 0 ? 1.0 : -1.0;
  return -sgn * (kp * e + kd * udot_z);
}

/* Velocity of the robot's centre of mass, sum m_b v_b / M with each
 * body's centre velocity from cvel (MuJoCo's mj_subtreeVel computes this
 * and the angular momenta of every subtree, 6 % of a step). */
static void com_vel(const cas_ctrl_cfg *c, const mjModel *m, const mjData *d,
                    double out[3]) {
  double s[3] = {0, 0, 0};
  for (int b = 1; b < m->nbody; b++) {
    const double *v = d->cvel + 6 * b, *w = v, *l = v + 3;
    const double *p = d->xipos + 3 * b, *o = d->subtree_com + 3 * m->body_rootid[b];
    double r[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
    double mb = m->body_mass[b];
    s[0] += mb * (l[0] + w[1] * r[2] - w[2] * r[1]);
    s[1] += mb * (l[1] + w[2] * r[0] - w[0] * r[2]);
    s[2] += mb * (l[2] + w[0] * r[1] - w[1] * r[0]);
  }
  for (int i = 0; i < 3; i++) out[i] = s[i] / c->mass;
}

/* The controller's update, stage by stage. Each stage keeps the
 * expressions (and their order) of the single function it was cut from,
 * so the torques are bit-identical. */

/* The pelvis in the heading frame (yaw only), read once an update. */
typedef struct pelvis_view {
  double yaw, pitch, roll;
  double cy, sy;     /* cos, sin of the yaw */
  double vh[2];      /* pelvis velocity, heading frame */
  double wh[3];      /* angular velocity, heading frame */
  const double *v;   /* qvel (the free joint's linear velocity first) */
  const double *com; /* centre of mass of the robot, world */
  double z;          /* pelvis height */
} pelvis_view;

/* Commands follow the action through a first-order filter, so switching
 * actions every cycle never steps the targets. Then the gait clock with
 * touch-down: the step ends when the swing foot lands in the last `early`
 * of the period, or `late` past it at the latest (the foot keeps
 * descending meanwhile). Returns the phase of the step. */
static double clock_update(const cas_ctrl_cfg *c, cas_ctrl_state *s,
                           const double *params, const mjData *d) {
  const cas_gains *g = &c->g;
  const double dt = c->dt;
  double alpha = dt / (g->cmd_tau + dt);
  for (int i = 0; i < 3; i++) s->cmd[i] += alpha * (params[i] - s->cmd[i]);
  s->yaw_des = wrap(s->yaw_des + s->cmd[2] * dt);

  s->t_step += dt;
  const double *pswing = d->site_xpos + 3 * c->leg[1 - s->stance].site;
  int down = pswing[2] < c->foot_z + 0.004; /* within 4 mm of the floor */
  if ((s->t_step >= 0.5 * s->period && down &&
       s->t_step >= (1 - g->early) * s->period) ||
      s->t_step >= (1 + g->late) * s->period - 1e-9) {
    s->t_step = 0;
    s->stance = 1 - s->stance;
    s->period = clamp(params[CAS_P_PERIOD], 0.25, 0.5);
    memcpy(s->swing0, d->site_xpos + 3 * c->leg[1 - s->stance].site,
           sizeof s->swing0);
  }
  return s->t_step / s->period;
}

static void pelvis_read(const cas_ctrl_cfg *c, const mjData *d, pelvis_view *p) {
  const double *R = d->xmat + 9 * c->pelvis_body;
  p->yaw = atan2(R[3], R[0]);
  p->pitch = asin(clamp(-R[6], -1, 1));
  p->roll = atan2(R[7], R[8]);
  const double *wl = d->qvel + 3;
  double ww[3];
  for (int r = 0; r < 3; r++)
    ww[r] = R[3 * r] * wl[0] + R[3 * r + 1] * wl[1] + R[3 * r + 2] * wl[2];
  p->cy = cos(p->yaw);
  p->sy = sin(p->yaw);
  const double cy = p->cy, sy = p->sy;
  const double *v = d->qvel;
  p->v = v;
  p->vh[0] = cy * v[0] + sy * v[1];
  p->vh[1] = -sy * v[0] + cy * v[1];
  p->wh[0] = cy * ww[0] + sy * ww[1];
  p->wh[1] = -sy * ww[0] + cy * ww[1];
  p->wh[2] = ww[2];
  p->com = d->subtree_com + 3 * c->pelvis_body;
  p->z = d->xpos[3 * c->pelvis_body + 2];
}

/* Stance wrench: vertical force for height (returned), pelvis torque for
 * posture (tw, world frame). */
static double stance_wrench(const cas_ctrl_cfg *c, const cas_ctrl_state *s,
                            const pelvis_view *p, double tw[3]) {
  const cas_gains *g = &c->g;
  double fz = c->mass * c->gravity + g->kp_z * (g->height - p->z) - g->kd_z * p->v[2];
  fz = clamp(fz, 0, 3 * c->mass * c->gravity);
  double th[3] = {
      -g->kp_roll * p->roll - g->kd_roll * p->wh[0],
      -g->kp_pitch * (p->pitch - g->pitch_ref) - g->kd_pitch * p->wh[1],
      g->kp_yaw * wrap(s->yaw_des - p->yaw) + g->kd_yaw * (s->cmd[2] - p->wh[2])};
  tw[0] = p->cy * th[0] - p->sy * th[1];
  tw[1] = p->sy * th[0] + p->cy * th[1];
  tw[2] = th[2];
  return fz;
}

/* Where the swing foot goes (world x, y). An integral of the velocity
 * error removes the steady speed offset the placement laws alone leave.
 * H-LIP: predict the centre of mass at touch-down with the linear
 * inverted pendulum over the stance foot, then place the foot so the next
 * step ends on the orbit's velocity (deadbeat, scaled by hlip). */
static void foot_target(const cas_ctrl_cfg *c, cas_ctrl_state *s, const mjModel *m,
                        const mjData *d, const pelvis_view *pv, double target[2]) {
  const cas_gains *g = &c->g;
  const double dt = c->dt, cy = pv->cy, sy = pv->sy;
  const double *com = pv->com;
  int sw = 1 - s->stance;
  double T = s->period;
  for (int i = 0; i < 2; i++)
    s->verr_int[i] = clamp(s->verr_int[i] + (pv->vh[i] - s->cmd[i]) * dt, -2, 2);
  double px, py, base[2];
  double cv[3];
  com_vel(c, m, d, cv);
  const double *st = d->site_xpos + 3 * c->leg[s->stance].site;
  double dx = com[0] - st[0], dy = com[1] - st[1];
  double p[2] = {cy * dx + sy * dy, -sy * dx + cy * dy};
  double vc[2] = {cy * cv[0] + sy * cv[1], -sy * cv[0] + cy * cv[1]};
  double lam = sqrt(c->gravity / clamp(com[2] - st[2], 0.5, 1.2));
  double tr = T - s->t_step > 0 ? T - s->t_step : 0;
  double C = cosh(lam * tr), S = sinh(lam * tr);
  double CT = cosh(lam * T), ST = sinh(lam * T);
  double ppre[2], vpre[2];
  for (int i = 0; i < 2; i++) {
    ppre[i] = p[i] * C + vc[i] * S / lam;
    vpre[i] = p[i] * lam * S + vc[i] * C;
  }
  /* the orbit: P1 forward, P2 sideways (feet 2 * width apart), both
   * drifting at the commanded velocity; sideways the pendulum model is
   * off (the legs' mass swings across), so the drift of the nominal
   * foot position is scaled by a measured factor */
  double drift = lam * T / 2 * (CT + 1) / ST;
  double vx_star = s->cmd[0] * drift;
  double vy_star = s->cmd[1] * drift -
                   c->leg[sw].side * lam * g->width * (CT - 1) / ST;
  double nx = s->cmd[0] * T / 2;
  double ny = c->leg[sw].side * g->width + g->lat_drift * s->cmd[1] * T / 2;
  /* nominal placement plus the deadbeat correction */
  double kx = (vpre[0] * CT - vx_star) / (lam * ST) - nx;
  double ky = (vpre[1] * CT - vy_star) / (lam * ST) - ny;
  px = nx + g->hlip * kx + g->ki_place_x * s->verr_int[0];
  py = ny + g->hlip * ky + g->ki_place_y * s->verr_int[1];
  /* targets are relative to the predicted touch-down centre of mass */
  base[0] = st[0] + cy * ppre[0] - sy * ppre[1];
  base[1] = st[1] + sy * ppre[0] + cy * ppre[1];

  px = clamp(px, -g->max_step, g->max_step);
  py = c->leg[sw].side > 0 ? clamp(py, g->min_width, g->max_width)
                           : clamp(py, -g->max_width, -g->min_width);
  target[0] = base[0] + cy * px - sy * py;
  target[1] = base[1] + sy * px + cy * py;
}

static const int hip_joints[3] = {CAS_J_ROLL, CAS_J_YAW, CAS_J_PITCH};

/* Swing legs first: their hip torques react on the pelvis, and the stance
 * hips take that reaction over on top of the posture torque. Fills each
 * leg's swing torques, its stance weight and the reaction on the pelvis;
 * computes the feet's Jacobians into jac. */
static void swing_torques(const cas_ctrl_cfg *c, const cas_ctrl_state *s,
                          const mjModel *m, mjData *d, double *jac, double phase,
                          const double target[2], double tau_sw[2][CAS_M_N],
                          double w_st[2], double react[3]) {
  const cas_gains *g = &c->g;
  const int nv = c->nv;
  const double *v = d->qvel;
  int sw = 1 - s->stance;
  double T = s->period;
  /* Load hand-over at the start of a step: the new stance leg takes the
   * wrench over `blend` of the period while the old one lets go. */
  double wnew = g->blend > 0 ? clamp(phase / g->blend, 0, 1) : 1;
  for (int l = 0; l < 2; l++) {
    const cas_leg *leg = &c->leg[l];
    double *jacp = jac + l * 6 * nv, *jacr = jacp + 3 * nv;
    mj_jacSite(m, d, jacp, jacr, leg->site);
    const double *pf = d->site_xpos + 3 * leg->site;
    double vf[3], fs[3];
    jmul(jacp, nv, d->qvel, vf);
    w_st[l] = l == s->stance ? wnew : 1 - wnew;
    if (l == sw) {
      /* track a lift-off-to-target arc: over the target by 80 % of the
       * period, apex `clearance` mid-step, and aiming 2 cm into the floor
       * by the end so that the foot lands rather than hovers */
      double b = clamp(phase / 0.8, 0, 1);
      double sb = b * b * (3 - 2 * b);
      double dsb = phase < 0.8 ? 6 * b * (1 - b) / (0.8 * T) : 0;
      double pd[3], vd[3];
      for (int i = 0; i < 2; i++) {
        pd[i] = s->swing0[i] + sb * (target[i] - s->swing0[i]);
        vd[i] = dsb * (target[i] - s->swing0[i]) + sb * v[i];
      }
      double ph = phase < 1 ? phase : 1;
      pd[2] = c->foot_z + g->clearance * 0.5 * (1 - cos(2 * CAS_PI * ph)) -
              0.02 * phase;
      vd[2] = g->clearance * CAS_PI / T * sin(2 * CAS_PI * ph) - 0.02 / T;
      for (int i = 0; i < 3; i++)
        fs[i] = g->kp_swing * (pd[i] - pf[i]) + g->kd_swing * (vd[i] - vf[i]);
    } else {
      /* the leg about to stance keeps its foot where it is */
      for (int i = 0; i < 3; i++) fs[i] = -g->kd_swing * vf[i];
    }
    double *t = tau_sw[l];
    leg_jt(leg, jacp, nv, fs, t);
    const double *bias = d->qfrc_bias;
    t[0] += bias[leg->dof[CAS_J_ROLL]];
    t[1] += bias[leg->dof[CAS_J_YAW]];
    t[2] += bias[leg->dof[CAS_J_PITCH]];
    t[3] += bias[leg->dof[CAS_J_KNEE]] - bias[leg->dof[CAS_J_TARSUS]];
    t[1] += -g->kp_swing_yaw * d->qpos[leg->qadr[CAS_J_YAW]] -
            g->kd_swing_yaw * d->qvel[leg->dof[CAS_J_YAW]];
    t[4] = foot_level(c, leg, d, jacr, g->kp_foot, g->kd_foot);
    for (int h = 0; h < 3; h++) {
      const double *a = d->xaxis + 3 * leg->jnt[hip_joints[h]];
      for (int i = 0; i < 3; i++) react[i] -= (1 - w_st[l]) * t[h] * a[i];
    }
  }
}

/* Stance torques (push the floor down, hips hold the pelvis), blended
 * with the swing torques by each leg's stance weight, into the motor
 * commands within their limits. */
static void write_ctrl(const cas_ctrl_cfg *c, const mjModel *m, mjData *d,
                       const double *jac, double fz, const double tw[3],
                       double tau_sw[2][CAS_M_N], const double w_st[2]) {
  const cas_gains *g = &c->g;
  const int nv = c->nv;
  for (int l = 0; l < 2; l++) {
    const cas_leg *leg = &c->leg[l];
    const double *jacp = jac + l * 6 * nv, *jacr = jacp + 3 * nv;
    double tau_st[CAS_M_N] = {0};
    double f[3] = {0, 0, -fz};
    leg_jt(leg, jacp, nv, f, tau_st);
    for (int h = 0; h < 3; h++) {
      const double *a = d->xaxis + 3 * leg->jnt[hip_joints[h]];
      tau_st[h] -= dot3(a, tw);
    }
    tau_st[4] = foot_level(c, leg, d, jacr, g->kp_foot * 0.5, g->kd_foot);
    for (int a = 0; a < CAS_M_N; a++) {
      double tau = w_st[l] * tau_st[a] + (1 - w_st[l]) * tau_sw[l][a];
      int id = leg->act[a];
      double u = tau / m->actuator_gear[6 * id];
      d->ctrl[id] = clamp(u, m->actuator_ctrlrange[2 * id],
                          m->actuator_ctrlrange[2 * id + 1]);
    }
  }
}

void cas_ctrl_update(const cas_ctrl_cfg *c, cas_ctrl_state *s,
                     const double *params, const mjModel *m, mjData *d,
                     double *jac) {
  double phase = clock_update(c, s, params, d);
  pelvis_view pv;
  pelvis_read(c, d, &pv);
  double tw[3];
  double fz = stance_wrench(c, s, &pv, tw);
  double target[2];
  foot_target(c, s, m, d, &pv, target);
  double tau_sw[2][CAS_M_N] = {{0}}, w_st[2], react[3] = {0, 0, 0};
  swing_torques(c, s, m, d, jac, phase, target, tau_sw, w_st, react);
  for (int i = 0; i < 3; i++) tw[i] -= react[i];
  write_ctrl(c, m, d, jac, fz, tw, tau_sw, w_st);
}
