#include "lcm/pnode.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/cli.h"
#include "lcm/fault.h"
#include "lcm/io.h"
#include "lcm/plan.h"
#include "lcm/robot.h"
#include "lcm/terrain.h"
#include "mcplan/estimate.h"
#include "mcplan/portable.h"
#include "mcplan/report.h"
#include "mcplan/runtime.h"

/* Stale states of consecutive cycles after which the world is taken to have
 * restarted under the same run id (one forged message cannot lock the
 * planner out). */
#define STALE_FOLLOW 3

struct mlcm_pnode {
  mlcm_pnode_cfg cfg;
  lcm_t *lcm;
  mlcm_fault *fault; /* --fault-*: between LCM and the handlers */
  lcm_subscription_t *sub_state, *sub_terrain, *sub_status;
  int64_t id;       /* this planner's id, in all it sends */
  int warned_other; /* another planner's status was noted */

  /* The model. */
  mcp_world *world;
  const mcp_domain *dom;
  mcp_planner_cfg pcfg;
  mcp_planner *planner;
  void *pbuf;
  size_t pbuf_size;
  int64_t terrain_id;
  char kind[17];
  int64_t failed_id; /* an announced terrain we could not rebuild */
  int warned_domain, run_changes;

  /* The terrain a message asked for. */
  mlcm_terrain_src want;

  /* The run followed and the newest state not yet planned from. */
  int64_t run_id;
  int last_cycle, stale_streak, stale_cycle, reset_due;
  double last_t;
  int has_pending, pending_cycle, pending_exec;
  double pending_arrival;
  void *pending, *scratch; /* state_size bytes each */

  /* The robot-side estimation (--contact-base, --state-kalman, --ground-fix,
   * --map-fusion, --edge-margin, --model-id, ...: estimate.c, as mcplan-run
   * runs it in process) on the model, or NULL: the reports as they are.
   * est_run: the run whose first map it has (a terrain message of another
   * run starts it anew); pending_port: the pending state's report,
   * pending_felt the feet it says the robot feels (n_felt 0: no contact
   * sensing, the estimator takes the feet the legs load). */
  mcp_est *est;
  int64_t est_run;
  mcp_portable pending_port;
  int pending_felt[MLCM_FEET], pending_n_felt;
  int warned_est;
  char preset_flags[256]; /* what --preset expanded to */

  /* Deadline keeping: the learned overshoot, s, and this cycle's clock. */
  double guard, clock_rate;

  /* The last answer, for a repeated state. */
  int answered_cycle;

  mlcm_pcounts counts;
  mcplan_robot_state_t in_state;
  mcplan_terrain_t in_terrain, own_terrain;
  mcplan_action_cmd_t out_action;
  mcplan_planner_status_t out_status, in_status;
  mcplan_planner_plan_t out_plan;
  const void *plan_states[MCPLAN_PLANNER_PLAN_T_MAX_POINTS];
  FILE *trace_plan; /* --trace-plan, buffered in trace_buf */
  char *trace_buf;
  uint8_t *enc;
  int enc_size;
};

void mlcm_pnode_cfg_default(mlcm_pnode_cfg *c) {
  memset(c, 0, sizeof *c);
  mlcm_cli_default(&c->lcm);
  c->margin = 0.03;
  c->follow_terrain = 1;
  mcp_opts_default(&c->opts);
}

/* A line to the program's log callback. */
__attribute__((format(printf, 3, 4))) static void say(const mlcm_pnode *n, int cycle_line, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  mlcm_log_vsay(n->cfg.log, n->cfg.log_user, cycle_line, fmt, ap);
  va_end(ap);
}

/* What build_model makes for a world, freed: the planner's threads
 * stopped before its buffer goes, then the buffers, the estimator and the
 * world (NULLs ignored). */
static void model_free(mcp_planner *p, void *pbuf, void *pending, void *scratch, mcp_est *est,
                       mcp_world *w) {
  mcp_planner_stop(p);
  free(pbuf);
  free(pending);
  free(scratch);
  mcp_est_free(est);
  mcp_world_free(w);
}

