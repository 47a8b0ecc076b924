/* mcplan-dgen-train: the learned discrepancy generator's model, trained
 * offline from logged searches (an addition beyond the paper).
 *
 * It walks MCDS with the paper's uniform generator over training terrains
 * (seeds FIRST .. FIRST + N - 1, which no evaluation uses: mcplan-experiment
 * derives its terrain seeds by hashing), logging every discrepancy with its
 * features (mcp_dgen_features) at the moment it was picked, and labels it 1
 * when its rollout became the cycle's best plan (a strict improvement over
 * everything before it). A logistic regression (Newton's method, a small L2
 * penalty) is fitted to that and written as a model file for
 * `--dgen learned` (`make dgen-model` reruns it). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"

enum { MAX_PENDING = 4096 };

typedef struct sample {
  float x[MCP_DGEN_MAX_FEATURES];
  unsigned char y;
} sample;

typedef struct logger {
  int nf;
  sample *v;
  size_t n, cap;
  /* This cycle's picks: node, action, sample index. */
  int pend_node[MAX_PENDING], pend_act[MAX_PENDING];
  size_t pend_idx[MAX_PENDING];
  int n_pend, last_best;
  int oom;
  /* The in-process planner source this one wraps. */
  mcp_episode_planner inner;
  mcp_action_source src;
} logger;

/* The discrepancy that made `leaf`: the top of the run of its action. */
static void credit(logger *lg, const mcp_planner *p, int leaf) {
  if (leaf <= 0) return;
  int a = -1, parent = -1, i = leaf;
  mcp_dgen_node(p, i, &a, &parent, NULL, NULL);
  for (;;) {
    int pa = -1, pp = -1;
    if (parent <= 0 || mcp_dgen_node(p, parent, &pa, &pp, NULL, NULL) ||
        pa != a)
      break;
    i = parent;
    parent = pp;
  }
  for (int k = 0; k < lg->n_pend; k++)
    if (lg->pend_node[k] == parent && lg->pend_act[k] == a)
      lg->v[lg->pend_idx[k]].y = 1;
}

static void check_best(logger *lg, const mcp_planner *p) {
  int b = mcp_dgen_best(p);
  if (b != lg->last_best && b >= 0) credit(lg, p, b);
  lg->last_best = b;
}

static int log_pick(void *user, const mcp_planner *p, mcp_rng *rng,
                    int *node, int *action) {
  logger *lg = user;
  check_best(lg, p);
  int r = mcp_dgen_uniform.pick(mcp_dgen_uniform.user, p, rng, node, action);
  if (r != 0 || lg->oom || lg->n_pend == MAX_PENDING) return r;
  if (lg->n == lg->cap) {
    size_t cap = lg->cap ? 2 * lg->cap : 4096;
    sample *v = realloc(lg->v, cap * sizeof *v);
    if (!v) {
      lg->oom = 1;
      return r;
    }
    lg->v = v;
    lg->cap = cap;
  }
  double x[MCP_DGEN_MAX_FEATURES];
  if (mcp_dgen_features(p, *node, *action, x) != MCP_OK) return r;
  sample *s = &lg->v[lg->n];
  for (int k = 0; k < lg->nf; k++) s->x[k] = (float)x[k];
  s->y = 0;
  lg->pend_node[lg->n_pend] = *node;
  lg->pend_act[lg->n_pend] = *action;
  lg->pend_idx[lg->n_pend++] = lg->n++;
  return 0;
}

/* A cycle: new picks, the planner's plan, then the last batch's credit. */
static int log_ask(void *user, const mcp_episode *ep, const void *state,
                   int running) {
  logger *lg = user;
  lg->n_pend = 0;
  lg->last_best = -1;
  int rc = lg->src.ask(lg->src.user, ep, state, running);
  check_best(lg, lg->inner.p);
  return rc;
}

static int log_answer(void *user, const mcp_episode *ep, int *next,
                      mcp_cycle_stats *st, double *wall_ms) {
  logger *lg = user;
  return lg->src.answer(lg->src.user, ep, next, st, wall_ms);
}

/* Solve a x = b (n x n, row-major, overwritten) by Gaussian elimination
 * with partial pivoting; 0, or -1 when singular. */
