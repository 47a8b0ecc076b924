/* Allocation counting for tests. Every test binary is linked with
 * -Wl,--wrap=malloc,... (TEST_LDFLAGS in the Makefile) so calls to the
 * allocator from the project's own objects (the library included) pass
 * through these counters: malloc, calloc, realloc, aligned_alloc,
 * posix_memalign, strdup and strndup (the last two allocate inside libc,
 * so they are wrapped themselves). Calls made inside shared libraries
 * (libc itself, MuJoCo, LCM) are not seen. The counters are atomic: the
 * planner's worker threads allocate (or must not) concurrently. */
#ifndef MCPLAN_TEST_ALLOC_H
#define MCPLAN_TEST_ALLOC_H

#include <stddef.h>

typedef struct test_alloc_counts {
  size_t mallocs, callocs, reallocs, aligned, strdups, frees;
} test_alloc_counts;

/* Counts since the start of the process. */
test_alloc_counts test_alloc_get(void);
/* Allocations (every call above but free) since `since`. */
size_t test_alloc_since(test_alloc_counts since);

#endif
