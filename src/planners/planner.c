/* The planners' front: the public mcp_planner_* calls. The kind in the
 * config picks a table entry; the shared workspace (src/core/work.c) does
 * the rest through it, so the core never names a planner. */
#include <stdio.h>
#include <string.h>

#include "mcplan/reward.h"
#include "planners/kinds.h"

#include "core/noalloc.h"

/* In mcp_planner_kind order: a new kind is one more line. */
static const mcp_planner_ops *const kinds[MCP_PLANNER__COUNT] = {
    [MCP_PLANNER_BLIND] = &mcp_blind_ops,
    [MCP_PLANNER_UCT] = &mcp_uct_ops,
    [MCP_PLANNER_MCDS] = &mcp_mcds_ops,
    [MCP_PLANNER_SAMPLING] = &mcp_sampling_ops,
};

static const char *const end_names[MCP_END__COUNT] = {"budget", "deadline",
                                                      "pool_full", "exhausted"};

const char *mcp_planner_name(mcp_planner_kind k) {
  return (unsigned)k < MCP_PLANNER__COUNT ? kinds[k]->name : "unknown";
}

int mcp_planner_searches(mcp_planner_kind k) {
  if ((unsigned)k >= MCP_PLANNER__COUNT) return 0;
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, k);
  return kinds[k]->pool_cycles(&cfg) > 0;
}

const char *mcp_end_name(mcp_end e) {
  return (unsigned)e < MCP_END__COUNT ? end_names[e] : "unknown";
}

int mcp_planner_parse(const char *name) {
  if (!name) return MCP_ERR_ARG;
  for (int k = 0; k < MCP_PLANNER__COUNT; k++)
    if (strcmp(name, kinds[k]->name) == 0) return k;
  return MCP_ERR_ARG;
}

void mcp_planner_cfg_default(mcp_planner_cfg *cfg, mcp_planner_kind kind) {
  /* What is not named is 0: off, none, or derived from the rest. */
  *cfg = (mcp_planner_cfg){.kind = kind, .horizon = 3.0, .budget = 30.0, .cp = 1.0, .seed = 1, .blind_action = -1, .threads = 1, .batch = MCP_DEFAULT_BATCH, .noise_share = 0.1, .noise_window = 0.6, .uct_choice = MCP_UCT_MEAN, .sample_p = 0.1};
  mcp_reward_cfg_default(&cfg->reward);
}

/* Every kind's options are checked whatever the kind (see mcp_planner_cfg),
 * then the shared layout. */
static int check(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                 mcp_planner_mem *mem) {
  if (mem) memset(mem, 0, sizeof *mem);
  if (!cfg || !dom) return MCP_ERR_ARG;
  if ((unsigned)cfg->kind >= MCP_PLANNER__COUNT) return MCP_ERR_CONFIG;
  for (int k = 0; k < MCP_PLANNER__COUNT; k++) {
    int e = kinds[k]->check(cfg, dom);
    if (e != MCP_OK) return e;
  }
  return mcp_work_layout(kinds[cfg->kind], cfg, dom, mem);
}

int mcp_planner_check(const mcp_planner_cfg *cfg, const mcp_domain *dom, char *why,
                      size_t why_len) {
  char none[1];
  if (!why || !why_len) {
    why = none;
    why_len = sizeof none;
  }
  why[0] = '\0';
  if (!cfg || !dom) return MCP_ERR_ARG;
  if ((unsigned)cfg->kind >= MCP_PLANNER__COUNT) {
    snprintf(why, why_len, "kind %d: no such planner", (int)cfg->kind);
    return MCP_ERR_CONFIG;
  }
  /* The kinds' own options: what each kind's check looks at. */
  for (int k = 0; k < MCP_PLANNER__COUNT; k++) {
    int e = kinds[k]->check(cfg, dom);
    if (e == MCP_OK) continue;
    if (k == MCP_PLANNER_BLIND)
      snprintf(why, why_len, "blind_action %d: not in [-1, %d]", cfg->blind_action,
               dom->n_actions - 1);
    else if (k == MCP_PLANNER_UCT && (unsigned)cfg->uct_choice >= MCP_UCT_CHOICE__COUNT)
      snprintf(why, why_len, "uct_choice %d: not mean, visits or best", cfg->uct_choice);
    else if (k == MCP_PLANNER_UCT && cfg->reroot && cfg->uct_seed)
      snprintf(why, why_len,
               "reroot with uct_seed: a kept subtree already holds last "
               "cycle's plan");
    else if (k == MCP_PLANNER_UCT && cfg->reroot && cfg->noise_samples > 0)
      snprintf(why, why_len,
               "reroot with noise_samples %d: kept states belong to last "
               "cycle's samples",
               cfg->noise_samples);
    else if (k == MCP_PLANNER_UCT)
      snprintf(why, why_len, "cp %g: must be finite and >= 0", cfg->cp);
    else if (k == MCP_PLANNER_SAMPLING)
      snprintf(why, why_len, "sampling: sample_n %d must be >= 0 and sample_p %g in [0, 1]",
               cfg->sample_n, cfg->sample_p);
    else
      snprintf(why, why_len, "%s options refused (dgen without a pick function?)",
               kinds[k]->name);
    return e;
  }
  int e = mcp_work_check(kinds[cfg->kind], cfg, dom, why, why_len);
  if (e != MCP_OK && !why[0]) snprintf(why, why_len, "%s", mcp_strerror(e));
  return e;
}

int mcp_planner_memory(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                       mcp_planner_mem *mem) {
  if (!mem) return MCP_ERR_ARG;
  return check(cfg, dom, mem);
}

size_t mcp_planner_size(const mcp_planner_cfg *cfg, const mcp_domain *dom) {
  mcp_planner_mem m;
  return check(cfg, dom, &m) == MCP_OK ? m.buffer_bytes : 0;
}

mcp_planner *mcp_planner_init(const mcp_planner_cfg *cfg,
                              const mcp_domain *dom, void *buf, size_t size,
                              int *err) {
  int e = check(cfg, dom, NULL);
  if (e != MCP_OK) {
    if (err) *err = e;
    return NULL;
  }
  return mcp_work_init(kinds[cfg->kind], cfg, dom, buf, size, err);
}

void mcp_planner_stop(mcp_planner *p) { mcp_work_stop(p); }

void mcp_planner_reset(mcp_planner *p) { mcp_work_reset(p); }

int mcp_planner_plan(mcp_planner *p, const void *state, int executing,
                     const mcp_clock *clock, int *action,
                     mcp_cycle_stats *stats) {
  return mcp_work_plan(p, state, executing, clock, action, stats);
}

const mcp_planner_cfg *mcp_planner_cfg_of(const mcp_planner *p) { return &p->cfg; }

int mcp_planner_plan_states(const mcp_planner *p, const int *plan, int len,
                            const void **states, int max) {
  return mcp_work_plan_states(p, plan, len, states, max);
}
