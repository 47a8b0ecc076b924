/* The biped2d domain through the planners' interface (mcp_domain). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/biped2d.h"
#include "mcplan/domain.h"
#include "support/alloc.h"
#include "support/world.h"

static b2d_terrain terrain;
static b2d_ctx ctx;
static mcp_domain dom;

static int setup_flat(void **st) {
  (void)st;
  assert_int_equal(b2d_terrain_generate(&terrain, B2D_TERRAIN_FLAT, 1, 0), MCP_OK);
  return b2d_domain_init(&dom, &ctx, &terrain, NULL);
}

/* The start state on the fixture's terrain. */
static b2d_state started(void) {
  b2d_state s;
  b2d_state_start(&s, &terrain);
  return s;
}

static void test_fields(void **st) {
  (void)st;
  assert_string_equal(dom.name, "biped2d");
  assert_int_equal(dom.state_size, sizeof(b2d_state));
  assert_int_equal(dom.n_actions, 6);
  const char *names[6] = {"walk", "short", "long", "jump", "high", "slow"};
  for (int a = 0; a < 6; a++) {
    assert_string_equal(dom.action_names[a], names[a]);
    assert_string_equal(b2d_action_name(a), names[a]);
  }
  assert_int_equal(dom.default_action, B2D_WALK);
  assert_true(dom.cycle == 0.3);
  assert_true(dom.goal_speed == b2d_action_gait(B2D_WALK)->speed);
  assert_int_equal(dom.n_noise, 3);
  assert_ptr_equal(dom.ctx, &ctx);
  assert_non_null(dom.advance);
  assert_non_null(dom.terminal);
  assert_non_null(dom.perturb);
  assert_non_null(dom.observe);
  assert_non_null(dom.validate);
  assert_non_null(dom.action_params);
  double p[8];
  assert_int_equal(dom.action_params(&ctx, B2D_SLOW, p, 8), 5);
  assert_true(p[0] == b2d_action_gait(B2D_SLOW)->speed);
  assert_int_equal(dom.action_params(&ctx, 6, p, 8), 0);
  assert_int_equal(dom.action_params(&ctx, 0, p, 2), 2);
  /* The state is plain bytes without padding. */
  assert_int_equal(sizeof(b2d_state), (B2D_NY + 10) * sizeof(double) + 2 * sizeof(uint64_t));
}

static void test_init_rejects(void **st) {
  (void)st;
  mcp_domain d;
  b2d_ctx c;
  assert_int_equal(b2d_domain_init(NULL, &c, &terrain, NULL), MCP_ERR_ARG);
  assert_int_equal(b2d_domain_init(&d, NULL, &terrain, NULL), MCP_ERR_ARG);
  assert_int_equal(b2d_domain_init(&d, &c, NULL, NULL), MCP_ERR_ARG);
  b2d_params p;
  b2d_params_default(&p);
  p.dt = -1;
  assert_int_equal(b2d_domain_init(&d, &c, &terrain, &p), MCP_ERR_CONFIG);
  b2d_params_default(&p);
  p.m_body = NAN;
  assert_int_equal(b2d_domain_init(&d, &c, &terrain, &p), MCP_ERR_CONFIG);
}

