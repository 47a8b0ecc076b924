/* The baseline: always one action, the configured one or the domain's
 * default. It simulates nothing (no pool, no prediction) and its stats
 * stay zero. */
#include "planners/kinds.h"

#include "core/noalloc.h"

typedef struct blind {
  int action; /* resolved: never -1 */
} blind;

static int blind_check(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  return cfg->blind_action < -1 || cfg->blind_action >= dom->n_actions
             ? MCP_ERR_CONFIG
             : MCP_OK;
}

static int blind_pool_cycles(const mcp_planner_cfg *cfg) {
  (void)cfg;
  return 0;
}

static size_t blind_bytes(const mcp_planner_cfg *cfg, const mcp_work_dims *d) {
  (void)cfg;
  (void)d;
  return sizeof(blind);
}

static void blind_layout(mcp_planner *p) {
  blind *b = p->own;
  b->action = p->cfg.blind_action >= 0 ? p->cfg.blind_action : p->dom->default_action;
  if (b->action < 0 || b->action >= p->n_actions) b->action = 0;
}

static void blind_reset(mcp_planner *p) { (void)p; }

static void blind_plan(mcp_planner *p, int executing, int pred_terminal,
                       int *action, mcp_cycle_stats *st) {
  (void)executing;
  (void)pred_terminal;
  *action = ((const blind *)p->own)->action;
  st->end = MCP_END_EXHAUSTED;
}

const mcp_planner_ops mcp_blind_ops = {"blind", blind_check,
                                       blind_pool_cycles, blind_bytes,
                                       blind_layout, blind_reset,
                                       blind_plan, NULL, NULL};
