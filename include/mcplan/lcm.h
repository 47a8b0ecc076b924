/* The LCM nodes (libmcplan-lcm): the world (mcplan-sim's body) and the
 * planner (mcplan-planner's body) as nodes on an lcm_t, the flags both
 * programs take, the counts they report, and the messages of a recorded
 * run as plain structs. A program that runs a world or a planner over
 * LCM, or reads what they sent, needs this header, <lcm/lcm.h> and the public
 * mcplan headers only; the messages themselves (lcm_types/, decoded and
 * checked in the library) stay inside it. docs/lcm.md describes the
 * protocol, docs/faults.md the planner identity and the injected faults.
 *
 * Memory: each node allocates at create (and the planner again only when
 * it rebuilds its model for a new terrain); nothing while it runs.
 */
#ifndef MCPLAN_LCM_H
#define MCPLAN_LCM_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <lcm/lcm.h>

#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default channel names. */
#define MLCM_CH_STATE "MCPLAN_STATE"
#define MLCM_CH_ACTION "MCPLAN_ACTION"
#define MLCM_CH_STATUS "MCPLAN_STATUS"
#define MLCM_CH_TERRAIN "MCPLAN_TERRAIN"
#define MLCM_CH_PLAN "MCPLAN_PLAN"

/* Why a message was dropped. Every check returns MLCM_ACCEPT (0) or one of
 * these, negative like every error in mcplan; counters (and the status
 * message's rejected[]) are indexed by MLCM_REJ_SLOT(reason), 0 to
 * MLCM_REJ__COUNT - 1, in the wire's order (planner_status_t REJ_*). */
typedef enum mlcm_rej {
  MLCM_REJ_DECODE = -1, /* type (fingerprint), length */
  MLCM_REJ_DOMAIN = -2, /* domain, layout, terrain, run */
  MLCM_REJ_VALUE = -3,  /* NaN, inf, range */
  MLCM_REJ_ACTION = -4, /* index, params */
  MLCM_REJ_CYCLE = -5   /* past or future */
} mlcm_rej;
#define MLCM_REJ__COUNT 5
#define MLCM_REJ_SLOT(reason) (-1 - (int)(reason))
#define MLCM_REJ_OF_SLOT(slot) ((mlcm_rej)(-1 - (slot)))
/* Result of a check: accepted, or one of mlcm_rej. */
#define MLCM_ACCEPT 0
/* The reason's name ("decode", ...; "unknown" for anything else). */
const char *mlcm_rej_name(int reason);

/* Faults injected on receive (docs/faults.md), counted by kind in the
 * wire's order (planner_status_t FAULT_*). */
typedef enum mlcm_fault_kind {
  MLCM_FAULT_DROP,     /* dropped */
  MLCM_FAULT_DELAY,    /* delivered late */
  MLCM_FAULT_DUP,      /* delivered twice */
  MLCM_FAULT_REORDER,  /* held back behind the next message */
  MLCM_FAULT_OVERFLOW, /* dropped: the delay queue was full */
  MLCM_FAULT__COUNT
} mlcm_fault_kind;
/* "dropped", "delayed", "duplicated", "reordered", "overflow". */
const char *mlcm_fault_name(int kind);

/* --fault-drop P, --fault-delay-ms D, --fault-dup P, --fault-reorder P,
 * --fault-seed N; all off (0) by default. */
typedef struct mlcm_fault_cfg {
  double drop, dup, reorder; /* probabilities per message, [0, 1] */
  double delay;              /* s added to every message, [0, 10] */
  uint64_t seed;             /* (1) */
} mlcm_fault_cfg;
/* Whether any fault is on. */
int mlcm_fault_on(const mlcm_fault_cfg *c);

/* A node's lines for its program to show: notes (a run followed, a
 * terrain rebuilt, another planner heard) and, with verbose, one line a
 * cycle (cycle_line 1). The nodes print nothing themselves. */
typedef void (*mlcm_log_fn)(void *user, int cycle_line, const char *text);
/* The programs' log: to stderr, a cycle line as it is and a note after
 * the program's name (`user`: a const char *). */
