#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "core/work.h"
#include "mcplan/reward.h"

#include "core/noalloc.h"

/* Slots beyond this are a configuration error, not a big allocation. */
#define MCP_POOL_MAX (1 << 22)

static const char *const kind_names[MCP_PLANNER__COUNT] = {"blind", "uct", "mcds"};
static const char *const end_names[MCP_END__COUNT] = {"budget", "deadline",
                                                      "pool_full", "exhausted"};

const char *mcp_planner_name(mcp_planner_kind k) {
  return (unsigned)k < MCP_PLANNER__COUNT ? kind_names[k] : "unknown";
}

const char *mcp_end_name(mcp_end e) {
  return (unsigned)e < MCP_END__COUNT ? end_names[e] : "unknown";
}

int mcp_planner_parse(const char *name) {
  if (!name) return -1;
  for (int k = 0; k < MCP_PLANNER__COUNT; k++)
    if (strcmp(name, kind_names[k]) == 0) return k;
  return -1;
}

void mcp_planner_cfg_default(mcp_planner_cfg *cfg, mcp_planner_kind kind) {
  memset(cfg, 0, sizeof *cfg);
  cfg->kind = kind;
  cfg->horizon = 3.0;
  cfg->budget = 30.0;
  cfg->deadline = 0.0;
  cfg->cp = 1.0;
  cfg->max_nodes = 0;
  cfg->seed = 1;
  cfg->blind_action = -1;
  cfg->reroot = 0;
  cfg->no_seed = 0;
  mcp_reward_cfg_default(&cfg->reward);
  cfg->dgen = NULL;
  cfg->threads = 1;
  cfg->batch = MCP_DEFAULT_BATCH;
}

static size_t align16(size_t n) { return (n + 15u) & ~(size_t)15u; }

/* Everything the config and domain imply, checked once. */
typedef struct layout {
  int depth_max, cap, segs_max, threads, batch;
  size_t off_pred, off_jobs, off_pool, off_open, total;
} layout;

/* A configuration error with its reason, when the caller asked for one
 * (mcp_planner_check). Reasons start with the config field's name. */
#define BAD(...)                                   \
  do {                                             \
    if (why && wn) snprintf(why, wn, __VA_ARGS__); \
    return MCP_ERR_CONFIG;                         \
  } while (0)

