/* UCT, as in the paper: UCB1 down the tree, an untried action at the
 * first node that has one, then the repeat-the-last-action rollout to the
 * horizon or a terminal state, every segment kept as a node. The plan from
 * the root is scored with the plan reward and backed up along its path.
 *
 * The model is deterministic, so a subtree that has been enumerated to
 * the horizon (or to terminal states) can teach nothing more: it is
 * closed, UCB1 skips it, and a closed root ends the cycle (EXHAUSTED).
 * The action returned is the root child with the best mean value (ties:
 * the lowest action index), or by cfg.uct_choice the most visited one or
 * the first step of the best single plan. With noise samples every plan
 * is scored by the mean over its samples (src/core/search.c).
 *
 * cfg.uct_seed (not in the paper) gives UCT MCDS's plan memory: the plan
 * it reported last cycle, shifted by the cycle that has run, is the
 * cycle's first rollout (then UCB1 as usual), so last cycle's plan is in
 * the tree and is scored like any other. */
#include <math.h>
#include <string.h>

#include "mcplan/reward.h"
#include "planners/kinds.h"
#include "planners/uct.h"

#include "core/noalloc.h"

/* A step of an iterative walk over a subtree: the node and the next of
 * its children to visit. */
typedef struct uct_frame {
  int node;
  int next;
} uct_frame;

/* UCT's own region: what re-rooting carries between cycles, and the
 * bounded stack of the subtree walks (no recursion: no node is more than
 * depth_max below the root, so depth_max + 1 frames always do). */
typedef struct uct {
  int tree_live;    /* the tree of the last cycle may be kept */
  int chosen;       /* the root child chosen last cycle, -1 = none */
  int seed_len;     /* cfg.uct_seed: last cycle's plan (0 = none) */
  int seed_pending; /* its rollout not yet handed out this cycle */
  int seed[MCP_MAX_PLAN];
  int n_frames;
  uct_frame frame[];
} uct;

/* `tried` counts the children simulated or taken by the running batch. */
static int untried_pick(mcp_planner *p, int node) {
  const mcp_node *n = &p->pool.node[node];
  int r = (int)mcp_rng_below(&p->rng, (uint32_t)(p->n_actions - n->tried));
  if (n->child < 0) return r;
  for (int a = 0; a < p->n_actions; a++)
    if (!(p->pool.node[n->child + a].flags & (MCP_NODE_SIM | MCP_NODE_TAKEN)) &&
        r-- == 0)
      return a;
  return -1;
}

static double mean(const mcp_node *n) { return n->value / n->visits; }

/* UCB1 in Kocsis and Szepesvari's form, mean + 2 Cp sqrt(ln N / n), with
 * the running batch's selections counted as visits (virtual visits, so a
 * batch spreads out) but not in the mean. A child where a rollout of the
 * batch starts is skipped until that rollout is integrated. */
static int ucb_child(const mcp_planner *p, int node) {
  const mcp_node *n = &p->pool.node[node];
  int nv = n->visits + n->vvisits;
  double logn = log((double)(nv > 0 ? nv : 1));
  int best = -1;
  double best_u = 0.0;
  for (int a = 0; a < p->n_actions; a++) {
    int c = n->child + a;
    const mcp_node *cn = &p->pool.node[c];
    if (cn->flags & (MCP_NODE_CLOSED | MCP_NODE_TAKEN)) continue;
    double u = cn->visits > 0
                   ? mean(cn) + 2.0 * p->cfg.cp *
                                    sqrt(logn / (cn->visits + cn->vvisits))
                   : HUGE_VAL;
    if (best < 0 || u > best_u) {
      best = c;
      best_u = u;
    }
  }
  return best;
}

static int closed_now(const mcp_planner *p, int i) {
  const mcp_node *n = &p->pool.node[i];
  if ((n->flags & MCP_NODE_TERMINAL) || n->depth >= p->depth_max) return 1;
  if (n->tried < p->n_actions) return 0;
  for (int a = 0; a < p->n_actions; a++)
    if (!(p->pool.node[n->child + a].flags & MCP_NODE_CLOSED)) return 0;
  return 1;
}

static void close_up(mcp_planner *p, int leaf) {
  for (int i = leaf; i >= 0 && closed_now(p, i); i = p->pool.node[i].parent)
    p->pool.node[i].flags |= MCP_NODE_CLOSED;
}

