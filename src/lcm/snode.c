#include "lcm/snode.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "lcm/cli.h"
#include "lcm/fault.h"
#include "lcm/io.h"
#include "lcm/robot.h"
#include "lcm/terrain.h"
#include "mcplan/portable.h"
#include "mcplan/report.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"

struct mlcm_snode {
  mlcm_snode_cfg cfg;
  mcp_opts opts;
  lcm_t *lcm;
  mlcm_fault *fault; /* --fault-*: between LCM and the handlers */
  lcm_subscription_t *sub_action, *sub_status;
  mcp_world *world;
  const mcp_domain *dom;
  void *state;

  /* What the current cycle waits for. */
  long long run_id;
  int cycle, got_action, got_status, next_action;
  int last_accepted_cycle, last_accepted_action;
  mlcm_sresult *res;

  /* The planner followed (0: none yet, or let go), the cycles in a row it
   * has not answered, and whether the others were noted. */
  int64_t followed, answered_by; /* answered_by: whose action this cycle took */
  int silent, warned_other;

  /* on_miss_plan: the followed planner's last plan (its status of cycle
   * plan_cycle: plan[k] is its action for cycle plan_cycle + 1 + k), and
   * the step a miss ran this cycle (-1: held the last action). */
  int plan_cycle, plan_len, plan_step;
  int16_t plan[MLCM_MAX_PLAN]; /* (status best_plan[64]) */

  mcplan_robot_state_t out_state;
  mcplan_terrain_t out_terrain;
  mcplan_action_cmd_t in_action;
  mcplan_planner_status_t in_status, status;
  uint8_t *enc;
  int enc_size, state_len;
  int64_t terrain_id;
  mtf_terrain measured; /* --robot: the terrain as published */
  /* The world side's errors (a robot's perception and estimation, and a
   * world that is not the planner's model): what they are, the truth's
   * map they measure, their draws, and the estimated state published. */
  mcp_error_cfg err;
  mtf_terrain truth_map;
  mcp_rng rng_terrain, rng_state;
  void *est;

  /* The run in progress: pacing, the stop flag, wall-time storage (one
   * double a cycle, allocated at create). */
  double t0, next_terrain;
  volatile sig_atomic_t *stop;
  double *wall_ms;
  int wall_cap;
};

/* The error streams of the run's error seed (opts.view.seed), numbered as
 * the in-process view's (src/runtime/view.c): the same --seed draws the
 * same map error, state error and parameters over LCM as in mcplan-run,
 * and adding one error leaves the others' draws as they were
 * (tools/lcm-robot-test.sh errors checks a lockstep run against
 * mcplan-run's). */
enum { STREAM_TERRAIN = 1,
       STREAM_STATE = 2,
       STREAM_MODEL = 3 };

/* A measurement of map `t` in place, as the view's: N(0, sigma) on every
 * edge, height and box (mtf_jitter); a world with boxes (Cassie) keeps its
 * floor exact, only the obstacles are off. */
static int measure(mtf_terrain *t, double sigma, mcp_rng *rng) {
  if (t->n_boxes == 0) return mtf_jitter(t, sigma, rng);
  int np = t->n_platforms;
  mtf_platform floor[MTF_MAX_PLATFORMS];
  memcpy(floor, t->platform, sizeof floor[0] * (size_t)np);
  int rc = mtf_jitter(t, sigma, rng);
  t->n_platforms = np;
  memcpy(t->platform, floor, sizeof floor[0] * (size_t)np);
  return rc;
}

void mlcm_snode_cfg_default(mlcm_snode_cfg *c) {
  memset(c, 0, sizeof *c);
  mlcm_cli_default(&c->lcm);
  c->lockstep_timeout = 10.0;
  c->resend = 1.0;
  c->terrain_period = 2.0;
  c->status_wait = 0.2;
  c->switch_after = 3;
  mcp_opts_default(&c->opts);
}

/* A line to the program's log callback. */
__attribute__((format(printf, 2, 3))) static void say(const mlcm_snode *n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  mlcm_log_vsay(n->cfg.log, n->cfg.log_user, 0, fmt, ap);
  va_end(ap);
}

/* A planner id that sent something valid: remembered (the first
 * MLCM_MAX_PLANNERS) and counted once. */
