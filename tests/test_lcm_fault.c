/* Faults a network has, over memq:// (LCM's in-process transport):
 *   the injector itself: off is a plain subscription; drops, delays,
 *     duplicates and reorders are seeded (the same seed hits the same
 *     messages), counted, keep the order they promise and allocate
 *     nothing;
 *   the world under them (a scripted planner answering from inside its
 *     state handler): it holds the last action when none arrives in time
 *     and never applies an action meant for another cycle (late, reordered
 *     or repeated), in lockstep and in real time;
 *   the planner under them: never two plans for one state (duplicated,
 *     reordered states), no allocation while running;
 *   two planners: the world follows one (the first to answer, or the one
 *     named), ignores and counts the other, lets a silent one go after
 *     switch_after cycles and then follows the other, never taking one
 *     cycle's answer from two; a planner notes another's status. */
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

#include "lcm/fault.h"
#include "lcm/msg.h"
#include "lcm/pnode.h"
#include "lcm/snode.h"
#include "lcm/terrain.h"
#include "mcplan/runtime.h"
#include "support/alloc.h"
#include "support/lcm.h"
#include "support/world.h"

/* ---- The injector alone ---------------------------------------------- */

typedef struct sink {
  int n;
  int seq[4096];                 /* the first int of each message delivered, in order */
  int counts[MLCM_FAULT__COUNT]; /* the injector's, at the end */
} sink;

static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  sink *s = user;
  int v;
  assert_true(rb->data_size == 64);
  memcpy(&v, rb->data, sizeof v);
  if (s->n < 4096) s->seq[s->n] = v;
  s->n++;
}

/* `count` messages of 64 bytes numbered 0.. through an injector with
 * `cfg`, each followed by a pump; then pumped until nothing is held. */
static void run_injector(const mlcm_fault_cfg *cfg, int count, sink *out) {
  lcm_t *lcm = lcm_create("memq://");
  assert_non_null(lcm);
  char why[128];
  mlcm_fault *f = mlcm_fault_create(cfg, lcm, 'x', why, sizeof why);
  assert_non_null(f);
  memset(out, 0, sizeof *out);
  assert_non_null(mlcm_fault_subscribe(f, "X", on_msg, out));
  uint8_t msg[64] = {0};
  for (int k = 0; k < count; k++) {
    memcpy(msg, &k, sizeof k);
    lcm_publish(lcm, "X", msg, sizeof msg);
    assert_int_equal(mlcm_fault_pump(f, 0), 0);
  }
  for (int k = 0; k < 400 && mlcm_fault_in_flight(f); k++) mlcm_fault_pump(f, 0.01);
  assert_int_equal(mlcm_fault_in_flight(f), 0);
  memcpy(out->counts, mlcm_fault_counts(f), sizeof out->counts);
  mlcm_fault_free(f);
  lcm_destroy(lcm);
}

static void test_off_passes_everything(void **ctx) {
  (void)ctx;
  mlcm_fault_cfg cfg = {.seed = 1};
  assert_false(mlcm_fault_on(&cfg));
  static sink s;
  run_injector(&cfg, 500, &s);
  assert_int_equal(s.n, 500);
  for (int k = 0; k < 500; k++) assert_int_equal(s.seq[k], k);
  for (int k = 0; k < MLCM_FAULT__COUNT; k++) assert_int_equal(s.counts[k], 0);
}

static void test_drops_are_seeded_and_counted(void **ctx) {
  (void)ctx;
  mlcm_fault_cfg cfg = {.drop = 0.2, .seed = 5};
  static sink a, b, other;
  run_injector(&cfg, 2000, &a);
  /* Every message either delivered (in order) or counted as dropped. */
  assert_int_equal(a.n + a.counts[MLCM_FAULT_DROP], 2000);
  for (int k = 1; k < a.n; k++) assert_true(a.seq[k] > a.seq[k - 1]);
  /* About a fifth: 400 expected, sd 18. */
  assert_true(a.counts[MLCM_FAULT_DROP] > 320 && a.counts[MLCM_FAULT_DROP] < 480);
  /* The same seed hits the same messages; another seed others. */
  run_injector(&cfg, 2000, &b);
  assert_int_equal(a.n, b.n);
  assert_memory_equal(a.seq, b.seq, sizeof(int) * (size_t)a.n);
  cfg.seed = 6;
  run_injector(&cfg, 2000, &other);
  assert_true(other.n != a.n || memcmp(other.seq, a.seq, sizeof(int) * (size_t)a.n));
}