static int solve(double *a, double *b, int n) {
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(a[r * n + c]) > fabs(a[piv * n + c])) piv = r;
    if (fabs(a[piv * n + c]) < 1e-12) return -1;
    if (piv != c) {
      for (int k = 0; k < n; k++) {
        double t = a[c * n + k];
        a[c * n + k] = a[piv * n + k];
        a[piv * n + k] = t;
      }
      double t = b[c];
      b[c] = b[piv];
      b[piv] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = a[r * n + c] / a[c * n + c];
      for (int k = c; k < n; k++) a[r * n + k] -= f * a[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; c--) {
    for (int k = c + 1; k < n; k++) b[c] -= a[c * n + k] * b[k];
    b[c] /= a[c * n + c];
  }
  return 0;
}

static double sigmoid(double z) { return 1.0 / (1.0 + exp(-z)); }

/* Newton's method on the L2-penalised log-likelihood (the bias is not
 * penalised). Returns the mean log loss, or -1 when it fails. */
static double fit(const logger *lg, double lambda, double *w) {
  int nf = lg->nf;
  double *h = malloc(sizeof *h * (size_t)(nf * nf)), g[MCP_DGEN_MAX_FEATURES];
  if (!h) return -1;
  for (int k = 0; k < nf; k++) w[k] = 0.0;
  double loss = 0.0;
  for (int it = 0; it < 30; it++) {
    memset(h, 0, sizeof *h * (size_t)(nf * nf));
    memset(g, 0, sizeof g);
    loss = 0.0;
    for (size_t i = 0; i < lg->n; i++) {
      const sample *s = &lg->v[i];
      double z = 0.0;
      for (int k = 0; k < nf; k++) z += w[k] * s->x[k];
      double q = sigmoid(z), r = s->y - q, wt = q * (1.0 - q);
      loss -= s->y ? log(q > 1e-300 ? q : 1e-300)
                   : log(1.0 - q > 1e-300 ? 1.0 - q : 1e-300);
      for (int k = 0; k < nf; k++) {
        g[k] += r * s->x[k];
        for (int j = 0; j <= k; j++) h[k * nf + j] += wt * s->x[k] * s->x[j];
      }
    }
    for (int k = 0; k < nf; k++)
      for (int j = 0; j < k; j++) h[j * nf + k] = h[k * nf + j];
    for (int k = 1; k < nf; k++) {
      h[k * nf + k] += lambda;
      g[k] -= lambda * w[k];
    }
    /* An indicator that never fires would leave the system singular. */
    for (int k = 0; k < nf; k++) h[k * nf + k] += 1e-9;
    if (solve(h, g, nf)) {
      free(h);
      return -1;
    }
    double step = 0.0;
    for (int k = 0; k < nf; k++) {
      w[k] += g[k];
      step = fmax(step, fabs(g[k]));
    }
    if (step < 1e-8) break;
  }
  free(h);
  return loss / (double)lg->n;
}

/* Area under the ROC curve of the model's scores (ties count half). */
static int cmp_pair(const void *a, const void *b) {
  const double *x = a, *y = b;
  return (x[0] > y[0]) - (x[0] < y[0]);
}

static double auc(const logger *lg, const double *w) {
  double *v = malloc(sizeof *v * 2 * lg->n);
  if (!v) return NAN;
  for (size_t i = 0; i < lg->n; i++) {
    double z = 0.0;
    for (int k = 0; k < lg->nf; k++) z += w[k] * lg->v[i].x[k];
    v[2 * i] = z;
    v[2 * i + 1] = lg->v[i].y;
  }
  qsort(v, lg->n, 2 * sizeof *v, cmp_pair);
  double pos = 0, neg = 0, rank_sum = 0;
  for (size_t i = 0; i < lg->n;) {
    size_t j = i;
    while (j < lg->n && v[2 * j] == v[2 * i]) j++;
    double mid = (double)(i + j + 1) / 2.0; /* ranks i+1 .. j */
    for (size_t k = i; k < j; k++)
      if (v[2 * k + 1] > 0.5) rank_sum += mid, pos++;
      else neg++;
    i = j;
  }
  free(v);
  if (pos == 0 || neg == 0) return NAN;
  return (rank_sum - pos * (pos + 1) / 2.0) / (pos * neg);
}