static void saw_planner(mlcm_snode *n, int64_t id) {
  mlcm_sresult *res = n->res;
  int k = 0, kept = res->planners_seen < MLCM_MAX_PLANNERS ? res->planners_seen
                                                           : MLCM_MAX_PLANNERS;
  for (; k < kept; k++)
    if (res->planner_ids[k] == id) return;
  if (res->planners_seen >= MLCM_MAX_PLANNERS) return; /* not told apart */
  res->planner_ids[res->planners_seen++] = id;
}

/* A valid message of a planner not followed: ignored, counted, noted once. */
static void ignore_other(mlcm_snode *n, int64_t id, int *counter) {
  (*counter)++;
  if (n->warned_other) return;
  n->warned_other = 1;
  if (n->followed)
    say(n,
        "WARNING: another planner (id %lld) answers this world; following "
        "planner %lld only and ignoring the others (counted as "
        "actions_ignored_other_planner)",
        (long long)id, (long long)n->followed);
  else
    say(n,
        "WARNING: planner %lld answers, but this world follows planner %lld "
        "(--follow-planner) only",
        (long long)id, (long long)n->cfg.follow_planner);
}

/* A message that did not parse or check (r, an MLCM_REJ_*): counted by
 * reason. 1 if refused. */
static int refused(mlcm_snode *n, int r) {
  if (r == MLCM_ACCEPT) return 0;
  n->res->rejected[MLCM_REJ_SLOT(r)]++;
  return 1;
}

static void on_action(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  mlcm_snode *n = user;
  mcplan_action_cmd_t *m = &n->in_action;
  int r = mlcm_action_parse(rb->data, (int)rb->data_size, m);
  /* A valid action of this run for some cycle, first; then whose. */
  if (r == MLCM_ACCEPT) r = mlcm_action_check(m, n->dom, n->run_id, m->cycle);
  if (refused(n, r)) return;
  int64_t id = m->planner_id;
  saw_planner(n, id);
  if ((n->followed && id != n->followed) ||
      (!n->followed && n->cfg.follow_planner && id != n->cfg.follow_planner)) {
    ignore_other(n, id, &n->res->actions_ignored_other_planner);
    return;
  }
  int wanted = n->cycle + 1;
  /* A planner answering a repeated state sends the same command again. */
  if (m->cycle != wanted) {
    if (m->cycle == n->last_accepted_cycle && m->action == n->last_accepted_action)
      n->res->duplicates++;
    else
      n->res->rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)]++;
    return;
  }
  if (!n->followed) {
    /* The first answer for the cycle waited for: this planner, from now. */
    if (n->res->followed_planner && n->res->followed_planner != id)
      n->res->planner_switches++;
    say(n, "following planner %lld from cycle %d", (long long)id, wanted);
    n->followed = id;
    n->res->followed_planner = id;
    n->silent = 0;
  }
  if (n->got_action) {
    /* A second, different answer for the same cycle: the first stands. */
    if (m->action != n->next_action) n->res->rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)]++;
    else n->res->duplicates++;
    return;
  }
  n->got_action = 1;
  n->answered_by = id;
  n->next_action = m->action;
  n->last_accepted_cycle = m->cycle;
  n->last_accepted_action = m->action;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  mlcm_snode *n = user;
  mcplan_planner_status_t *m = &n->in_status;
  int r = mlcm_status_parse(rb->data, (int)rb->data_size, m);
  if (r == MLCM_ACCEPT) r = mlcm_status_check(m, n->dom, n->run_id, n->cycle);
  if (refused(n, r)) return;
  saw_planner(n, m->planner_id);
  /* Only the followed planner's, and only once it gave this cycle's
   * action: a status never describes another planner's answer. */
  if (m->planner_id != n->followed) {
    if (n->followed || (n->cfg.follow_planner && m->planner_id != n->cfg.follow_planner))
      ignore_other(n, m->planner_id, &n->res->statuses_ignored_other_planner);
    return;
  }
  if (n->got_status) return;
  n->got_status = 1;
  n->status = *m;
  /* A plan that starts with the action taken (MCDS's and UCT's do). */
  if (m->best_len > 0 && n->got_action && m->best_plan[0] == n->next_action) {
    n->plan_cycle = m->cycle;
    n->plan_len = m->best_len;
    memcpy(n->plan, m->best_plan, sizeof n->plan[0] * (size_t)m->best_len);
  }
}

