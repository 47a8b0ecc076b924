/* The planner's estimator (mcp_est, include/mcplan/estimate.h): what the
 * planner's computer makes of what a robot tells it, on the planner's own
 * world. In process the view (view.c) hands it the state and maps it
 * made wrong; over LCM the daemon (src/lcm/pnode.c) hands it the reports
 * and terrain messages it received. The same code either way, so a
 * lockstep run over LCM plans exactly as mcplan-run.
 *
 * Its noise model is its own (the --est-* flags, else the error flags as
 * given): it never reads the world's errors.
 *
 * Everything is allocated at open; a cycle allocates nothing. */
#include "mcplan/estimate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/portable.h"
#include "mcplan/rng.h"
#include "mcplan/terrain_file.h"
#include "runtime/model_id.h"
#include "runtime/world_impl.h"

/* The identification's stream of the view's seed (view.c numbers the
 * others: terrain 1, state 2, model 3, samples 4). */
enum { STREAM_MODEL_ID = 5 };

/* --ground-fix: how deep a loaded foot rests in the planner's ground (m;
 * biped2d's 30.8 kg on its 2e5 N/m contact), and how far off the map must
 * be before it is corrected (m). */
#define GROUND_REST_DEPTH 0.0015
#define GROUND_DEADBAND 0.003

struct mcp_est {
  mcp_view_cfg cfg;
  mcp_world *model; /* the caller's */
  /* The noise model: the report's (m, rad; m/s, rad/s), the map's (m),
   * the parameters' range (a fraction). */
  double sp, sv, st_map, sm;
  const double *oracle; /* --model-known: the world's factors (in process) */
  int n_oracle;
  mtf_terrain seen, planned; /* the map as the planner has it; with margins */
  void *pstate;              /* the planner's state of the cycle */
  void *fpred;               /* the model's prediction of this cycle's state
                                from last cycle's estimate */
  int have_filter;
  /* --state-kalman: the base's covariance (m, rad, m/s, rad/s squared), the
   * one-cycle Jacobian of the prediction, and a scratch state to make it. */
  double P[6][6], F[6][6];
  int have_P;
  /* --state-kalman-bias: the bias states (a persistent change per cycle of
   * vx, vz, pitch rate: m/s, rad/s), their covariance with the base (Pb)
   * and their own (Pbb). */
  double bias[3], Pb[6][3], Pbb[3][3];
  void *fd;
  int map_dirty, refused;
  int felt[2]; /* the cycle's feet felt on the ground */
  /* Platforms a foot has stood on (ground fix): their height is known, so
   * re-measured maps and sampled worlds keep it. */
  unsigned char known[MTF_MAX_PLATFORMS];
  double known_z[MTF_MAX_PLATFORMS];
  /* --map-fusion: the sums of every map measured so far (a platform's
   * edges and top; a box's centre and heading), and their count. */
  double sum[MTF_MAX_PLATFORMS][3];
  double box_sum[MTF_MAX_BOXES][3];
  long n_fused;
  double fix_limit; /* ground fix: a map off by more is not the foot's top */
  /* --contact-base: the variance of what the feet have measured of each
   * platform's height (m^2; known[] says which were measured). */
  double known_var[MTF_MAX_PLATFORMS];
  mcp_est_stats st;
  /* --model-id's bank, and whether it has weighed a cycle. */
  int n_params;
  mcp_mid *mid;
  int mid_used;
  mcp_mgrid *grid; /* --model-id-grid's bank */
  /* --foot-fusion: each platform's top as the map has it (its fused mean,
   * or the last measurement), and what the reports' feet said of it:
   * the sum of their inverse variances and of their heights weighed so. */
  double map_z[MTF_MAX_PLATFORMS], ff_w[MTF_MAX_PLATFORMS], ff_wz[MTF_MAX_PLATFORMS];
};

/* Model error's planner side (model_id.c): --model-known gives the
 * planner's model the world's parameters; --model-id opens its bank. */
