/* MCDS, as in the paper: follow last cycle's best plan (plus one
 * rollout-policy action), then branch discrepancies chosen by the
 * generator and roll each out with the repeat-the-last-action policy,
 * a batch of rollouts at a time (src/core/search.c). Every rollout ends
 * in a new leaf and the tree only grows during a cycle, so scoring each
 * leaf as its rollout is integrated is the same as scoring all leaves
 * when the budget runs out. Complete plans (to the horizon or a terminal
 * state) rank first: a rollout the budget, deadline or pool cut short
 * wins only over complete plans that fell no later than it reached (see
 * mcp_planner_plan), because "not yet seen to fall" must not outrank a
 * plan known to live longer (on the gap terrain that picked plans that
 * fell a cycle later). Ties keep the earlier plan, which favours the
 * seed and so steadier controller switching. */
#include <math.h>
#include <string.h>

#include "mcplan/reward.h"
#include "planners/dgen.h"
#include "planners/kinds.h"

#include "core/noalloc.h"

/* MCDS's own region (p->own), which only this file reads; generators
 * see its open lists through mcp_mcds_ops.open_count/open_node. */
typedef struct mcp_mcds {
  const mcp_dgen *dgen; /* resolved: never NULL */
  /* Carried between cycles: the best plan's tail and the action it
   * assumes is executing. */
  int seed_len;
  int seed_first;
  int seed[MCP_MAX_PLAN];
  /* Per depth, the open nodes (see mcp_dgen_open_node): open_n[d] of
   * them at open[open_off[d]..], room for open_cap[d]. */
  int open_off[MCP_MAX_PLAN];
  int open_cap[MCP_MAX_PLAN];
  int open_n[MCP_MAX_PLAN];
  int open[];
} mcp_mcds;

/* --reuse: last cycle's best plan below its root, n segments (segment k
 * ends at depth k + 1): actions, features and end states (state_size
 * bytes each). It follows the open lists, only when reuse is on, so the
 * region (and the buffer) is what it was without it. */
typedef struct mcp_mcds_keep {
  int n;
  int act[MCP_MAX_PLAN];
  mcp_features seg[MCP_MAX_PLAN];
  unsigned char state[];
} mcp_mcds_keep;

static void open_add(mcp_planner *p, int i);
static void open_drop(mcp_planner *p, int i);

/* Open-list room at each depth: every node there, up to the pool. */
static size_t open_width(size_t width, int cap) {
  return width < (size_t)cap ? width : (size_t)cap;
}

/* The open lists' bytes (ints), then, with reuse, room for one plan's
 * states from 16 bytes on. */
static size_t lists_bytes(int depth_max, int n_actions, int cap) {
  size_t total = 0, width = 1;
  for (int k = 0; k < depth_max; k++) {
    total += open_width(width, cap);
    if (width < (size_t)cap) width *= (size_t)n_actions;
  }
  return (sizeof(mcp_mcds) + total * sizeof(int) + 15) / 16 * 16;
}

static size_t mcds_bytes(const mcp_planner_cfg *cfg, const mcp_work_dims *d) {
  size_t b = lists_bytes(d->depth_max, d->n_actions, d->cap);
  if (cfg->reuse)
    b += sizeof(mcp_mcds_keep) + (size_t)d->depth_max * d->state_size;
  return b;
}

/* The kept plan (NULL without reuse). */
static mcp_mcds_keep *keep_of(const mcp_planner *p) {
  if (!p->cfg.reuse) return NULL;
  return (mcp_mcds_keep *)(void *)((unsigned char *)p->own +
                                   lists_bytes(p->depth_max, p->n_actions,
                                               p->pool.cap));
}

static const mcp_dgen *const dgens[MCP_DGEN__COUNT] = {
    [MCP_DGEN_UNIFORM] = &mcp_dgen_uniform,
    [MCP_DGEN_HAZARD] = &mcp_dgen_hazard,
    [MCP_DGEN_LEARNED] = &mcp_dgen_learned,
};

static void mcds_layout(mcp_planner *p) {
  mcp_mcds *m = p->own;
  m->dgen = p->cfg.dgen ? p->cfg.dgen : dgens[p->cfg.dgen_kind];
  size_t off = 0, width = 1;
  for (int d = 0; d < p->depth_max; d++) {
    m->open_off[d] = (int)off;
    m->open_cap[d] = (int)open_width(width, p->pool.cap);
    off += (size_t)m->open_cap[d];
    if (width < (size_t)p->pool.cap) width *= (size_t)p->n_actions;
  }
  mcp_mcds_keep *kp = keep_of(p);
  if (kp) kp->n = 0;
}

static unsigned char *kept(const mcp_planner *p, mcp_mcds_keep *kp, int k) {
  return kp->state + (size_t)k * p->dom->state_size;
}

