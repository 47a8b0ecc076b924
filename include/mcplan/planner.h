/* Planners: UCT, MCDS, predictive sampling and the blind baseline behind
 * one interface.
 *
 * Memory follows MuJoCo's mjModel/mjData split and its one-buffer habit:
 * a const configuration, mcp_planner_size() to learn the bytes it needs,
 * and mcp_planner_init() to lay the whole workspace (node pool, state
 * arena, RNG, plan seed) into a buffer the caller owns. Nothing allocates
 * after that. A planning cycle ends with an outcome (mcp_end), which is not
 * an error: a full pool or a spent budget still returns the best action.
 */
#ifndef MCPLAN_PLANNER_H
#define MCPLAN_PLANNER_H

#include <stddef.h>
#include <stdint.h>

#include "mcplan/domain.h"
#include "mcplan/rng.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest plan, in decision cycles, any planner keeps or reports. */
#define MCP_MAX_PLAN 64
/* Most rollout threads / rollouts in one batch. */
#define MCP_MAX_THREADS 64
#define MCP_MAX_BATCH 64
/* The default batch: rollouts chosen together, then run in parallel. */
#define MCP_DEFAULT_BATCH 4
/* Most noise samples a plan is scored under (cfg.noise_samples), and most
 * velocity coordinates a domain's noise model perturbs. */
#define MCP_MAX_SAMPLES 32
#define MCP_MAX_NOISE 64
/* Most candidate plans a cycle re-checks under its noise samples. */
#define MCP_MAX_CANDIDATES 16

/* UCT's final choice among the root's children (cfg.uct_choice). */
typedef enum mcp_uct_choice {
  MCP_UCT_MEAN = 0, /* the best mean plan reward (the paper's; default) */
  MCP_UCT_VISITS,   /* the most visits (ties: the better mean) */
  MCP_UCT_BEST,     /* the first action of the best single plan scored */
  MCP_UCT_CHOICE__COUNT
} mcp_uct_choice;

/* The kinds, in the order of the planners' table (src/planners/planner.c):
 * a new kind is one file in src/planners, one value here and one entry
 * there. */
typedef enum mcp_planner_kind {
  MCP_PLANNER_BLIND = 0, /* always the configured action: the baseline */
  MCP_PLANNER_UCT,
  MCP_PLANNER_MCDS,
  MCP_PLANNER_SAMPLING, /* predictive sampling (MuJoCo MPC's): a nominal
                           plan and random perturbations of it */
  MCP_PLANNER__COUNT
} mcp_planner_kind;

/* Why a planning cycle stopped. */
typedef enum mcp_end {
  MCP_END_BUDGET = 0, /* simulated-time budget spent */
  MCP_END_DEADLINE,   /* wall-clock deadline reached */
  MCP_END_POOL_FULL,  /* node pool exhausted */
  MCP_END_EXHAUSTED,  /* nothing left to try (tiny trees, blind) */
  MCP_END__COUNT
} mcp_end;

/* Name of a planner kind ("blind", "uct", "mcds", "sampling") / of an
 * outcome. */
const char *mcp_planner_name(mcp_planner_kind k);
const char *mcp_end_name(mcp_end e);
/* Parse a planner name: its kind (>= 0), or MCP_ERR_ARG (negative) if
 * unknown. */
int mcp_planner_parse(const char *name);
/* Nonzero for a kind that searches (simulates rollouts within a budget:
 * every kind but blind), from the kinds' table; 0 for blind and for a
 * value that is no kind. For loops over the searching kinds that must not
 * miss one added later. */
int mcp_planner_searches(mcp_planner_kind k);

/* Weights of the plan reward (see reward.h for the formula). */
typedef struct mcp_reward_cfg {
  double w_speed;    /* reward per second alive for matching the goal speed */
  double speed_tol;  /* m/s: the speed error that halves that reward */
  double w_tilt;     /* penalty per rad^2 s of pitch (and roll) */
  double w_terminal; /* penalty for reaching a terminal state */
  double w_short;    /* penalty per second a fallen plan falls short */
  double w_risk;     /* penalty per second of the domain's hazard measure */
  double fall_tau;   /* s; 0 = off (the paper's reward). A plan predicted to
                        fall t s ahead pays its fall penalties times
                        exp(-t / fall_tau): under noise a far predicted fall
                        is one the next cycles can still avoid, a near one
                        is not (--fall-tau) */
} mcp_reward_cfg;

