/* mcplan-log-svg: the picture of a run recorded with lcm-logger, the same one
 * `mcplan-run --svg` (and `mcplan-sim --svg`) draws.
 *   mcplan-log-svg LOG OUT.svg [--model FILE] [--ch-state NAME]
 *               [--ch-status NAME] [--ch-terrain NAME] [--ch-plan NAME]
 *               [--trace-plan FILE.csv] [--cycles-csv FILE.csv]
 * The world is rebuilt from the first terrain message: from its generator
 * and seed when they give its lists back exactly, else from the lists
 * (a terrain file, a robot's measured terrain); each logged state is then
 * advanced through its cycle with the action that ran (mcp_world_cycle, sampled every 0.02 s as mcplan-run
 * does), so a noiseless run gives exactly mcplan-run's picture. With
 * --noise the world's impulses are not in the log: the paths within each
 * cycle are then the noiseless ones from each logged state. The planner's
 * predicted path of each cycle comes from its plan messages (checked as
 * every message; malformed ones are skipped and counted), drawn as
 * mcplan-run draws them; --trace-plan writes them as mcplan-run
 * --trace-plan does (only a plan's last point can be terminal: rollouts
 * stop at a fall). --cycles-csv writes the planner's status of each cycle
 * (wall time against its deadline, simulated seconds, rollouts, why the
 * cycle ended): the timing record of a real-time run, to draw.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "mcplan/lcm.h"
#include "mcplan/opts.h"
#include "mcplan/report.h"
#include "mcplan/runtime.h"
#include "mcplan/svg.h"
#include "mcplan/runtime_cassie.h"

typedef struct cycle_rec {
  int cycle, executing;
  size_t off; /* into the state arena */
} cycle_rec;

/* A logged plan: its cycle and path (mcplan/lcm.h). */
typedef mlcm_rec_plan plan_rec;