static void backup(mcp_planner *p, int leaf, double r) {
  for (int i = leaf; i >= 0; i = p->pool.node[i].parent) {
    p->pool.node[i].visits++;
    p->pool.node[i].value += r;
  }
}

/* Return every block below `node` to the pool, children before their
 * parents and in action order (a post-order walk on the region's stack). */
static void free_below(mcp_planner *p, int node) {
  mcp_pool *pl = &p->pool;
  uct *u = p->own;
  int top = 0;
  u->frame[0] = (uct_frame){node, 0};
  while (top >= 0) {
    uct_frame *f = &u->frame[top];
    int first = pl->node[f->node].child;
    if (first >= 0 && f->next < pl->n_actions && top + 1 < u->n_frames) {
      u->frame[top + 1] = (uct_frame){first + f->next++, 0};
      top++;
      continue;
    }
    if (first >= 0) {
      mcp_pool_release(pl, first);
      pl->node[f->node].child = -1;
    }
    top--;
  }
}

/* After re-rooting: depths shift up by one and the closed flags are
 * recomputed for the nearer horizon, children first (closed_now reads
 * theirs). The same post-order walk as free_below. */
static void refit(mcp_planner *p, int node, int depth) {
  mcp_pool *pl = &p->pool;
  uct *u = p->own;
  int top = 0;
  u->frame[0] = (uct_frame){node, 0};
  pl->node[node].depth = (short)depth;
  while (top >= 0) {
    uct_frame *f = &u->frame[top];
    mcp_node *n = &pl->node[f->node];
    if (n->child >= 0 && f->next < p->n_actions && top + 1 < u->n_frames) {
      int c = n->child + f->next++;
      pl->node[c].depth = (short)(n->depth + 1);
      u->frame[top + 1] = (uct_frame){c, 0};
      top++;
      continue;
    }
    n->flags &= (unsigned char)~MCP_NODE_CLOSED;
    if ((n->flags & MCP_NODE_SIM) && closed_now(p, f->node)) n->flags |= MCP_NODE_CLOSED;
    top--;
  }
}

/* Keep last cycle's chosen subtree when its state is, byte for byte, the
 * new prediction (a deterministic world that ran the chosen action). Its
 * values were scored from the previous root and are kept as they are.
 * Returns 0 when a fresh root is needed (the pool is then rebuilt). */
static int reroot(mcp_planner *p, int executing) {
  mcp_pool *pl = &p->pool;
  const uct *u = p->own;
  int c = u->chosen;
  if (!p->cfg.reroot || !u->tree_live || c <= 0 || pl->node[c].action != executing)
    return 0;
  if ((pl->node[c].flags & (MCP_NODE_SIM | MCP_NODE_TERMINAL)) != MCP_NODE_SIM ||
      memcmp(mcp_pool_state(pl, c), p->pred, p->dom->state_size) != 0)
    return 0;
  int block = pl->node[0].child;
  for (int a = 0; a < p->n_actions; a++)
    if (block + a != c) free_below(p, block + a);
  pl->node[0] = pl->node[c];
  memcpy(mcp_pool_state(pl, 0), p->pred, p->dom->state_size);
  mcp_pool_release(pl, block);
  mcp_node *root = &pl->node[0];
  root->parent = -1;
  root->action = -1;
  memset(&root->seg, 0, sizeof root->seg);
  if (root->child >= 0)
    for (int a = 0; a < p->n_actions; a++) pl->node[root->child + a].parent = 0;
  refit(p, 0, 0);
  /* A kept subtree must leave room for a whole cycle of new segments, or
   * keeping it would trade this cycle's search for old nodes. */
  if (p->pool.cap - p->pool.used < p->n_actions * p->segs_max) return 0;
  return 1;
}

static int best_child(const mcp_planner *p, int node) {
  const mcp_node *n = &p->pool.node[node];
  int best = -1;
  if (n->child < 0) return -1;
  for (int a = 0; a < p->n_actions; a++) {
    const mcp_node *cn = &p->pool.node[n->child + a];
    if (cn->visits > 0 && (best < 0 || mean(cn) > mean(&p->pool.node[best])))
      best = n->child + a;
  }
  return best;
}

/* The root child the final-choice rule picks (cfg.uct_choice): the best
 * mean (the paper's), the most visits (ties: the better mean, then the
 * lower index) or the first step of the best single plan scored. */