void mlcm_log_stderr(void *user, int cycle_line, const char *text);

/* Flags both LCM programs take: the LCM URL, the channel names and the
 * injected faults. */
typedef struct mlcm_cli {
  const char *url; /* NULL: LCM's default (LCM_DEFAULT_URL or udpm) */
  const char *ch_state, *ch_action, *ch_status, *ch_terrain;
  const char *ch_plan; /* the planner's intention, for people */
  mlcm_fault_cfg fault;
} mlcm_cli;

void mlcm_cli_default(mlcm_cli *c);
/* As mcp_opts_parse_one: 1 consumed, 0 not ours, MCP_ERR_ARG bad (message
 * in err). */
int mlcm_cli_parse_one(mlcm_cli *c, int argc, char **argv, int *i, char *err,
                       size_t err_len);
/* The --help lines of those flags. */
const char *mlcm_cli_usage(void);
/* A program's own flags, tried after the shared ones; as
 * mlcm_cli_parse_one. */
typedef int (*mlcm_cli_flag_fn)(void *user, int argc, char **argv, int *i,
                                char *err, size_t err_len);
/* The flag loop of both LCM programs: the world/planner flags
 * (mcp_opts_parse_one), then the LCM ones, then `own` (may be NULL).
 * Returns 0, or MCP_ERR_ARG with the bad flag named in `err`. */
int mlcm_cli_parse(mcp_opts *opts, mlcm_cli *c, mlcm_cli_flag_fn own,
                   void *user, int argc, char **argv, char *err,
                   size_t err_len);
/* Open LCM at c->url; on failure NULL, with the reason and the usual cure
 * (a multicast route) in `why`. */
lcm_t *mlcm_cli_open(const mlcm_cli *c, char *why, size_t why_len);
/* A random id for a planner (> 0), from the clocks and the pid. */
int64_t mlcm_draw_id(void);
/* The programs' stop flag: set by SIGINT and SIGTERM from this call on. */
volatile sig_atomic_t *mlcm_cli_stop_on_signals(void);
/* --mlock: every page resident (mlockall), or a warning on stderr naming
 * the program that it runs with pageable memory. */
void mlcm_cli_lock_memory(const char *program);

/* ---- The world node ------------------------------------------------
 * Each cycle c: publish state(c) (the state at the boundary and the
 * action that runs during c), advance the world one cycle with
 * mcp_world_cycle (the call the in-process episode makes, so the same
 * seeds give the same run), and take action(c + 1) if it arrived in time;
 * otherwise the last action runs again and a miss is counted. In real time
 * the boundaries are paced by CLOCK_MONOTONIC; in lockstep the node waits
 * for each action (resending the state now and then, for a planner that
 * starts late) and for the planner's status, so a lockstep run repeats
 * mcplan-run's exactly. The terrain is published at the start and then
 * periodically.
 *
 * One planner at a time: the world follows the planner named by
 * follow_planner, or else the first whose valid action for the current
 * cycle it hears; actions and statuses of every other planner id are
 * ignored and counted (planners_seen, actions_ignored_other_planner), with
 * one note. A followed planner (not a named one) that has answered no
 * cycle for switch_after cycles in a row is let go at the next cycle
 * boundary, and the first planner to answer a later cycle is followed
 * from then on: every cycle's action and status come from one planner. */
