/* One trial of an experiment: its seeds, and a runner that keeps a world,
 * a planner workspace and a state across the trials one process runs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"
#include "mcplan/terrain_file.h"
#include "mcplan/opts.h"
#include "mcplan/runtime.h"

/* Seed streams of a trial: the terrain and the run (planner + noise). */
enum { STREAM_TERRAIN = 1,
       STREAM_RUN = 2 };

void mcp_exp_trial_seeds(uint64_t base, long trial, uint64_t *terrain_seed,
                         uint64_t *seed) {
  uint64_t t = mcp_rng_derive(base, (uint64_t)trial);
  *terrain_seed = mcp_rng_derive(t, STREAM_TERRAIN);
  *seed = mcp_rng_derive(t, STREAM_RUN);
}

void mcp_exp_trial_init(mcp_exp_trial *r, const mcp_exp_spec *s) {
  memset(r, 0, sizeof *r);
  r->spec = s;
}

void mcp_exp_trial_free(mcp_exp_trial *r) {
  mcp_view_free(r->view);
  mcp_world_free(r->world);
  free(r->pbuf);
  free(r->state);
  memset(r, 0, sizeof *r);
}

/* A buffer of at least `need` bytes, 64-aligned, grown only when short. */
static void *grow(void **buf, size_t *cap, size_t need) {
  if (need <= *cap && *buf) return *buf;
  free(*buf);
  *buf = mcp_buf_alloc(need);
  *cap = *buf ? need : 0;
  return *buf;
}

/* The world (reused when it is the same) and a planner for configuration
 * `c` under trial seeds (ts, seed); `o` receives the episode settings. */
static int prepare(mcp_exp_trial *r, const mcp_exp_config *c, uint64_t ts,
                   uint64_t seed, mcp_opts *o, mcp_planner **out, char *why,
                   size_t wn) {
  mcp_opts_default(o);
  o->world.domain = c->domain;
  o->world.terrain = c->terrain;
  o->world.terrain_seed = ts;
  o->world.model = r->spec->model;
  /* Trials of one terrain are adjacent units: build its world once (a
   * terrain file's once for all). */
  const mtf_terrain *data = r->spec->terrain_data;
  /* What the planner is told and its estimators, as the configuration
   * has them; the truth may be another MJCF. */
  o->view = c->view;
  o->view.err.world_model = r->spec->world_model;
  o->view.model_id_noise = c->noise; /* the planner's noise model is the world's */
  o->seed = seed;
  mcp_opts_resolve_seeds(o);
  mcp_world_cfg truth_cfg = o->world;
  if (r->spec->world_model) truth_cfg.model = r->spec->world_model;
  /* A perturbed truth is this trial's own: open it anew. */
  int fresh = c->view.err.model > 0 || r->perturbed;
  mcp_view_free(r->view);
  r->view = NULL;
  if (fresh || !r->world || strcmp(r->terrain, c->terrain) ||
      (!data && r->terrain_seed != ts)) {
    mcp_world_free(r->world);
    r->world = mcp_world_create_on(&truth_cfg, data, why, wn);
    if (!r->world) return MCP_ERR_CONFIG;
    snprintf(r->terrain, sizeof r->terrain, "%s", c->terrain);
    r->terrain_seed = ts;
    r->perturbed = 0;
  }
  mcp_world *pworld = r->world;
  if (mcp_view_needed(&o->view)) {
    r->view = mcp_view_open(r->world, &o->world, data, &o->view, why, wn);
    if (!r->view) return MCP_ERR_CONFIG;
    r->perturbed = c->view.err.model > 0;
    pworld = mcp_view_world(r->view);
  }
  const mcp_domain *dom = mcp_world_domain(pworld);
  mcp_planner_cfg_default(&o->planner, c->planner);
  if (c->planner != MCP_PLANNER_BLIND) {
    o->planner.horizon = c->horizon;
    o->planner.budget = c->budget;
    o->planner.cp = c->cp;
    o->planner.no_seed = c->no_seed;
    o->planner.uct_choice = c->uct_choice;
    o->planner.reroot = c->reroot;
    o->planner.noise_tree = c->noise_tree;
    o->planner.noise_samples = c->noise_samples;
    o->planner.dgen_kind = c->dgen;
    o->planner.reuse = c->reuse;
    o->planner.reward.fall_tau = c->fall_tau;
    /* A configuration made by hand may leave it 0: the planner's default. */
    if (c->noise_share > 0) o->planner.noise_share = c->noise_share;
    o->dgen_model = r->spec->dgen_model;
  }
  o->episode.duration = c->duration;
  o->episode.noise = c->noise;
  if (mcp_opts_resolve(o, dom, why, wn)) return MCP_ERR_CONFIG;
  if (mcp_world_threads(pworld, o->planner.threads) != MCP_OK) {
    snprintf(why, wn, "cannot make %d thread contexts", o->planner.threads);
    return MCP_ERR_SIZE;
  }

  size_t psize = mcp_planner_size(&o->planner, dom);
  if (!grow(&r->pbuf, &r->pcap, psize) ||
      !grow(&r->state, &r->scap, dom->state_size)) {
    snprintf(why, wn, "out of memory");
    return MCP_ERR_SIZE;
  }
  int err = 0;
  *out = mcp_planner_init(&o->planner, dom, r->pbuf, r->pcap, &err);
  if (!*out) {
    char reason[256];
    if (!err || err == MCP_ERR_CONFIG)
      mcp_opts_planner_why(&o->planner, dom, reason, sizeof reason);
    else
      snprintf(reason, sizeof reason, "%s", mcp_strerror(err));
    snprintf(why, wn, "%s with horizon %g, budget %g, cp %g: %s",
             mcp_exp_planner_name(c), c->horizon, c->budget, c->cp, reason);
    return err ? err : MCP_ERR_CONFIG;
  }
  return MCP_OK;
}

