/* The planar biped as an mcp_domain: its advance (the model stepped under an
 * action's gait for a given time, with the reward features summed on the
 * way), when a state is terminal (fallen, legs split, a foot sunk in a gap)
 * and the checks a state from outside must pass. Planners reach the biped
 * only through this table, never through its headers. */
#include <math.h>
#include <string.h>

#include "biped2d/control.h"
#include "biped2d/model.h"
#include "mcplan/biped2d.h"

/* Terminal limits: beyond these the controller cannot keep stepping. */
static const double min_height = 0.5;                     /* body above the ground, m */
static const double max_pitch = 1.0;                      /* rad */
static const double cos_max_split = -0.80901699437494742; /* cos(0.8 pi):
                                                 legs split wider than 144 deg */
static const double max_foot_sink = 0.12;                 /* foot below the ground (in a gap), m */
static const double edge_margin = 0.05;                   /* m: footholds nearer a gap are risky */

/* Ground height the body and feet are judged against: the platform under
 * x, or over a gap the lower of the two platforms around it. */
static double ground_ref(const b2d_terrain *t, double x) {
  double h = b2d_terrain_height(t, x);
  if (!isnan(h)) return h;
  double a = b2d_terrain_height(t, x - 0.25), b = b2d_terrain_height(t, x + 0.25);
  if (isnan(a)) return isnan(b) ? t->p[t->n - 1].h : b;
  return isnan(b) ? a : fmin(a, b);
}

int b2d_terminal(const b2d_ctx *c, const b2d_state *s) {
  if (s->fallen) return 1;
  const double *y = s->y;
  if (fabs(y[B2D_TH]) > max_pitch) return 1;
  if (y[B2D_Z] - ground_ref(c->terrain, y[B2D_X]) < min_height) return 1;
  double rx[2], rz[2];
  for (int i = 0; i < 2; i++) {
    int f = B2D_F0X + 2 * i;
    rx[i] = y[f] - y[B2D_X];
    rz[i] = y[f + 1] - y[B2D_Z];
    if (y[f + 1] < ground_ref(c->terrain, y[f]) - max_foot_sink) return 1;
  }
  /* The angle between the legs from their dot product (no atan2). */
  double dot = rx[0] * rx[1] + rz[0] * rz[1];
  double n2 = (rx[0] * rx[0] + rz[0] * rz[0]) * (rx[1] * rx[1] + rz[1] * rz[1]);
  return dot < cos_max_split * sqrt(n2);
}

/* The simulation loop shared by advance and b2d_run. */
static long run(const b2d_ctx *c, b2d_state *s, const b2d_gait *g, long steps,
                double fx, mcp_features *acc) {
  const double dt = c->prm.dt;
  const int div = c->prm.control_div;
  double x0 = s->y[B2D_X], verr = 0.0, tilt = 0.0, risk = 0.0;
  long k = 0;
  while (k < steps && !s->fallen) {
    b2d_ref ref;
    b2d_leg_ref(s->y, &ref);
    ref.grip[0] = s->grip[0];
    ref.grip[1] = s->grip[1];
    ref.gripped = 1;
    if (s->steps % (uint64_t)div == 0) b2d_control(c, s, g, &ref);
    const double before[4] = {s->y[B2D_F0X], s->y[B2D_F0Z], s->y[B2D_F1X], s->y[B2D_F1Z]};
    b2d_rk4_ref(c, s->y, &ref, s->u, fx);
    b2d_grip_update(c, s, before);
    s->steps++;
    k++;
    double ev = s->y[B2D_V(B2D_X)] - c->goal_speed, th = s->y[B2D_TH];
    verr += ev * ev;
    tilt += th * th;
    /* Hazard: a foot on the ground within edge_margin of a gap's edge,
     * weighted by how near. Deterministic plans otherwise happily put a foot
     * on the very corner, where the smallest disturbance drops it in. */
    for (int i = 0; i < 2; i++) {
      double fxp = s->y[B2D_F0X + 2 * i], fzp = s->y[B2D_F0Z + 2 * i];
      double h = b2d_terrain_height(c->terrain, fxp);
      if (isnan(h) || fzp > h + 0.01) continue;
      double d = b2d_terrain_edge_distance(c->terrain, fxp);
      if (d < edge_margin) risk += 1.0 - d / edge_margin;
    }
    if (b2d_terminal(c, s)) s->fallen = 1;
  }
  if (acc) {
    acc->time += k * dt;
    acc->vel_err2 += verr * dt;
    acc->tilt2 += tilt * dt;
    acc->risk += risk * dt;
    acc->progress += s->y[B2D_X] - x0;
    if (s->fallen) acc->terminal = 1;
  }
  return k;
}

