/* mcp_buf_alloc / mcp_buf_state (runtime.h): every state copy in the
 * estimator, the identification, held survival, the daemons and the
 * programs comes from here, so its promises are checked once: 64-byte
 * alignment, the size rounded up to whole lines (aligned_alloc's rule),
 * every byte zeroed (a state's padding never differs between runs), and a
 * size that cannot be rounded refused instead of wrapping to a small
 * buffer. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/runtime.h"

static void check_zeroed(const unsigned char *p, size_t n) {
  size_t nz = 0;
  for (size_t i = 0; i < n; i++) nz += p[i] != 0;
  assert_int_equal(nz, 0);
}

static void test_aligned_rounded_zeroed(void **st) {
  (void)st;
  const size_t sizes[] = {1, 63, 64, 65, 1000, 4097};
  for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
    unsigned char *p = mcp_buf_alloc(sizes[k]);
    assert_non_null(p);
    assert_int_equal((uintptr_t)p % 64, 0);
    /* the whole rounded size is usable and zeroed, past the asked bytes */
    size_t whole = (sizes[k] + 63) / 64 * 64;
    check_zeroed(p, whole);
    memset(p, 0xab, whole);
    free(p);
  }
  /* 0 bytes still gives one line, not NULL (a domain may have no state) */
  unsigned char *z = mcp_buf_alloc(0);
  assert_non_null(z);
  check_zeroed(z, 64);
  free(z);
}

static void test_too_large_refused(void **st) {
  (void)st;
  /* rounding SIZE_MAX - 10 up to 64 wraps; it must not become a tiny
   * buffer the caller then overruns */
  assert_null(mcp_buf_alloc(SIZE_MAX - 10));
}

static void test_state_of_a_domain(void **st) {
  (void)st;
  assert_null(mcp_buf_state(NULL));
  char why[256] = "";
  mcp_world_cfg cfg = {0};
  cfg.terrain = "gaps";
  cfg.terrain_seed = 3;
  mcp_world *w = mcp_world_open(&mcp_world_kind_biped2d, &cfg, why, sizeof why);
  assert_non_null(w);
  const mcp_domain *d = mcp_world_domain(w);
  unsigned char *s = mcp_buf_state(d);
  assert_non_null(s);
  assert_int_equal((uintptr_t)s % 64, 0);
  check_zeroed(s, d->state_size);
  /* big enough for a whole state: the start state is written into it */
  mcp_world_start(w, s);
  free(s);
  mcp_world_free(w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_aligned_rounded_zeroed),
      cmocka_unit_test(test_too_large_refused),
      cmocka_unit_test(test_state_of_a_domain),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
