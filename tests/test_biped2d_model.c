/* The biped's equations of motion, integrator and ground contact. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "biped2d/model.h"
#include "mcplan/biped2d.h"
#include "support/world.h"

static b2d_terrain terrain;

static void flat_at(double h) {
  tworld_ground(&terrain, 1, (b2d_platform[]){{-50.0, 50.0, h}});
}

static void ctx_with(b2d_ctx *c, const b2d_params *p) {
  mcp_domain d;
  assert_int_equal(b2d_domain_init(&d, c, &terrain, p), MCP_OK);
}

/* A standing biped: body at height z, both legs vertical with their
 * equilibrium coordinates where the legs are (no spring load). */
static void standing(b2d_state *s, double x, double z, double leg) {
  memset(s, 0, sizeof *s);
  s->y[B2D_X] = x;
  s->y[B2D_Z] = z;
  for (int i = 0; i < 2; i++) {
    s->y[B2D_F0X + 2 * i] = x;
    s->y[B2D_F0Z + 2 * i] = z - leg;
    s->y[B2D_LE0 + 2 * i] = leg;
  }
}

/* Motors holding l_eq = 0.8 and phi_eq = 0, with the body's weight fed
 * forward so the held length is exact at rest. */
static void hold(const b2d_ctx *c, const double *y, double *u) {
  double raw[4];
  for (int i = 0; i < 2; i++) {
    int le = B2D_LE0 + 2 * i, pe = le + 1;
    raw[2 * i] = 0.5 * c->prm.m_body * c->prm.gravity + 4000.0 * (0.8 - y[le]) -
                 100.0 * y[B2D_V(le)];
    raw[2 * i + 1] = 400.0 * (0.0 - y[pe]) - 20.0 * y[B2D_V(pe)];
  }
  b2d_clamp_u(c, raw, u);
}

/* Largest |E - E0| over `seconds` of the conservative model (every
 * damper, friction and the motors off) from `s`, at step dt. */
static double energy_drift(b2d_state s, double dt, double seconds) {
  b2d_params p;
  b2d_params_default(&p);
  p.b_len = p.b_ang = p.rotor_damping = p.b_ground = p.mu = 0.0;
  p.len_stop_kd = p.ang_stop_kd = 0.0;
  p.dt = dt;
  b2d_ctx c;
  ctx_with(&c, &p);
  const double u[4] = {0, 0, 0, 0};
  double e0 = b2d_energy(&c, s.y), worst = 0.0;
  long n = (long)(seconds / p.dt + 0.5);
  for (long k = 0; k < n; k++) {
    b2d_rk4(&c, s.y, u, 0.0);
    double e = b2d_energy(&c, s.y);
    if (fabs(e - e0) > worst) worst = fabs(e - e0);
  }
  return worst;
}

/* The conservative model keeps its energy. In flight, tumbling with the
 * leg springs and motor inertias exchanging energy: within 0.01 J over
 * 10 s at the working step. Dropped onto the ground, the legs folding onto
 * their hard stops and bouncing there (~150 J exchanged with gravity each
 * bounce; the contact and stop onsets are kinks RK4 cannot resolve to
 * fourth order): within 4 J over 10 s at the working step and 0.5 J at a
 * quarter of it. */
static void test_energy_conserved(void **st) {
  (void)st;
  b2d_params p;
  b2d_params_default(&p);
  b2d_state s;
  flat_at(-1000.0);
  standing(&s, 0.0, 0.81, 0.8);
  s.y[B2D_V(B2D_TH)] = 0.3;
  double flight = energy_drift(s, p.dt, 10.0);
  flat_at(0.0);
  standing(&s, 0.0, 0.81, 0.8);
  double drop = energy_drift(s, p.dt, 10.0), drop4 = energy_drift(s, p.dt / 4, 10.0);
  printf("energy drift over 10 s: flight %.3g J, drop %.3g J (%.3g J at dt/4)\n", flight,
         drop, drop4);
  assert_true(flight < 0.01);
  assert_true(drop < 4.0);
  assert_true(drop4 < 0.5);
}

