/* Allocation counting for tests. Every test binary is linked with
 * -Wl,--wrap=malloc,... so calls to the allocator from the project's own
 * objects (the library included) pass through these counters. Calls made
 * inside shared libraries (libc itself, MuJoCo, LCM) are not seen. */
#ifndef MCPLAN_TEST_ALLOC_H
#define MCPLAN_TEST_ALLOC_H

#include <stddef.h>

typedef struct test_alloc_counts {
  size_t mallocs, callocs, reallocs, frees;
} test_alloc_counts;

/* Counts since the start of the process. */
test_alloc_counts test_alloc_get(void);
/* Allocations (malloc + calloc + realloc) since `since`. */
size_t test_alloc_since(test_alloc_counts since);

#endif
