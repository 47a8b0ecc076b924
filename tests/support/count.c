/* The counting domain (count.h): each planner thread's context wraps the
 * inner domain's and sums the seconds its advance calls ran, so budget tests
 * read what was simulated rather than what the planner reports. */
#include "count.h"

#include <string.h>

static int c_advance(void *ctx, void *state, int action, double seconds,
                     mcp_features *acc) {
  count_ctx *c = ctx;
  double before = acc ? acc->time : 0.0;
  int rc = c->inner->advance(c->ctx, state, action, seconds, acc);
  if (rc == MCP_OK && acc) c->simulated += acc->time - before;
  c->advances++;
  return rc;
}

static int c_terminal(void *ctx, const void *state) {
  const count_ctx *c = ctx;
  return c->inner->terminal(c->ctx, state);
}

static void c_perturb(void *ctx, void *state, const double *dv) {
  const count_ctx *c = ctx;
  c->inner->perturb(c->ctx, state, dv);
}

static void c_observe(void *ctx, const void *state, mcp_obs *out) {
  const count_ctx *c = ctx;
  c->inner->observe(c->ctx, state, out);
}

static int c_validate(void *ctx, const void *state) {
  const count_ctx *c = ctx;
  return c->inner->validate(c->ctx, state);
}

static int c_action_params(void *ctx, int action, double *params, int max) {
  const count_ctx *c = ctx;
  return c->inner->action_params(c->ctx, action, params, max);
}

void count_domain_init(count_domain *cd, const mcp_domain *inner, int threads) {
  memset(cd, 0, sizeof *cd);
  if (threads < 1) threads = 1;
  if (threads > COUNT_MAX_THREADS) threads = COUNT_MAX_THREADS;
  cd->dom = *inner;
  for (int i = 0; i < threads; i++) {
    cd->c[i].inner = inner;
    /* Thread i's context, as the planner would pick it from `inner`. */
    cd->c[i].ctx = i == 0 || i > inner->n_worker_ctx ? inner->ctx
                                                     : inner->worker_ctx[i - 1];
    if (i > 0) cd->worker[i - 1] = &cd->c[i];
  }
  cd->dom.ctx = &cd->c[0];
  cd->dom.advance = c_advance;
  cd->dom.terminal = inner->terminal ? c_terminal : NULL;
  cd->dom.perturb = inner->perturb ? c_perturb : NULL;
  cd->dom.observe = inner->observe ? c_observe : NULL;
  cd->dom.validate = inner->validate ? c_validate : NULL;
  cd->dom.action_params = inner->action_params ? c_action_params : NULL;
  cd->dom.worker_ctx = threads > 1 ? cd->worker : NULL;
  cd->dom.n_worker_ctx = threads - 1;
  /* Every thread has its own counter, so none is shared. */
  cd->dom.ctx_shared = 0;
}

double count_domain_seconds(const count_domain *cd) {
  double s = 0.0;
  for (int i = 0; i < COUNT_MAX_THREADS; i++) s += cd->c[i].simulated;
  return s;
}

long count_domain_advances(const count_domain *cd) {
  long n = 0;
  for (int i = 0; i < COUNT_MAX_THREADS; i++) n += cd->c[i].advances;
  return n;
}

void count_domain_reset(count_domain *cd) {
  for (int i = 0; i < COUNT_MAX_THREADS; i++) {
    cd->c[i].simulated = 0.0;
    cd->c[i].advances = 0;
  }
}
