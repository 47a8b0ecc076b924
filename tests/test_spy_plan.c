/* The plan message (planner_plan_t) and what it is made from: the
 * planner's read-only view of its best plan's states (no simulation, no
 * allocation, plans unchanged), the path the message carries (the same
 * bodies the plan's actions reach when simulated again), and every kind of
 * malformed plan message rejected with its reason. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "lcm/msg.h"
#include "lcm/plan.h"
#include "mcplan/planner.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"
#include "support/alloc.h"
#include "support/world.h"

typedef struct fixture {
  tworld tw; /* biped2d gaps: the world, its domain, the start state */
  mcp_planner_cfg pc;
  void *pbuf, *tmp;
  mcp_planner *planner;
  mcp_cycle_stats st;
  int action;
  const void *states[MCPLAN_PLANNER_PLAN_T_MAX_POINTS];
  int n_states;
  mcplan_planner_plan_t m, m2;
  uint8_t buf[8192];
} fixture;

static mcp_planner *make_planner(const mcp_domain *d, mcp_planner_kind k,
                                 mcp_planner_cfg *pc, void **buf) {
  mcp_planner_cfg_default(pc, k);
  pc->budget = 10;
  pc->seed = 5;
  size_t need = mcp_planner_size(pc, d);
  *buf = need ? aligned_alloc(64, (need + 63) / 64 * 64) : NULL;
  return mcp_planner_init(pc, d, *buf, need, NULL);
}

static int setup(void **ctx) {
  fixture *f = calloc(1, sizeof *f);
  assert_int_equal(tworld_open(&f->tw, "gaps", 7), 0);
  f->tmp = aligned_alloc(64, TWORLD_STATE_BYTES);
  f->planner = make_planner(f->tw.dom, MCP_PLANNER_MCDS, &f->pc, &f->pbuf);
  assert_non_null(f->planner);
  assert_int_equal(mcp_planner_plan(f->planner, f->tw.state, f->tw.dom->default_action,
                                    NULL, &f->action, &f->st),
                   MCP_OK);
  f->n_states = mcp_planner_plan_states(f->planner, f->st.best_plan, f->st.best_len,
                                        f->states, MCPLAN_PLANNER_PLAN_T_MAX_POINTS);
  mlcm_plan_src src = {f->tw.dom, &f->pc, 77, 1234, 0, f->tw.state,
                       f->tw.dom->default_action, f->action, &f->st, f->states,
                       f->n_states, 0.01, 1, 5};
  mlcm_plan_fill(&f->m, &src);
  *ctx = f;
  return 0;
}

static int teardown(void **ctx) {
  fixture *f = *ctx;
  mcp_planner_stop(f->planner);
  free(f->pbuf);
  tworld_free(&f->tw);
  free(f->tmp);
  free(f);
  return 0;
}

/* The states are the plan's: simulating its actions again from the
 * prediction reaches the same bodies, segment by segment. */
static void test_states_are_the_plans(void **ctx) {
  fixture *f = *ctx;
  const mcp_domain *d = f->tw.dom;
  assert_true(f->st.best_len > 0);
  assert_int_equal(f->n_states, f->st.best_len + 1);
  /* states[0] is the prediction: the state now, one cycle on. */
  memcpy(f->tmp, f->tw.state, d->state_size);
  mcp_features acc;
  memset(&acc, 0, sizeof acc);
  assert_int_equal(d->advance(d->ctx, f->tmp, d->default_action, d->cycle, &acc), MCP_OK);
  assert_memory_equal(f->tmp, f->states[0], d->state_size);
  for (int k = 0; k < f->st.best_len; k++) {
    memset(&acc, 0, sizeof acc);
    int rc = d->advance(d->ctx, f->tmp, f->st.best_plan[k], d->cycle, &acc);
    assert_int_equal(rc, MCP_OK);
    assert_memory_equal(f->tmp, f->states[k + 1], d->state_size);
    if (acc.terminal) break;
  }
  /* Asking for fewer gives the first ones; a plan the tree does not hold
   * stops where it leaves the tree. */
  const void *few[3];
  assert_int_equal(mcp_planner_plan_states(f->planner, f->st.best_plan, f->st.best_len, few, 3), 3);
  assert_ptr_equal(few[2], f->states[2]);
  assert_int_equal(mcp_planner_plan_states(f->planner, NULL, 0, few, 3), 1);
  int bogus[2] = {f->st.best_plan[0], -1};
  assert_int_equal(mcp_planner_plan_states(f->planner, bogus, 2, few, 3), 2);
}

