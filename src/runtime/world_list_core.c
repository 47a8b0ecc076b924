/* The kinds of world of libmcplan-core alone: the planar biped, which
 * needs neither MuJoCo nor LCM (the list of a core-only or embedded
 * program). world_list.c, in libmcplan-cassie, adds Cassie. */
#include "runtime/world_impl.h"

static const mcp_world_kind biped2d = {"biped2d", mcp_world_biped2d};

const mcp_world_kind *const mcp_world_kinds[] = {&biped2d, NULL};
const char *const mcp_world_kind_names[] = {"biped2d", NULL};
