#include "runtime/world_impl.h"

/* Replaced when the Cassie domain lands. */
int mcp_world_cassie(mcp_world *w, const mcp_world_cfg *cfg, char *why,
                     size_t n) {
  (void)w;
  (void)cfg;
  snprintf(why, n, "the cassie domain is not built into this version");
  return -1;
}