/* --reuse, at the start of a cycle: when the prediction is the state last
 * cycle's plan reached after its first action, byte for byte (the world
 * did what the model said), the plan's later segments start from the same
 * states under the same actions, so their states and features are laid
 * into the fresh tree instead of simulated again. A segment that fell, or
 * that the budget cut short, is simulated again. Returns the last node
 * laid (0: none, the root). */
static int reuse_plan(mcp_planner *p, int seed_len, int *reused) {
  mcp_mcds_keep *kp = keep_of(p);
  *reused = 0;
  if (!kp || kp->n < 2 || seed_len < 1 ||
      memcmp(p->pred, kept(p, kp, 0), p->dom->state_size) != 0)
    return 0;
  int at = 0;
  for (int k = 1; k < kp->n && k <= seed_len && k < p->depth_max; k++) {
    const mcp_features *seg = &kp->seg[k];
    if (seg->terminal || seg->time < p->cycle - 1e-9) break;
    /* Keep a cycle's worth of blocks free for the new segments. */
    int blk = p->pool.node[at].child;
    if (blk < 0 && ((p->pool.cap - p->pool.bump) / p->n_actions <= p->segs_max ||
                    (blk = mcp_pool_block(&p->pool, at)) < 0))
      break;
    int c = blk + kp->act[k];
    mcp_node *n = &p->pool.node[c];
    memcpy(mcp_pool_state(&p->pool, c), kept(p, kp, k), p->dom->state_size);
    n->seg = *seg;
    n->flags |= MCP_NODE_SIM;
    /* As a rollout's integration would: the parent gives up the action. */
    if (++p->pool.node[at].tried >= p->n_actions) open_drop(p, at);
    open_add(p, c);
    at = c;
    (*reused)++;
  }
  return at;
}

/* --reuse, at the end: keep the chosen plan's states below the root. */
static void keep_plan(mcp_planner *p, int leaf) {
  mcp_mcds_keep *kp = keep_of(p);
  if (!kp) return;
  kp->n = 0;
  if (leaf <= 0) return;
  int len = p->pool.node[leaf].depth;
  for (int i = leaf, k = len - 1; i > 0 && k >= 0; i = p->pool.node[i].parent, k--) {
    kp->act[k] = p->pool.node[i].action;
    kp->seg[k] = p->pool.node[i].seg;
    memcpy(kept(p, kp, k), mcp_pool_state(&p->pool, i), p->dom->state_size);
  }
  kp->n = len;
}

static void open_add(mcp_planner *p, int i) {
  mcp_mcds *m = p->own;
  mcp_node *n = &p->pool.node[i];
  if (mcp_tree_leaf(p, i) || n->tried >= p->n_actions) return;
  int d = n->depth;
  if (m->open_n[d] >= m->open_cap[d]) return;
  n->slot = m->open_n[d]++;
  m->open[m->open_off[d] + n->slot] = i;
}

static void open_drop(mcp_planner *p, int i) {
  mcp_mcds *m = p->own;
  mcp_node *n = &p->pool.node[i];
  if (n->slot < 0) return;
  int *list = m->open + m->open_off[n->depth];
  int last = list[--m->open_n[n->depth]];
  list[n->slot] = last;
  p->pool.node[last].slot = n->slot;
  n->slot = -1;
}

/* A complete rollout, in batch order: its nodes join the open lists in
 * segment order and its plan is scored (ties keep the earlier plan). */
static void mcds_done(mcp_planner *p, const mcp_job *j) {
  mcp_features f;
  mcp_tree_sum_leaf_first(p, j->start, &f);
  for (int k = 0; k < j->done; k++) {
    if (k > 0) {
      int parent = j->slot[k - 1];
      if (++p->pool.node[parent].tried >= p->n_actions) open_drop(p, parent);
    }
    open_add(p, j->slot[k]);
    mcp_reward_add(&f, &p->pool.node[j->slot[k]].seg);
  }
  int leaf = j->slot[j->done - 1];
  double r = p->samples ? mcp_tree_noisy_score(p, leaf)
                        : mcp_reward_plan(&p->cfg.reward, &f, p->horizon_time);
  p->rollouts++;
  mcp_search_offer(p, leaf, r, &f);
}

static int pick_ok(const mcp_planner *p, int node, int action) {
  if (node < 0 || node >= p->pool.bump || action < 0 || action >= p->n_actions)
    return 0;
  const mcp_mcds *m = p->own;
  const mcp_node *n = &p->pool.node[node];
  if (n->slot < 0 || m->open[m->open_off[n->depth] + n->slot] != node) return 0;
  return n->child < 0 ||
         !(p->pool.node[n->child + action].flags & (MCP_NODE_SIM | MCP_NODE_TAKEN));
}

/* The start node gives up the action now, so the batch's later picks see
 * it as tried. */
static void take(mcp_planner *p, mcp_job *j, int node) {
  mcp_node *n = &p->pool.node[node];
  if (++n->tried >= p->n_actions) open_drop(p, node);
  j->start = node;
  j->n_want = p->depth_max - n->depth;
  j->done = 0;
  j->terminal = 0;
}

