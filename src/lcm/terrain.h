/* The terrain as platforms, for the terrain message, pictures and the
 * fingerprint that ties every state to the terrain it was simulated on.
 *
 * Platforms are found from the world's ground profile (mcp_world_ground),
 * the one terrain query every world answers: scanned every MLCM_TERRAIN_DX
 * metres, with each edge then located by bisection, so any domain's
 * piecewise-level terrain is described without a domain-specific call.
 * Features narrower than the scan step can be missed.
 */
#ifndef MCPLAN_LCM_TERRAIN_H
#define MCPLAN_LCM_TERRAIN_H

#include <stdint.h>

#include "lcm/msg.h"
#include "mcplan/runtime.h"
#include "mcplan_terrain_t.h"

#define MLCM_TERRAIN_DX 0.02
#define MLCM_TERRAIN_X0 (-5.0)
#define MLCM_TERRAIN_X1 200.0

/* Level stretches of ground in [x0, x1] into the arrays (`max` each), in
 * order; returns how many (at most `max`: the rest is left out). */
int mlcm_terrain_scan(const mcp_world *w, double x0, double x1, double *px0,
                      double *px1, double *pz, int max);

/* Fingerprint of a terrain message: its domain, generator and seed (a 3-D
 * course differs from another by more than its ground profile) and its
 * platforms in 0.1 mm units (FNV-1a); never 0. */
int64_t mlcm_terrain_id(const mcplan_terrain_t *m);

/* The whole message for a world (utime and run id included); returns the
 * terrain id. */
int64_t mlcm_terrain_fill(mcplan_terrain_t *m, const mcp_world *w,
                          const char *kind, uint64_t seed, int64_t run_id);

/* Terrain: platforms must be finite, ordered, non-overlapping, with x0 <
 * x1, and the id must be the fingerprint of those platforms. */
int mlcm_terrain_check(const mcplan_terrain_t *m);


/* The one path from a terrain message to the planner's model, so the
 * format can grow (platform and box lists as data, issue 11) in one place:
 *   mlcm_terrain_accept: the bytes decoded and checked, and for `d`'s
 *     domain (MLCM_ACCEPT or a reason);
 *   mlcm_terrain_source: what the model is built from. Today that is the
 *     generator and seed the message names (the world config's terrain
 *     and terrain_seed), and the platforms are checked afterwards through
 *     the id (mlcm_terrain_fill of the rebuilt world must give `id`). */
int mlcm_terrain_accept(const void *buf, int len, const mcp_domain *d,
                        mcplan_terrain_t *m);
typedef struct mlcm_terrain_src {
  char kind[17];  /* generator name (terrain kind) */
  uint64_t seed;  /* generator seed */
  int64_t id;     /* the platforms' fingerprint the model must match */
} mlcm_terrain_src;
void mlcm_terrain_source(const mcplan_terrain_t *m, mlcm_terrain_src *src);
/* Point world config `wc` at `src` (its other fields are kept; `src` must
 * outlive `wc`'s use). */
void mlcm_terrain_world_cfg(const mlcm_terrain_src *src, mcp_world_cfg *wc);

#endif
