/* Online identification of the world's physical parameters (--model-id).
 *
 * A robot's masses, springs and friction are never the model's, but what
 * it does tells them: the planner knows last cycle's state, the action
 * that ran and the state the robot reports now. A fixed bank of K
 * hypotheses (factors of the nominal parameters, drawn from the error
 * model U[1-F, 1+F]; the first is the nominal model) each predicts the
 * report with one cycle of the planner's own model under its parameters,
 * compared on the body's position, pitch, forward speed and feet in units
 * of sigma. Then, by default, an ensemble Kalman update (ensemble Kalman
 * inversion, as used to fit model parameters from trajectories): every
 * hypothesis moves by the gain of the ensemble's covariances toward
 * parameters that predict the report, the spread is inflated a little so
 * it does not collapse, every factor stays in the error model's range; the
 * estimate is the ensemble's mean. Or (--model-id-pf) a particle filter:
 * each hypothesis weighted by its Gaussian likelihood, the bank resampled
 * (systematic) and the copies jittered when the effective count falls
 * below K / 2; the estimate is the weighted mean. Measured on the biped
 * (docs/results/imperfect.md) the Kalman update brings the one-cycle
 * prediction closer with 16 hypotheses in 9 parameters, where the
 * particles are too few to cover them. Either way the planner's model is
 * set to the estimate every cycle, in place.
 *
 * Cost: K cycles of simulation a cycle (K * 0.3 s), outside the planning
 * budget: the identification is the robot's estimator, which runs beside
 * its planner on its own core, as a state estimator does; the seconds are
 * counted and reported (mcp_est_stats.id_sim_seconds). Deterministic: its
 * draws come from its own seed. */
#include "runtime/model_id.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/portable.h"
#include "mcplan/rng.h"
#include "runtime/world_impl.h"

/* What a prediction is compared on (obs_of). */
#define MCP_MID_OBS 8

struct mcp_mid {
  mcp_mid_cfg cfg;
  int np; /* parameters */
  double theta[MCP_MID_MAX][MCP_MAX_PARAMS];
  double logw[MCP_MID_MAX];
  double w[MCP_MID_MAX]; /* normalized weights */
  double tmp[MCP_MID_MAX][MCP_MAX_PARAMS];
  double est[MCP_MAX_PARAMS];
  double y[MCP_MID_MAX][MCP_MID_OBS]; /* enkf: each member's prediction */
  unsigned char ok[MCP_MID_MAX];
  void *prev, *scratch; /* last cycle's state; a prediction */
  int prev_action, have_prev;
  mcp_rng rng;
  double sim;
  int updates, resamples;
};

static double clampf(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi
                                                                                   : v; }

mcp_mid *mcp_mid_open(const mcp_world *model, const mcp_mid_cfg *cfg, char *why, size_t n) {
  int np = mcp_world_params(model);
  if (np <= 0) {
    snprintf(why, n, "--model-id: %s cannot set its model parameters in place",
             mcp_world_domain(model)->name);
    return NULL;
  }
  if (cfg->k < 1 || cfg->k > MCP_MID_MAX || !(cfg->spread > 0 && cfg->spread <= 0.9) ||
      !(cfg->sigma > 0) || !(cfg->sigma_v > 0) || !(cfg->jitter >= 0)) {
    snprintf(why, n, "--model-id %d: 1 to %d hypotheses, a spread in (0, 0.9], sigma > 0",
             cfg->k, MCP_MID_MAX);
    return NULL;
  }
  mcp_mid *m = calloc(1, sizeof *m);
  const mcp_domain *d = mcp_world_domain(model);
  if (m) {
    m->prev = mcp_buf_state(d);
    m->scratch = mcp_buf_state(d);
  }
  if (!m || !m->prev || !m->scratch) {
    mcp_mid_free(m);
    snprintf(why, n, "out of memory");
    return NULL;
  }
  m->cfg = *cfg;
  m->np = np;
  mcp_rng_seed(&m->rng, cfg->seed);
  /* The first hypothesis is the nominal model; the rest are the error
   * model's draws. */
  for (int k = 0; k < cfg->k; k++)
    for (int j = 0; j < np; j++)
      m->theta[k][j] = k == 0 ? 1.0 : 1.0 + cfg->spread * (2.0 * mcp_rng_uniform(&m->rng) - 1.0);
  for (int k = 0; k < cfg->k; k++) m->w[k] = 1.0 / cfg->k;
  for (int j = 0; j < np; j++) m->est[j] = 1.0;
  return m;
}