static int plan_layout(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                       layout *lo, char *why, size_t wn) {
  if (!cfg || !dom) return MCP_ERR_ARG;
  memset(lo, 0, sizeof *lo);
  if (dom->n_actions < 1 || dom->n_actions > MCP_MAX_ACTIONS ||
      dom->state_size == 0 || dom->state_size > ((size_t)1 << 24) ||
      !dom->advance || !isfinite(dom->cycle) || !(dom->cycle > 0.0))
    BAD("domain %s: not a valid domain", dom->name ? dom->name : "?");
  if ((unsigned)cfg->kind >= MCP_PLANNER__COUNT) BAD("kind %d: no such planner", (int)cfg->kind);
  if (cfg->blind_action < -1 || cfg->blind_action >= dom->n_actions)
    BAD("blind_action %d: not in [-1, %d]", cfg->blind_action, dom->n_actions - 1);
  if (!isfinite(cfg->horizon)) BAD("horizon %g: not finite", cfg->horizon);
  if (!isfinite(cfg->budget) || !(cfg->budget > 0.0))
    BAD("budget %g: must be finite and > 0", cfg->budget);
  if (!isfinite(cfg->deadline) || cfg->deadline < 0.0)
    BAD("deadline %g: must be finite and >= 0", cfg->deadline);
  if (!isfinite(cfg->cp) || cfg->cp < 0.0) BAD("cp %g: must be finite and >= 0", cfg->cp);
  if (cfg->max_nodes < 0) BAD("max_nodes %d: must be >= 0", cfg->max_nodes);
  double steps = cfg->horizon / dom->cycle;
  if (!(steps >= 1.0 - 1e-9) || steps > MCP_MAX_PLAN + 1e-9)
    BAD("horizon %g: must be in [%g, %g] s (1 to %d cycles of %g s)", cfg->horizon,
        dom->cycle, MCP_MAX_PLAN * dom->cycle, MCP_MAX_PLAN, dom->cycle);
  lo->depth_max = (int)floor(steps + 1e-9);
  if (mcp_reward_check(&cfg->reward, lo->depth_max * dom->cycle) != MCP_OK)
    BAD("reward: invalid weights for a %g s horizon (see reward.h)",
        lo->depth_max * dom->cycle);
  if (cfg->dgen && !cfg->dgen->pick) BAD("dgen: no pick function");
  /* 0 reads as the default, so zeroed configs keep working. */
  lo->threads = cfg->threads == 0 ? 1 : cfg->threads;
  lo->batch = cfg->batch == 0 ? MCP_DEFAULT_BATCH : cfg->batch;
  if (lo->threads < 1 || lo->threads > MCP_MAX_THREADS)
    BAD("threads %d: must be in [1, %d]", cfg->threads, MCP_MAX_THREADS);
  if (lo->batch < 1 || lo->batch > MCP_MAX_BATCH)
    BAD("batch %d: must be in [1, %d]", cfg->batch, MCP_MAX_BATCH);
  for (int i = 1; i < lo->threads && cfg->kind != MCP_PLANNER_BLIND; i++)
    if (i > dom->n_worker_ctx && !dom->ctx_shared)
      BAD("threads %d: the %s domain has contexts for %d", lo->threads,
          dom->name ? dom->name : "?", dom->n_worker_ctx + 1);

  lo->off_pred = align16(sizeof(mcp_planner));
  lo->off_jobs = lo->off_pred + align16(dom->state_size);
  lo->off_pool = lo->off_jobs + align16(sizeof(mcp_job) * (size_t)lo->batch);
  lo->off_open = lo->off_pool;
  lo->total = lo->off_pool;
  if (cfg->kind == MCP_PLANNER_BLIND) return MCP_OK;

  /* The prediction must fit, or no cycle could ever plan. */
  if (cfg->budget < dom->cycle)
    BAD("budget %g: below one cycle (%g simulated s), the least a search needs",
        cfg->budget, dom->cycle);
  int n = dom->n_actions;
  double want = cfg->max_nodes;
  /* One block per simulated segment is the most a cycle can use; with
   * re-rooting the kept subtree gets as much again (uct.c keeps it only
   * while a cycle's worth stays free). */
  double segs = ceil(cfg->budget / dom->cycle - 1e-9) + 1.0;
  if (segs > MCP_POOL_MAX)
    BAD("budget %g: more than %d cycles of %g s", cfg->budget, MCP_POOL_MAX, dom->cycle);
  lo->segs_max = (int)segs;
  if (cfg->max_nodes == 0) want = 1.0 + n * segs * (cfg->reroot ? 2.0 : 1.0);
  if (want > MCP_POOL_MAX) {
    if (cfg->max_nodes) BAD("max_nodes %d: above the pool's limit %d", cfg->max_nodes, MCP_POOL_MAX);
    BAD("budget %g: needs %.0f nodes, above the pool's limit %d", cfg->budget, want,
        MCP_POOL_MAX);
  }
  lo->cap = mcp_pool_capacity((int)want, n);
  if (lo->cap == 0)
    BAD("max_nodes %d: a tree needs at least %d (the root and one per action)",
        (int)want, 1 + n);
  lo->off_open = lo->off_pool + align16(mcp_pool_bytes(lo->cap, dom->state_size));
  lo->total = lo->off_open;
  if (cfg->kind == MCP_PLANNER_MCDS)
    lo->total += align16(mcds_open_bytes(lo->depth_max, n, lo->cap));
  return MCP_OK;
}

#undef BAD

int mcp_planner_check(const mcp_planner_cfg *cfg, const mcp_domain *dom, char *why,
                      size_t why_len) {
  layout lo;
  if (why && why_len) why[0] = '\0';
  int e = plan_layout(cfg, dom, &lo, why, why_len);
  if (e != MCP_OK && why && why_len && !why[0]) snprintf(why, why_len, "%s", mcp_strerror(e));
  return e;
}

size_t mcp_planner_size(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  layout lo;
  return plan_layout(cfg, dom, &lo, NULL, 0) == MCP_OK ? lo.total : 0;
}

