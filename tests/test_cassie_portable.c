/* Cassie's portable state: qpos, qvel, controller memory and push survive
 * the round trip exactly; the warm-start accelerations are recomputed, and
 * walking (and planning) from the portable state stays within a stated
 * distance of the exact snapshot's. */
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
#include "mcplan/planner.h"
#include "mcplan/portable.h"
#include "support/alloc.h"
#include "support/portable.h"
#include "support/cassie.h"
#include "support/toy.h"


static cas_world world;
static mcp_domain dom;

static int setup(void **st) { return tcas_setup(st, &world, &dom, CAS_TERRAIN_COURSE, 3); }

/* A state `seconds` into a walk, with a push still acting, and (if `p`)
 * its portable export (which must succeed). */
static void *walked(double seconds, int push, mcp_portable *p) {
  void *s = malloc(dom.state_size);
  assert_non_null(s);
  cas_state_start(&world, s);
  mcp_features f = {0};
  assert_int_equal(cas_advance(&world.ctx0, s, CAS_WALK, seconds, &f), MCP_OK);
  assert_false(f.terminal);
  if (push) {
    const double force[3] = {20, -10, 0};
    cas_state_push(s, force, 0.1);
  }
  if (p) assert_int_equal(cas_portable_export(&world.ctx0, s, p), MCP_OK);
  return s;
}

static double pelvis_gap(const void *a, const void *b) {
  mcp_obs oa, ob;
  dom.observe(dom.ctx, a, &oa);
  dom.observe(dom.ctx, b, &ob);
  return sqrt((oa.x - ob.x) * (oa.x - ob.x) + (oa.y - ob.y) * (oa.y - ob.y) +
              (oa.z - ob.z) * (oa.z - ob.z));
}

static void test_round_trip(void **st) {
  (void)st;
  mcp_portable p, p2;
  void *s = walked(1.2, 1, &p);
  assert_int_equal(p.nq, 35);
  assert_int_equal(p.nv, 32);
  assert_int_equal(p.nmem, CAS_PORT_MEM_FULL);
  assert_true(p.push[0] == 20 && p.push_left > 0);
  void *b = malloc(dom.state_size);
  assert_int_equal(cas_portable_import(&world.ctx0, &p, b), MCP_OK);
  assert_int_equal(dom.validate(dom.ctx, b), MCP_OK);
  /* everything observable comes back exactly */
  assert_int_equal(cas_portable_export(&world.ctx0, b, &p2), MCP_OK);
  assert_memory_equal(&p, &p2, sizeof p);
  free(s);
  free(b);
}

/* Two seconds walking from the portable state against the exact snapshot
 * (the warm start is what differs): the pelvis stays within 1e-9 m (measured: 2e-15). */
static void test_drift(void **st) {
  (void)st;
  mcp_portable p;
  void *s = walked(1.2, 1, &p);
  void *b = malloc(dom.state_size);
  assert_int_equal(cas_portable_import(&world.ctx0, &p, b), MCP_OK);
  double worst = 0;
  for (int c = 0; c < 7; c++) {
    int a = c % 2 ? CAS_SIDE_LEFT : CAS_FASTER;
    mcp_features fa = {0}, fb = {0};
    assert_int_equal(cas_advance(&world.ctx0, s, a, 0.3, &fa), MCP_OK);
    assert_int_equal(cas_advance(&world.ctx0, b, a, 0.3, &fb), MCP_OK);
    assert_int_equal(fa.terminal, fb.terminal);
    worst = fmax(worst, pelvis_gap(s, b));
  }
  print_message("pelvis difference over 2.1 s from a portable state: %.3g m\n", worst);
  assert_true(worst < 1e-9);
  free(s);
  free(b);
}

/* Planning from the portable state: MCDS, a few cycles, each planned from
 * the exact snapshot and from its portable form, advanced on the exact
 * run's choice. Reports how often the choices differ. */
static void test_plans(void **st) {
  (void)st;
  mcp_planner_cfg cfg = toy_cfg(MCP_PLANNER_MCDS, 1.2, 3.0, 5);
  size_t size = mcp_planner_size(&cfg, &dom);
  void *ba = malloc(size), *bb = malloc(size);
  int err = 0;
  mcp_planner *pa = mcp_planner_init(&cfg, &dom, ba, size, &err);
  assert_non_null(pa);
  mcp_planner *pb = mcp_planner_init(&cfg, &dom, bb, size, &err);
  assert_non_null(pb);
  void *s = walked(0.9, 0, NULL);
  void *b = malloc(dom.state_size);
  int executing = CAS_WALK, differ = 0, cycles = 6;
  for (int c = 0; c < cycles; c++) {
    mcp_portable p;
    cas_portable_export(&world.ctx0, s, &p);
    assert_int_equal(cas_portable_import(&world.ctx0, &p, b), MCP_OK);
    int aa = -1, ab = -1;
    assert_int_equal(mcp_planner_plan(pa, s, executing, NULL, &aa, NULL), MCP_OK);
    assert_int_equal(mcp_planner_plan(pb, b, executing, NULL, &ab, NULL), MCP_OK);
    differ += aa != ab;
    mcp_features f = {0};
    assert_int_equal(cas_advance(&world.ctx0, s, executing, 0.3, &f), MCP_OK);
    assert_false(f.terminal);
    executing = aa;
  }
  print_message("actions differing, portable vs snapshot: %d of %d cycles\n",
                differ, cycles);
  assert_true(differ <= cycles / 2);
  free(s);
  free(b);
  free(ba);
  free(bb);
}

