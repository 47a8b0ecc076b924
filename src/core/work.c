/* The shared workspace: one layout for every kind, checked once, then the
 * prediction and the stats around the kind's own plan (see work.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "core/work.h"
#include "mcplan/reward.h"

#include "core/noalloc.h"

/* Slots beyond this are a configuration error, not a big allocation. */
#define MCP_POOL_MAX (1 << 22)

static size_t align16(size_t n) { return (n + 15u) & ~(size_t)15u; }

/* Everything the config and domain imply, checked once. */
typedef struct layout {
  int depth_max, cap, segs_max, threads, batch, samples, checks;
  size_t srec, sfeat, slot_bytes; /* noise samples: see mcp_planner */
  size_t off_pred, off_jobs, off_xi, off_chk, off_pool, off_own, total;
} layout;

/* A configuration error with its reason, when the caller asked for one
 * (mcp_work_check). Reasons start with the config field's name. */
#define BAD(...)                                   \
  do {                                             \
    if (why && wn) snprintf(why, wn, __VA_ARGS__); \
    return MCP_ERR_CONFIG;                         \
  } while (0)

/* Stage 1: the domain, the times and the reward; the plan's depth. */
static int check_times(const mcp_planner_cfg *cfg, const mcp_domain *dom, layout *lo, char *why,
                       size_t wn) {
  if (dom->n_actions < 1 || dom->n_actions > MCP_MAX_ACTIONS ||
      dom->state_size == 0 || dom->state_size > ((size_t)1 << 24) ||
      !dom->advance || !isfinite(dom->cycle) || !(dom->cycle > 0.0))
    BAD("domain %s: not a valid domain", dom->name ? dom->name : "?");
  if (!isfinite(cfg->horizon)) BAD("horizon %g: not finite", cfg->horizon);
  if (!isfinite(cfg->budget) || !(cfg->budget > 0.0))
    BAD("budget %g: must be finite and > 0", cfg->budget);
  if (!isfinite(cfg->deadline) || cfg->deadline < 0.0)
    BAD("deadline %g: must be finite and >= 0", cfg->deadline);
  if (cfg->max_nodes < 0) BAD("max_nodes %d: must be >= 0", cfg->max_nodes);
  double steps = cfg->horizon / dom->cycle;
  if (!(steps >= 1.0 - 1e-9) || steps > MCP_MAX_PLAN + 1e-9)
    BAD("horizon %g: must be in [%g, %g] s (1 to %d cycles of %g s)", cfg->horizon,
        dom->cycle, MCP_MAX_PLAN * dom->cycle, MCP_MAX_PLAN, dom->cycle);
  lo->depth_max = (int)floor(steps + 1e-9);
  if (mcp_reward_check(&cfg->reward, lo->depth_max * dom->cycle) != MCP_OK)
    BAD("reward: invalid weights for a %g s horizon (see reward.h)",
        lo->depth_max * dom->cycle);
  return MCP_OK;
}

/* Stage 2: threads, batches and noise samples, and what the domain must
 * offer for them (`cycles`: the kind's pool cycles, 0 for no tree). */
