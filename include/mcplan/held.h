/* Held-action survival: a diagnosis of the planning problem (issue 23).
 *
 * At each decision cycle, from the state the planner plans from (its
 * root: the cycle's state advanced by the running action to the next
 * boundary, on the planner's own model and map, exactly as the planner
 * predicts it), each of the domain's actions is held for the planner's
 * horizon and it is recorded which of them reach the horizon without a
 * terminal state (a fall, or an obstacle touched). A cycle where no held
 * action survives is one where only plans that switch can: the paper's
 * argument for MCDS over UCT, which explores switching plans poorly.
 *
 * It runs on the planner's domain context after the planner has chosen
 * (never during a search), outside the planning budget, and touches
 * neither the planner nor its random numbers: an episode is bit-identical
 * with and without it (tests/test_held.c). Everything is allocated at
 * open; a cycle allocates nothing. */
#ifndef MCPLAN_HELD_H
#define MCPLAN_HELD_H

#include <stdio.h>

#include "mcplan/domain.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mcp_held mcp_held;

typedef struct mcp_held_stats {
  int n_actions;
  int depth;                     /* cycles each action is held (the planner's depth) */
  double horizon;                /* s: depth * cycle */
  int cycles;                    /* cycles measured */
  int none;                      /* of those, cycles where no held action survived */
  int one;                       /* ... where exactly one did */
  int root_terminal;             /* ... where the root itself was terminal (in none) */
  int errors;                    /* cycles the domain refused a simulation (not
                         counted in cycles) */
  int hist[MCP_MAX_ACTIONS + 1]; /* cycles with k survivors, k = 0..n */
  int survived[MCP_MAX_ACTIONS]; /* cycles action a held survived */
  int fell[MCP_MAX_ACTIONS];     /* cycles action a held ended in a fall */
  int touched[MCP_MAX_ACTIONS];  /* ... touching an obstacle upright */
  double sim_seconds;            /* simulated by the diagnosis */
} mcp_held_stats;

/* A diagnosis for planner domain `dom` (the domain the planner was
 * initialized on, with its context) and a planner horizon of `horizon` s
 * (held for floor(horizon / cycle) cycles, as the planner counts it).
 * Allocates, once; NULL with a reason in why. */
mcp_held *mcp_held_open(const mcp_domain *dom, double horizon, char *why, size_t why_len);
void mcp_held_free(mcp_held *h);
/* A per-cycle trace (CSV) into `f` from now on (its header written here;
 * NULL: none): cycle, the root's time and pelvis x, y, yaw, the running
 * action, the one the planner chose (-1: unknown), the survivors as a
 * bitmask (bit a: action a survived) and their count, then each action's
 * time alive in s (the horizon when it survived). */
void mcp_held_trace(mcp_held *h, FILE *f);
/* One cycle: `state` is the state at the cycle's start as the planner was
 * given it, `running` the action running during the cycle, `chosen` the
 * planner's choice for the next (for the trace). The survivors' bitmask
 * into *mask (if given). Returns MCP_OK or the domain's MCP_ERR_* (then
 * counted in errors, nothing else). */
int mcp_held_measure(mcp_held *h, int cycle, const void *state, int running, int chosen,
                     unsigned *mask);
/* The root the last measure planned from (the state predicted at the next
 * boundary; state_size bytes), or NULL before the first. */
const void *mcp_held_root(const mcp_held *h);
void mcp_held_stats_get(const mcp_held *h, mcp_held_stats *out);
/* The episode hook (mcp_episode_cfg.on_plan): user is the mcp_held. */
void mcp_held_on_plan(void *user, int cycle, const void *state, int running, int chosen);
/* The statistics as JSON members ("held_cycles": ..., no braces), the
 * actions named from `dom`. */
void mcp_held_json(FILE *f, const mcp_held_stats *s, const mcp_domain *dom);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_HELD_H */
