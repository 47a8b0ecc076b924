/* Episodes with the real biped2d domain and the real planners: the paper's
 * central claim at its defaults, determinism, noise, and no allocation. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/planner.h"
#include "mcplan/report.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/alloc.h"
#include "support/toy.h"
#include "support/count.h"

typedef struct rig {
  mcp_world *world;
  count_domain cd; /* the planner's domain: the world's, counted */
  mcp_planner *p;
  void *buf, *state;
} rig;

/* `no_seed`: MCDS without its plan memory (cfg.no_seed, the ablation). */
static void rig_make(rig *r, const char *terrain, uint64_t tseed,
                     mcp_planner_kind kind, uint64_t seed, int no_seed) {
  mcp_world_cfg wc = {"biped2d", terrain, tseed, NULL};
  char why[256];
  r->world = mcp_world_create(&wc, why, sizeof why);
  if (!r->world) fail_msg("world: %s", why);
  count_domain_init(&r->cd, mcp_world_domain(r->world), 1);
  const mcp_domain *d = &r->cd.dom;
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, kind);
  cfg.blind_action = d->default_action;
  cfg.seed = seed;
  cfg.no_seed = no_seed;
  size_t n = mcp_planner_size(&cfg, d);
  r->buf = aligned_alloc(64, (n + 63) / 64 * 64);
  r->state = toy_state_alloc(d);
  r->p = mcp_planner_init(&cfg, d, r->buf, n, NULL);
  assert_non_null(r->p);
}

static void rig_free(rig *r) {
  mcp_world_free(r->world);
  free(r->buf);
  free(r->state);
}

/* The actions an episode executed, cycle by cycle. */
typedef struct actions {
  int n;
  int a[256];
} actions;

static void record_action(void *user, int cycle, const mcp_obs *obs, int action,
                          const mcp_cycle_stats *stats) {
  (void)cycle;
  (void)obs;
  (void)stats;
  actions *l = user;
  if (l->n < 256) l->a[l->n++] = action;
}

static mcp_episode_result run_with(const char *terrain, uint64_t tseed,
                                   mcp_planner_kind kind, uint64_t seed,
                                   double noise, double duration, int no_seed,
                                   actions *acts) {
  rig r;
  rig_make(&r, terrain, tseed, kind, seed, no_seed);
  mcp_episode_cfg ec = toy_episode_cfg(duration, noise, seed + 1000);
  mcp_episode_result res;
  if (acts) acts->n = 0;
  assert_int_equal(mcp_episode_run(&ec, r.world, r.p, r.state,
                                   acts ? record_action : NULL, NULL, acts, &res),
                   0);
  /* The planner's seconds as its domain ran them: what it reported, cycle
   * by cycle (the mean over the cycles), never over the budget. */
  double ran = count_domain_seconds(&r.cd);
  assert_true(fabs(ran - res.sim_seconds_per_cycle_mean * res.cycles) <
              1e-9 * (1 + ran));
  assert_true(res.sim_seconds_per_cycle_max <= mcp_planner_cfg_of(r.p)->budget + 1e-9);
  rig_free(&r);
  return res;
}

static mcp_episode_result run(const char *terrain, uint64_t tseed,
                              mcp_planner_kind kind, uint64_t seed,
                              double noise, double duration) {
  return run_with(terrain, tseed, kind, seed, noise, duration, 0, NULL);
}

/* The paper's result at its defaults (30 s budget, 3 s horizon,
 * deterministic world): on 20 gap terrains where the blind walker falls,
 * MCDS walks the full 30 s on every one (200/200 in the README's Figure 3
 * run). Success alone does not tell MCDS from UCT (UCT also reaches 100 %
 * there), so the test also asks for what only MCDS's search gives: on the
 * first five of those terrains its velocity error is under half UCT's
 * (README: 0.152 against 0.559 m/s over 200 trials). A UCT dressed up as
 * MCDS would fail that; the unit tests in test_planner_search.c pin the
 * mechanisms (incumbent kept, ties keep it, rollouts repeat the
 * discrepancy's action). */
