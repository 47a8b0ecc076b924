/* The planar biped's blind-walking controller and its action table: each
 * action is a gait (speed, step rate, swing height, push, foot offset), and
 * the controller turns the held gait into motor commands every control step.
 * The planner only ever picks a row of the table, so the behaviours a plan
 * can use are defined here and nowhere else. */
#include "biped2d/control.h"

#include <math.h>

#include "biped2d/model.h"

/* The action table: the only place the six behaviours are defined.
 *                    speed  rate  height  push  offset */
static const b2d_gait actions[B2D_NACTIONS] = {
    [B2D_WALK] = {1.0, 1.6, 0.12, 0.0, 0.0},
    [B2D_SHORT] = {1.0, 1.6, 0.12, 0.0, -0.10},
    [B2D_LONG] = {1.0, 1.2, 0.12, 0.0, 0.0},
    [B2D_JUMP] = {1.0, 1.2, 0.20, 280.0, 0.0},
    [B2D_HIGH] = {1.0, 1.6, 0.25, 0.0, 0.0},
    [B2D_SLOW] = {0.5, 1.4, 0.12, 0.0, 0.0},
};
static const char *const action_names[B2D_NACTIONS] = {"walk", "short", "long",
                                                       "jump", "high", "slow"};

const b2d_gait *b2d_action_gait(int a) {
  return (a >= 0 && a < B2D_NACTIONS) ? &actions[a] : NULL;
}

const char *b2d_action_name(int a) {
  return (a >= 0 && a < B2D_NACTIONS) ? action_names[a] : NULL;
}

const char *const *b2d_action_names(void) { return action_names; }

/* Controller constants (not actions: these hold for every gait). */
enum { N_LEGS = 2 };
static const double stance_len = 0.80;                  /* stance leg equilibrium length */
static const double swing_len = 0.84;                   /* swing foot depth at touchdown */
static const double ground_depth = 0.76;                /* nominal ground below the hip */
static const double kp_len = 4000.0, kd_len = 50.0;     /* leg length PD */
static const double kp_ang = 600.0, kd_ang = 20.0;      /* angle hold PD */
static const double kp_swing = 1500.0, kd_swing = 40.0; /* swing angle PD */
static const double reach_at = 0.7;                     /* swing fraction at the foothold */
static const double kp_pitch = 2000.0, kd_pitch = 100.0;
static const double k_raibert = 0.15;                   /* foothold shift per m/s of error */
static const double max_reach = 0.4;                    /* foothold limit ahead/behind */
static const double speed_push = 1000.0;                /* N of push per m/s too slow */
static const double max_push = 600.0;                   /* N (the motor limit binds first) */
static const double filt_tau = 0.05;                    /* s, speed filter */
static const double touch_lo = 0.005, touch_hi = 0.015; /* m deflection */

