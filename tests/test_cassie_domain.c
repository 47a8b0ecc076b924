/* Cassie behind the domain interface: snapshots, determinism, errors,
 * allocations, and terminal detection (falls and barrier contact). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <pthread.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"
#include "support/alloc.h"
#include "support/cassie.h"


static cas_world world;
static mcp_domain dom;

static int setup(void **st) { return tcas_setup(st, &world, &dom, CAS_TERRAIN_FLAT, 1); }

static void *new_state(void) {
  void *s = tcas_new_state(&world, &dom);
  assert_non_null(s);
  return s;
}

/* A new state walked `secs` from the start (it must advance), the
 * walk's features in *f. */
static void *walked(double secs, mcp_features *f) {
  void *s = new_state();
  *f = (mcp_features){0};
  assert_int_equal(dom.advance(dom.ctx, s, CAS_WALK, secs, f), MCP_OK);
  return s;
}

/* Walk `s` on `d` a cycle (0.3 s) at a time until a cycle ends in a
 * terminal state, at most `max` cycles: the cycles before that one (max:
 * none ended so), the state it began from in `prev`, its features in
 * *f. */
static int walk_to_terminal(const mcp_domain *d, void *s, void *prev, int max, mcp_features *f) {
  int cycle = 0;
  for (; cycle < max; cycle++) {
    memcpy(prev, s, d->state_size);
    *f = (mcp_features){0};
    assert_int_equal(d->advance(d->ctx, s, CAS_WALK, 0.3, f), MCP_OK);
    if (f->terminal) break;
  }
  return cycle;
}

static void test_start_and_observe(void **st) {
  (void)st;
  void *s = new_state();
  mcp_obs o;
  dom.observe(dom.ctx, s, &o);
  assert_true(fabs(o.z - 1.006) < 0.01);
  assert_true(fabs(o.roll) < 1e-6 && fabs(o.pitch) < 1e-6 && fabs(o.yaw) < 1e-6);
  assert_true(fabs(o.foot[0][1] - 0.135) < 0.01);
  assert_true(fabs(o.foot[1][1] + 0.135) < 0.01);
  assert_int_equal(o.contact[0], 1);
  assert_int_equal(o.contact[1], 1);
  assert_false(dom.terminal(dom.ctx, s));
  assert_int_equal(dom.validate(dom.ctx, s), MCP_OK);
  free(s);
}

/* The same snapshot advanced twice, and through a second context, gives
 * identical bytes and features. */
static void test_snapshot_determinism(void **st) {
  (void)st;
  mcp_features f;
  void *s = walked(1.2, &f);
  void *a = malloc(dom.state_size), *b = malloc(dom.state_size);
  memcpy(a, s, dom.state_size);
  memcpy(b, s, dom.state_size);
  mcp_features fa = {0}, fb = {0};
  assert_int_equal(dom.advance(dom.ctx, a, CAS_SIDE_LEFT, 0.9, &fa), MCP_OK);
  /* scribble over the context's data between the two runs */
  void *junk = new_state();
  mcp_features fj = {0};
  dom.advance(dom.ctx, junk, CAS_TURN_RIGHT, 0.3, &fj);
  assert_int_equal(dom.advance(dom.ctx, b, CAS_SIDE_LEFT, 0.9, &fb), MCP_OK);
  assert_memory_equal(a, b, dom.state_size);
  assert_memory_equal(&fa, &fb, sizeof fa);

  cas_ctx other;
  assert_int_equal(cas_ctx_init(&other, &world), MCP_OK);
  memcpy(b, s, dom.state_size);
  mcp_features fc = {0};
  assert_int_equal(cas_advance(&other, b, CAS_SIDE_LEFT, 0.9, &fc), MCP_OK);
  assert_memory_equal(a, b, dom.state_size);
  cas_ctx_free(&other);
  free(a);
  free(b);
  free(s);
  free(junk);
}