typedef struct mlcm_snode_cfg {
  mlcm_cli lcm; /* LCM URL, channel names, faults */
  int lockstep;
  double lockstep_timeout; /* s to wait for an action before a miss (10) */
  double resend;           /* lockstep: s between repeats of a state (1) */
  double terrain_period;   /* s between terrain messages (2) */
  double status_wait;      /* lockstep: s to wait for the status (0.2) */
  double sample_dt;        /* on_sample period within a cycle (0 = none) */
  mcp_sample_cb on_sample;
  void *user;
  FILE *trace;     /* one CSV row per cycle, as mcplan-run's */
  int verbose;     /* a line per cycle through `log` */
  mlcm_log_fn log; /* notes and cycle lines (NULL: none) */
  void *log_user;
  mcp_opts opts; /* world and episode flags; the world side's
                              errors are opts.view.err (the shared flags,
                              meant as in mcplan-run): */
  /* As a robot: publish only what a robot can report (the portable state,
   * no snapshot; the terrain's lists labelled "measured", no generator or
   * seed), while the world walks on the true terrain and its true state.
   * What it publishes can be off as a robot's is (each from its own
   * stream of the run's error seed, numbered as the in-process view's):
   *   err.terrain (m): N(0, terrain) on every platform edge and height and
   *     box centre, box yaw N(0, terrain / 0.5 m) rad (Cassie's floor stays
   *     exact), drawn once a run; with err.terrain_fresh drawn anew before
   *     every state (a map re-measured: a terrain message each cycle);
   *   err.state_pos (m, rad), err.state_vel (m/s, rad/s): N(0, S) on each
   *     floating-base coordinate of the published state, fresh every
   *     cycle, the joint encoders exact (mcp_world_estimate);
   * and, with or without robot, err.model: the world's parameters scaled
   * once at create by factors from U[1-F, 1+F] (mcp_world_perturb; the
   * planner keeps the nominal ones; every run of the node walks that
   * world). Refused at create with the flag named: out of range, a
   * terrain or state error without robot, a state error on a kind with no
   * estimator model. */
  int robot;
  /* --no-contact-flags: the states carry no contact flags (n_contacts 0:
   * a robot without contact sensing; the planner takes the feet its legs
   * load); by default they carry the world's contacts (the truth's, also
   * under a state error). */
  int no_contact_flags;
  double terrain_error;   /* m (0: err.terrain); nonzero overrides it */
  int64_t follow_planner; /* --follow-planner ID: only this planner (0:
                              the first heard) */
  int switch_after;       /* --planner-switch-cycles K: silent cycles
                              before another planner may take over (3;
                              0 never) */
  int on_miss_plan;       /* --on-miss plan: when no action came, run the
                              next step of the followed planner's last
                              plan (its status's best_plan), as long as the
                              world has been following that plan; 0 (hold):
                              the last action again */
} mlcm_snode_cfg;

void mlcm_snode_cfg_default(mlcm_snode_cfg *cfg);
/* The configuration's own checks (the errors' ranges, a terrain or state
 * error without robot), as mlcm_snode_create makes them, before anything
 * is opened: MCP_OK or MCP_ERR_ARG with the flag named in `why`. */
int mlcm_snode_cfg_check(const mlcm_snode_cfg *cfg, char *why, size_t why_len);

/* Distinct planner ids a world tells apart (planners_seen stops there). */
#define MLCM_MAX_PLANNERS 16

typedef struct mlcm_sresult {
  mcp_episode_result ep; /* as mcp_episode_run fills it */
  long long run_id;
  int actions, duplicates, misses, statuses, overruns;
  int misses_plan_steps; /* of the misses, how many ran a plan's step */
  int rejected[MLCM_REJ__COUNT];
  /* Planners: the one followed at the end (0 none), how many distinct ids
   * sent a valid action or status, what was ignored from the others, and
   * how often the world changed planners. */
  long long followed_planner;
  int planners_seen, actions_ignored_other_planner,
      statuses_ignored_other_planner, planner_switches;
  long long planner_ids[MLCM_MAX_PLANNERS]; /* the first planners_seen */
  int faults[MLCM_FAULT__COUNT];            /* injected on the world's receive */
  /* The world side's errors: measured maps published (1 a run, or 1 + one
   * a cycle when re-measured), states published with an estimation error,
   * and estimates the world's own model refused (not published: misses). */
  int terrain_maps, estimates, estimates_refused;
  /* The planner's own account, from its last status (have_status). */
  int have_status;
  int planner_kind;
  double horizon, budget, cp;
  unsigned long long planner_seed;
  int p_planned, p_deadline_misses, p_resent, p_other_planners;
  int p_rejected[MLCM_REJ__COUNT];
  int p_faults[MLCM_FAULT__COUNT];
} mlcm_sresult;

