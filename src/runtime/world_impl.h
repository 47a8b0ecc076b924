/* What each kind of world (a backend, world_<domain>.c) fills in for
 * world.c, which calls these and names no particular world. The list of
 * kinds a program can open by name is world_list.c. */
#ifndef MCPLAN_RUNTIME_WORLD_IMPL_H
#define MCPLAN_RUNTIME_WORLD_IMPL_H

#include "mcplan/runtime.h"

struct mcp_world {
  mcp_domain dom;
  const mcp_world_kind *kind;
  const char *terrain; /* the kind's name (static storage) */
  void *impl;
  void (*free_impl)(void *impl);
  void (*start)(void *impl, void *state);
  void (*svg_terrain)(void *impl, FILE *f, double x0, double x1, double ztop,
                      double scale);
  double (*ground)(void *impl, double x);
  /* Contexts for `threads` planner threads into dom (NULL: ctx is shared). */
  int (*threads)(mcp_world *w, int threads);
};

#endif
