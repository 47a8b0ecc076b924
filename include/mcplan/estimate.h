/* The planner's estimator (src/runtime/estimate.c, prefix mcp_est_): what
 * the planner's computer does with what a robot tells it before it plans:
 * the reported state (a portable state), the terrain messages (measured
 * maps) and the action it sent. It fuses re-measured maps
 * (--map-fusion), corrects the map under the feet (--ground-fix), moves
 * the reported floating base so the stance feet rest on its map and
 * stand still (--contact-base, --leg-velocity), filters the base against
 * the model's prediction (--state-filter, --state-kalman), keeps plans
 * off the edges (--edge-margin) and identifies the world's physical
 * parameters online (--model-id), on the planner's own world.
 *
 * It never sees the world's errors. Its noise model is its own: the
 * --est-* flags, else the error flags (--state-error-*, --terrain-error,
 * --model-error) as given to the program that runs it: in process
 * (mcplan-run, mcplan-experiment: the view, which injects those errors)
 * the configured errors, as before; the daemon (mcplan-planner), which
 * injects nothing, takes them as what it is told of the world's errors.
 *
 * Allocates at open (and at a restart after an identification has run);
 * a cycle allocates nothing. */
#ifndef MCPLAN_ESTIMATE_H
#define MCPLAN_ESTIMATE_H

#include "mcplan/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

struct mcp_portable;
struct mtf_terrain;
typedef struct mcp_est mcp_est;

/* Whether `cfg` asks for any of the estimator's methods (a daemon with
 * none plans on the report as it is). */
int mcp_est_needed(const mcp_view_cfg *cfg);
/* Whether `cfg` asks for a method that reads the cycle's felt feet (the
 * robot's contact sensing: a caller with it passes it to mcp_est_report
 * and mcp_est_take for every such method alike). */
int mcp_est_uses_felt(const mcp_view_cfg *cfg);
/* The estimator of the planner's world `model` (the caller's; it must
 * outlive the estimator) with the options of `cfg` (its seed derives the
 * identification's stream), its map `map` (the first measurement: NULL,
 * the model's own) and, for a diagnosis in process only (--model-known),
 * the world's parameter factors `oracle` (n_oracle of them; NULL over
 * LCM). Does not change the model's map (mcp_est_restart does). NULL with
 * a reason naming the flag. */
mcp_est *mcp_est_open(mcp_world *model, const mcp_view_cfg *cfg, const struct mtf_terrain *map,
                      const double *oracle, int n_oracle, char *why, size_t why_len);
void mcp_est_free(mcp_est *e);
/* A new run: `map` (NULL: the current one) is the map, the fused sums
 * and what the feet measured are forgotten, and so is the state's
 * history (the filters, the identification's last state: its bank is
 * opened anew if it has weighed a cycle, which allocates). The model
 * takes the map (with margins) at the next mcp_est_commit. */
int mcp_est_restart(mcp_est *e, const struct mtf_terrain *map);
/* The state's history forgotten (a new run on the same map). */
int mcp_est_reset(mcp_est *e);
/* A re-measured map (a terrain message after the first): with
 * --map-fusion the mean of every one so far; platform heights the feet
 * measured stay. Taken by the model at the next mcp_est_commit. */
int mcp_est_map(mcp_est *e, const struct mtf_terrain *measured);
/* This cycle's report `port` (changed in place into the estimate) and
 * which feet the robot feels on the ground (`felt`, 2 flags; NULL: the
 * robot has no contact sensing, a foot its leg loads counts as felt):
 * the filter, the Kalman update, the contact constraints, the import
 * into the model, the ground fix. Returns 0, 1 when the model refused the
 * estimate (counted; the state stays last cycle's and the map is not
 * corrected), or an MCP_ERR_* code. */
int mcp_est_report(mcp_est *e, struct mcp_portable *port, const int *felt);
/* The same for a state of the model's own kind, copied as it is (no
 * state error: the filters have nothing to do). */
int mcp_est_take(mcp_est *e, const void *state, const int *felt);
/* The planner's map, to change in place before the commit (a diagnosis
 * in process: --exact-near); then mcp_est_map_changed. */
struct mtf_terrain *mcp_est_map_edit(mcp_est *e);
void mcp_est_map_changed(mcp_est *e);
/* The cycle's end, before the planner plans from mcp_est_state: the map
 * (with margins around the stance feet) into the model when it changed,
 * the identification's update (the model left on its estimate), and the
 * filters' prediction of the next cycle's state under `running`, the
 * action that runs from this state. MCP_OK or an MCP_ERR_* code. */
int mcp_est_commit(mcp_est *e, int running);
/* The planner's state of the cycle (the model's state_size bytes). */
const void *mcp_est_state(const mcp_est *e);
/* The map as the planner has it before margins (NULL if none), and
 * whether the feet have measured platform i's height (its value in *z). */
const struct mtf_terrain *mcp_est_seen(const mcp_est *e);
int mcp_est_known(const mcp_est *e, int i, double *z);
/* The margin (m) the planner's map gets this cycle: --edge-margin, over
 * sqrt(maps fused) with --margin-shrink. */
double mcp_est_margin(const mcp_est *e);
/* The identification: NULL without one; its estimate, a hypothesis drawn
 * by weight, the parameter count. */
const double *mcp_est_id_estimate(const mcp_est *e);
const double *mcp_est_id_draw(mcp_est *e);
int mcp_est_id_params(const mcp_est *e);
/* What it did (mcp_est_stats: runtime.h, a view's stats hold them). */
void mcp_est_stats_get(const mcp_est *e, mcp_est_stats *out);
/* --edge-margin's map: `in` with every edge that borders a gap moved m
 * inward (never past a stance foot of `so`, stance[f] set; so NULL: no
 * feet) and every box m larger on each side. */
void mcp_est_margin_map(const struct mtf_terrain *in, double m, const mcp_obs *so,
                        const int *stance, struct mtf_terrain *out);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_ESTIMATE_H */
