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

/* The region of an MCDS planner; NULL for any other kind (by the kind in
 * its config, so dgen.c needs no symbol of mcds.c: calls go one way). */
static inline const mcp_mcds *mcp_mcds_of(const mcp_planner *p) {
  return p->cfg.kind == MCP_PLANNER_MCDS ? (const mcp_mcds *)p->own : NULL;
}

#endif