static int check_parallel(const mcp_planner_cfg *cfg, const mcp_domain *dom, int cycles,
                          layout *lo, char *why, size_t wn) {
  /* 0 reads as the default, so zeroed configs keep working. */
  lo->threads = cfg->threads == 0 ? 1 : cfg->threads;
  lo->batch = cfg->batch == 0 ? MCP_DEFAULT_BATCH : cfg->batch;
  if (lo->threads < 1 || lo->threads > MCP_MAX_THREADS)
    BAD("threads %d: must be in [1, %d]", cfg->threads, MCP_MAX_THREADS);
  if (lo->batch < 1 || lo->batch > MCP_MAX_BATCH)
    BAD("batch %d: must be in [1, %d]", cfg->batch, MCP_MAX_BATCH);
  /* Noise samples: K records per node, each a state and its features. */
  if (cfg->noise_samples < 0 || cfg->noise_samples > MCP_MAX_SAMPLES)
    BAD("noise_samples %d: must be in [0, %d]", cfg->noise_samples, MCP_MAX_SAMPLES);
  if (!isfinite(cfg->plan_noise) || cfg->plan_noise < 0.0)
    BAD("plan_noise %g: must be finite and >= 0", cfg->plan_noise);
  if (cfg->noise_tree != 0 && cfg->noise_tree != 1)
    BAD("noise_tree %d: must be 0 or 1", cfg->noise_tree);
  if (!isfinite(cfg->noise_share) || !(cfg->noise_share > 0.0) || !(cfg->noise_share < 1.0))
    BAD("noise_share %g: must be in (0, 1)", cfg->noise_share);
  if (!isfinite(cfg->noise_window) || cfg->noise_window < 0.0)
    BAD("noise_window %g: must be finite and >= 0", cfg->noise_window);
  if (cfg->noise_rank != 0 && cfg->noise_rank != 1)
    BAD("noise_rank %d: must be 0 (falls) or 1 (mean)", cfg->noise_rank);
  int k_all = cfg->noise_samples;
  lo->samples = cfg->noise_tree ? k_all : 0;
  lo->checks = cfg->noise_tree ? 0 : k_all;
  if (dom->n_sample_ctx < 0 || (dom->n_sample_ctx > 0 && !dom->sample_ctx))
    BAD("sample_ctx: %d sampled worlds without their contexts", dom->n_sample_ctx);
  if (dom->n_sample_ctx > 0 && lo->threads > 1 && !dom->ctx_shared)
    BAD("threads %d: sampled worlds are shared by the threads, and the %s domain's "
        "contexts cannot be",
        lo->threads, dom->name ? dom->name : "?");
  if (k_all > 0 && (!dom->perturb || dom->n_noise < 1 || dom->n_noise > MCP_MAX_NOISE))
    BAD("noise_samples %d: the %s domain has no noise model (perturb, n_noise 1 to %d)",
        k_all, dom->name ? dom->name : "?", MCP_MAX_NOISE);
  for (int i = 1; i < lo->threads && cycles > 0; i++)
    if (i > dom->n_worker_ctx && !dom->ctx_shared)
      BAD("threads %d: the %s domain has contexts for %d", lo->threads,
          dom->name ? dom->name : "?", dom->n_worker_ctx + 1);
  return MCP_OK;
}

/* Stage 3: where everything before the pool goes (no checks). */
static void place(const mcp_planner_cfg *cfg, const mcp_domain *dom, layout *lo) {
  int k_all = cfg->noise_samples;
  lo->sfeat = align16(dom->state_size);
  lo->srec = lo->sfeat + align16(sizeof(mcp_features));
  lo->slot_bytes = lo->samples ? lo->srec * (size_t)lo->samples : dom->state_size;
  lo->off_pred = align16(sizeof(mcp_planner));
  lo->off_jobs = lo->off_pred + align16(dom->state_size);
  lo->off_xi = lo->off_jobs + align16(sizeof(mcp_job) * (size_t)lo->batch);
  lo->off_chk = lo->off_xi + align16(sizeof(double) * (size_t)k_all *
                                     (size_t)lo->depth_max *
                                     (size_t)(k_all ? dom->n_noise : 0));
  lo->off_pool = lo->off_chk + (align16(dom->state_size) + align16(sizeof(mcp_features))) *
                                   (size_t)lo->checks;
  lo->off_own = lo->off_pool;
}

/* Stage 4: the tree's pool, for a kind that keeps one (`cycles` > 0): its
 * capacity from the budget (or max_nodes), checked, and its bytes. */
static int size_pool(const mcp_planner_cfg *cfg, const mcp_domain *dom, int cycles, layout *lo,
                     char *why, size_t wn) {
  if (cycles <= 0) return MCP_OK;
  /* The prediction must fit, or no cycle could ever plan. */
  if (cfg->budget < dom->cycle)
    BAD("budget %g: below one cycle (%g simulated s), the least a search needs",
        cfg->budget, dom->cycle);
  int n = dom->n_actions;
  double want = cfg->max_nodes;
  /* One block per simulated segment is the most a cycle can use; a kind
   * that keeps a subtree asks for as much again (and keeps it only
   * while a cycle's worth stays free). */
  double seg_cost = dom->cycle * (lo->samples ? lo->samples : 1);
  double segs = ceil(cfg->budget / seg_cost - 1e-9) + 1.0;
  if (segs > MCP_POOL_MAX)
    BAD("budget %g: more than %d cycles of %g s", cfg->budget, MCP_POOL_MAX, dom->cycle);
  lo->segs_max = (int)segs;
  if (cfg->max_nodes == 0) want = 1.0 + n * segs * cycles;
  if (want > MCP_POOL_MAX) {
    if (cfg->max_nodes)
      BAD("max_nodes %d: above the pool's limit %d", cfg->max_nodes, MCP_POOL_MAX);
    BAD("budget %g: needs %.0f nodes, above the pool's limit %d", cfg->budget, want,
        MCP_POOL_MAX);
  }
  lo->cap = mcp_pool_capacity((int)want, n);
  if (lo->cap == 0)
    BAD("max_nodes %d: a tree needs at least %d (the root and one per action)",
        (int)want, 1 + n);
  lo->off_own = lo->off_pool + align16(mcp_pool_bytes(lo->cap, lo->slot_bytes));
  return MCP_OK;
}

