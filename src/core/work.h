/* The planner workspace, shared by src/core and the planners in
 * src/planners. Everything here lives in the caller's buffer:
 *
 *   [mcp_planner | predicted state | batch slots | node pool | own region]
 *
 * The core knows a planner only through its table of operations
 * (mcp_planner_ops): it sizes and lays the shared parts, runs the
 * prediction, the batch driver and the threads, and fills the stats;
 * everything a planner keeps of its own (carried plans, open lists, a
 * traversal stack) is in its own region, which only it reads. */
#ifndef MCPLAN_CORE_WORK_H
#define MCPLAN_CORE_WORK_H

#include "mcplan/planner.h"
#include "core/budget.h"
#include "core/pool.h"
#include "core/workers.h"

/* One rollout of a batch: where it starts, the actions of its segments,
 * and what was reserved for it. Segment k grows slot[k], a child of slot[k-1]
 * (of `start` for k = 0). Only the main thread touches the tree outside
 * a job's run, and a run writes only the job and its own slots. */
typedef struct mcp_job {
  int start;
  int n_want;   /* segments to the horizon */
  int n_res;    /* segments reserved so far */
  int done;     /* segments simulated so far */
  int terminal; /* the last one simulated ended terminal */
  int late;     /* the deadline stopped it */
  mcp_end why;  /* what stopped the reservation short */
  int acts[MCP_MAX_PLAN];
  int slot[MCP_MAX_PLAN];
  unsigned char newblk[MCP_MAX_PLAN]; /* segment k's parent got its block
                                         for this job */
  double grant[MCP_MAX_PLAN];
  double spent[MCP_MAX_PLAN]; /* simulated s of segment k, every noise
                                 sample's (what the budget is charged) */
} mcp_job;

/* The best cut plan of a cycle (see mcp_planner_plan). */
typedef struct mcp_cut {
  int leaf; /* -1 = none */
  double time, reward;
} mcp_cut;

/* What the shared layout implies, for sizing a planner's own region. */
typedef struct mcp_work_dims {
  int n_actions;
  int depth_max; /* segments from the root to the horizon */
  int cap;       /* node pool slots (0: the planner simulates nothing) */
  size_t state_size;
} mcp_work_dims;

/* A planner kind: one table entry per kind (src/planners/planner.c). */
typedef struct mcp_planner_ops {
  const char *name;
  /* This kind's own options in the config: MCP_OK or MCP_ERR_CONFIG. The
   * domain and the shared options are already checked. */
  int (*check)(const mcp_planner_cfg *cfg, const mcp_domain *dom);
  /* Cycles' worth of segments a derived pool must hold (1: the tree is
   * rebuilt every cycle; 2: a kept subtree may take as much again). 0: the
   * kind simulates nothing, so it gets no pool, prediction, budget or
   * threads and its stats stay zero. */
  int (*pool_cycles)(const mcp_planner_cfg *cfg);
  /* Bytes of its own region (laid 16-byte aligned after the pool). */
  size_t (*bytes)(const mcp_planner_cfg *cfg, const mcp_work_dims *d);
  /* Lay the region (p->own, bytes() long) once the shared parts are laid. */
  void (*layout)(mcp_planner *p);
  /* Forget what is carried between cycles (called by mcp_planner_reset). */
  void (*reset)(mcp_planner *p);
  /* One cycle from the prediction in p->pred (pred_terminal: it fell):
   * write `*action`, st->end, st->best_* and p->rollouts. The core fills
   * the rest of the stats. */
  void (*plan)(mcp_planner *p, int executing, int pred_terminal, int *action,
               mcp_cycle_stats *st);
  /* What a discrepancy generator reads of the tree (the mcp_dgen_* calls,
   * src/planners/dgen.c), so that it needs no kind's region: the open
   * nodes at `depth` (see mcp_dgen_open_node), counted and by index
   * (0 <= i < count). NULL for a kind no generator runs on (every kind
   * lists both, so -Wmissing-field-initializers checks the table). */
  int (*open_count)(const mcp_planner *p, int depth);
  int (*open_node)(const mcp_planner *p, int depth, int i);
} mcp_planner_ops;

struct mcp_planner {
  mcp_planner_cfg cfg;
  const mcp_planner_ops *ops;
  const mcp_domain *dom;
  void *own; /* the kind's own region (ops->bytes long) */
  int n_actions;
  int depth_max;       /* segments from the root to the horizon */
  double cycle;        /* s per segment */
  double horizon_time; /* depth_max * cycle: what the reward sees */
  int segs_max;        /* most segments one cycle's budget can pay for */
  int simulates;       /* ops->pool_cycles() > 0 */

  mcp_rng rng;
  mcp_pool pool;
  mcp_budget budget;
  unsigned char *pred; /* the predicted state at the next boundary */

  /* This cycle. */
  int rollouts;
  int falls; /* complete rollouts that ended terminal */
  int batch;
  mcp_job *job;             /* batch slots */
  int order[MCP_MAX_BATCH]; /* task i of a run simulates job[order[i]] */
  double span_sim;          /* simulated s on the busiest thread, summed over
                             this cycle's batches (see mcp_search) */
  mcp_cut cut;
  int best_leaf; /* the best complete plan so far, -1 = none */
  double best_reward;
  mcp_features best_f;

