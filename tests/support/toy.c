/* Toy planning domains with known answers and the planner fixtures the
 * planner tests share (toy.h): lockstep runs of several planners, planners
 * in heap buffers, worlds by name. */
#include "toy.h"
#include "alloc.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *const toy_names[MCP_MAX_ACTIONS] = {
    "a0", "a1", "a2", "a3", "a4", "a5", "a6", "a7",
    "a8", "a9", "a10", "a11", "a12", "a13", "a14", "a15"};

static double toy_hash(uint64_t salt, int k, int a, int which) {
  uint64_t z = salt ^ ((uint64_t)k * 0x9e3779b97f4a7c15ULL) ^
               ((uint64_t)(a + 1) * 0xbf58476d1ce4e5b9ULL) ^ (uint64_t)which << 60;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static double mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void toy_meet_here(toy *t) {
  if (!t->meet || t->met) return;
  if (t->meet_skip > 0) {
    t->meet_skip--;
    return;
  }
  t->met = 1;
  atomic_fetch_add(&t->meet->arrived, 1);
  double until = mono() + 10.0;
  struct timespec nap = {0, 100000};
  while (atomic_load(&t->meet->arrived) < t->meet->need && mono() < until)
    nanosleep(&nap, NULL);
}

static int toy_advance(void *ctx, void *state, int action, double seconds,
                       mcp_features *acc) {
  toy *t = ctx;
  toy_state *s = state;
  if (action < 0 || action >= t->dom.n_actions) return MCP_ERR_ACTION;
  if (!(seconds >= 0.0) || !acc) return MCP_ERR_ARG;
  if (t->fail_advance) return MCP_ERR_STATE;
  t->advances++;
  if (t->log && t->n_log < t->log_cap) t->log[t->n_log++] = action;
  toy_meet_here(t);
  t->asked += seconds;
  t->now += t->per_advance;
  if (s->fallen) {
    acc->terminal = 1;
    return MCP_OK;
  }
  int full = seconds >= t->dom.cycle - 1e-9;
  double err = t->err[action], ran = seconds;
  int fall = 0;
  if (t->kind == TOY_CHAIN && s->k >= 1 && s->k <= 3) {
    int hit = action == t->key[s->k - 1];
    err = hit ? 0.4 : 0.0;
    if (full && !hit) s->bad = 1;
    fall = full && s->k == 3 && s->bad;
  } else if (t->kind == TOY_NOISY) {
    err = action == 0 ? 0.3
                      : 0.1 + 0.05 * (action - 1) + 0.05 * toy_hash(t->salt, s->k, action, 0);
    if (action != 0 && fabs(s->drift) > 0.05) {
      fall = 1;
      ran = 0.5 * seconds;
    }
  } else if (t->kind == TOY_HASH) {
    err = 0.5 * toy_hash(t->salt, s->k, action, 0);
    if (full && toy_hash(t->salt, s->k, action, 1) < 0.125) {
      fall = 1;
      ran = 0.5 * seconds;
    }
  }
  s->t += ran;
  if (full) {
    s->k++;
    s->last = action;
  }
  acc->time += ran;
  acc->vel_err2 += err * err * ran;
  acc->progress += ran;
  t->simulated += ran;
  if (fall) {
    s->fallen = 1;
    acc->terminal = 1;
  }
  return MCP_OK;
}

static int toy_terminal(void *ctx, const void *state) {
  (void)ctx;
  return ((const toy_state *)state)->fallen;
}

static void toy_perturb(void *ctx, void *state, const double *dv) {
  const toy *t = ctx;
  if (t->kind == TOY_NOISY) ((toy_state *)state)->drift += dv[0];
}

static void toy_observe(void *ctx, const void *state, mcp_obs *out) {
  (void)ctx;
  memset(out, 0, sizeof *out);
  out->t = ((const toy_state *)state)->t;
}

static int toy_validate(void *ctx, const void *state) {
  (void)ctx;
  const toy_state *s = state;
  return isfinite(s->t) && s->k >= 0 ? MCP_OK : MCP_ERR_STATE;
}

static int toy_params(void *ctx, int action, double *params, int max) {
  (void)ctx;
  if (max < 1) return 0;
  params[0] = action;
  return 1;
}

static double toy_now(void *user) { return ((toy *)user)->now; }

void toy_init(toy *t, int kind, int n_actions) {
  memset(t, 0, sizeof *t);
  t->kind = kind;
  t->key[0] = 1;
  t->key[1] = 2;
  t->key[2] = 0;
  t->salt = 12345;
  for (int a = 0; a < MCP_MAX_ACTIONS; a++) t->err[a] = 0.1 + 0.05 * a;
  t->dom = (mcp_domain){
      .name = "toy",
      .state_size = sizeof(toy_state),
      .n_actions = n_actions,
      .action_names = toy_names,
      .default_action = 0,
      .cycle = 0.3,
      .goal_speed = 1.0,
      .n_noise = kind == TOY_NOISY ? 1 : 0,
      .ctx = t,
      .advance = toy_advance,
      .terminal = toy_terminal,
      .perturb = toy_perturb,
      .observe = toy_observe,
      .validate = toy_validate,
      .action_params = toy_params,
  };
}

toy *toy_fresh(toy *t, int kind, int n_actions) {
  toy_init(t, kind, n_actions);
  return t;
}

void toy_start(toy_state *s) {
  memset(s, 0, sizeof *s);
  s->last = -1;
}

void toy_count_reset(toy *t) {
  t->advances = 0;
  t->asked = 0.0;
  t->simulated = 0.0;
}

mcp_clock toy_clock(toy *t) {
  mcp_clock c = {toy_now, t};
  return c;
}

mcp_planner *toy_planner_new(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                             int *err) {
  size_t n = mcp_planner_size(cfg, dom);
  void *buf = aligned_alloc(16, n ? (n + 15) / 16 * 16 : 16);
  mcp_planner *p = mcp_planner_init(cfg, dom, buf, n, err);
  if (!p) free(buf);
  return p;
}

mcp_planner *toy_planner_make(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  int err = 99;
  mcp_planner *p = toy_planner_new(cfg, dom, &err);
  if (!p || err != MCP_OK) fail_msg("planner init: %s", mcp_strerror(err));
  return p;
}

void toy_planner_free(mcp_planner *p) {
  mcp_planner_stop(p);
  free(p);
}

void toy_record_cycle(void *user, int cycle, const mcp_obs *o, int action,
                      const mcp_cycle_stats *st) {
  toy_record *r = user;
  if (cycle >= TOY_MAX_CYC) return;
  r->action[cycle] = action;
  r->st[cycle] = *st;
  r->x[cycle] = o->x;
  r->n = cycle + 1;
}

int toy_stats_equal(const mcp_cycle_stats *x, const mcp_cycle_stats *y) {
  if (x->sim_seconds != y->sim_seconds || x->rollouts != y->rollouts ||
      x->nodes_used != y->nodes_used || x->nodes_free != y->nodes_free ||
      x->high_water != y->high_water || x->end != y->end ||
      x->best_reward != y->best_reward || x->best_len != y->best_len ||
      x->best_cut != y->best_cut)
    return 0;
  return memcmp(x->best_plan, y->best_plan, sizeof(int) * (size_t)x->best_len) == 0;
}

int toy_plan_alike(mcp_planner *const *p, int n, const void *state, int exec,
                   int *a, mcp_cycle_stats *cs) {
  for (int t = 0; t < n; t++) {
    int at;
    mcp_cycle_stats ct;
    int rc = mcp_planner_plan(p[t], state, exec, NULL, &at, &ct);
    if (rc != MCP_OK) return rc;
    if (t == 0) {
      *a = at;
      *cs = ct;
    } else if (at != *a || !toy_stats_equal(&ct, cs)) {
      return 1;
    }
  }
  return 0;
}

int toy_world_alike(mcp_planner *const *p, int n, mcp_world *w, int cycles, int upright) {
  const mcp_domain *d = mcp_world_domain(w);
  void *state = malloc(d->state_size);
  if (!state) return MCP_ERR_SIZE;
  mcp_world_start(w, state);
  int exec = d->default_action, rc = 0;
  for (int cyc = 0; cyc < cycles && !rc; cyc++) {
    int a;
    mcp_cycle_stats cs;
    if ((rc = toy_plan_alike(p, n, state, exec, &a, &cs)) != 0) break;
    if (cs.rollouts <= 0) rc = 2;
    mcp_features f = {0};
    if (!rc && (rc = d->advance(d->ctx, state, exec, d->cycle, &f)) == MCP_OK && upright &&
        f.terminal)
      rc = 3;
    exec = a;
  }
  free(state);
  return rc;
}

void toy_world_step(toy *w, toy_state *s, int action) {
  mcp_features f = {0};
  w->dom.advance(w->dom.ctx, s, action, w->dom.cycle, &f);
  if (s->fallen) toy_start(s);
}

int toy_walk(mcp_planner *p, toy *w, int cycles) {
  toy_state s;
  toy_start(&s);
  int exec = 0;
  for (int cyc = 0; cyc < cycles; cyc++) {
    int a;
    mcp_cycle_stats cs;
    int e = mcp_planner_plan(p, &s, exec, NULL, &a, &cs);
    if (e != MCP_OK) return e;
    toy_world_step(w, &s, exec);
    exec = a;
  }
  return MCP_OK;
}

void toy_mt_init(toy_mt *m, int kind, int n_actions, uint64_t salt) {
  toy_init(&m->main, kind, n_actions);
  m->main.salt = salt;
  for (int i = 0; i < TOY_MT - 1; i++) {
    toy_init(&m->extra[i], kind, n_actions);
    m->extra[i].salt = salt;
    m->extra_ptr[i] = &m->extra[i];
  }
  m->main.dom.worker_ctx = m->extra_ptr;
  m->main.dom.n_worker_ctx = TOY_MT - 1;
}

void toy_mt_count_reset(toy_mt *m) {
  toy_count_reset(&m->main);
  for (int i = 0; i < TOY_MT - 1; i++) toy_count_reset(&m->extra[i]);
}

double toy_mt_simulated(const toy_mt *m) {
  double s = m->main.simulated;
  for (int i = 0; i < TOY_MT - 1; i++) s += m->extra[i].simulated;
  return s;
}

int toy_world_threads_alike(const mcp_planner_cfg *cfg, mcp_world *w, int max_threads,
                            int cycles, int upright) {
  mcp_planner *p[TOY_MAX_ALIKE] = {0};
  int n = max_threads < TOY_MAX_ALIKE ? max_threads : TOY_MAX_ALIKE;
  for (int t = 0; t < n; t++) {
    mcp_planner_cfg c = *cfg;
    c.threads = t + 1;
    p[t] = toy_planner_make(&c, mcp_world_domain(w));
  }
  int rc = toy_world_alike(p, n, w, cycles, upright);
  for (int t = 0; t < n; t++) toy_planner_free(p[t]);
  return rc;
}

mcp_world *toy_world_open(const char *domain, const char *terrain, uint64_t seed,
                          int threads) {
  mcp_world_cfg wc = {domain, terrain, seed, NULL};
  char why[256];
  mcp_world *w = mcp_world_create(&wc, why, sizeof why);
  if (!w) fail_msg("world %s %s: %s", domain, terrain, why);
  if (mcp_world_threads(w, threads) != MCP_OK) fail_msg("world: %d threads", threads);
  return w;
}

int toy_mt_lockstep(const mcp_planner_cfg *cfg, int kind, int n_actions, uint64_t salt,
                    int cycles, long *rollouts) {
  static toy_mt m[TOY_MT];
  mcp_planner *p[TOY_MT];
  for (int t = 0; t < TOY_MT; t++) {
    toy_mt_init(&m[t], kind, n_actions, salt);
    mcp_planner_cfg c = *cfg;
    c.threads = t + 1;
    p[t] = toy_planner_make(&c, &m[t].main.dom);
  }
  toy w;
  toy_state s;
  toy_world_start(&w, &s, kind, n_actions, salt);
  int exec = 0, rc = 0;
  *rollouts = 0;
  for (int cyc = 0; cyc < cycles && rc == 0; cyc++) {
    for (int t = 0; t < TOY_MT; t++) toy_mt_count_reset(&m[t]);
    int a;
    mcp_cycle_stats cs;
    rc = toy_plan_alike(p, TOY_MT, &s, exec, &a, &cs);
    /* Every planner's seconds as its contexts ran them. */
    for (int t = 0; t < TOY_MT && rc == 0; t++) {
      double ran = toy_mt_simulated(&m[t]);
      if (fabs(ran - cs.sim_seconds) > 1e-9 || ran > cfg->budget + 1e-9) rc = 2;
    }
    *rollouts += cs.rollouts;
    toy_world_step(&w, &s, exec);
    exec = a;
  }
  for (int t = 0; t < TOY_MT; t++) toy_planner_free(p[t]);
  return rc;
}

mcp_planner_cfg toy_cfg(mcp_planner_kind kind, double horizon, double budget, uint64_t seed) {
  mcp_planner_cfg c;
  mcp_planner_cfg_default(&c, kind);
  c.horizon = horizon;
  c.budget = budget;
  c.seed = seed;
  return c;
}

mcp_episode_cfg toy_episode_cfg(double duration, double noise, uint64_t noise_seed) {
  mcp_episode_cfg ec;
  mcp_episode_cfg_default(&ec);
  ec.duration = duration;
  ec.noise = noise;
  ec.noise_seed = noise_seed;
  return ec;
}

void toy_walk_noalloc(mcp_planner *p, int kind, int n_actions, int cycles) {
  toy w;
  toy_init(&w, kind, n_actions);
  test_alloc_counts before = test_alloc_get();
  assert_int_equal(toy_walk(p, &w, cycles), MCP_OK);
  assert_int_equal(test_alloc_since(before), 0);
}

mcp_cycle_stats toy_plan_start(mcp_planner *p, int exec, int *a) {
  toy_state s;
  toy_start(&s);
  mcp_cycle_stats cs;
  *a = toy_plan(p, &s, exec, &cs);
  return cs;
}

int toy_plan(mcp_planner *p, const void *s, int exec, mcp_cycle_stats *cs) {
  int a = -1;
  assert_int_equal(mcp_planner_plan(p, s, exec, NULL, &a, cs), MCP_OK);
  return a;
}

int toy_plan_counted(mcp_planner *p, toy *t, const void *s, int exec, mcp_cycle_stats *cs) {
  toy_count_reset(t);
  return toy_plan(p, s, exec, cs);
}

toy_loop toy_loop_begin(mcp_planner *p, toy *t, toy *w) {
  toy_loop l = {.p = p, .t = t, .w = w, .cyc = -1, .exec = 0, .a = -1};
  toy_start(&l.s);
  return l;
}

int toy_loop_next(toy_loop *l, int cycles) {
  if (l->cyc >= 0) {
    toy_world_step(l->w, &l->s, l->exec);
    l->exec = l->a;
  }
  if (++l->cyc >= cycles) return 0;
  l->a = l->t ? toy_plan_counted(l->p, l->t, &l->s, l->exec, &l->cs)
              : toy_plan(l->p, &l->s, l->exec, &l->cs);
  return 1;
}

void *toy_state_alloc(const mcp_domain *d) {
  void *s = aligned_alloc(64, (d->state_size + 63) / 64 * 64);
  assert_non_null(s);
  return s;
}

void toy_world_start(toy *w, toy_state *s, int kind, int n_actions, uint64_t salt) {
  toy_init(w, kind, n_actions);
  w->salt = salt;
  toy_start(s);
}