/* The world side's errors, from the shared flags (opts.view.err, as
 * mcplan-run reads them; cfg.terrain_error, when set, for the terrain),
 * checked with the flag named; the model error applied to the world now,
 * once, before any state is made. */
int mlcm_snode_cfg_check(const mlcm_snode_cfg *cfg, char *why, size_t why_len) {
  mcp_error_cfg e = cfg->opts.view.err;
  if (cfg->terrain_error != 0) e.terrain = cfg->terrain_error;
  const char *bad = !(e.terrain >= 0 && e.terrain <= 1)        ? "--terrain-error"
                    : !(e.state_pos >= 0 && e.state_pos <= 1)  ? "--state-error-pos"
                    : !(e.state_vel >= 0 && e.state_vel <= 10) ? "--state-error-vel"
                    : !(e.model >= 0 && e.model <= 0.9)        ? "--model-error"
                                                               : NULL;
  if (bad) {
    snprintf(why, why_len,
             "%s: out of range (terrain-error in [0, 1] m, state-error-pos in "
             "[0, 1] m, state-error-vel in [0, 10] m/s, model-error in [0, 0.9])",
             bad);
    return MCP_ERR_ARG;
  }
  /* What a robot publishes is off: only a robot's messages (with a
   * snapshot the planner would plan from the exact state). */
  const char *needs_robot = e.terrain > 0     ? "--terrain-error"
                            : e.state_pos > 0 ? "--state-error-pos"
                            : e.state_vel > 0 ? "--state-error-vel"
                                              : NULL;
  if (needs_robot && !cfg->robot) {
    snprintf(why, why_len, "%s needs --robot (it is an error in what a robot publishes)",
             needs_robot);
    return MCP_ERR_ARG;
  }
  return MCP_OK;
}

static int setup_errors(mlcm_snode *n, char *why, size_t why_len) {
  if (mlcm_snode_cfg_check(&n->cfg, why, why_len)) return -1;
  mcp_error_cfg *e = &n->err;
  *e = n->opts.view.err;
  if (n->cfg.terrain_error != 0) e->terrain = n->cfg.terrain_error;
  if ((e->state_pos > 0 || e->state_vel > 0) && !mcp_world_has_estimator(n->world)) {
    snprintf(why, why_len,
             "%s: %s has no state estimator model (no floating base to "
             "put the error on)",
             e->state_pos > 0 ? "--state-error-pos" : "--state-error-vel",
             n->dom->name);
    return -1;
  }
  if (e->model > 0) {
    char reason[400];
    int rc = mcp_world_perturb(n->world, e->model,
                               mcp_rng_derive(n->opts.view.seed, STREAM_MODEL), reason,
                               sizeof reason);
    if (rc) {
      snprintf(why, why_len, "--model-error: %s", reason);
      return -1;
    }
  }
  return 0;
}

mlcm_snode *mlcm_snode_create(const mlcm_snode_cfg *cfg, lcm_t *lcm,
                              char *why, size_t why_len) {
  mlcm_snode *n = calloc(1, sizeof *n);
  if (!n) {
    snprintf(why, why_len, "out of memory");
    return NULL;
  }
  n->cfg = *cfg;
  n->opts = cfg->opts;
  n->opts.episode.sample_dt = cfg->sample_dt;
  n->lcm = lcm;
  /* The world's draws: stream 'w' (the planner's is 'p'). */
  n->fault = mlcm_fault_create(&cfg->lcm.fault, lcm, 'w', why, why_len);
  if (!n->fault) {
    free(n);
    return NULL;
  }
  n->world = mcp_world_create_on(&n->opts.world, n->opts.terrain_data, why, why_len);
  if (!n->world) {
    mlcm_fault_free(n->fault);
    free(n);
    return NULL;
  }
  n->dom = mcp_world_domain(n->world);
  if (mcp_opts_resolve(&n->opts, n->dom, why, why_len)) {
    mlcm_snode_free(n);
    return NULL;
  }
  if (n->dom->state_size > MCPLAN_ROBOT_STATE_T_MAX_STATE_BYTES) {
    snprintf(why, why_len, "%s states (%zu bytes) do not fit a message",
             n->dom->name, n->dom->state_size);
    mlcm_snode_free(n);
    return NULL;
  }
  if (setup_errors(n, why, why_len)) {
    mlcm_snode_free(n);
    return NULL;
  }
  n->enc_size = mlcm_msg_max_encoded();
  n->enc = malloc((size_t)n->enc_size);
  n->wall_cap = mcp_episode_cycles(n->opts.episode.duration, n->dom->cycle);
  if (n->wall_cap < 1) n->wall_cap = 1;
  n->wall_ms = malloc(sizeof *n->wall_ms * (size_t)n->wall_cap);
  n->state = mcp_buf_state(n->dom);
  n->est = mcp_buf_state(n->dom);
  n->sub_action = mlcm_fault_subscribe(n->fault, cfg->lcm.ch_action, on_action, n);
  n->sub_status = mlcm_fault_subscribe(n->fault, cfg->lcm.ch_status, on_status, n);
  if (!n->enc || !n->state || !n->est || !n->wall_ms || !n->sub_action || !n->sub_status) {
    snprintf(why, why_len, "out of memory or cannot subscribe");
    mlcm_snode_free(n);
    return NULL;
  }
  return n;
}

