/* The world as an LCM node (mcplan-sim's body).
 *
 * Each cycle c: publish state(c) (the state at the boundary and the action
 * that runs during c), advance the world one cycle with mcp_world_cycle
 * (the call the in-process episode makes, so the same seeds give the same
 * run), and take action(c + 1) if it arrived in time; otherwise the last
 * action runs again and a miss is counted. In real time the boundaries are
 * paced by CLOCK_MONOTONIC; in lockstep the node waits for each action
 * (resending the state now and then, for a planner that starts late) and
 * for the planner's status, so a lockstep run repeats mcplan-run's exactly.
 * The terrain is published at the start and then periodically.
 */
#ifndef MCPLAN_LCM_SNODE_H
#define MCPLAN_LCM_SNODE_H

#include <signal.h>
#include <stdio.h>

#include <lcm/lcm.h>

#include "lcm/cli.h"
#include "lcm/msg.h"
#include "mcplan/opts.h"

typedef struct mlcm_snode_cfg {
  mlcm_cli lcm;            /* LCM URL and channel names (mlcm_cli_default) */
  int lockstep;
  double lockstep_timeout; /* s to wait for an action before a miss (10) */
  double resend;           /* lockstep: s between repeats of a state (1) */
  double terrain_period;   /* s between terrain messages (2) */
  double status_wait;      /* lockstep: s to wait for the status (0.2) */
  double sample_dt;        /* on_sample period within a cycle (0 = none) */
  mcp_sample_cb on_sample;
  void *user;
  FILE *trace;             /* one CSV row per cycle, as mcplan-run's */
  int verbose;             /* a line per cycle through `log` */
  mlcm_log_fn log;         /* notes and cycle lines (NULL: none) */
  void *log_user;
  mcp_opts opts;           /* world and episode flags */
  /* As a robot: publish only what a robot can report (the portable state,
   * no snapshot; the terrain's lists labelled "measured", no generator or
   * seed), with N(0, terrain_error) m of error on every platform edge and
   * height and box centre (drawn once a run, from --seed), while the world
   * walks on the true terrain. */
  int robot;
  double terrain_error;    /* m (0) */
} mlcm_snode_cfg;

void mlcm_snode_cfg_default(mlcm_snode_cfg *cfg);

typedef struct mlcm_sresult {
  mcp_episode_result ep;   /* as mcp_episode_run fills it */
  long long run_id;
  int actions, duplicates, misses, statuses, overruns;
  int rejected[MLCM_REJ__COUNT];
  /* The planner's own account, from its last status (have_status). */
  int have_status;
  int planner_kind;
  double horizon, budget, cp;
  unsigned long long planner_seed;
  int p_planned, p_deadline_misses, p_resent;
  int p_rejected[MLCM_REJ__COUNT];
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

/* One run: until a fall, the duration, or *stop becomes nonzero (then the
 * result covers the cycles done). Returns MCP_OK or an MCP_ERR_* code. */
int mlcm_snode_run(mlcm_snode *n, volatile sig_atomic_t *stop,
                   mlcm_sresult *res);

#endif
