/* The world node over memq:// with a scripted planner answering from inside
 * its state handler: it takes each cycle's action, keeps the first answer,
 * rejects wrong runs, past cycles, unknown actions, wrong parameters, NaN
 * and garbage, repeats the last action when nothing comes (a miss), and
 * allocates nothing while it runs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "lcm/msg.h"
#include "lcm/snode.h"
#include "mcplan/runtime.h"
#include "support/alloc.h"
#include "support/lcm.h"

/* The fake planner's id. */
#define FAKE_ID 9

typedef enum script {
  SCRIPT_ANSWER,  /* one good action (cycle-dependent) and a status */
  SCRIPT_HOSTILE, /* bad messages first, then the good one, then others */
  SCRIPT_SILENT   /* never answers */
} script;

typedef struct fake {
  tlcm_fake t;
  script how;
  int sent[64]; /* action sent for cycle c + 1, by c */
} fake;

static void send_action(fake *f) { tlcm_fake_send_action(&f->t); }

static void send_status(fake *f, int64_t run, int cycle, int action) {
  mcp_cycle_stats st = {.sim_seconds = 4.5, .rollouts = 3, .high_water = 10 + cycle, .end = MCP_END_POOL_FULL};
  tlcm_fake_send_status(&f->t, run, FAKE_ID, cycle, action, &st);
}

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  fake *f = user;
  int c = tlcm_fake_state(&f->t, rb);
  if (f->how == SCRIPT_SILENT) return;
  int64_t run = f->t.st.run_id;
  int good = (c * 7 + 1) % f->t.dom->n_actions;
  if (f->how == SCRIPT_HOSTILE) {
    mlcm_action_fill(&f->t.a, f->t.dom, run + 1, FAKE_ID, c + 1, good); /* another run */
    send_action(f);
    mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c, good); /* the past */
    send_action(f);
    mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c + 2, good); /* the future */
    send_action(f);
    mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c + 1, good);
    f->t.a.action = (int16_t)f->t.dom->n_actions; /* unknown index */
    send_action(f);
    mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c + 1, good);
    f->t.a.params[0] += 0.5; /* parameters of no action */
    send_action(f);
    mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c + 1, good);
    f->t.a.params[1] = NAN;
    send_action(f);
    lcm_publish(f->t.lcm, MLCM_CH_ACTION, "garbage", 7);
    lcm_publish(f->t.lcm, MLCM_CH_STATUS, "garbage", 7);
  }
  mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c + 1, good);
  send_action(f);
  f->sent[c] = good;
  send_status(f, run, c, good);
  if (f->how == SCRIPT_HOSTILE) {
    send_action(f); /* the same again: a duplicate */
    mlcm_action_fill(&f->t.a, f->t.dom, run, FAKE_ID, c + 1, (good + 1) % f->t.dom->n_actions);
    send_action(f);                   /* a second, different answer: the first stands */
    send_status(f, run, c + 5, good); /* a status for another cycle */
  }
}

typedef struct fixture {
  lcm_t *lcm;
  mlcm_snode *node;
  fake fk;
  char *trace;
  size_t trace_len;
  FILE *trace_f;
} fixture;

static int setup(void **ctx) {
  fixture *f = calloc(1, sizeof *f);
  f->lcm = lcm_create("memq://");
  assert_non_null(f->lcm);
  mlcm_snode_cfg cfg = tlcm_snode_cfg("flat", 3.0);
  cfg.resend = 1.0;
  f->trace_f = open_memstream(&f->trace, &f->trace_len);
  cfg.trace = f->trace_f;
  char why[256];
  f->node = mlcm_snode_create(&cfg, f->lcm, why, sizeof why);
  assert_non_null(f->node);
  f->fk.t.lcm = f->lcm;
  f->fk.t.dom = mcp_world_domain(mlcm_snode_world(f->node));
  lcm_subscribe(f->lcm, MLCM_CH_STATE, on_state, &f->fk);
  *ctx = f;
  return 0;
}

static int teardown(void **ctx) {
  fixture *f = *ctx;
  mlcm_snode_free(f->node);
  lcm_destroy(f->lcm);
  fclose(f->trace_f);
  free(f->trace);
  free(f);
  return 0;
}

/* A run of the 10 cycles, with these counts of actions and misses. */
static void check_run(const mlcm_sresult *res, int actions, int misses) {
  assert_int_equal(res->ep.cycles, 10);
  assert_int_equal(res->actions, actions);
  assert_int_equal(res->misses, misses);
}

