/* A Cassie world for tests: the model loaded on a terrain with a seed, its
 * domain, and states at the start. Loading the model is slow, so a test
 * file opens one world in its group setup and shares it (linked into the
 * Cassie and LCM tests only: it needs libmcplan-cassie). */
#ifndef MCPLAN_TEST_CASSIE_H
#define MCPLAN_TEST_CASSIE_H

#include <stdint.h>

#include "mcplan/cassie.h"

#define TCAS_MODEL "models/cassie.xml"

/* TCAS_MODEL on `terrain` (CAS_TERRAIN_*) with `seed`, and its domain. 0,
 * or -1 with the reason on stderr (nothing to free then). */
int tcas_open(cas_world *w, mcp_domain *dom, int terrain, uint64_t seed);

/* A cmocka group setup: tcas_open, and *st = w for tcas_teardown, which
 * frees it. */
int tcas_setup(void **st, cas_world *w, mcp_domain *dom, int terrain, uint64_t seed);
int tcas_teardown(void **st);

/* A new state (malloc, the caller frees) at the world's start. */
void *tcas_new_state(cas_world *w, const mcp_domain *dom);

#endif