  /* Noise-aware scoring (cfg.noise_samples > 0): a node's state slot
   * holds `samples` records, one per noise sample, each the sample's state
   * followed (at `sfeat`) by its plan features summed from the root. The
   * noise table xi[(s * depth_max + d) * n_noise + c] is drawn each cycle:
   * sample s's impulse before the segment that starts at depth d. */
  int samples;    /* K in the tree (noise_tree); else 0 */
  int checks;     /* K for re-checks (noise_tree 0); else 0 */
  int n_cand;     /* candidates kept: cand[], best reward first */
  int cand_first; /* the cycle's first complete plan, -1 = none */
  int cand[MCP_MAX_CANDIDATES];
  double cand_r[MCP_MAX_CANDIDATES];
  unsigned char *chk_state;            /* checks: one scratch state per sample */
  mcp_features *chk_f;                 /* checks: each sample's plan features */
  int chk_len, chk_plan[MCP_MAX_PLAN]; /* the plan being re-checked */
  int chk_window;                      /* segments under noise (cfg.noise_window) */
  size_t srec, sfeat;                  /* bytes per sample record; features offset */
  int n_noise;
  double *xi;
  double seg_cost; /* budget reserved per segment: cycle * max(1, K) */

  /* This cycle's re-check counts (mcp_cycle_stats.checked ...). */
  int chk_n, chk_fell, chk_switched, chk_switched_first;

  mcp_workers workers; /* worker 0 is the caller's thread */
};

/* The shared workspace behind the public mcp_planner_* calls, for a kind
 * given by its operations (the planners' front, src/planners/planner.c,
 * picks them from cfg->kind and checks each kind's options first). */
/* As mcp_work_layout's check, with the reason (the config field's name
 * first) in `why` on MCP_ERR_CONFIG (mcp_planner_check). */
int mcp_work_check(const mcp_planner_ops *ops, const mcp_planner_cfg *cfg,
                   const mcp_domain *dom, char *why, size_t why_len);
int mcp_work_layout(const mcp_planner_ops *ops, const mcp_planner_cfg *cfg,
                    const mcp_domain *dom, mcp_planner_mem *mem);
mcp_planner *mcp_work_init(const mcp_planner_ops *ops,
                           const mcp_planner_cfg *cfg, const mcp_domain *dom,
                           void *buf, size_t size, int *err);
void mcp_work_stop(mcp_planner *p);
void mcp_work_reset(mcp_planner *p);
/* mcp_planner_plan_states (see planner.h). */
int mcp_work_plan_states(const mcp_planner *p, const int *plan, int len,
                         const void **states, int max);
int mcp_work_plan(mcp_planner *p, const void *state, int executing,
                  const mcp_clock *clock, int *action, mcp_cycle_stats *stats);

/* What a planner plugs into the batch driver (src/core/search.c). */
typedef struct mcp_search_ops {
  /* Choose the next rollout into j (start, acts, n_want; done = 0):
   * 0 = chosen, 1 = nothing left to try (the search ends EXHAUSTED when
   * the batch is empty), 2 = nothing can be chosen before this batch is
   * integrated. The planner counts the choice in the start node's `tried`;
   * the driver marks the child taken when it reserves the first segment. */
  int (*select)(mcp_planner *p, mcp_job *j);
  /* A complete rollout, in batch order. */
  void (*done)(mcp_planner *p, const mcp_job *j);
} mcp_search_ops;

/* Run batches from the tree in the pool until the budget, pool, deadline
 * or the planner stops it. `first`, if not NULL, is a rollout to run
 * before any pick (a carried plan). Returns why it stopped; p->cut holds
 * the best cut plan. */
mcp_end mcp_search(mcp_planner *p, const mcp_search_ops *ops,
                   const mcp_job *first);
/* Re-check the cycle's candidates under the noise samples (cfg.checks):
 * the budget left after the search pays; the best mean becomes
 * p->best_leaf. Called by mcp_search. */
void mcp_search_recheck(mcp_planner *p);
/* Offer a complete plan ending at `leaf` (reward r, summed features f) as
 * the cycle's best: it wins only with a strictly better reward, so ties
 * keep the earlier plan. */
void mcp_search_offer(mcp_planner *p, int leaf, double r, const mcp_features *f);
/* Whether the cycle's best cut plan should be chosen over the best
 * complete plan, whose summed features are `f` (NULL: there is none). */
int mcp_search_cut_wins(const mcp_planner *p, const mcp_features *f);
/* The leaf of the plan the cycle settles on: the best complete plan, or
 * the best cut one when it wins; its reward and cut flag go into `st`.
 * -1 when nothing was simulated. */
int mcp_search_final_leaf(const mcp_planner *p, mcp_cycle_stats *st);

/* Fresh tree rooted at the predicted state (flags from `pred_terminal`). */
void mcp_tree_root(mcp_planner *p, int pred_terminal);
/* Nonzero when nothing can grow below `node`: it is terminal or at the
 * horizon. */
int mcp_tree_leaf(const mcp_planner *p, int node);
/* Summed features of the plan from the root to `node`. Two orders, since
 * floating-point sums depend on order and each planner's scores (and so
 * its traces) were fixed with one of them:
 * leaf_first walks up the parents and needs no scratch (any depth);
 * root_first adds in plan order, as a rollout adds its segments. */
void mcp_tree_sum_leaf_first(const mcp_planner *p, int node, mcp_features *f);
void mcp_tree_sum_root_first(const mcp_planner *p, int node, mcp_features *f);
/* With noise samples: sample s's state and summed features at `node`, and
 * the plan's score (the mean of its samples' plan rewards). */
void *mcp_tree_sample_state(const mcp_planner *p, int node, int s);
mcp_features *mcp_tree_sample_f(const mcp_planner *p, int node, int s);
double mcp_tree_noisy_score(const mcp_planner *p, int node);
/* Actions from the root to `node` into plan[]; returns the count. */
int mcp_tree_plan(const mcp_planner *p, int node, int *plan);

#endif