mcp_planner *mcp_planner_init(const mcp_planner_cfg *cfg,
                              const mcp_domain *dom, void *buf, size_t size,
                              int *err) {
  layout lo;
  int e = plan_layout(cfg, dom, &lo, NULL, 0);
  if (e == MCP_OK && (!buf || ((uintptr_t)buf & 15u) != 0)) e = MCP_ERR_ARG;
  if (e == MCP_OK && size < lo.total) e = MCP_ERR_SIZE;
  if (err) *err = e;
  if (e != MCP_OK) return NULL;

  unsigned char *base = buf;
  mcp_planner *p = buf;
  memset(p, 0, sizeof *p);
  p->cfg = *cfg;
  p->dom = dom;
  p->n_actions = dom->n_actions;
  p->depth_max = lo.depth_max;
  p->cycle = dom->cycle;
  p->horizon_time = lo.depth_max * dom->cycle;
  p->segs_max = lo.segs_max;
  p->blind_action = cfg->blind_action >= 0 ? cfg->blind_action : dom->default_action;
  if (p->blind_action < 0 || p->blind_action >= dom->n_actions) p->blind_action = 0;
  p->dgen = cfg->dgen ? cfg->dgen : &mcp_dgen_uniform;
  p->pred = base + lo.off_pred;
  mcp_pool_lay(&p->pool, base + lo.off_pool, lo.cap, dom->n_actions, dom->state_size);
  if (cfg->kind == MCP_PLANNER_MCDS) mcds_open_lay(p, (int *)(void *)(base + lo.off_open), lo.cap);
  p->job = (mcp_job *)(void *)(base + lo.off_jobs);
  p->batch = lo.batch;
  p->n_threads = cfg->kind == MCP_PLANNER_BLIND ? 1 : lo.threads;
  for (int i = 0; i < p->n_threads; i++) {
    p->worker[i].p = p;
    p->worker[i].ctx = i == 0 || i > dom->n_worker_ctx ? dom->ctx : dom->worker_ctx[i - 1];
  }
  mcp_planner_reset(p);
  e = mcp_workers_start(p);
  if (err) *err = e;
  return e == MCP_OK ? p : NULL;
}

void mcp_planner_fini(mcp_planner *p) {
  if (p) mcp_workers_stop(p);
}

void mcp_planner_reset(mcp_planner *p) {
  mcp_rng_seed(&p->rng, p->cfg.seed);
  mcp_pool_clear(&p->pool);
  p->seed_len = 0;
  p->seed_first = -1;
  p->tree_live = 0;
  p->chosen = -1;
  for (int d = 0; d < MCP_MAX_PLAN; d++) p->open_n[d] = 0;
}

const mcp_planner_cfg *mcp_planner_cfg_of(const mcp_planner *p) { return &p->cfg; }

int mcp_planner_plan(mcp_planner *p, const void *state, int executing,
                     const mcp_clock *clock, int *action,
                     mcp_cycle_stats *stats) {
  if (!p || !state || !action) return MCP_ERR_ARG;
  const mcp_domain *dom = p->dom;
  if (executing < 0 || executing >= p->n_actions) return MCP_ERR_ACTION;
  if (dom->validate) {
    int e = dom->validate(dom->ctx, state);
    if (e != MCP_OK) return e < 0 ? e : MCP_ERR_STATE;
  }
  mcp_cycle_stats local;
  mcp_cycle_stats *st = stats ? stats : &local;
  memset(st, 0, sizeof *st);

  if (p->cfg.kind == MCP_PLANNER_BLIND) {
    blind_plan(p, action, st);
    return MCP_OK;
  }

  /* Predict the next boundary into scratch first: if the domain fails
   * here the error is returned with the tree, seed and RNG untouched. */
  mcp_budget_start(&p->budget, p->cfg.budget, p->cfg.deadline, clock);
  double granted = mcp_budget_take(&p->budget, p->cycle);
  mcp_features f;
  memset(&f, 0, sizeof f);
  memcpy(p->pred, state, dom->state_size);
  int e = dom->advance(dom->ctx, p->pred, executing, granted, &f);
  if (e != MCP_OK) return e;
  mcp_budget_settle(&p->budget, granted, f.time);

  p->rollouts = 0;
  if (p->cfg.kind == MCP_PLANNER_UCT)
    uct_plan(p, executing, f.terminal != 0, action, st);
  else
    mcds_plan(p, executing, f.terminal != 0, action, st);

  st->sim_seconds = p->budget.used;
  st->rollouts = p->rollouts;
  st->nodes_used = p->pool.used;
  st->nodes_free = p->pool.cap - p->pool.used;
  st->high_water = p->pool.high_water;
  st->wall_seconds = mcp_budget_wall(&p->budget);
  return MCP_OK;
}
