#include "lcm/plan.h"

#include <math.h>
#include <string.h>

#include "lcm/msg.h"

void mlcm_plan_fill(mcplan_planner_plan_t *m, const mlcm_plan_src *s) {
  const mcp_domain *d = s->dom;
  const mcp_cycle_stats *st = s->st;
  memset(m, 0, sizeof *m);
  m->utime = mlcm_utime_now();
  m->run_id = s->run_id;
  m->planner_id = s->planner_id;
  m->cycle = s->cycle;
  mlcm_name_put(m->domain, d->name);
  m->terrain_id = s->terrain_id;
  m->planner = (int8_t)s->cfg->kind;
  m->period = d->cycle;
  int na = d->n_actions < MCPLAN_PLANNER_PLAN_T_MAX_ACTIONS
               ? d->n_actions
               : MCPLAN_PLANNER_PLAN_T_MAX_ACTIONS;
  m->n_actions = (int8_t)na;
  for (int a = 0; a < na; a++)
    mlcm_name_put(m->action_names + 16 * a, d->action_names[a]);

  mcp_obs o;
  d->observe(d->ctx, s->state, &o);
  m->t = o.t;
  m->x = o.x;
  m->y = o.y;
  m->z = o.z;
  m->yaw = o.yaw;
  for (int l = 0; l < 2; l++) {
    m->foot_x[l] = o.foot[l][0];
    m->foot_y[l] = o.foot[l][1];
    m->foot_z[l] = o.foot[l][2];
  }
  m->executing = (int16_t)s->executing;
  m->action = (int16_t)s->action;

  int len = st->best_len < 0 ? 0 : st->best_len > MCPLAN_PLANNER_PLAN_T_MAX_PLAN ? MCPLAN_PLANNER_PLAN_T_MAX_PLAN
                                                                                 : st->best_len;
  m->plan_len = (int16_t)len;
  for (int k = 0; k < len; k++) m->plan[k] = (int16_t)st->best_plan[k];
  /* The path covers the whole plan or is left out: a partial path would
   * draw actions where the body is not known. */
  if (s->states && s->n_states == len + 1) {
    m->n_points = (int16_t)(len + 1);
    for (int k = 0; k <= len; k++) {
      d->observe(d->ctx, s->states[k], &o);
      m->ptime[k] = o.t;
      m->px[k] = o.x;
      m->py[k] = o.y;
      m->pz[k] = o.z;
    }
    m->plan_falls = d->terminal(d->ctx, s->states[len]) ? 1 : 0;
  }
  m->plan_cut = st->best_cut ? 1 : 0;
  m->best_reward = isfinite(st->best_reward) ? st->best_reward : 0;

  m->rollouts = st->rollouts;
  m->falls = st->falls;
  m->sim_seconds = st->sim_seconds;
  m->budget = s->cfg->budget;
  m->end = (int8_t)st->end;
  m->wall_seconds = s->wall;
  m->deadline = s->cfg->deadline;
  m->deadline_met = s->met ? 1 : 0;
}

int mlcm_plan_parse(const void *buf, int len, mcplan_planner_plan_t *m) {
  if (!buf || len <= 0) return MLCM_REJ_DECODE;
  int used = mcplan_planner_plan_t_decode(buf, 0, len, m);
  return used == len ? MLCM_ACCEPT : MLCM_REJ_DECODE;
}

/* A zero-padded printable name (the empty name is not one). */
static int name_ok(const uint8_t *s) {
  int i = 0;
  while (i < 16 && s[i] >= 0x20 && s[i] < 0x7f) i++;
  if (i == 0) return 0;
  for (; i < 16; i++)
    if (s[i]) return 0;
  return 1;
}

int mlcm_plan_check(const mcplan_planner_plan_t *m, const mcp_domain *d) {
  if (!name_ok(m->domain)) return MLCM_REJ_VALUE;
  if (d && !mlcm_name_eq(m->domain, d->name)) return MLCM_REJ_DOMAIN;
  if (m->run_id == 0 || m->planner_id < 0 || m->cycle < 0) return MLCM_REJ_VALUE;
  double v[] = {m->period, m->t, m->x, m->y, m->z, m->yaw, m->best_reward,
                m->sim_seconds, m->budget, m->wall_seconds, m->deadline,
                m->foot_x[0], m->foot_x[1], m->foot_y[0], m->foot_y[1],
                m->foot_z[0], m->foot_z[1]};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    if (!isfinite(v[i])) return MLCM_REJ_VALUE;
  if (!(m->period > 0) || m->t < 0 || m->sim_seconds < 0 || m->budget < 0 ||
      m->wall_seconds < 0 || m->deadline < 0)
    return MLCM_REJ_VALUE;
  if (m->planner < 0 || m->planner >= MCP_PLANNER__COUNT || m->end < 0 ||
      m->end >= MCP_END__COUNT || m->rollouts < 0 || m->falls < 0 ||
      m->falls > m->rollouts)
    return MLCM_REJ_VALUE;
  int8_t flags[] = {m->plan_falls, m->plan_cut, m->deadline_met};
  for (size_t i = 0; i < sizeof flags; i++)
    if (flags[i] != 0 && flags[i] != 1) return MLCM_REJ_VALUE;

  int na = m->n_actions;
  if (na < 1 || na > MCPLAN_PLANNER_PLAN_T_MAX_ACTIONS) return MLCM_REJ_VALUE;
  for (int a = 0; a < na; a++)
    if (!name_ok(m->action_names + 16 * a)) return MLCM_REJ_VALUE;
  for (int i = 16 * na; i < (int)sizeof m->action_names; i++)
    if (m->action_names[i]) return MLCM_REJ_VALUE;
  if (d) {
    if (na != d->n_actions) return MLCM_REJ_DOMAIN;
    for (int a = 0; a < na; a++)
      if (!mlcm_name_eq(m->action_names + 16 * a, d->action_names[a]))
        return MLCM_REJ_DOMAIN;
  }

  if (m->plan_len < 0 || m->plan_len > MCPLAN_PLANNER_PLAN_T_MAX_PLAN ||
      (m->n_points != 0 && m->n_points != m->plan_len + 1))
    return MLCM_REJ_VALUE;
  if (m->executing < 0 || m->executing >= na || m->action < 0 || m->action >= na)
    return MLCM_REJ_ACTION;
  for (int k = 0; k < m->plan_len; k++)
    if (m->plan[k] < 0 || m->plan[k] >= na) return MLCM_REJ_ACTION;
  for (int k = 0; k < m->n_points; k++) {
    if (!isfinite(m->px[k]) || !isfinite(m->py[k]) || !isfinite(m->pz[k]) ||
        !isfinite(m->ptime[k]))
      return MLCM_REJ_VALUE;
    /* Time moves on along the path (a fall stops a segment early). */
    if (!(m->ptime[k] > (k ? m->ptime[k - 1] : m->t))) return MLCM_REJ_VALUE;
  }
  /* Nothing beyond the lengths: the bytes depend only on the contents. */
  for (int k = m->plan_len; k < MCPLAN_PLANNER_PLAN_T_MAX_PLAN; k++)
    if (m->plan[k]) return MLCM_REJ_VALUE;
  for (int k = m->n_points; k < MCPLAN_PLANNER_PLAN_T_MAX_POINTS; k++)
    if (m->px[k] != 0 || m->py[k] != 0 || m->pz[k] != 0 || m->ptime[k] != 0)
      return MLCM_REJ_VALUE;
  return MLCM_ACCEPT;
}