/* The message carries the path in the body's positions, point 0 the
 * prediction, the robot now from the state, and the search's summary. */
static void test_fill_carries_the_path(void **ctx) {
  fixture *f = *ctx;
  const mcp_domain *d = f->tw.dom;
  const mcplan_planner_plan_t *m = &f->m;
  assert_int_equal(m->plan_len, f->st.best_len);
  assert_int_equal(m->n_points, f->st.best_len + 1);
  mcp_obs o;
  for (int k = 0; k < m->n_points; k++) {
    d->observe(d->ctx, f->states[k], &o);
    assert_true(m->px[k] == o.x && m->pz[k] == o.z && m->py[k] == 0 && m->ptime[k] == o.t);
  }
  d->observe(d->ctx, f->tw.state, &o);
  assert_true(m->x == o.x && m->z == o.z && m->t == o.t);
  assert_true(m->foot_x[1] == o.foot[1][0] && m->foot_z[0] == o.foot[0][2]);
  /* Forward: the walk goes along +x. */
  assert_true(m->px[0] > m->x);
  assert_true(m->px[m->n_points - 1] > m->px[0]);
  assert_int_equal(m->rollouts, f->st.rollouts);
  assert_int_equal(m->falls, f->st.falls);
  assert_true(m->falls >= 0 && m->falls <= m->rollouts);
  assert_int_equal(m->n_actions, d->n_actions);
  assert_true(mlcm_name_eq(m->action_names + 16 * 3, d->action_names[3]));
  assert_int_equal(m->action, f->action);
  assert_true(m->sim_seconds == f->st.sim_seconds && m->budget == 10);
  assert_int_equal(mlcm_plan_check(m, d), MLCM_ACCEPT);
  assert_int_equal(mlcm_plan_check(m, NULL), MLCM_ACCEPT);
}

static void test_round_trip(void **ctx) {
  fixture *f = *ctx;
  int n = mcplan_planner_plan_t_encode(f->buf, 0, sizeof f->buf, &f->m);
  assert_true(n > 0 && n <= mlcm_msg_max_encoded());
  assert_int_equal(mlcm_plan_parse(f->buf, n, &f->m2), MLCM_ACCEPT);
  assert_memory_equal(&f->m2, &f->m, sizeof f->m);
  /* Truncated anywhere, one byte too many, or another type. */
  for (int k = 0; k < n; k += 97) assert_int_equal(mlcm_plan_parse(f->buf, k, &f->m2), MLCM_REJ_DECODE);
  assert_int_equal(mlcm_plan_parse(f->buf, n + 1, &f->m2), MLCM_REJ_DECODE);
  mcplan_planner_status_t s;
  memset(&s, 0, sizeof s);
  int ns = mcplan_planner_status_t_encode(f->buf, 0, sizeof f->buf, &s);
  assert_int_equal(mlcm_plan_parse(f->buf, ns, &f->m2), MLCM_REJ_DECODE);
}

