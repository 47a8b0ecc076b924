/* Online identification of the world's physical parameters (--model-id).
 *
 * A robot's masses, springs and friction are never the model's, but what
 * it does tells them: the planner knows last cycle's state, the action
 * that ran and the state the robot reports now. A fixed bank of K
 * hypotheses (factors of the nominal parameters, drawn from the error
 * model U[1-F, 1+F]) is weighed every cycle by how well each predicts the
 * report: one cycle of the planner's own model under each hypothesis's
 * parameters, a Gaussian likelihood of the body's position, pitch, forward
 * speed and feet. When the weights degenerate (effective count below
 * K / 2) the bank is resampled (systematic) and the copies jittered, in
 * place: a particle filter over parameters in fixed memory. The planner's
 * model is then set to the weighted mean (or the most likely hypothesis).
 *
 * Cost: K cycles of simulation a cycle (K * 0.3 s), outside the planning
 * budget: the identification is the robot's estimator, which runs beside
 * its planner on its own core, as a state estimator does; the seconds are
 * counted and reported (mcp_view_stats.id_sim_seconds). Deterministic: its
 * draws come from its own seed. */
#include "runtime/model_id.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/rng.h"

struct mcp_mid {
  mcp_mid_cfg cfg;
  int np;                               /* parameters */
  double theta[MCP_MID_MAX][MCP_MAX_PARAMS];
  double logw[MCP_MID_MAX];
  double w[MCP_MID_MAX];                /* normalized weights */
  double tmp[MCP_MID_MAX][MCP_MAX_PARAMS];
  double est[MCP_MAX_PARAMS];
  void *prev, *scratch;                 /* last cycle's state; a prediction */
  int prev_action, have_prev;
  mcp_rng rng;
  double sim;
  int updates, resamples;
};

static double clampf(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

mcp_mid *mcp_mid_open(const mcp_world *model, const mcp_mid_cfg *cfg, char *why, size_t n) {
  int np = mcp_world_params(model);
  if (np <= 0) {
    snprintf(why, n, "--model-id: %s cannot set its model parameters in place",
             mcp_world_domain(model)->name);
    return NULL;
  }
  if (cfg->k < 1 || cfg->k > MCP_MID_MAX || !(cfg->spread > 0 && cfg->spread <= 0.9) ||
      !(cfg->sigma > 0) || !(cfg->jitter >= 0)) {
    snprintf(why, n, "--model-id %d: 1 to %d hypotheses, a spread in (0, 0.9], sigma > 0",
             cfg->k, MCP_MID_MAX);
    return NULL;
  }
  mcp_mid *m = calloc(1, sizeof *m);
  const mcp_domain *d = mcp_world_domain(model);
  size_t sz = (d->state_size + 63) / 64 * 64;
  if (m) {
    m->prev = aligned_alloc(64, sz);
    m->scratch = aligned_alloc(64, sz);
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

/* -0.5 times the squared, scaled prediction error of `p` against `o`. */
static double loglik(const mcp_mid_cfg *c, const mcp_obs *p, const mcp_obs *o) {
  double s = c->sigma, sv = c->sigma / 0.1;
  double e[] = {(p->x - o->x) / s, (p->z - o->z) / s, (p->pitch - o->pitch) / s,
                (p->vx - o->vx) / sv, (p->foot[0][0] - o->foot[0][0]) / s,
                (p->foot[0][2] - o->foot[0][2]) / s, (p->foot[1][0] - o->foot[1][0]) / s,
                (p->foot[1][2] - o->foot[1][2]) / s};
  double r2 = 0.0;
  for (size_t k = 0; k < sizeof e / sizeof e[0]; k++) r2 += e[k] * e[k];
  return -0.5 * r2;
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
      if (rc || (f.terminal != 0) != (fell != 0)) {
        /* It predicts a fall that did not happen (or none that did): as
         * unlikely as a prediction far off. */
        m->logw[k] += -1e3;
      } else {
        d->observe(d->ctx, m->scratch, &p);
        m->logw[k] += loglik(&m->cfg, &p, &o);
      }
      if (m->logw[k] > top) top = m->logw[k];
    }
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < K; k++) {
      m->logw[k] -= top; /* the best stays at 0: no underflow of them all */
      m->w[k] = exp(m->logw[k]);
      sum += m->w[k];
    }
    for (int k = 0; k < K; k++) {
      m->w[k] /= sum;
      sum2 += m->w[k] * m->w[k];
    }
    m->updates++;
    /* The estimate from the weighed bank, then a resampling if only a few
     * hypotheses still count (the estimate is unchanged by it on average). */
    int best = 0;
    for (int k = 1; k < K; k++)
      if (m->w[k] > m->w[best]) best = k;
    for (int j = 0; j < m->np; j++) {
      double e = 0.0;
      for (int k = 0; k < K; k++) e += m->w[k] * m->theta[k][j];
      m->est[j] = m->cfg.best ? m->theta[best][j] : e;
    }
    if (1.0 / sum2 < 0.5 * K) resample(m);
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
