/* The planner's rollout threads. The caller's thread is worker 0 and
 * takes jobs too; workers 1..T-1 sleep on a condition variable between
 * batches. Which worker runs which job does not matter: a job's result
 * depends only on its start state and actions (every context simulates
 * bit-identically), so jobs are simply handed out in order. */
#include <pthread.h>

#include "core/work.h"

#include "core/noalloc.h"

static void *worker_main(void *arg) {
  mcp_worker *w = arg;
  mcp_planner *p = w->p;
  unsigned seen = 0;
  pthread_mutex_lock(&p->mu);
  for (;;) {
    while (p->gen == seen && !p->quit) pthread_cond_wait(&p->go, &p->mu);
    if (p->quit) break;
    seen = p->gen;
    while (p->next_job < p->n_jobs) {
      int i = p->next_job++;
      pthread_mutex_unlock(&p->mu);
      mcp_job_run(p, &p->job[i], w->ctx);
      pthread_mutex_lock(&p->mu);
    }
    /* Every worker checks in once per batch, so none can miss one. */
    if (--p->busy == 0) pthread_cond_signal(&p->idle);
  }
  pthread_mutex_unlock(&p->mu);
  return NULL;
}

int mcp_workers_start(mcp_planner *p) {
  p->threads_live = 0;
  if (p->n_threads <= 1) return MCP_OK;
  if (pthread_mutex_init(&p->mu, NULL) != 0) return MCP_ERR_CONFIG;
  if (pthread_cond_init(&p->go, NULL) != 0) {
    pthread_mutex_destroy(&p->mu);
    return MCP_ERR_CONFIG;
  }
  if (pthread_cond_init(&p->idle, NULL) != 0) {
    pthread_cond_destroy(&p->go);
    pthread_mutex_destroy(&p->mu);
    return MCP_ERR_CONFIG;
  }
  p->gen = 0;
  p->quit = 0;
  p->busy = 0;
  p->next_job = p->n_jobs = 0;
  for (int i = 1; i < p->n_threads; i++) {
    if (pthread_create(&p->worker[i].tid, NULL, worker_main, &p->worker[i]) != 0) {
      mcp_workers_stop(p);
      return MCP_ERR_CONFIG;
    }
    p->threads_live++;
  }
  return MCP_OK;
}

void mcp_workers_stop(mcp_planner *p) {
  if (p->n_threads <= 1) return;
  pthread_mutex_lock(&p->mu);
  p->quit = 1;
  pthread_cond_broadcast(&p->go);
  pthread_mutex_unlock(&p->mu);
  for (int i = 1; i <= p->threads_live; i++) pthread_join(p->worker[i].tid, NULL);
  p->threads_live = 0;
  pthread_cond_destroy(&p->idle);
  pthread_cond_destroy(&p->go);
  pthread_mutex_destroy(&p->mu);
  p->n_threads = 1;
}

void mcp_workers_run(mcp_planner *p) {
  void *ctx0 = p->worker[0].ctx;
  if (p->threads_live == 0 || p->n_jobs <= 1) {
    for (int i = 0; i < p->n_jobs; i++) mcp_job_run(p, &p->job[i], ctx0);
    return;
  }
  pthread_mutex_lock(&p->mu);
  p->next_job = 0;
  p->busy = p->threads_live;
  p->gen++;
  pthread_cond_broadcast(&p->go);
  while (p->next_job < p->n_jobs) {
    int i = p->next_job++;
    pthread_mutex_unlock(&p->mu);
    mcp_job_run(p, &p->job[i], ctx0);
    pthread_mutex_lock(&p->mu);
  }
  while (p->busy > 0) pthread_cond_wait(&p->idle, &p->mu);
  pthread_mutex_unlock(&p->mu);
}
