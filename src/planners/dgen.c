/* The discrepancy generators' view of the tree, and the paper's uniform
 * generator. The open lists are asked of the planner's kind (its
 * open_count/open_node operations), so a generator depends on no kind's
 * layout; the rest is the shared node pool. */
#include "planners/dgen.h"

#include "core/noalloc.h"

int mcp_dgen_depths(const mcp_planner *p) { return p->depth_max; }

int mcp_dgen_open_count(const mcp_planner *p, int depth) {
  if (!p->ops->open_count || depth < 0 || depth >= p->depth_max) return 0;
  return p->ops->open_count(p, depth);
}

int mcp_dgen_open_node(const mcp_planner *p, int depth, int i) {
  if (i < 0 || i >= mcp_dgen_open_count(p, depth)) return -1;
  return p->ops->open_node(p, depth, i);
}

static int in_tree(const mcp_planner *p, int node) {
  return node >= 0 && node < p->pool.bump && node < p->pool.cap &&
         (p->pool.node[node].flags & MCP_NODE_SIM);
}

int mcp_dgen_untried(const mcp_planner *p, int node, int *actions) {
  if (!in_tree(p, node)) return 0;
  const mcp_node *n = &p->pool.node[node];
  int m = 0;
  for (int a = 0; a < p->n_actions; a++)
    if (n->child < 0 || !(p->pool.node[n->child + a].flags & (MCP_NODE_SIM | MCP_NODE_TAKEN)))
      actions[m++] = a;
  return m;
}

int mcp_dgen_node(const mcp_planner *p, int node, int *action, int *parent,
                  int *depth, mcp_features *seg) {
  if (!in_tree(p, node)) return MCP_ERR_ARG;
  const mcp_node *n = &p->pool.node[node];
  if (action) *action = n->action;
  if (parent) *parent = n->parent;
  if (depth) *depth = n->depth;
  if (seg) *seg = n->seg;
  return MCP_OK;
}

int mcp_dgen_uniform_pick(void *user, const mcp_planner *p, mcp_rng *rng,
                          int *node, int *action) {
  (void)user;
  int depths = mcp_dgen_depths(p), live = 0;
  for (int d = 0; d < depths; d++) live += mcp_dgen_open_count(p, d) > 0;
  if (live == 0) return 1;
  /* Depths with no open node are skipped, so each pick makes progress. */
  int r = (int)mcp_rng_below(rng, (uint32_t)live), d = 0;
  for (;; d++)
    if (mcp_dgen_open_count(p, d) > 0 && r-- == 0) break;
  *node = mcp_dgen_open_node(p, d, (int)mcp_rng_below(rng, (uint32_t)mcp_dgen_open_count(p, d)));
  int acts[MCP_MAX_ACTIONS];
  int m = mcp_dgen_untried(p, *node, acts);
  if (m == 0) return 1;
  *action = acts[mcp_rng_below(rng, (uint32_t)m)];
  return 0;
}

const mcp_dgen mcp_dgen_uniform = {"uniform", mcp_dgen_uniform_pick, NULL};