/* MCDS without its plan memory (no_seed: every cycle starts from the
 * rollout policy, not last cycle's plan) still crosses the gaps, and is
 * far from a UCT, but its velocity error on those five terrains is well
 * above MCDS's (measured: see the message printed); an MCDS whose seed
 * were dropped by mistake fails this. */
#define BARE_RATIO 0.8
static void test_mcds_crosses_gaps_blind_cannot(void **st) {
  (void)st;
  int tried = 0, blind_falls = 0, mcds_ok = 0, paired = 0;
  double mcds_err = 0, uct_err = 0, bare_err = 0;
  for (uint64_t s = 1; tried < 20 && s < 200; s++) {
    mcp_episode_result b = run("gaps", s, MCP_PLANNER_BLIND, 1, 0, 30);
    if (b.success) continue;
    blind_falls++;
    tried++;
    mcp_episode_result m = run("gaps", s, MCP_PLANNER_MCDS, 1, 0, 30);
    mcds_ok += m.success;
    assert_true(m.sim_seconds_per_cycle_max <= 30.0 + 1e-9);
    if (paired < 5 && m.success) {
      mcp_episode_result u = run("gaps", s, MCP_PLANNER_UCT, 1, 0, 30);
      assert_true(u.success);
      mcp_episode_result bare = run_with("gaps", s, MCP_PLANNER_MCDS, 1, 0, 30, 1, NULL);
      mcds_err += m.rms_velocity_error;
      uct_err += u.rms_velocity_error;
      bare_err += bare.rms_velocity_error;
      paired++;
    }
  }
  print_message(
      "MCDS succeeded on %d of %d gap terrains where the blind walk fell; "
      "velocity error over %d of them: MCDS %.3f, UCT %.3f, MCDS without "
      "its plan memory %.3f m/s\n",
      mcds_ok, tried, paired, mcds_err / paired, uct_err / paired,
      bare_err / paired);
  assert_int_equal(tried, 20);
  assert_int_equal(mcds_ok, tried);
  assert_int_equal(paired, 5);
  assert_true(mcds_err < 0.5 * uct_err);
  assert_true(mcds_err < BARE_RATIO * bare_err);
}

static int same_but_wall(const mcp_episode_result *a, const mcp_episode_result *b) {
  return a->success == b->success && a->fell_at == b->fell_at &&
         a->duration == b->duration && a->distance == b->distance &&
         a->rms_velocity_error == b->rms_velocity_error &&
         a->cycles == b->cycles &&
         a->sim_seconds_per_cycle_mean == b->sim_seconds_per_cycle_mean &&
         a->rollouts_per_cycle_mean == b->rollouts_per_cycle_mean &&
         a->pool_high_water == b->pool_high_water &&
         !memcmp(a->end_counts, b->end_counts, sizeof a->end_counts);
}

static void test_same_seeds_same_episode(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(k) {
    mcp_episode_result a = run("gaps", 5, (mcp_planner_kind)k, 3, 0.05, 9);
    mcp_episode_result b = run("gaps", 5, (mcp_planner_kind)k, 3, 0.05, 9);
    assert_true(same_but_wall(&a, &b));
  }
}

/* Noise perturbs the world: the run changes (the blind walker goes
 * elsewhere), and with it the plans (MCDS executes other actions, from
 * the same seeds). */
static void test_noise_changes_the_world(void **st) {
  (void)st;
  mcp_episode_result a = run("flat", 1, MCP_PLANNER_BLIND, 3, 0, 6);
  mcp_episode_result b = run("flat", 1, MCP_PLANNER_BLIND, 3, 0.05, 6);
  assert_true(a.distance != b.distance);
  static actions quiet, noisy;
  run_with("gaps", 5, MCP_PLANNER_MCDS, 3, 0, 9, 0, &quiet);
  run_with("gaps", 5, MCP_PLANNER_MCDS, 3, 0.05, 9, 0, &noisy);
  assert_int_equal(quiet.n, 30);
  assert_int_equal(noisy.n, 30);
  int differ = 0;
  for (int k = 0; k < 30; k++) differ += quiet.a[k] != noisy.a[k];
  print_message("MCDS with and without noise: %d of 30 actions differ\n", differ);
  assert_true(differ >= 3);
}

