/* A planar-biped world for tests: built through its kind (no list of
 * worlds needed), its domain, and a state at the start. */
#ifndef MCPLAN_TEST_WORLD_H
#define MCPLAN_TEST_WORLD_H

#include <stdint.h>

#include "mcplan/biped2d.h"
#include "mcplan/runtime.h"

/* Room for any domain's state in tests (checked at open). */
#define TWORLD_STATE_BYTES 4096

typedef struct tworld {
  mcp_world *world;
  const mcp_domain *dom;
  void *state; /* TWORLD_STATE_BYTES, 64-aligned, at the start state */
} tworld;

/* biped2d on `terrain` (flat, steps, gaps) with `seed`. 0, or -1 (nothing
 * to free then). */
int tworld_open(tworld *t, const char *terrain, uint64_t seed);
void tworld_free(tworld *t);

/* Ground `t` made of the n platforms `p` (in order), finished (it must
 * be valid). */
void tworld_ground(b2d_terrain *t, int n, const b2d_platform *p);

#endif
