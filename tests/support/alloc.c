/* The allocation counter: every allocator call of a test binary goes through
 * these wrappers (the link's --wrap flags), so a test can prove that a
 * planning cycle, an episode or a daemon cycle allocates nothing. */
#include "alloc.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

/* glibc declares these only under _GNU_SOURCE / newer POSIX levels. */
int posix_memalign(void **p, size_t align, size_t n);
char *strndup(const char *s, size_t n);

static atomic_size_t n_malloc, n_calloc, n_realloc, n_aligned, n_strdup, n_free;

#define COUNT(c) atomic_fetch_add_explicit(&(c), 1, memory_order_relaxed)

/* The allocator's `name` (__real_) and its counting stand-in (__wrap_,
 * which the link's --wrap flags call instead). */
#define WRAP(type, name, counter, params, args) \
  type __real_##name params;                    \
  type __wrap_##name params;                    \
  type __wrap_##name params {                   \
    COUNT(counter);                             \
    return __real_##name args;                  \
  }

WRAP(void *, malloc, n_malloc, (size_t n), (n))
WRAP(void *, calloc, n_calloc, (size_t n, size_t m), (n, m))
WRAP(void *, realloc, n_realloc, (void *p, size_t n), (p, n))
WRAP(void *, aligned_alloc, n_aligned, (size_t a, size_t n), (a, n))
WRAP(int, posix_memalign, n_aligned, (void **p, size_t a, size_t n), (p, a, n))
WRAP(char *, strdup, n_strdup, (const char *s), (s))
WRAP(char *, strndup, n_strdup, (const char *s, size_t n), (s, n))

void __real_free(void *p);
void __wrap_free(void *p);
void __wrap_free(void *p) {
  if (p) COUNT(n_free);
  __real_free(p);
}

#define LOAD(c) atomic_load_explicit(&(c), memory_order_relaxed)

test_alloc_counts test_alloc_get(void) {
  test_alloc_counts c = {LOAD(n_malloc), LOAD(n_calloc), LOAD(n_realloc),
                         LOAD(n_aligned), LOAD(n_strdup), LOAD(n_free)};
  return c;
}

size_t test_alloc_since(test_alloc_counts s) {
  test_alloc_counts c = test_alloc_get();
  return (c.mallocs - s.mallocs) + (c.callocs - s.callocs) +
         (c.reallocs - s.reallocs) + (c.aligned - s.aligned) +
         (c.strdups - s.strdups);
}