static int chosen_child(const mcp_planner *p) {
  const mcp_node *root = &p->pool.node[0];
  if (root->child < 0) return -1;
  if (p->cfg.uct_choice == MCP_UCT_BEST && p->best_leaf > 0) {
    int i = p->best_leaf;
    while (p->pool.node[i].parent > 0) i = p->pool.node[i].parent;
    return i;
  }
  if (p->cfg.uct_choice != MCP_UCT_VISITS) return best_child(p, 0);
  int best = -1;
  for (int a = 0; a < p->n_actions; a++) {
    int c = root->child + a;
    const mcp_node *cn = &p->pool.node[c];
    if (cn->visits <= 0) continue;
    const mcp_node *bn = best >= 0 ? &p->pool.node[best] : NULL;
    if (!bn || cn->visits > bn->visits ||
        (cn->visits == bn->visits && mean(cn) > mean(bn)))
      best = c;
  }
  return best;
}

static int pending_child(const mcp_planner *p, int node) {
  const mcp_node *n = &p->pool.node[node];
  if (n->child < 0) return 0;
  for (int a = 0; a < p->n_actions; a++)
    if (p->pool.node[n->child + a].flags & MCP_NODE_TAKEN) return 1;
  return 0;
}

int mcp_uct_select(mcp_planner *p, mcp_job *j) {
  for (;;) {
    if (p->pool.node[0].flags & MCP_NODE_CLOSED) return 1;
    int n = 0;
    while (p->pool.node[n].tried == p->n_actions) {
      int c = ucb_child(p, n);
      if (c < 0) break;
      n = c;
    }
    if (mcp_tree_leaf(p, n) || p->pool.node[n].tried == p->n_actions) {
      /* Everything left here is in the running batch: wait for it. */
      if (pending_child(p, n)) return 2;
      /* Cannot happen while the closed flags are right (closed nodes are
       * never descended into); if they are not, close and retry rather
       * than loop forever. */
      p->pool.node[n].flags |= MCP_NODE_CLOSED;
      close_up(p, p->pool.node[n].parent);
      continue;
    }
    int a = untried_pick(p, n);
    p->pool.node[n].tried++;
    for (int i = n; i >= 0; i = p->pool.node[i].parent) p->pool.node[i].vvisits++;
    j->start = n;
    j->n_want = p->depth_max - p->pool.node[n].depth;
    for (int k = 0; k < j->n_want; k++) j->acts[k] = a;
    return 0;
  }
}

/* A complete rollout, in batch order: the plan from the root is scored
 * and backed up. */
static void uct_done(mcp_planner *p, const mcp_job *j) {
  mcp_pool *pl = &p->pool;
  for (int i = j->start; i >= 0; i = pl->node[i].parent) pl->node[i].vvisits--;
  mcp_features f;
  mcp_tree_sum_root_first(p, j->start, &f);
  for (int k = 0; k < j->done; k++) {
    if (k > 0) pl->node[j->slot[k - 1]].tried++;
    mcp_reward_add(&f, &pl->node[j->slot[k]].seg);
  }
  int leaf = j->slot[j->done - 1];
  double r = p->samples ? mcp_tree_noisy_score(p, leaf)
                        : mcp_reward_plan(&p->cfg.reward, &f, p->horizon_time);
  /* The leaf's own flags must be final before closing up through it. */
  pl->node[j->slot[0]].flags &= (unsigned char)~MCP_NODE_TAKEN;
  backup(p, leaf, r);
  p->rollouts++;
  close_up(p, leaf);
  mcp_search_offer(p, leaf, r, &f);
}

/* cfg.uct_seed: the first job of a cycle is last cycle's plan from the
 * root (its first step has run: the rest, then its last action repeated
 * to the horizon), handed out as an untried root child like any other. */
static int uct_seeded_select(mcp_planner *p, mcp_job *j) {
  uct *u = p->own;
  if (u->seed_pending) {
    u->seed_pending = 0;
    const mcp_node *root = &p->pool.node[0];
    if (!(root->flags & MCP_NODE_CLOSED) && !mcp_tree_leaf(p, 0) && root->tried == 0) {
      p->pool.node[0].tried++;
      p->pool.node[0].vvisits++;
      j->start = 0;
      j->n_want = p->depth_max;
      for (int k = 0; k < j->n_want; k++)
        j->acts[k] = u->seed[1 + k < u->seed_len ? 1 + k : u->seed_len - 1];
      return 0;
    }
  }
  return mcp_uct_select(p, j);
}

static const mcp_search_ops uct_ops = {mcp_uct_select, uct_done};
static const mcp_search_ops uct_seeded_ops = {uct_seeded_select, uct_done};

