/* The generators' side of MCDS, private to src/planners: dgen.c answers
 * the public mcp_dgen_* calls through the kind's open_count/open_node
 * (core/work.h), never through its region, and the informed generators
 * (dgen_informed.c) fall back on the uniform pick. */
#ifndef MCPLAN_PLANNERS_DGEN_H
#define MCPLAN_PLANNERS_DGEN_H

#include "core/work.h"

/* The uniform generator's pick, which the informed ones fall back on
 * (called directly: a call through `pick` would look recursive to
 * `make stack`). */
int mcp_dgen_uniform_pick(void *user, const mcp_planner *p, mcp_rng *rng,
                          int *node, int *action);

#endif
