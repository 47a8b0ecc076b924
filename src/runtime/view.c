/* The planner's view of a world (mcp_view): in process, the world walks
 * the truth while the planner plans on a world of its own, built from what
 * a robot would be told: a measured map (--terrain-error), an estimated
 * state (--state-error-*), nominal parameters while the truth's are off
 * (--model-error), or another MJCF (--world-model). The state crosses
 * from the truth to the planner as a robot reports it, through the
 * portable state, as it does over LCM; with no state error and the same
 * model it is copied, so a view with every error zero plans exactly as
 * the planner on the world itself. What the planner's computer makes of
 * what it is told (the map fused and fixed, the base filtered and put on
 * its feet, the parameters identified) is the estimator's
 * (estimate.c), which the daemon runs on what it receives over LCM: the
 * view injects the errors and hands the estimator the result.
 *
 * Everything is allocated at open; a cycle allocates nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/estimate.h"
#include "mcplan/portable.h"
#include "mcplan/rng.h"
#include "mcplan/terrain_file.h"
#include "runtime/model_id.h"
#include "runtime/world_impl.h"

/* Error streams of a view's seed: each error draws from its own, so adding
 * one error leaves the others' draws as they were. */
enum { STREAM_TERRAIN = 1,
       STREAM_STATE = 2,
       STREAM_MODEL = 3,
       STREAM_SAMPLES = 4 }; /* 5: the identification's (estimate.c) */

struct mcp_view {
  mcp_view_cfg cfg;
  mcp_world *truth; /* the caller's */
  mcp_world *model; /* the planner's, owned */
  mcp_est *est;     /* the planner's estimator on it, owned */
  int direct;       /* the state is copied, not reported */
  mcp_rng rng_terrain, rng_state;
  mtf_terrain truth_map, first; /* the truth's map; the planner's first */
  void *pred;                   /* diagnose: the planner's prediction */
  int have_pred;
  /* --world-samples: worlds drawn from the error model around what the
   * planner is told, for noise-aware scoring (mcp_domain.sample_ctx). */
  int n_samples;
  mcp_world *sample[MCP_MAX_SAMPLES];
  void *sample_ctx[MCP_MAX_SAMPLES];
  mtf_terrain scratch, planned; /* a sample's map; the map with margins */
  mcp_rng rng_samples;
  mcp_view_stats st;
  double sum_x2, sum_z2, sum_p2, sum_v2, sum_gap, sum_g2;
  int n_gap, n_g2;
  double sum_est2[6]; /* diagnose: the estimate's squared error, by base
                         coordinate */
  double sum_est[6];  /* and its error (the bias) */
  int n_est;
  /* Model error (model_id.c): the world's factors. */
  double truth_factor[MCP_MAX_PARAMS];
  int n_params;
};

/* A measurement of map `t` in place: N(0, sigma) on every edge, height and
 * box (mtf_jitter). A world with boxes (Cassie) stands on a floor it knows
 * exactly: its platforms stay as they are, only the obstacles are off. */
static int measure(mtf_terrain *t, double sigma, mcp_rng *rng) {
  if (t->n_boxes == 0) return mtf_jitter(t, sigma, rng);
  mtf_terrain floor = *t;
  int rc = mtf_jitter(t, sigma, rng);
  t->n_platforms = floor.n_platforms;
  memcpy(t->platform, floor.platform, sizeof t->platform[0] * (size_t)floor.n_platforms);
  return rc;
}

/* A view whenever the planner is told other than the truth, estimates, or
 * is measured. The estimator's options are listed once, in mcp_est_needed:
 * a second list here forgot one (--map-fusion alone was ignored instead of
 * refused), and a new option would be forgotten the same way. */
int mcp_view_needed(const mcp_view_cfg *c) {
  const mcp_error_cfg *e = &c->err;
  return e->terrain > 0 || e->state_pos > 0 || e->state_vel > 0 || e->model > 0 ||
         (e->world_model && *e->world_model) || c->diagnose || c->world_samples > 0 ||
         c->exact_near > 0 || c->model_known || c->model_only > 0 || mcp_est_needed(c);
}

