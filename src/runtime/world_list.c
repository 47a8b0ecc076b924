/* The list of kinds libmcplan-cassie offers a program: every kind there is,
 * the planar biped (core's) and Cassie. It lives in this library, not in
 * world.c, because naming Cassie's kind needs MuJoCo; a program linking it
 * hands this list to mcp_world_use at start (mcplan/runtime_cassie.h). */
#include "mcplan/runtime_cassie.h"

static const mcp_world_kind *const kinds[] = {&mcp_world_kind_biped2d,
                                              &mcp_world_kind_cassie, NULL};

const mcp_world_kind *const *mcp_world_kinds_cassie(void) { return kinds; }
