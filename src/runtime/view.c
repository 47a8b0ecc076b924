/* The planner's view of a world (mcp_view): in process, the world walks
 * the truth while the planner plans on a world of its own, built from what
 * a robot would be told: a measured map (--terrain-error), an estimated
 * state (--state-error-*), nominal parameters while the truth's are off
 * (--model-error), or another MJCF (--world-model). The state crosses
 * from the truth to the planner as a robot reports it, through the
 * portable state, as it does over LCM; with no state error and the same
 * model it is copied, so a view with every error zero plans exactly as
 * the planner on the world itself.
 *
 * Everything is allocated at open; a cycle allocates nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
       STREAM_SAMPLES = 4,
       STREAM_MODEL_ID = 5 };

/* --ground-fix: how deep a loaded foot rests in the planner's ground (m;
 * biped2d's 30.8 kg on its 2e5 N/m contact), and how far off the map must
 * be before it is corrected (m). */
#define GROUND_REST_DEPTH 0.0015
#define GROUND_DEADBAND 0.003

struct mcp_view {
  mcp_view_cfg cfg;
  mcp_world *truth; /* the caller's */
  mcp_world *model; /* the planner's, owned */
  int direct;       /* the state is copied, not reported */
  mcp_rng rng_terrain, rng_state;
  mtf_terrain truth_map, seen; /* the truth's map and what the planner has */
  void *pstate;                /* the planner's state of the cycle */
  void *pred;                  /* diagnose: the planner's prediction */
  void *fpred;                 /* --state-filter: the model's prediction of
                                  this cycle's state from last cycle's */
  int have_filter;
  /* --state-kalman: the base's covariance (m, rad, m/s, rad/s squared), the
   * one-cycle Jacobian of the prediction, and a scratch state to make it. */
  double P[6][6], F[6][6];
  int have_P;
  void *fd;
  int have_pred, map_dirty;
  /* Platforms a foot has stood on (ground fix): their height is known, so
   * sampled worlds keep it. */
  unsigned char known[MTF_MAX_PLATFORMS];
  double known_z[MTF_MAX_PLATFORMS];
  /* --map-fusion: the sums of every map measured so far, and their count. */
  double sum[MTF_MAX_PLATFORMS][3];
  long n_fused;
  double fix_limit; /* ground fix: a map off by more is not the foot's top */
  /* --contact-base: the variance of what the feet have measured of each
   * platform's height (m^2; known[] says which were measured). */
  double known_var[MTF_MAX_PLATFORMS];
  /* --world-samples: worlds drawn from the error model around what the
   * planner is told, for noise-aware scoring (mcp_domain.sample_ctx). */
  int n_samples;
  mcp_world *sample[MCP_MAX_SAMPLES];
  void *sample_ctx[MCP_MAX_SAMPLES];
  mtf_terrain scratch, planned; /* a sample's map; the map with margins */
  mcp_rng rng_samples;
  mcp_view_stats st;
  double sum_x2, sum_z2, sum_p2, sum_v2, sum_gap;
  int n_gap;
  double sum_est2[6]; /* diagnose: the estimate's squared error, by base
                         coordinate */
  int n_est;
  /* Model error (model_id.c): the world's factors, and --model-id's bank. */
  double truth_factor[MCP_MAX_PARAMS];
  int n_params;
  mcp_mid *mid;
};

static void with_margin(const mtf_terrain *in, double m, const mcp_obs *so, const int *stance,
                        mtf_terrain *out);

/* Model error's planner side (model_id.c): --model-known gives the
 * planner's model the world's parameters; --model-id opens its bank. */
