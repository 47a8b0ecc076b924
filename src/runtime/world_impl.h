/* What each kind of world (a backend, world_<domain>.c) fills in for
 * world.c, which calls these and names no particular world. The list of
 * kinds a program can open by name is world_list.c. */
#ifndef MCPLAN_RUNTIME_WORLD_IMPL_H
#define MCPLAN_RUNTIME_WORLD_IMPL_H

#include "mcplan/rng.h"
#include "mcplan/runtime.h"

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
  /* A state estimator's error on a portable state (mcp_world_state_error):
   * N(0, pos) m (rad) and N(0, vel) m/s (rad/s) on the coordinates a real
   * estimator gets wrong, the rest kept consistent (NULL: none). */
  int (*state_error)(void *impl, struct mcp_portable *p, double pos, double vel,
                     struct mcp_rng *rng);
};

/* The list of kinds a program opens by name is defined twice, each file
 * defining mcp_world_kinds and nothing else: world_list.c (every kind; in
 * libmcplan-cassie, as Cassie's backend needs MuJoCo) and world_list_core.c
 * (the planar biped alone; in libmcplan-core, so that experiments and
 * core-only programs open worlds by name without MuJoCo). world.c finds
 * and creates by name over whichever list is linked. A program linking
 * both gets the first on its link line; the link lines (the Makefile,
 * mcplan-cassie.pc) list libmcplan-cassie first and force
 * -Wl,-u,mcp_world_kinds, so that every program on libmcplan-cassie takes
 * every kind (without it, world.o would pull core's list from its own
 * archive). */

#endif
