/* The plan reward every planner scores plans with: the paper's weights by
 * default, their checks, and the sum over a plan's features (reward.h has
 * the formula). One function, so UCT, MCDS and sampling rank plans alike. */
#include "mcplan/reward.h"

#include <math.h>

#include "core/noalloc.h"

void mcp_reward_cfg_default(mcp_reward_cfg *w) {
  *w = (mcp_reward_cfg){.w_speed = 1.0, .speed_tol = 0.25, .w_tilt = 1.0, .w_terminal = 100.0, .w_short = 10.0, .w_risk = 5.0, .fall_tau = 0.0};
}

static int nonneg(double x) { return isfinite(x) && x >= 0.0; }

int mcp_reward_check(const mcp_reward_cfg *w, double horizon) {
  if (!w || !nonneg(w->w_speed) || !nonneg(w->w_tilt) ||
      !nonneg(w->w_terminal) || !nonneg(w->w_short) || !nonneg(w->w_risk) || !nonneg(w->fall_tau) ||
      !isfinite(w->speed_tol) || !(w->speed_tol > 0.0) || !nonneg(horizon))
    return MCP_ERR_CONFIG;
  /* The cap on the tilt penalty and this margin together put every fallen
   * plan below every surviving one (see reward.h). */
  if (!(w->w_terminal > 2.0 * w->w_speed * horizon)) return MCP_ERR_CONFIG;
  return MCP_OK;
}

double mcp_reward_plan(const mcp_reward_cfg *w, const mcp_features *f,
                       double horizon) {
  double r = 0.0;
  double t = f->time > 0.0 ? f->time : 0.0;
  if (t > 0.0) {
    double e2 = f->vel_err2 / t;
    r += w->w_speed * t / (1.0 + e2 / (w->speed_tol * w->speed_tol));
  }
  double tilt = w->w_tilt * f->tilt2 + w->w_risk * f->risk;
  r -= tilt < 0.5 * w->w_terminal ? tilt : 0.5 * w->w_terminal;
  if (f->terminal) {
    double shortfall = horizon - t;
    /* exp() only when asked: the paper's reward stays bit-identical. */
    double g = w->fall_tau > 0.0 ? exp(-t / w->fall_tau) : 1.0;
    r -= g * (w->w_terminal + w->w_short * (shortfall > 0.0 ? shortfall : 0.0));
  }
  return r;
}

void mcp_reward_add(mcp_features *acc, const mcp_features *seg) {
  acc->time += seg->time;
  acc->vel_err2 += seg->vel_err2;
  acc->tilt2 += seg->tilt2;
  acc->progress += seg->progress;
  acc->risk += seg->risk;
  acc->terminal |= seg->terminal != 0;
}
