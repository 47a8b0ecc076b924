/* The planner workspace, shared by src/core (planner.c, tree.c) and the
 * planners in src/planners. Everything here lives in the caller's buffer. */
#ifndef MCPLAN_CORE_WORK_H
#define MCPLAN_CORE_WORK_H

#include <pthread.h>

#include "mcplan/planner.h"
#include "core/budget.h"
#include "core/pool.h"

/* One rollout of a batch: where it starts, the actions of its segments,
 * and what was reserved for it. Segment k grows slot[k], a child of slot[k-1]
 * (of `start` for k = 0). Only the main thread touches the tree outside
 * job_run, and job_run writes only the job and its own slots. */
typedef struct mcp_job {
  int start;
  int n_want;            /* segments to the horizon */
  int n_res;             /* segments reserved so far */
  int done;              /* segments simulated so far */
  int terminal;          /* the last one simulated ended terminal */
  int late;              /* the deadline stopped it */
  mcp_end why;           /* what stopped the reservation short */
  int acts[MCP_MAX_PLAN];
  int slot[MCP_MAX_PLAN];
  unsigned char newblk[MCP_MAX_PLAN]; /* segment k's parent got its block
                                         for this job */
  double grant[MCP_MAX_PLAN];
} mcp_job;

/* The best cut plan of a cycle (see mcp_planner_plan). */
typedef struct mcp_cut {
  int leaf;              /* -1 = none */
  double time, reward;
} mcp_cut;

typedef struct mcp_worker {
  mcp_planner *p;
  void *ctx;
  pthread_t tid;
} mcp_worker;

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
  int falls;              /* complete rollouts that ended terminal */
  int batch;
  int n_jobs;
  mcp_job *job;           /* batch slots */
  mcp_cut cut;
  int best_leaf;          /* the best complete plan so far, -1 = none */
  double best_reward;
  mcp_features best_f;

  /* Threads: worker[0] is the caller's. */
  int n_threads;
  int threads_live;       /* worker threads started */
  mcp_worker worker[MCP_MAX_THREADS];
  pthread_mutex_t mu;
  pthread_cond_t go, idle;
  unsigned gen;           /* batch generation */
  int next_job, busy, quit;
};

/* What a planner plugs into the batch driver (src/core/search.c). */
typedef struct mcp_search_ops {
  /* Choose the next rollout into j (start, acts, n_want; done = 0):
   * 0 = chosen, 1 = nothing left to try (the search ends EXHAUSTED when
   * the batch is empty), 2 = nothing can be chosen before this batch is
   * integrated. The planner counts the pick in the start node's `tried`;
   * the driver marks the child taken when it reserves the first segment. */
  int (*pick)(mcp_planner *p, mcp_job *j);
  /* A complete rollout, in batch order. */
  void (*done)(mcp_planner *p, const mcp_job *j);
} mcp_search_ops;

/* Run batches from the tree in the pool until the budget, pool, deadline
 * or the planner stops it. `first`, if not NULL, is a rollout to run
 * before any pick (MCDS's seed). Returns why it stopped; p->cut holds the
 * best cut plan. */
mcp_end mcp_search(mcp_planner *p, const mcp_search_ops *ops,
                   const mcp_job *first);
/* Features of the plan from the root to `node`, summed root first. */
void mcp_tree_path_down(const mcp_planner *p, int node, mcp_features *f);
/* Whether the cut plan should be chosen over the best complete plan
 * (reward `r`, features `f`; f NULL = none). */
int mcp_cut_wins(const mcp_planner *p, const mcp_features *f);

/* Threads (src/core/workers.c). */
int mcp_workers_start(mcp_planner *p);
void mcp_workers_stop(mcp_planner *p);
/* Run p->job[0..n_jobs-1] on the threads; returns when all are done. */
void mcp_workers_run(mcp_planner *p);
/* Simulate a job's reserved segments with domain context `ctx`. */
void mcp_job_run(mcp_planner *p, mcp_job *j, void *ctx);

/* Fresh tree rooted at the predicted state (flags from `pred_terminal`). */
void mcp_tree_root(mcp_planner *p, int pred_terminal);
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