/* Each kind of malformed plan, rejected with its reason. */
static void test_rejects_malformed(void **ctx) {
  fixture *f = *ctx;
  const mcp_domain *d = f->tw.dom;
  mcplan_planner_plan_t *m = &f->m2;
#define REJ(reason, change)                            \
  do {                                                 \
    *m = f->m;                                         \
    change;                                            \
    assert_int_equal(mlcm_plan_check(m, d), (reason)); \
  } while (0)
  REJ(MLCM_ACCEPT, (void)0);
  REJ(MLCM_REJ_DOMAIN, mlcm_name_put(m->domain, "cassie"));
  REJ(MLCM_REJ_VALUE, m->domain[0] = 0);
  REJ(MLCM_REJ_VALUE, m->domain[3] = 0x07);
  REJ(MLCM_REJ_VALUE, m->run_id = 0);
  REJ(MLCM_REJ_VALUE, m->cycle = -1);
  REJ(MLCM_REJ_VALUE, m->t = NAN);
  REJ(MLCM_REJ_VALUE, m->x = INFINITY);
  REJ(MLCM_REJ_VALUE, m->foot_z[1] = NAN);
  REJ(MLCM_REJ_VALUE, m->period = 0);
  REJ(MLCM_REJ_VALUE, m->px[1] = NAN);
  REJ(MLCM_REJ_VALUE, m->ptime[1] = NAN);
  REJ(MLCM_REJ_VALUE, m->ptime[2] = m->ptime[1]);
  REJ(MLCM_REJ_VALUE, m->ptime[0] = m->t);
  REJ(MLCM_REJ_VALUE, m->ptime[MCPLAN_PLANNER_PLAN_T_MAX_POINTS - 1] = 1);
  REJ(MLCM_REJ_VALUE, m->pz[m->n_points - 1] = -INFINITY);
  REJ(MLCM_REJ_VALUE, m->n_points = (int16_t)(m->plan_len + 2));
  REJ(MLCM_REJ_VALUE, m->n_points = (int16_t)m->plan_len);
  REJ(MLCM_REJ_VALUE, m->plan_len = 65);
  REJ(MLCM_REJ_VALUE, m->plan_len = -1);
  REJ(MLCM_REJ_VALUE, m->px[MCPLAN_PLANNER_PLAN_T_MAX_POINTS - 1] = 1);
  REJ(MLCM_REJ_VALUE, m->plan[MCPLAN_PLANNER_PLAN_T_MAX_PLAN - 1] = 1);
  REJ(MLCM_REJ_VALUE, m->falls = m->rollouts + 1);
  REJ(MLCM_REJ_VALUE, m->rollouts = -1);
  REJ(MLCM_REJ_VALUE, m->planner = MCP_PLANNER__COUNT);
  REJ(MLCM_REJ_VALUE, m->end = 4);
  REJ(MLCM_REJ_VALUE, m->deadline_met = 2);
  REJ(MLCM_REJ_VALUE, m->plan_falls = -1);
  REJ(MLCM_REJ_VALUE, m->wall_seconds = -1);
  REJ(MLCM_REJ_VALUE, m->best_reward = NAN);
  REJ(MLCM_REJ_VALUE, m->n_actions = 0);
  REJ(MLCM_REJ_VALUE, m->n_actions = 17);
  REJ(MLCM_REJ_VALUE, m->action_names[16 * d->n_actions] = 'x');
  REJ(MLCM_REJ_DOMAIN, m->action_names[16 * 2] = 'X');
  REJ(MLCM_REJ_DOMAIN, (m->n_actions = (int8_t)(d->n_actions - 1),
                        memset(m->action_names + 16 * (d->n_actions - 1), 0, 16)));
  REJ(MLCM_REJ_ACTION, m->plan[0] = (int16_t)d->n_actions);
  REJ(MLCM_REJ_ACTION, m->plan[0] = -1);
  REJ(MLCM_REJ_ACTION, m->executing = (int16_t)d->n_actions);
  REJ(MLCM_REJ_ACTION, m->action = -1);
  /* No path at all is a plan message too (a blind planner). */
  REJ(MLCM_ACCEPT, (m->n_points = 0, memset(m->px, 0, sizeof m->px),
                    memset(m->ptime, 0, sizeof m->ptime),
                    memset(m->py, 0, sizeof m->py), memset(m->pz, 0, sizeof m->pz)));
#undef REJ
}

/* Looking at the plan changes nothing: a planner asked for its states every
 * cycle plans exactly as one never asked; and neither the query nor filling
 * and encoding the message allocates. */
