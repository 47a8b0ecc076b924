/* A planar-biped world for tests opened through its kind, so tests that need
 * a world but no list of worlds stay on libmcplan-core. */
#include "world.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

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

void tworld_ground(b2d_terrain *t, int n, const b2d_platform *p) {
  memset(t, 0, sizeof *t);
  t->n = n;
  for (int k = 0; k < n; k++) t->p[k] = p[k];
  assert_int_equal(b2d_terrain_finish(t), MCP_OK);
}