static void on_sample(void *user, const mcp_obs *o) { mcp_svg_rec_add(user, o); }

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-log-svg");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  const char *log_path = NULL, *out_path = NULL, *model = NULL, *trace_plan = NULL,
             *cycles_csv = NULL;
  const char *ch_state = MLCM_CH_STATE, *ch_status = MLCM_CH_STATUS,
             *ch_terrain = MLCM_CH_TERRAIN, *ch_plan = MLCM_CH_PLAN;
  for (int i = 1; i < argc; i++) {
    int v = i + 1 < argc;
    if (v && !strcmp(argv[i], "--model")) model = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-state")) ch_state = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-status")) ch_status = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-terrain")) ch_terrain = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-plan")) ch_plan = argv[++i];
    else if (v && !strcmp(argv[i], "--trace-plan")) trace_plan = argv[++i];
    else if (v && !strcmp(argv[i], "--cycles-csv")) cycles_csv = argv[++i];
    else if (!log_path && argv[i][0] != '-') log_path = argv[i];
    else if (!out_path && argv[i][0] != '-') out_path = argv[i];
    else {
      log_path = NULL;
      break;
    }
  }
  if (!log_path || !out_path) {
    fprintf(stderr,
            "usage: mcplan-log-svg LOG OUT.svg [--model FILE] [--ch-state NAME] "
            "[--ch-status NAME] [--ch-terrain NAME] [--ch-plan NAME] "
            "[--trace-plan FILE.csv] [--cycles-csv FILE.csv]\n");
    return 2;
  }
  lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
  if (!log) {
    fprintf(stderr, "mcplan-log-svg: cannot read %s\n", log_path);
    return 1;
  }
  FILE *cc = NULL;
  if (cycles_csv) {
    if (!(cc = fopen(cycles_csv, "w"))) {
      fprintf(stderr, "mcplan-log-svg: cannot write %s\n", cycles_csv);
      return 1;
    }
    fprintf(cc, "cycle,wall_ms,deadline_ms,deadline_met,sim_seconds,rollouts,end,action\n");
  }
  mlcm_rec_terrain terrain;
  mlcm_rec_status status;
  mlcm_rec_plan plan;
  mlcm_rec_state st;
  plan_rec *plans = NULL;
  int nplans = 0, plan_cap = 0;
  int have_terrain = 0, have_status = 0, ncyc = 0, cap = 0;
  long bad = 0, other_planners = 0;
  cycle_rec *cyc = NULL;
  unsigned char *arena = NULL;
  size_t state_size = 0;
  int64_t run_id = 0, planner_id = 0;
  mcp_world *world = NULL;
  const mcp_domain *dom = NULL;
  char why[256];

  for (lcm_eventlog_event_t *e; (e = lcm_eventlog_read_next_event(log));
       lcm_eventlog_free_event(e)) {
    if (!have_terrain && !strcmp(e->channel, ch_terrain)) {
      if (mlcm_rec_terrain_read(e->data, e->datalen, model, &terrain, &world, why,
                                sizeof why) != MLCM_ACCEPT) {
        bad++;
        continue;
      }
      if (!world) {
        fprintf(stderr, "mcplan-log-svg: cannot rebuild the world: %s\n", why);
        return 1;
      }
      dom = mcp_world_domain(world);
      state_size = dom->state_size;
      run_id = terrain.run_id;
      have_terrain = 1;
    } else if (have_terrain && !strcmp(e->channel, ch_state)) {
      static _Alignas(64) unsigned char scratch[MLCM_MAX_STATE_BYTES];
      if (mlcm_rec_state_read(e->data, e->datalen, world, terrain.terrain_id, scratch, &st) !=
          MLCM_ACCEPT) {
        bad++;
        continue;
      }
      /* One run (the terrain's); repeated states only once. */
      if (st.run_id != run_id || (ncyc && st.cycle <= cyc[ncyc - 1].cycle)) continue;
      if (ncyc == cap) {
        cap = cap ? 2 * cap : 256;
        cyc = realloc(cyc, sizeof *cyc * (size_t)cap);
        arena = realloc(arena, state_size * (size_t)cap);
        if (!cyc || !arena) return 1;
      }
      cyc[ncyc] = (cycle_rec){st.cycle, st.executing, state_size * (size_t)ncyc};
      memcpy(arena + cyc[ncyc].off, scratch, state_size);
      ncyc++;
    } else if (have_terrain && !strcmp(e->channel, ch_plan)) {
      if (mlcm_rec_plan_read(e->data, e->datalen, dom, &plan) != MLCM_ACCEPT) {
        bad++;
        continue;
      }
      /* This run's, of one planner (the first heard: two planners on one
       * world would draw two minds), one per cycle, in order. */
      if (!planner_id) planner_id = plan.planner_id;
      if (plan.planner_id != planner_id) {
        other_planners++;
        continue;
      }
      if (plan.run_id != run_id || (nplans && plan.cycle <= plans[nplans - 1].cycle))
        continue;
      if (nplans == plan_cap) {
        plan_cap = plan_cap ? 2 * plan_cap : 256;
        plans = realloc(plans, sizeof *plans * (size_t)plan_cap);
        if (!plans) return 1;
      }
      plans[nplans++] = plan;
    } else if (have_terrain && !strcmp(e->channel, ch_status)) {
      if (mlcm_rec_status_read(e->data, e->datalen, &status) == MLCM_ACCEPT &&
          status.run_id == run_id && (!planner_id || status.planner_id == planner_id)) {
        if (!planner_id) planner_id = status.planner_id;
        have_status = 1;
        if (cc && status.action >= 0 && status.action < dom->n_actions)
          fprintf(cc, "%d,%.3f,%.3f,%d,%.6f,%d,%d,%s\n", status.cycle,
                  1e3 * status.wall_seconds, 1e3 * status.deadline, status.deadline_met ? 1 : 0,
                  status.sim_seconds, status.rollouts, status.end,
                  dom->action_names[status.action]);
      }
    }
  }
  lcm_eventlog_destroy(log);
  if (cc && fclose(cc)) {
    fprintf(stderr, "mcplan-log-svg: cannot write %s\n", cycles_csv);
    return 1;
  }
  if (!have_terrain || ncyc == 0) {
    fprintf(stderr, "mcplan-log-svg: no terrain message or no states in %s\n", log_path);
    return 1;
  }

  /* Replay each cycle from its logged start. */
  double sample_dt = 0.02;
  int per_cycle = (int)(dom->cycle / sample_dt) + 2;
  mcp_obs *samples = malloc(sizeof *samples * (size_t)per_cycle * (size_t)ncyc);
  void *state = mcp_buf_alloc(state_size);
  if (!samples || !state) return 1;
  mcp_svg_rec rec;
  mcp_svg_rec_init(&rec, samples, per_cycle * ncyc);
  /* The predicted paths of the cycles replayed, as mcplan-run keeps them. */
  mcp_svg_plans svg_plans;
  double(*plan_pts)[3] = malloc(sizeof *plan_pts * (size_t)(nplans + 1) *
                                MLCM_MAX_PLAN_POINTS);
  int *plan_start = malloc(sizeof *plan_start * (size_t)(nplans + 2));
  if (!plan_pts || !plan_start) return 1;
  mcp_svg_plans_init(&svg_plans, plan_pts, (nplans + 1) * MLCM_MAX_PLAN_POINTS,
                     plan_start, nplans + 1);
  FILE *tp = NULL;
  if (trace_plan) {
    tp = fopen(trace_plan, "w");
    if (!tp) {
      fprintf(stderr, "mcplan-log-svg: cannot write %s\n", trace_plan);
      return 1;
    }
    mcp_report_plan_header(tp);
  }
  int fell = 0, gaps = 0, next_plan = 0;
  for (int i = 0; i < ncyc && !fell; i++) {
    while (next_plan < nplans && plans[next_plan].cycle < cyc[i].cycle) next_plan++;
    if (next_plan < nplans && plans[next_plan].cycle == cyc[i].cycle) {
      const plan_rec *pr = &plans[next_plan];
      mcp_svg_plans_add(&svg_plans, (const double(*)[3])pr->pt, pr->n_points);
      for (int k = 0; tp && k < pr->n_points; k++)
        mcp_report_plan_row(tp, pr->cycle, k, pr->t[k],
                            dom->action_names[k ? pr->plan[k - 1] : pr->executing],
                            pr->pt[k][0], pr->pt[k][1], pr->pt[k][2],
                            k == pr->n_points - 1 && pr->falls);
    }
    if (i && cyc[i].cycle != cyc[i - 1].cycle + 1) gaps++;
    memcpy(state, arena + cyc[i].off, state_size);
    mcp_features acc = {0};
    if (mcp_world_cycle(world, state, cyc[i].executing, 0, NULL, &acc, sample_dt,
                        on_sample, &rec) != MCP_OK) {
      fprintf(stderr, "mcplan-log-svg: cycle %d does not replay\n", cyc[i].cycle);
      return 1;
    }
    fell = acc.terminal;
  }
  if (tp && fclose(tp)) {
    fprintf(stderr, "mcplan-log-svg: cannot write %s\n", trace_plan);
    return 1;
  }
  char title[256];
  snprintf(title, sizeof title, "%s %s on %s terrain (seed %llu), %s", dom->name,
           have_status ? mcp_planner_name((mcp_planner_kind)status.planner) : "unknown",
           terrain.kind, (unsigned long long)terrain.seed,
           fell ? "fell" : "walked the whole run");
  rec.fell = fell;
  FILE *f = fopen(out_path, "w");
  if (!f || mcp_svg_write_plans(f, &rec, &svg_plans, world, strcmp(dom->name, "cassie") ? MCP_SVG_SIDE : MCP_SVG_TOP, title) || fclose(f)) {
    fprintf(stderr, "mcplan-log-svg: cannot write %s\n", out_path);
    return 1;
  }
  printf("mcplan-log-svg: %d cycles of run %016llx, %d predicted paths%s%s -> %s", ncyc,
         (unsigned long long)run_id, svg_plans.n, fell ? " (fell)" : "",
         gaps ? " (with missing cycles)" : "", out_path);
  if (bad) printf(" (%ld malformed messages skipped)", bad);
  if (other_planners)
    printf(" (%ld plans of other planners than %lld skipped)", other_planners,
           (long long)planner_id);
  putchar('\n');
  free(samples);
  free(plans);
  free(plan_pts);
  free(plan_start);
  free(state);
  free(cyc);
  free(arena);
  mcp_world_free(world);
  return 0;
}
