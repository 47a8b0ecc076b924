/* LCM messages: encoding round trips, and every kind of malformed message
 * rejected with its reason (wrong type, truncated, trailing bytes, NaN and
 * infinite fields, unknown actions, cycles from the past, other runs). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "lcm/msg.h"
#include "lcm/terrain.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "support/world.h"

typedef struct fixture {
  tworld tw;
  mcp_world *world;
  const mcp_domain *dom;
  void *state, *scratch;
  int64_t terrain_id;
  mcplan_robot_state_t st, st2;
  mcplan_terrain_t terrain;
  uint8_t buf[32768], buf2[32768];
} fixture;

static int setup(void **ctx) {
  fixture *f = calloc(1, sizeof *f);
  assert_int_equal(tworld_open(&f->tw, "gaps", 3), 0);
  f->world = f->tw.world;
  f->dom = f->tw.dom;
  f->state = f->tw.state;
  f->scratch = aligned_alloc(64, TWORLD_STATE_BYTES);
  f->terrain_id = mlcm_terrain_fill(&f->terrain, f->world, "gaps", 3, 77);
  assert_int_equal(mlcm_state_fill(&f->st, f->dom, f->state, 77, 0,
                                   f->terrain_id, f->dom->default_action, 0.0),
                   MCP_OK);
  *ctx = f;
  return 0;
}

static int teardown(void **ctx) {
  fixture *f = *ctx;
  tworld_free(&f->tw);
  free(f->scratch);
  free(f);
  return 0;
}

static int encode_state(fixture *f, const mcplan_robot_state_t *m) {
  int n = mcplan_robot_state_t_encode(f->buf, 0, sizeof f->buf, m);
  assert_true(n > 0);
  return n;
}

static void test_state_round_trip(void **ctx) {
  fixture *f = *ctx;
  int n = encode_state(f, &f->st);
  assert_int_equal(n, mcplan_robot_state_t_encoded_size(&f->st));
  assert_true(n <= mlcm_msg_max_encoded());
  assert_int_equal(mlcm_state_parse(f->buf, n, &f->st2), MLCM_ACCEPT);
  assert_memory_equal(f->st2.state, f->state, f->dom->state_size);
  assert_true(f->st2.x == f->st.x && f->st2.cycle == 0 && f->st2.run_id == 77);
  assert_true(mlcm_name_eq(f->st2.domain, "biped2d"));
  assert_false(mlcm_name_eq(f->st2.domain, "biped"));
  assert_false(mlcm_name_eq(f->st2.domain, "biped2d3"));
  assert_int_equal(mlcm_state_check(&f->st2, f->dom, f->terrain_id, f->scratch),
                   MLCM_ACCEPT);
  assert_memory_equal(f->scratch, f->state, f->dom->state_size);
}

static void test_decode_rejects_bad_bytes(void **ctx) {
  fixture *f = *ctx;
  int n = encode_state(f, &f->st);
  /* Truncated anywhere, or one byte too many. */
  for (int cut = 0; cut < n; cut += 97)
    assert_int_equal(mlcm_state_parse(f->buf, cut, &f->st2), MLCM_REJ_DECODE);
  assert_int_equal(mlcm_state_parse(f->buf, n - 1, &f->st2), MLCM_REJ_DECODE);
  f->buf[n] = 0;
  assert_int_equal(mlcm_state_parse(f->buf, n + 1, &f->st2), MLCM_REJ_DECODE);
  assert_int_equal(mlcm_state_parse(NULL, n, &f->st2), MLCM_REJ_DECODE);
  /* A message of another type: the fingerprint differs. */
  mcplan_action_cmd_t a;
  mlcm_action_fill(&a, f->dom, 77, 3, 1, 0);
  int k = mcplan_action_cmd_t_encode(f->buf2, 0, sizeof f->buf2, &a);
  assert_int_equal(mlcm_state_parse(f->buf2, k, &f->st2), MLCM_REJ_DECODE);
  assert_int_equal(mlcm_terrain_parse(f->buf2, k, &f->terrain), MLCM_REJ_DECODE);
  mcplan_planner_status_t s;
  assert_int_equal(mlcm_status_parse(f->buf2, k, &s), MLCM_REJ_DECODE);
  assert_int_equal(mlcm_action_parse(f->buf2, k, &a), MLCM_ACCEPT);
  /* Random bytes of random lengths never decode. */
  mcp_rng r;
  mcp_rng_seed(&r, 5);
  for (int t = 0; t < 2000; t++) {
    int len = 1 + (int)mcp_rng_below(&r, sizeof f->buf2 - 1);
    for (int i = 0; i < len; i++) f->buf2[i] = (uint8_t)mcp_rng_next(&r);
    assert_int_equal(mlcm_state_parse(f->buf2, len, &f->st2), MLCM_REJ_DECODE);
    assert_int_equal(mlcm_action_parse(f->buf2, len, &a), MLCM_REJ_DECODE);
  }
}