static int est_model_open(mcp_est *v, char *why, size_t n) {
  const mcp_view_cfg *c = &v->cfg;
  char reason[256];
  if (c->model_only && !(c->err.model > 0)) {
    snprintf(why, n, "--model-error-only needs --model-error");
    return MCP_ERR_CONFIG;
  }
  if (c->model_known) {
    if (!(c->err.model > 0) || !v->oracle || v->n_oracle <= 0) {
      snprintf(why, n, "--model-known needs --model-error on a world that sets its parameters");
      return MCP_ERR_CONFIG;
    }
    int rc = mcp_world_set_params(v->model, v->oracle, reason, sizeof reason);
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
    double ep = v->sp, ev = v->sv, pn = c->model_id_noise;
    if (ep > 0 || ev > 0 || pn > 0) {
      double cy = mcp_world_domain(v->model)->cycle;
      s = sqrt(s * s + 2 * ep * ep + cy * cy * (ev * ev + pn * pn));
      sv = sqrt(sv * sv + 2 * ev * ev + pn * pn);
    }
    mcp_mid_cfg mc = {c->model_id, v->sm > 0 ? v->sm : 0.2, s, sv,
                      c->model_id_jitter > 0 ? c->model_id_jitter : 0.01, c->model_id_best,
                      c->model_id_pf, mcp_rng_derive(c->seed, STREAM_MODEL_ID)};
    v->mid = mcp_mid_open(v->model, &mc, why, n);
    if (!v->mid) return MCP_ERR_CONFIG;
    v->n_params = mcp_world_params(v->model);
  }
  if (c->model_id_params && !(c->model_id_grid > 0)) {
    snprintf(why, n, "--model-id-params needs --model-id-grid");
    return MCP_ERR_CONFIG;
  }
  if (c->model_id_grid > 0 && !c->model_known) {
    /* The grid weighs the state filter's innovations: it needs the
     * filter, and one identification at a time. */
    if (!(c->state_kalman > 0) || c->model_id > 0 || c->state_kalman_bias > 0) {
      snprintf(why, n, "--model-id-grid %s",
               !(c->state_kalman > 0) ? "needs --state-kalman (it weighs the filter's innovations)"
               : c->model_id > 0      ? "not with --model-id (one identification at a time)"
                                      : "not with --state-kalman-bias (both take the model's error)");
      return MCP_ERR_CONFIG;
    }
    v->grid = mcp_mgrid_open(v->model, c->model_id_grid, c->model_id_params,
                             v->sm > 0 ? v->sm : 0.2, why, n);
    if (!v->grid) return MCP_ERR_CONFIG;
    v->n_params = mcp_world_params(v->model);
  }
  return MCP_OK;
}

/* What each option reads, said once: the options that read the cycle's
 * felt feet, those that read the planner's map as data, and with the filters
 * and identification every option of the estimator (mcp_view_needed
 * counts on this list being whole). */
int mcp_est_uses_felt(const mcp_view_cfg *c) {
  return c->ground_fix || c->foot_fusion || c->contact_base || c->leg_velocity || c->edge_margin > 0;
}

static int uses_map(const mcp_view_cfg *c) {
  return c->ground_fix || c->map_fusion || c->foot_fusion || c->contact_base || c->leg_velocity ||
         c->edge_margin > 0 || c->margin_shrink;
}

int mcp_est_needed(const mcp_view_cfg *c) {
  return mcp_est_uses_felt(c) || uses_map(c) || c->state_filter > 0 || c->state_kalman > 0 || c->model_id > 0;
}

/* The variance of a platform's height on the planner's map: the map
 * error's, fewer by the maps fused so far (n_fused counts only under
 * --map-fusion). */
static double map_var(const mcp_est *v) {
  return v->st_map * v->st_map / (v->n_fused > 1 ? (double)v->n_fused : 1.0);
}

/* --foot-fusion's record of the map's own tops (before the feet's). */
static void map_z_take(mcp_est *v) {
  for (int i = 0; i < v->seen.n_platforms; i++) v->map_z[i] = v->seen.platform[i].z;
}