/* World, planner and state buffers for the flags' world (src NULL: the
 * flags' generator or --terrain-file) or the lists a terrain message
 * carries; the old ones are kept until the new ones exist. */
static int build_model(mlcm_pnode *n, const mlcm_terrain_src *src,
                       char *why, size_t why_len) {
  mcp_opts o = n->cfg.opts;
  if (src) mlcm_terrain_world_cfg(src, &o.world);
  mcp_world *w = mcp_world_create_on(&o.world, src ? &src->data : o.terrain_data,
                                     why, why_len);
  if (!w) return MCP_ERR_CONFIG;
  /* One context per planner thread (Cassie: its own mjData each). */
  if (mcp_world_threads(w, o.planner.threads) != MCP_OK) {
    snprintf(why, why_len, "cannot make %d thread contexts", o.planner.threads);
    mcp_world_free(w);
    return MCP_ERR_SIZE;
  }
  const mcp_domain *d = mcp_world_domain(w);
  if (d->state_size > MCPLAN_ROBOT_STATE_T_MAX_STATE_BYTES) {
    snprintf(why, why_len, "%s states (%zu bytes) do not fit a message",
             d->name, d->state_size);
    mcp_world_free(w);
    return MCP_ERR_SIZE;
  }
  if (mcp_opts_resolve(&o, d, why, why_len)) {
    mcp_world_free(w);
    return MCP_ERR_CONFIG;
  }
  /* What only a world in process can do: the daemon injects no error and
   * knows no truth. */
  const mcp_view_cfg *vc = &o.view;
  const char *inproc = vc->world_samples > 0                      ? "--world-samples"
                       : vc->exact_near > 0                       ? "--exact-near"
                       : vc->diagnose                             ? "--diagnose"
                       : vc->model_known                          ? "--model-known"
                       : vc->model_only > 0                       ? "--model-error-only"
                       : vc->state_error_axes                     ? "--state-error-axes"
                       : vc->map_fusion && !vc->err.terrain_fresh ? "--map-fusion"
                                                                  : NULL;
  if (inproc && !strcmp(inproc, "--map-fusion")) {
    snprintf(why, why_len,
             "--map-fusion needs --terrain-error-fresh: tell the daemon the world "
             "re-measures its map (as in process)");
    mcp_world_free(w);
    return MCP_ERR_CONFIG;
  }
  if (inproc) {
    snprintf(why, why_len,
             "%s: in process only (mcplan-run, mcplan-experiment): the daemon injects no "
             "error and knows no truth",
             inproc);
    mcp_world_free(w);
    return MCP_ERR_CONFIG;
  }
  mcp_est *est = NULL;
  if (mcp_est_needed(&o.view)) {
    /* The identification allows for the noise the planner models, as
     * mcplan-run's. */
    o.view.model_id_noise = o.planner.plan_noise;
    est = mcp_est_open(w, &o.view, src ? &src->data : o.terrain_data, NULL, 0, why, why_len);
    if (!est) {
      mcp_world_free(w);
      return MCP_ERR_CONFIG;
    }
  }
  mcp_planner_cfg pc = o.planner;
  if (n->cfg.no_deadline)
    pc.deadline = 0;
  else if (!(pc.deadline > 0))
    pc.deadline = d->cycle - n->cfg.margin;
  if (!(pc.deadline >= 0) || (!n->cfg.no_deadline && pc.deadline <= 0)) {
    snprintf(why, why_len, "margin %.3f s leaves no time in a %.3f s cycle",
             n->cfg.margin, d->cycle);
    mcp_est_free(est);
    mcp_world_free(w);
    return MCP_ERR_CONFIG;
  }
  size_t need = mcp_planner_size(&pc, d);
  void *pbuf = need ? mcp_buf_alloc(need) : NULL;
  void *pending = mcp_buf_alloc(d->state_size);
  void *scratch = mcp_buf_alloc(d->state_size);
  int err = 0;
  mcp_planner *p = pbuf ? mcp_planner_init(&pc, d, pbuf, need, &err) : NULL;
  if (!p || !pending || !scratch) {
    if (!need || err == MCP_ERR_CONFIG)
      mcp_opts_planner_why(&pc, d, why, why_len);
    else
      snprintf(why, why_len, "planner: %s", mcp_strerror(err ? err : MCP_ERR_SIZE));
    model_free(p, pbuf, pending, scratch, est, w);
    return err ? err : MCP_ERR_SIZE;
  }
  model_free(n->planner, n->pbuf, n->pending, n->scratch, n->est, n->world);
  n->est = est;
  n->est_run = src ? n->in_terrain.run_id : 0;
  mcp_opts_preset_expansion(&o, n->preset_flags, sizeof n->preset_flags);
  n->world = w;
  n->dom = d;
  n->pcfg = pc;
  n->planner = p;
  n->pbuf = pbuf;
  n->pbuf_size = need;
  n->pending = pending;
  n->scratch = scratch;
  snprintf(n->kind, sizeof n->kind, "%s", mcp_world_terrain(w));
  n->terrain_id = mlcm_terrain_fill(&n->own_terrain, w, n->kind,
                                    o.world.terrain_seed, 1);
  n->has_pending = 0;
  n->reset_due = 1;
  n->warned_domain = 0;
  /* Until an overshoot has been seen: a tenth of the deadline. */
  n->guard = 0.1 * pc.deadline;
  return 0;
}

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  mlcm_pnode *n = user;
  mcplan_robot_state_t *m = &n->in_state;
  int r = mlcm_state_parse(rb->data, (int)rb->data_size, m);
  if (r == MLCM_ACCEPT)
    r = mlcm_state_check_world(m, n->world, n->terrain_id, n->cfg.portable_only,
                               n->scratch);
  if (r != MLCM_ACCEPT) {
    n->counts.rejected[MLCM_REJ_SLOT(r)]++;
    /* Say once why a world's states do not fit, not once a cycle. */
    if (r == MLCM_REJ_DOMAIN && !n->warned_domain) {
      char dom[17];
      mlcm_name_get(m->domain, dom);
      say(n, 0,
          "rejecting states of %s (%d-byte states, "
          "terrain %016llx): the model is %s (%zu bytes, %s terrain "
          "%016llx); start the planner with the world's --domain "
          "(and --terrain-file or --terrain and --terrain-seed), or let "
          "it hear the terrain message",
          dom, (int)m->state_size,
          (unsigned long long)m->terrain_id, n->dom->name,
          n->dom->state_size, n->kind, (unsigned long long)n->terrain_id);
      n->warned_domain = 1;
    }
    return;
  }
  if (m->run_id != n->run_id) {
    /* A flood of forged run ids must not flood the log too. */
    if (n->run_changes++ < 10)
      say(n, 0, "following run %016llx from cycle %d",
          (unsigned long long)m->run_id, (int)m->cycle);
    n->run_id = m->run_id;
    n->reset_due = 1;
    n->answered_cycle = -1;
  } else if (m->cycle < n->last_cycle) {
    /* Only a stale run that itself moves on counts towards following it,
     * so replaying one old message again and again never does. */
    n->stale_streak = n->stale_streak && m->cycle == n->stale_cycle + 1
                          ? n->stale_streak + 1
                          : 1;
    n->stale_cycle = m->cycle;
    if (n->stale_streak < STALE_FOLLOW) {
      n->counts.rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)]++;
      return;
    }
    say(n, 0,
        "run %016llx went back to cycle %d; "
        "following it",
        (unsigned long long)m->run_id, (int)m->cycle);
    n->reset_due = 1;
    n->answered_cycle = -1;
  } else if (m->cycle > n->last_cycle && n->last_cycle >= 0 &&
             fabs((m->t - n->last_t) - (m->cycle - n->last_cycle) * n->dom->cycle) >
                 0.5 * n->dom->cycle) {
    /* Time must advance with the cycle number: a cycle field changed on
     * the way would otherwise make every real state look stale. */
    n->counts.rejected[MLCM_REJ_SLOT(MLCM_REJ_CYCLE)]++;
    return;
  } else if (m->cycle == n->last_cycle) {
    /* A repeat (lockstep resends while it waits): answer from the cache. */
    n->stale_streak = 0;
    if (n->answered_cycle == m->cycle + 1) {
      int len = mcplan_action_cmd_t_encode(n->enc, 0, n->enc_size, &n->out_action);
      if (len > 0) lcm_publish(n->lcm, n->cfg.lcm.ch_action, n->enc, len);
      n->counts.resent++;
    }
    return;
  }
  n->stale_streak = 0;
  n->last_cycle = m->cycle;
  if (n->cfg.portable_only || m->state_size != (int32_t)n->dom->state_size)
    n->counts.from_portable++;
  n->last_t = m->t;
  memcpy(n->pending, n->scratch, n->dom->state_size);
  /* The estimator works on the report: the message's portable state as
   * it came, or the snapshot's. */
  if (n->est && ((n->cfg.portable_only || m->state_size != (int32_t)n->dom->state_size)
                     ? mlcm_portable_get(m, &n->pending_port) != MLCM_ACCEPT
                     : mcp_world_export(n->world, n->pending, &n->pending_port) != MCP_OK)) {
    n->counts.rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)]++;
    return;
  }
  /* (checked with the state: 0 or MLCM_FEET) */
  n->pending_n_felt = mlcm_state_contacts_get(m, n->pending_felt);
  n->pending_cycle = m->cycle;
  n->pending_exec = m->executing;
  /* The deadline holds from the state's publication: a state that spent
   * time on the way (a slow network, a queue read late) leaves that much
   * less. The age comes from its stamp against our wall clock, so it is
   * only used when plausible (0 to a cycle: two machines' clocks that
   * disagree more make it 0); ignore_stamps turns it off. */
  double age = n->cfg.ignore_stamps ? 0 : (double)(mlcm_utime_now() - m->utime) / 1e6;
  if (!(age > 0 && age < n->dom->cycle)) age = 0;
  n->pending_arrival = mcp_clock_monotonic_now(NULL) - age;
  n->has_pending = 1;
}