/* Wall clock for the optional deadline; tests pass a simulated one. */
typedef struct mcp_clock {
  double (*now)(void *user); /* seconds, monotonic */
  void *user;
} mcp_clock;

/* A pluggable MCDS discrepancy generator (the paper's Delta): picks the
 * node to branch from and the action to try there. The default, uniform
 * over depth, then node at that depth, then untried action, is used when
 * the config leaves `dgen` NULL. Implementations live in src/planners/. */
typedef struct mcp_dgen mcp_dgen;

typedef struct mcp_planner mcp_planner;

struct mcp_dgen {
  const char *name;
  /* Choose where the next MCDS rollout starts: `*node`, an open node (see
   * mcp_dgen_open_node), and `*action`, an action not yet tried there.
   * Return 0, or nonzero to end the search (MCP_END_EXHAUSTED). A pick
   * that is not an open node with that action untried also ends it.
   * `rng` is the planner's own generator. */
  int (*pick)(void *user, const mcp_planner *p, mcp_rng *rng, int *node,
              int *action);
  void *user;
};

/* The paper's generator and the default: a depth uniformly among the
 * depths that have open nodes, an open node uniformly at that depth, an
 * untried action uniformly at that node. */
extern const mcp_dgen mcp_dgen_uniform;

/* What a generator may ask of the MCDS tree during a cycle. Depth 0 is the
 * root (the predicted state); a node at depth d ends d segments later. A
 * node is open when it can still be branched from: simulated, not
 * terminal, shallower than the horizon and with an untried action. */
int mcp_dgen_depths(const mcp_planner *p); /* depths 0..n-1 can be open */
int mcp_dgen_open_count(const mcp_planner *p, int depth);
int mcp_dgen_open_node(const mcp_planner *p, int depth, int i);
/* Untried actions at `node` into `actions` (MCP_MAX_ACTIONS); the count. */
int mcp_dgen_untried(const mcp_planner *p, int node, int *actions);
/* The action that led to `node` (-1 for the root), its parent (-1 for the
 * root), its depth and its segment's features (any pointer may be NULL).
 * Returns MCP_ERR_ARG for a node id not in the tree. */
int mcp_dgen_node(const mcp_planner *p, int node, int *action, int *parent,
                  int *depth, mcp_features *seg);
/* Node ids run 0 .. mcp_dgen_nodes(p) - 1 (not all of them in the tree:
 * mcp_dgen_node says which). */
int mcp_dgen_nodes(const mcp_planner *p);
/* The leaf of the cycle's best complete plan so far, -1 = none yet. */
int mcp_dgen_best(const mcp_planner *p);

/* The informed generators (src/planners/dgen_informed.c), chosen by
 * cfg->dgen_kind when cfg->dgen is NULL:
 * - hazard: reads the best plan so far. Its trouble segment is the one
 *   that fell, else the one of highest hazard (`risk`) rate, else of
 *   largest speed error. Half the picks (the rest are uniform) branch
 *   from the open nodes of the best plan at most MCP_DGEN_WINDOW
 *   segments before it, with the untried action that fared best in the
 *   tree's segments at the trouble's depth (falls and hazard counted,
 *   an optimistic prior for actions not yet seen there).
 * - learned: scores candidates (every untried action at the best plan's
 *   open nodes, and MCP_DGEN_SAMPLES uniform draws) with a logistic
 *   regression over mcp_dgen_features and takes the best; a quarter of
 *   the picks are uniform, so nothing is starved.
 * Both use the planner's RNG and allocate nothing. */
typedef enum mcp_dgen_kind {
  MCP_DGEN_UNIFORM = 0,
  MCP_DGEN_HAZARD,
  MCP_DGEN_LEARNED,
  MCP_DGEN__COUNT
} mcp_dgen_kind;
#define MCP_DGEN_WINDOW 3
#define MCP_DGEN_SAMPLES 8
extern const mcp_dgen mcp_dgen_hazard;
extern const mcp_dgen mcp_dgen_learned;
/* "uniform", "hazard", "learned"; parse: the kind, or MCP_ERR_ARG. */
const char *mcp_dgen_kind_name(mcp_dgen_kind k);
int mcp_dgen_kind_parse(const char *name);

/* The learned generator's features of a discrepancy (action `action` at
 * open node `node`), in this order, for the model and the trainer:
 * bias, depth / horizon, on the best plan, nearness before its trouble
 * segment, the best plan fell, hazard rate of the best plan's segment
 * after the node's depth, the node's own hazard rate, its speed error
 * (RMS / speed_tol, at most 4), segments since the last switch / horizon,
 * the action is the best plan's at that time, the node's share of tried
 * actions, then one indicator per action. */