static int view_model_open(mcp_view *v, char *why, size_t n) {
  const mcp_view_cfg *c = &v->cfg;
  char reason[256];
  if (c->model_only && !(c->err.model > 0)) {
    snprintf(why, n, "--model-error-only needs --model-error");
    return MCP_ERR_CONFIG;
  }
  if (c->model_known) {
    if (!(c->err.model > 0) || v->n_params <= 0) {
      snprintf(why, n, "--model-known needs --model-error on a world that sets its parameters");
      return MCP_ERR_CONFIG;
    }
    int rc = mcp_world_set_params(v->model, v->truth_factor, reason, sizeof reason);
    if (rc) {
      snprintf(why, n, "--model-known: %s", reason);
      return rc;
    }
  }
  /* Told the world's parameters, there is nothing to identify (the
   * diagnosis wins over --model-id, which a preset may have set). */
  if (c->model_id > 0 && !c->model_known) {
    /* The comparison's spread: the model's own (sigma, and sigma / 0.1 s
     * on the speed), and, with a state estimate that is off, what the
     * estimate's error adds to a prediction's miss (the report and the
     * state it was predicted from are both off: twice the variance, and
     * the velocity's over a cycle on a position), as a robot's estimator
     * states its covariance; with velocity noise in the world (the
     * planner's noise model), the impulse a cycle starts with, on the
     * speed and, over the cycle, on a position. */
    double s = c->model_id_sigma > 0 ? c->model_id_sigma : 0.002, sv = s / 0.1;
    double ep = c->err.state_pos, ev = c->err.state_vel, pn = c->model_id_noise;
    if (ep > 0 || ev > 0 || pn > 0) {
      double cy = mcp_world_domain(v->model)->cycle;
      s = sqrt(s * s + 2 * ep * ep + cy * cy * (ev * ev + pn * pn));
      sv = sqrt(sv * sv + 2 * ev * ev + pn * pn);
    }
    mcp_mid_cfg mc = {c->model_id, c->err.model > 0 ? c->err.model : 0.2, s, sv,
                      c->model_id_jitter > 0 ? c->model_id_jitter : 0.01, c->model_id_best,
                      c->model_id_pf, mcp_rng_derive(c->seed, STREAM_MODEL_ID)};
    v->mid = mcp_mid_open(v->model, &mc, why, n);
    if (!v->mid) return MCP_ERR_CONFIG;
    if (v->n_params <= 0) v->n_params = mcp_world_params(v->model);
  }
  return MCP_OK;
}

/* --model-id each cycle: the bank weighed on what the robot did, the
 * planner's model set to the estimate, and the sampled worlds' parameters
 * drawn from the weighed bank. */
static int view_model_cycle(mcp_view *v, int running) {
  int rc = mcp_mid_cycle(v->mid, v->model, v->pstate, running);
  char why[256];
  for (int k = 0; !rc && k < v->n_samples; k++)
    rc = mcp_world_set_params(v->sample[k], mcp_mid_draw(v->mid), why, sizeof why);
  return rc;
}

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

