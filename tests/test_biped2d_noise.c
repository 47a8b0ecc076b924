/* The stochastic world of the paper's Figure 3 (bottom row): velocity noise
 * on the biped's body before each cycle, the planner's model left
 * deterministic. MCDS at the paper's defaults must stay clearly successful
 * under noise, and the blind walker must shrug much more noise off on flat
 * ground (the noise threatens plans, not balance). The
 * seeds are those of `mcplan-run --terrain-seed S --seed S`, so
 * tools/noise-sweep.sh reproduces every number here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "support/toy.h"

/* One episode as mcplan-run would run it. */
static mcp_episode_result run(const char *planner, const char *terrain, uint64_t seed,
                              double noise) {
  mcp_opts o;
  mcp_opts_default(&o);
  o.world.terrain = terrain;
  o.world.terrain_seed = seed;
  o.seed = seed;
  o.episode.noise = noise;
  o.planner.kind = planner[0] == 'm' ? MCP_PLANNER_MCDS : MCP_PLANNER_BLIND;
  char why[256];
  mcp_world *w = mcp_world_create(&o.world, why, sizeof why);
  if (!w) fail_msg("world: %s", why);
  const mcp_domain *d = mcp_world_domain(w);
  assert_int_equal(mcp_opts_resolve(&o, d, why, sizeof why), 0);
  size_t n = mcp_planner_size(&o.planner, d);
  void *buf = aligned_alloc(64, (n + 63) / 64 * 64);
  void *state = toy_state_alloc(d);
  mcp_planner *p = mcp_planner_init(&o.planner, d, buf, n, NULL);
  assert_non_null(p);
  mcp_episode_result res;
  assert_int_equal(mcp_episode_run(&o.episode, w, p, state, NULL, NULL, NULL, &res), 0);
  free(buf);
  free(state);
  mcp_world_free(w);
  return res;
}

/* MCDS on gap seeds 1-6 at sigma 0.01 m/s. Measured 5 of 6 (seeds 1-20:
 * 17 of 20); before the grip, long-step and jump changes of this branch
 * the same seeds gave 3 of 6. At least 4 must succeed. */
static void test_mcds_mostly_succeeds_under_noise(void **st) {
  (void)st;
  int ok = 0;
  for (uint64_t s = 1; s <= 6; s++) {
    mcp_episode_result r = run("mcds", "gaps", s, 0.01);
    print_message("seed %d: %s at %.2f s\n", (int)s, r.success ? "walked" : "fell",
                  r.duration);
    ok += r.success;
  }
  print_message("MCDS at sigma 0.01: %d of 6 gap terrains walked for 30 s\n", ok);
  assert_true(ok >= 4);
}

/* The blind walk on flat ground at ten times that noise walks 30 s on
 * every one of 3 seeds: the noise is no push that throws the robot over. */
static void test_blind_flat_survives_noise(void **st) {
  (void)st;
  for (uint64_t s = 1; s <= 3; s++) assert_true(run("blind", "flat", s, 0.1).success);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mcds_mostly_succeeds_under_noise),
      cmocka_unit_test(test_blind_flat_survives_noise),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