mcp_est *mcp_est_open(mcp_world *model, const mcp_view_cfg *cfg, const mtf_terrain *map,
                      const double *oracle, int n_oracle, char *why, size_t n) {
  if (!model || !cfg) return NULL;
  mcp_est *e = mcp_world_zalloc(sizeof *e, why, n);
  if (!e) return NULL;
  e->cfg = *cfg;
  e->model = model;
  e->oracle = oracle;
  e->n_oracle = n_oracle;
  e->sp = cfg->est_pos > 0 ? cfg->est_pos : cfg->err.state_pos;
  e->sv = cfg->est_vel > 0 ? cfg->est_vel : cfg->err.state_vel;
  e->st_map = cfg->est_terrain > 0 ? cfg->est_terrain : cfg->err.terrain;
  e->sm = cfg->est_model > 0 ? cfg->est_model : cfg->err.model;
  e->fix_limit = fmax(0.01, 4.0 * e->st_map);
  const mcp_domain *dm = mcp_world_domain(model);
  int rc = MCP_OK;
  if (map) {
    e->seen = *map;
  } else if ((rc = mcp_world_terrain_data(model, &e->seen)) != MCP_OK) {
    if (uses_map(cfg)) {
      snprintf(why, n, "the planner's terrain as data: %s", mcp_strerror(rc));
      goto fail;
    }
    memset(&e->seen, 0, sizeof e->seen);
    rc = MCP_OK;
  }
  e->planned = e->seen;
  map_z_take(e);
  if (cfg->edge_margin > 0) mcp_est_margin_map(&e->seen, cfg->edge_margin, NULL, NULL, &e->planned);
  /* Here, not in the view: the daemon's estimator (src/lcm/pnode.c) opens
   * through this too. */
  if (cfg->margin_shrink && !(cfg->map_fusion && cfg->edge_margin > 0)) {
    snprintf(why, n,
             "--margin-shrink needs --map-fusion and --edge-margin: it shrinks a margin "
             "as the fused map's error falls");
    goto fail;
  }
  if ((cfg->contact_base || cfg->leg_velocity) &&
      (!model->base || !model->shift_base || !model->feet || e->seen.n_boxes > 0)) {
    snprintf(why, n, "%s: %s has no planar feet to estimate from",
             cfg->contact_base ? "--contact-base" : "--leg-velocity", dm->name);
    goto fail;
  }
  if (cfg->foot_fusion && (!model->set_terrain || !model->feet || e->seen.n_boxes > 0 ||
                           !(e->sp > 0) || !(e->st_map > 0))) {
    snprintf(why, n, "--foot-fusion: %s",
             !model->set_terrain || !model->feet || e->seen.n_boxes > 0
                 ? "needs platforms and planar feet (biped2d)"
             : !(e->sp > 0) ? "needs the report's error (--state-error-pos or --est-pos)"
                            : "needs the map's error (--terrain-error or --est-terrain)");
    goto fail;
  }
  if (cfg->ground_fix && (!model->set_terrain || e->seen.n_boxes > 0)) {
    snprintf(why, n, "--ground-fix: %s has no platforms to correct in place", dm->name);
    goto fail;
  }
  if ((rc = est_model_open(e, why, n))) goto fail;
  e->pstate = mcp_buf_state(dm);
  e->fpred = mcp_buf_state(dm);
  e->fd = mcp_buf_state(dm);
  if (!(cfg->state_filter >= 0 && cfg->state_filter < 1)) {
    snprintf(why, n, "--state-filter %g: a weight in [0, 1)", cfg->state_filter);
    goto fail;
  }
  if (cfg->state_filter > 0 && (!model->base || !model->shift_base)) {
    snprintf(why, n, "--state-filter: %s has no state estimator model", dm->name);
    goto fail;
  }
  if (cfg->state_kalman > 0 && (!model->base || !model->shift_base || !model->feet)) {
    snprintf(why, n, "--state-kalman: %s has no planar base to filter", dm->name);
    goto fail;
  }
  if (!(cfg->state_kalman_bias >= 0 && cfg->state_kalman_bias <= 10)) {
    snprintf(why, n, "--state-kalman-bias %g: a fraction in [0, 10]", cfg->state_kalman_bias);
    goto fail;
  }
  if (cfg->state_kalman_bias > 0 && !(cfg->state_kalman > 0)) {
    snprintf(why, n, "--state-kalman-bias needs --state-kalman");
    goto fail;
  }
  if (!(cfg->state_kalman_gate >= 0)) {
    snprintf(why, n, "--state-kalman-gate %g: a chi-square bound >= 0", cfg->state_kalman_gate);
    goto fail;
  }
  if (cfg->state_kalman_gate > 0 && !(cfg->state_kalman > 0)) {
    snprintf(why, n, "--state-kalman-gate needs --state-kalman");
    goto fail;
  }
  if (!e->pstate || !e->fpred || !e->fd) {
    snprintf(why, n, "out of memory");
    goto fail;
  }
  return e;
fail:
  if (rc && !why[0]) snprintf(why, n, "%s", mcp_strerror(rc));
  mcp_est_free(e);
  return NULL;
}

void mcp_est_free(mcp_est *e) {
  if (!e) return;
  mcp_mgrid_free(e->grid);
  mcp_mid_free(e->mid);
  free(e->pstate);
  free(e->fpred);
  free(e->fd);
  free(e);
}

int mcp_est_reset(mcp_est *e) {
  e->have_filter = 0;
  e->have_P = 0;
  e->refused = 0;
  if (e->grid) {
    /* A new run's world may be another robot's: learnt anew. */
    char why[256];
    mcp_mgrid_reset(e->grid);
    if (mcp_world_set_params(e->model, mcp_mgrid_estimate(e->grid), why, sizeof why))
      return MCP_ERR_CONFIG;
  }
  if (e->mid && e->mid_used) {
    /* The bank compares each report with last cycle's state: a new run has
     * none. Opened anew (its draws as at the start). */
    char why[256];
    mcp_mid_free(e->mid);
    e->mid = NULL;
    e->mid_used = 0;
    if (est_model_open(e, why, sizeof why)) return MCP_ERR_CONFIG;
  }
  return MCP_OK;
}

int mcp_est_restart(mcp_est *e, const mtf_terrain *map) {
  if (map) e->seen = *map;
  map_z_take(e);
  memset(e->known, 0, sizeof e->known);
  memset(e->known_z, 0, sizeof e->known_z);
  memset(e->known_var, 0, sizeof e->known_var);
  memset(e->ff_w, 0, sizeof e->ff_w);
  memset(e->ff_wz, 0, sizeof e->ff_wz);
  memset(e->sum, 0, sizeof e->sum);
  memset(e->box_sum, 0, sizeof e->box_sum);
  e->n_fused = 0;
  e->map_dirty = 1;
  return mcp_est_reset(e);
}

/* --foot-fusion: platform i's top, the map's value and the feet's fused
 * by their variances (the map's, map_var; the feet's: 1 / ff_w), and, if
 * var, the variance of the result. */
static double ff_top(const mcp_est *v, int i, double *var) {
  double vm = map_var(v);
  double w = 1.0 / vm + v->ff_w[i];
  if (var) *var = 1.0 / w;
  return (v->map_z[i] / vm + v->ff_wz[i]) / w;
}