static double clampd(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

static double dsmooth01(double s) {
  return (s <= 0.0 || s >= 1.0) ? 0.0 : 6.0 * s * (1.0 - s);
}

static double smooth01(double s) {
  s = clampd(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

/* Leg geometry reusing the step's reference angles (no atan2). */
static void leg_from_ref(const double *y, const b2d_ref *ref, int i, b2d_leg *g) {
  int f = B2D_F0X + 2 * i;
  double rx = y[f] - y[B2D_X], rz = y[f + 1] - y[B2D_Z];
  double drx = y[B2D_V(f)] - y[B2D_V(B2D_X)], drz = y[B2D_V(f + 1)] - y[B2D_V(B2D_Z)];
  double l2 = rx * rx + rz * rz, l = sqrt(l2);
  g->rx = rx;
  g->rz = rz;
  g->l = l;
  g->dl = (rx * drx + rz * drz) / l;
  g->phi = ref->a[i] - y[B2D_TH];
  if (g->phi > B2D_PI) g->phi -= 2.0 * B2D_PI;
  else if (g->phi <= -B2D_PI) g->phi += 2.0 * B2D_PI;
  g->dphi = (rx * drz - rz * drx) / l2 - y[B2D_V(B2D_TH)];
}

void b2d_control(const b2d_ctx *c, b2d_state *s, const b2d_gait *g,
                 const b2d_ref *ref) {
  const b2d_params *p = &c->prm;
  double dtc = p->dt * p->control_div;
  s->phase += g->step_rate * dtc;
  s->phase -= floor(s->phase);
  double vx = s->y[B2D_V(B2D_X)], th = s->y[B2D_TH], w = s->y[B2D_V(B2D_TH)];
  s->vx_filt += (vx - s->vx_filt) * fmin(1.0, dtc / filt_tau);
  double t_stance = 0.5 / g->step_rate;

  b2d_leg leg[N_LEGS];
  double tau[N_LEGS], load[N_LEGS];
  for (int i = 0; i < N_LEGS; i++) {
    int le = B2D_LE0 + 2 * i, pe = le + 1;
    leg_from_ref(s->y, ref, i, &leg[i]);
    tau[i] = p->k_ang * (s->y[pe] - leg[i].phi) + p->b_ang * (s->y[B2D_V(pe)] - leg[i].dphi);
    /* Contact estimate from the length spring's deflection. */
    load[i] = smooth01((s->y[le] - leg[i].l - touch_lo) / (touch_hi - touch_lo));
  }

  double weight = p->m_body * p->gravity;
  double u[4], support[N_LEGS], pd[N_LEGS];
  for (int i = 0; i < N_LEGS; i++) {
    int le = B2D_LE0 + 2 * i, pe = le + 1;
    double ph = s->phase + 0.5 * i;
    ph -= floor(ph);
    const b2d_leg *L = &leg[i];
    if (ph < 0.5) {
      double sp = ph / 0.5;
      /* Weight support plus a late-stance push (the jump) that also makes up
       * for being too slow. */
      double push = g->push + speed_push * (g->speed - s->vx_filt);
      push = clampd(push, 0.0, max_push) * sin(B2D_PI * clampd(2.0 * sp - 1.0, 0.0, 1.0));
      u[2 * i] = load[i] * (weight + push) + kp_len * (stance_len - s->y[le]) -
                 kd_len * s->y[B2D_V(le)];
      /* Until the foot is loaded the leg holds its angle. */
      pd[i] = kp_ang * (L->phi - s->y[pe]) - kd_ang * s->y[B2D_V(pe)];
      support[i] = load[i];
      s->lift_x[i] = L->rx;
    } else {
      double ss = (ph - 0.5) / 0.5, dss = 2.0 * g->step_rate;
      double xtd = s->vx_filt * t_stance * 0.5 +
                   k_raibert * clampd(s->vx_filt - g->speed, -0.5, 0.5) + g->step_offset;
      xtd = clampd(xtd, -max_reach, max_reach);
      /* The foot target relative to the hip, and its rate (tracked with
       * velocity feed-forward so the foot lands where it is aimed). */
      double sx = ss / reach_at, sw = fmin(ss / 0.8, 1.0), sd = (ss - 0.5) / 0.5;
      double xt = s->lift_x[i] + (xtd - s->lift_x[i]) * smooth01(sx);
      double dxt = (xtd - s->lift_x[i]) * dsmooth01(sx) * dss / reach_at;
      /* Lift to step_height above the nominal ground, then reach down past
       * it so the foot finds ground that is lower than expected. */
      double zt = ground_depth - g->step_height * sin(B2D_PI * sw) +
                  (swing_len - ground_depth) * smooth01(sd);
      double dzt = (ss < 0.8 ? -g->step_height * cos(B2D_PI * sw) * B2D_PI / 0.8 : 0.0) * dss +
                   (swing_len - ground_depth) * dsmooth01(sd) * dss / 0.5;
      double lt2 = xt * xt + zt * zt, lt = sqrt(lt2);
      double phit = atan2(xt, zt) - th, dphit = (zt * dxt - xt * dzt) / lt2 - w;
      double dlt = (xt * dxt + zt * dzt) / lt;
      /* The motors' own damping acts on the target rate as feed-forward
       * and on the error as damping. */
      u[2 * i] = kp_len * (lt - s->y[le]) + kd_len * (dlt - s->y[B2D_V(le)]) +
                 c->d_len * dlt;
      pd[i] = kp_swing * (phit - s->y[pe]) + kd_swing * (dphit - s->y[B2D_V(pe)]) +
              c->d_ang * dphit;
      /* A foot still loaded early in swing keeps helping with pitch, and
       * one that has landed early (late in swing, loaded) already stands:
       * it complies and helps with pitch instead of being driven on to its
       * target, which would drag it along the ground or, where it grips,
       * twist the body. */
      double landed = load[i] * smooth01((ss - 0.7) / 0.1);
      pd[i] += landed * (kp_ang * (L->phi - s->y[pe]) - kd_ang * s->y[B2D_V(pe)] - pd[i]);
      support[i] = load[i] * (1.0 - smooth01(ss / 0.2));
    }
  }
  /* Pitch is held through the supporting legs, which also cancel the
   * reaction of the legs that are being positioned. */
  double need = kp_pitch * th + kd_pitch * w, total = support[0] + support[1];
  for (int i = 0; i < N_LEGS; i++) need -= (1.0 - support[i]) * tau[i];
  for (int i = 0; i < N_LEGS; i++) {
    double share = total > 0.05 ? support[i] / total : 0.0;
    /* The motor's own damping is made up for, so torque reaches the leg. */
    u[2 * i + 1] = support[i] * (share * need + c->d_ang * s->y[B2D_V(B2D_PE0 + 2 * i)]) +
                   (1.0 - support[i]) * pd[i];
  }
  b2d_clamp_u(c, u, s->u);
}
