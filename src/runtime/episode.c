#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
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
  int timed = 0;

  /* A duration that is not a whole number of cycles rounds up. */
  int cycles = (int)ceil(cfg->duration / d->cycle - 1e-9);
  mcp_features acc = {0};
  double sim_sum = 0, rollouts_sum = 0, wall_sum = 0;
  int planned = 0;
  for (int c = 0; c < cycles; c++) {
    mcp_obs obs;
    d->observe(d->ctx, state, &obs);
    int next = action;
    mcp_cycle_stats st;
    double t0 = mcp_clock_monotonic_now(NULL);
    int rc = mcp_planner_plan(p, state, action, &clock, &next, &st);
    double ms = 1e3 * (mcp_clock_monotonic_now(NULL) - t0);
    if (rc) return rc;
    planned++;
    sim_sum += st.sim_seconds;
    rollouts_sum += st.rollouts;
    wall_sum += ms;
    if (st.sim_seconds > res->sim_seconds_per_cycle_max)
      res->sim_seconds_per_cycle_max = st.sim_seconds;
    if (ms > res->wall_ms_per_cycle_max) res->wall_ms_per_cycle_max = ms;
    if (timed < MCP_EPISODE_MAX_TIMED) wall_ms[timed++] = ms;
    if (st.high_water > res->pool_high_water) res->pool_high_water = st.high_water;
    if ((int)st.end >= 0 && st.end < MCP_END__COUNT) res->end_counts[st.end]++;
    if (on_cycle) on_cycle(user, c, &obs, action, &st);

    rc = mcp_world_cycle(world, state, action, cfg->noise, &noise, &acc,
                         cfg->sample_dt, on_sample, user);
    if (rc) return rc;
    res->cycles = c + 1;
    if (acc.terminal) {
      res->fell_at = acc.time;
      break;
    }
    action = next;
  }
  /* Summing steps drifts in the last digits; a full run lasted exactly its
   * cycles. */
  res->duration = acc.terminal ? acc.time : res->cycles * d->cycle;
  res->success = !acc.terminal && res->cycles == cycles;
  res->distance = acc.progress;
  res->rms_velocity_error = acc.time > 0 ? sqrt(acc.vel_err2 / acc.time) : 0;
  if (planned) {
    res->sim_seconds_per_cycle_mean = sim_sum / planned;
    res->rollouts_per_cycle_mean = rollouts_sum / planned;
    res->wall_ms_per_cycle_mean = wall_sum / planned;
    qsort(wall_ms, (size_t)timed, sizeof wall_ms[0], cmp_double);
    int k = (int)ceil(0.99 * timed) - 1;
    res->wall_ms_per_cycle_p99 = wall_ms[k < 0 ? 0 : k];
  }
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
