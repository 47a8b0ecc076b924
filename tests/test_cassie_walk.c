/* Cassie's blind-walking controller, from the standing keyframe, on the
 * model's fast settings (4 ms steps, sole-only floor contact).
 *
 * Each action is held for CAS_TEST_SECONDS (60 s, as the issue asks; build
 * with -DCAS_TEST_SECONDS=30 for a quicker run). build/mcplan-cassie-walk score 60
 * runs the same checks outside the test suite. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"
#include "mcplan/rng.h"
#include "support/cassie.h"

#ifndef CAS_TEST_SECONDS
#define CAS_TEST_SECONDS 60
#endif

#define PI 3.14159265358979323846

static cas_world world;
static mcp_domain dom;

static int setup(void **st) { return tcas_setup(st, &world, &dom, CAS_TERRAIN_FLAT, 1); }

typedef struct run {
  int fell;
  double t_end;
  double vx, vy;   /* mean world velocity over the last two thirds */
  double yaw_rate; /* mean over the last two thirds, rad/s */
  double max_tilt;
} run;

/* Run `seconds` in cycles; action_of(cycle) picks the action. A push of
 * `push_y` N for 0.2 s starts at `push_at` s (if push_at >= 0). */
static run simulate(double seconds, int action, uint64_t random_seed,
                    double push_at, double push_y) {
  void *s = malloc(dom.state_size);
  assert_non_null(s);
  cas_state_start(&world, s);
  mcp_rng r;
  mcp_rng_seed(&r, random_seed);
  int cycles = (int)lround(seconds / dom.cycle);
  int third = cycles / 3;
  run out = {0};
  mcp_obs o, o3 = {0};
  double yaw_unwrapped = 0, yaw_prev = 0, yaw3 = 0;
  mcp_features f = {0};
  for (int c = 0; c < cycles; c++) {
    int a = action >= 0 ? action : (int)mcp_rng_below(&r, CAS_N_ACTIONS);
    if (push_at >= 0 && fabs(c * dom.cycle - push_at) < 1e-6) {
      double fp[3] = {0, push_y, 0};
      cas_state_push(s, fp, 0.2);
    }
    assert_int_equal(dom.advance(dom.ctx, s, a, dom.cycle, &f), MCP_OK);
    dom.observe(dom.ctx, s, &o);
    double dy = o.yaw - yaw_prev;
    while (dy > PI) dy -= 2 * PI;
    while (dy < -PI) dy += 2 * PI;
    yaw_unwrapped += dy;
    yaw_prev = o.yaw;
    double tilt = fabs(o.roll) > fabs(o.pitch) ? fabs(o.roll) : fabs(o.pitch);
    if (tilt > out.max_tilt) out.max_tilt = tilt;
    if (c + 1 == third) {
      o3 = o;
      yaw3 = yaw_unwrapped;
    }
    if (f.terminal) break;
  }
  out.fell = f.terminal;
  out.t_end = o.t;
  double span = o.t - o3.t;
  if (span > 0) {
    out.vx = (o.x - o3.x) / span;
    out.vy = (o.y - o3.y) / span;
    out.yaw_rate = (yaw_unwrapped - yaw3) / span;
  }
  free(s);
  return out;
}

static double target(int action, int p) {
  double params[8];
  dom.action_params(dom.ctx, action, params, 8);
  return params[p];
}

static void check_upright(const run *r, int action) {
  if (r->fell)
    print_error("action %s fell at %.1f s\n", dom.action_names[action], r->t_end);
  assert_false(r->fell);
  assert_true(r->max_tilt < 0.4);
}

/* Every action walks upright at its targets (the action's parameters):
 * straight walks (no yaw rate, no sideways speed) within 15 % of the
 * forward speed and under 0.1 m/s sideways; sidesteps within 15 % forward
 * and 25 % sideways; turns within 25 % of the commanded yaw rate. */
static void test_actions_reach_their_targets(void **st) {
  (void)st;
  for (int a = 0; a < CAS_N_ACTIONS; a++) {
    run r = simulate(CAS_TEST_SECONDS, a, 0, -1, 0);
    check_upright(&r, a);
    double vx = target(a, CAS_P_VX), vy = target(a, CAS_P_VY), w = target(a, CAS_P_YAWRATE);
    if (w != 0) {
      assert_true(fabs(r.yaw_rate - w) <= 0.25 * fabs(w));
      continue;
    }
    if (fabs(r.vx - vx) > 0.15 * vx)
      print_error("%s: %.3f m/s for %.3f\n", dom.action_names[a], r.vx, vx);
    assert_true(fabs(r.vx - vx) <= 0.15 * vx);
    if (vy == 0) assert_true(fabs(r.vy) < 0.1);
    else assert_true(fabs(r.vy - vy) <= 0.25 * fabs(vy));
  }
}

/* What the planner does: a random action every 0.3 s cycle. */
static void test_random_switching(void **st) {
  (void)st;
  for (uint64_t seed = 1; seed <= 3; seed++) {
    run r = simulate(CAS_TEST_SECONDS, -1, seed, -1, 0);
    if (r.fell) print_error("seed %d fell at %.1f s\n", (int)seed, r.t_end);
    assert_false(r.fell);
  }
}

/* A 50 N sideways push for 0.2 s while walking: it keeps walking, and the
 * sideways drift dies out. */
