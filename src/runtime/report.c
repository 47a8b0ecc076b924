#include "mcplan/report.h"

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