static void test_names(void **st) {
  (void)st;
  char buf[64];
  assert_int_equal(cas_portable_coord_name(&world, 0, 0, buf, sizeof buf), MCP_OK);
  assert_string_equal(buf, "root.x");
  assert_int_equal(cas_portable_coord_name(&world, 3, 0, buf, sizeof buf), MCP_OK);
  assert_string_equal(buf, "root.qw");
  assert_int_equal(cas_portable_coord_name(&world, 7, 0, buf, sizeof buf), MCP_OK);
  assert_string_equal(buf, "left-hip-roll");
  assert_int_equal(cas_portable_coord_name(&world, 5, 1, buf, sizeof buf), MCP_OK);
  assert_string_equal(buf, "root.wz");
  assert_int_equal(cas_portable_coord_name(&world, 6, 1, buf, sizeof buf), MCP_OK);
  assert_string_equal(buf, "left-hip-roll");
  assert_int_equal(cas_portable_coord_name(&world, 35, 0, buf, sizeof buf), MCP_ERR_ARG);
  assert_int_equal(cas_portable_coord_name(&world, 32, 1, buf, sizeof buf), MCP_ERR_ARG);
  assert_string_equal(cas_portable_mem_name(11), "stance");
  assert_null(cas_portable_mem_name(CAS_PORT_MEM_FULL));
  /* the list for docs/lcm.md */
  for (int vel = 0; vel < 2; vel++) {
    print_message(vel ? "qvel:" : "qpos:");
    for (int k = 0; k < (vel ? 32 : 35); k++) {
      cas_portable_coord_name(&world, k, vel, buf, sizeof buf);
      print_message(" %d %s", k, buf);
    }
    print_message("\n");
  }
}

static void test_partial_and_rejects(void **st) {
  (void)st;
  mcp_portable good;
  void *s = walked(0.6, 0, &good);
  void *out = malloc(dom.state_size);
  /* without the held torques: rewritten before the first step (tick 0);
   * only the recomputed warm start (solved with zero torques) differs */
  mcp_portable p = good;
  p.nmem = CAS_PORT_MEM_MIN;
  void *full = malloc(dom.state_size);
  assert_int_equal(cas_portable_import(&world.ctx0, &good, full), MCP_OK);
  assert_int_equal(cas_portable_import(&world.ctx0, &p, out), MCP_OK);
  mcp_features f1 = {0}, f2 = {0};
  cas_advance(&world.ctx0, full, CAS_WALK, 0.3, &f1);
  cas_advance(&world.ctx0, out, CAS_WALK, 0.3, &f2);
  double gap = pelvis_gap(full, out);
  print_message("without held torques: pelvis difference after 0.3 s %.3g m\n", gap);
  assert_true(gap < 1e-9);

  memset(out, 0x5a, dom.state_size);
  memcpy(full, out, dom.state_size);
  static tport_bads bad;
  bad.n = 0;
#define BAD(name, stmt) TPORT_BAD(&bad, good, name, stmt)
  BAD("layout", q->layout = 0);
  BAD("nq", q->nq = 34);
  BAD("nv", q->nv = 35);
  BAD("nmem", q->nmem = 14);
  BAD("t NaN", q->t = NAN);
  BAD("t negative", q->t = -1);
  BAD("qpos inf", q->q[9] = INFINITY);
  BAD("qvel NaN", q->v[0] = NAN);
  BAD("root quaternion", q->q[3] = 2);
  BAD("ball quaternion", (q->q[10] = 0, q->q[11] = 0, q->q[12] = 0, q->q[13] = 0));
  BAD("stance 2", q->mem[11] = 2);
  BAD("stance 0.5", q->mem[11] = 0.5);
  BAD("tick 1", q->mem[12] = 1);
  BAD("period 0", q->mem[1] = 0);
  BAD("push_left negative", q->push_left = -0.1);
  BAD("push NaN", q->push[2] = NAN);
  BAD("hinge 1e119 rad (MuJoCo stops)", q->q[9] = -4.8e119);
  BAD("pelvis 1 km up", q->q[2] = 1e3);
  BAD("rate 1e4", q->v[20] = 1e4);
#undef BAD
  for (int i = 0; i < bad.n; i++) {
    if (cas_portable_import(&world.ctx0, &bad.bad[i].p, out) != MCP_ERR_STATE)
      fail_msg("accepted: %s", bad.bad[i].what);
    assert_memory_equal(out, full, dom.state_size);
  }
  free(s);
  free(out);
  free(full);
}

static void test_no_allocation(void **st) {
  (void)st;
  void *s = walked(0.3, 0, NULL), *b = malloc(dom.state_size);
  mcp_portable p;
  test_alloc_counts before = test_alloc_get();
  for (int i = 0; i < 20; i++) {
    cas_portable_export(&world.ctx0, s, &p);
    assert_int_equal(cas_portable_import(&world.ctx0, &p, b), MCP_OK);
  }
  assert_int_equal(test_alloc_since(before), 0);
  free(s);
  free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_drift),
      cmocka_unit_test(test_plans),
      cmocka_unit_test(test_names),
      cmocka_unit_test(test_partial_and_rejects),
      cmocka_unit_test(test_no_allocation),
  };
  return cmocka_run_group_tests(tests, setup, tcas_teardown);
}
