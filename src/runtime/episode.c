/* The episode stepper (begin / step / end) and the in-process episode, whose
 * action source is the planner itself. The LCM world node (src/lcm/snode.c)
 * runs the same stepper with actions from messages. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/runtime.h"

void mcp_episode_cfg_default(mcp_episode_cfg *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->duration = 30.0;
  cfg->first_action = -1;
}

const char *mcp_cause_name(int cause) {
  static const char *const names[MCP_CAUSE__COUNT] = {"none", "fall", "contact", "short"};
  return cause >= 0 && cause < MCP_CAUSE__COUNT ? names[cause] : NULL;
}

int mcp_episode_cycles(double duration, double cycle) {
  return (int)ceil(duration / cycle - 1e-9);
}

int mcp_episode_begin(mcp_episode *ep, const mcp_episode_cfg *cfg,
                      mcp_world *world, void *state, double *wall_ms,
                      int wall_cap, mcp_cycle_cb on_cycle,
                      mcp_sample_cb on_sample, void *user) {
  memset(ep, 0, sizeof *ep);
  ep->res.fell_at = -1.0;
  if (!cfg || !world || !state || !(cfg->duration > 0) || !(cfg->noise >= 0) ||
      !isfinite(cfg->duration) || (cfg->hand_to && cfg->hand_cycle < 0))
    return MCP_ERR_ARG;
  const mcp_domain *d = mcp_world_domain(world);
  int action = cfg->first_action >= 0 ? cfg->first_action : d->default_action;
  if (action < 0 || action >= d->n_actions) return MCP_ERR_ACTION;
  int cycles = mcp_episode_cycles(cfg->duration, d->cycle);
  if (cycles < 1) return MCP_ERR_ARG;
  if (wall_ms && wall_cap < cycles) return MCP_ERR_SIZE;
  if (!wall_ms) {
    wall_ms = malloc(sizeof *wall_ms * (size_t)cycles);
    if (!wall_ms) return MCP_ERR_SIZE;
    ep->own_wall = 1;
  }
  ep->dom = d;
  ep->cycles = cycles;
  ep->action = action;
  ep->cfg = *cfg;
  ep->world = world;
  ep->state = state;
  ep->wall_ms = wall_ms;
  ep->on_cycle = on_cycle;
  ep->on_sample = on_sample;
  ep->user = user;
  mcp_rng_seed(&ep->noise, cfg->noise_seed);
  mcp_world_start(world, state);
  return MCP_OK;
}

int mcp_episode_done(const mcp_episode *ep) {
  return ep->acc.terminal || ep->cycle >= ep->cycles;
}

/* One planned cycle's statistics into the sums and maxima. */
static void tally(mcp_episode *ep, const mcp_cycle_stats *st, double ms) {
  mcp_episode_result *res = &ep->res;
  ep->planned++;
  ep->sim_sum += st->sim_seconds;
  ep->rollouts_sum += st->rollouts;
  ep->wall_sum += ms;
  if (st->sim_seconds > res->sim_seconds_per_cycle_max)
    res->sim_seconds_per_cycle_max = st->sim_seconds;
  if (ms > res->wall_ms_per_cycle_max) res->wall_ms_per_cycle_max = ms;
  if (ep->timed < ep->cycles) ep->wall_ms[ep->timed++] = ms;
  if (st->high_water > res->pool_high_water) res->pool_high_water = st->high_water;
  if ((int)st->end >= 0 && st->end < MCP_END__COUNT) res->end_counts[st->end]++;
  res->check_cycles += st->checked > 0;
  res->checked += st->checked;
  res->checked_fell += st->checked_fell;
  res->check_switched += st->check_switched;
  res->check_switched_first += st->check_switched_first;
}

