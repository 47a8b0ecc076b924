#include "mcplan/report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void mcp_report_json(FILE *f, const mcp_report_info *in,
                     const mcp_episode_result *res) {
  fprintf(f, "\"domain\": \"%s\", \"planner\": \"%s\", \"action\": \"%s\", "
             "\"terrain\": \"%s\", \"terrain_seed\": %llu, \"seed\": %llu, "
             "\"horizon\": %.17g, \"budget\": %.17g, \"cp\": %.17g, \"noise\": %.17g, ",
          in->domain, in->planner, in->action, in->terrain,
          (unsigned long long)in->terrain_seed, (unsigned long long)in->seed,
          in->horizon, in->budget, in->cp, in->noise);
  mcp_episode_result_json(f, res);
}

void mcp_report_text(FILE *f, const mcp_report_info *in,
                     const mcp_episode_result *res) {
  fprintf(f, "%s, %s planner (action %s), %s terrain seed %llu, seed %llu\n",
          in->domain, in->planner, in->action, in->terrain,
          (unsigned long long)in->terrain_seed, (unsigned long long)in->seed);
  if (res->success)
    fprintf(f, "  walked the whole %.1f s: %.2f m, rms speed error %.3f m/s\n",
            res->duration, res->distance, res->rms_velocity_error);
  else
    fprintf(f, "  FELL at %.2f s after %.2f m (rms speed error %.3f m/s)\n",
            res->fell_at, res->distance, res->rms_velocity_error);
  if (!in->blind)
    fprintf(f, "  per cycle: %.1f simulated s (max %.1f), %.1f rollouts, "
               "wall %.2f ms mean, %.2f ms p99; pool high water %d nodes\n",
            res->sim_seconds_per_cycle_mean, res->sim_seconds_per_cycle_max,
            res->rollouts_per_cycle_mean, res->wall_ms_per_cycle_mean,
            res->wall_ms_per_cycle_p99, res->pool_high_water);
  if (in->svg) fprintf(f, "  picture: %s\n", in->svg);
}

void mcp_report_trace_header(FILE *f) {
  fputs("cycle,time,action,x,y,z,pitch,vx,status,best_reward,sim_seconds,"
        "rollouts,nodes\n", f);
}

void mcp_report_trace_row(FILE *f, const mcp_domain *dom, int cycle,
                          const mcp_obs *o, int action,
                          const mcp_cycle_stats *st) {
  fprintf(f, "%d,%.4f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%.6g,%.4f,%d,%d\n",
          cycle, o->t, dom->action_names[action], o->x, o->y, o->z, o->pitch,
          o->vx, mcp_end_name(st->end), st->best_reward, st->sim_seconds,
          st->rollouts, st->nodes_used);
}

void mcp_report_plan_header(FILE *f) {
  fputs("cycle,point,t,action,x,y,z,terminal\n", f);
}

void mcp_report_plan_row(FILE *f, int cycle, int point, double t,
                         const char *action, double x, double y, double z,
                         int terminal) {
  fprintf(f, "%d,%d,%.4f,%s,%.6f,%.6f,%.6f,%d\n", cycle, point, t, action, x,
          y, z, terminal ? 1 : 0);
}

void mcp_report_plan_rows(FILE *f, const mcp_domain *dom, int cycle,
                          int executing, const mcp_cycle_stats *st,
                          const void *const *states, int n) {
  for (int k = 0; k < n; k++) {
    mcp_obs o;
    dom->observe(dom->ctx, states[k], &o);
    int a = k == 0 ? executing : st->best_plan[k - 1];
    mcp_report_plan_row(f, cycle, k, o.t, dom->action_names[a], o.x, o.y, o.z,
                        dom->terminal(dom->ctx, states[k]));
  }
}

int mcp_episode_cycles(double duration, double cycle) {
  return (int)ceil(duration / cycle - 1e-9);
}

void mcp_episode_tally_init(mcp_episode_tally *t, double *wall_ms) {
  memset(t, 0, sizeof *t);
  t->wall_ms = wall_ms;
}

void mcp_episode_tally_add(mcp_episode_tally *t, mcp_episode_result *res,
                           const mcp_cycle_stats *st, double ms) {
  t->planned++;
  t->sim_sum += st->sim_seconds;
  t->rollouts_sum += st->rollouts;
  t->wall_sum += ms;
  if (st->sim_seconds > res->sim_seconds_per_cycle_max)
    res->sim_seconds_per_cycle_max = st->sim_seconds;
  if (ms > res->wall_ms_per_cycle_max) res->wall_ms_per_cycle_max = ms;
  if (t->timed < MCP_EPISODE_MAX_TIMED) t->wall_ms[t->timed++] = ms;
  if (st->high_water > res->pool_high_water) res->pool_high_water = st->high_water;
  if ((int)st->end >= 0 && st->end < MCP_END__COUNT) res->end_counts[st->end]++;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void mcp_episode_tally_finish(mcp_episode_tally *t, mcp_episode_result *res,
                              const mcp_features *acc, int cycles,
                              double cycle) {
  if (acc->terminal) res->fell_at = acc->time;
  /* Summing steps drifts in the last digits; a full run lasted exactly its
   * cycles. */
  res->duration = acc->terminal ? acc->time : res->cycles * cycle;
  res->success = !acc->terminal && res->cycles == cycles;
  res->distance = acc->progress;
  res->rms_velocity_error = acc->time > 0 ? sqrt(acc->vel_err2 / acc->time) : 0;
  if (t->planned) {
    res->sim_seconds_per_cycle_mean = t->sim_sum / t->planned;
    res->rollouts_per_cycle_mean = t->rollouts_sum / t->planned;
    res->wall_ms_per_cycle_mean = t->wall_sum / t->planned;
    qsort(t->wall_ms, (size_t)t->timed, sizeof t->wall_ms[0], cmp_double);
    int k = (int)ceil(0.99 * t->timed) - 1;
    res->wall_ms_per_cycle_p99 = t->wall_ms[k < 0 ? 0 : k];
  }
}