/* Bad input returns an error and leaves the state as it was. */
static void test_advance_errors(void **st) {
  (void)st;
  b2d_state s = started(), keep = s;
  mcp_features f = {0};
  assert_int_equal(dom.advance(&ctx, &s, 6, 0.3, &f), MCP_ERR_ACTION);
  assert_int_equal(dom.advance(&ctx, &s, -1, 0.3, &f), MCP_ERR_ACTION);
  assert_int_equal(dom.advance(&ctx, &s, 0, -0.1, &f), MCP_ERR_ARG);
  assert_int_equal(dom.advance(&ctx, &s, 0, NAN, &f), MCP_ERR_ARG);
  assert_int_equal(dom.advance(&ctx, &s, 0, INFINITY, &f), MCP_ERR_ARG);
  assert_memory_equal(&s, &keep, sizeof s);
  s.y[B2D_V(B2D_X)] = NAN;
  keep = s;
  assert_int_equal(dom.advance(&ctx, &s, 0, 0.3, &f), MCP_ERR_STATE);
  assert_memory_equal(&s, &keep, sizeof s);
  assert_true(f.time == 0.0 && f.terminal == 0);
  assert_int_equal(dom.validate(&ctx, &s), MCP_ERR_STATE);
  s = started();
  assert_int_equal(dom.validate(&ctx, &s), MCP_OK);
  s.phase = 1.0;
  assert_int_equal(dom.validate(&ctx, &s), MCP_ERR_STATE);
  s = started();
  s.u[0] = 1e9;
  assert_int_equal(dom.validate(&ctx, &s), MCP_ERR_STATE);
}

/* Chunks that are multiples of the step give the very same bytes as one
 * long call, across action changes too. */
static void test_chunk_invariance(void **st) {
  (void)st;
  b2d_state a = started(), b = a;
  mcp_features fa = {0}, fb = {0};
  assert_int_equal(dom.advance(&ctx, &a, B2D_WALK, 0.3, &fa), MCP_OK);
  for (int k = 0; k < 15; k++) assert_int_equal(dom.advance(&ctx, &b, B2D_WALK, 0.02, &fb), MCP_OK);
  assert_memory_equal(&a, &b, sizeof a);
  const int acts[5] = {B2D_JUMP, B2D_LONG, B2D_SHORT, B2D_HIGH, B2D_SLOW};
  for (int k = 0; k < 5; k++) {
    dom.advance(&ctx, &a, acts[k], 0.3, &fa);
    dom.advance(&ctx, &b, acts[k], 0.1, &fb);
    dom.advance(&ctx, &b, acts[k], 0.0125, &fb);
    dom.advance(&ctx, &b, acts[k], 0.1875, &fb);
    assert_memory_equal(&a, &b, sizeof a);
  }
  assert_true(fabs(fa.time - fb.time) < 1e-12 && fabs(fa.progress - fb.progress) < 1e-9);
  assert_true(fabs(fa.vel_err2 - fb.vel_err2) < 1e-9);
}

/* Same bytes in, same bytes out; and advance allocates nothing. */
static void test_deterministic_no_alloc(void **st) {
  (void)st;
  b2d_state a = started(), b;
  mcp_features f = {0};
  dom.advance(&ctx, &a, B2D_WALK, 1.0, &f);
  b = a;
  test_alloc_counts before = test_alloc_get();
  for (int k = 0; k < 10; k++) {
    dom.advance(&ctx, &a, k % 6, 0.3, &f);
    dom.advance(&ctx, &b, k % 6, 0.3, &f);
  }
  assert_int_equal(test_alloc_since(before), 0);
  assert_memory_equal(&a, &b, sizeof a);
}

/* The features: time, the velocity-error and pitch integrals and progress,
 * checked against the state sampled every step from outside. */
static void test_features(void **st) {
  (void)st;
  b2d_state a = started(), b = a;
  mcp_features fa = {0};
  assert_int_equal(dom.advance(&ctx, &a, B2D_SLOW, 0.6, &fa), MCP_OK);
  double dt = ctx.prm.dt, verr = 0, tilt = 0, x0 = b.y[B2D_X];
  long n = (long)(0.6 / dt + 0.5);
  for (long k = 0; k < n; k++) {
    mcp_features fb = {0};
    dom.advance(&ctx, &b, B2D_SLOW, dt, &fb);
    double e = b.y[B2D_V(B2D_X)] - dom.goal_speed;
    verr += e * e * dt;
    tilt += b.y[B2D_TH] * b.y[B2D_TH] * dt;
  }
  assert_memory_equal(&a, &b, sizeof a);
  assert_true(fabs(fa.time - 0.6) < 1e-12);
  assert_true(fabs(fa.vel_err2 - verr) < 1e-9 && fa.vel_err2 > 0);
  assert_true(fabs(fa.tilt2 - tilt) < 1e-12);
  assert_true(fabs(fa.progress - (a.y[B2D_X] - x0)) < 1e-12 && fa.progress > 0.2);
  assert_int_equal(fa.terminal, 0);
  assert_int_equal(dom.terminal(&ctx, &a), 0);
}