static void test_duplicates_follow_their_original(void **ctx) {
  (void)ctx;
  mlcm_fault_cfg cfg = {.dup = 0.3, .seed = 2};
  static sink s;
  run_injector(&cfg, 1000, &s);
  assert_int_equal(s.n, 1000 + s.counts[MLCM_FAULT_DUP]);
  assert_true(s.counts[MLCM_FAULT_DUP] > 240 && s.counts[MLCM_FAULT_DUP] < 360);
  /* Non-decreasing, each value once or twice in a row. */
  for (int k = 1; k < s.n; k++) assert_true(s.seq[k] == s.seq[k - 1] || s.seq[k] == s.seq[k - 1] + 1);
}

static void test_reorder_swaps_with_the_next(void **ctx) {
  (void)ctx;
  mlcm_fault_cfg cfg = {.reorder = 1.0, .seed = 3};
  static sink s;
  run_injector(&cfg, 9, &s);
  /* Every message is held when nothing is: pairs swap; the last waits out
   * MLCM_FAULT_HOLD and comes anyway. */
  int want[9] = {1, 0, 3, 2, 5, 4, 7, 6, 8};
  assert_int_equal(s.n, 9);
  assert_memory_equal(s.seq, want, sizeof want);
  assert_int_equal(s.counts[MLCM_FAULT_REORDER], 5);
  /* With a delay too: the same order, later. */
  cfg.delay = 0.02;
  run_injector(&cfg, 9, &s);
  assert_int_equal(s.n, 9);
  assert_memory_equal(s.seq, want, sizeof want);
}

static void test_delay_holds_messages_back(void **ctx) {
  (void)ctx;
  lcm_t *lcm = lcm_create("memq://");
  mlcm_fault_cfg cfg = {.delay = 0.08, .seed = 1};
  char why[128];
  mlcm_fault *f = mlcm_fault_create(&cfg, lcm, 'x', why, sizeof why);
  assert_non_null(f);
  static sink s;
  memset(&s, 0, sizeof s);
  mlcm_fault_subscribe(f, "X", on_msg, &s);
  uint8_t msg[64] = {0};
  test_alloc_counts t0 = test_alloc_get();
  double t = mcp_clock_monotonic_now(NULL);
  for (int k = 0; k < 3; k++) {
    memcpy(msg, &k, sizeof k);
    lcm_publish(lcm, "X", msg, sizeof msg);
  }
  mlcm_fault_pump(f, 0.02);
  assert_int_equal(s.n, 0);
  assert_int_equal(mlcm_fault_in_flight(f), 3);
  /* A pump waits for the first to come due (not its whole timeout). */
  while (s.n < 3 && mcp_clock_monotonic_now(NULL) - t < 1.0) mlcm_fault_pump(f, 1.0);
  double took = mcp_clock_monotonic_now(NULL) - t;
  assert_int_equal(s.n, 3);
  assert_true(took >= 0.08 && took < 0.3);
  for (int k = 0; k < 3; k++) assert_int_equal(s.seq[k], k);
  assert_int_equal(mlcm_fault_counts(f)[MLCM_FAULT_DELAY], 3);
  /* (memq:// allocates inside liblcm, which is not counted.) */
  assert_int_equal(test_alloc_since(t0), 0);
  /* A full queue drops and counts. */
  for (int k = 0; k < MLCM_FAULT_QUEUE + 5; k++) lcm_publish(lcm, "X", msg, sizeof msg);
  mlcm_fault_pump(f, 0);
  assert_int_equal(mlcm_fault_counts(f)[MLCM_FAULT_OVERFLOW], 5);
  mlcm_fault_free(f);
  lcm_destroy(lcm);
  /* Bad settings are refused. */
  cfg.drop = 1.5;
  assert_null(mlcm_fault_create(&cfg, NULL, 'x', why, sizeof why));
}