/* Change one field of a valid state and expect `want`. */
#define EXPECT_STATE(f, want, change)                                \
  do {                                                               \
    (f)->st2 = (f)->st;                                              \
    mcplan_robot_state_t *m_ = &(f)->st2;                            \
    change;                                                          \
    assert_int_equal(mlcm_state_check(m_, (f)->dom, (f)->terrain_id, \
                                      (f)->scratch),                 \
                     want);                                          \
  } while (0)

static void test_state_check_rejects(void **ctx) {
  fixture *f = *ctx;
  EXPECT_STATE(f, MLCM_ACCEPT, (void)m_);
  EXPECT_STATE(f, MLCM_REJ_VALUE, m_->x = NAN);
  EXPECT_STATE(f, MLCM_REJ_VALUE, m_->t = INFINITY);
  EXPECT_STATE(f, MLCM_REJ_VALUE, m_->vx = -INFINITY);
  EXPECT_STATE(f, MLCM_REJ_VALUE, m_->x += 1e-3);
  EXPECT_STATE(f, MLCM_REJ_VALUE, m_->cycle = -1);
  EXPECT_STATE(f, MLCM_REJ_VALUE, m_->run_id = 0);
  EXPECT_STATE(f, MLCM_REJ_DOMAIN, mlcm_name_put(m_->domain, "cassie"));
  EXPECT_STATE(f, MLCM_REJ_DOMAIN, m_->state_size += 8);
  EXPECT_STATE(f, MLCM_REJ_DOMAIN, m_->state_size = -1);
  EXPECT_STATE(f, MLCM_REJ_DOMAIN, m_->terrain_id ^= 1);
  EXPECT_STATE(f, MLCM_REJ_ACTION, m_->executing = (int16_t)f->dom->n_actions);
  EXPECT_STATE(f, MLCM_REJ_ACTION, m_->executing = -1);
  /* NaN inside the snapshot: the domain's own validate() finds it. */
  EXPECT_STATE(f, MLCM_REJ_VALUE, memset(m_->state, 0xff, f->dom->state_size));
  double nan = NAN;
  for (size_t off = 0; off + 8 <= f->dom->state_size; off += 8)
    EXPECT_STATE(f, MLCM_REJ_VALUE, memcpy(m_->state + off, &nan, 8));
}

/* One field of the valid action `a` (status `s`) changed in the copy `b`
 * (`t`), and `want`. */
#define EXPECT_AFTER(want, copy, change, check) \
  do {                                          \
    copy;                                       \
    change;                                     \
    assert_int_equal(check, want);              \
  } while (0)
#define EXPECT_ACTION(want, change) EXPECT_AFTER(want, b = a, change, mlcm_action_check(&b, d, 77, 5))
#define EXPECT_STATUS(want, change) EXPECT_AFTER(want, t = s, change, mlcm_status_check(&t, d, 77, 3))

