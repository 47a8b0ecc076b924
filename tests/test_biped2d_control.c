/* The blind-walking controller and its six actions. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/biped2d.h"
#include "support/world.h"

static b2d_terrain terrain;
static b2d_ctx ctx;
static mcp_domain dom;

static void use_terrain(int kind, uint64_t seed) {
  assert_int_equal(b2d_terrain_generate(&terrain, kind, seed, 0), MCP_OK);
  assert_int_equal(b2d_domain_init(&dom, &ctx, &terrain, NULL), MCP_OK);
}

/* Flat ground up to x = g, then a gap of width w (0: none), then ground
 * at height dh. */
static void use_edge(double g, double w, double dh) {
  tworld_ground(&terrain, 2, (b2d_platform[]){{-2.0, g, 0.0}, {g + w, 30.0, dh}});
  assert_int_equal(b2d_domain_init(&dom, &ctx, &terrain, NULL), MCP_OK);
}

static long steps_of(double seconds) { return (long)(seconds / ctx.prm.dt + 0.5); }

/* Seconds survived (up to `seconds`) holding action a from the start. */
static double hold_action(int a, double seconds) {
  b2d_state s;
  b2d_state_start(&s, &terrain);
  mcp_features f = {0};
  assert_int_equal(dom.advance(&ctx, &s, a, seconds, &f), MCP_OK);
  return f.time;
}

/* Walk, but run action a during decision cycles c0 .. c0+n-1; 1 if it is
 * still up after `seconds`. */
static int walk_with(int a, int c0, int n, double seconds) {
  b2d_state s;
  b2d_state_start(&s, &terrain);
  for (int cy = 0; cy * 0.3 < seconds; cy++) {
    mcp_features f = {0};
    dom.advance(&ctx, &s, (cy >= c0 && cy < c0 + n) ? a : B2D_WALK, 0.3, &f);
    if (f.terminal) return 0;
  }
  return 1;
}

/* Some timing of action a (starting at one of the first 14 cycles, held
 * one or two cycles) gets past the current terrain. */
static int some_timing_works(int a) {
  for (int c0 = 0; c0 < 14; c0++)
    for (int n = 1; n <= 2; n++)
      if (walk_with(a, c0, n, 6.0)) return 1;
  return 0;
}

/* On flat ground every action held for 30 s keeps the biped up. */
static void test_flat_every_action_30s(void **st) {
  (void)st;
  use_terrain(B2D_TERRAIN_FLAT, 1);
  for (int a = 0; a < B2D_NACTIONS; a++) {
    double t = hold_action(a, 30.0);
    printf("%-5s held on flat: %.2f s\n", b2d_action_name(a), t);
    assert_true(t >= 30.0 - 1e-9);
  }
}

/* Walk settles within 10 % of its target speed: the mean speed over every
 * two gait cycles from 10 s to 30 s. */
static void test_walk_settles_to_speed(void **st) {
  (void)st;
  use_terrain(B2D_TERRAIN_FLAT, 1);
  const b2d_gait *g = b2d_action_gait(B2D_WALK);
  b2d_state s;
  b2d_state_start(&s, &terrain);
  b2d_run(&ctx, &s, g, steps_of(10.0), 0.0);
  double window = 2.0 / g->step_rate, worst = 0.0;
  for (int k = 0; k * window < 20.0; k++) {
    double x0 = s.y[B2D_X];
    assert_int_equal(b2d_run(&ctx, &s, g, steps_of(window), 0.0), steps_of(window));
    double v = (s.y[B2D_X] - x0) / window;
    worst = fmax(worst, fabs(v - g->speed) / g->speed);
  }
  printf("walk: worst two-cycle mean speed error after 10 s: %.1f %%\n", 100 * worst);
  assert_true(worst < 0.10);
}

/* Blind walking on `steps` terrain (heights changing by up to 0.1 m, no
 * gaps) survives 30 s on at least 90 % of 50 seeds. */
static void test_steps_blind_walk(void **st) {
  (void)st;
  int ok = 0;
  for (uint64_t seed = 1; seed <= 50; seed++) {
    use_terrain(B2D_TERRAIN_STEPS, seed);
    ok += hold_action(B2D_WALK, 30.0) >= 30.0 - 1e-9;
  }
  printf("steps: blind walk survived 30 s on %d of 50 seeds\n", ok);
  assert_true(ok >= 45);
}

/* On the paper's gap terrain the blind walk falls before 30 s on most
 * seeds: planning is needed. */