/* After begin, a whole episode (world, rollouts, planning, the tally)
 * allocates nothing, for both planners; begin allocates the wall-time
 * array once (and a caller-provided one not even that). */
static void test_episode_allocates_nothing(void **st) {
  (void)st;
  TOY_FOR_SEARCHING(k) {
    rig r;
    rig_make(&r, "gaps", 2, (mcp_planner_kind)k, 1, 0);
    mcp_episode_cfg ec = toy_episode_cfg(9, 0.05, 0);
    mcp_episode_result res;
    mcp_episode ep;
    mcp_episode_planner ps;
    test_alloc_counts before = test_alloc_get();
    assert_int_equal(mcp_episode_begin(&ep, &ec, r.world, r.state, NULL, 0,
                                       NULL, NULL, NULL),
                     0);
    assert_int_equal(test_alloc_since(before), 1);
    mcp_action_source src = mcp_episode_planner_source(&ps, r.p);
    before = test_alloc_get();
    while (!mcp_episode_done(&ep)) assert_int_equal(mcp_episode_step(&ep, &src), 0);
    assert_int_equal(test_alloc_since(before), 0);
    mcp_episode_end(&ep, &res);
    assert_true(res.cycles > 5);
    rig_free(&r);
  }
}

/* A source that never plans (a silent remote planner): the running action
 * repeats, nothing is tallied, and the episode is the blind walk's. */
static int silent_ask(void *user, const mcp_episode *ep, const void *state,
                      int running) {
  (void)ep;
  (void)state;
  (void)running;
  (*(int *)user)++;
  return MCP_OK;
}
static int silent_answer(void *user, const mcp_episode *ep, int *next,
                         mcp_cycle_stats *st, double *wall_ms) {
  (void)user;
  (void)ep;
  (void)next;
  (void)st;
  (void)wall_ms;
  return 0;
}

static void test_stepper_with_a_silent_source_walks_blind(void **st) {
  (void)st;
  mcp_episode_result blind = run("flat", 1, MCP_PLANNER_BLIND, 3, 0, 6);
  rig r;
  rig_make(&r, "flat", 1, MCP_PLANNER_BLIND, 3, 0);
  mcp_episode_cfg ec = toy_episode_cfg(6, 0, 3 + 1000);
  double wall[20];
  mcp_episode ep;
  /* Too little caller storage for 20 cycles is refused. */
  assert_int_equal(mcp_episode_begin(&ep, &ec, r.world, r.state, wall, 19,
                                     NULL, NULL, NULL),
                   MCP_ERR_SIZE);
  assert_int_equal(mcp_episode_begin(&ep, &ec, r.world, r.state, wall, 20,
                                     NULL, NULL, NULL),
                   0);
  int asked = 0;
  mcp_action_source src = {silent_ask, silent_answer, &asked};
  while (!mcp_episode_done(&ep)) assert_int_equal(mcp_episode_step(&ep, &src), 0);
  mcp_episode_result res;
  mcp_episode_end(&ep, &res);
  assert_int_equal(asked, 20);
  assert_int_equal(res.cycles, 20);
  assert_true(res.success == blind.success && res.distance == blind.distance);
  assert_true(res.sim_seconds_per_cycle_mean == 0 && res.pool_high_water == 0);
  rig_free(&r);
}

/* The planar biped opens through its kind, without any list (a core-only
 * program); by name, a world is found only in the list the program handed
 * in: core's (biped2d alone) until mcp_world_use, every kind after it, and
 * a list naming a kind twice is refused and leaves the list in use. */