/* Statuses on our own channel: ours come back (LCM loops them back); any
 * other planner id means two planners answer one world. */
static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  mlcm_pnode *n = user;
  mcplan_planner_status_t *m = &n->in_status;
  /* A well-formed status of our domain (any run, any cycle): a mutated or
   * foreign message is not taken for a planner. */
  if (mlcm_status_parse(rb->data, (int)rb->data_size, m) != MLCM_ACCEPT ||
      mlcm_status_check(m, n->dom, m->run_id, m->cycle) != MLCM_ACCEPT ||
      m->planner_id == n->id)
    return;
  n->counts.other_planners++;
  if (n->warned_other) return;
  n->warned_other = 1;
  say(n, 0,
      "WARNING: another planner (id %lld) publishes on %s: two planners "
      "answer one world; the world follows one of them (mcplan-sim "
      "--follow-planner picks which); this one is planner %lld",
      (long long)m->planner_id, ch, (long long)n->id);
}

static void rebuild(mlcm_pnode *n);

static void on_terrain(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  mlcm_pnode *n = user;
  mcplan_terrain_t *m = &n->in_terrain;
  int r = mlcm_terrain_accept(rb->data, (int)rb->data_size, n->dom, m);
  if (r != MLCM_ACCEPT) {
    n->counts.rejected[MLCM_REJ_SLOT(r)]++;
    return;
  }
  if (m->terrain_id == n->terrain_id || m->terrain_id == n->failed_id ||
      !n->cfg.follow_terrain)
    return;
  /* Rebuilt here, not later, so a state right behind it is accepted. */
  mlcm_terrain_source(m, &n->want);
  rebuild(n);
}

