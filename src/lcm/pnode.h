/* The planner as an LCM node (mcplan-planner's body).
 *
 * It keeps its own model of the world, built with mcp_world_create from the
 * same flags as the world's, and checks every state against it through the
 * terrain fingerprint the state carries. When the world announces another
 * terrain (the terrain message: domain, generator, seed, platforms), the
 * node rebuilds its model from that description and plans again once the
 * rebuilt platforms match the announced ones.
 *
 * The protocol, per cycle c of a run (run ids are drawn by the world):
 * state(c) in (the state at the start of c and the action executing during
 * c); action(c + 1) out, before the next boundary minus a margin; then
 * status(c). A repeated state(c) is answered again from the cache (no
 * second search, so lockstep runs stay deterministic); a state from another
 * run resets the planner (the world restarted); states from the past are
 * rejected, unless three of consecutive cycles come in a row (then the
 * world is followed).
 *
 * All memory is allocated at create (and again only when the model is
 * rebuilt for a new terrain): decode targets, encode buffers, the planner.
 */
#ifndef MCPLAN_LCM_PNODE_H
#define MCPLAN_LCM_PNODE_H

#include <lcm/lcm.h>

#include "lcm/cli.h"
#include "lcm/msg.h"
#include "mcplan/opts.h"

typedef struct mlcm_pnode_cfg {
  mlcm_cli lcm;       /* LCM URL and channel names (mlcm_cli_default) */
  double margin;      /* s before the next boundary the action must be out */
  int no_deadline;    /* search the whole budget (deterministic tests) */
  int follow_terrain; /* rebuild the model from terrain messages (1) */
  int portable_only;  /* plan from the portable state even when a state
                         carries this build's exact snapshot */
  int verbose;        /* a line per cycle through `log` */
  mlcm_log_fn log;    /* notes and cycle lines (NULL: none) */
  void *log_user;
  mcp_opts opts;      /* world, planner and seed flags */
} mlcm_pnode_cfg;

void mlcm_pnode_cfg_default(mlcm_pnode_cfg *cfg);

typedef struct mlcm_pnode mlcm_pnode;

/* Build the model and the planner and subscribe on `lcm` (which must
 * outlive the node). NULL with a reason on failure. */
mlcm_pnode *mlcm_pnode_create(const mlcm_pnode_cfg *cfg, lcm_t *lcm,
                              char *why, size_t why_len);
void mlcm_pnode_free(mlcm_pnode *n);

/* Wait up to `timeout` s for messages, handle all that are queued, and
 * plan and answer if a new state came. Returns 1 if it planned, 0 if not,
 * -1 on an LCM error. */
int mlcm_pnode_step(mlcm_pnode *n, double timeout);

/* Counters so far. */
const mlcm_pcounts *mlcm_pnode_counts(const mlcm_pnode *n);
/* The domain of the current model. */
const mcp_domain *mlcm_pnode_domain(const mlcm_pnode *n);
/* The planner configuration in use (deadline resolved). */
const mcp_planner_cfg *mlcm_pnode_planner_cfg(const mlcm_pnode *n);

#endif
