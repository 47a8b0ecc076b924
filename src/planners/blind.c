#include "core/work.h"

#include "core/noalloc.h"

void blind_plan(mcp_planner *p, int *action, mcp_cycle_stats *st) {
  /* The baseline simulates nothing: its stats stay zero. */
  *action = p->blind_action;
  st->end = MCP_END_EXHAUSTED;
}