int mcp_view_needed(const mcp_view_cfg *c) {
  const mcp_error_cfg *e = &c->err;
  return e->terrain > 0 || e->state_pos > 0 || e->state_vel > 0 || e->model > 0 ||
         (e->world_model && *e->world_model) || c->ground_fix || c->diagnose ||
         c->world_samples > 0 || c->edge_margin > 0 || c->state_filter > 0 || c->exact_near > 0 ||
         c->contact_base || c->leg_velocity || c->state_kalman > 0 || c->model_id > 0 ||
         c->model_known || c->model_only > 0;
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
  mcp_view *v = calloc(1, sizeof *v);
  if (!v) {
    snprintf(why, n, "out of memory");
    return NULL;
  }
  v->cfg = *cfg;
  v->truth = truth;
  v->fix_limit = fmax(0.01, 4.0 * cfg->err.terrain);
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
    v->seen = v->truth_map;
    if (e->terrain > 0 && (rc = measure(&v->seen, e->terrain, &v->rng_terrain))) goto fail;
    v->planned = v->seen;
    if (cfg->edge_margin > 0) with_margin(&v->seen, cfg->edge_margin, NULL, NULL, &v->planned);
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
  if ((cfg->contact_base || cfg->leg_velocity) &&
      (!truth->base || !truth->shift_base || !v->model->feet || v->seen.n_boxes > 0)) {
    snprintf(why, n, "%s: %s has no planar feet to estimate from",
             cfg->contact_base ? "--contact-base" : "--leg-velocity", dt->name);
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
  if (cfg->exact_near > 0 && (!v->model->set_terrain || v->seen.n_boxes > 0)) {
    snprintf(why, n, "--exact-near: %s has no platforms to make exact in place", dm->name);
    goto fail;
  }
  if (cfg->ground_fix && (!v->model->set_terrain || v->seen.n_boxes > 0)) {
    snprintf(why, n, "--ground-fix: %s has no platforms to correct in place", dm->name);
    goto fail;
  }
  if ((rc = view_model_open(v, why, n))) goto fail;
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
  v->pstate = aligned_alloc(64, (dm->state_size + 63) / 64 * 64);
  v->pred = aligned_alloc(64, (dm->state_size + 63) / 64 * 64);
  v->fpred = aligned_alloc(64, (dm->state_size + 63) / 64 * 64);
  v->fd = aligned_alloc(64, (dm->state_size + 63) / 64 * 64);
  if (!(cfg->state_filter >= 0 && cfg->state_filter < 1)) {
    snprintf(why, n, "--state-filter %g: a weight in [0, 1)", cfg->state_filter);
    goto fail;
  }
  if (cfg->state_kalman > 0 && (!truth->base || !truth->shift_base || !v->model->feet)) {
    snprintf(why, n, "--state-kalman: %s has no planar base to filter", dt->name);
    goto fail;
  }
  if (!v->pstate || !v->pred || !v->fpred || !v->fd) {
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
  mcp_mid_free(v->mid);
  for (int k = 0; k < MCP_MAX_SAMPLES; k++) mcp_world_free(v->sample[k]);
  mcp_world_free(v->model);
  free(v->pstate);
  free(v->pred);
  free(v->fpred);
  free(v->fd);
  free(v);
}

mcp_world *mcp_view_world(mcp_view *v) { return v ? v->model : NULL; }

void mcp_view_stats_get(const mcp_view *v, mcp_view_stats *out) {
  *out = v->st;
  int k = v->st.predicted;
  if (k > 0) {
    out->pred_x_rms = sqrt(v->sum_x2 / k);
    out->pred_z_rms = sqrt(v->sum_z2 / k);
    out->pred_pitch_rms = sqrt(v->sum_p2 / k);
    out->pred_vx_rms = sqrt(v->sum_v2 / k);
  }
  out->contact_gap_mean = v->n_gap ? v->sum_gap / v->n_gap : 0;
  for (int c = 0; c < 6; c++) out->est_rms[c] = v->n_est ? sqrt(v->sum_est2[c] / v->n_est) : 0;
  if (v->mid) {
    mcp_mid_counts(v->mid, &out->id_sim_seconds, &out->id_updates, &out->id_resamples);
    const double *est = mcp_mid_estimate(v->mid);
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

/* The ground made consistent with the robot's own contacts: a foot the
 * robot feels on the ground stands on the map. The platform under it (in
 * the planner's map) gets its top at the foot's estimated height; a foot
 * over a mapped gap stands on the nearer platform, whose edge moves out to
 * it. Returns whether the map changed. */
static int fix_ground(mcp_view *v, const mcp_obs *truth_obs, const mcp_obs *seen_obs) {
  int changed = 0;
  mtf_terrain *m = &v->seen;
  for (int f = 0; f < 2; f++) {
    if (!truth_obs->contact[f]) continue;
    double x = seen_obs->foot[f][0], z = seen_obs->foot[f][2];
    int at = -1, near = -1;
    double best = INFINITY;
    for (int i = 0; i < m->n_platforms; i++) {
      const mtf_platform *p = &m->platform[i];
      if (x >= p->x0 && x <= p->x1) {
        at = i;
        break;
      }
      double d = x < p->x0 ? p->x0 - x : x - p->x1;
      if (d < best) best = d, near = i;
    }
    if (at < 0 && near >= 0 && best < 0.3) {
      /* The foot stands where the map has a gap: the edge was measured
       * wrong. Move it just past the foot, never over a neighbour. */
      mtf_platform *p = &m->platform[near];
      const double pad = 0.02;
      if (x < p->x0) {
        double lim = near > 0 ? m->platform[near - 1].x1 : -INFINITY;
        p->x0 = fmax(x - pad, lim);
      } else {
        double lim = near + 1 < m->n_platforms ? m->platform[near + 1].x0 : INFINITY;
        p->x1 = fmin(x + pad, lim);
      }
      at = near;
      v->st.edge_fixes++;
      changed = 1;
    }
    /* A loaded foot rests a little inside the ground (biped2d: its
     * weight on the contact spring, about 1.5 mm): the top goes that far
     * above the foot, and only when the map is off by more than the
     * deadband, so an exact map stays as it is. */
    if (at >= 0) v->known[at] = 1;
    /* A foot far off the top is on an edge's side, not standing on it. */
    double off = fabs(m->platform[at < 0 ? 0 : at].z - (z + GROUND_REST_DEPTH));
    if (at >= 0 && off > GROUND_DEADBAND && off < v->fix_limit) {
      m->platform[at].z = z + GROUND_REST_DEPTH;
      v->st.height_fixes++;
      changed = 1;
    }
    if (at >= 0) v->known_z[at] = m->platform[at].z;
  }
  return changed;
}

/* --edge-margin: the planner's map with every edge that borders a gap
 * moved M inward (a step's shared edge stays), so plans keep their
 * footholds M from where the map says an edge is; a platform keeps at
 * least 2 cm, and an edge never moves past a foot the robot stands on. */
static void with_margin(const mtf_terrain *in, double m, const mcp_obs *so, const int *stance,
                        mtf_terrain *out) {
  *out = *in;
  for (int i = 0; i < out->n_platforms; i++) {
    mtf_platform *p = &out->platform[i];
    const mtf_platform *q = &in->platform[i];
    int gap_before = i > 0 && in->platform[i - 1].x1 < q->x0;
    int gap_after = i + 1 < in->n_platforms && in->platform[i + 1].x0 > q->x1;
    double cut = fmin(m, 0.5 * (q->x1 - q->x0 - 0.02));
    if (cut <= 0) continue;
    double x0 = gap_before ? q->x0 + cut : q->x0, x1 = gap_after ? q->x1 - cut : q->x1;
    for (int f = 0; so && f < 2; f++) {
      if (!stance[f]) continue;
      double fx = so->foot[f][0];
      if (fx >= q->x0 && fx < x0) x0 = fmax(q->x0, fx - 0.02);
      if (fx <= q->x1 && fx > x1) x1 = fmin(q->x1, fx + 0.02);
    }
    p->x0 = x0;
    p->x1 = x1;
  }
  /* Obstacles (Cassie's boxes) grow by M on every side: a plan keeps M
   * from where the map says a box is. */
  for (int i = 0; i < out->n_boxes; i++) {
    out->box[i].hx += m;
    out->box[i].hy += m;
  }
}

/* The platform of map `m` whose top is under x, or -1 (a gap). */
static int platform_at(const mtf_terrain *m, double x) {
  for (int i = 0; i < m->n_platforms; i++)
    if (x >= m->platform[i].x0 && x < m->platform[i].x1) return i;
  return -1;
}

/* Two feet this far apart along x (m) fix a rotation too; nearer, the
 * pitch (rate) they give is too sensitive to their own errors. */
#define TWO_FEET_SPAN 0.15
/* --leg-velocity: how fast a loaded stance foot still moves (m/s RMS; the
 * biped's feet measured so: 0.01 in tests/test_view.c's run). */
#define LEG_SLIP 0.01
/* --contact-base: a stance foot further off its top than this many
 * standard deviations of the two errors together is not on it. */
#define CONTACT_GATE 4.0

/* The planner-side estimator's kinematic constraints on the reported
 * state `port` (--contact-base, --leg-velocity): the stance feet (felt on
 * the ground, `felt`, and loaded) rest on the planner's map and stand
 * still. Positions first, then the rates of the moved state. */
static int constrain(mcp_view *v, mcp_portable *port, const int *felt) {
  const mcp_error_cfg *e = &v->cfg.err;
  double pos[2][2], vel[2][2], load[2], rest[2], b[MCP_MAX_BASE], d[MCP_MAX_BASE];
  int stance[2], on[2], plat[2];
  mcp_world *w = v->model;
  int nf = w->feet(w->impl, port, pos, vel, load, stance, rest);
  int nb = w->base(w->impl, port, b);
  if (nf != 2 || nb != 6) return MCP_ERR_STATE;
  int n_on = 0;
  for (int f = 0; f < 2; f++) {
    plat[f] = platform_at(&v->seen, pos[f][0]);
    on[f] = felt[f] && stance[f] && plat[f] >= 0;
    n_on += on[f];
  }
  if (!n_on) return MCP_OK;
  int two = n_on == 2 && fabs(pos[1][0] - pos[0][0]) > TWO_FEET_SPAN;
  if (v->cfg.contact_base && e->state_pos > 0) {
    /* Each stance foot's height error against the map, the base's share of
     * it by the variances: the base's (state_pos^2, or the Kalman filter's
     * own when it runs) against the map's under that foot (the map error's,
     * fewer by fusion, or what the feet have measured of that platform).
     * The map's share is --ground-fix's. */
    int kf = v->cfg.state_kalman > 0 && v->have_P;
    double err[2] = {0, 0}, vp = kf ? v->P[1][1] : e->state_pos * e->state_pos, kept = 0;
    double vg[2] = {0, 0};
    for (int f = 0; f < 2; f++) {
      if (!on[f]) continue;
      int i = plat[f];
      vg[f] = e->terrain * e->terrain / (v->n_fused > 1 ? (double)v->n_fused : 1.0);
      if (v->known[i] && v->known_var[i] < vg[f]) vg[f] = v->known_var[i];
      double raw = v->seen.platform[i].z - rest[f] - pos[f][1];
      /* A foot far more off than the two errors allow (beyond
       * CONTACT_GATE standard deviations) does not stand on that top: it
       * is against a side face, or on the next platform. It says nothing. */
      if (!(fabs(raw) <= CONTACT_GATE * sqrt(vp + vg[f]))) {
        on[f] = 0;
        v->st.contact_rejected++;
        continue;
      }
      err[f] = vp / (vp + vg[f]) * raw;
    }
    int n_fix = on[0] + on[1];
    if (!n_fix) goto rates;
    two = n_fix == 2 && fabs(pos[1][0] - pos[0][0]) > TWO_FEET_SPAN;
    for (int f = 0; f < 2; f++) {
      if (!on[f]) continue;
      kept += vg[f] / (vp + vg[f]) / n_fix;
      v->known_var[plat[f]] = vp * vg[f] / (vp + vg[f]);
    }
    memset(d, 0, sizeof d);
    if (two) {
      /* dz + dpitch rx_f = err_f for both feet (a pitch turns a foot at
       * rx from the hip by rx dpitch in z). */
      double r0 = pos[0][0] - b[0], r1 = pos[1][0] - b[0];
      d[2] = (err[1] - err[0]) / (r1 - r0);
      d[1] = err[0] - d[2] * r0;
    } else {
      d[1] = (err[0] + err[1]) / n_fix;
    }
    v->st.base_fixes++;
    /* The Kalman filter's z now knows what the feet said (its variance
     * shrinks as the map's share of the height). */
    if (v->have_P)
      for (int j = 0; j < 6; j++) {
        v->P[1][j] *= kept;
        if (j != 1) v->P[j][1] *= kept;
      }
    int rc = w->shift_base(w->impl, port, d);
    if (rc) return rc;
    w->feet(w->impl, port, pos, vel, load, stance, rest);
    w->base(w->impl, port, b);
  }
rates:
  if (v->cfg.leg_velocity && e->state_vel > 0) {
    /* A stance foot stands still: after the shift (dvx, dvz) its velocity
     * is v + (dvx, dvz). (The pitch rate from two stance feet was tried:
     * their slip, a few cm/s, makes it worse than the report.) */
    /* The most loaded stance foot only (a lightly loaded one slips), its
     * velocity fused with the report by the variances: the report's
     * (state_vel^2) against the kinematics', which is the foot's own slip
     * (LEG_SLIP) and the reported pitch rate's error carried by the leg
     * (r x dw: |rz| state_vel along x, |rx| state_vel along z). */
    if (!on[0] && !on[1]) return MCP_OK;
    memset(d, 0, sizeof d);
    int best = on[0] && (!on[1] || load[0] >= load[1]) ? 0 : 1;
    /* The estimate's variances: the report's, or the Kalman filter's. */
    int kf = v->cfg.state_kalman > 0 && v->have_P;
    double vx = kf ? v->P[3][3] : e->state_vel * e->state_vel;
    double vz = kf ? v->P[4][4] : e->state_vel * e->state_vel;
    double vw = kf ? v->P[5][5] : e->state_vel * e->state_vel;
    double rx = pos[best][0] - b[0], rz = pos[best][1] - b[1];
    double kx = LEG_SLIP * LEG_SLIP + rz * rz * vw, kz = LEG_SLIP * LEG_SLIP + rx * rx * vw;
    double sx = vx / (vx + kx), sz = vz / (vz + kz);
    d[3] = -vel[best][0] * sx;
    d[4] = -vel[best][1] * sz;
    if (kf)
      for (int j = 0; j < 6; j++) {
        v->P[3][j] *= 1 - sx;
        v->P[j][3] *= 1 - sx;
        v->P[4][j] *= 1 - sz;
        v->P[j][4] *= 1 - sz;
      }
    v->st.velocity_fixes++;
    int rc = w->shift_base(w->impl, port, d);
    if (rc) return rc;
  }
  return MCP_OK;
}

/* The report's variance of base coordinate k (the configured error; a
 * coordinate reported exactly gets 0). */
static double report_var(const mcp_view *v, int k) {
  double s = k < 3 ? v->cfg.err.state_pos : v->cfg.err.state_vel;
  return s * s;
}

/* The model's own error over a cycle (Q): the fraction --state-kalman of
 * the report's, and never quite 0, so a coordinate reported exactly gets
 * the gain 1 (the report, as it is). */
static double model_var(const mcp_view *v, int k) {
  return v->cfg.state_kalman * v->cfg.state_kalman * report_var(v, k) + 1e-12;
}

/* --state-kalman: the reported base `port` replaced by the Kalman update
 * of the model's prediction (fpred, made last cycle with the Jacobian F)
 * with it: P- = F P F' + Q, K = P- (P- + R)^-1, estimate = prediction +
 * K (report - prediction), P = (I - K) P-. No prediction (the first
 * cycle, or the model predicted a fall): the report, P = R. */
static int kalman(mcp_view *v, mcp_portable *port) {
  double bm[MCP_MAX_BASE], bp[MCP_MAX_BASE], d[MCP_MAX_BASE];
  int nm = v->truth->base(v->truth->impl, port, bm);
  if (nm != 6) return MCP_ERR_STATE;
  mcp_portable pred;
  if (!v->have_P || !v->have_filter || mcp_world_export(v->model, v->fpred, &pred) != MCP_OK ||
      v->model->base(v->model->impl, &pred, bp) != 6) {
    memset(v->P, 0, sizeof v->P);
    for (int k = 0; k < 6; k++) v->P[k][k] = report_var(v, k);
    v->have_P = 1;
    return MCP_OK;
  }
  double Pp[6][6], S[6][6], K[6][6], T[6][6];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += v->F[i][k] * v->P[k][j];
      T[i][j] = a;
    }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += T[i][k] * v->F[j][k];
      Pp[i][j] = a + (i == j ? model_var(v, i) : 0);
      S[i][j] = Pp[i][j] + (i == j ? report_var(v, i) : 0);
    }
  /* K = Pp S^-1: S is symmetric positive definite; Gauss-Jordan on
   * [S | I] with partial pivoting gives S^-1. */
  double A[6][12];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 12; j++) A[i][j] = j < 6 ? S[i][j] : (j - 6 == i);
  for (int c = 0; c < 6; c++) {
    int piv = c;
    for (int r = c + 1; r < 6; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (!(fabs(A[piv][c]) > 0)) return MCP_ERR_STATE;
    for (int j = 0; j < 12; j++) {
      double t = A[c][j];
      A[c][j] = A[piv][j];
      A[piv][j] = t;
    }
    double inv = 1.0 / A[c][c];
    for (int j = 0; j < 12; j++) A[c][j] *= inv;
    for (int r = 0; r < 6; r++) {
      if (r == c) continue;
      double f = A[r][c];
      for (int j = 0; j < 12; j++) A[r][j] -= f * A[c][j];
    }
  }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += Pp[i][k] * A[k][6 + j];
      K[i][j] = a;
    }
  for (int i = 0; i < 6; i++) {
    double a = bp[i];
    for (int k = 0; k < 6; k++) a += K[i][k] * (bm[k] - bp[k]);
    d[i] = a - bm[i];
  }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double a = Pp[i][j];
      for (int k = 0; k < 6; k++) a -= K[i][k] * Pp[k][j];
      T[i][j] = a;
    }
  /* Kept symmetric against rounding. */
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) v->P[i][j] = 0.5 * (T[i][j] + T[j][i]);
  v->st.kalman_updates++;
  return v->truth->shift_base(v->truth->impl, port, d);
}

