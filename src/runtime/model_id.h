/* Online identification of the world's physical parameters (model_id.c):
 * banks of parameter hypotheses, weighed each cycle by how well each
 * predicts the state the robot reports from last cycle's under the action
 * that ran; mcp_mid_ for an exact report (an ensemble moved toward it),
 * mcp_mgrid_ for a noisy one (a fixed grid weighed by the state filter's
 * innovations). Private to the runtime (the estimator, estimate.c). */
#ifndef MCPLAN_RUNTIME_MODEL_ID_H
#define MCPLAN_RUNTIME_MODEL_ID_H

#include <stdint.h>

#include "mcplan/runtime.h"

/* Most hypotheses (--model-id K). */
#define MCP_MID_MAX 64

typedef struct mcp_mid_cfg {
  int k;          /* hypotheses, 1 to MCP_MID_MAX */
  double spread;  /* F: hypotheses drawn from U[1-F, 1+F] per factor and
                      kept inside it */
  double sigma;   /* m (rad for pitch): a position's prediction error */
  double sigma_v; /* m/s: the forward speed's */
  double jitter;  /* fraction: the ensemble's spread inflated by
                      (1 + jitter) a cycle; pf: resampled hypotheses'
                      factors times (1 + N(0, jitter)) */
  int best;       /* the estimate is the most likely hypothesis, not the mean */
  int pf;         /* the particle filter's weights and resampling instead
                      of the ensemble Kalman update (see model_id.c) */
  uint64_t seed;
} mcp_mid_cfg;

typedef struct mcp_mid mcp_mid;

/* A bank for the planner's world `model` (which must set its parameters
 * in place: mcp_world_params > 0). Allocates, once; NULL with a reason. */
mcp_mid *mcp_mid_open(const mcp_world *model, const mcp_mid_cfg *cfg, char *why, size_t n);
void mcp_mid_free(mcp_mid *m);
/* One cycle: `now` is the planner's state of this cycle (the robot's
 * report), `running` the action that runs from it. Weighs the hypotheses
 * on last cycle's state and action (one cycle of `model` each, under its
 * parameters set in turn), resamples when they degenerate, and leaves
 * `model` on the estimate. Allocates nothing. MCP_OK or MCP_ERR_*. */
int mcp_mid_cycle(mcp_mid *m, mcp_world *model, const void *now, int running);
/* The estimate (mcp_world_params factors), and a hypothesis drawn by
 * weight (for sampled worlds). */
const double *mcp_mid_estimate(const mcp_mid *m);
const double *mcp_mid_draw(mcp_mid *m);
/* Simulated seconds run, updates, resamplings. */
void mcp_mid_counts(const mcp_mid *m, double *sim_seconds, int *updates, int *resamples);

/* Identification from a noisy report (--model-id-grid, estimate.c's
 * state filter calls it): a fixed grid of hypotheses over d parameters,
 * G values each spanning U[1-F, 1+F] (G^d <= MCP_MGRID_MAX), the others
 * nominal. Each cycle every hypothesis predicts the base one cycle ahead
 * from the filter's estimate (mcp_mgrid_predict), and next cycle it is
 * weighed by the Gaussian likelihood of the report under the filter's
 * innovation covariance (mcp_mgrid_weigh), accumulated over the run; the
 * estimate is the posterior mean. Multiple-model adaptive estimation. */
#define MCP_MGRID_MAX 128

typedef struct mcp_mgrid mcp_mgrid;

/* `g` values a parameter (2 to 9), `params` bit k: parameter k + 1 on the
 * grid (0: body mass and leg length stiffness, parameters 1 and 3),
 * `spread` F. Allocates, once; NULL with a reason. */
mcp_mgrid *mcp_mgrid_open(const mcp_world *model, int g, unsigned params, double spread,
                          char *why, size_t n);
void mcp_mgrid_free(mcp_mgrid *m);
/* A new run: equal weights, the nominal estimate. */
void mcp_mgrid_reset(mcp_mgrid *m);
/* Each hypothesis's prediction of the base a cycle after `state` under
 * `running` (its parameters set on `model` in turn; left on the
 * estimate). MCP_OK or MCP_ERR_*. */
int mcp_mgrid_predict(mcp_mgrid *m, mcp_world *model, const void *state, int running);
/* The report's base `bm` (6) against the predictions, with the inverse
 * innovation covariance `si`; the posterior mean set on `model`. Without
 * predictions from last cycle nothing is weighed. */
int mcp_mgrid_weigh(mcp_mgrid *m, mcp_world *model, const double *bm, double si[6][6]);
/* Last cycle's predictions are not to be weighed (the filter restarted). */
void mcp_mgrid_skip(mcp_mgrid *m);
const double *mcp_mgrid_estimate(const mcp_mgrid *m);
void mcp_mgrid_counts(const mcp_mgrid *m, double *sim_seconds, int *updates);

#endif

/* The world's model error as the view applies it: mcp_world_perturb's
 * factors (the same draws), with only parameter `only` (1..n) off when
 * only > 0 (a diagnosis), set on `truth` and written to factor[] (all 1
 * past what the kind has). A kind that cannot set its parameters in place
 * (Cassie) is perturbed as before; *np is then 0 and only must be 0. */
int mcp_mid_perturb_truth(mcp_world *truth, double f, uint64_t seed, int only, double *factor,
                          int *np, char *why, size_t n);
