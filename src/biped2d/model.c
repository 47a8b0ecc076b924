/* The planar biped's physics: default parameters, the equations of motion
 * (series-elastic legs as springs on leg length and angle, the ground as
 * stiff penalty contacts) and the RK4 step. Plain arithmetic on the caller's
 * state, no allocation, so a planner can copy and advance states at will. */
#include "biped2d/model.h"

#include <math.h>
#include <string.h>

void b2d_params_default(b2d_params *p) {
  *p = (b2d_params){
      .m_body = 30.0,
      .i_body = 0.3,
      .m_foot = 0.4,
      .gravity = 9.81,
      .k_len = 1e4,
      .b_len = 1e2,
      .k_ang = 1e4,
      .b_ang = 1e2,
      .rotor_inertia = 1e-3,
      .rotor_damping = 0.1,
      .torque_limit = 12.0,
      .ratio_len = 48.0,
      .ratio_ang = 16.0,
      .len_min = 0.3,
      .len_max = 1.0,
      .len_stop_kp = 4e3,
      .len_stop_kd = 4e1,
      .len_stop_cap = 1e5,
      .ang_min = -1.5,
      .ang_max = 1.5,
      .ang_stop_kp = 1e3,
      .ang_stop_kd = 1e1,
      .ang_stop_cap = 1e3,
      .stop_fade = 0.01,
      .k_ground = 2e5,
      .b_ground = 4e2,
      .mu = 1.0,
      .slip_damping = 3e2,
      .k_grip = 1e5,
      .dt = 1.25e-3,
      .control_div = 1,
  };
}

int b2d_model_init(b2d_ctx *c) {
  const b2d_params *p = &c->prm;
  const double pos[] = {p->m_body, p->i_body, p->m_foot, p->rotor_inertia,
                        p->ratio_len, p->ratio_ang, p->dt, p->stop_fade};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (!(pos[i] > 0.0) || !isfinite(pos[i])) return MCP_ERR_CONFIG;
  const double nonneg[] = {p->gravity, p->k_len, p->b_len, p->k_ang, p->b_ang,
                           p->rotor_damping, p->torque_limit, p->len_stop_kp,
                           p->len_stop_kd, p->len_stop_cap, p->ang_stop_kp,
                           p->ang_stop_kd, p->ang_stop_cap, p->k_ground,
                           p->b_ground, p->mu, p->slip_damping, p->k_grip};
  for (size_t i = 0; i < sizeof nonneg / sizeof nonneg[0]; i++)
    if (!(nonneg[i] >= 0.0) || !isfinite(nonneg[i])) return MCP_ERR_CONFIG;
  if (!(p->len_min < p->len_max) || !(p->ang_min < p->ang_max) || p->control_div < 1)
    return MCP_ERR_CONFIG;
  c->inv_m_body = 1.0 / p->m_body;
  c->inv_i_body = 1.0 / p->i_body;
  c->inv_m_foot = 1.0 / p->m_foot;
  c->j_len = p->rotor_inertia * p->ratio_len * p->ratio_len;
  c->j_ang = p->rotor_inertia * p->ratio_ang * p->ratio_ang;
  c->inv_j_len = 1.0 / c->j_len;
  c->inv_j_ang = 1.0 / c->j_ang;
  c->d_len = p->rotor_damping * p->ratio_len * p->ratio_len;
  c->d_ang = p->rotor_damping * p->ratio_ang * p->ratio_ang;
  c->u_max_len = p->torque_limit * p->ratio_len;
  c->u_max_ang = p->torque_limit * p->ratio_ang;
  return MCP_OK;
}

