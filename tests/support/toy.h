/* Toy planning domains with known answers, for the planner tests. They
 * implement mcp_domain exactly like a robot would, but in a few lines:
 *
 *   TOY_BANDIT  no terminal states; action a costs a constant speed error
 *               err[a], so the best plan repeats argmin err.
 *   TOY_CHAIN   steps 1..3 after the start (the planner's root is step 1)
 *               must use key[0..2]; any other sequence is terminal at the
 *               end of step 3. The key actions have speed error 0.4 and
 *               the others none, a trap for greedy search. After step 3,
 *               action a costs err[a].
 *   TOY_HASH    speed error and a 1-in-8 fall (halfway through the
 *               segment) drawn from a hash of (salt, step, action): many
 *               distinct plan values, for determinism and budget tests.
 *   TOY_NOISY   a world with one noisy velocity (mcp_domain.perturb adds
 *               to `drift`, n_noise 1). Action 0 is safe and slow (speed
 *               error 0.3); actions a >= 1 are better (0.1 + 0.05 (a - 1),
 *               plus a little hash noise per step) but fall halfway through
 *               a segment begun with |drift| > 0.05: the deterministic best
 *               plan is fragile, the robust one is all 0.
 *
 * Every advance call is counted, with the seconds asked and simulated, and
 * may move a simulated wall clock (`now`) by `per_advance`. */
#ifndef MCPLAN_TEST_TOY_H
#define MCPLAN_TEST_TOY_H

#include <stdint.h>

#include "mcplan/domain.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"

enum { TOY_BANDIT,
       TOY_CHAIN,
       TOY_HASH,
       TOY_NOISY };

/* For each searching planner kind (all but blind, from the kinds' table:
 * mcp_planner_searches), so a loop cannot miss a kind added later:
 *   TOY_FOR_SEARCHING(kind) { ... } */
#define TOY_FOR_SEARCHING(k)                          \
  for (int k = 0; k < MCP_PLANNER__COUNT; k++)        \
    if (!mcp_planner_searches((mcp_planner_kind)k)) { \
    } else
/* The same, each kind on a fresh toy `t` (toy_init(&t, tkind, n)):
 *   TOY_FOR_SEARCHING_ON(kind, t, TOY_HASH, 6) { ... &t.dom ... }
 * (a `break` in the body ends that kind's pass only). */
