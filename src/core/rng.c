/* The project's generator (xoshiro256** seeded through splitmix64, rng.h):
 * explicit state in its owner's workspace, so equal seeds give equal plans
 * on any machine and no global is shared between planners or threads. */
#include "mcplan/rng.h"

#include <math.h>

#include "core/noalloc.h"

static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void mcp_rng_seed(mcp_rng *r, uint64_t seed) {
  uint64_t x = seed;
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
}

uint64_t mcp_rng_next(mcp_rng *r) {
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double mcp_rng_uniform(mcp_rng *r) {
  return (double)(mcp_rng_next(r) >> 11) * 0x1.0p-53;
}

double mcp_rng_range(mcp_rng *r, double lo, double hi) {
  return lo + (hi - lo) * mcp_rng_uniform(r);
}

uint32_t mcp_rng_below(mcp_rng *r, uint32_t n) {
  /* Lemire's multiply-and-reject: unbiased without a division per call. */
  uint64_t m = (uint64_t)(uint32_t)(mcp_rng_next(r) >> 32) * n;
  uint32_t low = (uint32_t)m;
  if (low < n) {
    uint32_t threshold = (uint32_t)(-n) % n;
    while (low < threshold) {
      m = (uint64_t)(uint32_t)(mcp_rng_next(r) >> 32) * n;
      low = (uint32_t)m;
    }
  }
  return (uint32_t)(m >> 32);
}

double mcp_rng_normal(mcp_rng *r) {
  /* 1 - u keeps the log argument in (0, 1]. */
  double u1 = 1.0 - mcp_rng_uniform(r);
  double u2 = mcp_rng_uniform(r);
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

uint64_t mcp_rng_derive(uint64_t seed, uint64_t stream) {
  uint64_t x = seed ^ (stream * 0xd1342543de82ef95ULL);
  splitmix64(&x);
  return splitmix64(&x);
}
