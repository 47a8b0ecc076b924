/* What each domain's world backend provides to world.c. One backend a
 * file (world_<domain>.c), so adding a domain touches no other world. */
#ifndef MCPLAN_RUNTIME_WORLD_IMPL_H
#define MCPLAN_RUNTIME_WORLD_IMPL_H

#include "mcplan/runtime.h"

struct mcp_world {
  mcp_domain dom;
  const char *terrain; /* the kind's name (static storage) */
  void *impl;
  void (*destroy)(void *impl);
  void (*start)(void *impl, void *state);
  void (*svg_terrain)(void *impl, FILE *f, double x0, double x1, double ztop,
                      double scale);
  double (*ground)(void *impl, double x);
  /* Contexts for `threads` planner threads into dom (NULL: ctx is shared). */
  int (*threads)(mcp_world *w, int threads);
};

/* Each fills `w` (everything but nothing else) or returns -1 with a reason. */
int mcp_world_biped2d(mcp_world *w, const mcp_world_cfg *cfg, char *why,
                      size_t n);
int mcp_world_cassie(mcp_world *w, const mcp_world_cfg *cfg, char *why,
                     size_t n);

#endif
