/* Held-action survival (include/mcplan/held.h, src/runtime/held.c): known
 * answers on a toy chain, the counts' consistency and an independent
 * replay of every cycle on a planar-biped gap course, the root it plans
 * from is the planner's own tree root (on the world and through a view
 * with a map error), the episode bit-identical with and without it (UCT,
 * MCDS; biped2d and a short Cassie weave run), nothing allocated per
 * cycle, and bad input refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/held.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "support/alloc.h"
#include "support/toy.h"

/* ---- known answers on the toy chain ---- */

/* TOY_CHAIN: the root is step 1; steps 1..3 must take key[0..2] or the
 * end of step 3 is terminal. */
static void test_chain_known_answers(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_CHAIN, 4);
  toy_state s;
  toy_start(&s);
  unsigned mask = 99;
  /* Keys 1, 2, 0: no action held through steps 1..3 survives 0.9 s. */
  mcp_held *h = mcp_held_open(&t.dom, 0.9, NULL, 0);
  assert_non_null(h);
  assert_int_equal(mcp_held_measure(h, 0, &s, 0, -1, &mask), MCP_OK);
  assert_int_equal(mask, 0);
  /* The root is the next boundary: one cycle from the start. */
  const toy_state *r = mcp_held_root(h);
  assert_non_null(r);
  assert_int_equal(r->k, 1);
  /* Keys 2, 2, 2: exactly action 2 does. */
  t.key[0] = t.key[1] = t.key[2] = 2;
  assert_int_equal(mcp_held_measure(h, 1, &s, 3, -1, &mask), MCP_OK);
  assert_int_equal(mask, 1u << 2);
  /* A fallen start: the root is terminal, nothing survives. */
  toy_state down = s;
  down.fallen = 1;
  assert_int_equal(mcp_held_measure(h, 2, &down, 0, -1, &mask), MCP_OK);
  assert_int_equal(mask, 0);
  mcp_held_stats hs;
  mcp_held_stats_get(h, &hs);
  assert_int_equal(hs.cycles, 3);
  assert_int_equal(hs.none, 2);
  assert_int_equal(hs.one, 1);
  assert_int_equal(hs.root_terminal, 1);
  assert_int_equal(hs.hist[0], 2);
  assert_int_equal(hs.hist[1], 1);
  assert_int_equal(hs.survived[2], 1);
  assert_int_equal(hs.survived[0] + hs.survived[1] + hs.survived[3], 0);
  assert_int_equal(hs.fell[2], 2);
  assert_int_equal(hs.fell[0], 3);
  assert_int_equal(hs.depth, 3);
  /* Twice the root's cycle (0.3 s) and four 0.9 s holds (the chain falls
   * only at the end of step 3, so a hold that falls ran 0.9 s too); the
   * fallen root simulates nothing. */
  assert_true(fabs(hs.sim_seconds - (2 * (0.3 + 4 * 0.9))) < 1e-9);
  mcp_held_free(h);
  /* A horizon of two cycles ends before step 3's fall: all survive. */
  h = mcp_held_open(&t.dom, 0.6, NULL, 0);
  t.key[2] = 1;
  assert_int_equal(mcp_held_measure(h, 0, &s, 0, -1, &mask), MCP_OK);
  assert_int_equal(mask, 0xfu);
  mcp_held_free(h);
}

static void test_refuses_bad_input(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_CHAIN, 4);
  char why[128] = "";
  assert_null(mcp_held_open(&t.dom, 0.2, why, sizeof why)); /* under a cycle */
  assert_non_null(strstr(why, "horizon"));
  assert_null(mcp_held_open(NULL, 3, why, sizeof why));
  assert_null(mcp_held_open(&t.dom, NAN, why, sizeof why));
  mcp_held *h = mcp_held_open(&t.dom, 0.9, why, sizeof why);
  assert_non_null(h);
  toy_state s;
  toy_start(&s);
  assert_int_equal(mcp_held_measure(h, 0, &s, 4, -1, NULL), MCP_ERR_ACTION);
  assert_int_equal(mcp_held_measure(h, 0, NULL, 0, -1, NULL), MCP_ERR_ARG);
  /* The domain refusing: counted as an error, not as a cycle. */
  t.fail_advance = 1;
  assert_int_equal(mcp_held_measure(h, 0, &s, 0, -1, NULL), MCP_ERR_STATE);
  assert_null(mcp_held_root(h));
  mcp_held_stats hs;
  mcp_held_stats_get(h, &hs);
  assert_int_equal(hs.cycles, 0);
  assert_int_equal(hs.errors, 1);
  mcp_held_free(h);
}

/* ---- episodes ---- */