/* --state-kalman: the Jacobian of the one-cycle prediction from this
 * cycle's estimate, by differences: each base coordinate moved by one
 * report error's size (a secant across the error's spread, as the
 * contacts make the map far from linear), the model run a cycle. */
static void kalman_jacobian(mcp_view *v, int running) {
  const mcp_domain *dm = mcp_world_domain(v->model);
  mcp_portable p0, pk, out;
  double b0[MCP_MAX_BASE], bk[MCP_MAX_BASE];
  int ok = mcp_world_export(v->model, v->fpred, &out) == MCP_OK &&
           v->model->base(v->model->impl, &out, b0) == 6 &&
           mcp_world_export(v->model, v->pstate, &p0) == MCP_OK;
  for (int k = 0; k < 6; k++) {
    double dd[MCP_MAX_BASE] = {0}, h = sqrt(report_var(v, k));
    if (h < 1e-4) h = 1e-4;
    dd[k] = h;
    pk = p0;
    mcp_features f;
    memset(&f, 0, sizeof f);
    int good = ok && v->model->shift_base(v->model->impl, &pk, dd) == MCP_OK &&
               mcp_world_import(v->model, &pk, v->fd) == MCP_OK &&
               dm->advance(dm->ctx, v->fd, running, dm->cycle, &f) == MCP_OK &&
               mcp_world_export(v->model, v->fd, &out) == MCP_OK &&
               v->model->base(v->model->impl, &out, bk) == 6;
    for (int i = 0; i < 6; i++) v->F[i][k] = good ? (bk[i] - b0[i]) / h : (i == k);
  }
}