typedef struct mlcm_snode mlcm_snode;

/* Build the world and subscribe on `lcm` (which must outlive the node).
 * NULL with a reason on failure. */
mlcm_snode *mlcm_snode_create(const mlcm_snode_cfg *cfg, lcm_t *lcm,
                              char *why, size_t why_len);
void mlcm_snode_free(mlcm_snode *n);
const mcp_world *mlcm_snode_world(const mlcm_snode *n);
/* The resolved flags (first action, seeds). */
const mcp_opts *mlcm_snode_opts(const mlcm_snode *n);
/* The world side's errors in force (opts.view.err, cfg.terrain_error). */
const mcp_error_cfg *mlcm_snode_errors(const mlcm_snode *n);
/* One run: until a fall, the duration, or *stop becomes nonzero (then the
 * result covers the cycles done). Returns MCP_OK or an MCP_ERR_* code. */
int mlcm_snode_run(mlcm_snode *n, volatile sig_atomic_t *stop,
                   mlcm_sresult *res);

/* ---- The planner node ----------------------------------------------
 * Per cycle c of a run (run ids are drawn by the world): state(c) in;
 * action(c + 1) out, before the next boundary minus a margin; then
 * status(c) and plan(c). A repeated state(c) is answered again from the
 * cache (no second search); a state from another run resets the planner
 * (the world restarted); states from the past are rejected, unless three
 * of consecutive cycles come in a row (then the world is followed). Of
 * several states queued (a planner that was stopped), only the newest is
 * planned from, and its deadline counts from the state's publication
 * (its utime stamp, when plausible). Every message it sends carries its
 * planner id; a status
 * of another id on its status channel is counted and noted once. */
typedef struct mlcm_pnode_cfg {
  mlcm_cli lcm;       /* LCM URL, channel names, faults */
  double margin;      /* s before the next boundary the action must be out */
  int no_deadline;    /* search the whole budget (deterministic tests) */
  int follow_terrain; /* rebuild the model from terrain messages (1) */
  int portable_only;  /* plan from the portable state even when a state
                         carries this build's exact snapshot */
  int verbose;        /* a line per cycle through `log` */
  mlcm_log_fn log;    /* notes and cycle lines (NULL: none) */
  void *log_user;
  mcp_opts opts;      /* world, planner and seed flags */
  int64_t planner_id; /* --planner-id N (> 0; 0: mlcm_draw_id at create) */
  int ignore_stamps;  /* --ignore-stamps: the deadline counts from a
                         state's arrival, not from its publication stamp
                         (utime, used when 0 to a cycle old) */
} mlcm_pnode_cfg;

void mlcm_pnode_cfg_default(mlcm_pnode_cfg *cfg);

/* Planner-side counters carried in every status message. */
typedef struct mlcm_pcounts {
  int planned, deadline_misses, resent;
  int rejected[MLCM_REJ__COUNT];
  int other_planners;            /* statuses of other planner ids heard */
  int faults[MLCM_FAULT__COUNT]; /* injected on its receive */
  double wall_sum, wall_max;     /* s, arrival to publication (not sent) */
  int from_portable;             /* states taken from their portable part, not
                                the snapshot (not sent) */
  int terrains_in_place;         /* terrain messages taken into the model in
                                place (no rebuild, no allocation; not sent) */
  int terrains_rebuilt;          /* ... that needed a new model (not sent) */
  /* The robot-side estimator (mcplan/estimate.h; not sent): cycles, the
   * estimates the model refused, base and velocity corrections from the
   * feet, Kalman updates (and reports its gate took as they are), map
   * corrections (heights, edges, feet fused into the map), identification updates; the cycles
   * the robot's contact flags (robot_state_t version 3) gave the feet it
   * feels (the others: the feet its legs load). */
  int est_cycles, est_refused, est_base_fixes, est_velocity_fixes, est_kalman_updates,
      est_kalman_gated, est_map_fixes, est_id_updates, est_contact_states;
} mlcm_pcounts;

typedef struct mlcm_pnode mlcm_pnode;

