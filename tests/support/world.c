/* A planar-biped world for tests opened through its kind, so tests that need
 * a world but no list of worlds stay on libmcplan-core. */
#include "world.h"

#include <stdlib.h>
#include <string.h>

int tworld_open(tworld *t, const char *terrain, uint64_t seed) {
  memset(t, 0, sizeof *t);
  mcp_world_cfg wc = {NULL, terrain, seed, NULL};
  t->world = mcp_world_open(&mcp_world_kind_biped2d, &wc, NULL, 0);
  if (!t->world) return -1;
  t->dom = mcp_world_domain(t->world);
  t->state = aligned_alloc(64, TWORLD_STATE_BYTES);
  if (!t->state || t->dom->state_size > TWORLD_STATE_BYTES) {
    tworld_free(t);
    return -1;
  }
  mcp_world_start(t->world, t->state);
  return 0;
}

void tworld_free(tworld *t) {
  mcp_world_free(t->world);
  free(t->state);
  memset(t, 0, sizeof *t);
}
