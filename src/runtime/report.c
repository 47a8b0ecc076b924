/* The end-of-run summary (text, JSON) and the per-cycle trace: formatting
 * only; it calls nothing else in the runtime. */
#include "mcplan/report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void json_num(FILE *f, const char *key, double v) {
  if (isfinite(v))
    fprintf(f, "\"%s\": %.17g", key, v);
  else
    fprintf(f, "\"%s\": null", key);
}

/* n numeric members, ", " between them. */
static void json_nums(FILE *f, int n, const char *const key[], const double v[]) {
  for (int k = 0; k < n; k++) {
    if (k) fputs(", ", f);
    json_num(f, key[k], v[k]);
  }
}

void mcp_episode_result_json(FILE *f, const mcp_episode_result *r) {
  fprintf(f, "\"success\": %s, ", r->success ? "true" : "false");
  if (r->fell_at >= 0) json_num(f, "fell_at", r->fell_at);
  else fputs("\"fell_at\": null", f);
  fputs(", ", f);
  json_nums(f, 3, (const char *const[]){"duration", "distance", "rms_velocity_error"},
            (const double[]){r->duration, r->distance, r->rms_velocity_error});
  fprintf(f, ", \"cycles\": %d, ", r->cycles);
  json_nums(f, 6,
            (const char *const[]){"sim_seconds_per_cycle_mean", "sim_seconds_per_cycle_max",
                                  "rollouts_per_cycle_mean", "wall_ms_per_cycle_mean",
                                  "wall_ms_per_cycle_p99", "wall_ms_per_cycle_max"},
            (const double[]){r->sim_seconds_per_cycle_mean, r->sim_seconds_per_cycle_max,
                             r->rollouts_per_cycle_mean, r->wall_ms_per_cycle_mean,
                             r->wall_ms_per_cycle_p99, r->wall_ms_per_cycle_max});
  fprintf(f, ", \"pool_high_water\": %d", r->pool_high_water);
  for (int e = 0; e < MCP_END__COUNT; e++)
    fprintf(f, ", \"end_%s\": %d", mcp_end_name((mcp_end)e), r->end_counts[e]);
  /* Only when there were re-checks: other runs print what they did before. */
  if (r->check_cycles)
    fprintf(f,
            ", \"checks\": {\"cycles\": %d, \"candidates\": %d, \"candidates_fell\": %d, "
            "\"switched\": %d, \"switched_first\": %d}",
            r->check_cycles, r->checked, r->checked_fell, r->check_switched,
            r->check_switched_first);
}

void mcp_report_json(FILE *f, const mcp_report_info *in,
                     const mcp_episode_result *res) {
  fprintf(f,
          "\"domain\": \"%s\", \"planner\": \"%s\", \"action\": \"%s\", "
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
  else if (res->fell_at >= 0)
    fprintf(f, "  FELL at %.2f s after %.2f m (rms speed error %.3f m/s)\n",
            res->fell_at, res->distance, res->rms_velocity_error);
  else /* upright to the end but short of the world's rule (the field's progress) */
    fprintf(f,
            "  FAILED: upright for the whole %.1f s but only %.2f m, short of the "
            "terrain's success rule (rms speed error %.3f m/s)\n",
            res->duration, res->distance, res->rms_velocity_error);
  if (!in->blind)
    fprintf(f,
            "  per cycle: %.1f simulated s (max %.1f), %.1f rollouts, "
            "wall %.2f ms mean, %.2f ms p99; pool high water %d nodes\n",
            res->sim_seconds_per_cycle_mean, res->sim_seconds_per_cycle_max,
            res->rollouts_per_cycle_mean, res->wall_ms_per_cycle_mean,
            res->wall_ms_per_cycle_p99, res->pool_high_water);
  if (in->svg) fprintf(f, "  picture: %s\n", in->svg);
}

void mcp_report_trace_header(FILE *f) {
  fputs(
      "cycle,time,action,x,y,z,pitch,vx,status,best_reward,sim_seconds,"
      "rollouts,nodes\n",
      f);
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