static void test_world_opens_by_kind(void **st) {
  (void)st;
  mcp_world_cfg wc = {NULL, "steps", 4, NULL};
  char why[256];
  mcp_world *w = mcp_world_open(&mcp_world_kind_biped2d, &wc, why, sizeof why);
  assert_non_null(w);
  assert_ptr_equal(mcp_world_kind_of(w), &mcp_world_kind_biped2d);
  assert_string_equal(mcp_world_domain(w)->name, "biped2d");
  assert_string_equal(mcp_world_terrain(w), "steps");
  mcp_world_free(w);

  assert_int_equal(mcp_world_use(NULL), MCP_OK);
  assert_ptr_equal(mcp_world_kinds(), mcp_world_kinds_core());
  assert_null(mcp_world_kind_find("cassie"));
  wc.domain = "cassie";
  assert_null(mcp_world_create(&wc, why, sizeof why));
  assert_string_equal(why, "unknown domain 'cassie' (biped2d)");

  assert_int_equal(mcp_world_use(mcp_world_kinds_cassie()), MCP_OK);
  assert_ptr_equal(mcp_world_kind_find("biped2d"), &mcp_world_kind_biped2d);
  assert_ptr_equal(mcp_world_kind_find("cassie"), &mcp_world_kind_cassie);
  assert_null(mcp_world_kind_find("quadruped"));
  int n = 0;
  for (const mcp_world_kind *const *k = mcp_world_kinds(); *k; k++) n++;
  assert_int_equal(n, 2);
  static const mcp_world_kind *const twice[] = {&mcp_world_kind_biped2d,
                                                &mcp_world_kind_biped2d, NULL};
  static const mcp_world_kind *const none[] = {NULL};
  assert_int_equal(mcp_world_use(twice), MCP_ERR_ARG);
  assert_int_equal(mcp_world_use(none), MCP_ERR_ARG);
  assert_ptr_equal(mcp_world_kinds(), mcp_world_kinds_cassie());
  wc.domain = "quadruped";
  wc.terrain = "steps";
  assert_null(mcp_world_create(&wc, why, sizeof why));
  assert_string_equal(why, "unknown domain 'quadruped' (biped2d or cassie)");
  wc.terrain = "moon";
  assert_null(mcp_world_open(&mcp_world_kind_biped2d, &wc, why, sizeof why));
  assert_string_equal(why, "unknown biped2d terrain 'moon' (flat, steps or gaps)");
}

/* The text summary names the three endings apart: walked, fell (at a
 * time), and upright to the end but short of the world's rule (the
 * field's progress), which must not print a fall at -1 s. */
static void test_report_text_names_each_ending(void **st) {
  (void)st;
  mcp_report_info in = {"cassie", "mcds", "walk", "field", 1, 1, 4.5, 30, 1, 0, 1, NULL};
  mcp_episode_result r = {0};
  char buf[512];
  r.duration = 30;
  r.distance = 14.0;
  r.fell_at = -1.0;
  r.success = 1;
  FILE *f = fmemopen(buf, sizeof buf, "w");
  mcp_report_text(f, &in, &r);
  fclose(f);
  assert_non_null(strstr(buf, "walked the whole 30.0 s: 14.00 m"));
  r.success = 0;
  r.fell_at = 7.9;
  f = fmemopen(buf, sizeof buf, "w");
  mcp_report_text(f, &in, &r);
  fclose(f);
  assert_non_null(strstr(buf, "FELL at 7.90 s"));
  r.fell_at = -1.0;
  r.distance = 0.5;
  f = fmemopen(buf, sizeof buf, "w");
  mcp_report_text(f, &in, &r);
  fclose(f);
  assert_null(strstr(buf, "FELL"));
  assert_non_null(strstr(buf, "upright for the whole 30.0 s but only 0.50 m"));
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_world_opens_by_kind),
      cmocka_unit_test(test_report_text_names_each_ending),
      cmocka_unit_test(test_mcds_crosses_gaps_blind_cannot),
      cmocka_unit_test(test_same_seeds_same_episode),
      cmocka_unit_test(test_noise_changes_the_world),
      cmocka_unit_test(test_episode_allocates_nothing),
      cmocka_unit_test(test_stepper_with_a_silent_source_walks_blind),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