static void rebuild(mlcm_pnode *n) {
  char why[256];
  /* A new map of the same world (a robot re-measures its map every cycle):
   * rewritten into the model in place, within the capacity it was built
   * with, allocating nothing; the planner and its plan stay. Anything the
   * model cannot take in place (another kind, more boxes than it holds)
   * is rebuilt below. */
  if (n->world && mcp_world_set_terrain(n->world, &n->want.data, why, sizeof why) == MCP_OK) {
    int64_t id = mlcm_terrain_fill(&n->own_terrain, n->world, n->want.kind, n->want.seed, 1);
    if (id == n->want.id) {
      n->terrain_id = id;
      snprintf(n->kind, sizeof n->kind, "%s", n->want.kind);
      /* The estimator's map: a new run's first (the map it starts on), or
       * a re-measurement of the run's map (fused, what the feet measured
       * kept; also the first map of the run whose states it already
       * plans from); the model takes it before the next plan. */
      if (n->est) {
        int64_t run = n->in_terrain.run_id;
        if (run != n->est_run && run != n->run_id) {
          mcp_est_restart(n->est, &n->want.data);
          n->est_run = run;
        } else {
          mcp_est_map(n->est, &n->want.data);
          n->est_run = run;
        }
      }
      if (!n->counts.terrains_in_place++)
        say(n, 0,
            "the world announces a terrain of %d platforms and %d boxes "
            "(labelled %s, seed %llu); taken into the model in place (and so "
            "will later maps of this world be)",
            n->want.data.n_platforms,
            n->want.data.n_boxes, n->want.kind[0] ? n->want.kind : "-",
            (unsigned long long)n->want.seed);
      return;
    }
  }
  n->counts.terrains_rebuilt++;
  say(n, 0,
      "the world announces a terrain of %d platforms and %d boxes "
      "(labelled %s, seed %llu); rebuilding the model on it",
      n->want.data.n_platforms, n->want.data.n_boxes,
      n->want.kind[0] ? n->want.kind : "-", (unsigned long long)n->want.seed);
  if (build_model(n, &n->want, why, sizeof why)) {
    say(n, 0, "cannot build that terrain: %s", why);
    n->failed_id = n->want.id;
    return;
  }
  if (n->terrain_id != n->want.id) {
    say(n, 0,
        "the rebuilt terrain does not match the "
        "announced platforms (%016llx vs %016llx); states on it will be "
        "rejected",
        (unsigned long long)n->terrain_id,
        (unsigned long long)n->want.id);
    n->failed_id = n->want.id;
  }
}