void mcp_mid_free(mcp_mid *m) {
  if (!m) return;
  free(m->prev);
  free(m->scratch);
  free(m);
}

const double *mcp_mid_estimate(const mcp_mid *m) { return m->est; }

const double *mcp_mid_draw(mcp_mid *m) {
  double u = mcp_rng_uniform(&m->rng), c = 0.0;
  for (int k = 0; k < m->cfg.k; k++) {
    c += m->w[k];
    if (u < c) return m->theta[k];
  }
  return m->theta[m->cfg.k - 1];
}

void mcp_mid_counts(const mcp_mid *m, double *sim_seconds, int *updates, int *resamples) {
  *sim_seconds = m->sim;
  *updates = m->updates;
  *resamples = m->resamples;
}

/* What a prediction is compared on, each in units of its standard
 * deviation: the body's x, z, pitch and forward speed and the feet's x
 * and z (sigma; the speed's sigma_v). */
static void obs_of(const mcp_mid_cfg *c, const mcp_obs *o, double *y) {
  double s = c->sigma, sv = c->sigma_v;
  const double v[MCP_MID_OBS] = {o->x / s, o->z / s, o->pitch / s,
                                 o->vx / sv, o->foot[0][0] / s, o->foot[0][2] / s,
                                 o->foot[1][0] / s, o->foot[1][2] / s};
  memcpy(y, v, sizeof v);
}

/* -0.5 times the squared, scaled prediction error of `p` against `o`. */
static double loglik(const mcp_mid_cfg *c, const mcp_obs *p, const mcp_obs *o) {
  double a[MCP_MID_OBS], b[MCP_MID_OBS], r2 = 0.0;
  obs_of(c, p, a);
  obs_of(c, o, b);
  for (int k = 0; k < MCP_MID_OBS; k++) r2 += (a[k] - b[k]) * (a[k] - b[k]);
  return -0.5 * r2;
}

/* Solve A x = b in place for a symmetric positive definite n x n A
 * (Cholesky); 0, or -1 if A is not. */
static int spd_solve(int n, double A[MCP_MID_OBS][MCP_MID_OBS], double *b) {
  for (int j = 0; j < n; j++) {
    double d = A[j][j];
    for (int k = 0; k < j; k++) d -= A[j][k] * A[j][k];
    if (!(d > 0)) return -1;
    A[j][j] = sqrt(d);
    for (int i = j + 1; i < n; i++) {
      double s = A[i][j];
      for (int k = 0; k < j; k++) s -= A[i][k] * A[j][k];
      A[i][j] = s / A[j][j];
    }
  }
  for (int i = 0; i < n; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++) s -= A[i][k] * b[k];
    b[i] = s / A[i][i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = b[i];
    for (int k = i + 1; k < n; k++) s -= A[k][i] * b[k];
    b[i] = s / A[i][i];
  }
  return 0;
}

/* The ensemble Kalman update of the parameters (ensemble Kalman
 * inversion): each member moved by the gain C_ty (C_yy + I)^-1 times its
 * miss of the report (perturbed by N(0, 1) in each scaled coordinate: the
 * stochastic EnKF), where C_ty and C_yy are the members' covariances of
 * parameters with predictions and of predictions; then the spread about
 * the mean inflated by (1 + jitter) so it does not collapse, and every
 * factor kept in the error model's range. Members whose prediction failed
 * are left out and left as they are. */