/* --map-fusion: three measured values added to their sums and replaced by
 * the means of the n measurements so far. */
static void fuse3(double sum[3], double *a, double *b, double *c, long n) {
  sum[0] += *a;
  sum[1] += *b;
  sum[2] += *c;
  *a = sum[0] / (double)n;
  *b = sum[1] / (double)n;
  *c = sum[2] / (double)n;
}

int mcp_est_map(mcp_est *v, const mtf_terrain *measured) {
  /* A map measured anew; with fusion, the mean of every map measured so
   * far (each edge and height; means of ordered maps stay ordered and
   * shared edges shared). What the feet measured stays. */
  if ((measured->n_platforms != v->seen.n_platforms || measured->n_boxes != v->seen.n_boxes) &&
      v->cfg.map_fusion) {
    /* Another layout: a new map, not a measurement of this one. */
    memset(v->sum, 0, sizeof v->sum);
    memset(v->box_sum, 0, sizeof v->box_sum);
    v->n_fused = 0;
    memset(v->known, 0, sizeof v->known);
  }
  if (measured->n_platforms != v->seen.n_platforms) {
    memset(v->ff_w, 0, sizeof v->ff_w);
    memset(v->ff_wz, 0, sizeof v->ff_wz);
  }
  v->seen = *measured;
  if (v->cfg.map_fusion) {
    v->n_fused++;
    for (int i = 0; i < v->seen.n_platforms; i++) {
      mtf_platform *p = &v->seen.platform[i];
      fuse3(v->sum[i], &p->x0, &p->x1, &p->z, v->n_fused);
    }
    /* A box's measured centre and heading, each the mean so far (its
     * sizes are the map's: a measurement does not move them). The heading
     * is averaged as it is measured, about the box's own: no wrap. */
    for (int i = 0; i < v->seen.n_boxes; i++) {
      mtf_box *b = &v->seen.box[i];
      fuse3(v->box_sum[i], &b->x, &b->y, &b->yaw, v->n_fused);
    }
  }
  map_z_take(v);
  for (int i = 0; i < v->seen.n_platforms; i++) {
    if (v->known[i] && !v->cfg.foot_fusion) v->seen.platform[i].z = v->known_z[i];
    if (v->ff_w[i] > 0) v->seen.platform[i].z = ff_top(v, i, NULL);
  }
  v->map_dirty = 1;
  return MCP_OK;
}

/* The ground made consistent with the robot's own contacts: a foot the
 * robot feels on the ground stands on the map. The platform under it (in
 * the planner's map) gets its top at the foot's estimated height; a foot
 * over a mapped gap stands on the nearer platform, whose edge moves out to
 * it. Returns whether the map changed. */