/* ---- The world under faults and several planners --------------------- */

/* A scripted planner (or two) answering each state from its handler. */
typedef struct fake {
  tlcm_fake t;
  int64_t ids[2];     /* the planners answering (0: none) */
  int silent_from[2]; /* planner k answers states of cycles below this */
  int sent[2][64];    /* action planner k sent for cycle c + 1, by c */
} fake;

static void fake_send(fake *f, int k, int64_t run, int c, int action) {
  const mcp_domain *d = f->t.dom;
  mlcm_action_fill(&f->t.a, d, run, f->ids[k], c + 1, action);
  tlcm_fake_send_action(&f->t);
  /* Whose status the world kept (sim_seconds); its plan: the action,
   * then the next three of the table. */
  mcp_cycle_stats st = {.sim_seconds = 1.0 + k, .best_len = 4};
  for (int j = 0; j < 4; j++) st.best_plan[j] = (action + j) % d->n_actions;
  tlcm_fake_send_status(&f->t, run, f->ids[k], c, action, &st);
}

static void fake_on_state(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  fake *f = user;
  int c = tlcm_fake_state(&f->t, rb);
  for (int k = 0; k < 2; k++) {
    if (!f->ids[k] || c >= f->silent_from[k]) continue;
    /* A different action each cycle and each planner: what ran says who
     * sent it for which cycle. */
    int a = (c * 7 + 1 + 3 * k) % f->t.dom->n_actions;
    f->sent[k][c] = a;
    fake_send(f, k, f->t.st.run_id, c, a);
    /* And the last cycle's answer again, late (a stale duplicate). */
    if (c > 0) fake_send(f, k, f->t.st.run_id, c - 1, f->sent[k][c - 1]);
  }
}

typedef struct wrig {
  lcm_t *lcm;
  mlcm_snode *node;
  fake fk;
  char notes[4096];
  size_t notes_len;
} wrig;

static void on_note(void *user, int cycle_line, const char *text) {
  wrig *w = user;
  if (cycle_line) return;
  int n = snprintf(w->notes + w->notes_len, sizeof w->notes - w->notes_len, "%s\n", text);
  if (n > 0 && w->notes_len + (size_t)n < sizeof w->notes) w->notes_len += (size_t)n;
}

static int on_miss_plan; /* for the next wrig_open */

static wrig *wrig_open(int lockstep, const mlcm_fault_cfg *fault, int64_t follow,
                       int switch_after) {
  wrig *w = calloc(1, sizeof *w);
  assert_non_null(w);
  w->lcm = lcm_create("memq://");
  assert_non_null(w->lcm);
  mlcm_snode_cfg cfg;
  mlcm_snode_cfg_default(&cfg);
  cfg.lockstep = lockstep;
  cfg.lockstep_timeout = 0.05;
  cfg.status_wait = 0.02;
  cfg.opts.world.terrain = "flat";
  cfg.opts.episode.duration = 6.0; /* 20 cycles */
  cfg.follow_planner = follow;
  cfg.switch_after = switch_after;
  cfg.log = on_note;
  cfg.log_user = w;
  cfg.on_miss_plan = on_miss_plan;
  if (fault) cfg.lcm.fault = *fault;
  char why[256];
  w->node = mlcm_snode_create(&cfg, w->lcm, why, sizeof why);
  if (!w->node) fail_msg("world node: %s", why);
  w->fk.t.lcm = w->lcm;
  w->fk.t.dom = mcp_world_domain(mlcm_snode_world(w->node));
  w->fk.ids[0] = 9;
  w->fk.silent_from[0] = w->fk.silent_from[1] = 1000;
  memset(w->fk.sent, 0xff, sizeof w->fk.sent); /* -1: nothing sent */
  lcm_subscribe(w->lcm, MLCM_CH_STATE, fake_on_state, &w->fk);
  return w;
}