static int bad_cfg(const mcp_view_cfg *c, char *why, size_t n) {
  const mcp_error_cfg *e = &c->err;
  const char *f = !(e->terrain >= 0 && e->terrain <= 1)              ? "--terrain-error"
                  : !(e->state_pos >= 0 && e->state_pos <= 1)        ? "--state-error-pos"
                  : !(e->state_vel >= 0 && e->state_vel <= 10)       ? "--state-error-vel"
                  : !(e->model >= 0 && e->model <= 0.9)              ? "--model-error"
                  : !(c->state_kalman >= 0 && c->state_kalman <= 10) ? "--state-kalman"
                                                                     : NULL;
  if (f) snprintf(why, n, "%s: out of range", f);
  return f != NULL;
}

mcp_view *mcp_view_open(mcp_world *truth, const mcp_world_cfg *planner,
                        const struct mtf_terrain *given, const mcp_view_cfg *cfg,
                        char *why, size_t n) {
  if (!truth || !planner || !cfg) return NULL;
  if (bad_cfg(cfg, why, n)) return NULL;
  mcp_view *v = mcp_world_zalloc(sizeof *v, why, n);
  if (!v) return NULL;
  v->cfg = *cfg;
  v->truth = truth;
  mcp_rng_seed(&v->rng_terrain, mcp_rng_derive(cfg->seed, STREAM_TERRAIN));
  mcp_rng_seed(&v->rng_state, mcp_rng_derive(cfg->seed, STREAM_STATE));
  const mcp_error_cfg *e = &cfg->err;
  int rc = MCP_OK;
  char reason[480];
  /* The truth's parameters are off; the planner keeps the nominal ones. */
  if (e->model > 0) {
    rc = mcp_mid_perturb_truth(truth, e->model, mcp_rng_derive(cfg->seed, STREAM_MODEL),
                               cfg->model_only, v->truth_factor, &v->n_params, reason,
                               sizeof reason);
    if (rc) {
      snprintf(why, n, "--model-error: %s", reason);
      goto fail;
    }
  }
  /* The planner's map: the truth's as a robot measured it, or the same. */
  if (e->terrain > 0 || cfg->ground_fix || cfg->edge_margin > 0 || cfg->exact_near > 0 ||
      cfg->contact_base || cfg->leg_velocity) {
    rc = mcp_world_terrain_data(truth, &v->truth_map);
    if (rc) {
      snprintf(why, n, "--terrain-error: the world's terrain as data: %s", mcp_strerror(rc));
      goto fail;
    }
    v->first = v->truth_map;
    if (e->terrain > 0 && (rc = measure(&v->first, e->terrain, &v->rng_terrain))) goto fail;
    v->planned = v->first;
    if (cfg->edge_margin > 0)
      mcp_est_margin_map(&v->first, cfg->edge_margin, NULL, NULL, &v->planned);
    v->model = mcp_world_create_on(planner, &v->planned, reason, sizeof reason);
  } else {
    v->model = mcp_world_create_on(planner, given, reason, sizeof reason);
  }
  if (!v->model) {
    snprintf(why, n, "the planner's world: %s", reason);
    goto fail;
  }
  const mcp_domain *dt = mcp_world_domain(truth), *dm = mcp_world_domain(v->model);
  if (strcmp(dt->name, dm->name) || dt->n_actions != dm->n_actions || dt->cycle != dm->cycle) {
    snprintf(why, n, "the planner's world (%s) is not the world's kind (%s)", dm->name,
             dt->name);
    goto fail;
  }
  v->direct = !(e->state_pos > 0 || e->state_vel > 0) && !(cfg->state_filter > 0) &&
              !(cfg->state_kalman > 0) &&
              !(e->world_model && *e->world_model) &&
              dt->state_size == dm->state_size;
  if (!v->direct && (!truth->export_state || !v->model->import_state)) {
    snprintf(why, n, "%s cannot report its state (portable export/import)", dt->name);
    goto fail;
  }
  if ((e->state_pos > 0 || e->state_vel > 0 || cfg->state_filter > 0) &&
      (!truth->base || !truth->shift_base)) {
    snprintf(why, n, "--state-error-*: %s has no state estimator model", dt->name);
    goto fail;
  }
  if (cfg->map_fusion && !(e->terrain_fresh && e->terrain > 0)) {
    snprintf(why, n,
             "--map-fusion needs --terrain-error-fresh: a map measured once has "
             "nothing to fuse");
    goto fail;
  }
  if (e->terrain_fresh && e->terrain > 0 && !v->model->set_terrain) {
    snprintf(why, n, "--terrain-error-fresh: %s cannot take a map in place", dm->name);
    goto fail;
  }
  if (cfg->exact_near > 0 && (!v->model->set_terrain || v->first.n_boxes > 0)) {
    snprintf(why, n, "--exact-near: %s has no platforms to make exact in place", dm->name);
    goto fail;
  }
  /* The planner's estimator on its world, from the map it was built on
   * (its noise model, unless the --est-* flags say otherwise, the errors
   * configured here); --model-known's oracle is the truth's factors. */
  v->est = mcp_est_open(v->model, cfg, &v->first, v->n_params > 0 ? v->truth_factor : NULL,
                        v->n_params, why, n);
  if (!v->est) {
    rc = MCP_ERR_CONFIG;
    goto fail;
  }
  if (v->n_params <= 0) v->n_params = mcp_est_id_params(v->est);
  if (cfg->world_samples < 0 || cfg->world_samples > MCP_MAX_SAMPLES) {
    snprintf(why, n, "--world-samples %d: 0 to %d", cfg->world_samples, MCP_MAX_SAMPLES);
    goto fail;
  }
  if (cfg->world_samples > 0) {
    /* Each sampled world: the planner's map as it might truly be (the
     * measured one with the error model's error again) and, with a model
     * error, parameters drawn as the truth's were. */
    mcp_rng_seed(&v->rng_samples, mcp_rng_derive(cfg->seed, STREAM_SAMPLES));
    if (e->terrain > 0 && !v->model->set_terrain) {
      snprintf(why, n, "--world-samples: %s cannot take a map in place", dm->name);
      goto fail;
    }
    int has_map = e->terrain > 0 || cfg->ground_fix || cfg->edge_margin > 0;
    for (int k = 0; k < cfg->world_samples; k++) {
      v->sample[k] = mcp_world_create_on(planner, has_map ? &v->planned : given, reason,
                                         sizeof reason);
      if (!v->sample[k]) {
        snprintf(why, n, "--world-samples: %s", reason);
        goto fail;
      }
      if (e->model > 0 &&
          (rc = mcp_world_perturb(v->sample[k], e->model, mcp_rng_next(&v->rng_samples),
                                  reason, sizeof reason))) {
        snprintf(why, n, "--world-samples: %s", reason);
        goto fail;
      }
      v->sample_ctx[k] = mcp_world_domain(v->sample[k])->ctx;
    }
    v->n_samples = cfg->world_samples;
    v->model->dom.sample_ctx = v->sample_ctx;
    v->model->dom.n_sample_ctx = v->n_samples;
  }
  if (cfg->diagnose && !(v->pred = mcp_buf_state(dm))) {
    snprintf(why, n, "out of memory");
    goto fail;
  }
  return v;
fail:
  if (rc && !why[0]) snprintf(why, n, "%s", mcp_strerror(rc));
  mcp_view_free(v);
  return NULL;
}