/* The layout, stage by stage: the checks, then the offsets, then the
 * pool, then the kind's own bytes at the end. */
static int plan_layout(const mcp_planner_ops *ops, const mcp_planner_cfg *cfg,
                       const mcp_domain *dom, layout *lo, char *why, size_t wn) {
  if (!ops || !cfg || !dom) return MCP_ERR_ARG;
  memset(lo, 0, sizeof *lo);
  int rc = check_times(cfg, dom, lo, why, wn);
  if (rc) return rc;
  int cycles = ops->pool_cycles(cfg);
  if ((rc = check_parallel(cfg, dom, cycles, lo, why, wn))) return rc;
  place(cfg, dom, lo);
  if ((rc = size_pool(cfg, dom, cycles, lo, why, wn))) return rc;
  mcp_work_dims d = {dom->n_actions, lo->depth_max, lo->cap, dom->state_size};
  lo->total = lo->off_own + align16(ops->bytes(cfg, &d));
  return MCP_OK;
}

#undef BAD

int mcp_work_check(const mcp_planner_ops *ops, const mcp_planner_cfg *cfg,
                   const mcp_domain *dom, char *why, size_t why_len) {
  layout lo;
  return plan_layout(ops, cfg, dom, &lo, why, why_len);
}

int mcp_work_layout(const mcp_planner_ops *ops, const mcp_planner_cfg *cfg,
                    const mcp_domain *dom, mcp_planner_mem *mem) {
  layout lo;
  int e = plan_layout(ops, cfg, dom, &lo, NULL, 0);
  if (mem) {
    memset(mem, 0, sizeof *mem);
    if (e == MCP_OK) {
      mem->buffer_bytes = lo.total;
      mem->pool_nodes = lo.cap;
      mem->pool_bytes = lo.off_own - lo.off_pool;
      mem->arena_bytes = lo.cap > 0 ? mcp_pool_bytes(lo.cap, lo.slot_bytes) -
                                          mcp_pool_bytes(lo.cap, 0)
                                    : 0;
      mem->own_bytes = lo.total - lo.off_own;
    }
  }
  return e;
}

mcp_planner *mcp_work_init(const mcp_planner_ops *ops,
                           const mcp_planner_cfg *cfg, const mcp_domain *dom,
                           void *buf, size_t size, int *err) {
  layout lo;
  int e = plan_layout(ops, cfg, dom, &lo, NULL, 0);
  if (e == MCP_OK && (!buf || ((uintptr_t)buf & 15u) != 0)) e = MCP_ERR_ARG;
  if (e == MCP_OK && size < lo.total) e = MCP_ERR_SIZE;
  if (err) *err = e;
  if (e != MCP_OK) return NULL;

  unsigned char *base = buf;
  mcp_planner *p = buf;
  memset(p, 0, sizeof *p);
  p->cfg = *cfg;
  p->ops = ops;
  p->dom = dom;
  p->n_actions = dom->n_actions;
  p->depth_max = lo.depth_max;
  p->cycle = dom->cycle;
  p->horizon_time = lo.depth_max * dom->cycle;
  p->segs_max = lo.segs_max;
  p->simulates = ops->pool_cycles(cfg) > 0;
  p->pred = base + lo.off_pred;
  p->job = (mcp_job *)(void *)(base + lo.off_jobs);
  p->batch = lo.batch;
  mcp_pool_lay(&p->pool, base + lo.off_pool, lo.cap, dom->n_actions, lo.slot_bytes);
  p->samples = lo.samples;
  p->srec = lo.srec;
  p->sfeat = lo.sfeat;
  p->checks = lo.checks;
  p->chk_window = cfg->noise_window > 0.0
                      ? (int)floor(cfg->noise_window / dom->cycle + 1e-9)
                      : lo.depth_max;
  if (p->chk_window < 1) p->chk_window = 1;
  p->n_noise = lo.samples || lo.checks ? dom->n_noise : 0;
  p->chk_state = base + lo.off_chk;
  p->chk_f = (mcp_features *)(void *)(base + lo.off_chk +
                                      align16(dom->state_size) * (size_t)lo.checks);
  p->xi = (double *)(void *)(base + lo.off_xi);
  p->seg_cost = dom->cycle * (lo.samples ? lo.samples : 1);
  p->own = base + lo.off_own;
  ops->layout(p);
  int n_threads = p->simulates ? lo.threads : 1;
  void *ctx[MCP_MAX_THREADS];
  for (int i = 0; i < n_threads; i++)
    ctx[i] = i == 0 || i > dom->n_worker_ctx ? dom->ctx : dom->worker_ctx[i - 1];
  mcp_work_reset(p);
  e = mcp_workers_init(&p->workers, n_threads, ctx);
  if (err) *err = e;
  return e == MCP_OK ? p : NULL;
}