/* advance(t1) then advance(t2) == advance(t1 + t2), bit for bit. */
static void test_chunk_invariance(void **st) {
  (void)st;
  void *a = new_state(), *b = new_state();
  mcp_features fa = {0}, fb = {0};
  for (int i = 0; i < 4; i++)
    assert_int_equal(dom.advance(dom.ctx, a, CAS_FASTER, 0.3, &fa), MCP_OK);
  assert_int_equal(dom.advance(dom.ctx, b, CAS_FASTER, 0.6, &fb), MCP_OK);
  assert_int_equal(dom.advance(dom.ctx, b, CAS_FASTER, 0.004, &fb), MCP_OK);
  assert_int_equal(dom.advance(dom.ctx, b, CAS_FASTER, 0.596, &fb), MCP_OK);
  assert_memory_equal(a, b, dom.state_size);
  assert_true(fabs(fa.time - 1.2) < 1e-9 && fabs(fb.time - 1.2) < 1e-9);
  assert_true(fabs(fa.progress - fb.progress) < 1e-12);
  free(a);
  free(b);
}

static void test_bad_arguments(void **st) {
  (void)st;
  void *s = new_state();
  void *copy = malloc(dom.state_size);
  memcpy(copy, s, dom.state_size);
  mcp_features f = {0};
  assert_int_equal(dom.advance(dom.ctx, s, -1, 0.3, &f), MCP_ERR_ACTION);
  assert_int_equal(dom.advance(dom.ctx, s, CAS_N_ACTIONS, 0.3, &f), MCP_ERR_ACTION);
  assert_int_equal(dom.advance(dom.ctx, s, 0, -0.3, &f), MCP_ERR_ARG);
  assert_int_equal(dom.advance(dom.ctx, s, 0, NAN, &f), MCP_ERR_ARG);
  assert_int_equal(dom.advance(dom.ctx, s, 0, 0.3, NULL), MCP_ERR_ARG);
  assert_memory_equal(s, copy, dom.state_size);
  /* a NaN anywhere in the physical state is refused */
  double nan = NAN;
  memcpy((char *)s + 3 * sizeof(double), &nan, sizeof nan);
  assert_int_equal(dom.validate(dom.ctx, s), MCP_ERR_STATE);
  assert_int_equal(dom.advance(dom.ctx, s, 0, 0.3, &f), MCP_ERR_STATE);
  assert_true(f.time == 0);
  assert_int_equal(dom.validate(dom.ctx, NULL), MCP_ERR_STATE);
  free(copy);
  free(s);
}

static void test_no_allocations_in_advance(void **st) {
  (void)st;
  void *s = new_state();
  mcp_features f = {0};
  mcp_obs o;
  test_alloc_counts c0 = test_alloc_get();
  for (int i = 0; i < 10; i++) {
    assert_int_equal(dom.advance(dom.ctx, s, i % CAS_N_ACTIONS, 0.3, &f), MCP_OK);
    dom.observe(dom.ctx, s, &o);
    dom.terminal(dom.ctx, s);
  }
  assert_int_equal(test_alloc_since(c0), 0);
  assert_false(f.terminal);
  free(s);
}

static void test_features(void **st) {
  (void)st;
  mcp_features f;
  void *s = walked(3.0, &f);
  mcp_obs o;
  dom.observe(dom.ctx, s, &o);
  assert_true(fabs(f.time - 3.0) < 1e-9);
  assert_true(fabs(f.progress - o.x) < 1e-12);
  assert_true(f.progress > 0.5);
  assert_true(f.vel_err2 > 0 && f.vel_err2 < 3.0 * 0.6 * 0.6);
  assert_true(f.tilt2 > 0 && f.tilt2 < 3.0 * 0.1 * 0.1);
  /* perturb adds to the horizontal pelvis velocity */
  double before = o.vx;
  double dv[2] = {0.25, -0.1};
  dom.perturb(dom.ctx, s, dv);
  dom.observe(dom.ctx, s, &o);
  assert_true(fabs(o.vx - before - 0.25) < 1e-12);
  free(s);
}

