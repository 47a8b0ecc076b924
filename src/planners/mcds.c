/* MCDS, as in the paper: follow last cycle's best plan (plus one
 * rollout-policy action), then branch discrepancies chosen by the
 * generator and roll each out with the repeat-the-last-action policy.
 * Every rollout ends in a new leaf and the tree only grows during a cycle,
 * so scoring each leaf as its rollout ends is the same as scoring all
 * leaves when the budget runs out. Only complete plans (to the horizon or
 * a terminal state) are candidates: a rollout the budget, deadline or pool
 * cut short is not, because "not yet seen to fall" would outrank every
 * plan known to fall later (on the gap terrain that picked plans that
 * fell a cycle later). Ties keep the earlier plan, which favours the
 * seed and so steadier controller switching. */
#include <string.h>

#include "core/work.h"
#include "mcplan/reward.h"

#include "core/noalloc.h"

size_t mcds_open_bytes(int depth_max, int n_actions, int cap) {
  size_t total = 0, width = 1;
  for (int d = 0; d < depth_max; d++) {
    total += width < (size_t)cap ? width : (size_t)cap;
    if (width < (size_t)cap) width *= (size_t)n_actions;
  }
  return total * sizeof(int);
}

void mcds_open_lay(mcp_planner *p, int *mem, int cap) {
  size_t off = 0, width = 1;
  p->open = mem;
  for (int d = 0; d < p->depth_max; d++) {
    p->open_off[d] = (int)off;
    p->open_cap[d] = (int)(width < (size_t)cap ? width : (size_t)cap);
    off += (size_t)p->open_cap[d];
    if (width < (size_t)cap) width *= (size_t)p->n_actions;
  }
}

static void open_add(mcp_planner *p, int i) {
  mcp_node *n = &p->pool.node[i];
  if (mcp_tree_leaf(p, i) || n->tried >= p->n_actions) return;
  int d = n->depth;
  if (p->open_n[d] >= p->open_cap[d]) return;
  n->slot = p->open_n[d]++;
  p->open[p->open_off[d] + n->slot] = i;
}

static void open_drop(mcp_planner *p, int i) {
  mcp_node *n = &p->pool.node[i];
  if (n->slot < 0) return;
  int *list = p->open + p->open_off[n->depth];
  int last = list[--p->open_n[n->depth]];
  list[n->slot] = last;
  p->pool.node[last].slot = n->slot;
  n->slot = -1;
}

/* One segment, keeping the open lists right; -1 when the search stops. */
static int step(mcp_planner *p, int node, int action, mcp_features *f,
                mcp_end *why) {
  int c = mcp_tree_grow(p, node, action, why);
  if (c < 0) return -1;
  if (p->pool.node[node].tried >= p->n_actions) open_drop(p, node);
  open_add(p, c);
  mcp_reward_add(f, &p->pool.node[c].seg);
  return c;
}

typedef struct best {
  int leaf;
  double reward;
} best;

static void score(mcp_planner *p, int leaf, const mcp_features *f, best *b) {
  double r = mcp_reward_plan(&p->cfg.reward, f, p->horizon_time);
  p->rollouts++;
  if (b->leaf < 0 || r > b->reward) {
    b->leaf = leaf;
    b->reward = r;
  }
}

/* Repeat `action` from `node` to the horizon or a terminal state, and
 * score the plan if it got there. Returns 1 when the search must stop
 * (`*why` set). */
static int rollout(mcp_planner *p, int node, int action, best *b, mcp_end *why) {
  mcp_features f;
  mcp_tree_path(p, node, &f);
  int leaf = step(p, node, action, &f, why);
  if (leaf < 0) return 1;
  while (!mcp_tree_leaf(p, leaf)) {
    leaf = step(p, leaf, action, &f, why);
    if (leaf < 0) return 1;
  }
  score(p, leaf, &f, b);
  return 0;
}

static int pick_ok(const mcp_planner *p, int node, int action) {
  if (node < 0 || node >= p->pool.bump || action < 0 || action >= p->n_actions)
    return 0;
  const mcp_node *n = &p->pool.node[node];
  if (n->slot < 0 || p->open[p->open_off[n->depth] + n->slot] != node) return 0;
  return n->child < 0 || !(p->pool.node[n->child + action].flags & MCP_NODE_SIM);
}

void mcds_plan(mcp_planner *p, int executing, int pred_terminal, int *action,
               mcp_cycle_stats *st) {
  mcp_tree_root(p, pred_terminal);
  for (int d = 0; d < p->depth_max; d++) p->open_n[d] = 0;
  open_add(p, 0);

  /* The seed is last cycle's plan after the action it returned; it only
   * applies if that action is the one executing now. */
  int seed_len = p->seed_first == executing ? p->seed_len : 0;
  best b = {-1, 0.0};
  mcp_end why = MCP_END_EXHAUSTED;
  int stop = 0;

  /* First rollout: the seed, then the rollout policy to the horizon. A
   * seed that now falls is just a low-scoring first plan. */
  int n = 0, prev = executing;
  mcp_features f;
  memset(&f, 0, sizeof f);
  for (int i = 0; !mcp_tree_leaf(p, n); i++) {
    int a = i < seed_len ? p->seed[i] : prev;
    int c = step(p, n, a, &f, &why);
    if (c < 0) {
      stop = 1;
      break;
    }
    n = c;
    prev = a;
  }
  if (!stop && n != 0) score(p, n, &f, &b);

  while (!stop) {
    int node = -1, a = -1;
    if (p->dgen->pick(p->dgen->user, p, &p->rng, &node, &a) != 0 ||
        !pick_ok(p, node, a)) {
      why = MCP_END_EXHAUSTED;
      break;
    }
    stop = rollout(p, node, a, &b, &why);
  }
  st->end = why;

  if (b.leaf < 0) {
    /* Nothing scored (a fallen prediction, a tiny budget): keep walking
     * the old plan if it applies, else keep the current action. */
    if (seed_len > 0) {
      *action = p->seed[0];
      memmove(p->seed, p->seed + 1, (size_t)(seed_len - 1) * sizeof(int));
      p->seed_len = seed_len - 1;
      p->seed_first = *action;
    } else {
      *action = executing;
      p->seed_len = 0;
      p->seed_first = -1;
    }
    return;
  }
  st->best_len = mcp_tree_plan(p, b.leaf, st->best_plan);
  st->best_reward = b.reward;
  *action = st->best_plan[0];
  p->seed_first = *action;
  p->seed_len = st->best_len - 1;
  memcpy(p->seed, st->best_plan + 1, (size_t)p->seed_len * sizeof(int));
}