static int usage(FILE *f, int rc) {
  fputs(
      "usage: mcplan-dgen-train --out FILE [--first-seed N] [--terrains N]\n"
      "                         [--budget LIST] [--duration S] [--lambda L]\n"
      "Walks MCDS (uniform generator) on gap terrains FIRST .. FIRST+N-1\n"
      "(10001, 40) at each budget (3,10,30) for --duration s (30), logs\n"
      "which discrepancies improved the best plan, and writes a logistic\n"
      "regression model for --dgen learned (L2 penalty --lambda, 1).\n",
      f);
  return rc;
}

/* A flag's value refused: said, and the exit status for it. */
static int bad_value(const char *flag, const char *v, const char *range) {
  fprintf(stderr, "mcplan-dgen-train: bad value '%s' for %s%s\n", v, flag, range);
  return 2;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-dgen-train");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  const char *out = NULL;
  uint64_t first = 10001;
  long terrains = 40;
  double budgets[8] = {3, 10, 30}, duration = 30.0, lambda = 1.0;
  int n_budgets = 3;
  for (int i = 1; i < argc; i++) {
    const char *f = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(f, "--help") || !strcmp(f, "-h")) return usage(stdout, 0);
    if (!v) {
      fprintf(stderr, "mcplan-dgen-train: %s needs a value\n", f);
      return 2;
    }
    i++;
    if (!strcmp(f, "--out")) {
      out = v;
    } else if (!strcmp(f, "--first-seed")) {
      if (mcp_opts_u64(v, &first)) return bad_value(f, v, "");
    } else if (!strcmp(f, "--terrains")) {
      if (mcp_opts_int(v, 1, 100000, &terrains)) return bad_value(f, v, ": 1 to 100000");
    } else if (!strcmp(f, "--duration")) {
      if (mcp_opts_double(v, 0.3, 1e5, &duration)) return bad_value(f, v, "");
    } else if (!strcmp(f, "--lambda")) {
      if (mcp_opts_double(v, 0, 1e9, &lambda)) return bad_value(f, v, "");
    } else if (!strcmp(f, "--budget")) {
      char buf[256];
      snprintf(buf, sizeof buf, "%s", v);
      n_budgets = 0;
      for (char *s = strtok(buf, ","); s; s = strtok(NULL, ",")) {
        if (n_budgets == 8 || mcp_opts_double(s, 0.3, 1e4, &budgets[n_budgets])) {
          fprintf(stderr,
                  "mcplan-dgen-train: bad --budget list '%s' (at most 8 "
                  "values >= 0.3)\n",
                  v);
          return 2;
        }
        n_budgets++;
      }
      if (!n_budgets) {
        fprintf(stderr, "mcplan-dgen-train: empty --budget list\n");
        return 2;
      }
    } else {
      fprintf(stderr, "mcplan-dgen-train: unknown flag %s (see --help)\n", f);
      return 2;
    }
  }
  if (!out) {
    fprintf(stderr, "mcplan-dgen-train: --out FILE is required\n");
    return 2;
  }

  logger *lg = calloc(1, sizeof *lg);
  if (!lg) return 1;
  char err[512];
  long episodes = 0, walked = 0;
  for (long t = 0; t < terrains; t++)
    for (int b = 0; b < n_budgets; b++) {
      mcp_opts o;
      mcp_opts_default(&o);
      o.world.terrain = "gaps";
      o.world.terrain_seed = first + (uint64_t)t;
      o.seed = first + (uint64_t)t;
      o.episode.duration = duration;
      mcp_planner_cfg_default(&o.planner, MCP_PLANNER_MCDS);
      o.planner.budget = budgets[b];
      mcp_world *w = mcp_opts_world_open(&o, err, sizeof err);
      if (!w) {
        fprintf(stderr, "mcplan-dgen-train: %s\n", err);
        return 1;
      }
      const mcp_domain *dom = mcp_world_domain(w);
      lg->nf = mcp_dgen_feature_count(dom->n_actions);
      mcp_dgen dg = {"log", log_pick, lg};
      o.planner.dgen = &dg;
      size_t psize = mcp_planner_size(&o.planner, dom);
      void *pbuf = psize ? mcp_buf_alloc(psize) : NULL;
      void *state = malloc(dom->state_size);
      int perr = 0;
      mcp_planner *p = pbuf ? mcp_planner_init(&o.planner, dom, pbuf, psize, &perr) : NULL;
      if (!p || !state) {
        fprintf(stderr, "mcplan-dgen-train: planner: %s\n",
                mcp_strerror(perr ? perr : MCP_ERR_SIZE));
        return 1;
      }
      mcp_planner_reset(p);
      lg->src = mcp_episode_planner_source(&lg->inner, p);
      mcp_action_source src = {log_ask, log_answer, lg};
      mcp_episode ep;
      int rc = mcp_episode_begin(&ep, &o.episode, w, state, NULL, 0, NULL, NULL, NULL);
      while (rc == MCP_OK && !mcp_episode_done(&ep)) rc = mcp_episode_step(&ep, &src);
      mcp_episode_result res;
      mcp_episode_end(&ep, &res);
      if (rc != MCP_OK) {
        fprintf(stderr, "mcplan-dgen-train: episode: %s\n", mcp_strerror(rc));
        return 1;
      }
      episodes++;
      walked += res.success;
      mcp_planner_stop(p);
      free(pbuf);
      free(state);
      mcp_world_free(w);
      if (lg->oom) {
        fprintf(stderr, "mcplan-dgen-train: out of memory\n");
        return 1;
      }
    }
  size_t pos = 0;
  for (size_t i = 0; i < lg->n; i++) pos += lg->v[i].y;
  if (lg->n < 100 || pos == 0 || pos == lg->n) {
    fprintf(stderr, "mcplan-dgen-train: %zu samples, %zu improved: too few to fit\n",
            lg->n, pos);
    return 1;
  }
  double w[MCP_DGEN_MAX_FEATURES];
  double loss = fit(lg, lambda, w);
  if (loss < 0) {
    fprintf(stderr, "mcplan-dgen-train: the fit failed (singular system)\n");
    return 1;
  }
  double base = (double)pos / (double)lg->n;
  double loss0 = -(base * log(base) + (1 - base) * log(1 - base));
  double a = auc(lg, w);
  FILE *f = fopen(out, "w");
  if (!f) {
    perror(out);
    return 1;
  }
  fprintf(f,
          "# The learned discrepancy generator's model (--dgen learned), made by\n"
          "# mcplan-dgen-train (make dgen-model). Logistic regression: the\n"
          "# probability that a uniform discrepancy improves the cycle's best plan.\n");
  fprintf(f, "# data: biped2d gap terrains %llu..%llu (seed = terrain seed), budgets",
          (unsigned long long)first, (unsigned long long)(first + (uint64_t)terrains - 1));
  for (int b = 0; b < n_budgets; b++) fprintf(f, " %g", budgets[b]);
  fprintf(f,
          " s,\n# horizon 3 s, %g s episodes: %ld episodes (%ld walked), %zu "
          "discrepancies, %zu improved (%.1f %%)\n",
          duration, episodes, walked, lg->n, pos, 100.0 * base);
  fprintf(f,
          "# fit: L2 lambda %g; mean log loss %.4f (constant model %.4f), "
          "training AUC %.3f\n",
          lambda, loss, loss0, a);
  fprintf(f, "mcplan-dgen-model 1\nactions %d\n", lg->nf - MCP_DGEN_BASE_FEATURES);
  for (int k = 0; k < lg->nf; k++)
    fprintf(f, "w %s %.17g\n", mcp_dgen_feature_name(k, lg->nf - MCP_DGEN_BASE_FEATURES), w[k]);
  if (fclose(f)) {
    perror(out);
    return 1;
  }
  printf(
      "%s: %zu discrepancies, %zu improved (%.1f %%); log loss %.4f "
      "(constant %.4f), AUC %.3f\n",
      out, lg->n, pos, 100.0 * base, loss, loss0, a);
  free(lg->v);
  free(lg);
  return 0;
}
