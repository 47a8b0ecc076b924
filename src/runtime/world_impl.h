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

/* A kind of world: its domain name and the backend that fills a world. */
typedef struct mcp_world_kind {
  const char *name;
  int (*create)(mcp_world *w, const mcp_world_cfg *cfg, char *why, size_t n);
} mcp_world_kind;

/* The kinds this program knows, NULL-terminated. Two lists define it:
 * world_list.c (every kind, in libmcplan-cassie, which needs MuJoCo) and
 * world_list_core.c (biped2d alone, in libmcplan-core). A program linking
 * both gets the first on its link line, so the libraries list Cassie's
 * first and force the symbol undefined (-Wl,-u,mcp_world_kinds: see the
 * Makefile and mcplan-cassie.pc) so it is taken from there; each list file
 * defines nothing else but the names. */
extern const mcp_world_kind *const mcp_world_kinds[];
/* Their names, in the same order, NULL-terminated (the same file). */
extern const char *const mcp_world_kind_names[];

#endif