/* Make the planner's state of this cycle from the truth's `state`. */
static int tell(mcp_view *v, const void *state) {
  const mcp_domain *dm = mcp_world_domain(v->model);
  const mcp_error_cfg *e = &v->cfg.err;
  char why[256];
  if (e->terrain_fresh && e->terrain > 0) {
    /* A map measured anew: the truth's, with a fresh error; with fusion,
     * the mean of every map measured so far (each edge and height; means
     * of ordered maps stay ordered and shared edges shared). What the
     * feet measured stays. */
    v->seen = v->truth_map;
    int rc = measure(&v->seen, e->terrain, &v->rng_terrain);
    if (rc) return rc;
    if (v->cfg.map_fusion) {
      v->n_fused++;
      for (int i = 0; i < v->seen.n_platforms; i++) {
        mtf_platform *p = &v->seen.platform[i];
        v->sum[i][0] += p->x0;
        v->sum[i][1] += p->x1;
        v->sum[i][2] += p->z;
        p->x0 = v->sum[i][0] / (double)v->n_fused;
        p->x1 = v->sum[i][1] / (double)v->n_fused;
        p->z = v->sum[i][2] / (double)v->n_fused;
      }
    }
    for (int i = 0; i < v->seen.n_platforms; i++)
      if (v->known[i]) v->seen.platform[i].z = v->known_z[i];
    v->map_dirty = 1;
  }
  const mcp_domain *dt = mcp_world_domain(v->truth);
  mcp_obs to, so;
  dt->observe(dt->ctx, state, &to);
  if (v->direct) {
    memcpy(v->pstate, state, dm->state_size);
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
        if (v->cfg.state_error_axes && !(v->cfg.state_error_axes & (1u << k))) d[k] = 0;
      }
      rc = v->truth->shift_base(v->truth->impl, &port, d);
      if (rc) return rc;
    }
    if (v->cfg.state_filter > 0 && !(v->cfg.state_kalman > 0) && v->have_filter) {
      /* A model-based estimator: the base pulled toward where the model
       * predicted it from last cycle's estimate, by the filter's weight. */
      mcp_portable pred;
      double bm[MCP_MAX_BASE], bp[MCP_MAX_BASE], d[MCP_MAX_BASE];
      int nm = v->truth->base(v->truth->impl, &port, bm);
      rc = mcp_world_export(v->model, v->fpred, &pred);
      int np = rc ? -1 : v->model->base(v->model->impl, &pred, bp);
      if (nm > 0 && nm == np) {
        for (int k = 0; k < nm; k++)
          d[k] = !v->cfg.state_filter_axes || (v->cfg.state_filter_axes & (1u << k))
                     ? v->cfg.state_filter * (bp[k] - bm[k])
                     : 0;
        rc = v->truth->shift_base(v->truth->impl, &port, d);
        if (rc) return rc;
      }
    }
    if (v->cfg.state_kalman > 0 && (rc = kalman(v, &port))) return rc;
    if ((v->cfg.contact_base || v->cfg.leg_velocity) && (rc = constrain(v, &port, to.contact)))
      return rc;
    rc = mcp_world_import(v->model, &port, v->pstate);
    if (rc) {
      /* An estimate the model cannot hold (a foot estimated under its
       * ground beyond what it accepts): the robot plans from the last
       * one it could; counted. */
      v->st.import_refused++;
      return MCP_OK;
    }
  }
  dm->observe(dm->ctx, v->pstate, &so);
  if (v->cfg.ground_fix && fix_ground(v, &to, &so)) v->map_dirty = 1;
  if (v->cfg.exact_near > 0) {
    /* A diagnosis, not a method: the map exact where platforms begin
     * within exact_near m ahead of the body (sensing that is perfect up
     * close), to find where an error matters. */
    for (int i = 0; i < v->seen.n_platforms; i++)
      if (v->truth_map.platform[i].x0 < to.x + v->cfg.exact_near &&
          memcmp(&v->seen.platform[i], &v->truth_map.platform[i], sizeof(mtf_platform))) {
        v->seen.platform[i] = v->truth_map.platform[i];
        v->map_dirty = 1;
      }
  }
  double m = v->cfg.edge_margin;
  if (v->map_dirty || m > 0) {
    const mtf_terrain *plan = &v->seen;
    if (m > 0) {
      with_margin(&v->seen, m, &so, to.contact, &v->planned);
      plan = &v->planned;
    }
    int rc = mcp_world_set_terrain(v->model, plan, why, sizeof why);
    if (rc) return rc;
    v->map_dirty = 0;
  }
  /* The sampled worlds, drawn anew each cycle around the planner's map;
   * what the feet have measured stays: the height of a platform stood on,
   * and the ground under a foot on it now. */
  if (e->terrain > 0)
    for (int k = 0; k < v->n_samples; k++) {
      v->scratch = v->seen;
      int rc = measure(&v->scratch, e->terrain, &v->rng_samples);
      for (int i = 0; !rc && i < v->scratch.n_platforms; i++) {
        mtf_platform *p = &v->scratch.platform[i];
        const mtf_platform *q = &v->seen.platform[i];
        if (v->known[i]) p->z = v->known_z[i];
        for (int f = 0; f < 2; f++) {
          double fx = so.foot[f][0];
          if (!to.contact[f] || fx < q->x0 || fx > q->x1) continue;
          p->z = q->z;
          if (fx < p->x0) p->x0 = fx - 0.02 > q->x0 ? fx - 0.02 : q->x0;
          if (fx > p->x1) p->x1 = fx + 0.02 < q->x1 ? fx + 0.02 : q->x1;
        }
      }
      if (!rc) rc = mtf_check(&v->scratch, why, sizeof why);
      if (!rc && m > 0) {
        v->planned = v->scratch;
        with_margin(&v->planned, m, &so, to.contact, &v->scratch);
      }
      if (!rc) rc = mcp_world_set_terrain(v->sample[k], &v->scratch, why, sizeof why);
      if (rc) return rc;
    }
  return MCP_OK;
}