/* cfg.uct_seed: keep the plan reported this cycle (starting with the
 * action chosen) as next cycle's seed. */
static void keep_seed(const mcp_planner *p, uct *u, const mcp_cycle_stats *st, int action) {
  if (!p->cfg.uct_seed) return;
  u->seed_len = st->best_len > 0 && st->best_plan[0] == action ? st->best_len : 0;
  for (int k = 0; k < u->seed_len; k++) u->seed[k] = st->best_plan[k];
}

static void uct_plan(mcp_planner *p, int executing, int pred_terminal,
                     int *action, mcp_cycle_stats *st) {
  uct *u = p->own;
  if (!reroot(p, executing)) mcp_tree_root(p, pred_terminal);
  u->chosen = -1;
  p->best_leaf = -1;
  /* Last cycle's plan is a seed only if its first step is what ran. */
  u->seed_pending = p->cfg.uct_seed && u->seed_len > 1 && u->seed[0] == executing;
  st->end = mcp_search(p, p->cfg.uct_seed ? &uct_seeded_ops : &uct_ops, NULL);
  /* Rollouts cut short leave their batch marks: clear them for a kept
   * subtree. */
  for (int i = 0; i < p->pool.bump && i < p->pool.cap; i++) {
    p->pool.node[i].vvisits = 0;
    p->pool.node[i].flags &= (unsigned char)~MCP_NODE_TAKEN;
  }

  int c = chosen_child(p);
  if (mcp_search_cut_wins(p, p->best_leaf >= 0 ? &p->best_f : NULL)) {
    /* No complete plan lives as long as the best cut one: follow it. */
    st->best_len = mcp_tree_plan(p, p->cut.leaf, st->best_plan);
    st->best_reward = p->cut.reward;
    st->best_cut = 1;
    *action = st->best_plan[0];
    c = p->pool.node[0].child + *action;
    u->tree_live = p->cfg.reroot;
    u->chosen = c;
    keep_seed(p, u, st, *action);
    return;
  }
  u->tree_live = p->cfg.reroot && c > 0;
  u->chosen = c;
  if (c < 0) {
    *action = executing;
    u->seed_len = 0;
    return;
  }
  *action = p->pool.node[c].action;
  if (p->cfg.uct_choice == MCP_UCT_BEST && p->best_leaf > 0) {
    st->best_reward = p->best_reward;
    st->best_len = mcp_tree_plan(p, p->best_leaf, st->best_plan);
    keep_seed(p, u, st, *action);
    return;
  }
  st->best_reward = mean(&p->pool.node[c]);
  /* The plan UCT believes in: the best mean child at every level. */
  int len = 0;
  for (int i = c; i > 0 && len < MCP_MAX_PLAN; i = best_child(p, i))
    st->best_plan[len++] = p->pool.node[i].action;
  st->best_len = len;
  keep_seed(p, u, st, *action);
}

/* Re-rooting keeps states and per-sample sums of last cycle's noise
 * samples, which are redrawn every cycle: the two do not combine. */
static int uct_check(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  (void)dom;
  if ((unsigned)cfg->uct_choice >= MCP_UCT_CHOICE__COUNT) return MCP_ERR_CONFIG;
  if (cfg->reroot && cfg->noise_samples > 0) return MCP_ERR_CONFIG;
  if (cfg->reroot && cfg->uct_seed) return MCP_ERR_CONFIG;
  return isfinite(cfg->cp) && cfg->cp >= 0.0 ? MCP_OK : MCP_ERR_CONFIG;
}

static int uct_pool_cycles(const mcp_planner_cfg *cfg) { return cfg->reroot ? 2 : 1; }

static size_t uct_bytes(const mcp_planner_cfg *cfg, const mcp_work_dims *d) {
  (void)cfg;
  return sizeof(uct) + sizeof(uct_frame) * (size_t)(d->depth_max + 1);
}

static void uct_layout(mcp_planner *p) { ((uct *)p->own)->n_frames = p->depth_max + 1; }

static void uct_reset(mcp_planner *p) {
  uct *u = p->own;
  u->tree_live = 0;
  u->chosen = -1;
  u->seed_len = 0;
  u->seed_pending = 0;
}

const mcp_planner_ops mcp_uct_ops = {"uct", uct_check, uct_pool_cycles,
                                     uct_bytes, uct_layout, uct_reset,
                                     uct_plan, NULL, NULL};
