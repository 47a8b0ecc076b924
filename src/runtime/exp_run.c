/* The run of an experiment, from the parts: resolve the spec (exp_spec.c),
 * try every configuration (exp_trial.c), lock and check the results file
 * (exp_lock.c, exp_resume.c), run the missing units of this shard with the
 * workers (exp_pool.c), appending each row as it finishes, then sort the
 * file. Returns codes and reasons; what to print is the program's. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"

/* What the pool's workers and sink share (a worker has its own copy after
 * fork, so its trial runner is its own). */
typedef struct run_ctx {
  const mcp_exp_spec *spec;
  const mcp_exp_config *cfgs;
  long n_cfg;
  const long *pending;
  mcp_exp_trial trial;
  FILE *out;
  const mcp_exp_events *ev;
  long done, total, earlier;
} run_ctx;

static int work(void *user, long q, char *line, size_t n, char *why,
                size_t wn) {
  run_ctx *x = user;
  long u = x->pending[q];
  mcp_exp_row row;
  int rc = mcp_exp_trial_run(&x->trial, &x->cfgs[u % x->n_cfg], u / x->n_cfg,
                             &row, why, wn);
  if (rc) return rc;
  if (mcp_exp_row_format(&row, line, n) < 0) {
    snprintf(why, wn, "trial %ld: row too long", u / x->n_cfg);
    return MCP_ERR_SIZE;
  }
  return MCP_OK;
}

static int sink(void *user, const char *line, char *why, size_t wn) {
  run_ctx *x = user;
  if (fputs(line, x->out) < 0 || fflush(x->out)) {
    snprintf(why, wn, "cannot append to %s: %s", x->spec->out, strerror(errno));
    return MCP_ERR_IO;
  }
  x->done++;
  if (x->ev && x->ev->progress)
    x->ev->progress(x->ev->user, x->done, x->total, x->earlier, 0);
  return MCP_OK;
}

static void fini(void *user) {
  run_ctx *x = user;
  mcp_exp_trial_free(&x->trial);
}

/* A finished file is in key order whatever the workers' order was, so runs
 * compare line by line. */
static int sort_file(const char *path, mcp_exp_rows *rows, char *why,
                     size_t wn) {
  mcp_exp_rows_free(rows);
  long partial;
  char err[512];
  snprintf(err, sizeof err, "it changed during the run");
  if (mcp_exp_load(path, rows, &partial, err, sizeof err) || partial >= 0 ||
      mcp_exp_rows_sort(rows, NULL) ||
      mcp_exp_write_atomic(path, rows, err, sizeof err)) {
    snprintf(why, wn, "sorting %s: %s", path, err);
    return MCP_ERR_IO;
  }
  return MCP_OK;
}

int mcp_exp_run(const mcp_exp_spec *spec, const mcp_exp_events *ev,
                mcp_exp_rows *rows, char *why, size_t wn) {
  mcp_exp_names names;
  mcp_exp_spec resolved = *spec;
  const mcp_exp_spec *s = &resolved;
  mcp_exp_rows local = {0}, *done = rows ? rows : &local;
  memset(done, 0, sizeof *done);
  int rc = mcp_exp_spec_resolve(&resolved, &names, why, wn);
  if (rc) return rc;
  mcp_exp_config *cfgs;
  long n_cfg = mcp_exp_spec_configs(s, &cfgs, why, wn);
  if (n_cfg < 0) return (int)n_cfg;
  /* A world or planner that cannot be built is bad input: find out before
   * any file is touched, with trial 0's seeds. */
  run_ctx x;
  memset(&x, 0, sizeof x);
  mcp_exp_trial_init(&x.trial, s);
  for (long c = 0; c < n_cfg && !rc; c++)
    if (mcp_exp_trial_check(&x.trial, &cfgs[c], why, wn)) rc = MCP_ERR_CONFIG;
  mcp_exp_trial_free(&x.trial);
  if (rc) {
    free(cfgs);
    return rc;
  }
  int lock = -1, fresh = 0;
  rc = mcp_exp_lock_take(s->out, &lock, why, wn);
  if (!rc)
    rc = mcp_exp_resume_check(s, done, &fresh, ev ? ev->note : NULL,
                              ev ? ev->user : NULL, why, wn);
  long *pending = NULL, n_slice = 0, n_pending = 0;
  if (!rc) {
    n_pending = mcp_exp_spec_pending(s, cfgs, n_cfg, done, &pending, &n_slice);
    if (n_pending < 0) {
      snprintf(why, wn, "out of memory");
      rc = (int)n_pending;
    }
  }
  FILE *out = NULL;
  if (!rc) {
    out = fopen(s->out, "a");
    if (!out || (fresh && (fprintf(out, "%s\n", mcp_exp_header()) < 0 ||
                           fflush(out)))) {
      snprintf(why, wn, "cannot write %s: %s", s->out, strerror(errno));
      rc = MCP_ERR_ARG;
    }
  }
  if (!rc) {
    x.spec = s;
    x.cfgs = cfgs;
    x.n_cfg = n_cfg;
    x.pending = pending;
    x.out = out;
    x.ev = ev;
    x.total = n_pending;
    x.earlier = n_slice - n_pending;
    mcp_exp_trial_init(&x.trial, s);
    mcp_exp_pool_ops ops = {work, sink, fini, &x};
    rc = mcp_exp_pool_run(s->jobs, n_pending, &ops, why, wn);
    /* Past this point nothing is bad input any more: the run has begun. */
    if (rc == MCP_ERR_ARG || rc == MCP_ERR_CONFIG) rc = MCP_ERR_STATE;
    if (ev && ev->progress) ev->progress(ev->user, x.done, x.total, x.earlier, 1);
  }
  if (out && fclose(out) && !rc) {
    snprintf(why, wn, "cannot write %s: %s", s->out, strerror(errno));
    rc = MCP_ERR_IO;
  }
  if (!rc) rc = sort_file(s->out, done, why, wn);
  mcp_exp_lock_release(lock);
  free(pending);
  free(cfgs);
  mcp_exp_rows_free(&local);
  return rc;
}