static void test_action_check(void **ctx) {
  fixture *f = *ctx;
  const mcp_domain *d = f->dom;
  mcplan_action_cmd_t a, b;
  mlcm_action_fill(&a, d, 77, 3, 5, 2);
  assert_true(a.n_params > 0);
  assert_int_equal(mlcm_action_check(&a, d, 77, 5), MLCM_ACCEPT);
  assert_int_equal(mlcm_action_check(&a, d, 78, 5), MLCM_REJ_DOMAIN);
  assert_int_equal(mlcm_action_check(&a, d, 77, 6), MLCM_REJ_CYCLE);
  assert_int_equal(mlcm_action_check(&a, d, 77, 4), MLCM_REJ_CYCLE);
  /* Every action names its planner (version 2): 0 or negative is none. */
  assert_int_equal(a.planner_id, 3);
  EXPECT_ACTION(MLCM_REJ_VALUE, b.planner_id = 0);
  EXPECT_ACTION(MLCM_REJ_VALUE, b.planner_id = -3);
  EXPECT_ACTION(MLCM_REJ_ACTION, b.action = (int16_t)d->n_actions);
  EXPECT_ACTION(MLCM_REJ_ACTION, b.action = -1);
  /* The index of one action with the parameters of another. */
  EXPECT_ACTION(MLCM_REJ_ACTION, b.action = 1);
  EXPECT_ACTION(MLCM_REJ_ACTION, b.params[0] += 0.01);
  EXPECT_ACTION(MLCM_REJ_VALUE, b.params[1] = NAN);
  EXPECT_ACTION(MLCM_REJ_VALUE, b.n_params = 9);
  EXPECT_ACTION(MLCM_REJ_ACTION, b.n_params = (int8_t)(a.n_params - 1));
  EXPECT_ACTION(MLCM_REJ_DOMAIN, mlcm_name_put(b.domain, "cassie"));
}

static void test_status_check(void **ctx) {
  fixture *f = *ctx;
  const mcp_domain *d = f->dom;
  mcp_planner_cfg pc;
  mcp_planner_cfg_default(&pc, MCP_PLANNER_MCDS);
  mcp_cycle_stats st = {
      .sim_seconds = 30, .rollouts = 12, .best_len = 3, .best_plan = {1}, .best_reward = 0.5};
  mlcm_pcounts c = {.rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)] = 4};
  mcplan_planner_status_t s, t;
  mlcm_status_fill(&s, d, &pc, 9, 77, 3, 3, 2, &st, 0.02, 1, &c);
  int n = mcplan_planner_status_t_encode(f->buf, 0, sizeof f->buf, &s);
  assert_int_equal(mlcm_status_parse(f->buf, n, &t), MLCM_ACCEPT);
  assert_int_equal(mlcm_status_check(&t, d, 77, 3), MLCM_ACCEPT);
  assert_int_equal(t.rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)], 4);
  assert_int_equal(t.best_plan[0], 1);
  assert_int_equal(mlcm_status_check(&t, d, 77, 4), MLCM_REJ_CYCLE);
  assert_int_equal(mlcm_status_check(&t, d, 76, 3), MLCM_REJ_DOMAIN);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.sim_seconds = NAN);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.wall_seconds = -1);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.end = MCP_END__COUNT);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.deadline_met = 2);
  /* Version 2: the planner's id (> 0), its counts of other planners and
   * injected faults (>= 0) are carried and checked. */
  assert_int_equal(t.planner_id, 3);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.planner_id = 0);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.other_planners = -1);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.faults[MLCM_FAULT_REORDER] = -1);
  EXPECT_STATUS(MLCM_REJ_VALUE, t.best_len = 65);
  EXPECT_STATUS(MLCM_REJ_ACTION, t.best_plan[2] = 99);
  EXPECT_STATUS(MLCM_REJ_ACTION, t.action = -3);
}