/* On a smooth case (flight: no contact, no hard stops) the global error
 * of RK4 falls by ~16 each time the step halves (from 0.625 ms). */
static void test_rk4_fourth_order(void **st) {
  (void)st;
  flat_at(-100.0);
  b2d_params p;
  b2d_params_default(&p);
  b2d_state s0;
  standing(&s0, 0.0, 1.0, 0.75);
  s0.y[B2D_LE0] = 0.8;
  s0.y[B2D_PE1] = 0.2;
  s0.y[B2D_V(B2D_TH)] = 1.0;
  s0.y[B2D_V(B2D_X)] = 1.0;
  const double u[4] = {100.0, 5.0, -50.0, -3.0};
  double ref[B2D_NY], err[3];
  const double T = 0.2;
  for (int level = -1; level < 3; level++) {
    double h = level < 0 ? 0.625e-3 / 64 : 0.625e-3 / (1 << level);
    p.dt = h;
    b2d_ctx c;
    ctx_with(&c, &p);
    b2d_state s = s0;
    long n = (long)(T / h + 0.5);
    for (long k = 0; k < n; k++) b2d_rk4(&c, s.y, u, 0.0);
    if (level < 0) {
      memcpy(ref, s.y, sizeof ref);
      continue;
    }
    double e = 0.0;
    for (int j = 0; j < B2D_NY; j++) e = fmax(e, fabs(s.y[j] - ref[j]));
    err[level] = e;
  }
  printf("rk4 errors %.3g %.3g %.3g, ratios %.1f %.1f\n", err[0], err[1], err[2],
         err[0] / err[1], err[1] / err[2]);
  /* Observed order log2(ratio) between 3.7 and 4.5 (4.36 and 4.19 here:
   * the stiff leg modes still add a little h^5). */
  for (int k = 0; k < 2; k++) {
    double order = log2(err[k] / err[k + 1]);
    assert_true(order > 3.7 && order < 4.5);
  }
}

/* Dropped on flat ground with the motors holding l_eq = 0.8, it comes to
 * rest with each leg spring compressed by half the body's weight and the
 * feet sunk by the load over the ground stiffness. */
static void test_drop_comes_to_rest(void **st) {
  (void)st;
  flat_at(0.0);
  b2d_ctx c;
  ctx_with(&c, NULL);
  b2d_state s;
  standing(&s, 0.0, 0.88, 0.8);
  long n = (long)(5.0 / c.prm.dt + 0.5);
  for (long k = 0; k < n; k++) {
    double u[4];
    hold(&c, s.y, u);
    b2d_rk4(&c, s.y, u, 0.0);
  }
  const b2d_params *p = &c.prm;
  double leg_load = 0.5 * p->m_body * p->gravity;
  double expect = 0.8 - leg_load / p->k_len - (leg_load + p->m_foot * p->gravity) / p->k_ground;
  printf("rest height %.6f, expected %.6f\n", s.y[B2D_Z], expect);
  assert_true(fabs(s.y[B2D_Z] - expect) < 1e-5);
  for (int j = 0; j < B2D_NQ; j++) assert_true(fabs(s.y[B2D_V(j)]) < 1e-4);
}

/* Over a bottomless gap the ground pushes nowhere: the biped falls
 * through, while the same drop beside the gap stands. */