static int fix_ground(mcp_est *v, const int *felt, const mcp_obs *seen_obs) {
  int changed = 0;
  mtf_terrain *m = &v->seen;
  for (int f = 0; f < 2; f++) {
    if (!felt[f]) continue;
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
    /* With --foot-fusion the reports' feet measure that top instead. */
    if (at >= 0 && !v->cfg.foot_fusion && off > GROUND_DEADBAND && off < v->fix_limit) {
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
void mcp_est_margin_map(const mtf_terrain *in, double m, const mcp_obs *so, const int *stance,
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

/* --foot-fusion, on the report as it came (before any filter): each felt,
 * loaded foot on a platform of the map measures that platform's top at
 * its reported height plus its rest depth. The report's error is fresh
 * each cycle and independent of the map, so these measurements average
 * down, where the filtered estimate, whose prediction stands on the map,
 * would only repeat the map's error back to it. The variance of one: the
 * base's height error and its pitch error over the foot's lever,
 * sp^2 (1 + rx^2). A foot further off the map's top than the two errors
 * allow (CONTACT_GATE) is on a side face or another platform: not used. */
static void fuse_feet(mcp_est *v, const mcp_portable *port) {
  double pos[2][2], vel[2][2], load[2], rest[2], b[MCP_MAX_BASE];
  int stance[2] = {0, 0};
  mcp_world *w = v->model;
  if (w->feet(w->impl, port, pos, vel, load, stance, rest) != 2 || w->base(w->impl, port, b) < 1)
    return;
  for (int f = 0; f < 2; f++) {
    if (!v->felt[f] || !stance[f]) continue;
    int i = platform_at(&v->seen, pos[f][0]);
    if (i < 0) continue;
    double rx = pos[f][0] - b[0], var = v->sp * v->sp * (1.0 + rx * rx), vt;
    double top = pos[f][1] + rest[f], now = ff_top(v, i, &vt);
    if (!(fabs(top - now) <= CONTACT_GATE * sqrt(var + vt))) continue;
    v->ff_w[i] += 1.0 / var;
    v->ff_wz[i] += top / var;
    v->seen.platform[i].z = ff_top(v, i, NULL);
    v->map_dirty = 1;
    v->st.foot_fusions++;
  }
}

/* The planner-side estimator's kinematic constraints on the reported
 * state `port` (--contact-base, --leg-velocity): the stance feet (felt on
 * the ground, `felt`, and loaded) rest on the planner's map and stand
 * still. Positions first, then the rates of the moved state. */
static int constrain(mcp_est *v, mcp_portable *port, const int *felt) {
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
  if (v->cfg.contact_base && v->sp > 0) {
    /* Each stance foot's height error against the map, the base's share of
     * it by the variances: the base's (the report's sp^2, or the Kalman
     * filter's own when it runs) against the map's under that foot (the
     * map error's, fewer by fusion, or what the feet have measured of that
     * platform). The map's share is --ground-fix's. */
    int kf = v->cfg.state_kalman > 0 && v->have_P;
    double err[2] = {0, 0}, vp = kf ? v->P[1][1] : v->sp * v->sp, kept = 0;
    double vg[2] = {0, 0};
    for (int f = 0; f < 2; f++) {
      if (!on[f]) continue;
      int i = plat[f];
      vg[f] = map_var(v);
      if (v->known[i] && v->known_var[i] < vg[f]) vg[f] = v->known_var[i];
      if (v->cfg.foot_fusion && v->ff_w[i] > 0) ff_top(v, i, &vg[f]);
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
    if (v->have_P) {
      for (int j = 0; j < 6; j++) {
        v->P[1][j] *= kept;
        if (j != 1) v->P[j][1] *= kept;
      }
      for (int j = 0; j < 3; j++) v->Pb[1][j] *= kept;
    }
    int rc = w->shift_base(w->impl, port, d);
    if (rc) return rc;
    w->feet(w->impl, port, pos, vel, load, stance, rest);
    w->base(w->impl, port, b);
  }
rates:
  if (v->cfg.leg_velocity && v->sv > 0) {
    /* A stance foot stands still: after the shift (dvx, dvz) its velocity
     * is v + (dvx, dvz). (The pitch rate from two stance feet was tried:
     * their slip, a few cm/s, makes it worse than the report.) */
    /* The most loaded stance foot only (a lightly loaded one slips), its
     * velocity fused with the report by the variances: the report's
     * (sv^2) against the kinematics', which is the foot's own slip
     * (LEG_SLIP) and the reported pitch rate's error carried by the leg
     * (r x dw: |rz| sv along x, |rx| sv along z). */
    if (!on[0] && !on[1]) return MCP_OK;
    memset(d, 0, sizeof d);
    int best = on[0] && (!on[1] || load[0] >= load[1]) ? 0 : 1;
    /* The estimate's variances: the report's, or the Kalman filter's. */
    int kf = v->cfg.state_kalman > 0 && v->have_P;
    double vx = kf ? v->P[3][3] : v->sv * v->sv;
    double vz = kf ? v->P[4][4] : v->sv * v->sv;
    double vw = kf ? v->P[5][5] : v->sv * v->sv;
    double rx = pos[best][0] - b[0], rz = pos[best][1] - b[1];
    double kx = LEG_SLIP * LEG_SLIP + rz * rz * vw, kz = LEG_SLIP * LEG_SLIP + rx * rx * vw;
    double sx = vx / (vx + kx), sz = vz / (vz + kz);
    d[3] = -vel[best][0] * sx;
    d[4] = -vel[best][1] * sz;
    if (kf) {
      for (int j = 0; j < 6; j++) {
        v->P[3][j] *= 1 - sx;
        v->P[j][3] *= 1 - sx;
        v->P[4][j] *= 1 - sz;
        v->P[j][4] *= 1 - sz;
      }
      for (int j = 0; j < 3; j++) {
        v->Pb[3][j] *= 1 - sx;
        v->Pb[4][j] *= 1 - sz;
      }
    }
    v->st.velocity_fixes++;
    int rc = w->shift_base(w->impl, port, d);
    if (rc) return rc;
  }
  return MCP_OK;
}

/* The report's variance of base coordinate k (the noise model's; a
 * coordinate assumed exact gets 0). */
static double report_var(const mcp_est *v, int k) {
  double s = k < 3 ? v->sp : v->sv;
  return s * s;
}

/* The model's own error over a cycle (Q): the fraction --state-kalman of
 * the report's, and never quite 0, so a coordinate reported exactly gets
 * the gain 1 (the report, as it is). */
static double model_var(const mcp_est *v, int k) {
  return v->cfg.state_kalman * v->cfg.state_kalman * report_var(v, k) + 1e-12;
}

/* S^-1 of the symmetric positive definite 6 x 6 S: Gauss-Jordan on [S | I]
 * with partial pivoting. Returns 0, or -1 when S is singular. */
static int invert6(double S[6][6], double Si[6][6]) {
  double A[6][12];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 12; j++) A[i][j] = j < 6 ? S[i][j] : (j - 6 == i);
  for (int c = 0; c < 6; c++) {
    int piv = c;
    for (int r = c + 1; r < 6; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (!(fabs(A[piv][c]) > 0)) return -1;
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
    for (int j = 0; j < 6; j++) Si[i][j] = A[i][6 + j];
  return 0;
}

/* --state-kalman-bias: the random walk of a bias state a cycle (the
 * fraction QB of the report's velocity variance), which is also its
 * spread at a run's start: a bias is taken to be of the size it may
 * drift by in a cycle, and is learnt slowly. (A first design started it
 * at --state-kalman's spread, 0.3 x 5 cm/s: the early cycles then took
 * the report's noise for a bias; docs/results/imperfect.md.) */
static double bias_walk_var(const mcp_est *v) {
  double q = v->cfg.state_kalman_bias * v->sv;
  return q * q + 1e-12;
}

/* The filter restarted from the report (P = R, no covariance with the
 * bias states; they keep what they learnt), and the grid bank's
 * predictions from the last estimate not weighed. */
static void restart_from_report(mcp_est *v) {
  memset(v->P, 0, sizeof v->P);
  for (int k = 0; k < 6; k++) v->P[k][k] = report_var(v, k);
  memset(v->Pb, 0, sizeof v->Pb);
  if (v->grid) mcp_mgrid_skip(v->grid);
}

/* --state-kalman-gate: whether the innovation y, under the inverse of its
 * covariance Si, is too far to be the report's noise (its squared
 * Mahalanobis distance above the gate). Then the prediction failed, not
 * the report, whose noise is known: the filter restarts from the report
 * (P = R), and the grid bank does not weigh that cycle; counted. */
static int gated(mcp_est *v, double Si[6][6], const double *y) {
  if (!(v->cfg.state_kalman_gate > 0)) return 0;
  double m2 = 0;
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 6; k++) m2 += y[i] * Si[i][k] * y[k];
  if (!(m2 > v->cfg.state_kalman_gate)) return 0;
  restart_from_report(v);
  v->st.kalman_gated++;
  return 1;
}

/* --state-kalman-bias: the update with the base augmented by three bias
 * states b (a disturbance observer): the model's prediction is off by a
 * persistent change a cycle of vx, vz and the pitch rate (a mass or a
 * spring that is not the model's pushes the same way every cycle), and
 * by half of it on x, z and the pitch over the cycle (a constant
 * acceleration). Prediction: base = model(last estimate) + G b, b = b;
 * the 9 x 9 covariance through [F G; 0 I] plus Q and the bias's random
 * walk; the report measures the base only. `bm` the report, `bp` the
 * model's prediction without the bias. */
static int kalman_bias(mcp_est *v, mcp_portable *port, const double *bm, const double *bp) {
  enum { N = 9 };
  mcp_world *w = v->model;
  double cy = mcp_world_domain(w)->cycle;
  double Fa[N][N], Pa[N][N], Pp[N][N], T[N][N], K[N][6], S[6][6], Si[6][6];
  memset(Fa, 0, sizeof Fa);
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < 6; k++) Fa[i][k] = v->F[i][k];
  for (int j = 0; j < 3; j++) {
    Fa[3 + j][6 + j] = 1.0;
    Fa[j][6 + j] = 0.5 * cy;
    Fa[6 + j][6 + j] = 1.0;
  }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++)
      Pa[i][j] = i < 6 && j < 6 ? v->P[i][j]
                 : i < 6        ? v->Pb[i][j - 6]
                 : j < 6        ? v->Pb[j][i - 6]
                                : v->Pbb[i - 6][j - 6];
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double a = 0;
      for (int k = 0; k < N; k++) a += Fa[i][k] * Pa[k][j];
      T[i][j] = a;
    }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double a = 0;
      for (int k = 0; k < N; k++) a += T[i][k] * Fa[j][k];
      Pp[i][j] = a + (i == j ? (i < 6 ? model_var(v, i) : bias_walk_var(v)) : 0);
    }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) S[i][j] = Pp[i][j] + (i == j ? report_var(v, i) : 0);
  if (invert6(S, Si)) return MCP_ERR_STATE;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += Pp[i][k] * Si[k][j];
      K[i][j] = a;
    }
  double sp[6], y[6], d[MCP_MAX_BASE];
  for (int i = 0; i < 6; i++) {
    sp[i] = bp[i];
    for (int j = 0; j < 3; j++) sp[i] += Fa[i][6 + j] * v->bias[j];
  }
  for (int i = 0; i < 6; i++) y[i] = bm[i] - sp[i];
  if (gated(v, Si, y)) return MCP_OK;
  for (int i = 0; i < 6; i++) {
    double a = sp[i];
    for (int k = 0; k < 6; k++) a += K[i][k] * y[k];
    d[i] = a - bm[i];
  }
  double nb[3];
  for (int j = 0; j < 3; j++) {
    double a = v->bias[j];
    for (int k = 0; k < 6; k++) a += K[6 + j][k] * y[k];
    nb[j] = a;
  }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double a = Pp[i][j];
      for (int k = 0; k < 6; k++) a -= K[i][k] * Pp[k][j];
      T[i][j] = a;
    }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) Pa[i][j] = 0.5 * (T[i][j] + T[j][i]);
  for (int j = 0; j < 3; j++)
    if (!isfinite(nb[j])) return MCP_ERR_STATE;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) v->P[i][j] = Pa[i][j];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 3; j++) v->Pb[i][j] = Pa[i][6 + j];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) v->Pbb[i][j] = Pa[6 + i][6 + j];
  memcpy(v->bias, nb, sizeof nb);
  v->st.kalman_updates++;
  return w->shift_base(w->impl, port, d);
}