mlcm_pnode *mlcm_pnode_create(const mlcm_pnode_cfg *cfg, lcm_t *lcm,
                              char *why, size_t why_len) {
  mlcm_pnode *n = calloc(1, sizeof *n);
  if (!n) {
    snprintf(why, why_len, "out of memory");
    return NULL;
  }
  n->cfg = *cfg;
  n->lcm = lcm;
  n->id = cfg->planner_id > 0 ? cfg->planner_id : mlcm_draw_id();
  n->last_cycle = -1;
  n->answered_cycle = -1;
  n->enc_size = mlcm_msg_max_encoded();
  n->enc = malloc((size_t)n->enc_size);
  if (!n->enc) {
    snprintf(why, why_len, "out of memory");
    free(n);
    return NULL;
  }
  /* The planner's draws: stream 'p' (the world's is 'w'). */
  n->fault = mlcm_fault_create(&cfg->lcm.fault, lcm, 'p', why, why_len);
  if (!n->fault || build_model(n, NULL, why, why_len)) {
    mlcm_fault_free(n->fault);
    free(n->enc);
    free(n);
    return NULL;
  }
  if (cfg->opts.trace_plan) {
    /* Its buffer now, so writing it later allocates nothing. */
    n->trace_plan = fopen(cfg->opts.trace_plan, "w");
    n->trace_buf = malloc(1 << 16);
    if (!n->trace_plan || !n->trace_buf ||
        setvbuf(n->trace_plan, n->trace_buf, _IOFBF, 1 << 16)) {
      snprintf(why, why_len, "cannot write %s", cfg->opts.trace_plan);
      mlcm_pnode_free(n);
      return NULL;
    }
    mcp_report_plan_header(n->trace_plan);
  }
  n->sub_state = mlcm_fault_subscribe(n->fault, cfg->lcm.ch_state, on_state, n);
  n->sub_terrain = mlcm_fault_subscribe(n->fault, cfg->lcm.ch_terrain, on_terrain, n);
  n->sub_status = mlcm_fault_subscribe(n->fault, cfg->lcm.ch_status, on_status, n);
  if (!n->sub_state || !n->sub_terrain || !n->sub_status) {
    snprintf(why, why_len, "cannot subscribe to %s / %s / %s", cfg->lcm.ch_state,
             cfg->lcm.ch_terrain, cfg->lcm.ch_status);
    mlcm_pnode_free(n);
    return NULL;
  }
  return n;
}

