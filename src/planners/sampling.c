/* Predictive sampling, after MuJoCo MPC's: keep a nominal plan (last
 * cycle's best, shifted by the action it returned and filled to the
 * horizon by repeating its last action), roll it out first, then sample
 * perturbed copies of it (each step switched, with probability sample_p,
 * to another action drawn uniformly) and keep the best under the same
 * plan reward. The nominal wins ties (it is offered first), so the plan
 * only changes for a strictly better one.
 *
 * The plans are paths in the shared tree, so a perturbed plan is
 * simulated only from its first step that no earlier plan of the cycle
 * took: the model is deterministic (or, with noise samples, uses the same
 * noise for every plan), so its prefix would give the same states again.
 * That keeps the budget's meaning (simulated seconds) and lets the batch
 * driver (src/core/search.c) run the plans on the threads with the same
 * determinism as UCT and MCDS. A plan already in the tree costs nothing;
 * it still counts towards sample_n. */
#include <math.h>
#include <string.h>

#include "mcplan/reward.h"
#include "planners/kinds.h"

#include "core/noalloc.h"

/* Consecutive draws that find nothing new before the cycle gives up (a
 * tiny tree in which every plan near the nominal is known). */
#define SAMPLING_DUP_MAX 256

typedef struct sampling {
  /* Carried between cycles: the best plan after its first action, and the
   * action it assumes is executing. */
  int nominal_len;
  int nominal_first;
  int nominal[MCP_MAX_PLAN];
  /* This cycle: the nominal filled to the horizon, the draw waiting for
   * the running batch (its path goes through a rollout not yet
   * integrated), and the draws so far. */
  int full[MCP_MAX_PLAN];
  int pending;
  int draw[MCP_MAX_PLAN];
  int drawn;
} sampling;

static void sampling_perturb(mcp_planner *p, sampling *s) {
  int n = p->n_actions, d = p->depth_max, switched = 0;
  for (int k = 0; k < d; k++) {
    s->draw[k] = s->full[k];
    if (n > 1 && mcp_rng_uniform(&p->rng) < p->cfg.sample_p) {
      int a = (int)mcp_rng_below(&p->rng, (uint32_t)(n - 1));
      s->draw[k] = a >= s->full[k] ? a + 1 : a;
      switched = 1;
    }
  }
  /* A draw with no switch is the nominal again: switch one step. */
  if (!switched && n > 1) {
    int k = (int)mcp_rng_below(&p->rng, (uint32_t)d);
    int a = (int)mcp_rng_below(&p->rng, (uint32_t)(n - 1));
    s->draw[k] = a >= s->full[k] ? a + 1 : a;
  }
}

/* Where the draw leaves the tree: 0 = a rollout from there (into j),
 * 1 = the whole plan is known (or ends in a known fall), 2 = its path
 * runs through a rollout of the running batch. */
static int sampling_place(mcp_planner *p, const sampling *s, mcp_job *j) {
  int node = 0;
  for (int k = 0; k < p->depth_max; k++) {
    mcp_node *n = &p->pool.node[node];
    if (mcp_tree_leaf(p, node)) return 1;
    int c = n->child < 0 ? -1 : n->child + s->draw[k];
    if (c >= 0 && (p->pool.node[c].flags & MCP_NODE_TAKEN)) return 2;
    if (c < 0 || !(p->pool.node[c].flags & MCP_NODE_SIM)) {
      n->tried++;
      j->start = node;
      j->n_want = p->depth_max - k;
      for (int i = 0; i < j->n_want; i++) j->acts[i] = s->draw[k + i];
      return 0;
    }
    node = c;
  }
  return 1;
}

static int sampling_select(mcp_planner *p, mcp_job *j) {
  sampling *s = p->own;
  for (int dup = 0; dup < SAMPLING_DUP_MAX; dup++) {
    if (!s->pending) {
      if (p->cfg.sample_n > 0 && s->drawn >= p->cfg.sample_n) return 1;
      sampling_perturb(p, s);
      s->drawn++;
      s->pending = 1;
    }
    int r = sampling_place(p, s, j);
    if (r == 2) return 2;
    s->pending = 0;
    if (r == 0) return 0;
  }
  return 1;
}

static void sampling_done(mcp_planner *p, const mcp_job *j) {
  mcp_features f;
  int leaf = j->slot[j->done - 1];
  mcp_tree_sum_leaf_first(p, leaf, &f);
  for (int k = 1; k < j->done; k++) p->pool.node[j->slot[k - 1]].tried++;
  double r = p->samples ? mcp_tree_noisy_score(p, leaf)
                        : mcp_reward_plan(&p->cfg.reward, &f, p->horizon_time);
  p->rollouts++;
  mcp_search_offer(p, leaf, r, &f);
}

static const mcp_search_ops sampling_search = {sampling_select, sampling_done};

static void sampling_plan(mcp_planner *p, int executing, int pred_terminal,
                          int *action, mcp_cycle_stats *st) {
  sampling *s = p->own;
  mcp_tree_root(p, pred_terminal);
  p->best_leaf = -1;
  s->pending = 0;
  s->drawn = 0;

  /* The nominal applies only if its first action is the one executing. */
  int len = s->nominal_first == executing ? s->nominal_len : 0;
  int prev = executing;
  for (int k = 0; k < p->depth_max; k++) {
    s->full[k] = k < len ? s->nominal[k] : prev;
    prev = s->full[k];
  }
  mcp_job *first = NULL;
  if (!mcp_tree_leaf(p, 0)) {
    first = &p->job[0];
    p->pool.node[0].tried++;
    first->start = 0;
    first->n_want = p->depth_max;
    first->done = 0;
    first->terminal = 0;
    memcpy(first->acts, s->full, (size_t)p->depth_max * sizeof(int));
  }
  st->end = mcp_search(p, &sampling_search, first);

  int leaf = mcp_search_final_leaf(p, st);
  if (leaf < 0) {
    /* Nothing simulated: walk on along the nominal (as MCDS does). */
    st->best_reward = 0.0;
    *action = s->full[0];
    s->nominal_len = p->depth_max - 1;
    memmove(s->nominal, s->full + 1, (size_t)s->nominal_len * sizeof(int));
    s->nominal_first = *action;
    return;
  }
  st->best_len = mcp_tree_plan(p, leaf, st->best_plan);
  *action = st->best_plan[0];
  s->nominal_first = *action;
  s->nominal_len = st->best_len - 1;
  memcpy(s->nominal, st->best_plan + 1, (size_t)s->nominal_len * sizeof(int));
}

static int sampling_check(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  (void)dom;
  return cfg->sample_n >= 0 && isfinite(cfg->sample_p) && cfg->sample_p >= 0.0 &&
                 cfg->sample_p <= 1.0
             ? MCP_OK
             : MCP_ERR_CONFIG;
}

static int sampling_pool_cycles(const mcp_planner_cfg *cfg) {
  (void)cfg;
  return 1;
}

static size_t sampling_bytes(const mcp_planner_cfg *cfg, const mcp_work_dims *d) {
  (void)cfg;
  (void)d;
  return sizeof(sampling);
}

static void sampling_layout(mcp_planner *p) { (void)p; }

static void sampling_reset(mcp_planner *p) {
  sampling *s = p->own;
  s->nominal_len = 0;
  s->nominal_first = -1;
  s->pending = 0;
  s->drawn = 0;
}

const mcp_planner_ops mcp_sampling_ops = {
    "sampling", sampling_check, sampling_pool_cycles, sampling_bytes,
    sampling_layout, sampling_reset, sampling_plan, NULL,
    NULL};
