/* Per-cycle budget: simulated seconds (hard) and an optional wall-clock
 * deadline read through mcp_clock.
 *
 * Simulated time is reserved before each simulator call, all or nothing
 * (a segment that does not fit whole is not simulated: a cut plan would
 * not be scored anyway), and whatever the simulator did not use is given
 * back (mcp_budget_settle), so the total never exceeds the limit. Up to
 * MCP_BUDGET_EPS seconds short still counts as fitting, so floating-point
 * crumbs (ten 0.3 s segments in 3 s) do not lose a segment.
 *
 * The clock is read once at the start, once per mcp_budget_late call
 * (before every simulated segment) and once by mcp_budget_wall. */
#ifndef MCPLAN_CORE_BUDGET_H
#define MCPLAN_CORE_BUDGET_H

#include "mcplan/planner.h"

#define MCP_BUDGET_EPS 1e-9

typedef struct mcp_budget {
  double limit, used;
  const mcp_clock *clock; /* NULL = no clock */
  double deadline;        /* wall seconds, 0 = none */
  double t0;
} mcp_budget;

void mcp_budget_start(mcp_budget *b, double limit, double deadline,
                      const mcp_clock *clock);
/* Reserve `want` simulated seconds; returns the grant: `want` (or what is
 * left, when that is within MCP_BUDGET_EPS of it), else 0. */
double mcp_budget_take(mcp_budget *b, double want);
/* Of a grant, only `spent` seconds were simulated: give back the rest. */
void mcp_budget_settle(mcp_budget *b, double granted, double spent);
/* Nonzero once the wall-clock deadline has been reached (reads the clock;
 * always 0 without a clock or deadline). */
int mcp_budget_late(const mcp_budget *b);
/* Wall seconds since mcp_budget_start (reads the clock; 0 without one). */
double mcp_budget_wall(const mcp_budget *b);

#endif