void mcp_work_stop(mcp_planner *p) {
  if (p) mcp_workers_stop(&p->workers);
}

void mcp_work_reset(mcp_planner *p) {
  mcp_rng_seed(&p->rng, p->cfg.seed);
  mcp_pool_clear(&p->pool);
  p->ops->reset(p);
}

int mcp_work_plan(mcp_planner *p, const void *state, int executing,
                  const mcp_clock *clock, int *action, mcp_cycle_stats *stats) {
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

  if (!p->simulates) {
    p->ops->plan(p, executing, 0, action, st);
    return MCP_OK;
  }

  /* Predict the next boundary into scratch first: if the domain fails
   * here the error is returned with the tree, carried plan and RNG
   * untouched. */
  mcp_budget_start(&p->budget, p->cfg.budget, p->cfg.deadline, clock);
  double granted = mcp_budget_take(&p->budget, p->cycle);
  mcp_features f;
  memset(&f, 0, sizeof f);
  memcpy(p->pred, state, dom->state_size);
  double c0 = mcp_workers_thread_cpu();
  int e = dom->advance(dom->ctx, p->pred, executing, granted, &f);
  if (e != MCP_OK) return e;
  double c_pred = mcp_workers_thread_cpu() - c0;
  mcp_budget_settle(&p->budget, granted, f.time);

  /* This cycle's noise samples, shared by every plan (common random
   * numbers), from the planner's own generator. */
  size_t n_xi = (size_t)(p->samples + p->checks) * (size_t)p->depth_max *
                (size_t)p->n_noise;
  for (size_t k = 0; k < n_xi; k++) p->xi[k] = p->cfg.plan_noise * mcp_rng_normal(&p->rng);

  p->rollouts = 0;
  p->falls = 0;
  p->span_sim = 0.0;
  p->chk_n = p->chk_fell = p->chk_switched = p->chk_switched_first = 0;
  mcp_workers_acct_reset(&p->workers);
  p->ops->plan(p, executing, f.terminal != 0, action, st);

  st->sim_seconds = p->budget.used;
  st->rollouts = p->rollouts;
  st->falls = p->falls;
  st->nodes_used = p->pool.used;
  st->nodes_free = p->pool.cap - p->pool.used;
  st->high_water = p->pool.high_water;
  st->wall_seconds = mcp_budget_wall(&p->budget);
  st->batches = p->workers.acct.runs;
  st->span_seconds = f.time + p->span_sim;
  st->cpu_seconds = c_pred + p->workers.acct.cpu;
  st->span_cpu_seconds = c_pred + p->workers.acct.span;
  st->checked = p->chk_n;
  st->checked_fell = p->chk_fell;
  st->check_switched = p->chk_switched;
  st->check_switched_first = p->chk_switched_first;
  return MCP_OK;
}

int mcp_work_plan_states(const mcp_planner *p, const int *plan, int len,
                         const void **states, int max) {
  /* Read-only: a walk down the tree from the root (slot 0) along the
   * plan's actions, stopping where the tree does not hold the next
   * segment. A kind that simulates nothing has no tree. */
  if (!p || !states || max <= 0 || !p->simulates) return 0;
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
