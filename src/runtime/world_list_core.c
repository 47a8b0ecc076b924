/* The kinds of world of libmcplan-core alone: the planar biped, which
 * needs neither MuJoCo nor LCM (the list of a core-only or embedded
 * program). world_list.c, in libmcplan-cassie, names every kind; see
 * world_impl.h for which a program gets. */
#include "runtime/world_impl.h"

static const mcp_world_kind *const kinds[] = {&mcp_world_kind_biped2d, NULL};

const mcp_world_kind *const *mcp_world_kinds(void) { return kinds; }

const mcp_world_kind *mcp_world_kind_find(const char *name) {
  return mcp_world_kind_find_in(kinds, name);
}

mcp_world *mcp_world_create(const mcp_world_cfg *cfg, char *why, size_t n) {
  return mcp_world_create_in(kinds, cfg, NULL, why, n);
}

mcp_world *mcp_world_create_on(const mcp_world_cfg *cfg,
                               const struct mtf_terrain *terrain, char *why,
                               size_t n) {
  return mcp_world_create_in(kinds, cfg, terrain, why, n);
}