static void test_query_changes_nothing(void **ctx) {
  fixture *f = *ctx;
  const mcp_domain *d = f->tw.dom;
  mcp_planner_cfg pc;
  void *b1, *b2;
  mcp_planner *p1 = make_planner(d, MCP_PLANNER_MCDS, &pc, &b1);
  mcp_planner *p2 = make_planner(d, MCP_PLANNER_MCDS, &pc, &b2);
  assert_non_null(p1);
  assert_non_null(p2);
  void *s = aligned_alloc(64, 4096);
  mcp_world_start(f->tw.world, s);
  mcp_rng rng;
  mcp_rng_seed(&rng, 3);
  int exec = d->default_action;
  for (int c = 0; c < 8; c++) {
    mcp_cycle_stats st1, st2;
    int a1, a2;
    assert_int_equal(mcp_planner_plan(p1, s, exec, NULL, &a1, &st1), MCP_OK);
    test_alloc_counts before = test_alloc_get();
    int n = mcp_planner_plan_states(p1, st1.best_plan, st1.best_len, f->states,
                                    MCPLAN_PLANNER_PLAN_T_MAX_POINTS);
    mlcm_plan_src src = {d, &pc, 77, 1234, c, s, exec, a1, &st1, f->states, n, 0, 1, 5};
    mlcm_plan_fill(&f->m, &src);
    int len = mcplan_planner_plan_t_encode(f->buf, 0, sizeof f->buf, &f->m);
    assert_int_equal(test_alloc_since(before), 0);
    assert_true(len > 0);
    assert_int_equal(mlcm_plan_check(&f->m, d), MLCM_ACCEPT);
    assert_int_equal(mcp_planner_plan(p2, s, exec, NULL, &a2, &st2), MCP_OK);
    assert_int_equal(a1, a2);
    assert_memory_equal(&st1, &st2, offsetof(mcp_cycle_stats, wall_seconds));
    assert_int_equal(st1.best_len, st2.best_len);
    assert_memory_equal(st1.best_plan, st2.best_plan, sizeof st1.best_plan);
    mcp_features acc;
    memset(&acc, 0, sizeof acc);
    if (mcp_world_cycle(f->tw.world, s, exec, 0.0, &rng, &acc, 0, NULL, NULL) != MCP_OK ||
        acc.terminal)
      break;
    exec = a1;
  }
  mcp_planner_stop(p1);
  mcp_planner_stop(p2);
  free(b1);
  free(b2);
  free(s);
}

/* The blind planner keeps no tree: no path, a valid message all the same. */
static void test_blind_has_no_path(void **ctx) {
  fixture *f = *ctx;
  mcp_planner_cfg pc;
  void *b;
  mcp_planner *p = make_planner(f->tw.dom, MCP_PLANNER_BLIND, &pc, &b);
  assert_non_null(p);
  mcp_cycle_stats st;
  int a;
  assert_int_equal(mcp_planner_plan(p, f->tw.state, 0, NULL, &a, &st), MCP_OK);
  int n = mcp_planner_plan_states(p, st.best_plan, st.best_len, f->states, 65);
  assert_int_equal(n, 0);
  mlcm_plan_src src = {f->tw.dom, &pc, 77, 1234, 0, f->tw.state, 0, a, &st, f->states, n, 0, 1, 5};
  mlcm_plan_fill(&f->m2, &src);
  assert_int_equal(f->m2.n_points, 0);
  assert_int_equal(mlcm_plan_check(&f->m2, f->tw.dom), MLCM_ACCEPT);
  mcp_planner_stop(p);
  free(b);
}

/* Every test on a fresh fixture (setup, teardown above). */
#define WITH_FIXTURE(test) cmocka_unit_test_setup_teardown(test, setup, teardown)

int main(void) {
  const struct CMUnitTest tests[] = {
      WITH_FIXTURE(test_states_are_the_plans),
      WITH_FIXTURE(test_fill_carries_the_path),
      WITH_FIXTURE(test_round_trip),
      WITH_FIXTURE(test_rejects_malformed),
      WITH_FIXTURE(test_query_changes_nothing),
      WITH_FIXTURE(test_blind_has_no_path),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
