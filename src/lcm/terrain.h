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
#include "mcplan/terrain_file.h"
#include "mcplan_terrain_t.h"

#define MLCM_TERRAIN_DX 0.02
#define MLCM_TERRAIN_X0 (-5.0)
#define MLCM_TERRAIN_X1 200.0

/* Level stretches of ground in [x0, x1] into the arrays (`max` each), in
 * order; returns how many (at most `max`: the rest is left out). */
int mlcm_terrain_scan(const mcp_world *w, double x0, double x1, double *px0,
                      double *px1, double *pz, int max);

/* Fingerprint of a terrain message: its domain and its lists, exactly
 * (FNV-1a over the bits; the labels kind and seed are not part of it: the
 * planner models what the lists say); never 0. */
int64_t mlcm_terrain_id(const mcplan_terrain_t *m);

/* The whole message for a world (utime and run id included), from the
 * world's terrain data (mcp_world_terrain_data; worlds that have none:
 * their ground profile scanned), labelled `kind` and `seed`; returns the
 * terrain id. */
int64_t mlcm_terrain_fill(mcplan_terrain_t *m, const mcp_world *w,
                          const char *kind, uint64_t seed, int64_t run_id);
/* The same from lists (what a robot measured). */
struct mtf_terrain;
int64_t mlcm_terrain_fill_data(mcplan_terrain_t *m, const char *domain,
                               double cycle, const struct mtf_terrain *t,
                               const char *kind, uint64_t seed, int64_t run_id);

/* Terrain: the lists must pass a terrain file's checks (platforms finite,
 * ordered, non-overlapping, x0 < x1; boxes with positive half extents; all
 * within 10 km; at most 512 and 128), and the id must be their
 * fingerprint. */
int mlcm_terrain_check(const mcplan_terrain_t *m);


/* The one path from a terrain message to the planner's model:
 *   mlcm_terrain_accept: the bytes decoded and checked, and for `d`'s
 *     domain (MLCM_ACCEPT or a reason);
 *   mlcm_terrain_source: what the model is built from: the message's
 *     platform and box lists (mcp_world_create_on), whatever generator and
 *     seed it names (kept as the world's label); the rebuilt world's
 *     fingerprint must still give `id`. */
int mlcm_terrain_accept(const void *buf, int len, const mcp_domain *d,
                        mcplan_terrain_t *m);
typedef struct mlcm_terrain_src {
  char kind[17];    /* label: generator name, "file", "measured" ("" none) */
  uint64_t seed;    /* label: generator seed */
  int64_t id;       /* the lists' fingerprint the model must match */
  mtf_terrain data; /* the lists (checked by mlcm_terrain_accept) */
} mlcm_terrain_src;
void mlcm_terrain_source(const mcplan_terrain_t *m, mlcm_terrain_src *src);
/* Point world config `wc` at `src`'s label (its other fields are kept;
 * `src` must outlive `wc`'s use); the lists go to mcp_world_create_on. */
void mlcm_terrain_world_cfg(const mlcm_terrain_src *src, mcp_world_cfg *wc);

#endif