/* A hard shove knocks Cassie over; the fall is flagged in the cycle it
 * happens, the advance stops there, and a terminal state stays put. */
static void test_fall_detected_within_cycle(void **st) {
  (void)st;
  mcp_features f;
  void *s = walked(1.5, &f);
  void *prev = malloc(dom.state_size);
  double shove[3] = {0, 1500, 0};
  cas_state_push(s, shove, 0.15);
  mcp_features fc;
  assert_true(walk_to_terminal(&dom, s, prev, 20, &fc) < 20);
  assert_false(dom.terminal(dom.ctx, prev));
  assert_true(dom.terminal(dom.ctx, s));
  assert_true(fc.time < 0.3);
  mcp_obs o;
  dom.observe(dom.ctx, s, &o);
  assert_true(o.z < world.fall_z || fabs(o.roll) > world.fall_tilt ||
              fabs(o.pitch) > world.fall_tilt);
  /* just past the threshold, not long after */
  assert_true(o.z > world.fall_z - 0.1);
  assert_true(fabs(o.roll) < world.fall_tilt + 0.1 && fabs(o.pitch) < world.fall_tilt + 0.1);
  memcpy(prev, s, dom.state_size);
  mcp_features fz = {0};
  assert_int_equal(dom.advance(dom.ctx, s, CAS_WALK, 0.3, &fz), MCP_OK);
  assert_true(fz.terminal && fz.time == 0);
  assert_memory_equal(prev, s, dom.state_size);
  free(prev);
  free(s);
}

static int mujoco_warnings;
static void count_warning(const char *msg) {
  (void)msg;
  mujoco_warnings++;
}

/* A state MuJoCo cannot integrate ends as terminal, never as MuJoCo's
 * reset to the model's rest pose. */
static void test_divergence_is_terminal(void **st) {
  (void)st;
  /* MuJoCo's own warning would print and write MUJOCO_LOG.TXT */
  void (*saved)(const char *) = mju_user_warning;
  mju_user_warning = count_warning;
  mujoco_warnings = 0;
  void *s = new_state();
  double dv[2] = {1e12, -1e12};
  dom.perturb(dom.ctx, s, dv);
  mcp_features f = {0};
  assert_int_equal(dom.advance(dom.ctx, s, CAS_WALK, 0.3, &f), MCP_OK);
  assert_true(f.terminal);
  assert_true(f.time < 0.3);
  assert_true(dom.terminal(dom.ctx, s));
  mju_user_warning = saved;
  assert_true(mujoco_warnings > 0);
  free(s);
}

/* A MuJoCo error (mju_error, whose default handler exits the process) in
 * the middle of an advance becomes MCP_ERR_STATE and a terminal state, and
 * the context simulates normally afterwards. The error is provoked by
 * leaving MuJoCo's scratch stack nearly full, which makes its next stack
 * allocation fail; a hostile state message did the same through an
 * undefined contact frame (tests/fuzz/corpus/state replays those). */
static void test_mujoco_error_is_a_state_error(void **st) {
  (void)st;
  void *s = new_state();
  void *fresh = new_state();
  mjData *d = world.ctx0.d;
  d->pstack = d->nstack - 1;
  mcp_features f = {0};
  assert_int_equal(dom.advance(dom.ctx, s, CAS_WALK, 0.3, &f), MCP_ERR_STATE);
  assert_true(f.terminal);
  assert_int_equal(d->pstack, 0);
  /* the same context walks a good state as if nothing had happened */
  void *ref = new_state();
  mcp_features f1 = {0}, f2 = {0};
  assert_int_equal(dom.advance(dom.ctx, fresh, CAS_WALK, 0.3, &f1), MCP_OK);
  cas_world other;
  char why[256];
  assert_int_equal(cas_world_init(&other, TCAS_MODEL, CAS_TERRAIN_FLAT, 1, why, sizeof why), MCP_OK);
  mcp_domain od;
  cas_domain(&other, &od);
  assert_int_equal(od.advance(od.ctx, ref, CAS_WALK, 0.3, &f2), MCP_OK);
  assert_memory_equal(fresh, ref, dom.state_size);
  assert_false(f1.terminal);
  cas_world_free(&other);
  free(s);
  free(fresh);
  free(ref);
}