/* A run's cycles: toy_record (tests/support/toy.h). */
enum { MAX_CYC = TOY_MAX_CYC };

/* The hook in the test: the diagnosis, then checks against the planner
 * and an independent replay on another world. */
typedef struct probe {
  mcp_held *h;
  const mcp_planner *p;
  const mcp_domain *dom;   /* the planner's */
  mcp_world *replay;       /* another world of the same terrain, or NULL */
  void *s;                 /* replay scratch */
  const void *world_state; /* the world's state (a view's planner gets another) */
  int cycles, root_same, root_differs_from_world, replay_same;
  unsigned mask[MAX_CYC];
  int chosen[MAX_CYC];
} probe;

static void probe_on_plan(void *user, int cycle, const void *state, int running, int chosen) {
  probe *pr = user;
  unsigned mask = 0;
  assert_int_equal(mcp_held_measure(pr->h, cycle, state, running, chosen, &mask), MCP_OK);
  if (cycle < MAX_CYC) {
    pr->mask[cycle] = mask;
    pr->chosen[cycle] = chosen;
  }
  pr->cycles++;
  const void *tree[1];
  size_t sz = pr->dom->state_size;
  if (pr->p && mcp_planner_plan_states(pr->p, NULL, 0, tree, 1) == 1)
    pr->root_same += !memcmp(tree[0], mcp_held_root(pr->h), sz);
  if (pr->world_state) pr->root_differs_from_world += state != pr->world_state;
  if (!pr->replay) return;
  /* Each action held from the root on the other world, by hand. */
  const mcp_domain *d = mcp_world_domain(pr->replay);
  mcp_held_stats hs;
  mcp_held_stats_get(pr->h, &hs);
  unsigned m = 0;
  for (int a = 0; a < d->n_actions; a++) {
    memcpy(pr->s, mcp_held_root(pr->h), sz);
    mcp_features f;
    memset(&f, 0, sizeof f);
    for (int k = 0; k < hs.depth && !f.terminal; k++)
      assert_int_equal(d->advance(d->ctx, pr->s, a, d->cycle, &f), MCP_OK);
    if (!f.terminal) m |= 1u << a;
  }
  pr->replay_same += m == mask;
}

typedef struct run {
  mcp_episode_result res;
  toy_record rec;
  mcp_held_stats hs;
  probe pr;
  size_t allocs;
} run;

/* An episode of `seconds` on `domain` `terrain` seed `tseed`, planned by
 * `pc`, through a view with a map error of `terrain_error` (0: on the
 * world itself); with the diagnosis when `held`, and then checked by
 * `replay` (another world) when asked. Stepped with the caller's wall-time
 * buffer, so the allocations counted are the cycles' own. */
static void episode(run *out, const char *domain, const char *terrain, uint64_t tseed,
                    const mcp_planner_cfg *pc, double seconds, double terrain_error, int held,
                    int replay) {
  memset(out, 0, sizeof *out);
  mcp_world_cfg wc = {domain, terrain, tseed, NULL};
  char why[256];
  mcp_world *w = mcp_world_create(&wc, why, sizeof why);
  if (!w) fail_msg("world: %s", why);
  mcp_view *v = NULL;
  if (terrain_error > 0) {
    mcp_view_cfg vc;
    memset(&vc, 0, sizeof vc);
    vc.err.terrain = terrain_error;
    vc.seed = 77;
    v = mcp_view_open(w, &wc, NULL, &vc, why, sizeof why);
    if (!v) fail_msg("view: %s", why);
  }
  mcp_world *pw = v ? mcp_view_world(v) : w;
  const mcp_domain *d = mcp_world_domain(pw);
  assert_int_equal(mcp_world_threads(pw, pc->threads), MCP_OK);
  mcp_planner *p = toy_planner_make(pc, d);
  void *state = toy_state_alloc(d);
  mcp_episode_cfg ec = toy_episode_cfg(seconds, 0, 0);
  probe *pr = &out->pr;
  if (held) {
    pr->h = mcp_held_open(d, pc->horizon, why, sizeof why);
    if (!pr->h) fail_msg("held: %s", why);
    pr->p = p;
    pr->dom = d;
    pr->world_state = v ? state : NULL;
    if (replay) {
      pr->replay = mcp_world_create(&wc, why, sizeof why);
      assert_non_null(pr->replay);
      pr->s = toy_state_alloc(d);
    }
    ec.on_plan = probe_on_plan;
    ec.plan_user = pr;
  }
  if (v) {
    test_alloc_counts t0 = test_alloc_get();
    assert_int_equal(mcp_view_episode(&ec, v, p, state, toy_record_cycle, NULL, &out->rec, &out->res),
                     MCP_OK);
    out->allocs = test_alloc_since(t0); /* the episode's wall-time buffer: 1 */
  } else {
    static double wall[MAX_CYC];
    mcp_episode ep;
    mcp_episode_planner ps;
    test_alloc_counts t0 = test_alloc_get();
    assert_int_equal(
        mcp_episode_begin(&ep, &ec, w, state, wall, MAX_CYC, toy_record_cycle, NULL, &out->rec),
        MCP_OK);
    mcp_planner_reset(p);
    mcp_action_source src = mcp_episode_planner_source(&ps, p);
    while (!mcp_episode_done(&ep)) assert_int_equal(mcp_episode_step(&ep, &src), MCP_OK);
    mcp_episode_end(&ep, &out->res);
    /* The replay checks allocate nothing either; a replay world was made
     * before. */
    out->allocs = test_alloc_since(t0);
  }
  if (held) mcp_held_stats_get(pr->h, &out->hs);
  mcp_held_free(pr->h);
  pr->h = NULL;
  mcp_world_free(pr->replay);
  pr->replay = NULL;
  free(pr->s);
  pr->s = NULL;
  toy_planner_free(p);
  free(state);
  mcp_view_free(v);
  mcp_world_free(w);
}

