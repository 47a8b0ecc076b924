/* The end-of-run summary every episode program prints: one human-readable
 * block, or the members of one JSON object. mcplan-run (in process) and
 * mcplan-sim (over LCM) print the same, so their outputs compare. */
#ifndef MCPLAN_REPORT_H
#define MCPLAN_REPORT_H

#include <stdint.h>
#include <stdio.h>

#include "mcplan/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What was run, as the summary names it. */
typedef struct mcp_report_info {
  const char *domain, *planner, *action, *terrain;
  uint64_t terrain_seed, seed;
  double horizon, budget, cp, noise;
  int blind;       /* no planning statistics in the text */
  const char *svg; /* picture written, or NULL */
} mcp_report_info;

/* The result as JSON members ("success": true, ...), without braces, so a
 * program can add its own members to the same object. */
void mcp_episode_result_json(FILE *f, const mcp_episode_result *res);
/* The JSON members (no braces): the run's description, then
 * mcp_episode_result_json. */
void mcp_report_json(FILE *f, const mcp_report_info *info,
                     const mcp_episode_result *res);
/* The text summary (a few lines). */
void mcp_report_text(FILE *f, const mcp_report_info *info,
                     const mcp_episode_result *res);

/* The per-cycle trace (CSV): the header line, and one row for cycle
 * `cycle` (the state at its start, the action running during it and the
 * planner's statistics for that cycle). */
void mcp_report_trace_header(FILE *f);
void mcp_report_trace_row(FILE *f, const mcp_domain *dom, int cycle,
                          const mcp_obs *o, int action,
                          const mcp_cycle_stats *st);

/* The predicted paths (CSV, --trace-plan): for cycle `cycle`, one row per
 * point of the best plan, from mcp_planner_plan_states (`n` states): point
 * 0 is the predicted state at the next boundary (reached by `executing`),
 * point k the end of best_plan[k - 1]; each with the action that reaches
 * it, the body's position and whether it is terminal. Nothing for n = 0. */
void mcp_report_plan_header(FILE *f);
/* One row, from wherever the point comes (a plan message, say). */
void mcp_report_plan_row(FILE *f, int cycle, int point, double t,
                         const char *action, double x, double y, double z,
                         int terminal);
void mcp_report_plan_rows(FILE *f, const mcp_domain *dom, int cycle,
                          int executing, const mcp_cycle_stats *st,
                          const void *const *states, int n);

#ifdef __cplusplus
}
#endif

#endif