static void test_runs_the_answers(void **ctx) {
  fixture *f = *ctx;
  f->fk.how = SCRIPT_ANSWER;
  test_alloc_counts t0 = test_alloc_get();
  mlcm_sresult res = tlcm_world_run(f->node, 0);
  /* Only the trace stream (libc, not counted) may allocate in the run. */
  assert_int_equal(test_alloc_since(t0), 0);
  check_run(&res, 10, 0);
  assert_int_equal(f->fk.t.states, 10);
  assert_int_equal(res.statuses, 10);
  assert_true(res.have_status && res.planner_kind == MCP_PLANNER_UCT);
  assert_true(fabs(res.ep.sim_seconds_per_cycle_mean - 4.5) < 1e-12);
  assert_int_equal(res.ep.pool_high_water, 19);
  assert_int_equal(res.ep.end_counts[MCP_END_POOL_FULL], 10);
  for (int r = 0; r < MLCM_REJ__COUNT; r++) assert_int_equal(res.rejected[r], 0);
  /* Each state reports the action the planner sent for its cycle. */
  int first = mcp_world_domain(mlcm_snode_world(f->node))->default_action;
  assert_int_equal(f->fk.t.exec[0], first);
  for (int c = 1; c < 10; c++) assert_int_equal(f->fk.t.exec[c], f->fk.sent[c - 1]);
  /* One trace row a cycle, with the planner's statistics of that cycle. */
  fflush(f->trace_f);
  int rows = 0;
  for (const char *p = f->trace; (p = strstr(p, ",pool_full,0,4.5000,3,")); p++) rows++;
  assert_int_equal(rows, 10);
}

static void test_rejects_hostile_messages(void **ctx) {
  fixture *f = *ctx;
  f->fk.how = SCRIPT_HOSTILE;
  mlcm_sresult res = tlcm_world_run(f->node, 0);
  check_run(&res, 10, 0);
  for (int c = 1; c < 10; c++) assert_int_equal(f->fk.t.exec[c], f->fk.sent[c - 1]);
  /* Per cycle: another run (domain), past and future and a second answer
   * (cycle), unknown index and wrong parameters (action), NaN (value),
   * garbage on two channels (decode), a status for another cycle (cycle). */
  assert_int_equal(res.rejected[MLCM_REJ_SLOT(MLCM_REJ_DOMAIN)], 10);
  assert_int_equal(res.rejected[MLCM_REJ_SLOT(MLCM_REJ_ACTION)], 20);
  assert_int_equal(res.rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)], 10);
  assert_int_equal(res.rejected[MLCM_REJ_SLOT(MLCM_REJ_DECODE)], 20);
  assert_int_equal(res.rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)], 40);
  assert_int_equal(res.duplicates, 10);
  assert_int_equal(res.statuses, 10);
}

static void test_silent_planner_means_misses(void **ctx) {
  fixture *f = *ctx;
  f->fk.how = SCRIPT_SILENT;
  mlcm_sresult res = tlcm_world_run(f->node, 0);
  check_run(&res, 0, 10);
  assert_int_equal(res.statuses, 0);
  assert_false(res.have_status);
  /* The first action runs throughout, and the world still walked. */
  int first = mcp_world_domain(mlcm_snode_world(f->node))->default_action;
  for (int c = 0; c < 10; c++) assert_int_equal(f->fk.t.exec[c], first);
  assert_true(res.ep.success);
  assert_true(res.ep.distance > 1.0);
}

static void test_stop_flag_ends_the_run(void **ctx) {
  fixture *f = *ctx;
  f->fk.how = SCRIPT_ANSWER;
  mlcm_sresult res = tlcm_world_run(f->node, 1);
  assert_int_equal(res.ep.cycles, 0);
  assert_false(res.ep.success);
}

/* Every test on a fresh fixture (setup, teardown above). */
#define WITH_FIXTURE(test) cmocka_unit_test_setup_teardown(test, setup, teardown)

int main(void) {
  const struct CMUnitTest tests[] = {
      WITH_FIXTURE(test_runs_the_answers),
      WITH_FIXTURE(test_rejects_hostile_messages),
      WITH_FIXTURE(test_silent_planner_means_misses),
      WITH_FIXTURE(test_stop_flag_ends_the_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