static void wrig_close(wrig *w) {
  mlcm_snode_free(w->node);
  lcm_destroy(w->lcm);
  free(w);
}

/* Every cycle ran either what planner k sent for it or, when nothing came
 * in time, what ran the cycle before (the first action at cycle 0):
 * nothing meant for another cycle ever runs. Returns the cycles that ran
 * what planner k sent for them. */
static int check_held_or_answered(const fake *f, int cycles, int k) {
  int answered = 0;
  assert_int_equal(f->t.exec[0], f->t.dom->default_action);
  for (int c = 1; c < cycles; c++) {
    int own = f->t.exec[c] == f->sent[k][c - 1];
    int held = f->t.exec[c] == f->t.exec[c - 1];
    if (!own && !held)
      fail_msg("cycle %d ran %d: neither the answer for it (%d) nor the last (%d)", c,
               f->t.exec[c], f->sent[k][c - 1], f->t.exec[c - 1]);
    answered += own;
  }
  return answered;
}

/* No answer ever ran: the first action throughout the 20 cycles. */
static void check_first_throughout(const fake *f) {
  for (int c = 0; c < 20; c++) assert_int_equal(f->t.exec[c], f->t.dom->default_action);
}

static void test_world_drops_hold_the_last_action(void **ctx) {
  (void)ctx;
  wrig *w = wrig_open(1, &(mlcm_fault_cfg){.drop = 0.3, .reorder = 0.2, .dup = 0.2, .seed = 4},
                      0, 3);
  test_alloc_counts t0 = test_alloc_get();
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  assert_int_equal(test_alloc_since(t0), 0);
  assert_int_equal(res.ep.cycles, 20);
  assert_int_equal(res.actions + res.misses, 20);
  assert_true(res.misses >= 2 && res.actions >= 8);
  assert_true(res.faults[MLCM_FAULT_DROP] > 0 && res.faults[MLCM_FAULT_DUP] > 0 &&
              res.faults[MLCM_FAULT_REORDER] > 0);
  check_held_or_answered(&w->fk, 20, 0);
  /* The late duplicates and reordered answers were seen and not used. */
  assert_true(res.duplicates + res.rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)] >= 10);
  wrig_close(w);
}

static void test_world_late_actions_never_apply(void **ctx) {
  (void)ctx;
  /* Later than the lockstep wait: each answer arrives during the next
   * cycle, for the cycle before; all held, none applied. */
  wrig *w = wrig_open(1, &(mlcm_fault_cfg){.delay = 0.08, .seed = 1}, 0, 0);
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  assert_int_equal(res.ep.cycles, 20);
  assert_int_equal(res.actions, 0);
  assert_int_equal(res.misses, 20);
  check_first_throughout(&w->fk);
  assert_true(res.rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)] >= 15);
  wrig_close(w);
}

static void test_world_real_time_delays(void **ctx) {
  (void)ctx;
  /* Real time (0.3 s cycles): 0.1 s late still makes the boundary... */
  mlcm_fault_cfg fc = {.delay = 0.1, .seed = 1};
  wrig *w = wrig_open(0, &fc, 0, 0);
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  assert_int_equal(res.actions, 20);
  assert_int_equal(check_held_or_answered(&w->fk, 20, 0), 19);
  wrig_close(w);
  /* ...0.35 s late never does: the first action throughout. */
  fc.delay = 0.35;
  w = wrig_open(0, &fc, 0, 0);
  res = tlcm_world_run(w->node, 0);
  assert_int_equal(res.actions, 0);
  assert_int_equal(res.misses, 20);
  check_first_throughout(&w->fk);
  wrig_close(w);
}