/* Diagnostics: how far the stance feet start from the planner's ground,
 * and the planner's one-cycle prediction (checked after the cycle). */
static void diagnose_before(mcp_view *v, const void *state, int running) {
  const mcp_domain *dt = mcp_world_domain(v->truth), *dm = mcp_world_domain(v->model);
  mcp_obs to, so;
  dt->observe(dt->ctx, state, &to);
  dm->observe(dm->ctx, v->pstate, &so);
  for (int f = 0; f < 2; f++) {
    if (!to.contact[f]) continue;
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
      mcp_world_export(v->model, v->pstate, &pp) == MCP_OK) {
    int nt = v->truth->base(v->truth->impl, &pt, bt), np = v->model->base(v->model->impl, &pp, bp);
    if (nt == np && nt > 0) {
      for (int k = 0; k < nt && k < 6; k++) v->sum_est2[k] += (bp[k] - bt[k]) * (bp[k] - bt[k]);
      v->n_est++;
    }
  }
  memcpy(v->pred, v->pstate, dm->state_size);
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
  int rc = tell(s->v, state);
  if (rc) return rc;
  if (s->v->mid && (rc = view_model_cycle(s->v, running))) return rc;
  s->v->st.cycles++;
  if (s->v->cfg.diagnose) diagnose_before(s->v, state, running);
  if (s->v->cfg.state_filter > 0 || s->v->cfg.state_kalman > 0) {
    /* The estimator's prediction of the next cycle's state: this cycle's
     * estimate under the action that runs (one cycle of the planner's
     * model, outside the planning budget, as a robot's estimator runs its
     * own). */
    const mcp_domain *dm = mcp_world_domain(s->v->model);
    memcpy(s->v->fpred, s->v->pstate, dm->state_size);
    mcp_features f;
    memset(&f, 0, sizeof f);
    s->v->have_filter = dm->advance(dm->ctx, s->v->fpred, running, dm->cycle, &f) == MCP_OK &&
                        !f.terminal;
    if (s->v->have_filter && s->v->cfg.state_kalman > 0) kalman_jacobian(s->v, running);
  }
  return s->planner.ask(s->planner.user, ep, s->v->pstate, running);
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
