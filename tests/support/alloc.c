#include "alloc.h"

#include <stdlib.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);

static test_alloc_counts counts;

void *__wrap_malloc(size_t n) { counts.mallocs++; return __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t m) { counts.callocs++; return __real_calloc(n, m); }
void *__wrap_realloc(void *p, size_t n) { counts.reallocs++; return __real_realloc(p, n); }
void __wrap_free(void *p) { if (p) counts.frees++; __real_free(p); }

test_alloc_counts test_alloc_get(void) { return counts; }

size_t test_alloc_since(test_alloc_counts s) {
  return (counts.mallocs - s.mallocs) + (counts.callocs - s.callocs) +
         (counts.reallocs - s.reallocs);
}