/* --state-kalman: the reported base `port` replaced by the Kalman update
 * of the model's prediction (fpred, made last cycle with the Jacobian F)
 * with it: P- = F P F' + Q, K = P- (P- + R)^-1, estimate = prediction +
 * K (report - prediction), P = (I - K) P-. No prediction (the first
 * cycle, or the model predicted a fall): the report, P = R (the bias
 * states, --state-kalman-bias, keep what they learnt, uncorrelated with
 * the base; zero at a run's first cycle). */
static int kalman(mcp_est *v, mcp_portable *port) {
  double bm[MCP_MAX_BASE], bp[MCP_MAX_BASE], d[MCP_MAX_BASE];
  mcp_world *w = v->model;
  int nm = w->base(w->impl, port, bm);
  if (nm != 6) return MCP_ERR_STATE;
  mcp_portable pred;
  if (!v->have_P || !v->have_filter || mcp_world_export(w, v->fpred, &pred) != MCP_OK ||
      w->base(w->impl, &pred, bp) != 6) {
    restart_from_report(v);
    if (!v->have_P) {
      memset(v->bias, 0, sizeof v->bias);
      memset(v->Pbb, 0, sizeof v->Pbb);
      for (int j = 0; j < 3; j++) v->Pbb[j][j] = bias_walk_var(v);
    }
    v->have_P = 1;
    return MCP_OK;
  }
  if (v->cfg.state_kalman_bias > 0) return kalman_bias(v, port, bm, bp);
  double Pp[6][6], S[6][6], K[6][6], T[6][6], Si[6][6];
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
  /* K = Pp S^-1. */
  if (invert6(S, Si)) return MCP_ERR_STATE;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += Pp[i][k] * Si[k][j];
      K[i][j] = a;
    }
  double y[6];
  for (int i = 0; i < 6; i++) y[i] = bm[i] - bp[i];
  if (gated(v, Si, y)) return MCP_OK;
  int rc = v->grid ? mcp_mgrid_weigh(v->grid, w, bm, Si) : MCP_OK;
  if (rc) return rc;
  for (int i = 0; i < 6; i++) {
    double a = bp[i];
    for (int k = 0; k < 6; k++) a += K[i][k] * y[k];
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
  return w->shift_base(w->impl, port, d);
}

