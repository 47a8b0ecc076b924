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

int mcp_tree_grow(mcp_planner *p, int node, int action, mcp_end *why) {
  mcp_pool *pl = &p->pool;
  if (mcp_budget_late(&p->budget)) {
    *why = MCP_END_DEADLINE;
    return -1;
  }
  double granted = mcp_budget_take(&p->budget, p->cycle);
  if (granted <= 0.0) {
    *why = MCP_END_BUDGET;
    return -1;
  }
  if (pl->node[node].child < 0 && mcp_pool_block(pl, node) < 0) {
    mcp_budget_settle(&p->budget, granted, 0.0);
    *why = MCP_END_POOL_FULL;
    return -1;
  }
  int c = pl->node[node].child + action;
  mcp_node *cn = &pl->node[c];
  void *s = mcp_pool_state(pl, c);
  memcpy(s, mcp_pool_state(pl, node), p->dom->state_size);
  memset(&cn->seg, 0, sizeof cn->seg);
  int err = p->dom->advance(p->dom->ctx, s, action, granted, &cn->seg);
  if (err != MCP_OK) {
    /* The domain could not simulate this (an unstable step, say): count
     * it as a fall over the whole grant, the conservative reading. */
    memset(&cn->seg, 0, sizeof cn->seg);
    cn->seg.time = granted;
    cn->seg.terminal = 1;
  }
  mcp_budget_settle(&p->budget, granted, cn->seg.time);
  cn->flags = MCP_NODE_SIM;
  if (cn->seg.terminal) cn->flags |= MCP_NODE_TERMINAL;
  pl->node[node].tried++;
  return c;
}

void mcp_tree_path(const mcp_planner *p, int node, mcp_features *f) {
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