int mcp_exp_trial_check(mcp_exp_trial *r, const mcp_exp_config *c, char *why,
                        size_t wn) {
  uint64_t ts, sd;
  mcp_exp_trial_seeds(r->spec->seed, 0, &ts, &sd);
  mcp_opts o;
  mcp_planner *p;
  return prepare(r, c, ts, sd, &o, &p, why, wn);
}

int mcp_exp_trial_run(mcp_exp_trial *r, const mcp_exp_config *c, long trial,
                      mcp_exp_row *row, char *why, size_t wn) {
  memset(row, 0, sizeof *row);
  row->cfg = *c;
  row->trial = trial;
  mcp_exp_trial_seeds(r->spec->seed, trial, &row->terrain_seed, &row->seed);
  mcp_opts o;
  mcp_planner *p;
  int rc = prepare(r, c, row->terrain_seed, row->seed, &o, &p, why, wn);
  if (rc) return rc;
  mcp_episode_result res;
  rc = r->view ? mcp_view_episode(&o.episode, r->view, p, r->state, NULL, NULL, NULL, &res)
               : mcp_episode_run(&o.episode, r->world, p, r->state, NULL, NULL, NULL, &res);
  if (rc) {
    snprintf(why, wn, "trial %ld: episode failed: %s", trial,
             mcp_strerror(rc));
    return rc;
  }
  row->success = res.success;
  row->fell_at = res.fell_at >= 0 ? res.fell_at : NAN;
  /* A row is success xor fell_at; an episode that failed without a fall
   * (upright but short of the world's rule: Cassie's field asks for
   * progress) counts as failed at its end. */
  if (!res.success && isnan(row->fell_at)) row->fell_at = res.duration;
  row->rms_velocity_error = res.rms_velocity_error;
  row->distance = res.distance;
  row->cycles = res.cycles;
  row->sim_mean = res.sim_seconds_per_cycle_mean;
  row->sim_max = res.sim_seconds_per_cycle_max;
  row->rollouts_mean = res.rollouts_per_cycle_mean;
  row->wall_ms_mean = res.wall_ms_per_cycle_mean;
  row->wall_ms_max = res.wall_ms_per_cycle_max;
  /* The episode's terminal cause, in the results file's words. */
  static const int cause_of[MCP_CAUSE__COUNT] = {
      [MCP_CAUSE_NONE] = MCP_EXP_CAUSE_NONE, [MCP_CAUSE_FALL] = MCP_EXP_CAUSE_FALL, [MCP_CAUSE_CONTACT] = MCP_EXP_CAUSE_OBSTACLE, [MCP_CAUSE_SHORT] = MCP_EXP_CAUSE_SHORT};
  row->cause = res.terminal_cause >= 0 && res.terminal_cause < MCP_CAUSE__COUNT
                   ? cause_of[res.terminal_cause]
                   : MCP_EXP_CAUSE_UNKNOWN;
  /* A row's cause and success agree (a success with a cause or a failure
   * without one would not load). */
  if (res.success) row->cause = MCP_EXP_CAUSE_NONE;
  else if (row->cause == MCP_EXP_CAUSE_NONE) row->cause = MCP_EXP_CAUSE_UNKNOWN;
  return MCP_OK;
}

int mcp_exp_trial_once(const mcp_exp_spec *s, const mcp_exp_config *c,
                       long trial, mcp_exp_row *row, char *why, size_t wn) {
  mcp_exp_trial r;
  mcp_exp_trial_init(&r, s);
  int rc = mcp_exp_trial_run(&r, c, trial, row, why, wn);
  mcp_exp_trial_free(&r);
  return rc;
}
