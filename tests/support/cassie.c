/* Cassie fixtures for tests: a world and domain opened on the test model,
 * and a start state in memory of the right alignment, with the reason
 * printed when MuJoCo refuses. */
#include "cassie.h"

#include <stdio.h>
#include <stdlib.h>

int tcas_open(cas_world *w, mcp_domain *dom, int terrain, uint64_t seed) {
  char why[256] = "";
  if (cas_world_init(w, TCAS_MODEL, terrain, seed, why, sizeof why)) {
    fprintf(stderr, "%s: %s\n", TCAS_MODEL, why);
    return -1;
  }
  cas_domain(w, dom);
  return 0;
}

void *tcas_new_state(cas_world *w, const mcp_domain *dom) {
  void *s = malloc(dom->state_size);
  if (s) cas_state_start(w, s);
  return s;
}

int tcas_setup(void **st, cas_world *w, mcp_domain *dom, int terrain, uint64_t seed) {
  if (tcas_open(w, dom, terrain, seed)) return -1;
  *st = w;
  return 0;
}

int tcas_teardown(void **st) {
  cas_world_free(*st);
  return 0;
}
