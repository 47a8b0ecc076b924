/* MCDS's own region, shared by mcds.c and the generator interface in
 * dgen.c (which reads the open lists). */
#ifndef MCPLAN_PLANNERS_MCDS_H
#define MCPLAN_PLANNERS_MCDS_H

#include "planners/kinds.h"

typedef struct mcp_mcds {
  const mcp_dgen *dgen;   /* resolved: never NULL */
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

/* The region of an MCDS planner; NULL for any other kind (by the kind in
 * its config, so dgen.c needs no symbol of mcds.c: calls go one way). */
static inline const mcp_mcds *mcp_mcds_of(const mcp_planner *p) {
  return p->cfg.kind == MCP_PLANNER_MCDS ? (const mcp_mcds *)p->own : NULL;
}

/* The uniform generator's pick, which the informed ones fall back on
 * (called directly: a call through `pick` would look recursive to
 * `make stack`). */
int mcp_dgen_uniform_pick(void *user, const mcp_planner *p, mcp_rng *rng,
                          int *node, int *action);

#endif
