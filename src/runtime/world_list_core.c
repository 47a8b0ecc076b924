/* The kinds of world of libmcplan-core alone: the planar biped, which
 * needs neither MuJoCo nor LCM (the list of a core-only or embedded
 * program). world_list.c, in libmcplan-cassie, names every kind; see
 * world_impl.h for which a program gets. */
#include "runtime/world_impl.h"

static const mcp_world_kind *const kinds[] = {&mcp_world_kind_biped2d, NULL};

const mcp_world_kind *const *mcp_world_kinds(void) { return kinds; }
