/* Recorded messages into plain structs (mcplan/lcm.h, mlcm_rec_*): the
 * decoding and checks of msg.c, plan.c and terrain.c, for a program that
 * reads an lcm-logger file without the generated message types. */
#include <stdio.h>
#include <string.h>

#include "lcm/msg.h"
#include "lcm/plan.h"
#include "lcm/robot.h"
#include "lcm/terrain.h"

_Static_assert(MLCM_MAX_STATE_BYTES == MCPLAN_ROBOT_STATE_T_MAX_STATE_BYTES &&
                   MLCM_MAX_PLAN == MCPLAN_PLANNER_PLAN_T_MAX_PLAN &&
                   MLCM_MAX_PLAN_POINTS == MCPLAN_PLANNER_PLAN_T_MAX_POINTS,
               "mcplan/lcm.h sizes follow the message types");

int mlcm_rec_terrain_read(const void *buf, int len, const char *model,
                          mlcm_rec_terrain *out, mcp_world **world, char *why,
                          size_t why_len) {
  mcplan_terrain_t m, mine; /* (on the stack: no state kept between calls) */
  mtf_terrain lists;
  *world = NULL;
  int r = mlcm_terrain_parse(buf, len, &m);
  if (r == MLCM_ACCEPT) r = mlcm_terrain_check(&m);
  if (r != MLCM_ACCEPT) {
    snprintf(why, why_len, "terrain message refused (%s)", mlcm_rej_name(r));
    return r;
  }
  memset(out, 0, sizeof *out);
  mlcm_name_get(m.domain, out->domain);
  mlcm_name_get(m.kind, out->kind);
  out->seed = (uint64_t)m.terrain_seed;
  out->run_id = m.run_id;
  out->terrain_id = m.terrain_id;
  out->cycle = m.cycle;
  mcp_world_cfg wc = {out->domain, out->kind, out->seed, model};
  mcp_world *w = mcp_world_create(&wc, why, why_len);
  if (!w || mlcm_terrain_fill(&mine, w, out->kind, out->seed, m.run_id) != m.terrain_id) {
    /* Not a generator's (or not this one's): the lists themselves. */
    mcp_world_free(w);
    w = NULL;
    if (mlcm_terrain_get(&m, &lists) == MLCM_ACCEPT)
      w = mcp_world_create_on(&wc, &lists, why, why_len);
  }
  *world = w;
  return MLCM_ACCEPT;
}

int mlcm_rec_state_read(const void *buf, int len, const mcp_world *w,
                        int64_t terrain_id, void *scratch, mlcm_rec_state *out) {
  mcplan_robot_state_t m;
  int r = mlcm_state_parse(buf, len, &m);
  if (r == MLCM_ACCEPT) r = mlcm_state_check_world(&m, w, terrain_id, 0, scratch);
  if (r != MLCM_ACCEPT) return r;
  out->run_id = m.run_id;
  out->cycle = m.cycle;
  out->executing = m.executing;
  return MLCM_ACCEPT;
}

/* Whose message, of which run and cycle: the same in plans and statuses. */
#define HEAD(o, m) ((o)->run_id = (m).run_id, (o)->planner_id = (m).planner_id, (o)->cycle = (m).cycle)

int mlcm_rec_plan_read(const void *buf, int len, const mcp_domain *d, mlcm_rec_plan *out) {
  mcplan_planner_plan_t m;
  int r = mlcm_plan_parse(buf, len, &m);
  if (r == MLCM_ACCEPT) r = mlcm_plan_check(&m, d);
  if (r != MLCM_ACCEPT) return r;
  HEAD(out, m);
  out->executing = m.executing;
  out->n_points = m.n_points;
  out->falls = m.plan_falls;
  memcpy(out->t, m.ptime, sizeof out->t);
  for (int k = 0; k < MLCM_MAX_PLAN; k++) out->plan[k] = m.plan[k];
  for (int k = 0; k < MLCM_MAX_PLAN_POINTS; k++) {
    out->pt[k][0] = m.px[k];
    out->pt[k][1] = m.py[k];
    out->pt[k][2] = m.pz[k];
  }
  return MLCM_ACCEPT;
}

int mlcm_rec_status_read(const void *buf, int len, mlcm_rec_status *out) {
  mcplan_planner_status_t m;
  int r = mlcm_status_parse(buf, len, &m);
  if (r != MLCM_ACCEPT) return r;
  HEAD(out, m);
  out->planner = m.planner;
  out->action = m.action;
  out->rollouts = m.rollouts;
  out->end = m.end;
  out->deadline_met = m.deadline_met;
  out->wall_seconds = m.wall_seconds;
  out->deadline = m.deadline;
  out->sim_seconds = m.sim_seconds;
  return MLCM_ACCEPT;
}
