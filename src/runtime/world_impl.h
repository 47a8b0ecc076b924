/* What each kind of world (a backend, world_<domain>.c) fills in for
 * world.c, which calls these and names no particular world. */
#ifndef MCPLAN_RUNTIME_WORLD_IMPL_H
#define MCPLAN_RUNTIME_WORLD_IMPL_H

#include "mcplan/rng.h"
#include "mcplan/runtime.h"

/* Most floating-base coordinates (positions and rates) a kind reports. */
#define MCP_MAX_BASE 12

struct mcp_world {
  mcp_domain dom;
  const mcp_world_kind *kind;
  const char *terrain; /* the kind's name (static storage) */
  void *impl;
  /* The terrain data the world is opened on (only during open; NULL: the
   * generator's). */
  const struct mtf_terrain *terrain_in;
  void (*free_impl)(void *impl);
  void (*start)(void *impl, void *state);
  void (*svg_terrain)(void *impl, FILE *f, double x0, double x1, double ztop,
                      double scale);
  double (*ground)(void *impl, double x);
  /* Whether an episode that ran its whole duration succeeded, from its
   * accumulated features (NULL: it did when it did not end terminal). */
  int (*success)(void *impl, const mcp_features *acc);
  /* Contexts for `threads` planner threads into dom (NULL: ctx is shared). */
  int (*threads)(mcp_world *w, int threads);
  /* The terrain as lists, and the portable state both ways. */
  int (*terrain_data)(void *impl, struct mtf_terrain *out);
  int (*export_state)(void *impl, const void *state, struct mcp_portable *out);
  int (*import_state)(void *impl, const struct mcp_portable *p, void *state);
  /* Model error (mcp_world_perturb): scale the world's physical parameters
   * each by a factor drawn from [1-f, 1+f] with `rng` (NULL: the kind has
   * none to scale). Called once after open, before any state is made. */
  int (*perturb)(void *impl, double f, struct mcp_rng *rng, char *why, size_t n);
  /* A new map in place (mcp_world_set_terrain): rewrite platforms and boxes
   * into the existing model within its reserved capacity, allocating
   * nothing (NULL: the kind cannot). */
  int (*set_terrain)(void *impl, const struct mtf_terrain *t, char *why, size_t n);
  /* The physical parameters model error scales, settable in place
   * (mcp_world_set_params: online identification sets the planner's
   * model to its estimate each cycle): n_params of them, named, in the
   * order model error draws their factors; set_params makes each the
   * nominal value (the one the world was opened with) times factor[k],
   * allocating nothing, and refuses (the world unchanged) what the model
   * cannot take. n_params 0: the kind has none settable (perturb only). */
  int n_params;
  const char *const *param_names;
  int (*set_params)(void *impl, const double *factor, char *why, size_t n);
  /* The floating base of a portable state, what a state estimator gets
   * wrong (the joint encoders are exact): its n coordinates into b (the
   * first n/2 positions, m and rad, the rest their rates), returning n
   * (at most MCP_MAX_BASE); and the state with its base moved by d (the
   * same n), the rest kept consistent (the feet move with the base).
   * NULL: the kind has no estimator model. */
  int (*base)(void *impl, const struct mcp_portable *p, double *b);
  int (*shift_base)(void *impl, struct mcp_portable *p, const double *d);
  /* A planar kind's feet as its estimator sees them (the planner-side
   * estimation options of view.c): each foot's world position and
   * velocity (x, z) as the portable state has them (so they move with its
   * base), the load on it from its leg's spring deflection (N; the joint
   * encoders are exact, so a robot knows it), whether that load is a
   * stance's (more than a fifth of the body's weight), and how deep the
   * ground would hold a foot under that load (m). Returns the number of
   * feet (at most 2), or < 0. NULL: the kind has none. */
  int (*feet)(void *impl, const struct mcp_portable *p, double pos[][2], double vel[][2],
              double *load, int *stance, double *rest);
};

/* A kind is reached by name only through the list the program handed to
 * mcp_world_use (world.c): core's own (biped2d) until then, and each
 * library above core offers its list as a function of its own
 * (world_list.c: mcp_world_kinds_cassie). */

/* The runtime's objects are zeroed at open: calloc(1, size), or NULL with
 * "out of memory" in `why` (world.c). */
void *mcp_world_zalloc(size_t size, char *why, size_t n);

#endif