static double clampd(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

void b2d_clamp_u(const b2d_ctx *m, const double *u_in, double *u_out) {
  u_out[0] = clampd(u_in[0], -m->u_max_len, m->u_max_len);
  u_out[1] = clampd(u_in[1], -m->u_max_ang, m->u_max_ang);
  u_out[2] = clampd(u_in[2], -m->u_max_len, m->u_max_len);
  u_out[3] = clampd(u_in[3], -m->u_max_ang, m->u_max_ang);
}

static double wrap_pi(double a) {
  if (a > B2D_PI) a -= 2.0 * B2D_PI;
  else if (a <= -B2D_PI) a += 2.0 * B2D_PI;
  return a;
}

void b2d_leg_state(const double *y, int i, b2d_leg *g) {
  const double *q = y, *v = y + B2D_NQ;
  int f = B2D_F0X + 2 * i;
  double rx = q[f] - q[B2D_X], rz = q[f + 1] - q[B2D_Z];
  double drx = v[f] - v[B2D_X], drz = v[f + 1] - v[B2D_Z];
  double l2 = rx * rx + rz * rz, l = sqrt(l2);
  g->rx = rx;
  g->rz = rz;
  g->l = l;
  g->dl = (rx * drx + rz * drz) / l;
  g->phi = wrap_pi(atan2(rx, -rz) - q[B2D_TH]);
  g->dphi = (rx * drz - rz * drx) / l2 - v[B2D_TH];
}

/* Hard stop on a motor coordinate: a one-sided spring beyond [lo, hi] with
 * its damper faded in over `fade`, the total capped. */
static inline double hard_stop(double x, double dx, double lo, double hi,
                               double kp, double kd, double cap, double fade) {
  if (x > hi) {
    double pen = x - hi, f = kp * pen + kd * dx * (pen < fade ? pen / fade : 1.0);
    return -clampd(f, 0.0, cap);
  }
  if (x < lo) {
    double pen = lo - x, f = kp * pen - kd * dx * (pen < fade ? pen / fade : 1.0);
    return clampd(f, 0.0, cap);
  }
  return 0.0;
}

/* atan(t) for |t| <= 0.02 to full double precision (the next series term
 * is below 1e-20 t). */
static double atan_small(double t) {
  double t2 = t * t;
  return t * (1.0 - t2 * (1.0 / 3 - t2 * (1.0 / 5 - t2 * (1.0 / 7 - t2 * (1.0 / 9)))));
}

void b2d_leg_ref(const double *y, b2d_ref *ref) {
  for (int i = 0; i < 2; i++) {
    double rx = y[B2D_F0X + 2 * i] - y[B2D_X], rz = y[B2D_F0Z + 2 * i] - y[B2D_Z];
    double l = sqrt(rx * rx + rz * rz);
    ref->a[i] = atan2(rx, -rz);
    ref->ux[i] = rx / l;
    ref->uz[i] = rz / l;
    ref->grip[i] = y[B2D_F0X + 2 * i];
  }
  ref->gripped = 0;
}

/* Normal force of the ground on a foot at depth `depth` closing at `rate`. */
static double normal_force(const b2d_params *p, double depth, double rate) {
  return p->k_ground * depth + p->b_ground * rate * depth / (depth + 1e-3);
}

void b2d_grip_update(const b2d_ctx *m, b2d_state *s, const double *before) {
  const b2d_params *p = &m->prm;
  for (int i = 0; i < 2; i++) {
    int f = B2D_F0X + 2 * i;
    double x = s->y[f], depth, nx, nz, fn = 0.0;
    if (b2d_terrain_contact(m->terrain, x, s->y[f + 1], &depth, &nx, &nz) && nz == 1.0)
      fn = normal_force(p, depth, -s->y[B2D_V(f + 1)]);
    if (!(fn > 0.0) || !(p->k_grip > 0.0)) {
      s->grip[i] = x;
      continue;
    }
    /* A foot that was above the top at the step's start grips where it
     * crossed the surface, not where the step ended (keeps the grip point
     * independent of the step size). */
    double z0 = before[i * 2 + 1], z1 = s->y[f + 1], top = z1 + depth;
    if (s->grip[i] == before[i * 2] && z0 > top && z0 > z1)
      s->grip[i] = before[i * 2] + (x - before[i * 2]) * (z0 - top) / (z0 - z1);
    double lim = p->mu * fn / p->k_grip, e = x - s->grip[i];
    if (e > lim) s->grip[i] = x - lim;
    else if (e < -lim) s->grip[i] = x + lim;
  }
}

void b2d_deriv_ref(const b2d_ctx *m, const double *y, const b2d_ref *ref,
                   const double *u, double fx, double *dy) {
  const b2d_params *p = &m->prm;
  const double *q = y, *v = y + B2D_NQ;
  double *dq = dy, *dv = dy + B2D_NQ;
  memcpy(dq, v, sizeof(double) * B2D_NQ);
  double fbx = fx, fbz = -p->m_body * p->gravity, tb = 0.0;
  double th = q[B2D_TH], w = v[B2D_TH];
  for (int i = 0; i < 2; i++) {
    int f = B2D_F0X + 2 * i, le = B2D_LE0 + 2 * i, pe = le + 1;
    double rx = q[f] - q[B2D_X], rz = q[f + 1] - q[B2D_Z];
    double drx = v[f] - v[B2D_X], drz = v[f + 1] - v[B2D_Z];
    double l2 = rx * rx + rz * rz, l = sqrt(l2), il = 1.0 / l;
    double ux = rx * il, uz = rz * il;
    /* The leg's absolute angle relative to the reference direction (the
     * same for all four RK4 stages), so one atan2 serves a whole step. */
    double cr = ref->ux[i] * uz - ref->uz[i] * ux, dt_ = ref->ux[i] * ux + ref->uz[i] * uz;
    double t = cr / dt_;
    double a = ref->a[i] + ((t < 0.02 && t > -0.02 && dt_ > 0) ? atan_small(t) : atan2(cr, dt_));
    double phi = a - th;
    if (phi > B2D_PI) phi -= 2.0 * B2D_PI;
    else if (phi <= -B2D_PI) phi += 2.0 * B2D_PI;
    double dl = (rx * drx + rz * drz) * il;
    double dphi = (rx * drz - rz * drx) * il * il - w;
    double fl = p->k_len * (q[le] - l) + p->b_len * (v[le] - dl);
    double tau = p->k_ang * (q[pe] - phi) + p->b_ang * (v[pe] - dphi);
    /* The angle spring's torque reaches the foot as tau / l across the leg
     * (direction (-uz, ux)); the body feels the opposite force and -tau. */
    double tl = tau * (l > 0.05 ? il : 20.0);
    double ffx = fl * ux - tl * uz, ffz = fl * uz + tl * ux;
    fbx -= ffx;
    fbz -= ffz;
    tb -= tau;
    double depth, nx, nz;
    if (b2d_terrain_contact(m->terrain, q[f], q[f + 1], &depth, &nx, &nz)) {
      double vfx = v[f], vfz = v[f + 1];
      double rate = -(vfx * nx + vfz * nz);
      double fn = normal_force(p, depth, rate);
      if (fn > 0.0) {
        /* Smoothed Coulomb: viscous up to the friction cone, plus on a
         * platform top a spring to the grip point (stiction). */
        double vt = vfx * nz - vfz * nx, lim = p->mu * fn, ft = p->slip_damping * vt;
        if (ref->gripped && nz == 1.0) ft += p->k_grip * (q[f] - ref->grip[i]);
        ft = -clampd(ft, -lim, lim);
        ffx += fn * nx + ft * nz;
        ffz += fn * nz - ft * nx;
      }
    }
    dv[f] = ffx * m->inv_m_foot;
    dv[f + 1] = ffz * m->inv_m_foot - p->gravity;
    double sl = hard_stop(q[le], v[le], p->len_min, p->len_max, p->len_stop_kp,
                          p->len_stop_kd, p->len_stop_cap, p->stop_fade);
    double sa = hard_stop(q[pe], v[pe], p->ang_min, p->ang_max, p->ang_stop_kp,
                          p->ang_stop_kd, p->ang_stop_cap, p->stop_fade);
    dv[le] = (u[2 * i] - m->d_len * v[le] - fl + sl) * m->inv_j_len;
    dv[pe] = (u[2 * i + 1] - m->d_ang * v[pe] - tau + sa) * m->inv_j_ang;
  }
  dv[B2D_X] = fbx * m->inv_m_body;
  dv[B2D_Z] = fbz * m->inv_m_body;
  dv[B2D_TH] = tb * m->inv_i_body;
}

void b2d_deriv(const b2d_ctx *m, const double *y, const double *u, double fx,
               double *dy) {
  b2d_ref ref;
  b2d_leg_ref(y, &ref);
  b2d_deriv_ref(m, y, &ref, u, fx, dy);
}

void b2d_rk4(const b2d_ctx *m, double *y, const double *u, double fx) {
  b2d_ref ref;
  b2d_leg_ref(y, &ref);
  b2d_rk4_ref(m, y, &ref, u, fx);
}

void b2d_rk4_ref(const b2d_ctx *m, double *y, const b2d_ref *r, const double *u,
                 double fx) {
  double h = m->prm.dt, k1[B2D_NY], k2[B2D_NY], k3[B2D_NY], k4[B2D_NY], t[B2D_NY];
  b2d_deriv_ref(m, y, r, u, fx, k1);
  for (int j = 0; j < B2D_NY; j++) t[j] = y[j] + 0.5 * h * k1[j];
  b2d_deriv_ref(m, t, r, u, fx, k2);
  for (int j = 0; j < B2D_NY; j++) t[j] = y[j] + 0.5 * h * k2[j];
  b2d_deriv_ref(m, t, r, u, fx, k3);
  for (int j = 0; j < B2D_NY; j++) t[j] = y[j] + h * k3[j];
  b2d_deriv_ref(m, t, r, u, fx, k4);
  for (int j = 0; j < B2D_NY; j++)
    y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
}

static double stop_energy(double x, double lo, double hi, double kp) {
  double pen = x > hi ? x - hi : (x < lo ? lo - x : 0.0);
  return 0.5 * kp * pen * pen;
}

double b2d_energy(const b2d_ctx *m, const double *y) {
  const b2d_params *p = &m->prm;
  const double *q = y, *v = y + B2D_NQ;
  double e = 0.5 * p->m_body * (v[B2D_X] * v[B2D_X] + v[B2D_Z] * v[B2D_Z]) +
             0.5 * p->i_body * v[B2D_TH] * v[B2D_TH] + p->m_body * p->gravity * q[B2D_Z];
  for (int i = 0; i < 2; i++) {
    int f = B2D_F0X + 2 * i, le = B2D_LE0 + 2 * i, pe = le + 1;
    b2d_leg g;
    b2d_leg_state(y, i, &g);
    e += 0.5 * p->m_foot * (v[f] * v[f] + v[f + 1] * v[f + 1]) +
         p->m_foot * p->gravity * q[f + 1];
    e += 0.5 * m->j_len * v[le] * v[le] + 0.5 * m->j_ang * v[pe] * v[pe];
    e += 0.5 * p->k_len * (q[le] - g.l) * (q[le] - g.l) +
         0.5 * p->k_ang * (q[pe] - g.phi) * (q[pe] - g.phi);
    e += stop_energy(q[le], p->len_min, p->len_max, p->len_stop_kp) +
         stop_energy(q[pe], p->ang_min, p->ang_max, p->ang_stop_kp);
    double depth, nx, nz;
    if (b2d_terrain_contact(m->terrain, q[f], q[f + 1], &depth, &nx, &nz))
      e += 0.5 * p->k_ground * depth * depth;
  }
  return e;
}