static void enkf_update(mcp_mid *m, const double *yo) {
  int K = m->cfg.k, P = m->np, n = 0;
  double tm[MCP_MAX_PARAMS] = {0}, ym[MCP_MID_OBS] = {0};
  for (int k = 0; k < K; k++) {
    if (!m->ok[k]) continue;
    n++;
    for (int j = 0; j < P; j++) tm[j] += m->theta[k][j];
    for (int i = 0; i < MCP_MID_OBS; i++) ym[i] += m->y[k][i];
  }
  if (n < 3) return;
  for (int j = 0; j < P; j++) tm[j] /= n;
  for (int i = 0; i < MCP_MID_OBS; i++) ym[i] /= n;
  double cty[MCP_MAX_PARAMS][MCP_MID_OBS] = {{0}}, cyy[MCP_MID_OBS][MCP_MID_OBS] = {{0}};
  for (int k = 0; k < K; k++) {
    if (!m->ok[k]) continue;
    for (int i = 0; i < MCP_MID_OBS; i++) {
      double dy = m->y[k][i] - ym[i];
      for (int j = 0; j < P; j++) cty[j][i] += (m->theta[k][j] - tm[j]) * dy;
      for (int l = 0; l < MCP_MID_OBS; l++) cyy[i][l] += dy * (m->y[k][l] - ym[l]);
    }
  }
  for (int i = 0; i < MCP_MID_OBS; i++) {
    for (int j = 0; j < P; j++) cty[j][i] /= n - 1;
    for (int l = 0; l < MCP_MID_OBS; l++) cyy[i][l] /= n - 1;
    cyy[i][i] += 1.0;
  }
  for (int k = 0; k < K; k++) {
    if (!m->ok[k]) continue;
    double a[MCP_MID_OBS][MCP_MID_OBS], r[MCP_MID_OBS];
    memcpy(a, cyy, sizeof a);
    for (int i = 0; i < MCP_MID_OBS; i++)
      r[i] = yo[i] + mcp_rng_normal(&m->rng) - m->y[k][i];
    if (spd_solve(MCP_MID_OBS, a, r)) return;
    for (int j = 0; j < P; j++) {
      double d = 0.0;
      for (int i = 0; i < MCP_MID_OBS; i++) d += cty[j][i] * r[i];
      m->tmp[k][j] = m->theta[k][j] + d;
    }
  }
  for (int j = 0; j < P; j++) {
    double mean = 0.0;
    for (int k = 0; k < K; k++) mean += m->ok[k] ? m->tmp[k][j] : m->theta[k][j];
    mean /= K;
    for (int k = 0; k < K; k++) {
      double v = m->ok[k] ? m->tmp[k][j] : m->theta[k][j];
      v = mean + (1.0 + m->cfg.jitter) * (v - mean);
      m->theta[k][j] = clampf(v, 1.0 - m->cfg.spread, 1.0 + m->cfg.spread);
    }
  }
}

/* Systematic resampling, each copy jittered within the error model. */
static void resample(mcp_mid *m) {
  int K = m->cfg.k;
  double step = 1.0 / K, u = step * mcp_rng_uniform(&m->rng), c = m->w[0];
  for (int k = 0, i = 0; k < K; k++) {
    double t = u + k * step;
    while (t > c && i < K - 1) c += m->w[++i];
    for (int j = 0; j < m->np; j++) {
      double v = m->theta[i][j];
      if (m->cfg.jitter > 0) v *= 1.0 + m->cfg.jitter * mcp_rng_normal(&m->rng);
      m->tmp[k][j] = clampf(v, 1.0 - m->cfg.spread, 1.0 + m->cfg.spread);
    }
  }
  memcpy(m->theta, m->tmp, sizeof m->theta);
  for (int k = 0; k < K; k++) {
    m->logw[k] = 0.0;
    m->w[k] = step;
  }
  m->resamples++;
}

/* The particle filter's cycle: the weights from the log-likelihoods (the
 * best at 0, so they cannot all underflow), the estimate (their mean or
 * the most likely), then a resampling if only a few still count. */
static void pf_cycle(mcp_mid *m, double top) {
  int K = m->cfg.k, best = 0;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < K; k++) {
    m->logw[k] -= top;
    m->w[k] = exp(m->logw[k]);
    sum += m->w[k];
  }
  for (int k = 0; k < K; k++) {
    m->w[k] /= sum;
    sum2 += m->w[k] * m->w[k];
    if (m->w[k] > m->w[best]) best = k;
  }
  for (int j = 0; j < m->np; j++) {
    double e = 0.0;
    for (int k = 0; k < K; k++) e += m->w[k] * m->theta[k][j];
    m->est[j] = m->cfg.best ? m->theta[best][j] : e;
  }
  if (1.0 / sum2 < 0.5 * K) resample(m);
}

/* The ensemble Kalman cycle: the members moved toward the report, the
 * estimate their mean (--model-id-best: the member nearest the report
 * before the move); the weights stay equal. */
static void enkf_cycle(mcp_mid *m, const mcp_obs *o) {
  int K = m->cfg.k, best = 0;
  double yo[MCP_MID_OBS];
  obs_of(&m->cfg, o, yo);
  for (int k = 1; k < K; k++)
    if (m->logw[k] > m->logw[best]) best = k;
  double nearest[MCP_MAX_PARAMS];
  memcpy(nearest, m->theta[best], sizeof nearest);
  enkf_update(m, yo);
  for (int j = 0; j < m->np; j++) {
    double e = 0.0;
    for (int k = 0; k < K; k++) e += m->theta[k][j];
    m->est[j] = m->cfg.best ? nearest[j] : e / K;
  }
  for (int k = 0; k < K; k++) m->w[k] = 1.0 / K, m->logw[k] = 0.0;
}