void mlcm_snode_free(mlcm_snode *n) {
  if (!n) return;
  mlcm_fault_free(n->fault); /* and the subscriptions */
  free(n->enc);
  free(n->state);
  free(n->est);
  free(n->wall_ms);
  mcp_world_free(n->world);
  free(n);
}

const mcp_world *mlcm_snode_world(const mlcm_snode *n) { return n->world; }
const mcp_opts *mlcm_snode_opts(const mlcm_snode *n) { return &n->opts; }
const mcp_error_cfg *mlcm_snode_errors(const mlcm_snode *n) { return &n->err; }

static double now(void) { return mcp_clock_monotonic_now(NULL); }

/* Handle messages until `until` (monotonic s) or `done` becomes true. */
static void pump(mlcm_snode *n, double until, const int *done,
                 volatile sig_atomic_t *stop) {
  for (;;) {
    if ((done && *done) || (stop && *stop)) return;
    double left = until - now();
    if (left < 0) left = 0;
    mlcm_fault_pump(n->fault, left);
    if (left <= 0) return;
  }
}

static void publish_state(mlcm_snode *n) {
  lcm_publish(n->lcm, n->cfg.lcm.ch_state, n->enc, n->state_len);
}

static void publish_terrain(mlcm_snode *n) {
  n->out_terrain.utime = mlcm_utime_now();
  int len = mcplan_terrain_t_encode(n->enc, 0, n->enc_size, &n->out_terrain);
  if (len > 0) lcm_publish(n->lcm, n->cfg.lcm.ch_terrain, n->enc, len);
}

/* --robot: the map published, the truth's as measured (with no terrain
 * error, the truth's lists as they are); a new terrain id when it
 * changed. */
static int remeasure(mlcm_snode *n) {
  n->measured = n->truth_map;
  if (n->err.terrain > 0) {
    int rc = measure(&n->measured, n->err.terrain, &n->rng_terrain);
    if (rc) return rc;
  }
  n->terrain_id = mlcm_terrain_fill_data(&n->out_terrain, n->dom->name, n->dom->cycle,
                                         &n->measured, "measured", 0, n->run_id);
  n->res->terrain_maps++;
  return MCP_OK;
}

/* The state a robot reports of `state`: with a state error, its floating
 * base estimated (mcp_world_estimate, fresh draws every cycle) into
 * n->est, which is returned; NULL when the world's own model cannot hold
 * the estimate (not published: the cycle is a miss). */
static const void *reported(mlcm_snode *n, const void *state) {
  if (!(n->err.state_pos > 0 || n->err.state_vel > 0)) return state;
  mcp_portable p;
  if (mcp_world_export(n->world, state, &p) != MCP_OK ||
      mcp_world_estimate(n->world, &p, n->err.state_pos, n->err.state_vel,
                         &n->rng_state) != MCP_OK ||
      mcp_world_import(n->world, &p, n->est) != MCP_OK) {
    n->res->estimates_refused++;
    return NULL;
  }
  n->res->estimates++;
  return n->est;
}

/* The action source of the world's episode: at ask the state goes out
 * (lockstep: and the action is waited for); at answer, after the world ran
 * the cycle, the boundary is waited for in real time and whatever the
 * planner sent is taken (nothing: the running action repeats, a miss). */