long b2d_run(const b2d_ctx *c, b2d_state *s, const b2d_gait *g, long steps,
             double fx) {
  return run(c, s, g, steps, fx, NULL);
}

static int state_ok(const b2d_ctx *c, const b2d_state *s) {
  for (int j = 0; j < B2D_NY; j++)
    if (!isfinite(s->y[j])) return 0;
  const double more[] = {s->phase, s->lift_x[0], s->lift_x[1], s->vx_filt,
                         s->u[0], s->u[1], s->u[2], s->u[3], s->grip[0], s->grip[1]};
  for (size_t j = 0; j < sizeof more / sizeof more[0]; j++)
    if (!isfinite(more[j])) return 0;
  if (!(s->phase >= 0.0 && s->phase < 1.0) || s->fallen > 1) return 0;
  if (fabs(s->u[0]) > c->u_max_len || fabs(s->u[2]) > c->u_max_len ||
      fabs(s->u[1]) > c->u_max_ang || fabs(s->u[3]) > c->u_max_ang)
    return 0;
  for (int i = 0; i < 2; i++) {
    double rx = s->y[B2D_F0X + 2 * i] - s->y[B2D_X];
    double rz = s->y[B2D_F0Z + 2 * i] - s->y[B2D_Z];
    if (rx * rx + rz * rz < 1e-4) return 0;
  }
  return 1;
}

int b2d_state_check(const b2d_ctx *c, const b2d_state *s) {
  if (!c || !s) return MCP_ERR_ARG;
  return state_ok(c, s) ? MCP_OK : MCP_ERR_STATE;
}

static int dom_advance(void *ctx, void *state, int action, double seconds,
                       mcp_features *acc) {
  const b2d_ctx *c = ctx;
  b2d_state *s = state;
  if (!c || !s || !acc) return MCP_ERR_ARG;
  if (action < 0 || action >= B2D_NACTIONS) return MCP_ERR_ACTION;
  if (!(seconds >= 0.0) || !isfinite(seconds)) return MCP_ERR_ARG;
  if (!state_ok(c, s)) return MCP_ERR_STATE;
  /* A whole number of steps: chunks that are multiples of dt add up
   * exactly. */
  long steps = (long)floor(seconds / c->prm.dt + 0.5);
  run(c, s, b2d_action_gait(action), steps, 0.0, acc);
  if (s->fallen) acc->terminal = 1;
  return MCP_OK;
}

static int dom_terminal(void *ctx, const void *state) {
  return b2d_terminal(ctx, state);
}

static void dom_perturb(void *ctx, void *state, const double *dv) {
  (void)ctx;
  b2d_state *s = state;
  if (!s || !dv) return;
  s->y[B2D_V(B2D_X)] += dv[0];
  s->y[B2D_V(B2D_Z)] += dv[1];
  s->y[B2D_V(B2D_TH)] += dv[2];
}

