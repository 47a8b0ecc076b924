/* A planning cycle's budget: simulated seconds reserved before each
 * simulator call and what was not used given back, so the cycle never spends
 * more than its limit, and the wall-clock deadline read through the clock
 * the caller passes (so deadline logic is testable with a simulated clock).
 * See budget.h for the rules. */
#include "core/budget.h"

#include "core/noalloc.h"

void mcp_budget_start(mcp_budget *b, double limit, double deadline,
                      const mcp_clock *clock) {
  b->limit = limit;
  b->used = 0.0;
  b->clock = clock && clock->now ? clock : NULL;
  b->deadline = deadline;
  b->t0 = b->clock ? b->clock->now(b->clock->user) : 0.0;
}

double mcp_budget_take(mcp_budget *b, double want) {
  double left = b->limit - b->used;
  if (want <= 0.0 || left < want - MCP_BUDGET_EPS) return 0.0;
  if (want >= left) {
    /* Set, not add: used + (limit - used) may round above limit. */
    b->used = b->limit;
    return left;
  }
  b->used += want;
  if (b->used > b->limit) b->used = b->limit;
  return want;
}

void mcp_budget_settle(mcp_budget *b, double granted, double spent) {
  if (!(spent >= 0.0) || spent >= granted) return;
  b->used -= granted - spent;
  if (b->used < 0.0) b->used = 0.0;
}

int mcp_budget_late(const mcp_budget *b) {
  if (!b->clock || b->deadline <= 0.0) return 0;
  return b->clock->now(b->clock->user) - b->t0 >= b->deadline;
}

double mcp_budget_wall(const mcp_budget *b) {
  return b->clock ? b->clock->now(b->clock->user) - b->t0 : 0.0;
}