static void test_world_follows_the_first_planner(void **ctx) {
  (void)ctx;
  wrig *w = wrig_open(1, NULL, 0, 3);
  w->fk.ids[1] = 10; /* answers right after planner 9, every cycle */
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  assert_int_equal(res.actions, 20);
  assert_int_equal(check_held_or_answered(&w->fk, 20, 0), 19);
  assert_int_equal(res.followed_planner, 9);
  assert_int_equal(res.planners_seen, 2);
  assert_int_equal(res.planner_switches, 0);
  /* Its fresh answer and its late repeat each cycle (19 repeats). */
  assert_int_equal(res.actions_ignored_other_planner, 20 + 19);
  /* Its fresh statuses (the late ones are for another cycle: rejected). */
  assert_int_equal(res.statuses_ignored_other_planner, 20);
  /* The statistics are planner 9's (1 simulated s), not 10's. */
  assert_true(fabs(res.ep.sim_seconds_per_cycle_mean - 1.0) < 1e-12);
  assert_non_null(strstr(w->notes, "following planner 9 from cycle 1"));
  assert_non_null(strstr(w->notes, "WARNING: another planner (id 10)"));
  /* Said once, not once a cycle. */
  assert_null(strstr(strstr(w->notes, "WARNING") + 1, "WARNING"));
  wrig_close(w);
}

static void test_world_follows_the_named_planner(void **ctx) {
  (void)ctx;
  wrig *w = wrig_open(1, NULL, 10, 3);
  w->fk.ids[1] = 10;
  w->fk.silent_from[1] = 12; /* and the named one falls silent: never switched */
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  assert_int_equal(check_held_or_answered(&w->fk, 20, 1), 12);
  assert_int_equal(res.followed_planner, 10);
  assert_int_equal(res.planner_switches, 0);
  assert_int_equal(res.actions, 12);
  assert_int_equal(res.misses, 8);
  assert_true(fabs(res.ep.sim_seconds_per_cycle_mean - 2.0) < 1e-12);
  assert_non_null(strstr(w->notes, "(--follow-planner) only"));
  wrig_close(w);
}

static void test_world_switches_after_silence(void **ctx) {
  (void)ctx;
  wrig *w = wrig_open(1, NULL, 0, 2);
  w->fk.ids[1] = 10;
  w->fk.silent_from[0] = 5; /* planner 9 answers states 0-4, then dies */
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  const fake *f = &w->fk;
  /* Cycles 1-5 ran 9's answers; 6 and 7 nothing new (9 silent for the
   * answers to states 5 and 6: two cycles); from the answer to state 7
   * on, 10's: every cycle one planner's answer or the last one held. */
  for (int c = 1; c <= 5; c++) assert_int_equal(f->t.exec[c], f->sent[0][c - 1]);
  assert_int_equal(f->t.exec[6], f->t.exec[5]);
  assert_int_equal(f->t.exec[7], f->t.exec[5]);
  for (int c = 8; c < 20; c++) assert_int_equal(f->t.exec[c], f->sent[1][c - 1]);
  assert_int_equal(res.followed_planner, 10);
  assert_int_equal(res.planner_switches, 1);
  assert_int_equal(res.misses, 2);
  assert_non_null(strstr(w->notes, "planner 9 has not answered for 2 cycles; from cycle 8"));
  assert_non_null(strstr(w->notes, "following planner 10 from cycle 8"));
  wrig_close(w);
}

static void test_world_runs_the_plan_on_a_miss(void **ctx) {
  (void)ctx;
  /* --on-miss plan: planner 9 answers states 0-4, then falls silent. The
   * world runs its last plan's next steps (cycles 6, 7, 8: plan[1..3] of
   * the status of cycle 4), then holds the last of them. */
  on_miss_plan = 1;
  wrig *w = wrig_open(1, NULL, 0, 0);
  on_miss_plan = 0;
  w->fk.silent_from[0] = 5;
  mlcm_sresult res = tlcm_world_run(w->node, 0);
  const fake *f = &w->fk;
  int n = f->t.dom->n_actions, a4 = f->sent[0][4];
  for (int c = 1; c <= 5; c++) assert_int_equal(f->t.exec[c], f->sent[0][c - 1]);
  for (int k = 1; k <= 3; k++) assert_int_equal(f->t.exec[5 + k], (a4 + k) % n);
  for (int c = 9; c < 20; c++) assert_int_equal(f->t.exec[c], (a4 + 3) % n);
  assert_int_equal(res.misses, 15);
  assert_int_equal(res.misses_plan_steps, 3);
  wrig_close(w);
  /* Off (hold, the default): the last action throughout. */
  w = wrig_open(1, NULL, 0, 0);
  w->fk.silent_from[0] = 5;
  res = tlcm_world_run(w->node, 0);
  for (int c = 6; c < 20; c++) assert_int_equal(w->fk.t.exec[c], w->fk.sent[0][4]);
  assert_int_equal(res.misses_plan_steps, 0);
  wrig_close(w);
}