static void test_gaps_blind_walk_falls(void **st) {
  (void)st;
  int fell = 0;
  for (uint64_t seed = 1; seed <= 50; seed++) {
    use_terrain(B2D_TERRAIN_GAPS, seed);
    fell += hold_action(B2D_WALK, 30.0) < 30.0;
  }
  printf("gaps: blind walk fell before 30 s on %d of 50 seeds\n", fell);
  assert_true(fell > 25);
}

/* A 0.1 s horizontal push on the body while walking on flat ground, at
 * eight points of the gait cycle: 200 N forward (20 N s, +0.67 m/s) and
 * 400 N backward (40 N s, -1.33 m/s) are recovered from: still walking
 * 10 s later, back within 10 % of the target speed. */
static void test_push_recovery(void **st) {
  (void)st;
  use_terrain(B2D_TERRAIN_FLAT, 1);
  const b2d_gait *g = b2d_action_gait(B2D_WALK);
  const double pushes[2] = {200.0, -400.0};
  for (int p = 0; p < 2; p++) {
    for (int k = 0; k < 8; k++) {
      b2d_state s;
      b2d_state_start(&s, &terrain);
      b2d_run(&ctx, &s, g, steps_of(5.0) + k * steps_of(0.625 / 8), 0.0);
      b2d_run(&ctx, &s, g, steps_of(0.1), pushes[p]);
      b2d_run(&ctx, &s, g, steps_of(8.75), 0.0);
      double x0 = s.y[B2D_X];
      b2d_run(&ctx, &s, g, steps_of(1.25), 0.0);
      double v = (s.y[B2D_X] - x0) / 1.25;
      assert_false(s.fallen);
      assert_true(fabs(v - g->speed) < 0.1 * g->speed);
    }
  }
}

/* Terminal states come within 0.3 s of a fall. Walking off a 1 m gap:
 * within 0.3 s of the first foot going below the platform's top. On the
 * gap terrain: within 0.3 s of the body leaving for good the envelope of
 * normal walking (0.6 m above the ground, |pitch| <= 0.5 rad). */
static void test_terminal_promptly(void **st) {
  (void)st;
  use_edge(2.5, 1.0, 0.0);
  b2d_state s;
  b2d_state_start(&s, &terrain);
  double t_below = -1.0, t;
  mcp_obs o;
  while (!s.fallen) {
    mcp_features f = {0};
    dom.advance(&ctx, &s, B2D_WALK, ctx.prm.dt, &f);
    dom.observe(&ctx, &s, &o);
    if (t_below < 0 && (o.foot[0][2] < -0.01 || o.foot[1][2] < -0.01)) t_below = o.t;
    assert_true(o.t < 10.0);
  }
  t = o.t;
  printf("cliff: foot below the top at %.3f s, terminal at %.3f s\n", t_below, t);
  assert_true(t_below > 0 && t - t_below <= 0.3);
  double worst = 0.0;
  for (uint64_t seed = 1; seed <= 50; seed++) {
    use_terrain(B2D_TERRAIN_GAPS, seed);
    b2d_state_start(&s, &terrain);
    double last_normal = 0.0;
    while (!s.fallen && o.t < 30.0) {
      mcp_features f = {0};
      dom.advance(&ctx, &s, B2D_WALK, ctx.prm.dt, &f);
      dom.observe(&ctx, &s, &o);
      if (o.z - o.ground >= 0.6 && fabs(o.pitch) <= 0.5) last_normal = o.t;
    }
    if (s.fallen) worst = fmax(worst, o.t - last_normal);
    o.t = 0.0;
  }
  printf("gaps: worst delay from leaving normal walking to terminal: %.3f s\n", worst);
  assert_true(worst <= 0.3);
}

/* The first two touchdowns after switching from walk at time `at` to
 * action a for 0.6 s (then walk), relative to the body's x at the switch,
 * and the highest swing foot meanwhile. */
static void after_switch(int a, double at, double *td, double *td2, double *clear) {
  b2d_state s;
  b2d_state_start(&s, &terrain);
  b2d_run(&ctx, &s, b2d_action_gait(B2D_WALK), steps_of(at), 0.0);
  double x0 = s.y[B2D_X], off[2] = {0, 0}, tds[3];
  int n = 0;
  *clear = 0.0;
  for (long k = 0; k < steps_of(1.2) && n < 3; k++) {
    b2d_run(&ctx, &s, b2d_action_gait(k < steps_of(0.6) ? a : B2D_WALK), 1, 0.0);
    assert_false(s.fallen);
    for (int i = 0; i < 2; i++) {
      double d, nx, nz, fz = s.y[B2D_F0Z + 2 * i];
      int c = b2d_terrain_contact(&terrain, s.y[B2D_F0X + 2 * i], fz, &d, &nx, &nz);
      /* A touchdown ends at least 50 ms in the air. */
      if (c && off[i] > 0.05) tds[n++] = s.y[B2D_F0X + 2 * i] - x0;
      off[i] = c ? 0.0 : off[i] + ctx.prm.dt;
      if (k < steps_of(0.6)) *clear = fmax(*clear, fz);
    }
  }
  assert_true(n >= 2);
  *td = tds[0];
  *td2 = tds[1];
}