/* Build the model and the planner and subscribe on `lcm` (which must
 * outlive the node). NULL with a reason on failure. */
mlcm_pnode *mlcm_pnode_create(const mlcm_pnode_cfg *cfg, lcm_t *lcm,
                              char *why, size_t why_len);
void mlcm_pnode_free(mlcm_pnode *n);
/* Wait up to `timeout` s for messages, handle all that are queued, and
 * plan and answer if a new state came. Returns 1 if it planned, 0 if not,
 * MCP_ERR_IO on an LCM error. */
int mlcm_pnode_step(mlcm_pnode *n, double timeout);
/* Counters so far. */
const mlcm_pcounts *mlcm_pnode_counts(const mlcm_pnode *n);
/* The domain of the current model. */
const mcp_domain *mlcm_pnode_domain(const mlcm_pnode *n);
/* The planner configuration in use (deadline resolved). */
const mcp_planner_cfg *mlcm_pnode_planner_cfg(const mlcm_pnode *n);
/* This node's planner id. */
int64_t mlcm_pnode_id(const mlcm_pnode *n);
/* What --preset expanded to ("" for none), and whether the robot-side
 * estimator runs (an estimator flag is on). */
const char *mlcm_pnode_preset_flags(const mlcm_pnode *n);
int mlcm_pnode_estimating(const mlcm_pnode *n);

/* ---- Recorded messages (an lcm-logger file; mcplan-log-svg) ----------
 * Each call decodes one message's bytes and checks it as the nodes do,
 * into a plain struct: MLCM_ACCEPT or the reason it was refused. */
#define MLCM_MAX_STATE_BYTES 8192 /* robot_state_t MAX_STATE_BYTES */
#define MLCM_MAX_PLAN 64          /* planner_plan_t MAX_PLAN */
#define MLCM_MAX_PLAN_POINTS 65   /* planner_plan_t MAX_POINTS */

typedef struct mlcm_rec_terrain {
  char domain[17], kind[17]; /* kind: the generator's label ("" none) */
  uint64_t seed;             /* the generator's seed (a label) */
  int64_t run_id, terrain_id;
  double cycle; /* the world's decision cycle, s */
} mlcm_rec_terrain;
/* A terrain message; the world it describes into *world (NULL when the
 * message is refused or the world cannot be made, the reason in `why`):
 * from its generator and seed when they give the same lists back exactly,
 * else from the lists themselves (a terrain file, a robot's measured
 * terrain). `model` is the Cassie MJCF (NULL: found as usual). */
int mlcm_rec_terrain_read(const void *buf, int len, const char *model,
                          mlcm_rec_terrain *out, mcp_world **world, char *why,
                          size_t why_len);

typedef struct mlcm_rec_state {
  int64_t run_id;
  int cycle, executing;
} mlcm_rec_state;
/* A state message of world `w` on terrain `terrain_id`; the state itself
 * into `scratch` (the domain's state_size bytes, 64-aligned). */
int mlcm_rec_state_read(const void *buf, int len, const mcp_world *w,
                        int64_t terrain_id, void *scratch, mlcm_rec_state *out);

typedef struct mlcm_rec_plan {
  int64_t run_id, planner_id;
  int cycle, executing, n_points, falls;
  double t[MLCM_MAX_PLAN_POINTS];
  short plan[MLCM_MAX_PLAN];
  double pt[MLCM_MAX_PLAN_POINTS][3]; /* x, y, z */
} mlcm_rec_plan;
/* A plan message for domain `d` (may be NULL: any). */
int mlcm_rec_plan_read(const void *buf, int len, const mcp_domain *d, mlcm_rec_plan *out);

typedef struct mlcm_rec_status {
  int64_t run_id, planner_id;
  int cycle, planner, action, rollouts, end, deadline_met;
  double wall_seconds, deadline, sim_seconds;
} mlcm_rec_status;
/* A status message (decoded only: its cycle is not known to a reader). */
int mlcm_rec_status_read(const void *buf, int len, mlcm_rec_status *out);

#ifdef __cplusplus
}
#endif

#endif
