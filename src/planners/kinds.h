/* The planner kinds: one table of operations per file in src/planners,
 * collected in the table of src/planners/planner.c (in mcp_planner_kind
 * order). A new kind is a new file defining its mcp_planner_ops, a line
 * here and an entry there. */
#ifndef MCPLAN_PLANNERS_KINDS_H
#define MCPLAN_PLANNERS_KINDS_H

#include "core/work.h"

extern const mcp_planner_ops mcp_blind_ops;
extern const mcp_planner_ops mcp_uct_ops;
extern const mcp_planner_ops mcp_mcds_ops;
extern const mcp_planner_ops mcp_sampling_ops;

#endif