/* Each action does something distinct from walk to the next footholds,
 * switched to at four points of the first 40 % of a swing: short puts the
 * next foot down at least 5 cm nearer, long at least 5 cm farther, jump
 * bounds (energy injected, slower cadence) to put the next two at least 8
 * and 15 cm farther, high lifts the swing foot at least 4 cm higher, and
 * slow settles below 0.7 m/s. */
static void test_actions_distinct(void **st) {
  (void)st;
  use_terrain(B2D_TERRAIN_FLAT, 1);
  for (int k = 0; k < 4; k++) {
    double at = (3.0 + 0.55 + 0.05 * k) / b2d_action_gait(B2D_WALK)->step_rate;
    double td[B2D_NACTIONS], td2[B2D_NACTIONS], clear[B2D_NACTIONS];
    for (int a = 0; a < B2D_NACTIONS; a++) after_switch(a, at, &td[a], &td2[a], &clear[a]);
    printf(
        "switch at %.2f s: next foothold walk %.3f short %.3f long %.3f jump %.3f; "
        "second walk %.3f jump %.3f; clearance walk %.3f high %.3f\n",
        at, td[B2D_WALK], td[B2D_SHORT], td[B2D_LONG], td[B2D_JUMP], td2[B2D_WALK],
        td2[B2D_JUMP], clear[B2D_WALK], clear[B2D_HIGH]);
    assert_true(td[B2D_SHORT] < td[B2D_WALK] - 0.05);
    assert_true(td[B2D_LONG] > td[B2D_WALK] + 0.05);
    assert_true(td[B2D_JUMP] > td[B2D_WALK] + 0.08);
    assert_true(td2[B2D_JUMP] > td2[B2D_WALK] + 0.15);
    assert_true(clear[B2D_HIGH] > clear[B2D_WALK] + 0.04);
  }
  b2d_state s;
  b2d_state_start(&s, &terrain);
  b2d_run(&ctx, &s, b2d_action_gait(B2D_SLOW), steps_of(5.0), 0.0);
  double x0 = s.y[B2D_X];
  b2d_run(&ctx, &s, b2d_action_gait(B2D_SLOW), steps_of(2.0), 0.0);
  assert_true((s.y[B2D_X] - x0) / 2.0 < 0.7);
}

/* A wide (0.2 m) gap placed at ten points along one stride: blind walking
 * steps into it at most of them; a jump at the right cycle carries over it
 * at every one, and so does short or long steps at the right cycle. */
static void test_crossing_a_wide_gap(void **st) {
  (void)st;
  int walk_ok = 0;
  for (int k = 0; k < 10; k++) {
    use_edge(3.0 + 0.045 * k, 0.2, 0.0);
    int w = walk_with(B2D_WALK, 0, 0, 6.0);
    int jump = some_timing_works(B2D_JUMP);
    int shortlong = some_timing_works(B2D_SHORT) || some_timing_works(B2D_LONG);
    printf("gap at %.3f m: walk %d jump %d short-or-long %d\n", 3.0 + 0.045 * k, w, jump,
           shortlong);
    walk_ok += w;
    assert_true(jump);
    assert_true(shortlong);
  }
  assert_true(walk_ok <= 5);
}

/* A high step climbs a 0.1 m step up wherever it stands along a stride. */
static void test_high_step_climbs(void **st) {
  (void)st;
  for (int k = 0; k < 10; k++) {
    use_edge(3.0 + 0.045 * k, 0.0, 0.1);
    assert_true(hold_action(B2D_HIGH, 6.0) >= 6.0 - 1e-9);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_flat_every_action_30s),
      cmocka_unit_test(test_walk_settles_to_speed),
      cmocka_unit_test(test_steps_blind_walk),
      cmocka_unit_test(test_gaps_blind_walk_falls),
      cmocka_unit_test(test_push_recovery),
      cmocka_unit_test(test_terminal_promptly),
      cmocka_unit_test(test_actions_distinct),
      cmocka_unit_test(test_crossing_a_wide_gap),
      cmocka_unit_test(test_high_step_climbs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