static void test_terrain_platforms(void **ctx) {
  fixture *f = *ctx;
  const mcplan_terrain_t *t = &f->terrain;
  assert_true(t->n_platforms > 10);
  assert_int_equal(mlcm_terrain_check(t), MLCM_ACCEPT);
  /* Each platform is level ground at its height; between two that do not
   * touch there is a gap. */
  for (int i = 0; i < t->n_platforms; i++) {
    double mid = 0.5 * (t->x0[i] + t->x1[i]);
    assert_true(fabs(mcp_world_ground(f->world, mid) - t->z[i]) < 1e-12);
    assert_true(fabs(mcp_world_ground(f->world, t->x0[i] + 1e-6) - t->z[i]) < 1e-12);
    assert_true(fabs(mcp_world_ground(f->world, t->x1[i] - 1e-6) - t->z[i]) < 1e-12);
    if (i > 0 && t->x0[i] > t->x1[i - 1] + 1e-6)
      assert_true(isnan(mcp_world_ground(f->world, 0.5 * (t->x0[i] + t->x1[i - 1]))));
  }
  /* The same world gives the same id; another seed another one. */
  mcp_world_cfg wc = {"biped2d", "gaps", 4, NULL};
  mcp_world *w2 = mcp_world_create(&wc, NULL, 0);
  mcplan_terrain_t *t2 = malloc(sizeof *t2);
  assert_true(mlcm_terrain_fill(t2, w2, "gaps", 4, 1) != t->terrain_id);
  assert_true(mlcm_terrain_fill(t2, f->world, "gaps", 3, 1) == t->terrain_id);
  double x03 = t2->x0[3];
  t2->x0[3] += 0.01;
  assert_int_equal(mlcm_terrain_check(t2), MLCM_REJ_VALUE);
  t2->x0[3] = x03;
  t2->z[0] = NAN;
  assert_int_equal(mlcm_terrain_check(t2), MLCM_REJ_VALUE);
  t2->z[0] = t->z[0];
  t2->n_platforms = 513;
  assert_int_equal(mlcm_terrain_check(t2), MLCM_REJ_VALUE);
  t2->n_platforms = t->n_platforms;
  assert_int_equal(mlcm_terrain_check(t2), MLCM_ACCEPT);
  /* The generator and seed are labels: the fingerprint is the lists'. */
  t2->terrain_seed = 4;
  mlcm_name_put(t2->kind, "measured");
  assert_int_equal(mlcm_terrain_check(t2), MLCM_ACCEPT);
  assert_true(mlcm_terrain_id(t2) == t->terrain_id);
  free(t2);
  mcp_world_free(w2);
}

static void test_names(void **ctx) {
  (void)ctx;
  uint8_t n[16];
  char out[17];
  mlcm_name_put(n, "a-very-long-name-indeed");
  mlcm_name_get(n, out);
  assert_string_equal(out, "a-very-long-name");
  n[2] = 0x1b;
  mlcm_name_get(n, out);
  assert_string_equal(out, "a-?ery-long-name");
  for (int r = 0; r < MLCM_REJ__COUNT; r++)
    assert_string_not_equal(mlcm_rej_name(MLCM_REJ_OF_SLOT(r)), "unknown");
}

/* Every test on a fresh fixture (setup, teardown above). */
#define WITH_FIXTURE(test) cmocka_unit_test_setup_teardown(test, setup, teardown)

int main(void) {
  const struct CMUnitTest tests[] = {
      WITH_FIXTURE(test_state_round_trip),
      WITH_FIXTURE(test_decode_rejects_bad_bytes),
      WITH_FIXTURE(test_state_check_rejects),
      WITH_FIXTURE(test_action_check),
      WITH_FIXTURE(test_status_check),
      WITH_FIXTURE(test_terrain_platforms),
      cmocka_unit_test(test_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