void mcp_view_free(mcp_view *v) {
  if (!v) return;
  mcp_est_free(v->est);
  for (int k = 0; k < MCP_MAX_SAMPLES; k++) mcp_world_free(v->sample[k]);
  mcp_world_free(v->model);
  free(v->pred);
  free(v);
}

mcp_world *mcp_view_world(mcp_view *v) { return v ? v->model : NULL; }

void mcp_view_stats_get(const mcp_view *v, mcp_view_stats *out) {
  *out = v->st;
  mcp_est_stats_get(v->est, &out->est);
  int k = v->st.predicted;
  if (k > 0) {
    out->pred_x_rms = sqrt(v->sum_x2 / k);
    out->pred_z_rms = sqrt(v->sum_z2 / k);
    out->pred_pitch_rms = sqrt(v->sum_p2 / k);
    out->pred_vx_rms = sqrt(v->sum_v2 / k);
  }
  out->contact_gap_mean = v->n_gap ? v->sum_gap / v->n_gap : 0;
  out->ground_err_rms = v->n_g2 ? sqrt(v->sum_g2 / v->n_g2) : 0;
  for (int c = 0; c < 6; c++) {
    out->est_rms[c] = v->n_est ? sqrt(v->sum_est2[c] / v->n_est) : 0;
    out->est_mean[c] = v->n_est ? v->sum_est[c] / v->n_est : 0;
  }
  const double *est = mcp_est_id_estimate(v->est);
  if (est) {
    double s2 = 0.0, mx = 0.0;
    for (int j = 0; j < v->n_params; j++) {
      double d = fabs(est[j] - v->truth_factor[j]);
      s2 += d * d;
      mx = fmax(mx, d);
    }
    out->id_err_rms = v->n_params ? sqrt(s2 / v->n_params) : 0.0;
    out->id_err_max = mx;
  }
}