int mcp_mid_cycle(mcp_mid *m, mcp_world *model, const void *now, int running) {
  const mcp_domain *d = mcp_world_domain(model);
  char why[256];
  int K = m->cfg.k, rc;
  if (m->have_prev) {
    mcp_obs o, p;
    d->observe(d->ctx, now, &o);
    int fell = d->terminal(d->ctx, now);
    double top = -INFINITY;
    for (int k = 0; k < K; k++) {
      if ((rc = mcp_world_set_params(model, m->theta[k], why, sizeof why))) return rc;
      memcpy(m->scratch, m->prev, d->state_size);
      mcp_features f;
      memset(&f, 0, sizeof f);
      rc = d->advance(d->ctx, m->scratch, m->prev_action, d->cycle, &f);
      m->sim += f.time;
      m->ok[k] = !rc && (f.terminal != 0) == (fell != 0);
      if (!m->ok[k]) {
        /* It predicts a fall that did not happen (or none that did): as
         * unlikely as a prediction far off. */
        m->logw[k] += -1e3;
      } else {
        d->observe(d->ctx, m->scratch, &p);
        m->logw[k] += loglik(&m->cfg, &p, &o);
        obs_of(&m->cfg, &p, m->y[k]);
      }
      if (m->logw[k] > top) top = m->logw[k];
    }
    m->updates++;
    if (m->cfg.pf)
      pf_cycle(m, top);
    else
      enkf_cycle(m, &o);
  }
  if ((rc = mcp_world_set_params(model, m->est, why, sizeof why))) return rc;
  memcpy(m->prev, now, d->state_size);
  m->prev_action = running;
  m->have_prev = 1;
  return MCP_OK;
}

int mcp_mid_perturb_truth(mcp_world *truth, double f, uint64_t seed, int only, double *factor,
                          int *np, char *why, size_t n) {
  for (int j = 0; j < MCP_MAX_PARAMS; j++) factor[j] = 1.0;
  *np = mcp_world_params(truth);
  if (*np <= 0) {
    if (only) {
      snprintf(why, n, "--model-error-only: %s cannot set its parameters one by one",
               mcp_world_domain(truth)->name);
      return MCP_ERR_CONFIG;
    }
    return mcp_world_perturb(truth, f, seed, why, n);
  }
  if (only < 0 || only > *np) {
    snprintf(why, n, "--model-error-only %d: a parameter 1 to %d", only, *np);
    return MCP_ERR_CONFIG;
  }
  int rc = mcp_world_model_factors(truth, f, seed, factor);
  if (rc) return rc;
  for (int j = 0; only && j < *np; j++)
    if (j != only - 1) factor[j] = 1.0;
  return mcp_world_set_params(truth, factor, why, n);
}

/* --model-id-grid: the grid bank (model_id.h). Why not the ensemble above
 * under a noisy report: its comparison's spread is a guess, the same for
 * every cycle, and its members share last cycle's estimate, whose error
 * they take for the parameters' (the estimate wandered a few per cent from
 * the nominal with no model error at all). Here a miss is weighed by the
 * state filter's own innovation covariance (the report's noise and the
 * estimate's propagated uncertainty together), on a grid over the few
 * parameters that cost the runs, with no update to go astray: only the
 * weights move. */
struct mcp_mgrid {
  int n, np, have;
  double th[MCP_MGRID_MAX][MCP_MAX_PARAMS];
  double ll[MCP_MGRID_MAX];
  double bp[MCP_MGRID_MAX][6];
  unsigned char ok[MCP_MGRID_MAX];
  double est[MCP_MAX_PARAMS];
  void *scratch;
  double sim;
  int updates;
};