/* Walking into a wide gap ends in a terminal state: advance stops there,
 * counts only the simulated time, and does nothing more afterwards. */
static void test_terminal_stops(void **st) {
  (void)st;
  static b2d_terrain cliff;
  tworld_ground(&cliff, 2, (b2d_platform[]){{-2.0, 1.5, 0.0}, {3.5, 10.0, 0.0}});
  mcp_domain d;
  b2d_ctx c;
  assert_int_equal(b2d_domain_init(&d, &c, &cliff, NULL), MCP_OK);
  b2d_state s;
  b2d_state_start(&s, &cliff);
  mcp_features f = {0};
  assert_int_equal(d.advance(&c, &s, B2D_WALK, 5.0, &f), MCP_OK);
  assert_int_equal(f.terminal, 1);
  assert_true(f.time > 1.0 && f.time < 3.0);
  assert_true(fabs(f.time - (double)s.steps * c.prm.dt) < 1e-9);
  assert_int_equal(d.terminal(&c, &s), 1);
  b2d_state keep = s;
  mcp_features g = {0};
  assert_int_equal(d.advance(&c, &s, B2D_WALK, 1.0, &g), MCP_OK);
  assert_int_equal(g.terminal, 1);
  assert_true(g.time == 0.0);
  assert_memory_equal(&s, &keep, sizeof s);
}

static void test_observe_perturb(void **st) {
  (void)st;
  b2d_state s = started();
  mcp_features f = {0};
  dom.advance(&ctx, &s, B2D_WALK, 0.5, &f);
  mcp_obs o;
  dom.observe(&ctx, &s, &o);
  assert_true(fabs(o.t - 0.5) < 1e-12);
  assert_true(o.x == s.y[B2D_X] && o.z == s.y[B2D_Z] && o.y == 0.0);
  assert_true(o.pitch == s.y[B2D_TH] && o.vx == s.y[B2D_V(B2D_X)]);
  assert_true(o.foot[1][0] == s.y[B2D_F1X] && o.foot[1][2] == s.y[B2D_F1Z]);
  assert_true(o.foot[0][1] == 0.0 && o.roll == 0.0 && o.yaw == 0.0);
  assert_true(o.contact[0] + o.contact[1] >= 1);
  assert_true(o.ground == 0.0);
  const double dv[3] = {0.1, -0.2, 0.3};
  b2d_state p = s;
  dom.perturb(&ctx, &p, dv);
  assert_true(p.y[B2D_V(B2D_X)] == s.y[B2D_V(B2D_X)] + 0.1);
  assert_true(p.y[B2D_V(B2D_Z)] == s.y[B2D_V(B2D_Z)] - 0.2);
  assert_true(p.y[B2D_V(B2D_TH)] == s.y[B2D_V(B2D_TH)] + 0.3);
  assert_true(p.y[B2D_X] == s.y[B2D_X]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fields),
      cmocka_unit_test(test_init_rejects),
      cmocka_unit_test(test_advance_errors),
      cmocka_unit_test(test_chunk_invariance),
      cmocka_unit_test(test_deterministic_no_alloc),
      cmocka_unit_test(test_features),
      cmocka_unit_test(test_terminal_stops),
      cmocka_unit_test(test_observe_perturb),
  };
  return cmocka_run_group_tests(tests, setup_flat, NULL);
}
