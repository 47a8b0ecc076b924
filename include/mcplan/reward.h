/* The plan reward: one number for a whole plan, from the summed reward
 * features of its segments (mcp_features), as in the paper: a reward for
 * approximately matching the goal speed, a penalty for pitching, a large
 * penalty for reaching a terminal state and a penalty for falling early.
 *
 * With T = f.time, e2 = f.vel_err2 / T (mean squared speed error) and
 * H the planning horizon in seconds:
 *
 *   R =   w_speed * T / (1 + e2 / speed_tol^2)          (0 when T == 0)
 *       - min(w_tilt * f.tilt2 + w_risk * f.risk, w_terminal / 2)
 *       - [f.terminal] * (w_terminal + w_short * max(0, H - T))
 *
 * The speed term pays w_speed per second alive, halved when the RMS speed
 * error equals speed_tol. The tilt penalty is capped at w_terminal / 2 and
 * the configuration must satisfy w_terminal > 2 * w_speed * H
 * (mcp_reward_check): then every plan that reaches a terminal state scores
 * below every plan that does not, whatever its length or pitch. Complete
 * plans (to the horizon or a terminal state) rank first; a rollout cut
 * short by the budget, deadline or pool is scored as non-terminal over the
 * time it covers and used only under the rule of mcp_planner_plan.
 *
 * f.risk is the domain's hazard measure (see mcp_features).
 *
 * With fall_tau > 0 (off by default) the last line is multiplied by
 * exp(-T / fall_tau), T being when the plan falls: a planner replanning
 * every cycle in a noisy world can still avoid a fall its deterministic
 * model predicts far ahead, not one just ahead. The ordering above then
 * no longer holds: a plan that falls late may outrank a poor one that
 * survives, which is the point.
 *
 * Defaults (mcp_reward_cfg_default): w_speed 1 per s, speed_tol 0.25 m/s,
 * w_tilt 1 per rad^2 s, w_terminal 100, w_short 10 per s, w_risk 5 per s,
 * fall_tau 0. A surviving 3 s
 * plan scores at most 3; a fallen one at most 3 - 100.
 */
#ifndef MCPLAN_REWARD_H
#define MCPLAN_REWARD_H

#include "mcplan/domain.h"
#include "mcplan/planner.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The default weights listed above. */
void mcp_reward_cfg_default(mcp_reward_cfg *w);

/* MCP_OK when the weights (and fall_tau) are finite, non-negative, speed_tol > 0 and
 * w_terminal > 2 * w_speed * horizon; MCP_ERR_CONFIG otherwise. */
int mcp_reward_check(const mcp_reward_cfg *w, double horizon);

/* The reward of a plan with summed features `f` over horizon `horizon` s. */
double mcp_reward_plan(const mcp_reward_cfg *w, const mcp_features *f,
                       double horizon);

/* acc += seg (sums the additive features, ORs terminal). */
void mcp_reward_add(mcp_features *acc, const mcp_features *seg);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_REWARD_H */
