/* The monotonic wall clock, for deadlines and per-cycle wall times. */
#include <time.h>

#include "mcplan/runtime.h"

double mcp_clock_monotonic_now(void *unused) {
  (void)unused;
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

mcp_clock mcp_clock_monotonic(void) {
  mcp_clock c = {mcp_clock_monotonic_now, NULL};
  return c;
}