/* ---- The planner under faults ----------------------------------------- */

typedef struct prig {
  tlcm_node n;
  tworld tw;
  int64_t terrain_id;
  mcplan_robot_state_t msg;
  uint8_t buf[32768];
  int planned_cycles[256], n_planned;
} prig;

static void prig_open(prig *r, const mlcm_fault_cfg *fc, int64_t id) {
  memset(r, 0, sizeof *r);
  mlcm_pnode_cfg cfg = tlcm_pnode_cfg(NULL, "flat", MCP_PLANNER_MCDS, 1.0);
  cfg.planner_id = id;
  if (fc) cfg.lcm.fault = *fc;
  tlcm_node_open(&r->n, &cfg);
  assert_int_equal(tworld_open(&r->tw, "flat", 1), 0);
  mcplan_terrain_t t;
  r->terrain_id = mlcm_terrain_fill(&t, r->tw.world, "flat", 1, 5);
}

static void prig_close(prig *r) {
  tlcm_node_close(&r->n);
  tworld_free(&r->tw);
}

static void test_planner_never_plans_twice_for_one_state(void **ctx) {
  (void)ctx;
  static prig r;
  prig_open(&r, &(mlcm_fault_cfg){.dup = 0.5, .reorder = 0.3, .drop = 0.1, .seed = 8}, 77);
  int exec = r.tw.dom->default_action;
  for (int c = 0; c < 60; c++) {
    assert_int_equal(mlcm_state_fill(&r.msg, r.tw.dom, r.tw.state, 3, c, r.terrain_id, exec, 0.0),
                     MCP_OK);
    /* Each state published twice more by the world itself (a lockstep
     * resend), on top of what the injector duplicates. */
    int before = r.n.statuses;
    for (int k = 0; k < 3; k++) {
      tlcm_publish_state(&r.n, &r.msg, r.buf, sizeof r.buf);
      tlcm_node_step(&r.n);
    }
    if (r.n.statuses > before) {
      int pc = r.n.status.cycle;
      /* Strictly newer than anything planned before. */
      if (r.n_planned) assert_true(pc > r.planned_cycles[r.n_planned - 1]);
      r.planned_cycles[r.n_planned++] = pc;
      assert_int_equal(r.n.status.planner_id, 77);
      assert_int_equal(r.n.action.planner_id, 77);
      exec = r.n.action.action;
    }
    tlcm_cycle(r.tw.world, r.tw.state, exec);
  }
  const mlcm_pcounts *pc = mlcm_pnode_counts(r.n.node);
  assert_int_equal(pc->planned, r.n_planned);
  assert_true(r.n_planned >= 40 && r.n_planned <= 60);
  assert_true(pc->resent > 60); /* repeats answered from the cache */
  assert_true(pc->faults[MLCM_FAULT_DUP] > 0 && pc->faults[MLCM_FAULT_REORDER] > 0 &&
              pc->faults[MLCM_FAULT_DROP] > 0);
  /* The status carries the injector's counts. */
  assert_int_equal(r.n.status.faults[MLCM_FAULT_DUP] > 0, 1);
  prig_close(&r);
}

