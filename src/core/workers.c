/* The rollout threads (see workers.h). Tasks are handed out in order under
 * one mutex; every worker checks in once per run, so none can miss one. */
#include "core/workers.h"

#include <pthread.h>
#include <string.h>
#include <time.h>

#include "core/noalloc.h"

double mcp_workers_thread_cpu(void) {
  struct timespec ts;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *worker_main(void *arg) {
  mcp_worker *me = arg;
  mcp_workers *w = me->set;
  unsigned seen = 0;
  pthread_mutex_lock(&w->mu);
  for (;;) {
    while (w->gen == seen && !w->quit) pthread_cond_wait(&w->go, &w->mu);
    if (w->quit) break;
    seen = w->gen;
    double c0 = mcp_workers_thread_cpu();
    while (w->next < w->n_tasks) {
      int i = w->next++;
      pthread_mutex_unlock(&w->mu);
      w->task(w->arg, i, me->ctx);
      pthread_mutex_lock(&w->mu);
    }
    me->run_cpu = mcp_workers_thread_cpu() - c0;
    if (--w->busy == 0) pthread_cond_signal(&w->idle);
  }
  pthread_mutex_unlock(&w->mu);
  return NULL;
}

int mcp_workers_init(mcp_workers *w, int n_threads, void *const *ctx) {
  memset(w, 0, sizeof *w);
  w->n_threads = n_threads < 1 ? 1 : n_threads;
  for (int i = 0; i < w->n_threads; i++) {
    w->worker[i].set = w;
    w->worker[i].ctx = ctx[i];
  }
  if (w->n_threads == 1) return MCP_OK;
  if (pthread_mutex_init(&w->mu, NULL) != 0) goto fail0;
  if (pthread_cond_init(&w->go, NULL) != 0) goto fail1;
  if (pthread_cond_init(&w->idle, NULL) != 0) goto fail2;
  for (int i = 1; i < w->n_threads; i++) {
    if (pthread_create(&w->worker[i].tid, NULL, worker_main, &w->worker[i]) != 0) {
      mcp_workers_stop(w);
      return MCP_ERR_CONFIG;
    }
    w->live++;
  }
  return MCP_OK;
fail2:
  pthread_cond_destroy(&w->go);
fail1:
  pthread_mutex_destroy(&w->mu);
fail0:
  w->n_threads = 1;
  return MCP_ERR_CONFIG;
}

void mcp_workers_stop(mcp_workers *w) {
  if (w->n_threads <= 1) return;
  pthread_mutex_lock(&w->mu);
  w->quit = 1;
  pthread_cond_broadcast(&w->go);
  pthread_mutex_unlock(&w->mu);
  for (int i = 1; i <= w->live; i++) pthread_join(w->worker[i].tid, NULL);
  w->live = 0;
  pthread_cond_destroy(&w->idle);
  pthread_cond_destroy(&w->go);
  pthread_mutex_destroy(&w->mu);
  w->n_threads = 1;
}

void mcp_workers_acct_reset(mcp_workers *w) {
  memset(&w->acct, 0, sizeof w->acct);
}

void mcp_workers_run(mcp_workers *w, int n, mcp_task_fn task, void *arg) {
  void *ctx0 = w->worker[0].ctx;
  double c0 = mcp_workers_thread_cpu();
  w->acct.runs++;
  if (w->live == 0 || n <= 1) {
    for (int i = 0; i < n; i++) task(arg, i, ctx0);
    double c = mcp_workers_thread_cpu() - c0;
    w->acct.cpu += c;
    w->acct.span += c;
    return;
  }
  pthread_mutex_lock(&w->mu);
  w->task = task;
  w->arg = arg;
  w->n_tasks = n;
  w->next = 0;
  w->busy = w->live;
  w->gen++;
  pthread_cond_broadcast(&w->go);
  while (w->next < w->n_tasks) {
    int i = w->next++;
    pthread_mutex_unlock(&w->mu);
    task(arg, i, ctx0);
    pthread_mutex_lock(&w->mu);
  }
  double span = mcp_workers_thread_cpu() - c0, sum = span;
  while (w->busy > 0) pthread_cond_wait(&w->idle, &w->mu);
  for (int i = 1; i <= w->live; i++) {
    sum += w->worker[i].run_cpu;
    if (w->worker[i].run_cpu > span) span = w->worker[i].run_cpu;
  }
  pthread_mutex_unlock(&w->mu);
  w->acct.cpu += sum;
  w->acct.span += span;
}