/* The sampled worlds, drawn anew each cycle around the planner's map;
 * what the feet have measured stays: the height of a platform stood on,
 * and the ground under a foot on it now (`to`: the truth's observation,
 * whose contacts the robot feels; `so`: the planner's). */
static int draw_samples(mcp_view *v, const mcp_obs *to, const mcp_obs *so) {
  char why[256];
  const mtf_terrain *seen = mcp_est_seen(v->est);
  double m = mcp_est_margin(v->est);
  for (int k = 0; k < v->n_samples; k++) {
    v->scratch = *seen;
    int rc = measure(&v->scratch, v->cfg.err.terrain, &v->rng_samples);
    for (int i = 0; !rc && i < v->scratch.n_platforms; i++) {
      mtf_platform *p = &v->scratch.platform[i];
      const mtf_platform *q = &seen->platform[i];
      double kz;
      if (mcp_est_known(v->est, i, &kz)) p->z = kz;
      for (int f = 0; f < 2; f++) {
        double fx = so->foot[f][0];
        if (!to->contact[f] || fx < q->x0 || fx > q->x1) continue;
        p->z = q->z;
        if (fx < p->x0) p->x0 = fx - 0.02 > q->x0 ? fx - 0.02 : q->x0;
        if (fx > p->x1) p->x1 = fx + 0.02 < q->x1 ? fx + 0.02 : q->x1;
      }
    }
    if (!rc) rc = mtf_check(&v->scratch, why, sizeof why);
    if (!rc && m > 0) {
      v->planned = v->scratch;
      mcp_est_margin_map(&v->planned, m, so, to->contact, &v->scratch);
    }
    if (!rc) rc = mcp_world_set_terrain(v->sample[k], &v->scratch, why, sizeof why);
    if (rc) return rc;
  }
  return MCP_OK;
}

/* The cycle's state for the planner: the truth's `state` as the robot
 * reports it (with the state error), and the map as it measures it (with
 * the terrain error), handed to the estimator. */