static void test_gap_falls_through(void **st) {
  (void)st;
  tworld_ground(&terrain, 2, (b2d_platform[]){{-5.0, 1.0, 0.0}, {1.2, 5.0, 0.0}});
  b2d_ctx c;
  ctx_with(&c, NULL);
  const double xs[2] = {1.1, 0.9};
  for (int t = 0; t < 2; t++) {
    b2d_state s;
    standing(&s, xs[t], 0.85, 0.8);
    long n = (long)(0.6 / c.prm.dt + 0.5);
    for (long k = 0; k < n; k++) {
      double u[4];
      hold(&c, s.y, u);
      b2d_rk4(&c, s.y, u, 0.0);
    }
    if (t == 0) assert_true(s.y[B2D_F0Z] < -1.0 && s.y[B2D_Z] < -0.3);
    else {
      /* Beside the gap it stands at the rest height of
       * test_drop_comes_to_rest: held leg length less the spring's and the
       * ground's compression under the load (still settling after 0.6 s: 0.24 mm below it). */
      const b2d_params *p = &c.prm;
      double leg_load = 0.5 * p->m_body * p->gravity;
      double rest = 0.8 - leg_load / p->k_len -
                    (leg_load + p->m_foot * p->gravity) / p->k_ground;
      printf("beside the gap: height %.6f after 0.6 s, rest height %.6f\n", s.y[B2D_Z], rest);
      assert_true(fabs(s.y[B2D_Z] - rest) < 1e-3);
    }
  }
}

/* A foot driven into a platform's side face is pushed back out of it: the
 * ground pushes along -x there, the foot never gets more than a few mm in,
 * and it ends outside. */
static void test_side_face_pushes_out(void **st) {
  (void)st;
  tworld_ground(&terrain, 2, (b2d_platform[]){{-5.0, 1.0, 0.0}, {1.0, 5.0, 0.1}});
  double d, nx, nz;
  assert_int_equal(b2d_terrain_contact(&terrain, 1.003, 0.05, &d, &nx, &nz), 1);
  assert_true(fabs(d - 0.003) < 1e-12 && nx == -1.0 && nz == 0.0);
  b2d_ctx c;
  ctx_with(&c, NULL);
  b2d_state s;
  standing(&s, 0.6, 0.82, 0.8);
  /* Leg 0 reaches forward with its foot just inside the face, moving into
   * it at 1 m/s; its motors hold the leg where it is. */
  s.y[B2D_F0X] = 1.002;
  s.y[B2D_F0Z] = 0.05;
  s.y[B2D_F1Z] = 0.0;
  s.y[B2D_V(B2D_F0X)] = 1.0;
  b2d_leg g;
  b2d_leg_state(s.y, 0, &g);
  s.y[B2D_LE0] = g.l;
  s.y[B2D_PE0] = g.phi;
  double deepest = 0.0;
  long n = (long)(0.05 / c.prm.dt + 0.5);
  for (long k = 0; k < n; k++) {
    double raw[4] = {4000.0 * (g.l - s.y[B2D_LE0]), 400.0 * (g.phi - s.y[B2D_PE0]),
                     0.5 * c.prm.m_body * c.prm.gravity, 0.0};
    double u[4];
    b2d_clamp_u(&c, raw, u);
    b2d_rk4(&c, s.y, u, 0.0);
    deepest = fmax(deepest, s.y[B2D_F0X] - 1.0);
  }
  printf("side face: deepest %.4f m, final x %.4f\n", deepest, s.y[B2D_F0X]);
  assert_true(deepest < 0.01);
  assert_true(s.y[B2D_F0X] < 1.0005);
}

/* Largest body position and pitch difference over 3 s of walking on flat
 * ground between the step of `p` and a step 8x finer (controller at the
 * same rate in both, so only integration differs). */
static void finer_step_diff(b2d_params p, double *dpos, double *dpitch) {
  b2d_terrain_generate(&terrain, B2D_TERRAIN_FLAT, 1, 0);
  b2d_ctx c1, c8;
  ctx_with(&c1, &p);
  p.dt /= 8;
  p.control_div *= 8;
  ctx_with(&c8, &p);
  b2d_state a, b;
  b2d_state_start(&a, &terrain);
  b2d_state_start(&b, &terrain);
  const b2d_gait *walk = b2d_action_gait(B2D_WALK);
  *dpos = *dpitch = 0.0;
  for (int k = 0; k < 30; k++) {
    b2d_run(&c1, &a, walk, 80, 0.0);
    b2d_run(&c8, &b, walk, 640, 0.0);
    *dpos = fmax(*dpos, fmax(fabs(a.y[B2D_X] - b.y[B2D_X]), fabs(a.y[B2D_Z] - b.y[B2D_Z])));
    *dpitch = fmax(*dpitch, fabs(a.y[B2D_TH] - b.y[B2D_TH]));
  }
  assert_false(a.fallen || b.fallen);
}

