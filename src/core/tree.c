/* The tree operations the searching kinds share over the node pool: rooting
 * a cycle at the predicted state, a node's plan and features summed either
 * way along its path, and its noise samples' states and score. Kept here so
 * UCT, MCDS and sampling read the tree the same way. */
#include <string.h>

#include "core/work.h"
#include "mcplan/reward.h"

#include "core/noalloc.h"

void mcp_tree_root(mcp_planner *p, int pred_terminal) {
  mcp_pool_root(&p->pool);
  if (p->samples == 0) {
    memcpy(mcp_pool_state(&p->pool, 0), p->pred, p->dom->state_size);
  } else {
    for (int s = 0; s < p->samples; s++) {
      memcpy(mcp_tree_sample_state(p, 0, s), p->pred, p->dom->state_size);
      memset(mcp_tree_sample_f(p, 0, s), 0, sizeof(mcp_features));
    }
  }
  p->pool.node[0].flags =
      MCP_NODE_SIM | (pred_terminal ? MCP_NODE_TERMINAL | MCP_NODE_CLOSED : 0);
}

int mcp_tree_leaf(const mcp_planner *p, int node) {
  const mcp_node *n = &p->pool.node[node];
  return (n->flags & MCP_NODE_TERMINAL) || n->depth >= p->depth_max;
}

void mcp_tree_sum_leaf_first(const mcp_planner *p, int node, mcp_features *f) {
  memset(f, 0, sizeof *f);
  for (int i = node; i > 0; i = p->pool.node[i].parent)
    mcp_reward_add(f, &p->pool.node[i].seg);
}

int mcp_tree_plan(const mcp_planner *p, int node, int *plan) {
  int len = p->pool.node[node].depth;
  for (int i = node, k = len - 1; i > 0 && k >= 0; i = p->pool.node[i].parent, k--)
    plan[k] = p->pool.node[i].action;
  return len;
}

void mcp_tree_sum_root_first(const mcp_planner *p, int node, mcp_features *f) {
  int path[MCP_MAX_PLAN + 1], n = 0;
  for (int i = node; i > 0 && n <= MCP_MAX_PLAN; i = p->pool.node[i].parent)
    path[n++] = i;
  memset(f, 0, sizeof *f);
  while (n > 0) mcp_reward_add(f, &p->pool.node[path[--n]].seg);
}

void *mcp_tree_sample_state(const mcp_planner *p, int node, int s) {
  return (unsigned char *)mcp_pool_state(&p->pool, node) + (size_t)s * p->srec;
}

mcp_features *mcp_tree_sample_f(const mcp_planner *p, int node, int s) {
  return (mcp_features *)(void *)((unsigned char *)mcp_tree_sample_state(p, node, s) +
                                  p->sfeat);
}

/* The mean, not a lower quantile: with K of 2 to 8 a quantile is the worst
 * or second-worst sample, and since any fall costs more than any plan can
 * earn (w_terminal), the worst sample makes every plan that falls once
 * look the same; the mean ranks plans by how many samples fall first and
 * by their reward next, and estimates the expected plan reward. */
double mcp_tree_noisy_score(const mcp_planner *p, int node) {
  double sum = 0.0;
  for (int s = 0; s < p->samples; s++)
    sum += mcp_reward_plan(&p->cfg.reward, mcp_tree_sample_f(p, node, s),
                           p->horizon_time);
  return sum / p->samples;
}
