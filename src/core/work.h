/* The planner workspace, shared by src/core (planner.c, tree.c) and the
 * planners in src/planners. Everything here lives in the caller's buffer. */
#ifndef MCPLAN_CORE_WORK_H
#define MCPLAN_CORE_WORK_H

#include "mcplan/planner.h"
#include "core/budget.h"
#include "core/pool.h"

struct mcp_planner {
  mcp_planner_cfg cfg;
  const mcp_domain *dom;
  const mcp_dgen *dgen;   /* resolved: never NULL for MCDS */
  int n_actions;
  int depth_max;          /* segments from the root to the horizon */
  double cycle;           /* s per segment */
  double horizon_time;    /* depth_max * cycle: what the reward sees */
  int segs_max;           /* most segments one cycle's budget can pay for */
  int blind_action;       /* resolved: never -1 */

  mcp_rng rng;
  mcp_pool pool;
  mcp_budget budget;
  unsigned char *pred;    /* the predicted state at the next boundary */

  /* Carried between cycles. MCDS: the best plan's tail and the action it
   * assumes is executing. UCT: the root child chosen (re-rooting). */
  int seed_len;
  int seed_first;
  int seed[MCP_MAX_PLAN];
  int tree_live;
  int chosen;

  /* MCDS: per depth, the open nodes (see mcp_dgen_open_node). */
  int *open;
  int open_off[MCP_MAX_PLAN];
  int open_cap[MCP_MAX_PLAN];
  int open_n[MCP_MAX_PLAN];

  /* This cycle. */
  int rollouts;
};

/* Fresh tree rooted at the predicted state (flags from `pred_terminal`). */
void mcp_tree_root(mcp_planner *p, int pred_terminal);
/* Simulate one segment under `action` from `node` into that child. Returns
 * the child, or -1 with `*why` set when the deadline, the budget (less
 * than a whole segment left) or the pool stops the search first. A
 * simulator error makes the child terminal (the model failed: treat it as
 * a fall). */
int mcp_tree_grow(mcp_planner *p, int node, int action, mcp_end *why);
/* Whether a rollout may continue below `node`. */
int mcp_tree_leaf(const mcp_planner *p, int node);
/* Summed features of the plan from the root to `node`. */
void mcp_tree_path(const mcp_planner *p, int node, mcp_features *f);
/* Actions from the root to `node` into plan[]; returns the count. */
int mcp_tree_plan(const mcp_planner *p, int node, int *plan);

/* Planner entry points; the prediction is in p->pred. Each writes
 * `*action`, `*end`, best_* and rollouts into `st`. */
void blind_plan(mcp_planner *p, int *action, mcp_cycle_stats *st);
void uct_plan(mcp_planner *p, int executing, int pred_terminal, int *action,
              mcp_cycle_stats *st);
void mcds_plan(mcp_planner *p, int executing, int pred_terminal, int *action,
               mcp_cycle_stats *st);
/* Bytes / layout of the MCDS open lists for a pool of `cap` slots. */
size_t mcds_open_bytes(int depth_max, int n_actions, int cap);
void mcds_open_lay(mcp_planner *p, int *mem, int cap);

#endif