static int tell(mcp_view *v, const void *state, int running) {
  const mcp_error_cfg *e = &v->cfg.err;
  const mcp_view_cfg *c = &v->cfg;
  if (e->terrain_fresh && e->terrain > 0) {
    /* A map measured anew: the truth's, with a fresh error. */
    v->scratch = v->truth_map;
    int rc = measure(&v->scratch, e->terrain, &v->rng_terrain);
    if (rc) return rc;
    if ((rc = mcp_est_map(v->est, &v->scratch))) return rc;
  }
  /* The truth is observed only for what uses it: the contacts the robot
   * feels, the diagnosis of an exact map near, the sampled worlds. */
  int samples = e->terrain > 0 && v->n_samples > 0;
  int need_to = mcp_est_uses_felt(c) || c->exact_near > 0 || samples;
  const mcp_domain *dt = mcp_world_domain(v->truth);
  mcp_obs to;
  if (need_to) dt->observe(dt->ctx, state, &to);
  const int *felt = need_to ? to.contact : NULL;
  int refused = 0;
  if (v->direct) {
    mcp_est_take(v->est, state, felt);
  } else {
    mcp_portable port;
    int rc = mcp_world_export(v->truth, state, &port);
    if (rc) return rc;
    if (e->state_pos > 0 || e->state_vel > 0) {
      /* The estimate: N(0, pos) on each base position, N(0, vel) on each
       * rate, in the base's order. */
      double b[MCP_MAX_BASE], d[MCP_MAX_BASE];
      int nb = v->truth->base(v->truth->impl, &port, b);
      if (nb < 0 || nb > MCP_MAX_BASE) return MCP_ERR_STATE;
      for (int k = 0; k < nb; k++) {
        d[k] = (k < nb / 2 ? e->state_pos : e->state_vel) * mcp_rng_normal(&v->rng_state);
        /* --state-error-axes (a diagnosis): only these coordinates are off;
         * every draw is still made, so the others keep theirs. */
        if (c->state_error_axes && !(c->state_error_axes & (1u << k))) d[k] = 0;
      }
      rc = v->truth->shift_base(v->truth->impl, &port, d);
      if (rc) return rc;
    }
    rc = mcp_est_report(v->est, &port, felt);
    if (rc < 0) return rc;
    refused = rc == 1;
  }
  if (!refused && c->exact_near > 0) {
    /* A diagnosis, not a method: the map exact where platforms begin
     * within exact_near m ahead of the body (sensing that is perfect up
     * close), to find where an error matters. */
    mtf_terrain *seen = mcp_est_map_edit(v->est);
    for (int i = 0; i < seen->n_platforms; i++)
      if (v->truth_map.platform[i].x0 < to.x + c->exact_near &&
          memcmp(&seen->platform[i], &v->truth_map.platform[i], sizeof(mtf_platform))) {
        seen->platform[i] = v->truth_map.platform[i];
        mcp_est_map_changed(v->est);
      }
  }
  int rc = mcp_est_commit(v->est, running);
  if (rc) return rc;
  if (!refused && samples) {
    const mcp_domain *dm = mcp_world_domain(v->model);
    mcp_obs so;
    dm->observe(dm->ctx, mcp_est_state(v->est), &so);
    if ((rc = draw_samples(v, &to, &so))) return rc;
  }
  /* --model-id: the sampled worlds' parameters drawn from the weighed
   * bank. */
  char why[256];
  for (int k = 0; !rc && k < v->n_samples && mcp_est_id_estimate(v->est); k++)
    rc = mcp_world_set_params(v->sample[k], mcp_est_id_draw(v->est), why, sizeof why);
  return rc;
}

/* Diagnostics: how far the stance feet start from the planner's ground,
 * and the planner's one-cycle prediction (checked after the cycle). */
