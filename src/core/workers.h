/* A fixed set of rollout threads that run numbered tasks.
 *
 * The caller's thread is worker 0 and takes tasks too; workers 1..T-1
 * sleep on a condition variable between runs (they never spin: on a
 * shared machine a spinning thread takes CPU from the one still working).
 * Tasks are handed out one at a time in number order to whichever thread
 * is free, so a run is as balanced as its tasks allow; the caller numbers
 * them longest first (src/core/search.c). A task is a callback with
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
  double run_cpu; /* thread CPU seconds in the current run's tasks */
} mcp_worker;

/* What the runs cost in thread CPU time (CLOCK_THREAD_CPUTIME_ID, read
 * once before and once after each thread's share of a run): `cpu` over
 * all threads, `span` the busiest thread's of each run, summed. On a
 * quiet machine span is the wall time the runs take; cpu / (threads *
 * span) is how well the runs kept the threads busy. Load does not inflate
 * either (a thread waiting for a core uses no CPU). */
typedef struct mcp_workers_acct {
  int runs;
  double cpu, span;
} mcp_workers_acct;

struct mcp_workers {
  int n_threads; /* the caller's included */
  int live;      /* threads started */
  mcp_worker worker[MCP_MAX_THREADS];
  pthread_mutex_t mu;
  pthread_cond_t go, idle;
  unsigned gen; /* run generation */
  int next, n_tasks, busy, quit;
  mcp_task_fn task;
  void *arg;
  mcp_workers_acct acct; /* since the last mcp_workers_acct_reset */
};

/* Set up `n_threads` workers (1 = the caller alone, no thread started);
 * ctx[i] is worker i's domain context. Returns MCP_OK or MCP_ERR_CONFIG
 * (nothing left running then). */
int mcp_workers_init(mcp_workers *w, int n_threads, void *const *ctx);
/* Stop and join the threads; the set then runs everything on the caller. */
void mcp_workers_stop(mcp_workers *w);
/* Run tasks 0..n-1 on the workers; returns when all are done. */
void mcp_workers_run(mcp_workers *w, int n, mcp_task_fn task, void *arg);
/* Zero the accounting. */
void mcp_workers_acct_reset(mcp_workers *w);
/* Thread CPU seconds of the calling thread (0 if the clock is missing). */
double mcp_workers_thread_cpu(void);

#endif