static void test_lateral_push(void **st) {
  (void)st;
  const double sides[2] = {50, -50};
  for (int i = 0; i < 2; i++) {
    run r = simulate(18, CAS_WALK, 0, 6.0, sides[i]);
    assert_false(r.fell);
    double v = target(CAS_WALK, CAS_P_VX);
    assert_true(fabs(r.vx - v) <= 0.15 * v);
    assert_true(fabs(r.vy) < 0.1);
  }
}

/* The speed options hold for these runs (4 ms steps, the controller on
 * every step, 20 Newton iterations, sole-only floor contact through
 * explicit collision pairs), and walking
 * on them matches walking on the manufacturer's 0.5 ms step. */
static void test_fast_settings_walk(void **st) {
  (void)st;
  assert_true(fabs(world.m->opt.timestep - 0.004) < 1e-12);
  /* time constants floored at two steps (the model's 5 ms -> 8 ms) */
  assert_true(fabs(world.m->geom_solref[0] - 0.008) < 1e-12);
  assert_int_equal(world.m->opt.iterations, 20);
  assert_int_equal(world.m->opt.solver, mjSOL_NEWTON);
  assert_int_equal(world.m->opt.collision, mjCOL_PAIR);
  assert_int_equal(world.ctrl_every, 1);
  double v = target(CAS_WALK, CAS_P_VX);
  run fast = simulate(CAS_TEST_SECONDS, CAS_WALK, 0, -1, 0);
  check_upright(&fast, CAS_WALK);
  assert_true(fabs(fast.vx - v) <= 0.15 * v);

  assert_int_equal(cas_world_set_rates(&world, 0.0005, 1), MCP_OK);
  run ref = simulate(10, CAS_WALK, 0, -1, 0);
  check_upright(&ref, CAS_WALK);
  assert_true(fabs(ref.vx - v) <= 0.15 * v);
  /* 1 ms physics, the controller at 500 Hz with its output held */
  assert_int_equal(cas_world_set_rates(&world, 0.001, 2), MCP_OK);
  run held = simulate(10, CAS_WALK, 0, -1, 0);
  check_upright(&held, CAS_WALK);
  assert_true(fabs(held.vx - v) <= 0.15 * v);
  assert_int_equal(cas_world_set_rates(&world, 0.004, 1), MCP_OK);
  /* machine-dependent, so only sane: at least real time on any core */
  double rtf = cas_realtime_factor(&world, 3.0);
  assert_true(rtf > 1.0);
  assert_true(cas_realtime_factor(&world, -1) < 0);
  /* the former 2 ms default, with the model's own 5 ms constraints */
  assert_int_equal(cas_world_set_rates(&world, 0.002, 1), MCP_OK);
  assert_true(fabs(world.m->geom_solref[0] - 0.005) < 1e-12);
  run fine = simulate(10, CAS_WALK, 0, -1, 0);
  assert_int_equal(cas_world_set_rates(&world, 0.004, 1), MCP_OK);
  check_upright(&fine, CAS_WALK);
  assert_true(fabs(fine.vx - v) <= 0.15 * v);
  assert_int_equal(cas_world_set_rates(&world, 0.005, 1), MCP_ERR_CONFIG);
  assert_int_equal(cas_world_set_rates(&world, 0.002, 3), MCP_ERR_CONFIG);
  assert_int_equal(cas_world_set_rates(&world, NAN, 1), MCP_ERR_CONFIG);
  assert_int_equal(cas_world_set_rates(&world, 0.002, 0), MCP_ERR_CONFIG);
}

/* The joint damping cas_advance applies walks like MuJoCo's own implicit
 * damping (the model's values put back) on a 1 ms step. */
static void test_damping_matches_mujoco(void **st) {
  (void)st;
  const mjModel *m = world.m;
  assert_int_equal(cas_world_set_rates(&world, 0.001, 1), MCP_OK);
  run ours = simulate(6, CAS_WALK, 0, -1, 0);
  for (int i = 0; i < m->nv; i++) {
    world.m->dof_damping[i] = world.damping[i];
    world.damping[i] = 0;
  }
  run theirs = simulate(6, CAS_WALK, 0, -1, 0);
  for (int i = 0; i < m->nv; i++) {
    world.damping[i] = world.m->dof_damping[i];
    world.m->dof_damping[i] = 0;
  }
  assert_int_equal(cas_world_set_rates(&world, 0.004, 1), MCP_OK);
  check_upright(&ours, CAS_WALK);
  check_upright(&theirs, CAS_WALK);
  if (fabs(ours.vx - theirs.vx) > 0.02 * theirs.vx || fabs(ours.vy - theirs.vy) > 0.01)
    print_error("applied damping %.4f %.4f m/s, MuJoCo's %.4f %.4f\n", ours.vx, ours.vy,
                theirs.vx, theirs.vy);
  assert_true(fabs(ours.vx - theirs.vx) <= 0.02 * theirs.vx);
  assert_true(fabs(ours.vy - theirs.vy) <= 0.01);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_actions_reach_their_targets),
      cmocka_unit_test(test_random_switching),
      cmocka_unit_test(test_lateral_push),
      cmocka_unit_test(test_fast_settings_walk),
      cmocka_unit_test(test_damping_matches_mujoco),
  };
  return cmocka_run_group_tests(tests, setup, tcas_teardown);
}