/* Two runs alike: every cycle's action and planner statistics (wall times
 * aside) and the result (wall times aside). */
static void assert_same_run(const run *a, const run *b) {
  assert_int_equal(a->rec.n, b->rec.n);
  for (int c = 0; c < a->rec.n; c++) {
    assert_int_equal(a->rec.action[c], b->rec.action[c]);
    assert_true(toy_stats_equal(&a->rec.st[c], &b->rec.st[c]));
    assert_memory_equal(&a->rec.x[c], &b->rec.x[c], sizeof(double));
  }
  mcp_episode_result x = a->res, y = b->res;
  x.wall_ms_per_cycle_mean = y.wall_ms_per_cycle_mean = 0;
  x.wall_ms_per_cycle_p99 = y.wall_ms_per_cycle_p99 = 0;
  x.wall_ms_per_cycle_max = y.wall_ms_per_cycle_max = 0;
  assert_memory_equal(&x, &y, sizeof x);
}

/* The counts agree with each other and with the cycles planned. */
static void assert_counts_consistent(const mcp_held_stats *s, int planned) {
  assert_int_equal(s->cycles, planned);
  assert_int_equal(s->errors, 0);
  int cycles = 0, survivors = 0, per_action = 0;
  for (int k = 0; k <= s->n_actions; k++) {
    cycles += s->hist[k];
    survivors += k * s->hist[k];
  }
  for (int a = 0; a < s->n_actions; a++) {
    per_action += s->survived[a];
    assert_int_equal(s->survived[a] + s->fell[a] + s->touched[a], s->cycles);
  }
  assert_int_equal(cycles, s->cycles);
  assert_int_equal(survivors, per_action);
  assert_int_equal(s->hist[0], s->none);
  assert_int_equal(s->hist[1], s->one);
}

/* biped2d, gaps seed 1 at the default 3 s horizon: cycles with no held
 * survivor (gaps every held gait falls into) and cycles with some; every
 * cycle's survivors as an independent replay finds them; the root is the
 * planner's tree root; and the run is the run without the diagnosis. */
static void biped_gaps(mcp_planner_kind kind) {
  mcp_planner_cfg pc = toy_cfg(kind, 3.0, 30.0, 11);
  run *off = calloc(1, sizeof *off), *on = calloc(1, sizeof *on);
  assert_non_null(off);
  assert_non_null(on);
  episode(off, "biped2d", "gaps", 1, &pc, 12.0, 0, 0, 0);
  episode(on, "biped2d", "gaps", 1, &pc, 12.0, 0, 1, 1);
  assert_same_run(off, on);
  const mcp_held_stats *s = &on->hs;
  printf("biped2d gaps 1, %s: %d cycles, no survivor %d, one %d, hist", mcp_planner_name(kind),
         s->cycles, s->none, s->one);
  for (int k = 0; k <= s->n_actions; k++) printf(" %d", s->hist[k]);
  printf(", %zu allocations\n", on->allocs);
  assert_int_equal(s->cycles, on->res.cycles);
  assert_counts_consistent(s, on->res.cycles);
  assert_int_equal(on->pr.root_same, s->cycles);
  assert_int_equal(on->pr.replay_same, s->cycles);
  /* The gap course at 3 s: some cycles only switching survives, some
   * where a hold does. */
  assert_true(s->none > 0);
  assert_true(s->none < s->cycles);
  assert_int_equal(on->allocs, 0);
  /* The cycle's choice reached the hook: the action that ran next. */
  for (int c = 0; c + 1 < on->rec.n; c++) assert_int_equal(on->pr.chosen[c], on->rec.action[c + 1]);
  free(off);
  free(on);
}