#define MCP_DGEN_BASE_FEATURES 11
#define MCP_DGEN_MAX_FEATURES (MCP_DGEN_BASE_FEATURES + MCP_MAX_ACTIONS)
/* Feature count for a domain with n_actions actions. */
int mcp_dgen_feature_count(int n_actions);
/* Fill x[0 .. mcp_dgen_feature_count - 1]; MCP_OK or MCP_ERR_ARG. */
int mcp_dgen_features(const mcp_planner *p, int node, int action, double *x);

/* A learned generator's model: logistic regression weights over the
 * features, for a domain of n_actions actions. */
typedef struct mcp_dgen_model {
  int n_actions; /* 0 = no model */
  double w[MCP_DGEN_MAX_FEATURES];
} mcp_dgen_model;
/* The name of feature k, NULL past the end (model files are read by
 * mcp_dgen_model_parse in mcplan/runtime.h). */
const char *mcp_dgen_feature_name(int k, int n_actions);

/* One configuration for every kind. The shared options come first; then
 * each kind's own, which are checked whatever the kind (a value that is
 * bad for one planner is refused for all, so switching planners never
 * turns a bad value into an ignored one). */
typedef struct mcp_planner_cfg {
  mcp_planner_kind kind;
  double horizon;  /* s of lookahead from the planning root (3.0) */
  double budget;   /* simulated seconds per cycle, hard (30.0) */
  double deadline; /* wall seconds per cycle; 0 = none */
  double cp;       /* UCT: UCB1 exploration constant, in reward
                           units (1) */
  int max_nodes;   /* node pool size; 0 = derive from budget/cycle */
  uint64_t seed;
  int blind_action; /* the blind planner's action; -1 = the domain's
                           default_action */
  int reroot;       /* UCT: keep the chosen subtree (off by default) */
  int no_seed;      /* MCDS: start every cycle without last cycle's
                           plan, an ablation (off by default) */
  int uct_seed;     /* UCT: last cycle's plan, shifted, is each cycle's
                           first rollout, as MCDS's seed (off: the paper's) */
  mcp_reward_cfg reward;
  const mcp_dgen *dgen; /* MCDS: NULL = uniform */
  int threads;          /* rollout threads, the caller's included (1);
                           results do not depend on it */
  int batch;            /* rollouts chosen before any of them runs
                           (MCP_DEFAULT_BATCH); 1 = one at a time */
  /* Noise-aware scoring (every searching kind; src/core/search.c): each
   * plan is simulated under `noise_samples` sampled noise sequences, the
   * same K sequences for every plan of a cycle (common random numbers),
   * drawn from the planner's RNG with the world's model: before every
   * segment, a normal impulse of sigma `plan_noise` on each of the
   * domain's n_noise velocities (mcp_domain.perturb). A plan scores the
   * mean of its K plan rewards. Every sample's segments count against the
   * budget. 0 = the deterministic model of the paper (the default). */
  int noise_samples;
  double plan_noise; /* m/s per cycle; >= 0 */
  /* How the samples are used. 0 (the default): the search runs on the
   * deterministic model with (1 - noise_share) of the budget; then its
   * candidates (the cycle's first plan, which for MCDS and sampling is
   * last cycle's plan, then the best complete plans by their
   * deterministic reward) are re-checked, best first, each under all K
   * samples, while the rest of the budget pays, and the best mean wins.
   * 1: every node of the search holds K sampled states (every plan is
   * scored under the samples; each segment costs K). */
  int noise_tree;
  double noise_share; /* of the budget for re-checks, in (0, 1) (0.1) */
  /* Re-checks: how far ahead the samples reach, s (0 = the whole plan;
   * 0.6, two cycles, by default).
   * A sample runs the plan's first noise_window seconds under noise; the
   * rest of the plan is scored by its segments in the deterministic
   * tree. The world replans every cycle, so what the samples must catch
   * is what the next cycles commit to; beyond, the plan will change. */
  double noise_window;
  /* Re-checks: how candidates rank. 0 (default): fewest samples that
   * fell, then the deterministic plan reward (then the earlier). 1: the
   * mean of the samples' plan rewards. */
  int noise_rank;
  int uct_choice;  /* UCT: mcp_uct_choice (MCP_UCT_MEAN) */
  int sample_n;    /* sampling: perturbed plans per cycle, 0 = as
                           many as the budget pays for (0) */
  double sample_p; /* sampling: probability that a step of the
                           nominal plan switches to another action (0.1) */
  /* MCDS: the generator when `dgen` is NULL (MCP_DGEN_UNIFORM), and the
   * learned one's model (copied: the config owns it). */
  mcp_dgen_kind dgen_kind;
  mcp_dgen_model dgen_model;
  /* MCDS: when the new prediction equals, byte for byte, the state last
   * cycle's best plan predicted for it, the states along that plan are
   * still valid and are kept instead of simulated again (off by default:
   * the paper re-simulates). */
  int reuse;
  /* A new option of a kind goes here, named for it; its table entry
   * checks it (src/planners/). */
} mcp_planner_cfg;