static void diagnose_before(mcp_view *v, const void *state, int running) {
  const mcp_domain *dt = mcp_world_domain(v->truth), *dm = mcp_world_domain(v->model);
  mcp_obs to, so;
  dt->observe(dt->ctx, state, &to);
  dm->observe(dm->ctx, mcp_est_state(v->est), &so);
  for (int f = 0; f < 2; f++) {
    if (!to.contact[f]) continue;
    /* The planner's ground where the world's foot stands, against the
     * world's (the map error a stance foot meets). */
    double gt = mcp_world_ground(v->truth, to.foot[f][0]);
    double gp = mcp_world_ground(v->model, to.foot[f][0]);
    if (!isnan(gt) && !isnan(gp)) {
      v->sum_g2 += (gp - gt) * (gp - gt);
      v->n_g2++;
    }
    double g = mcp_world_ground(v->model, so.foot[f][0]);
    double gap = isnan(g) ? NAN : so.foot[f][2] - g;
    if (isnan(gap)) {
      v->st.contact_over_gap++;
      continue;
    }
    v->sum_gap += gap;
    v->n_gap++;
    if (fabs(gap) > fabs(v->st.contact_gap_max)) v->st.contact_gap_max = gap;
    if (gap < -0.005) v->st.contact_inside++;
    if (gap > 0.005) v->st.contact_above++;
  }
  /* The estimate against the truth, coordinate by coordinate. */
  mcp_portable pt, pp;
  double bt[MCP_MAX_BASE], bp[MCP_MAX_BASE];
  if (v->truth->base && v->model->base && mcp_world_export(v->truth, state, &pt) == MCP_OK &&
      mcp_world_export(v->model, mcp_est_state(v->est), &pp) == MCP_OK) {
    int nt = v->truth->base(v->truth->impl, &pt, bt), np = v->model->base(v->model->impl, &pp, bp);
    if (nt == np && nt > 0) {
      for (int k = 0; k < nt && k < 6; k++) {
        v->sum_est2[k] += (bp[k] - bt[k]) * (bp[k] - bt[k]);
        v->sum_est[k] += bp[k] - bt[k];
      }
      v->n_est++;
    }
  }
  memcpy(v->pred, mcp_est_state(v->est), dm->state_size);
  mcp_features f;
  memset(&f, 0, sizeof f);
  v->have_pred = dm->advance(dm->ctx, v->pred, running, dm->cycle, &f) == MCP_OK;
}

static void diagnose_after(mcp_view *v, const void *state) {
  if (!v->have_pred) return;
  const mcp_domain *dt = mcp_world_domain(v->truth), *dm = mcp_world_domain(v->model);
  mcp_obs to, po;
  dt->observe(dt->ctx, state, &to);
  dm->observe(dm->ctx, v->pred, &po);
  double dx = po.x - to.x, dz = po.z - to.z, dp = po.pitch - to.pitch, dv = po.vx - to.vx;
  v->sum_x2 += dx * dx;
  v->sum_z2 += dz * dz;
  v->sum_p2 += dp * dp;
  v->sum_v2 += dv * dv;
  v->st.predicted++;
  if (dm->terminal(dm->ctx, v->pred) && !dt->terminal(dt->ctx, state)) v->st.predicted_falls++;
  v->have_pred = 0;
}

/* The action source: the planner plans on its view of the cycle's state. */
typedef struct view_src {
  mcp_view *v;
  mcp_episode_planner inner;
  mcp_action_source planner;
} view_src;

static int view_ask(void *user, const mcp_episode *ep, const void *state, int running) {
  view_src *s = user;
  int rc = tell(s->v, state, running);
  if (rc) return rc;
  s->v->st.cycles++;
  if (s->v->cfg.diagnose) diagnose_before(s->v, state, running);
  return s->planner.ask(s->planner.user, ep, mcp_est_state(s->v->est), running);
}

static int view_answer(void *user, const mcp_episode *ep, int *next, mcp_cycle_stats *st,
                       double *wall_ms) {
  view_src *s = user;
  if (s->v->cfg.diagnose) diagnose_after(s->v, ep->state);
  return s->planner.answer(s->planner.user, ep, next, st, wall_ms);
}

int mcp_view_episode(const mcp_episode_cfg *cfg, mcp_view *v, mcp_planner *p, void *state,
                     mcp_cycle_cb on_cycle, mcp_sample_cb on_sample, void *user,
                     mcp_episode_result *res) {
  memset(res, 0, sizeof *res);
  res->fell_at = -1.0;
  if (!v || !p) return MCP_ERR_ARG;
  mcp_episode ep;
  int rc = mcp_episode_begin(&ep, cfg, v->truth, state, NULL, 0, on_cycle, on_sample, user);
  if (rc) return rc;
  mcp_planner_reset(p);
  view_src s;
  memset(&s, 0, sizeof s);
  s.v = v;
  s.planner = mcp_episode_planner_source(&s.inner, p);
  mcp_action_source src = {view_ask, view_answer, &s};
  while (!rc && !mcp_episode_done(&ep)) rc = mcp_episode_step(&ep, &src);
  mcp_episode_end(&ep, res);
  return rc;
}