static int snode_ask(void *user, const mcp_episode *ep, const void *state,
                     int running) {
  mlcm_snode *n = user;
  const mcp_domain *d = n->dom;
  int c = ep->cycle;
  if (!n->cfg.lockstep) pump(n, n->t0 + c * d->cycle, NULL, n->stop);
  n->cycle = c;
  n->got_action = n->got_status = 0;
  if (n->cfg.robot && n->err.terrain_fresh && n->err.terrain > 0) {
    /* A map re-measured: a fresh error before every state, as the view
     * draws one before every cycle; the state names the new map. */
    int rc = remeasure(n);
    if (rc) return rc;
    publish_terrain(n);
  }
  const void *told = reported(n, state);
  if (!told) return MCP_OK; /* nothing to send: the cycle runs unanswered */
  int rc = mlcm_state_fill_world(&n->out_state, n->world, told, n->run_id, c,
                                 n->terrain_id, running, !n->cfg.robot);
  if (rc != MCP_OK) return rc;
  if (n->cfg.no_contact_flags) {
    mlcm_state_contacts_put(&n->out_state, NULL, 0);
  } else if (told != state) {
    /* The feet the robot feels are the truth's (its contact sensing has
     * no state error), as the in-process view hands its estimator. */
    mcp_obs to;
    d->observe(d->ctx, state, &to);
    mlcm_state_contacts_put(&n->out_state, to.contact, MLCM_FEET);
  }
  n->state_len = mcplan_robot_state_t_encode(n->enc, 0, n->enc_size, &n->out_state);
  publish_state(n);
  if (n->cfg.lockstep) {
    volatile sig_atomic_t *stop = n->stop;
    double give_up = now() + n->cfg.lockstep_timeout;
    while (!n->got_action && !*stop && now() < give_up) {
      double next = now() + n->cfg.resend;
      pump(n, next < give_up ? next : give_up, &n->got_action, stop);
      /* A planner that started late missed the terrain too: again with
       * the state, or it would reject the state until the next cycle. */
      if (!n->got_action && !*stop && now() < give_up) {
        publish_terrain(n); /* (encodes into the same buffer) */
        n->state_len = mcplan_robot_state_t_encode(n->enc, 0, n->enc_size, &n->out_state);
        publish_state(n);
      }
    }
    if (n->got_action)
      pump(n, now() + n->cfg.status_wait, &n->got_status, stop);
  }
  return MCP_OK;
}

static int snode_answer(void *user, const mcp_episode *ep, int *next,
                        mcp_cycle_stats *st, double *wall_ms) {
  mlcm_snode *n = user;
  mlcm_sresult *res = n->res;
  if (!n->cfg.lockstep) {
    double boundary = n->t0 + (ep->cycle + 1) * n->dom->cycle;
    if (now() > boundary) res->overruns++;
    pump(n, boundary, NULL, n->stop);
  }
  if (now() >= n->next_terrain) {
    publish_terrain(n);
    n->next_terrain = now() + n->cfg.terrain_period;
  }
  if (!ep->acc.terminal) {
    n->plan_step = -1;
    if (n->got_action) {
      *next = n->next_action;
      res->actions++;
    } else {
      res->misses++;
      /* --on-miss plan: the step of the last plan meant for the next
       * cycle, if the world has followed that plan up to now (the action
       * that ran is the plan's step before it); else the last action. */
      int k = ep->cycle + 1 - (n->plan_cycle + 1);
      if (n->cfg.on_miss_plan && n->plan_cycle >= 0 && k >= 1 && k < n->plan_len &&
          *next == n->plan[k - 1]) {
        n->plan_step = n->plan[k];
        *next = n->plan_step;
        res->misses_plan_steps++;
      }
    }
  }
  /* A followed planner silent for switch_after cycles is let go here,
   * between cycles: the next cycle's answer may come from another. */
  n->silent = n->got_action ? 0 : n->silent + 1;
  if (n->followed && !n->cfg.follow_planner && n->cfg.switch_after > 0 &&
      n->silent >= n->cfg.switch_after) {
    say(n,
        "planner %lld has not answered for %d cycles; from cycle %d the "
        "first planner to answer is followed",
        (long long)n->followed,
        n->silent, ep->cycle + 2);
    n->followed = 0;
    n->warned_other = 0;
    n->plan_cycle = -1; /* the next planner's plans only */
  }
  memcpy(res->faults, mlcm_fault_counts(n->fault), sizeof res->faults);
  if (!n->got_status) return 0;
  const mcplan_planner_status_t *s = &n->status;
  st->sim_seconds = s->sim_seconds;
  st->rollouts = s->rollouts;
  st->nodes_used = s->nodes_used;
  st->nodes_free = s->nodes_free;
  st->high_water = s->high_water;
  st->end = (mcp_end)s->end;
  st->best_reward = s->best_reward;
  *wall_ms = 1e3 * s->wall_seconds;
  res->statuses++;
  res->have_status = 1;
  res->planner_kind = s->planner;
  res->horizon = s->horizon;
  res->budget = s->budget;
  res->cp = s->cp;
  res->planner_seed = (unsigned long long)s->seed;
  res->p_planned = s->planned;
  res->p_deadline_misses = s->deadline_misses;
  res->p_resent = s->resent;
  res->p_other_planners = s->other_planners;
  for (int r = 0; r < MLCM_REJ__COUNT; r++) res->p_rejected[r] = s->rejected[r];
  for (int k = 0; k < MLCM_FAULT__COUNT; k++) res->p_faults[k] = s->faults[k];
  return 1;
}