static void test_planner_no_allocation_under_faults(void **ctx) {
  (void)ctx;
  static prig r;
  prig_open(&r, &(mlcm_fault_cfg){.delay = 0.002, .dup = 0.3, .reorder = 0.3, .seed = 2}, 5);
  int exec = r.tw.dom->default_action;
  test_alloc_counts t0 = test_alloc_get();
  for (int c = 0; c < 20; c++) {
    assert_int_equal(mlcm_state_fill(&r.msg, r.tw.dom, r.tw.state, 3, c, r.terrain_id, exec, 0.0),
                     MCP_OK);
    tlcm_publish_state(&r.n, &r.msg, r.buf, sizeof r.buf);
    for (int k = 0; k < 3; k++) tlcm_node_step(&r.n);
    exec = r.n.actions ? r.n.action.action : exec;
    tlcm_cycle(r.tw.world, r.tw.state, exec);
  }
  assert_int_equal(test_alloc_since(t0), 0);
  assert_true(mlcm_pnode_counts(r.n.node)->planned >= 10);
  prig_close(&r);
}

static char pnotes[2048];
static void on_pnote(void *user, int cycle_line, const char *text) {
  (void)user;
  if (!cycle_line) snprintf(pnotes + strlen(pnotes), sizeof pnotes - strlen(pnotes), "%s\n", text);
}

static void test_planner_notes_another_planner(void **ctx) {
  (void)ctx;
  static prig r;
  prig_open(&r, NULL, 21);
  /* A second planner node on the same transport. */
  mlcm_pnode_cfg cfg;
  mlcm_pnode_cfg_default(&cfg);
  cfg.opts.world.terrain = "flat";
  cfg.opts.planner.budget = 1.0;
  cfg.no_deadline = 1;
  cfg.planner_id = 22;
  cfg.log = on_pnote;
  pnotes[0] = 0;
  char why[256];
  mlcm_pnode *other = mlcm_pnode_create(&cfg, r.n.lcm, why, sizeof why);
  assert_non_null(other);
  assert_int_equal(mlcm_pnode_id(other), 22);
  for (int c = 0; c < 3; c++) {
    assert_int_equal(mlcm_state_fill(&r.msg, r.tw.dom, r.tw.state, 3, c, r.terrain_id,
                                     r.tw.dom->default_action, 0.0),
                     MCP_OK);
    tlcm_publish_state(&r.n, &r.msg, r.buf, sizeof r.buf);
    tlcm_node_step(&r.n);
    assert_int_equal(mlcm_pnode_step(other, 0.01) >= 0, 1);
    tlcm_node_step(&r.n);
    mlcm_pnode_step(other, 0.01);
    tlcm_cycle(r.tw.world, r.tw.state, r.tw.dom->default_action);
  }
  /* Each heard the other's statuses, not its own. */
  assert_true(mlcm_pnode_counts(other)->other_planners >= 2);
  assert_true(mlcm_pnode_counts(r.n.node)->other_planners >= 2);
  assert_non_null(strstr(pnotes, "WARNING: another planner (id 21)"));
  assert_null(strstr(strstr(pnotes, "WARNING") + 1, "WARNING"));
  /* Drawn ids differ and are positive. */
  assert_true(mlcm_draw_id() > 0);
  mlcm_pnode_free(other);
  prig_close(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_off_passes_everything),
      cmocka_unit_test(test_drops_are_seeded_and_counted),
      cmocka_unit_test(test_duplicates_follow_their_original),
      cmocka_unit_test(test_reorder_swaps_with_the_next),
      cmocka_unit_test(test_delay_holds_messages_back),
      cmocka_unit_test(test_world_drops_hold_the_last_action),
      cmocka_unit_test(test_world_late_actions_never_apply),
      cmocka_unit_test(test_world_real_time_delays),
      cmocka_unit_test(test_world_follows_the_first_planner),
      cmocka_unit_test(test_world_follows_the_named_planner),
      cmocka_unit_test(test_world_switches_after_silence),
      cmocka_unit_test(test_world_runs_the_plan_on_a_miss),
      cmocka_unit_test(test_planner_never_plans_twice_for_one_state),
      cmocka_unit_test(test_planner_no_allocation_under_faults),
      cmocka_unit_test(test_planner_notes_another_planner),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