#define TOY_FOR_SEARCHING_ON(k, t, tkind, n) \
  TOY_FOR_SEARCHING(k)                       \
  for (toy t, *t##_fresh = toy_fresh(&t, tkind, n); t##_fresh; t##_fresh = NULL)

typedef struct toy_state {
  double t; /* seconds since the start */
  int k;    /* whole segments completed */
  int bad;  /* chain: a step 1..3 missed its key */
  int fallen;
  int last;     /* action of the last whole segment, -1 = none */
  double drift; /* noisy: the perturbed velocity */
} toy_state;

/* A meeting of several toy contexts (worker threads): each context's
 * first advance after `skip` of its own waits until `need` contexts have
 * arrived, or 10 s have passed. Batches of at least `need` rollouts then
 * reach every thread, whatever the scheduler does. */
typedef struct toy_meet {
  int need;
  _Atomic int arrived;
} toy_meet;

typedef struct toy {
  int kind;
  int key[3];
  double err[MCP_MAX_ACTIONS];
  uint64_t salt;
  int fail_advance; /* nonzero: advance returns MCP_ERR_STATE */
  long advances;
  double asked, simulated;
  double now, per_advance;
  int *log; /* if set: the action of every advance, log_cap */
  int log_cap, n_log;
  toy_meet *meet; /* if set: this context meets the others */
  int meet_skip, met;
  mcp_domain dom;
} toy;

/* Set up a toy domain with `n_actions` actions (cycle 0.3 s). */
void toy_init(toy *t, int kind, int n_actions);
/* The same, returning t. */
toy *toy_fresh(toy *t, int kind, int n_actions);
void toy_start(toy_state *s);
/* Zero the counters. */
void toy_count_reset(toy *t);
/* A clock that reads t->now. */
mcp_clock toy_clock(toy *t);

/* A planner in a fresh heap buffer (free with toy_planner_free); NULL and
 * `*err` set when init refuses the config. toy_planner_make: the same for
 * a config that must be accepted (the test fails otherwise). Free stops
 * the planner's threads, then frees its buffer. */
mcp_planner *toy_planner_new(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                             int *err);
mcp_planner *toy_planner_make(const mcp_planner_cfg *cfg, const mcp_domain *dom);
void toy_planner_free(mcp_planner *p);
/* The default config of `kind` with this horizon, budget and seed (the
 * defaults: 3.0, 30.0, 1). */
mcp_planner_cfg toy_cfg(mcp_planner_kind kind, double horizon, double budget, uint64_t seed);
/* The default episode with this duration (s), noise (m/s) and noise
 * seed. */
mcp_episode_cfg toy_episode_cfg(double duration, double noise, uint64_t noise_seed);

/* The same stats, field by field (wall time aside). */
int toy_stats_equal(const mcp_cycle_stats *x, const mcp_cycle_stats *y);

/* What an episode did, cycle by cycle (the first TOY_MAX_CYC cycles), for
 * comparing runs: toy_record_cycle is an mcp_episode on_cycle callback
 * whose user pointer is the record. */
enum { TOY_MAX_CYC = 128 };
typedef struct toy_record {
  int n;
  int action[TOY_MAX_CYC];
  mcp_cycle_stats st[TOY_MAX_CYC];
  double x[TOY_MAX_CYC];
} toy_record;
void toy_record_cycle(void *user, int cycle, const mcp_obs *o, int action,
                      const mcp_cycle_stats *st);
/* One lockstep cycle: each of the n planners (the same configuration at
 * different thread counts) plans from `state` with `exec` running. 0 when
 * every one chose the same action with the same stats (the first's in
 * *a, *cs), 1 when one differed, or the first planner error (MCP_ERR_*,
 * negative). */
int toy_plan_alike(mcp_planner *const *p, int n, const void *state, int exec,
                   int *a, mcp_cycle_stats *cs);
/* `cycles` lockstep cycles on world `w` from its start: the n planners
 * plan alike (toy_plan_alike), some rollout runs, then the domain
 * advances the state under the executing action (with `upright`, without
 * reaching a terminal state). 0; 1 plans differed, 2 a cycle ran no
 * rollout, 3 terminal; or the first error (MCP_ERR_*, negative). */
int toy_world_alike(mcp_planner *const *p, int n, mcp_world *w, int cycles, int upright);
/* A world by name (mcp_world_create), ready for `threads` planner
 * threads; the test fails if it cannot be made. */
mcp_world *toy_world_open(const char *domain, const char *terrain, uint64_t seed,
                          int threads);
/* The same for planners of config `cfg` at 1, 2, ... max_threads threads
 * (at most TOY_MAX_ALIKE), made and freed here. */
enum { TOY_MAX_ALIKE = 8 };
int toy_world_threads_alike(const mcp_planner_cfg *cfg, mcp_world *w, int max_threads,
                            int cycles, int upright);
/* The world: advance `s` one cycle under `action`; a fall restarts. */
void toy_world_step(toy *w, toy_state *s, int action);
/* A world `w` of `kind` with `n_actions` and hash salt `salt`, and its
 * start state in `s`. */
void toy_world_start(toy *w, toy_state *s, int kind, int n_actions, uint64_t salt);

/* `cycles` closed-loop cycles from the start state, executing action 0
 * first: plan, then step the world `w` under the executing action.
 * Returns MCP_OK or the planner's first error. */
int toy_walk(mcp_planner *p, toy *w, int cycles);
/* The same on a fresh toy world of `kind` with `n_actions`, asserting
 * that the walk allocates nothing. */
void toy_walk_noalloc(mcp_planner *p, int kind, int n_actions, int cycles);
/* One cycle planned from the toy's start state with `exec` executing (it
 * must return MCP_OK): the action in *a, the cycle's stats returned. */
mcp_cycle_stats toy_plan_start(mcp_planner *p, int exec, int *a);
/* One cycle planned from `s` with `exec` executing, no clock (it must
 * return MCP_OK): the action returned, the cycle's stats in *cs (NULL:
 * not wanted). */
int toy_plan(mcp_planner *p, const void *s, int exec, mcp_cycle_stats *cs);
/* The same with toy `t`'s counters zeroed first, so that they hold what
 * this cycle simulated. */
int toy_plan_counted(mcp_planner *p, toy *t, const void *s, int exec, mcp_cycle_stats *cs);
/* A closed loop of planner `p` on a toy world `w`, as a for statement:
 *   for (toy_loop l = toy_loop_begin(p, &t, &w); toy_loop_next(&l, 30);)
 *     ... l.cyc, l.a, l.cs, l.exec, l.s ...
 * From the start state with action 0 executing, each pass plans one cycle
 * (toy_plan_counted on `t`; t NULL: toy_plan), its action in l.a and its
 * stats in l.cs; the next pass first steps `w` under the executing action
 * (toy_world_step), then l.a executes. */
typedef struct toy_loop {
  mcp_planner *p;
  toy *t, *w;
  toy_state s;
  int cyc, exec, a;
  mcp_cycle_stats cs;
} toy_loop;
toy_loop toy_loop_begin(mcp_planner *p, toy *t, toy *w);
/* The next of `cycles` cycles planned (1), or 0 when all have run. */
int toy_loop_next(toy_loop *l, int cycles);
/* A state buffer of domain `d` (64-byte aligned; free() it). */
void *toy_state_alloc(const mcp_domain *d);

/* A toy whose worker threads each get their own copy (the toy counts its
 * calls, so it cannot be shared). */
enum { TOY_MT = 3 };
typedef struct toy_mt {
  toy main;
  toy extra[TOY_MT - 1];
  void *extra_ptr[TOY_MT - 1];
} toy_mt;
void toy_mt_init(toy_mt *m, int kind, int n_actions, uint64_t salt);
/* Zero every context's counters; seconds simulated on all of them. */
void toy_mt_count_reset(toy_mt *m);
double toy_mt_simulated(const toy_mt *m);
/* Planners of config `cfg` at 1 .. TOY_MT threads, each on its own toy_mt
 * of `kind` (salt `salt`), walk `cycles` closed-loop cycles of a toy world
 * in lockstep (toy_plan_alike). 0: every cycle alike, each planner's
 * seconds as its contexts counted them equal to what it reported and
 * within the budget; 1: plans differed; 2: the seconds did not hold; or
 * the first planner error. `*rollouts`: the cycles' rollouts summed. */
int toy_mt_lockstep(const mcp_planner_cfg *cfg, int kind, int n_actions, uint64_t salt,
                    int cycles, long *rollouts);

#endif