static void snode_on_cycle(void *user, int c, const mcp_obs *obs, int action,
                           const mcp_cycle_stats *st) {
  mlcm_snode *n = user;
  const mcp_domain *d = n->dom;
  if (n->cfg.trace) mcp_report_trace_row(n->cfg.trace, d, c, obs, action, st);
  if (n->cfg.verbose && n->cfg.log) {
    char line[256];
    snprintf(line, sizeof line, "cycle %d: x %.2f, ran %s, next %s%s, planner %lld",
             c, obs->x, d->action_names[action],
             d->action_names[n->got_action       ? n->next_action
                             : n->plan_step >= 0 ? n->plan_step
                                                 : action],
             n->got_action ? "" : n->plan_step >= 0 ? " (MISS: the plan's next step)"
                                                    : " (MISS: repeated)",
             n->got_action ? (long long)n->answered_by : 0LL);
    n->cfg.log(n->cfg.log_user, 1, line);
  }
}

static void snode_on_sample(void *user, const mcp_obs *obs) {
  mlcm_snode *n = user;
  n->cfg.on_sample(n->cfg.user, obs);
}

int mlcm_snode_run(mlcm_snode *n, volatile sig_atomic_t *stop,
                   mlcm_sresult *res) {
  memset(res, 0, sizeof *res);
  res->ep.fell_at = -1.0;
  n->res = res;
  n->stop = stop;
  mcp_episode ep;
  int rc = mcp_episode_begin(&ep, &n->opts.episode, n->world, n->state,
                             n->wall_ms, n->wall_cap, snode_on_cycle,
                             n->cfg.on_sample ? snode_on_sample : NULL, n);
  if (rc) return rc;
  n->run_id = mlcm_draw_id();
  res->run_id = n->run_id;
  n->last_accepted_cycle = -1;
  /* A new run follows afresh (the run before may have had another). */
  n->followed = 0;
  n->silent = 0;
  n->warned_other = 0;
  n->plan_cycle = -1;
  n->plan_step = -1;
  /* Every run draws its errors afresh from the same seeds: each run of
   * a --repeat is the run mcplan-run makes with these flags. */
  mcp_rng_seed(&n->rng_terrain, mcp_rng_derive(n->opts.view.seed, STREAM_TERRAIN));
  mcp_rng_seed(&n->rng_state, mcp_rng_derive(n->opts.view.seed, STREAM_STATE));
  if (n->cfg.robot) {
    /* What a robot measured: the true lists with perception error. */
    rc = mcp_world_terrain_data(n->world, &n->truth_map);
    if (rc) return rc;
    rc = remeasure(n);
    if (rc) return rc;
  } else {
    n->terrain_id = mlcm_terrain_fill(&n->out_terrain, n->world,
                                      mcp_world_terrain(n->world),
                                      n->opts.world.terrain_seed, n->run_id);
  }
  publish_terrain(n);
  n->t0 = now();
  n->next_terrain = n->t0 + n->cfg.terrain_period;
  mcp_action_source src = {snode_ask, snode_answer, n};
  while (!rc && !mcp_episode_done(&ep) && !*stop) rc = mcp_episode_step(&ep, &src);
  mcp_episode_end(&ep, &res->ep);
  memcpy(res->faults, mlcm_fault_counts(n->fault), sizeof res->faults);
  return rc;
}