void mlcm_pnode_free(mlcm_pnode *n) {
  if (!n) return;
  mlcm_fault_free(n->fault); /* and the subscriptions */
  model_free(n->planner, n->pbuf, n->pending, n->scratch, n->est, n->world);
  if (n->trace_plan) fclose(n->trace_plan);
  free(n->trace_buf);
  free(n->enc);
  free(n);
}

static void publish_encoded(mlcm_pnode *n, const char *ch, int len) {
  if (len > 0) lcm_publish(n->lcm, ch, n->enc, len);
}

static double fast_clock_now(void *user) {
  return mcp_clock_monotonic_now(NULL) * *(const double *)user;
}

static int plan_pending(mlcm_pnode *n) {
  n->has_pending = 0;
  if (n->reset_due) {
    mcp_planner_reset(n->planner);
    n->reset_due = 0;
    if (n->est && mcp_est_reset(n->est) != MCP_OK) {
      say(n, 0, "the estimator cannot start the run anew; planning on the reports");
      mcp_est_free(n->est);
      n->est = NULL;
    }
  }
  /* The robot-side estimation, inside the cycle's deadline (it counts
   * from the state's arrival): the estimate from the report, the map into
   * the model, the identification, the filters' prediction. */
  const void *from = n->pending;
  if (n->est) {
    int r = mcp_est_report(n->est, &n->pending_port,
                           n->pending_n_felt == MLCM_FEET ? n->pending_felt : NULL);
    if (r >= 0) r = mcp_est_commit(n->est, n->pending_exec);
    if (r < 0) {
      if (!n->warned_est++) say(n, 0, "the estimator failed: %s", mcp_strerror(r));
      n->counts.rejected[MLCM_REJ_SLOT(MLCM_REJ_VALUE)]++;
      return 0;
    }
    from = mcp_est_state(n->est);
    mcp_est_stats es;
    mcp_est_stats_get(n->est, &es);
    n->counts.est_cycles = es.cycles;
    n->counts.est_refused = es.import_refused;
    n->counts.est_base_fixes = es.base_fixes;
    n->counts.est_velocity_fixes = es.velocity_fixes;
    n->counts.est_kalman_updates = es.kalman_updates;
    n->counts.est_kalman_gated = es.kalman_gated;
    n->counts.est_map_fixes = es.height_fixes + es.edge_fixes + es.foot_fusions;
    n->counts.est_id_updates = es.id_updates;
    if (n->pending_n_felt == MLCM_FEET) n->counts.est_contact_states++;
  }
  /* The planner looks at the clock between rollouts, so it stops up to one
   * rollout past its deadline, and the time since the state arrived counts
   * too. A clock that runs fast by the right factor makes it stop that much
   * earlier: the deadline then holds from the state's arrival. */
  double start = mcp_clock_monotonic_now(NULL);
  double dl = n->pcfg.deadline, waited = start - n->pending_arrival;
  double stop_at = dl - n->guard - waited;
  n->clock_rate = stop_at > 1e-3 ? dl / stop_at : dl / 1e-3;
  mcp_clock clock = {fast_clock_now, &n->clock_rate};
  mcp_cycle_stats st;
  memset(&st, 0, sizeof st);
  int action = n->pending_exec;
  int rc = mcp_planner_plan(n->planner, from, n->pending_exec,
                            dl > 0 ? &clock : NULL, &action, &st);
  /* Learn the overshoot from searches the deadline ended; forget slowly. */
  if (dl > 0 && st.end == MCP_END_DEADLINE) {
    double over = mcp_clock_monotonic_now(NULL) - start - stop_at;
    n->guard = fmax(1.25 * over, 0.98 * n->guard);
    n->guard = fmin(fmax(n->guard, 0.0), 0.5 * dl);
  }
  if (rc != MCP_OK) {
    n->counts.rejected[MLCM_REJ_SLOT(rc == MCP_ERR_ACTION ? MLCM_REJ_ACTION : MLCM_REJ_VALUE)]++;
    return 0;
  }
  mlcm_action_fill(&n->out_action, n->dom, n->run_id, n->id, n->pending_cycle + 1,
                   action);
  publish_encoded(n, n->cfg.lcm.ch_action,
                  mcplan_action_cmd_t_encode(n->enc, 0, n->enc_size, &n->out_action));
  double wall = mcp_clock_monotonic_now(NULL) - n->pending_arrival;
  n->answered_cycle = n->pending_cycle + 1;
  int met = wall <= n->dom->cycle - n->cfg.margin;
  n->counts.planned++;
  n->counts.wall_sum += wall;
  if (wall > n->counts.wall_max) n->counts.wall_max = wall;
  if (!met) n->counts.deadline_misses++;
  memcpy(n->counts.faults, mlcm_fault_counts(n->fault), sizeof n->counts.faults);
  mlcm_status_fill(&n->out_status, n->dom, &n->pcfg, n->cfg.opts.seed,
                   n->run_id, n->id, n->pending_cycle, action, &st, wall, met,
                   &n->counts);
  publish_encoded(n, n->cfg.lcm.ch_status,
                  mcplan_planner_status_t_encode(n->enc, 0, n->enc_size, &n->out_status));
  /* For people: the best plan's path, from the states the search holds. */
  int ns = mcp_planner_plan_states(n->planner, st.best_plan, st.best_len,
                                   n->plan_states, MCPLAN_PLANNER_PLAN_T_MAX_POINTS);
  mlcm_plan_src src = {n->dom, &n->pcfg, n->run_id, n->terrain_id,
                       n->pending_cycle, from, n->pending_exec, action,
                       &st, n->plan_states, ns, wall, met, n->id};
  mlcm_plan_fill(&n->out_plan, &src);
  publish_encoded(n, n->cfg.lcm.ch_plan,
                  mcplan_planner_plan_t_encode(n->enc, 0, n->enc_size, &n->out_plan));
  if (n->trace_plan) {
    mcp_report_plan_rows(n->trace_plan, n->dom, n->pending_cycle, n->pending_exec,
                         &st, n->plan_states, ns);
    fflush(n->trace_plan);
  }
  if (n->cfg.verbose)
    say(n, 1, "cycle %d: %s -> %s, %.1f sim s, %d rollouts, %.2f ms%s",
        n->pending_cycle, n->dom->action_names[n->pending_exec],
        n->dom->action_names[action], st.sim_seconds, st.rollouts,
        1e3 * wall, met ? "" : " LATE");
  return 1;
}

int mlcm_pnode_step(mlcm_pnode *n, double timeout) {
  /* Everything queued is handled first: only the newest state is planned
   * from. */
  if (mlcm_fault_pump(n->fault, timeout) < 0) return MCP_ERR_IO;
  memcpy(n->counts.faults, mlcm_fault_counts(n->fault), sizeof n->counts.faults);
  return n->has_pending ? plan_pending(n) : 0;
}

const mlcm_pcounts *mlcm_pnode_counts(const mlcm_pnode *n) { return &n->counts; }
int64_t mlcm_pnode_id(const mlcm_pnode *n) { return n->id; }
const mcp_domain *mlcm_pnode_domain(const mlcm_pnode *n) { return n->dom; }
const mcp_planner_cfg *mlcm_pnode_planner_cfg(const mlcm_pnode *n) {
  return &n->pcfg;
}
const char *mlcm_pnode_preset_flags(const mlcm_pnode *n) { return n->preset_flags; }
int mlcm_pnode_estimating(const mlcm_pnode *n) { return n->est != NULL; }
