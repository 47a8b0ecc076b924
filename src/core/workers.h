/* A fixed set of rollout threads that run numbered tasks.
 *
 * The caller's thread is worker 0 and takes tasks too; workers 1..T-1
 * sleep on a condition variable between runs. A task is a callback with
 * the worker's domain context: this module knows nothing of planners or
 * trees, so the search calls down into it and never the other way. Which
 * worker runs which task must not matter to the caller (src/core/search.c
 * makes every task depend only on its own inputs). */
#ifndef MCPLAN_CORE_WORKERS_H
#define MCPLAN_CORE_WORKERS_H

#include <pthread.h>

#include "mcplan/planner.h"

/* Run task `i` with worker context `ctx`. */
typedef void (*mcp_task_fn)(void *arg, int i, void *ctx);

typedef struct mcp_workers mcp_workers;

typedef struct mcp_worker {
  mcp_workers *set;
  void *ctx;
  pthread_t tid;
} mcp_worker;

struct mcp_workers {
  int n_threads;          /* the caller's included */
  int live;               /* threads started */
  mcp_worker worker[MCP_MAX_THREADS];
  pthread_mutex_t mu;
  pthread_cond_t go, idle;
  unsigned gen;           /* run generation */
  int next, n_tasks, busy, quit;
  mcp_task_fn task;
  void *arg;
};

/* Set up `n_threads` workers (1 = the caller alone, no thread started);
 * ctx[i] is worker i's domain context. Returns MCP_OK or MCP_ERR_CONFIG
 * (nothing left running then). */
int mcp_workers_init(mcp_workers *w, int n_threads, void *const *ctx);
/* Stop and join the threads; the set then runs everything on the caller. */
void mcp_workers_free(mcp_workers *w);
/* Run tasks 0..n-1 on the workers; returns when all are done. */
void mcp_workers_run(mcp_workers *w, int n, mcp_task_fn task, void *arg);

#endif
