/* The project's one pseudo-random generator: xoshiro256** (Blackman and
 * Vigna), seeded through splitmix64. State is explicit and lives in its
 * owner's workspace, so the same seed gives the same numbers on any
 * machine and no global is touched. Never use rand(). */
#ifndef MCPLAN_RNG_H
#define MCPLAN_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mcp_rng {
  uint64_t s[4];
} mcp_rng;

/* Seed from one 64-bit number (any value, zero included). */
void mcp_rng_seed(mcp_rng *r, uint64_t seed);

/* Next raw 64-bit output. */
uint64_t mcp_rng_next(mcp_rng *r);

/* Uniform double in [0, 1), 53 random bits. */
double mcp_rng_uniform(mcp_rng *r);

/* Uniform in [lo, hi). */
double mcp_rng_range(mcp_rng *r, double lo, double hi);

/* Uniform integer in [0, n), unbiased; n must be > 0. */
uint32_t mcp_rng_below(mcp_rng *r, uint32_t n);

/* Standard normal sample (Box-Muller; no cached spare, so the stream
 * depends only on the number of calls). */
double mcp_rng_normal(mcp_rng *r);

/* A seed derived from a base seed and a stream index, for independent
 * per-trial or per-purpose streams (terrain vs. noise vs. planner). */
uint64_t mcp_rng_derive(uint64_t seed, uint64_t stream);

#ifdef __cplusplus
}
#endif

#endif