static void test_biped_gaps_mcds(void **st) {
  (void)st;
  biped_gaps(MCP_PLANNER_MCDS);
}

static void test_biped_gaps_uct(void **st) {
  (void)st;
  biped_gaps(MCP_PLANNER_UCT);
}

/* Through a view with a map error: the diagnosis plans from the
 * planner's estimate (not the world's state) on the planner's map, i.e.
 * its root is the tree's; the run is the same without it. */
static void test_view_root_is_the_planners(void **st) {
  (void)st;
  mcp_planner_cfg pc = toy_cfg(MCP_PLANNER_MCDS, 3.0, 30.0, 5);
  run *off = calloc(1, sizeof *off), *on = calloc(1, sizeof *on);
  episode(off, "biped2d", "gaps", 4, &pc, 6.0, 0.03, 0, 0);
  episode(on, "biped2d", "gaps", 4, &pc, 6.0, 0.03, 1, 0);
  assert_same_run(off, on);
  assert_true(on->hs.cycles > 0);
  assert_int_equal(on->pr.root_same, on->hs.cycles);
  assert_int_equal(on->pr.root_differs_from_world, on->hs.cycles);
  assert_counts_consistent(&on->hs, on->res.cycles);
  /* mcp_view_episode allocates the wall-time buffer once, as without. */
  assert_int_equal(off->allocs, 1);
  assert_int_equal(on->allocs, 1);
  free(off);
  free(on);
}

/* Cassie on weave (a short run at a small budget): the same. */
static void cassie_weave(mcp_planner_kind kind) {
  mcp_planner_cfg pc = toy_cfg(kind, 1.5, 3.0, 2);
  run *off = calloc(1, sizeof *off), *on = calloc(1, sizeof *on);
  episode(off, "cassie", "weave", 1, &pc, 1.5, 0, 0, 0);
  episode(on, "cassie", "weave", 1, &pc, 1.5, 0, 1, 0);
  assert_same_run(off, on);
  const mcp_held_stats *s = &on->hs;
  printf("cassie weave 1, %s: %d cycles, survivors hist", mcp_planner_name(kind), s->cycles);
  for (int k = 0; k <= s->n_actions; k++) printf(" %d", s->hist[k]);
  printf(", %zu allocations\n", on->allocs);
  assert_int_equal(s->n_actions, 7);
  assert_counts_consistent(s, on->res.cycles);
  assert_int_equal(on->pr.root_same, s->cycles);
  assert_int_equal(on->allocs, 0);
  /* At the start of weave, far from the first row (x = 4.5 m), every
   * action held for 1.5 s survives. */
  assert_int_equal(s->hist[7], s->cycles);
  free(off);
  free(on);
}

static void test_cassie_weave_mcds(void **st) {
  (void)st;
  cassie_weave(MCP_PLANNER_MCDS);
}

static void test_cassie_weave_uct(void **st) {
  (void)st;
  cassie_weave(MCP_PLANNER_UCT);
}

/* The trace: a header and a row a cycle, the mask as measured. */
static void test_trace_rows(void **st) {
  (void)st;
  toy t;
  toy_init(&t, TOY_CHAIN, 4);
  t.key[0] = t.key[1] = t.key[2] = 3;
  FILE *f = tmpfile();
  assert_non_null(f);
  mcp_held *h = mcp_held_open(&t.dom, 0.9, NULL, 0);
  mcp_held_trace(h, f);
  toy_state s;
  toy_start(&s);
  assert_int_equal(mcp_held_measure(h, 0, &s, 1, 3, NULL), MCP_OK);
  rewind(f);
  char line[256];
  assert_non_null(fgets(line, sizeof line, f));
  assert_string_equal(line, "cycle,t,x,y,yaw,running,chosen,mask,survivors,t_a0,t_a1,t_a2,t_a3\n");
  assert_non_null(fgets(line, sizeof line, f));
  assert_string_equal(line, "0,0.3,0,0,0,1,3,8,1,0.9,0.9,0.9,0.9\n");
  assert_null(fgets(line, sizeof line, f));
  fclose(f);
  mcp_held_free(h);
}

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_chain_known_answers),
      cmocka_unit_test(test_refuses_bad_input),
      cmocka_unit_test(test_trace_rows),
      cmocka_unit_test(test_biped_gaps_mcds),
      cmocka_unit_test(test_biped_gaps_uct),
      cmocka_unit_test(test_view_root_is_the_planners),
      cmocka_unit_test(test_cassie_weave_mcds),
      cmocka_unit_test(test_cassie_weave_uct),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