mcp_mgrid *mcp_mgrid_open(const mcp_world *model, int g, unsigned params, double spread,
                          char *why, size_t n) {
  int np = mcp_world_params(model), dims[MCP_MAX_PARAMS], nd = 0;
  if (np <= 0 || !model->base) {
    snprintf(why, n, "--model-id-grid: %s cannot set its model parameters in place",
             mcp_world_domain(model)->name);
    return NULL;
  }
  if (!params) params = np >= 3 ? 1u | 4u : 1u;
  if (params >> np) {
    snprintf(why, n, "--model-id-params: %s has parameters 1 to %d",
             mcp_world_domain(model)->name, np);
    return NULL;
  }
  for (int j = 0; j < np; j++)
    if (params & (1u << j)) dims[nd++] = j;
  long total = 1;
  for (int d = 0; d < nd; d++) total *= g;
  if (g < 2 || g > 9 || total > MCP_MGRID_MAX || !(spread > 0 && spread <= 0.9)) {
    snprintf(why, n,
             "--model-id-grid %d: 2 to 9 values a parameter, at most %d hypotheses "
             "(%d parameters on the grid), a range in (0, 0.9]",
             g, MCP_MGRID_MAX, nd);
    return NULL;
  }
  mcp_mgrid *m = calloc(1, sizeof *m);
  const mcp_domain *d = mcp_world_domain(model);
  if (m) m->scratch = mcp_buf_state(d);
  if (!m || !m->scratch) {
    mcp_mgrid_free(m);
    snprintf(why, n, "out of memory");
    return NULL;
  }
  m->n = (int)total;
  m->np = np;
  for (int i = 0; i < m->n; i++) {
    for (int j = 0; j < MCP_MAX_PARAMS; j++) m->th[i][j] = 1.0;
    for (int k = 0, q = i; k < nd; k++, q /= g)
      m->th[i][dims[k]] = 1.0 - spread + 2.0 * spread * (q % g) / (g - 1);
  }
  mcp_mgrid_reset(m);
  return m;
}

void mcp_mgrid_free(mcp_mgrid *m) {
  if (!m) return;
  free(m->scratch);
  free(m);
}

void mcp_mgrid_reset(mcp_mgrid *m) {
  m->have = 0;
  for (int i = 0; i < m->n; i++) m->ll[i] = 0.0;
  for (int j = 0; j < MCP_MAX_PARAMS; j++) m->est[j] = 1.0;
}

int mcp_mgrid_predict(mcp_mgrid *m, mcp_world *model, const void *state, int running) {
  const mcp_domain *d = mcp_world_domain(model);
  char why[256];
  int rc;
  for (int i = 0; i < m->n; i++) {
    if ((rc = mcp_world_set_params(model, m->th[i], why, sizeof why))) return rc;
    memcpy(m->scratch, state, d->state_size);
    mcp_features f;
    memset(&f, 0, sizeof f);
    mcp_portable out;
    m->ok[i] = d->advance(d->ctx, m->scratch, running, d->cycle, &f) == MCP_OK && !f.terminal &&
               mcp_world_export(model, m->scratch, &out) == MCP_OK &&
               model->base(model->impl, &out, m->bp[i]) == 6;
    m->sim += f.time;
  }
  m->have = 1;
  return mcp_world_set_params(model, m->est, why, sizeof why);
}

void mcp_mgrid_skip(mcp_mgrid *m) { m->have = 0; }

int mcp_mgrid_weigh(mcp_mgrid *m, mcp_world *model, const double *bm, double si[6][6]) {
  if (!m->have) return MCP_OK;
  m->have = 0;
  double top = -INFINITY;
  for (int i = 0; i < m->n; i++) {
    double y[6], q = 0.0;
    for (int k = 0; k < 6; k++) y[k] = bm[k] - m->bp[i][k];
    for (int k = 0; k < 6; k++)
      for (int l = 0; l < 6; l++) q += y[k] * si[k][l] * y[l];
    /* A hypothesis that predicted a fall, or none, for a robot that
     * reports it stands is as unlikely as a far miss. */
    m->ll[i] += m->ok[i] && isfinite(q) ? -0.5 * q : -1e3;
    if (m->ll[i] > top) top = m->ll[i];
  }
  double sw = 0.0, est[MCP_MAX_PARAMS] = {0};
  for (int i = 0; i < m->n; i++) {
    /* The best at 0, so the weights cannot all underflow. */
    m->ll[i] -= top;
    double w = exp(m->ll[i]);
    sw += w;
    for (int j = 0; j < m->np; j++) est[j] += w * m->th[i][j];
  }
  for (int j = 0; j < m->np; j++) m->est[j] = est[j] / sw;
  m->updates++;
  char why[256];
  return mcp_world_set_params(model, m->est, why, sizeof why);
}

const double *mcp_mgrid_estimate(const mcp_mgrid *m) { return m->est; }
void mcp_mgrid_counts(const mcp_mgrid *m, double *sim_seconds, int *updates) {
  *sim_seconds = m->sim;
  *updates = m->updates;
}
