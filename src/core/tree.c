#include <string.h>

#include "core/work.h"
#include "mcplan/reward.h"

#include "core/noalloc.h"

void mcp_tree_root(mcp_planner *p, int pred_terminal) {
  mcp_pool_root(&p->pool);
  memcpy(mcp_pool_state(&p->pool, 0), p->pred, p->dom->state_size);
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
