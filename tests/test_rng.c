/* The generator's contract (rng.h): equal seeds give equal streams, the
 * reference values of xoshiro256**, ranges and moments of the derived draws,
 * and per-purpose streams that differ, since determinism everywhere else
 * rests on it. */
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

/* Pinned outputs. Obtained once from this code (a printf of each call in
 * order) and checked against an independent Python transcription of the
 * published splitmix64 and xoshiro256** (Blackman and Vigna): every value
 * below agrees with both. Any change to the generator, its seeding or the
 * conversions changes every terrain and every plan, and fails here. */
static void test_known_values(void **st) {
  (void)st;
  mcp_rng r;
  mcp_rng_seed(&r, 0);
  /* The seeding is the published splitmix64 (its first output from 0). */
  assert_true(r.s[0] == 0xe220a8397b1dcdafULL);
  assert_true(r.s[3] == 0xf88bb8a8724c81ecULL);
  static const uint64_t from0[4] = {0x99ec5f36cb75f2b4ULL, 0xbf6e1f784956452aULL,
                                    0x1a5f849d4933e6e0ULL, 0x6aa594f1262d2d2cULL};
  for (int i = 0; i < 4; i++) assert_true(mcp_rng_next(&r) == from0[i]);
  mcp_rng_seed(&r, 42);
  static const uint64_t from42[3] = {0x15780b2e0c2ec716ULL, 0x6104d9866d113a7eULL,
                                     0xae17533239e499a1ULL};
  for (int i = 0; i < 3; i++) assert_true(mcp_rng_next(&r) == from42[i]);
  /* uniform: the top 53 bits, exact (hex literals are the exact doubles). */
  mcp_rng_seed(&r, 7);
  static const double u7[3] = {0x1.66b1f5ee9df2ep-1, 0x1.1d70f6593d20ap-2,
                               0x1.ade3a6932a58fp-1};
  for (int i = 0; i < 3; i++) assert_true(mcp_rng_uniform(&r) == u7[i]);
  mcp_rng_seed(&r, 7);
  static const uint32_t b7[8] = {4, 1, 5, 5, 5, 5, 0, 0};
  for (int i = 0; i < 8; i++) assert_int_equal(mcp_rng_below(&r, 6), b7[i]);
  /* normal goes through libm's log and cos, which may round differently on
   * another C library: pinned to 1e-15, not to the bit. */
  mcp_rng_seed(&r, 11);
  static const double n11[3] = {0.60673510977836886, -0.70385049834329805,
                                -0.14716329073783724};
  for (int i = 0; i < 3; i++) assert_true(fabs(mcp_rng_normal(&r) - n11[i]) < 1e-15);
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

/* Derived seeds: pinned (obtained as above), and streams differ. */
static void test_derive_streams_differ(void **st) {
  (void)st;
  assert_true(mcp_rng_derive(5, 3) == 0x5a2598209d2c5389ULL);
  assert_true(mcp_rng_derive(1, 0) == 0xbeeb8da1658eec67ULL);
  assert_true(mcp_rng_derive(1, 1) == 0xfc180bc5de55d616ULL);
  assert_true(mcp_rng_derive(2, 0) == 0xbfc846100bfc1e42ULL);
  assert_true(mcp_rng_derive(1, 0) != mcp_rng_derive(1, 1));
  assert_true(mcp_rng_derive(1, 0) != mcp_rng_derive(2, 0));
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
