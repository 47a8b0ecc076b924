/* The kinds of world a program can open by name (--domain): every kind.
 * Kept apart from world.c so that world.c names no particular world: this
 * list needs every backend (Cassie's links MuJoCo), so it is in
 * libmcplan-cassie; libmcplan-core has its own, the planar biped alone
 * (world_list_core.c; world_impl.h says which a program gets). */
#include "runtime/world_impl.h"

static const mcp_world_kind *const kinds[] = {&mcp_world_kind_biped2d,
                                              &mcp_world_kind_cassie, NULL};

const mcp_world_kind *const *mcp_world_kinds(void) { return kinds; }
