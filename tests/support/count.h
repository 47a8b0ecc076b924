/* A domain that counts, on the domain's side, the simulated seconds every
 * advance call ran (acc->time added), for budget tests: the planner's own
 * sim_seconds is its budget counter, clamped to the limit, so a planner
 * that let a rollout overrun would still report the limit. It wraps any
 * domain (a world's, a toy's) and gives each planner thread a context of
 * its own, so counting needs no lock and the inner domain's contexts are
 * used exactly as the planner would use them. */
#ifndef MCPLAN_TEST_COUNT_H
#define MCPLAN_TEST_COUNT_H

#include "mcplan/domain.h"

enum { COUNT_MAX_THREADS = 8 };

typedef struct count_ctx {
  const mcp_domain *inner;
  void *ctx;        /* the inner domain's context for this thread */
  double simulated; /* seconds advanced, acc->time as the domain added it */
  long advances;
} count_ctx;

typedef struct count_domain {
  mcp_domain dom; /* hand &dom to the planner */
  count_ctx c[COUNT_MAX_THREADS];
  void *worker[COUNT_MAX_THREADS - 1];
} count_domain;

/* Wrap `inner` (which must outlive the wrapper) for up to `threads`
 * planner threads. */
void count_domain_init(count_domain *cd, const mcp_domain *inner, int threads);
/* Seconds simulated on every thread since the last reset; and advance
 * calls. */
double count_domain_seconds(const count_domain *cd);
long count_domain_advances(const count_domain *cd);
void count_domain_reset(count_domain *cd);

#endif
