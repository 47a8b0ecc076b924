/* biped2d's portable state: a full export imports back bit-identically
 * (and walks on identically), partial ones recompute what they leave out,
 * and bad portable states are refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/biped2d.h"
#include "mcplan/portable.h"
#include "support/alloc.h"
#include "support/portable.h"

static b2d_terrain terrain;
static b2d_ctx ctx;
static mcp_domain dom;

static int setup(void **st) {
  (void)st;
  if (b2d_terrain_generate(&terrain, B2D_TERRAIN_STEPS, 7, 0)) return -1;
  return b2d_domain_init(&dom, &ctx, &terrain, NULL);
}

/* A state some way into a walk, mid-step (not a start state). */
static void walked(b2d_state *s, double seconds) {
  b2d_state_start(s, &terrain);
  mcp_features f = {0};
  assert_int_equal(dom.advance(&ctx, s, B2D_WALK, seconds, &f), MCP_OK);
  assert_false(f.terminal);
}

static void test_round_trip_bit_identical(void **st) {
  (void)st;
  const double at[] = {0.0, 0.3, 1.3125, 2.7};
  for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
    b2d_state s, back;
    walked(&s, at[i]);
    mcp_portable p;
    assert_int_equal(b2d_portable_export(&ctx, &s, &p), MCP_OK);
    assert_int_equal(p.layout, MCP_PORTABLE_LAYOUT);
    assert_int_equal(p.nq, 11);
    assert_int_equal(p.nv, 11);
    assert_int_equal(p.nmem, B2D_PORT_MEM_FULL);
    assert_true(p.q[0] == s.y[B2D_X] && p.v[0] == s.y[B2D_V(B2D_X)]);
    assert_true(p.mem[0] == s.phase);
    memset(&back, 0xab, sizeof back);
    assert_int_equal(b2d_portable_import(&ctx, &p, &back), MCP_OK);
    assert_memory_equal(&s, &back, sizeof s);
    /* and the same walk from both, for a cycle */
    mcp_features fa = {0}, fb = {0};
    dom.advance(&ctx, &s, B2D_JUMP, 0.3, &fa);
    dom.advance(&ctx, &back, B2D_JUMP, 0.3, &fb);
    assert_memory_equal(&s, &back, sizeof s);
  }
}

/* Left out, the held commands and grip points are recomputed. Commands:
 * the controller rewrites them before the next step, so leaving them out
 * changes nothing (bit-identical walk). Grips: a loaded foot starts with
 * its friction spring unstretched, which moves the walk by a few
 * hundredths of a millimetre over a cycle (rates to 1e-4 m/s; stated tolerance 1e-3). */
static void test_partial(void **st) {
  (void)st;
  b2d_state s;
  walked(&s, 1.3125);
  mcp_portable p;
  b2d_portable_export(&ctx, &s, &p);
  mcp_portable q8 = p, q4 = p;
  q8.nmem = B2D_PORT_MEM_U;
  q4.nmem = B2D_PORT_MEM_MIN;
  b2d_state a = s, b8, b4;
  assert_int_equal(b2d_portable_import(&ctx, &q8, &b8), MCP_OK);
  assert_int_equal(b2d_portable_import(&ctx, &q4, &b4), MCP_OK);
  assert_true(b8.u[0] == s.u[0] && b8.u[3] == s.u[3]);
  assert_true(b4.u[0] == 0 && b4.u[3] == 0);
  assert_true(b8.grip[0] == b8.y[B2D_F0X] && b8.grip[1] == b8.y[B2D_F1X]);
  mcp_features fa = {0}, f8 = {0}, f4 = {0};
  dom.advance(&ctx, &a, B2D_WALK, 0.3, &fa);
  dom.advance(&ctx, &b8, B2D_WALK, 0.3, &f8);
  dom.advance(&ctx, &b4, B2D_WALK, 0.3, &f4);
  assert_memory_equal(&b8, &b4, sizeof b8);
  double worst = 0;
  for (int k = 0; k < B2D_NY; k++) worst = fmax(worst, fabs(a.y[k] - b8.y[k]));
  print_message("grip recomputed: largest coordinate/rate difference after 0.3 s %.3g\n",
                worst);
  assert_true(worst > 0 && worst <= 1e-3);
  assert_int_equal(fa.terminal, f8.terminal);
}

static void test_names(void **st) {
  (void)st;
  assert_string_equal(b2d_portable_q_name(B2D_X), "body_x");
  assert_string_equal(b2d_portable_q_name(B2D_PE1), "leg1_motor_angle");
  assert_null(b2d_portable_q_name(B2D_NQ));
  assert_null(b2d_portable_q_name(-1));
  assert_string_equal(b2d_portable_mem_name(0), "phase");
  assert_string_equal(b2d_portable_mem_name(9), "grip_x1");
  assert_null(b2d_portable_mem_name(10));
}

static void test_rejects(void **st) {
  (void)st;
  b2d_state s, out;
  walked(&s, 0.6);
  mcp_portable good;
  b2d_portable_export(&ctx, &s, &good);
  memset(&out, 0x5a, sizeof out);
  b2d_state keep = out;
  static tport_bads bad;
  bad.n = 0;
#define BAD(name, stmt) TPORT_BAD(&bad, good, name, stmt)
  BAD("layout", q->layout = 2);
  BAD("nq", q->nq = 10);
  BAD("nv", q->nv = 12);
  BAD("nmem", q->nmem = 9);
  BAD("nmem 0", q->nmem = 0);
  BAD("push", q->push[0] = 5);
  BAD("push_left", q->push_left = 0.1);
  BAD("time NaN", q->t = NAN);
  BAD("time negative", q->t = -0.1);
  BAD("q NaN", q->q[B2D_Z] = NAN);
  BAD("v inf", q->v[B2D_TH] = INFINITY);
  BAD("phase 1", q->mem[0] = 1.0);
  BAD("phase negative", q->mem[0] = -0.01);
  BAD("command beyond the motor", q->mem[4] = 1e9);
  BAD("foot at the hip", (q->q[B2D_F0X] = q->q[B2D_X], q->q[B2D_F0Z] = q->q[B2D_Z]));
  BAD("grip NaN", q->mem[8] = NAN);
#undef BAD
  for (int i = 0; i < bad.n; i++) {
    int rc = b2d_portable_import(&ctx, &bad.bad[i].p, &out);
    if (rc != MCP_ERR_STATE) fail_msg("accepted: %s", bad.bad[i].what);
    assert_memory_equal(&out, &keep, sizeof out);
  }
  assert_int_equal(b2d_portable_import(NULL, &good, &out), MCP_ERR_ARG);
  assert_int_equal(b2d_portable_import(&ctx, NULL, &out), MCP_ERR_ARG);
  assert_int_equal(b2d_portable_export(&ctx, NULL, &good), MCP_ERR_ARG);
}

static void test_no_allocation(void **st) {
  (void)st;
  b2d_state s, b;
  walked(&s, 0.9);
  mcp_portable p;
  test_alloc_counts before = test_alloc_get();
  for (int i = 0; i < 100; i++) {
    b2d_portable_export(&ctx, &s, &p);
    assert_int_equal(b2d_portable_import(&ctx, &p, &b), MCP_OK);
  }
  assert_int_equal(test_alloc_since(before), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip_bit_identical),
      cmocka_unit_test(test_partial),
      cmocka_unit_test(test_names),
      cmocka_unit_test(test_rejects),
      cmocka_unit_test(test_no_allocation),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
