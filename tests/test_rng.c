#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mcplan/rng.h"

/* The reference xoshiro256** sequence for splitmix64(0) seeding is fixed:
 * any change to the generator changes every terrain and every plan. */
static void test_same_seed_same_stream(void **st) {
  (void)st;
  mcp_rng a, b;
  mcp_rng_seed(&a, 42);
  mcp_rng_seed(&b, 42);
  for (int i = 0; i < 1000; i++) assert_int_equal(mcp_rng_next(&a), mcp_rng_next(&b));
  mcp_rng_seed(&b, 43);
  mcp_rng_seed(&a, 42);
  int same = 0;
  for (int i = 0; i < 100; i++) same += mcp_rng_next(&a) == mcp_rng_next(&b);
  assert_int_equal(same, 0);
}

static void test_known_values(void **st) {
  (void)st;
  mcp_rng r;
  mcp_rng_seed(&r, 0);
  /* splitmix64 from 0 gives 0xe220a8397b1dcdaf first: the seeding is the
   * published one, so the stream is portable. */
  assert_true(r.s[0] == 0xe220a8397b1dcdafULL);
}

static void test_uniform_and_below(void **st) {
  (void)st;
  mcp_rng r;
  mcp_rng_seed(&r, 7);
  double sum = 0;
  int hist[6] = {0};
  for (int i = 0; i < 60000; i++) {
    double u = mcp_rng_uniform(&r);
    assert_true(u >= 0.0 && u < 1.0);
    sum += u;
    uint32_t k = mcp_rng_below(&r, 6);
    assert_true(k < 6);
    hist[k]++;
  }
  assert_true(fabs(sum / 60000 - 0.5) < 0.01);
  for (int k = 0; k < 6; k++) assert_in_range(hist[k], 9500, 10500);
}

static void test_normal_moments(void **st) {
  (void)st;
  mcp_rng r;
  mcp_rng_seed(&r, 11);
  double s = 0, s2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; i++) {
    double x = mcp_rng_normal(&r);
    assert_true(isfinite(x));
    s += x;
    s2 += x * x;
  }
  assert_true(fabs(s / n) < 0.02);
  assert_true(fabs(s2 / n - 1.0) < 0.02);
}

static void test_derive_streams_differ(void **st) {
  (void)st;
  assert_true(mcp_rng_derive(1, 0) != mcp_rng_derive(1, 1));
  assert_true(mcp_rng_derive(1, 0) != mcp_rng_derive(2, 0));
  assert_true(mcp_rng_derive(5, 3) == mcp_rng_derive(5, 3));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_same_seed_same_stream),
      cmocka_unit_test(test_known_values),
      cmocka_unit_test(test_uniform_and_below),
      cmocka_unit_test(test_normal_moments),
      cmocka_unit_test(test_derive_streams_differ),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
