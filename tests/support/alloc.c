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

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void *__real_aligned_alloc(size_t a, size_t n);
int __real_posix_memalign(void **p, size_t a, size_t n);
char *__real_strdup(const char *s);
char *__real_strndup(const char *s, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);
void *__wrap_aligned_alloc(size_t a, size_t n);
int __wrap_posix_memalign(void **p, size_t a, size_t n);
char *__wrap_strdup(const char *s);
char *__wrap_strndup(const char *s, size_t n);
void __wrap_free(void *p);

static atomic_size_t n_malloc, n_calloc, n_realloc, n_aligned, n_strdup, n_free;

#define COUNT(c) atomic_fetch_add_explicit(&(c), 1, memory_order_relaxed)

void *__wrap_malloc(size_t n) { COUNT(n_malloc); return __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t m) { COUNT(n_calloc); return __real_calloc(n, m); }
void *__wrap_realloc(void *p, size_t n) { COUNT(n_realloc); return __real_realloc(p, n); }
void *__wrap_aligned_alloc(size_t a, size_t n) {
  COUNT(n_aligned);
  return __real_aligned_alloc(a, n);
}
int __wrap_posix_memalign(void **p, size_t a, size_t n) {
  COUNT(n_aligned);
  return __real_posix_memalign(p, a, n);
}
char *__wrap_strdup(const char *s) { COUNT(n_strdup); return __real_strdup(s); }
char *__wrap_strndup(const char *s, size_t n) {
  COUNT(n_strdup);
  return __real_strndup(s, n);
}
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