/* The paper's defaults: 3 s horizon, 30 s budget, default reward weights,
 * one thread, batches of MCP_DEFAULT_BATCH. */
void mcp_planner_cfg_default(mcp_planner_cfg *cfg, mcp_planner_kind kind);

/* Statistics of one planning cycle. */
typedef struct mcp_cycle_stats {
  double sim_seconds; /* simulated seconds spent (<= budget) */
  int rollouts;
  int falls; /* of them, how many ended in a terminal state */
  int nodes_used;
  int nodes_free;
  int high_water; /* most nodes ever in use since init */
  mcp_end end;
  double wall_seconds; /* by the clock given, 0 if none */
  double best_reward;  /* reward of best_plan (UCT: its mean), 0 if none */
  int best_len;        /* actions in best_plan */
  int best_plan[MCP_MAX_PLAN];
  int best_cut; /* best_plan is a rollout the budget, pool or
                          deadline cut short (see mcp_planner_plan) */
  /* How the cycle used the threads (parallel efficiency is
   * sim_seconds / (threads * span_seconds), or cpu_seconds / (threads *
   * span_cpu_seconds) measured): */
  int batches;             /* batches of rollouts run */
  double span_seconds;     /* simulated s on the busiest thread, the prediction
                          and each batch's busiest thread summed: a model,
                          the same for any machine and load (equal to
                          sim_seconds on one thread) */
  double cpu_seconds;      /* thread CPU time of the prediction and the
                          rollouts, all threads (measured, not
                          deterministic; selection and integration not
                          counted) */
  double span_cpu_seconds; /* the same, the busiest thread of each batch
                          only: the wall time on a machine with a free
                          core per thread */
  /* Noise re-checks (noise_samples > 0, not in the tree; all 0 otherwise),
   * to see what they do: */
  int checked;              /* candidates re-checked under every sample */
  int checked_fell;         /* of them, those that fell in at least one */
  int check_switched;       /* 1: the re-check replaced the search's best plan */
  int check_switched_first; /* 1: by one with another first action */
} mcp_cycle_stats;

/* Bytes the workspace needs for this configuration and domain; 0 for a
 * configuration mcp_planner_init would refuse. */
size_t mcp_planner_size(const mcp_planner_cfg *cfg, const mcp_domain *dom);

/* Where a configuration's workspace goes (all of it in the one buffer). */
typedef struct mcp_planner_mem {
  size_t buffer_bytes; /* the whole buffer: what mcp_planner_size returns */
  int pool_nodes;      /* tree node slots, the root's included (0: the kind
                          simulates nothing) */
  size_t pool_bytes;   /* the node pool: node records and state arena */
  size_t arena_bytes;  /* of which the state arena, one state per slot */
  size_t own_bytes;    /* the kind's own region (carried plan, open lists,
                          traversal stack) */
} mcp_planner_mem;

/* Fill `mem` for this configuration and domain (zeroed on an error).
 * Returns MCP_OK, MCP_ERR_ARG (a NULL argument) or MCP_ERR_CONFIG. */
int mcp_planner_memory(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                       mcp_planner_mem *mem);

/* MCP_OK if mcp_planner_size / mcp_planner_init would accept this
 * configuration for this domain; otherwise the MCP_ERR_* code and, in
 * `why`, the reason, starting with the config field's name ("max_nodes 1:
 * a tree needs at least 6 ..."), so a program can name its own flag. */
int mcp_planner_check(const mcp_planner_cfg *cfg, const mcp_domain *dom, char *why,
                      size_t why_len);

/* Lay the planner into `buf` (aligned to max_align_t, `size` bytes).
 * Returns NULL on a bad config or a too-small buffer; `err`, if given,
 * receives the MCP_ERR_* code. The domain must outlive the planner. With
 * cfg->threads > 1 this starts threads - 1 worker threads (the domain
 * must provide their contexts, see mcp_domain.worker_ctx; MCP_ERR_CONFIG
 * otherwise): call mcp_planner_stop before freeing or reusing `buf`, and
 * never move the buffer. */
