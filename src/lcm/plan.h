/* The plan message (planner_plan_t, on MCPLAN_PLAN): what the planner
 * intends, for people watching (the lcm-spy plugin, mcplan-log-svg). The
 * planner daemon fills it each cycle from the states its search already
 * holds (mcp_planner_plan_states: nothing is simulated for it); anything
 * that reads it checks it first, as every other message: accepted whole,
 * or rejected with a reason that is counted.
 */
#ifndef MCPLAN_LCM_PLAN_H
#define MCPLAN_LCM_PLAN_H

#include <stdint.h>

#include "mcplan/domain.h"
#include "mcplan/lcm.h"
#include "mcplan/planner.h"
#include "mcplan_planner_plan_t.h"

/* (Its channel, MLCM_CH_PLAN, is in mcplan/lcm.h.) */

/* What the plan message is made from: the cycle's state and search. */
typedef struct mlcm_plan_src {
  const mcp_domain *dom;
  const mcp_planner_cfg *cfg;
  int64_t run_id, terrain_id;
  int cycle;             /* the state's cycle */
  const void *state;     /* the state planned from (boundary cycle) */
  int executing, action; /* running during cycle; chosen for cycle + 1 */
  const mcp_cycle_stats *st;
  const void *const *states; /* mcp_planner_plan_states() of st->best_plan */
  int n_states;
  double wall;        /* s from the state's arrival to the action */
  int met;            /* the deadline was met */
  int64_t planner_id; /* the planner daemon's id (0: none) */
} mlcm_plan_src;

/* Fill the whole message (utime included). Points beyond n_states (or all
 * of them when n_states is 0) are left out: n_points is then 0. */
void mlcm_plan_fill(mcplan_planner_plan_t *m, const mlcm_plan_src *src);

/* Raw bytes to struct: MLCM_ACCEPT, or MLCM_REJ_DECODE when the bytes are
 * not exactly one planner_plan_t. */
int mlcm_plan_parse(const void *buf, int len, mcplan_planner_plan_t *m);

/* Check a decoded plan: names zero-padded printable ASCII; run id, cycle,
 * time, counts and lengths in range (n_points 0 or plan_len + 1, falls <=
 * rollouts); every number finite; action indices inside its own table.
 * With `d` (may be NULL) also the domain and its action table by name.
 * MLCM_ACCEPT or the MLCM_REJ_* reason. */
int mlcm_plan_check(const mcplan_planner_plan_t *m, const mcp_domain *d);

#endif
