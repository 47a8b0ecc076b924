/* Runtime: worlds and episodes.
 *
 * A world is a domain instance built by name from command-line style
 * options (domain, terrain kind, terrain seed). An episode advances a world
 * cycle by cycle while a planner chooses the next action, optionally adding
 * the paper's velocity noise to the world (never to the planner's model),
 * and summarizes the run. The programs (mcplan-run, mcplan-sim,
 * mcplan-experiment) are thin layers over these calls.
 */
#ifndef MCPLAN_RUNTIME_H
#define MCPLAN_RUNTIME_H

#include <stdint.h>
#include <stdio.h>

#include "mcplan/domain.h"
#include "mcplan/planner.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What builds a world. */
typedef struct mcp_world_cfg {
  const char *domain;   /* "biped2d" or "cassie" */
  const char *terrain;  /* biped2d: flat|steps|gaps; cassie: flat|course;
                           NULL = the domain's default (gaps, course) */
  uint64_t terrain_seed;
  const char *model;    /* cassie: MJCF path; NULL = looked up (see README) */
} mcp_world_cfg;

/* An opaque world: the domain plus whatever owns its memory. */
typedef struct mcp_world mcp_world;

/* Build a world (allocates, once). On failure returns NULL and writes a
 * one-line reason into `why` (if given). */
mcp_world *mcp_world_create(const mcp_world_cfg *cfg, char *why, size_t why_len);
void mcp_world_destroy(mcp_world *w);
/* The domain, for planners and episodes. */
const mcp_domain *mcp_world_domain(const mcp_world *w);
/* The standard start state into `state` (domain state_size bytes). */
void mcp_world_start(const mcp_world *w, void *state);
/* Draw the terrain as SVG elements into `f` (for pictures). The transform
 * maps world metres to SVG units: u = (x - x0) * scale, v = (ztop - z) * scale. */
void mcp_world_svg_terrain(const mcp_world *w, FILE *f, double x0, double x1,
                           double ztop, double scale);
/* Ground height under x (for pictures and summaries); NAN over a gap. */
double mcp_world_ground(const mcp_world *w, double x);
/* The terrain kind's name the world was built with (the domain's default,
 * "gaps" or "course", when the config left it NULL). */
const char *mcp_world_terrain(const mcp_world *w);
/* Make the domain ready for a planner with `threads` rollout threads
 * (mcp_planner_cfg.threads): a context for every extra thread where the
 * domain needs one (Cassie: its own mjData), allocated here, once. Call
 * before mcp_world_domain's domain is given to a planner. Returns MCP_OK
 * or MCP_ERR_CONFIG (threads out of range) / MCP_ERR_SIZE (memory). */
int mcp_world_threads(mcp_world *w, int threads);
/* Names of the domains compiled in, NULL-terminated. */
const char *const *mcp_world_domains(void);

/* Called every sample_dt of world time (paths for pictures). */
typedef void (*mcp_sample_cb)(void *user, const mcp_obs *obs);

/* Advance the world by one decision cycle under `action`: first the paper's
 * velocity noise (sigma `noise`, drawn from `rng`; none if noise is 0),
 * then the domain's advance, in sample_dt chunks calling on_sample when
 * given (chunking changes no result). Adds to `acc`. Every program that
 * steps a world (episodes, mcplan-sim) goes through here, so the same seeds
 * give the same run in process and over LCM. Returns MCP_OK or MCP_ERR_*. */
int mcp_world_cycle(mcp_world *w, void *state, int action, double noise,
                    mcp_rng *rng, mcp_features *acc, double sample_dt,
                    mcp_sample_cb on_sample, void *user);

typedef struct mcp_episode_cfg {
  double duration;     /* s (30) */
  double noise;        /* sigma of velocity noise per simulator call (0) */
  uint64_t noise_seed;
  int first_action;    /* what runs during cycle 0; -1 = domain default */
  double sample_dt;    /* observation callback period within a cycle, s
                          (0 = once per cycle) */
} mcp_episode_cfg;

void mcp_episode_cfg_default(mcp_episode_cfg *cfg);

/* Called once per cycle, after the planner chose and before the world
 * runs: the state at the cycle's start, the action now running and the
 * planner's stats (NULL for cycle 0's fixed action). */
typedef void (*mcp_cycle_cb)(void *user, int cycle, const mcp_obs *obs,
                             int action, const mcp_cycle_stats *stats);
typedef struct mcp_episode_result {
  int success;            /* upright for the whole duration */
  double fell_at;         /* s, or a negative number if it did not fall */
  double duration;        /* s simulated */
  double distance;        /* m along the goal direction */
  double rms_velocity_error; /* m/s over the time alive */
  int cycles;
  double sim_seconds_per_cycle_mean, sim_seconds_per_cycle_max;
  double rollouts_per_cycle_mean;
  double wall_ms_per_cycle_mean, wall_ms_per_cycle_p99, wall_ms_per_cycle_max;
  int pool_high_water;
  int end_counts[MCP_END__COUNT];
} mcp_episode_result;

/* Run one episode of `world` with planner `p` (already initialized over a
 * model of the same domain; it is reset here). `state` is caller-owned
 * scratch of state_size bytes; it ends holding the final state. Callbacks
 * may be NULL. Returns MCP_OK or an MCP_ERR_* code. */
int mcp_episode_run(const mcp_episode_cfg *cfg, mcp_world *world,
                    mcp_planner *p, void *state, mcp_cycle_cb on_cycle,
                    mcp_sample_cb on_sample, void *user,
                    mcp_episode_result *res);

/* The result as JSON members ("success": true, ...), without braces, so a
 * program can add its own members to the same object. */
void mcp_episode_result_json(FILE *f, const mcp_episode_result *res);

/* Most cycles whose wall times an episode keeps for the p99 figure; a
 * longer episode reports the p99 of its first MCP_EPISODE_MAX_TIMED. */
#define MCP_EPISODE_MAX_TIMED 8192

/* The monotonic wall clock (CLOCK_MONOTONIC), as an mcp_clock. */
mcp_clock mcp_clock_monotonic(void);
double mcp_clock_monotonic_now(void *unused);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_RUNTIME_H */
