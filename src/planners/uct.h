/* UCT's selection, exported so a test can check it on a tree laid by hand
 * (tests/test_planner_search.c): not for callers of the planner. */
#ifndef MCPLAN_PLANNERS_UCT_H
#define MCPLAN_PLANNERS_UCT_H

#include "core/work.h"

/* Choose the next rollout into `j` from p's tree (UCB1 down to the first
 * node with an untried action); the batch driver's select (work.h). */
int mcp_uct_select(mcp_planner *p, mcp_job *j);

#endif
