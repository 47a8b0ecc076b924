#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mcplan/report.h"
#include "mcplan/runtime.h"

double mcp_clock_monotonic_now(void *unused) {
  (void)unused;
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

mcp_clock mcp_clock_monotonic(void) {
  mcp_clock c = {mcp_clock_monotonic_now, NULL};
  return c;
}

void mcp_episode_cfg_default(mcp_episode_cfg *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->duration = 30.0;
  cfg->first_action = -1;
}

int mcp_episode_run(const mcp_episode_cfg *cfg, mcp_world *world,
                    mcp_planner *p, void *state, mcp_cycle_cb on_cycle,
                    mcp_sample_cb on_sample, void *user,
                    mcp_episode_result *res) {
  const mcp_domain *d = mcp_world_domain(world);
  memset(res, 0, sizeof *res);
  res->fell_at = -1.0;
  if (!cfg || !p || !state || !(cfg->duration > 0) || !(cfg->noise >= 0))
    return MCP_ERR_ARG;
  int action = cfg->first_action >= 0 ? cfg->first_action : d->default_action;
  if (action >= d->n_actions) return MCP_ERR_ACTION;

  mcp_planner_reset(p);
  mcp_world_start(world, state);
  mcp_rng noise;
  mcp_rng_seed(&noise, cfg->noise_seed);
  mcp_clock clock = mcp_clock_monotonic();
  /* Wall times kept for the p99; static, so a long episode does not put a
   * large array on the stack (episodes are not run concurrently in one
   * process). */
  static double wall_ms[MCP_EPISODE_MAX_TIMED];
  mcp_episode_tally tally;
  mcp_episode_tally_init(&tally, wall_ms);

  int cycles = mcp_episode_cycles(cfg->duration, d->cycle);
  mcp_features acc = {0};
  for (int c = 0; c < cycles; c++) {
    mcp_obs obs;
    d->observe(d->ctx, state, &obs);
    int next = action;
    mcp_cycle_stats st;
    double t0 = mcp_clock_monotonic_now(NULL);
    int rc = mcp_planner_plan(p, state, action, &clock, &next, &st);
    double ms = 1e3 * (mcp_clock_monotonic_now(NULL) - t0);
    if (rc) return rc;
    mcp_episode_tally_add(&tally, res, &st, ms);
    if (on_cycle) on_cycle(user, c, &obs, action, &st);

    rc = mcp_world_cycle(world, state, action, cfg->noise, &noise, &acc,
                         cfg->sample_dt, on_sample, user);
    if (rc) return rc;
    res->cycles = c + 1;
    if (acc.terminal) break;
    action = next;
  }
  mcp_episode_tally_finish(&tally, res, &acc, cycles, d->cycle);
  return MCP_OK;
}

static void json_num(FILE *f, const char *key, double v) {
  if (isfinite(v))
    fprintf(f, "\"%s\": %.17g", key, v);
  else
    fprintf(f, "\"%s\": null", key);
}

void mcp_episode_result_json(FILE *f, const mcp_episode_result *r) {
  fprintf(f, "\"success\": %s, ", r->success ? "true" : "false");
  if (r->fell_at >= 0) json_num(f, "fell_at", r->fell_at);
  else fputs("\"fell_at\": null", f);
  fputs(", ", f); json_num(f, "duration", r->duration);
  fputs(", ", f); json_num(f, "distance", r->distance);
  fputs(", ", f); json_num(f, "rms_velocity_error", r->rms_velocity_error);
  fprintf(f, ", \"cycles\": %d, ", r->cycles);
  json_num(f, "sim_seconds_per_cycle_mean", r->sim_seconds_per_cycle_mean);
  fputs(", ", f); json_num(f, "sim_seconds_per_cycle_max", r->sim_seconds_per_cycle_max);
  fputs(", ", f); json_num(f, "rollouts_per_cycle_mean", r->rollouts_per_cycle_mean);
  fputs(", ", f); json_num(f, "wall_ms_per_cycle_mean", r->wall_ms_per_cycle_mean);
  fputs(", ", f); json_num(f, "wall_ms_per_cycle_p99", r->wall_ms_per_cycle_p99);
  fputs(", ", f); json_num(f, "wall_ms_per_cycle_max", r->wall_ms_per_cycle_max);
  fprintf(f, ", \"pool_high_water\": %d", r->pool_high_water);
  for (int e = 0; e < MCP_END__COUNT; e++)
    fprintf(f, ", \"end_%s\": %d", mcp_end_name((mcp_end)e), r->end_counts[e]);
}
