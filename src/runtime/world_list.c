/* The kinds of world a program can open by name (--domain). Kept apart from
 * world.c so that world.c names no particular world: this list is the one
 * file that needs every backend (Cassie's links MuJoCo), while a program
 * that needs only the planar biped opens mcp_world_kind_biped2d directly. */
#include <stdio.h>
#include <string.h>

#include "mcplan/runtime.h"

static const mcp_world_kind *const kinds[] = {&mcp_world_kind_biped2d,
                                              &mcp_world_kind_cassie, NULL};

const mcp_world_kind *const *mcp_world_kinds(void) { return kinds; }

const mcp_world_kind *mcp_world_kind_find(const char *name) {
  for (int k = 0; name && kinds[k]; k++)
    if (!strcmp(kinds[k]->name, name)) return kinds[k];
  return NULL;
}

mcp_world *mcp_world_create(const mcp_world_cfg *cfg, char *why, size_t n) {
  char dummy[8];
  if (!why) { why = dummy; n = sizeof dummy; }
  if (!cfg || !cfg->domain) {
    snprintf(why, n, "no domain given");
    return NULL;
  }
  const mcp_world_kind *kind = mcp_world_kind_find(cfg->domain);
  if (!kind) {
    size_t used = (size_t)snprintf(why, n, "unknown domain '%s' (", cfg->domain);
    for (int k = 0; kinds[k] && used < n; k++)
      used += (size_t)snprintf(why + used, n - used, "%s%s",
                               k ? (kinds[k + 1] ? ", " : " or ") : "",
                               kinds[k]->name);
    if (used < n) snprintf(why + used, n - used, ")");
    return NULL;
  }
  return mcp_world_open(kind, cfg, why, n);
}