int mcp_episode_step(mcp_episode *ep, const mcp_action_source *src) {
  if (!ep->dom || !src || !src->ask || !src->answer) return MCP_ERR_ARG;
  if (mcp_episode_done(ep)) return MCP_ERR_ARG;
  const mcp_domain *d = ep->dom;
  mcp_obs obs;
  d->observe(d->ctx, ep->state, &obs);
  int rc = src->ask(src->user, ep, ep->state, ep->action);
  if (rc < 0) return rc;
  rc = mcp_world_cycle(ep->world, ep->state, ep->action, ep->cfg.noise,
                       &ep->noise, &ep->acc, ep->cfg.sample_dt, ep->on_sample,
                       ep->user);
  if (rc < 0) return rc;
  int next = ep->action;
  mcp_cycle_stats st;
  memset(&st, 0, sizeof st);
  double ms = 0;
  rc = src->answer(src->user, ep, &next, &st, &ms);
  if (rc < 0) return rc;
  if (next < 0 || next >= d->n_actions) return MCP_ERR_ACTION;
  if (rc > 0) tally(ep, &st, ms);
  if (ep->on_cycle) ep->on_cycle(ep->user, ep->cycle, &obs, ep->action, &st);
  ep->cycle++;
  ep->res.cycles = ep->cycle;
  ep->action = next;
  return MCP_OK;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void mcp_episode_end(mcp_episode *ep, mcp_episode_result *out) {
  mcp_episode_result *res = &ep->res;
  const mcp_features *acc = &ep->acc;
  if (ep->dom) {
    if (acc->terminal) res->fell_at = acc->time;
    /* Summing steps drifts in the last digits; a full run lasted exactly
     * its cycles. */
    res->duration = acc->terminal ? acc->time : res->cycles * ep->dom->cycle;
    res->success = res->cycles == ep->cycles && mcp_world_success(ep->world, acc);
    res->terminal_cause = res->success                            ? MCP_CAUSE_NONE
                          : acc->terminal == MCP_TERMINAL_CONTACT ? MCP_CAUSE_CONTACT
                          : acc->terminal                         ? MCP_CAUSE_FALL
                                                                  : MCP_CAUSE_SHORT;
    res->distance = acc->progress;
    res->rms_velocity_error =
        acc->time > 0 ? sqrt(acc->vel_err2 / acc->time) : 0;
  }
  if (ep->planned) {
    res->sim_seconds_per_cycle_mean = ep->sim_sum / ep->planned;
    res->rollouts_per_cycle_mean = ep->rollouts_sum / ep->planned;
    res->wall_ms_per_cycle_mean = ep->wall_sum / ep->planned;
    qsort(ep->wall_ms, (size_t)ep->timed, sizeof ep->wall_ms[0], cmp_double);
    int k = (int)ceil(0.99 * ep->timed) - 1;
    res->wall_ms_per_cycle_p99 = ep->wall_ms[k < 0 ? 0 : k];
  }
  if (out) *out = *res;
  if (ep->own_wall) free(ep->wall_ms);
  ep->wall_ms = NULL;
  ep->own_wall = 0;
}

/* The in-process action source: the planner plans at ask, from the state
 * at the cycle's start, and its choice is the answer. */
static int planner_ask(void *user, const mcp_episode *ep, const void *state,
                       int running) {
  mcp_episode_planner *s = user;
  s->next = running;
  /* A hand-over: the second planner from its cycle on, fresh at the first. */
  mcp_planner *p = s->p;
  if (ep && ep->cfg.hand_to && ep->cycle >= ep->cfg.hand_cycle) {
    p = ep->cfg.hand_to;
    if (ep->cycle == ep->cfg.hand_cycle) mcp_planner_reset(p);
  }
  double t0 = mcp_clock_monotonic_now(NULL);
  int rc = mcp_planner_plan(p, state, running, &s->clock, &s->next, &s->st);
  s->ms = 1e3 * (mcp_clock_monotonic_now(NULL) - t0);
  /* A diagnosis of the planner's state, after its clock stopped. */
  if (rc == MCP_OK && ep && ep->cfg.on_plan)
    ep->cfg.on_plan(ep->cfg.plan_user, ep->cycle, state, running, s->next);
  return rc;
}

static int planner_answer(void *user, const mcp_episode *ep, int *next,
                          mcp_cycle_stats *st, double *wall_ms) {
  (void)ep;
  mcp_episode_planner *s = user;
  *next = s->next;
  *st = s->st;
  *wall_ms = s->ms;
  return 1;
}

int mcp_episode_run(const mcp_episode_cfg *cfg, mcp_world *world,
                    mcp_planner *p, void *state, mcp_cycle_cb on_cycle,
                    mcp_sample_cb on_sample, void *user,
                    mcp_episode_result *res) {
  memset(res, 0, sizeof *res);
  res->fell_at = -1.0;
  if (!p) return MCP_ERR_ARG;
  mcp_episode ep;
  int rc = mcp_episode_begin(&ep, cfg, world, state, NULL, 0, on_cycle,
                             on_sample, user);
  if (rc) return rc;
  mcp_planner_reset(p);
  mcp_episode_planner ps;
  mcp_action_source src = mcp_episode_planner_source(&ps, p);
  while (!rc && !mcp_episode_done(&ep)) rc = mcp_episode_step(&ep, &src);
  mcp_episode_end(&ep, res);
  return rc;
}

mcp_action_source mcp_episode_planner_source(mcp_episode_planner *s,
                                             mcp_planner *p) {
  memset(s, 0, sizeof *s);
  s->p = p;
  s->clock = mcp_clock_monotonic();
  mcp_action_source src = {planner_ask, planner_answer, s};
  return src;
}