/* --state-kalman: the Jacobian of the one-cycle prediction from this
 * cycle's estimate, by differences: each base coordinate moved by one
 * report error's size (a secant across the error's spread, as the
 * contacts make the map far from linear), the model run a cycle. */
static void kalman_jacobian(mcp_est *v, int running) {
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

/* The cycle's felt feet: the robot's contact sensing, or without it the
 * feet its legs load (the model's reading of the report). */
static void set_felt(mcp_est *e, const mcp_portable *port, const int *felt) {
  if (felt) {
    e->felt[0] = felt[0] != 0;
    e->felt[1] = felt[1] != 0;
    return;
  }
  double pos[2][2], vel[2][2], load[2], rest[2];
  int stance[2] = {0, 0};
  mcp_world *w = e->model;
  if (!port || !w->feet || w->feet(w->impl, port, pos, vel, load, stance, rest) != 2)
    stance[0] = stance[1] = 0;
  e->felt[0] = stance[0];
  e->felt[1] = stance[1];
}

/* After the state is the planner's: the ground fix on it. */
static void after_state(mcp_est *e) {
  if (!e->cfg.ground_fix) return;
  const mcp_domain *dm = mcp_world_domain(e->model);
  mcp_obs so;
  dm->observe(dm->ctx, e->pstate, &so);
  if (fix_ground(e, e->felt, &so)) e->map_dirty = 1;
}

int mcp_est_report(mcp_est *e, mcp_portable *port, const int *felt) {
  int rc;
  e->st.cycles++;
  e->refused = 0;
  if (!felt && mcp_est_uses_felt(&e->cfg))
    set_felt(e, port, NULL);
  else if (felt)
    set_felt(e, NULL, felt);
  if (e->cfg.state_filter > 0 && !(e->cfg.state_kalman > 0) && e->have_filter) {
    /* A model-based estimator: the base pulled toward where the model
     * predicted it from last cycle's estimate, by the filter's weight. */
    mcp_portable pred;
    double bm[MCP_MAX_BASE], bp[MCP_MAX_BASE], d[MCP_MAX_BASE];
    mcp_world *w = e->model;
    int nm = w->base(w->impl, port, bm);
    rc = mcp_world_export(w, e->fpred, &pred);
    int np = rc ? -1 : w->base(w->impl, &pred, bp);
    if (nm > 0 && nm == np) {
      for (int k = 0; k < nm; k++)
        d[k] = !e->cfg.state_filter_axes || (e->cfg.state_filter_axes & (1u << k))
                   ? e->cfg.state_filter * (bp[k] - bm[k])
                   : 0;
      rc = w->shift_base(w->impl, port, d);
      if (rc) return rc;
    }
  }
  if (e->cfg.foot_fusion) fuse_feet(e, port);
  if (e->cfg.state_kalman > 0 && (rc = kalman(e, port))) return rc;
  if ((e->cfg.contact_base || e->cfg.leg_velocity) && (rc = constrain(e, port, e->felt)))
    return rc;
  rc = mcp_world_import(e->model, port, e->pstate);
  if (rc) {
    /* An estimate the model cannot hold (a foot estimated under its
     * ground beyond what it accepts): the robot plans from the last one
     * it could; counted. */
    e->st.import_refused++;
    e->refused = 1;
    return 1;
  }
  after_state(e);
  return 0;
}

int mcp_est_take(mcp_est *e, const void *state, const int *felt) {
  const mcp_domain *dm = mcp_world_domain(e->model);
  e->st.cycles++;
  e->refused = 0;
  memcpy(e->pstate, state, dm->state_size);
  if (felt) {
    set_felt(e, NULL, felt);
  } else if (mcp_est_uses_felt(&e->cfg)) {
    /* (of these, only the ground fix and the margins run on a state
     * taken as it is; the others read a report) */
    mcp_portable port;
    set_felt(e, mcp_world_export(e->model, state, &port) == MCP_OK ? &port : NULL, NULL);
  }
  after_state(e);
  return 0;
}

mtf_terrain *mcp_est_map_edit(mcp_est *e) { return &e->seen; }
void mcp_est_map_changed(mcp_est *e) { e->map_dirty = 1; }

double mcp_est_margin(const mcp_est *v) {
  double m = v->cfg.edge_margin;
  /* --margin-shrink: the mean of n maps is off by 1 / sqrt(n) of one. */
  if (m > 0 && v->cfg.margin_shrink && v->n_fused > 1) m /= sqrt((double)v->n_fused);
  return m;
}

int mcp_est_commit(mcp_est *v, int running) {
  const mcp_domain *dm = mcp_world_domain(v->model);
  char why[256];
  int rc;
  double m = mcp_est_margin(v);
  if (!v->refused && (v->map_dirty || m > 0)) {
    const mtf_terrain *plan = &v->seen;
    if (m > 0) {
      mcp_obs so;
      dm->observe(dm->ctx, v->pstate, &so);
      mcp_est_margin_map(&v->seen, m, &so, v->felt, &v->planned);
      plan = &v->planned;
    }
    rc = mcp_world_set_terrain(v->model, plan, why, sizeof why);
    if (rc) return rc;
    v->map_dirty = 0;
  }
  /* --model-id: the bank weighed on what the robot did, the planner's
   * model set to the estimate. */
  if (v->mid) {
    if ((rc = mcp_mid_cycle(v->mid, v->model, v->pstate, running))) return rc;
    v->mid_used = 1;
  }
  if (v->cfg.state_filter > 0 || v->cfg.state_kalman > 0) {
    /* The estimator's prediction of the next cycle's state: this cycle's
     * estimate under the action that runs (one cycle of the planner's
     * model, outside the planning budget, as a robot's estimator runs its
     * own). */
    memcpy(v->fpred, v->pstate, dm->state_size);
    mcp_features f;
    memset(&f, 0, sizeof f);
    v->have_filter =
        dm->advance(dm->ctx, v->fpred, running, dm->cycle, &f) == MCP_OK && !f.terminal;
    if (v->have_filter && v->cfg.state_kalman > 0) kalman_jacobian(v, running);
    /* --model-id-grid: every hypothesis's prediction, weighed next cycle. */
    if (v->grid) {
      if (!v->have_filter) {
        mcp_mgrid_skip(v->grid);
      } else if ((rc = mcp_mgrid_predict(v->grid, v->model, v->pstate, running))) {
        return rc;
      }
    }
  }
  return MCP_OK;
}

const void *mcp_est_state(const mcp_est *e) { return e->pstate; }
const mtf_terrain *mcp_est_seen(const mcp_est *e) { return &e->seen; }

int mcp_est_known(const mcp_est *e, int i, double *z) {
  if (i < 0 || i >= MTF_MAX_PLATFORMS || !e->known[i]) return 0;
  *z = e->known_z[i];
  return 1;
}

const double *mcp_est_id_estimate(const mcp_est *e) {
  return e->mid ? mcp_mid_estimate(e->mid) : e->grid ? mcp_mgrid_estimate(e->grid)
                                                     : NULL;
}
const double *mcp_est_id_draw(mcp_est *e) { return e->mid ? mcp_mid_draw(e->mid) : NULL; }
int mcp_est_id_params(const mcp_est *e) { return e->mid || e->grid ? e->n_params : 0; }

void mcp_est_stats_get(const mcp_est *e, mcp_est_stats *out) {
  *out = e->st;
  if (e->mid) mcp_mid_counts(e->mid, &out->id_sim_seconds, &out->id_updates, &out->id_resamples);
  if (e->grid) mcp_mgrid_counts(e->grid, &out->id_sim_seconds, &out->id_updates);
}