static void dom_observe(void *ctx, const void *state, mcp_obs *o) {
  const b2d_ctx *c = ctx;
  const b2d_state *s = state;
  memset(o, 0, sizeof *o);
  o->t = (double)s->steps * c->prm.dt;
  o->x = s->y[B2D_X];
  o->z = s->y[B2D_Z];
  o->pitch = s->y[B2D_TH];
  o->vx = s->y[B2D_V(B2D_X)];
  for (int i = 0; i < 2; i++) {
    double fx = s->y[B2D_F0X + 2 * i], fz = s->y[B2D_F0Z + 2 * i], d, nx, nz;
    o->foot[i][0] = fx;
    o->foot[i][2] = fz;
    o->contact[i] = b2d_terrain_contact(c->terrain, fx, fz, &d, &nx, &nz);
  }
  o->ground = ground_ref(c->terrain, s->y[B2D_X]);
}

static int dom_validate(void *ctx, const void *state) {
  if (!ctx || !state) return MCP_ERR_ARG;
  return state_ok(ctx, state) ? MCP_OK : MCP_ERR_STATE;
}

static int dom_action_params(void *ctx, int action, double *params, int max) {
  (void)ctx;
  const b2d_gait *g = b2d_action_gait(action);
  if (!g || !params || max < 0) return 0;
  const double v[5] = {g->speed, g->step_rate, g->step_height, g->push, g->step_offset};
  int n = max < 5 ? max : 5;
  for (int j = 0; j < n; j++) params[j] = v[j];
  return n;
}

int b2d_domain_init(mcp_domain *d, b2d_ctx *c, const b2d_terrain *t,
                    const b2d_params *prm) {
  if (!d || !c || !t || t->n < 1) return MCP_ERR_ARG;
  memset(c, 0, sizeof *c);
  if (prm) c->prm = *prm;
  else b2d_params_default(&c->prm);
  int err = b2d_model_init(c);
  if (err) return err;
  c->terrain = t;
  c->goal_speed = b2d_action_gait(B2D_WALK)->speed;
  *d = (mcp_domain){
      .name = "biped2d",
      .state_size = sizeof(b2d_state),
      .n_actions = B2D_NACTIONS,
      .action_names = b2d_action_names(),
      .default_action = B2D_WALK,
      .cycle = 0.3,
      .goal_speed = c->goal_speed,
      .n_noise = 3,
      .ctx = c,
      .advance = dom_advance,
      .terminal = dom_terminal,
      .perturb = dom_perturb,
      .observe = dom_observe,
      .validate = dom_validate,
      .action_params = dom_action_params,
  };
  return MCP_OK;
}

void b2d_state_start(b2d_state *s, const b2d_terrain *t) {
  b2d_params p;
  b2d_params_default(&p);
  memset(s, 0, sizeof *s);
  double g = t ? b2d_terrain_height(t, 0.0) : 0.0;
  if (isnan(g)) g = 0.0;
  const b2d_gait *walk = b2d_action_gait(B2D_WALK);
  double vx = walk->speed, half = 0.13, weight = p.m_body * p.gravity;
  double l = 0.80 - weight / p.k_len;
  double zb = g + sqrt(l * l - half * half);
  s->y[B2D_X] = 0.0;
  s->y[B2D_Z] = zb;
  s->y[B2D_V(B2D_X)] = vx;
  /* Leg 0 has just touched down ahead and carries the weight; leg 1 is
   * about to lift off behind. */
  const double fx[2] = {half, -half};
  const double fz[2] = {g - (weight + p.m_foot * p.gravity) / p.k_ground, g};
  for (int i = 0; i < 2; i++) {
    s->y[B2D_F0X + 2 * i] = fx[i];
    s->y[B2D_F0Z + 2 * i] = fz[i];
    b2d_leg leg;
    b2d_leg_state(s->y, i, &leg);
    s->y[B2D_LE0 + 2 * i] = leg.l + (i == 0 ? weight / p.k_len : 0.0);
    s->y[B2D_PE0 + 2 * i] = leg.phi;
    s->y[B2D_V(B2D_LE0 + 2 * i)] = leg.dl;
    s->y[B2D_V(B2D_PE0 + 2 * i)] = leg.dphi;
  }
  s->phase = 0.0;
  s->lift_x[0] = half;
  s->lift_x[1] = -half;
  s->grip[0] = fx[0];
  s->grip[1] = fx[1];
  s->vx_filt = vx;
}