/* 3 s of walking at the working step (1.25 ms) against a step 8x finer:
 * body position within 2 mm and pitch within 5 mrad throughout (0.2 mm and
 * 0.8 mrad measured). The prototype's ground (1e6 N/m at 1.5x critical
 * damping, friction ramp 1e4 N s/m) at the same step is why the defaults
 * differ: its foot-ground modes are beyond RK4's stability at 1.25 ms (the
 * friction ramp alone is 31x over), so it chatters and strays over 2 cm
 * and 0.05 rad from its own fine-step run. */
static void test_walking_vs_finer_step(void **st) {
  (void)st;
  b2d_params p;
  b2d_params_default(&p);
  double dpos, dpitch;
  finer_step_diff(p, &dpos, &dpitch);
  printf("1.25 ms vs 8x finer over 3 s: position %.5f m, pitch %.5f rad\n", dpos, dpitch);
  assert_true(dpos < 0.002 && dpitch < 0.005);
  p.k_ground = 1e6;
  p.b_ground = 1.5 * 2.0 * sqrt(1e6 * p.m_foot);
  p.slip_damping = 1e4;
  finer_step_diff(p, &dpos, &dpitch);
  printf("prototype ground, same comparison: position %.4f m, pitch %.4f rad\n", dpos, dpitch);
  assert_true(dpos > 0.02 && dpitch > 0.05);
}

/* Leg angles measured from the step's reference direction (a series for
 * small turns, atan2 for large ones) give the same derivative as fresh
 * atan2 angles, to rounding. */
static void test_reference_angles_exact(void **st) {
  (void)st;
  b2d_terrain_generate(&terrain, B2D_TERRAIN_FLAT, 1, 0);
  b2d_ctx c;
  ctx_with(&c, NULL);
  b2d_state s;
  b2d_state_start(&s, &terrain);
  const double u[4] = {300.0, -20.0, 50.0, 10.0};
  const double turns[3] = {1e-3, 0.015, 0.2};
  for (int k = 0; k < 3; k++) {
    b2d_ref ref;
    b2d_leg_ref(s.y, &ref);
    b2d_state t = s;
    /* Swing both feet about the hip by the turn, as within a step. */
    for (int i = 0; i < 2; i++) {
      int f = B2D_F0X + 2 * i;
      double rx = t.y[f] - t.y[B2D_X], rz = t.y[f + 1] - t.y[B2D_Z];
      double cs = cos(turns[k]), sn = sin(turns[k]);
      t.y[f] = t.y[B2D_X] + cs * rx - sn * rz;
      t.y[f + 1] = t.y[B2D_Z] + sn * rx + cs * rz;
    }
    double a[B2D_NY], b[B2D_NY];
    b2d_deriv_ref(&c, t.y, &ref, u, 0.0, a);
    b2d_deriv(&c, t.y, u, 0.0, b);
    for (int j = 0; j < B2D_NY; j++) assert_true(fabs(a[j] - b[j]) <= 1e-9 * (1.0 + fabs(b[j])));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_energy_conserved),
      cmocka_unit_test(test_rk4_fourth_order),
      cmocka_unit_test(test_drop_comes_to_rest),
      cmocka_unit_test(test_gap_falls_through),
      cmocka_unit_test(test_side_face_pushes_out),
      cmocka_unit_test(test_walking_vs_finer_step),
      cmocka_unit_test(test_reference_angles_exact),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
