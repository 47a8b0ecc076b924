#include <math.h>
#include <stdint.h>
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

static int plan_layout(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                       layout *lo) {
  if (!cfg || !dom) return MCP_ERR_ARG;
  memset(lo, 0, sizeof *lo);
  if (dom->n_actions < 1 || dom->n_actions > MCP_MAX_ACTIONS ||
      dom->state_size == 0 || dom->state_size > ((size_t)1 << 24) ||
      !dom->advance || !isfinite(dom->cycle) || !(dom->cycle > 0.0))
    return MCP_ERR_CONFIG;
  if ((unsigned)cfg->kind >= MCP_PLANNER__COUNT) return MCP_ERR_CONFIG;
  if (cfg->blind_action < -1 || cfg->blind_action >= dom->n_actions)
    return MCP_ERR_CONFIG;
  if (!isfinite(cfg->horizon) || !isfinite(cfg->budget) ||
      !isfinite(cfg->deadline) || !isfinite(cfg->cp) || cfg->deadline < 0.0 ||
      cfg->cp < 0.0 || !(cfg->budget > 0.0) || cfg->max_nodes < 0)
    return MCP_ERR_CONFIG;
  double steps = cfg->horizon / dom->cycle;
  if (!(steps >= 1.0 - 1e-9) || steps > MCP_MAX_PLAN + 1e-9) return MCP_ERR_CONFIG;
  lo->depth_max = (int)floor(steps + 1e-9);
  if (mcp_reward_check(&cfg->reward, lo->depth_max * dom->cycle) != MCP_OK)
    return MCP_ERR_CONFIG;
  if (cfg->dgen && !cfg->dgen->pick) return MCP_ERR_CONFIG;
  /* 0 reads as the default, so zeroed configs keep working. */
  lo->threads = cfg->threads == 0 ? 1 : cfg->threads;
  lo->batch = cfg->batch == 0 ? MCP_DEFAULT_BATCH : cfg->batch;
  if (lo->threads < 1 || lo->threads > MCP_MAX_THREADS || lo->batch < 1 ||
      lo->batch > MCP_MAX_BATCH)
    return MCP_ERR_CONFIG;
  for (int i = 1; i < lo->threads && cfg->kind != MCP_PLANNER_BLIND; i++)
    if (i > dom->n_worker_ctx && !dom->ctx_shared) return MCP_ERR_CONFIG;

  lo->off_pred = align16(sizeof(mcp_planner));
  lo->off_jobs = lo->off_pred + align16(dom->state_size);
  lo->off_pool = lo->off_jobs + align16(sizeof(mcp_job) * (size_t)lo->batch);
  lo->off_open = lo->off_pool;
  lo->total = lo->off_pool;
  if (cfg->kind == MCP_PLANNER_BLIND) return MCP_OK;

  /* The prediction must fit, or no cycle could ever plan. */
  if (cfg->budget < dom->cycle) return MCP_ERR_CONFIG;
  int n = dom->n_actions;
  double want = cfg->max_nodes;
  /* One block per simulated segment is the most a cycle can use; with
   * re-rooting the kept subtree gets as much again (uct.c keeps it only
   * while a cycle's worth stays free). */
  double segs = ceil(cfg->budget / dom->cycle - 1e-9) + 1.0;
  if (segs > MCP_POOL_MAX) return MCP_ERR_CONFIG;
  lo->segs_max = (int)segs;
  if (cfg->max_nodes == 0) want = 1.0 + n * segs * (cfg->reroot ? 2.0 : 1.0);
  if (want > MCP_POOL_MAX) return MCP_ERR_CONFIG;
  lo->cap = mcp_pool_capacity((int)want, n);
  if (lo->cap == 0) return MCP_ERR_CONFIG;
  lo->off_open = lo->off_pool + align16(mcp_pool_bytes(lo->cap, dom->state_size));
  lo->total = lo->off_open;
  if (cfg->kind == MCP_PLANNER_MCDS)
    lo->total += align16(mcds_open_bytes(lo->depth_max, n, lo->cap));
  return MCP_OK;
}

size_t mcp_planner_size(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  layout lo;
  return plan_layout(cfg, dom, &lo) == MCP_OK ? lo.total : 0;
}

mcp_planner *mcp_planner_init(const mcp_planner_cfg *cfg,
                              const mcp_domain *dom, void *buf, size_t size,
                              int *err) {
  layout lo;
  int e = plan_layout(cfg, dom, &lo);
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

int mcp_planner_plan_states(const mcp_planner *p, const int *plan, int len,
                            const void **states, int max) {
  /* Read-only: a walk down the tree from the root along the plan's
   * actions, stopping where the tree does not hold the next segment. */
  if (!p || !states || max <= 0 || p->cfg.kind == MCP_PLANNER_BLIND) return 0;
  const mcp_pool *pl = &p->pool;
  if (pl->used <= 0 || !(pl->node[0].flags & MCP_NODE_SIM)) return 0;
  int n = 0, node = 0;
  states[n++] = mcp_pool_state(pl, 0);
  for (int k = 0; plan && k < len && n < max; k++) {
    const mcp_node *nd = &pl->node[node];
    if (nd->child < 0 || plan[k] < 0 || plan[k] >= p->n_actions) break;
    int c = nd->child + plan[k];
    if (!(pl->node[c].flags & MCP_NODE_SIM)) break;
    states[n++] = mcp_pool_state(pl, c);
    node = c;
  }
  return n;
}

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
  p->falls = 0;
  if (p->cfg.kind == MCP_PLANNER_UCT)
    uct_plan(p, executing, f.terminal != 0, action, st);
  else
    mcds_plan(p, executing, f.terminal != 0, action, st);

  st->sim_seconds = p->budget.used;
  st->rollouts = p->rollouts;
  st->falls = p->falls;
  st->nodes_used = p->pool.used;
  st->nodes_free = p->pool.cap - p->pool.used;
  st->high_water = p->pool.high_water;
  st->wall_seconds = mcp_budget_wall(&p->budget);
  return MCP_OK;
}