/* Walking straight into the first barrier of a course: the contact ends
 * the advance in the cycle it happens, before any fall. */
static void test_barrier_contact_within_cycle(void **st) {
  (void)st;
  static cas_world cw;
  char why[256];
  assert_int_equal(cas_world_init(&cw, TCAS_MODEL, CAS_TERRAIN_COURSE, 5, why, sizeof why), MCP_OK);
  mcp_domain cd;
  cas_domain(&cw, &cd);
  void *s = malloc(cd.state_size), *prev = malloc(cd.state_size);
  cas_state_start(&cw, s);
  /* put the robot 1 m before the first wall, facing its middle */
  const cas_barrier *b = &cw.barrier[0];
  cas_state_translate(s, b->x - b->hx - 1.0, b->y);
  mcp_features f;
  assert_true(walk_to_terminal(&cd, s, prev, 30, &f) < 30);
  assert_true(f.time < 0.3);
  assert_true(cas_touching_barrier(cd.ctx, s));
  assert_false(cas_touching_barrier(cd.ctx, prev));
  mcp_obs o;
  cd.observe(cd.ctx, s, &o);
  assert_true(o.z > cw.fall_z);
  assert_true(o.x < b->x);
  free(prev);
  free(s);
  cas_world_free(&cw);
}

typedef struct job {
  cas_ctx ctx;
  void *state;
  int rc;
} job;

static void *run_job(void *arg) {
  job *j = arg;
  mcp_features f = {0};
  j->rc = MCP_OK;
  for (int i = 0; i < 5 && j->rc == MCP_OK; i++)
    j->rc = cas_advance(&j->ctx, j->state, i % CAS_N_ACTIONS, 0.3, &f);
  return NULL;
}

/* Contexts made from one world advance independently on threads. */
static void test_contexts_on_threads(void **st) {
  (void)st;
  job jobs[2];
  pthread_t th[2];
  for (int i = 0; i < 2; i++) {
    assert_int_equal(cas_ctx_init(&jobs[i].ctx, &world), MCP_OK);
    jobs[i].state = new_state();
  }
  for (int i = 0; i < 2; i++) assert_int_equal(pthread_create(&th[i], NULL, run_job, &jobs[i]), 0);
  for (int i = 0; i < 2; i++) pthread_join(th[i], NULL);
  void *ref = new_state();
  mcp_features f = {0};
  for (int i = 0; i < 5; i++) dom.advance(dom.ctx, ref, i % CAS_N_ACTIONS, 0.3, &f);
  for (int i = 0; i < 2; i++) {
    assert_int_equal(jobs[i].rc, MCP_OK);
    assert_memory_equal(jobs[i].state, ref, dom.state_size);
    cas_ctx_free(&jobs[i].ctx);
    free(jobs[i].state);
  }
  free(ref);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_start_and_observe),
      cmocka_unit_test(test_snapshot_determinism),
      cmocka_unit_test(test_chunk_invariance),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_no_allocations_in_advance),
      cmocka_unit_test(test_features),
      cmocka_unit_test(test_fall_detected_within_cycle),
      cmocka_unit_test(test_divergence_is_terminal),
      cmocka_unit_test(test_mujoco_error_is_a_state_error),
      cmocka_unit_test(test_barrier_contact_within_cycle),
      cmocka_unit_test(test_contexts_on_threads),
  };
  return cmocka_run_group_tests(tests, setup, tcas_teardown);
}