mcp_planner *mcp_planner_init(const mcp_planner_cfg *cfg,
                              const mcp_domain *dom, void *buf, size_t size,
                              int *err);

/* Stop the planner for good: stop and join its worker threads (nothing
 * to do with one thread). It frees nothing: the buffer is the caller's,
 * to free or reuse afterwards. NULL is ignored. */
void mcp_planner_stop(mcp_planner *p);

/* Forget everything carried between cycles (plan seed, tree); re-seed the
 * RNG from the config. Call at the start of each episode. */
void mcp_planner_reset(mcp_planner *p);

/* One decision cycle. `state` is the robot's state now, at a cycle
 * boundary, and `executing` the action it runs for the coming cycle. The
 * planner predicts the state at the next boundary (this costs one cycle of
 * the budget) and chooses the action to run from there, written to
 * `*action`. `clock` may be NULL (no deadline). Returns MCP_OK or an
 * MCP_ERR_* code (a bad state or action: nothing is changed then).
 * `stats` may be NULL.
 *
 * Rules every planner keeps:
 * - Batches: rollouts are chosen `batch` at a time, with the planner's RNG,
 *   from the tree as it stood after the previous batch (MCDS: discrepancies
 *   marked taken as they are picked; UCT: UCB1 selections counting the
 *   batch's earlier selections as virtual visits), then simulated on the
 *   threads and integrated in batch order. The same seed and batch give
 *   the same plans and stats for any thread count (no deadline).
 * - Budget: the simulated seconds of the prediction and all rollouts never
 *   exceed cfg->budget. Each rollout reserves its worst case (every
 *   segment to the horizon) before its batch runs, as far as the budget
 *   and pool allow, and gets back what it did not use (a fall). A segment
 *   is simulated whole or not at all. A rollout that could not reserve
 *   all it needs continues in the next batch when the returns of its own
 *   batch pay for more; otherwise the cycle ends (MCP_END_BUDGET or
 *   MCP_END_POOL_FULL) with it cut short. The horizon is
 *   floor(horizon / cycle) whole segments.
 * - Pool: the next cycle starts from an empty pool.
 * - Deadline: the clock is read at the start, before every segment after
 *   the prediction (on the worker threads when there are several: the
 *   clock must then be thread-safe) and at the end; no segment starts once
 *   deadline seconds have passed (MCP_END_DEADLINE), and the rollouts
 *   running then are cut short.
 * - Cut plans: complete plans (to the horizon or a terminal state) rank
 *   first. A cut plan, scored as non-terminal over the time it covers, is
 *   chosen only when no complete plan survives the horizon and it covers
 *   at least as much time as the best complete plan lived before falling
 *   (or no complete plan exists): among cut plans the longest wins, then
 *   the best reward. best_cut says so.
 * - `rollouts` counts complete (scored) rollouts. If no plan at all was
 *   simulated (a terminal prediction, a budget of one cycle) the action
 *   is MCDS's next seed action if it has one, else `executing` (the
 *   rollout policy), and best_len is 0.
 * - UCT returns the root action with the best mean plan reward; its stats
 *   report that mean and the plan of best-mean children below it. MCDS
 *   returns the first action of its best plan and keeps the rest as the
 *   next cycle's seed, used only if the next `executing` is that action.
 * - A simulator error inside a rollout counts as a fall in that segment;
 *   on the prediction it is returned as the error. */
int mcp_planner_plan(mcp_planner *p, const void *state, int executing,
                     const mcp_clock *clock, int *action,
                     mcp_cycle_stats *stats);

const mcp_planner_cfg *mcp_planner_cfg_of(const mcp_planner *p);

/* For monitoring (the predicted path people see): the states along `plan`
 * (`len` actions: the last cycle's stats.best_plan) as that cycle's search
 * holds them. states[0] is the predicted state at the next boundary (the
 * tree's root), states[k] the state at the end of plan[k - 1]. Nothing is
 * simulated, allocated or changed; the pointers stay valid until the next
 * mcp_planner_plan or mcp_planner_reset. Returns how many were written, at
 * most `max`: fewer than len + 1 where the tree does not hold the plan,
 * and 0 for the blind planner (it keeps no tree) or before any cycle. */
int mcp_planner_plan_states(const mcp_planner *p, const int *plan, int len,
                            const void **states, int max);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_PLANNER_H */
