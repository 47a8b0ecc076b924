/* Every kind of world: the list of programs built with libmcplan-cassie
 * (it names the Cassie world, which needs MuJoCo). See world_impl.h for
 * how it wins over world_list_core.c. */
#include "runtime/world_impl.h"

static const mcp_world_kind biped2d = {"biped2d", mcp_world_biped2d};
static const mcp_world_kind cassie = {"cassie", mcp_world_cassie};

const mcp_world_kind *const mcp_world_kinds[] = {&biped2d, &cassie, NULL};
const char *const mcp_world_kind_names[] = {"biped2d", "cassie", NULL};