static int mcds_select(mcp_planner *p, mcp_job *j) {
  const mcp_dgen *dg = ((const mcp_mcds *)p->own)->dgen;
  int node = -1, a = -1;
  if (dg->pick(dg->user, p, &p->rng, &node, &a) != 0 ||
      !pick_ok(p, node, a))
    return 1;
  take(p, j, node);
  for (int k = 0; k < j->n_want; k++) j->acts[k] = a;
  return 0;
}

static const mcp_search_ops mcds_ops = {mcds_select, mcds_done};

static void mcds_plan(mcp_planner *p, int executing, int pred_terminal,
                      int *action, mcp_cycle_stats *st) {
  mcp_mcds *m = p->own;
  mcp_tree_root(p, pred_terminal);
  for (int d = 0; d < p->depth_max; d++) m->open_n[d] = 0;
  open_add(p, 0);
  p->best_leaf = -1;

  /* The seed is last cycle's plan after the action it returned; it only
   * applies if that action is the one executing now. The first rollout
   * follows it, then the rollout policy to the horizon; a seed that now
   * falls is just a low-scoring first plan. `no_seed` (an ablation)
   * starts from the rollout policy alone. */
  int seed_len = !p->cfg.no_seed && m->seed_first == executing ? m->seed_len : 0;
  mcp_job *first = NULL;
  if (!mcp_tree_leaf(p, 0)) {
    int r = 0, at = reuse_plan(p, seed_len, &r);
    first = &p->job[0];
    take(p, first, at);
    int prev = r ? m->seed[r - 1] : executing;
    for (int k = 0; k < first->n_want; k++) {
      first->acts[k] = r + k < seed_len ? m->seed[r + k] : prev;
      prev = first->acts[k];
    }
  }
  st->end = mcp_search(p, &mcds_ops, first);

  int leaf = mcp_search_final_leaf(p, st);
  if (leaf < 0) {
    /* Nothing simulated (a fallen prediction, a tiny budget): keep walking
     * the old plan if it applies, else keep the current action. */
    st->best_reward = 0.0;
    keep_plan(p, -1);
    if (seed_len > 0) {
      *action = m->seed[0];
      memmove(m->seed, m->seed + 1, (size_t)(seed_len - 1) * sizeof(int));
      m->seed_len = seed_len - 1;
      m->seed_first = *action;
    } else {
      *action = executing;
      m->seed_len = 0;
      m->seed_first = -1;
    }
    return;
  }
  st->best_len = mcp_tree_plan(p, leaf, st->best_plan);
  keep_plan(p, leaf);
  *action = st->best_plan[0];
  m->seed_first = *action;
  m->seed_len = st->best_len - 1;
  memcpy(m->seed, st->best_plan + 1, (size_t)m->seed_len * sizeof(int));
}

static int mcds_check(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  if (cfg->dgen && !cfg->dgen->pick) return MCP_ERR_CONFIG;
  if ((unsigned)cfg->dgen_kind >= MCP_DGEN__COUNT) return MCP_ERR_CONFIG;
  if (cfg->reuse != 0 && cfg->reuse != 1) return MCP_ERR_CONFIG;
  /* The learned generator needs a model made for this domain's actions
   * (a model is checked whatever the kind, like every option). */
  const mcp_dgen_model *md = &cfg->dgen_model;
  if (cfg->dgen_kind == MCP_DGEN_LEARNED && !cfg->dgen && md->n_actions == 0)
    return MCP_ERR_CONFIG;
  if (md->n_actions != 0) {
    if (md->n_actions != dom->n_actions) return MCP_ERR_CONFIG;
    for (int k = 0; k < mcp_dgen_feature_count(md->n_actions); k++)
      if (!isfinite(md->w[k])) return MCP_ERR_CONFIG;
  }
  return MCP_OK;
}

/* With reuse the kept plan takes up to a horizon of blocks besides a
 * cycle's worth of new ones (reuse_plan keeps that much free). */
static int mcds_pool_cycles(const mcp_planner_cfg *cfg) {
  return cfg->reuse ? 2 : 1;
}

static void mcds_reset(mcp_planner *p) {
  mcp_mcds *m = p->own;
  m->seed_len = 0;
  m->seed_first = -1;
  keep_plan(p, -1);
  for (int d = 0; d < MCP_MAX_PLAN; d++) m->open_n[d] = 0;
}

static int mcds_open_count(const mcp_planner *p, int depth) {
  const mcp_mcds *m = p->own;
  return depth >= 0 && depth < p->depth_max ? m->open_n[depth] : 0;
}

static int mcds_open_node(const mcp_planner *p, int depth, int i) {
  const mcp_mcds *m = p->own;
  return m->open[m->open_off[depth] + i];
}

const mcp_planner_ops mcp_mcds_ops = {"mcds", mcds_check, mcds_pool_cycles,
                                      mcds_bytes, mcds_layout, mcds_reset,
                                      mcds_plan, mcds_open_count, mcds_open_node};
