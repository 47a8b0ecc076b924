/* mcplan-sim: the world as its own process. It publishes the state at each
 * cycle boundary over LCM, runs the action the planner sent for the cycle
 * (or the last one again, counted as a miss) and prints the same summary
 * as mcplan-run at the end. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include <lcm/lcm.h>

#include "mcplan/lcm.h"
#include "mcplan/opts.h"
#include "mcplan/report.h"
#include "mcplan/svg.h"
#include "mcplan/runtime_cassie.h"

static long repeat_runs = 1; /* --repeat N (0: until a signal) */
static int lock_memory;      /* --mlock */

static void on_sample(void *user, const mcp_obs *o) {
  mcp_svg_rec_add(user, o);
}

static void usage(FILE *f) {
  fprintf(f,
          "usage: mcplan-sim [flags]\n"
          "The world over LCM: publishes the state each cycle, runs the\n"
          "actions mcplan-planner sends, prints mcplan-run's summary.\n\n"
          "world node:\n"
          "  --lockstep                wait for each cycle's action instead of\n"
          "                            keeping real time (deterministic runs)\n"
          "  --lockstep-timeout S      lockstep: give up waiting after S s and\n"
          "                            repeat the last action (10)\n"
          "  --resend S                lockstep: repeat the state every S s while\n"
          "                            waiting (1)\n"
          "  --terrain-period S        s between terrain messages (2)\n"
          "  --robot                   publish only what a robot can: the portable\n"
          "                            state (no snapshot), the terrain's lists\n"
          "                            labelled \"measured\" (no generator, no seed)\n"
          "  --no-contact-flags        states without the feet's contact flags (a\n"
          "                            robot with no contact sensing)\n"
          "  errors on the world's side (the shared flags of the imperfect model\n"
          "  below, as mcplan-run means them, from --seed's error streams; off by\n"
          "  default; the world walks the truth, what it publishes is off):\n"
          "  --terrain-error SIGMA     with --robot: the published map off by N(0,\n"
          "                            SIGMA) m on each platform edge and height and\n"
          "                            box centre (box yaw N(0, SIGMA / 0.5 m) rad;\n"
          "                            Cassie's floor exact), drawn once a run\n"
          "  --terrain-error-fresh     re-measured: a fresh error and a terrain\n"
          "                            message before every state\n"
          "  --state-error-pos SIGMA   with --robot: N(0, SIGMA) m (rad) on each\n"
          "                            floating-base position of the published state\n"
          "                            (biped2d x, z, pitch; Cassie pelvis x, y, z,\n"
          "                            roll, pitch, yaw), fresh every cycle\n"
          "  --state-error-vel SIGMA   the same on the base's rates, m/s (rad/s); the\n"
          "                            joint encoders are exact\n"
          "  --model-error F           the world's parameters scaled by factors from\n"
          "                            U[1-F, 1+F], drawn once (the planner keeps the\n"
          "                            nominal model)\n"
          "  --world-model FILE        cassie: the world simulates this MJCF (e.g.\n"
          "                            models/menagerie/cassie.xml; needs --robot), the\n"
          "                            planner its own --model\n"
          "  --verbose                 a line per cycle on stderr\n"
          "  --on-miss hold|plan       when no action came in time: run the last\n"
          "                            action again (hold), or the next step of\n"
          "                            the planner's last plan while the world has\n"
          "                            followed it (plan) (hold)\n"
          "  --mlock                   mlockall: every page resident from the start\n"
          "                            (LCM's receive ring too, which otherwise\n"
          "                            touches new pages the first time messages\n"
          "                            pile up), so memory cannot step later\n"
          "  --repeat N                run the course N times (0: until SIGINT or\n"
          "                            SIGTERM), a new run id each time, a summary\n"
          "                            each (1)\n"
          "  --follow-planner ID       follow only the planner with this id\n"
          "                            (mcplan-planner --planner-id); default: the\n"
          "                            first whose answer comes, others ignored\n"
          "  --planner-switch-cycles K without --follow-planner: after K cycles\n"
          "                            with no answer from the planner followed,\n"
          "                            follow the next one to answer (3; 0 never)\n"
          "%s%s"
          "The planner flags (--planner, --horizon, ...) only name the run in\n"
          "the summary when no planner status arrives.\n",
          mlcm_cli_usage(), mcp_opts_usage());
}

static void print_counts(FILE *f, const char *what, const int *r) {
  fprintf(f, "%s", what);
  for (int k = 0; k < MLCM_REJ__COUNT; k++)
    fprintf(f, " %s %d", mlcm_rej_name(MLCM_REJ_OF_SLOT(k)), r[k]);
  fputc('\n', f);
}

static void print_faults(FILE *f, const char *what, const int *c) {
  fprintf(f, "%s", what);
  for (int k = 0; k < MLCM_FAULT__COUNT; k++) fprintf(f, " %s %d", mlcm_fault_name(k), c[k]);
  fputc('\n', f);
}

/* The planners heard, for the summary: their ids, space separated. */
static void planner_list(const mlcm_sresult *r, char *out, size_t n) {
  out[0] = 0;
  size_t used = 0;
  int kept = r->planners_seen < MLCM_MAX_PLANNERS ? r->planners_seen : MLCM_MAX_PLANNERS;
  for (int k = 0; k < kept && used < n; k++)
    used += (size_t)snprintf(out + used, n - used, "%s%lld", k ? " " : "", r->planner_ids[k]);
}

/* The world node's own flags (mlcm_cli_flag_fn). */
static int node_flag(void *user, int argc, char **argv, int *i, char *err,
                     size_t n) {
  mlcm_snode_cfg *cfg = user;
  const char *f = argv[*i];
  double *slot = NULL;
  if (!strcmp(f, "--lockstep")) cfg->lockstep = 1;
  else if (!strcmp(f, "--robot")) cfg->robot = 1;
  else if (!strcmp(f, "--no-contact-flags")) cfg->no_contact_flags = 1;
  else if (!strcmp(f, "--verbose")) cfg->verbose = 1;
  else if (!strcmp(f, "--on-miss")) {
    const char *v = *i + 1 < argc ? argv[++*i] : "";
    if (!strcmp(v, "plan")) cfg->on_miss_plan = 1;
    else if (!strcmp(v, "hold")) cfg->on_miss_plan = 0;
    else {
      snprintf(err, n, "--on-miss needs hold or plan");
      return MCP_ERR_ARG;
    }
  } else if (!strcmp(f, "--mlock")) lock_memory = 1;
  else if (!strcmp(f, "--repeat")) {
    if (*i + 1 >= argc || mcp_opts_int(argv[++*i], 0, 1000000000, &repeat_runs)) {
      snprintf(err, n, "--repeat needs a whole number of runs in [0, 1000000000]");
      return MCP_ERR_ARG;
    }
  } else if (!strcmp(f, "--follow-planner") || !strcmp(f, "--planner-switch-cycles")) {
    long v;
    int follow = !strcmp(f, "--follow-planner");
    if (*i + 1 >= argc ||
        mcp_opts_int(argv[++*i], follow ? 1 : 0, follow ? LONG_MAX : 1000000, &v)) {
      snprintf(err, n, "%s needs %s", f,
               follow ? "a planner id (a whole number > 0)" : "a whole number of cycles in [0, 1000000]");
      return MCP_ERR_ARG;
    }
    if (follow) cfg->follow_planner = v;
    else cfg->switch_after = (int)v;
  } else if (!strcmp(f, "--lockstep-timeout")) slot = &cfg->lockstep_timeout;
  else if (!strcmp(f, "--resend")) slot = &cfg->resend;
  else if (!strcmp(f, "--terrain-period")) slot = &cfg->terrain_period;
  else return 0;
  if (slot && (*i + 1 >= argc || mcp_opts_double(argv[++*i], 0.01, 1e6, slot))) {
    snprintf(err, n, "%s needs seconds in [0.01, 1000000]", f);
    return MCP_ERR_ARG;
  }
  return 1;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-sim");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  /* stdout's buffer now, not at the first summary: a long --repeat run
   * allocates nothing (and its memory does not step) after its start. */
  static char out_buf[1 << 14];
  setvbuf(stdout, out_buf, _IOFBF, sizeof out_buf);
  mlcm_snode_cfg cfg;
  mlcm_snode_cfg_default(&cfg);
  char err[512];
  cfg.log = mlcm_log_stderr; /* the node's notes, named; --verbose: a line a cycle */
  cfg.log_user = (void *)"mcplan-sim";
  if (mlcm_cli_parse(&cfg.opts, &cfg.lcm, node_flag, &cfg, argc, argv, err, sizeof err)) {
    fprintf(stderr, "mcplan-sim: %s\n", err);
    return 2;
  }
  if (cfg.opts.help) {
    usage(stdout);
    return 0;
  }
  /* --world-model is a shared flag (the planner's view of errors in
   * process); the world node simulates it itself. */
  const char *world_model = cfg.opts.view.err.world_model;
  if (world_model) {
    if (!cfg.opts.world.domain || strcmp(cfg.opts.world.domain, "cassie")) {
      fprintf(stderr, "mcplan-sim: --world-model: only --domain cassie has an MJCF\n");
      return 2;
    }
    if (!cfg.robot) {
      /* a snapshot is this model's memory layout; the portable state is
       * by joint names (docs/cassie-world-model.md) */
      fprintf(stderr,
              "mcplan-sim: --world-model needs --robot (a planner on another "
              "model reads the portable state)\n");
      return 2;
    }
    cfg.opts.world.model = world_model;
  }
  if (cfg.opts.trace_plan) {
    fprintf(stderr,
            "mcplan-sim: --trace-plan: the world does not plan; "
            "mcplan-planner (or mcplan-run) writes the predicted paths\n");
    return 2;
  }
  if (repeat_runs != 1 && cfg.opts.svg) {
    fprintf(stderr, "mcplan-sim: --svg draws one run; not with --repeat\n");
    return 2;
  }
  /* The planner's robust options and diagnoses: the world does not plan
   * (the shared table offers them to every program). */
  const mcp_view_cfg *vc = &cfg.opts.view;
  const char *planner_side = vc->ground_fix         ? "--ground-fix"
                             : vc->map_fusion       ? "--map-fusion"
                             : vc->foot_fusion      ? "--foot-fusion"
                             : vc->state_filter > 0 ? "--state-filter"
                             : vc->edge_margin > 0  ? "--edge-margin"
                             : vc->margin_shrink    ? "--margin-shrink"
                             : vc->world_samples    ? "--world-samples"
                             : vc->exact_near > 0   ? "--exact-near"
                             : vc->diagnose         ? "--diagnose"
                                                    : NULL;
  if (planner_side) {
    fprintf(stderr,
            "mcplan-sim: %s is an option of the planner's view; the world does "
            "not plan (its own errors: --terrain-error, --terrain-error-fresh, "
            "--state-error-pos, --state-error-vel, --model-error)\n",
            planner_side);
    return 2;
  }

  if (mlcm_snode_cfg_check(&cfg, err, sizeof err)) {
    fprintf(stderr, "mcplan-sim: %s\n", err);
    return 2;
  }
  lcm_t *lcm = mlcm_cli_open(&cfg.lcm, err, sizeof err);
  if (!lcm) {
    fprintf(stderr, "mcplan-sim: %s\n", err);
    return 1;
  }
  /* Everything is allocated before the first cycle. */
  FILE *trace = NULL;
  if (cfg.opts.trace) {
    trace = fopen(cfg.opts.trace, "w");
    if (!trace) {
      fprintf(stderr, "mcplan-sim: cannot write %s\n", cfg.opts.trace);
      return 2;
    }
    mcp_report_trace_header(trace);
    cfg.trace = trace;
  }
  mcp_svg_rec svg;
  mcp_obs *samples = NULL;
  if (cfg.opts.svg) {
    cfg.sample_dt = 0.02;
    int cap = (int)(cfg.opts.episode.duration / cfg.sample_dt) + 16;
    samples = malloc(sizeof *samples * (size_t)cap);
    if (!samples) return 2;
    mcp_svg_rec_init(&svg, samples, cap);
    cfg.on_sample = on_sample;
    cfg.user = &svg;
  }
  mlcm_snode *node = mlcm_snode_create(&cfg, lcm, err, sizeof err);
  if (!node) {
    fprintf(stderr, "mcplan-sim: %s\n", err);
    return 2;
  }
  const mcp_opts *o = mlcm_snode_opts(node);
  const mcp_error_cfg *err_cfg = mlcm_snode_errors(node);
  const mcp_world *world = mlcm_snode_world(node);
  const mcp_domain *dom = mcp_world_domain(world);
  if (o->list_actions) {
    for (int a = 0; a < dom->n_actions; a++) puts(dom->action_names[a]);
    return 0;
  }
  volatile sig_atomic_t *stop = mlcm_cli_stop_on_signals();
  if (lock_memory) mlcm_cli_lock_memory("mcplan-sim");

  /* --repeat: the course again and again (a new run id each time: the
   * planner sees a restarted world), one summary a run, until N runs or a
   * signal. (The loop's body keeps its old indentation: a small diff.) */
  for (long run = 0; (!repeat_runs || run < repeat_runs) && !*stop; run++) {
    mlcm_sresult res;
    int rc = mlcm_snode_run(node, stop, &res);
    if (rc) {
      fprintf(stderr, "mcplan-sim: run failed: %s\n", mcp_strerror(rc));
      return 1;
    }
    const char *action_name = dom->action_names[o->planner.blind_action];
    mcp_report_info info = {dom->name, mcp_planner_name(o->planner.kind),
                            action_name, mcp_world_terrain(world), o->world.terrain_seed,
                            o->seed, o->planner.horizon, o->planner.budget,
                            o->planner.cp, o->episode.noise,
                            o->planner.kind == MCP_PLANNER_BLIND, o->svg};
    if (res.have_status) {
      info.planner = mcp_planner_name((mcp_planner_kind)res.planner_kind);
      info.horizon = res.horizon;
      info.budget = res.budget;
      info.cp = res.cp;
      info.blind = res.planner_kind == MCP_PLANNER_BLIND;
    }
    if (o->svg) {
      FILE *f = fopen(o->svg, "w");
      char title[256];
      snprintf(title, sizeof title, "%s %s on %s terrain (seed %llu), %s",
               dom->name, info.planner, mcp_world_terrain(world),
               (unsigned long long)o->world.terrain_seed,
               res.ep.success ? "walked the whole run" : "fell");
      svg.fell = !res.ep.success;
      if (!f || mcp_svg_write(f, &svg, world,
                              strcmp(dom->name, "cassie") ? MCP_SVG_SIDE : MCP_SVG_TOP,
                              title)) {
        fprintf(stderr, "mcplan-sim: cannot write %s\n", o->svg);
        return 1;
      }
      fclose(f);
    }
    char ids[21 * MLCM_MAX_PLANNERS + 1]; /* up to 19 digits and a space each */
    planner_list(&res, ids, sizeof ids);
    if (o->json) {
      putchar('{');
      mcp_report_json(stdout, &info, &res.ep);
      if (repeat_runs != 1) printf(", \"repeat_run\": %ld", run);
      printf(
          ", \"transport\": \"lcm\", \"lockstep\": %s, \"run_id\": \"%016llx\", "
          "\"interrupted\": %s, \"actions_received\": %d, \"action_misses\": %d, "
          "\"misses_plan_steps\": %d, \"duplicates\": %d, \"statuses\": %d, \"overruns\": %d",
          cfg.lockstep ? "true" : "false", (unsigned long long)res.run_id,
          *stop ? "true" : "false", res.actions, res.misses,
          res.misses_plan_steps, res.duplicates, res.statuses, res.overruns);
      for (int k = 0; k < MLCM_REJ__COUNT; k++)
        printf(", \"rejected_%s\": %d", mlcm_rej_name(MLCM_REJ_OF_SLOT(k)), res.rejected[k]);
      printf(
          ", \"followed_planner\": %lld, \"planners_seen\": %d, \"planner_ids\": \"%s\", "
          "\"actions_ignored_other_planner\": %d, \"statuses_ignored_other_planner\": %d, "
          "\"planner_switches\": %d",
          res.followed_planner, res.planners_seen, ids,
          res.actions_ignored_other_planner, res.statuses_ignored_other_planner,
          res.planner_switches);
      for (int k = 0; k < MLCM_FAULT__COUNT; k++)
        printf(", \"fault_%s\": %d", mlcm_fault_name(k), res.faults[k]);
      /* The world side's errors (the keys mcplan-run uses) and what they did. */
      printf(
          ", \"robot\": %s, \"contact_flags\": %s, \"terrain_error\": %.17g, "
          "\"terrain_error_fresh\": %d, "
          "\"state_error_pos\": %.17g, \"state_error_vel\": %.17g, \"model_error\": %.17g, "
          "\"terrain_maps\": %d, \"state_estimates\": %d, \"estimates_refused\": %d",
          cfg.robot ? "true" : "false", cfg.no_contact_flags ? "false" : "true",
          err_cfg->terrain, err_cfg->terrain_fresh,
          err_cfg->state_pos, err_cfg->state_vel, err_cfg->model, res.terrain_maps,
          res.estimates, res.estimates_refused);
      if (res.have_status) {
        printf(
            ", \"planner_planned\": %d, \"planner_deadline_misses\": %d, "
            "\"planner_resent\": %d, \"planner_other_planners\": %d",
            res.p_planned,
            res.p_deadline_misses, res.p_resent, res.p_other_planners);
        for (int k = 0; k < MLCM_REJ__COUNT; k++)
          printf(", \"planner_rejected_%s\": %d", mlcm_rej_name(MLCM_REJ_OF_SLOT(k)), res.p_rejected[k]);
        for (int k = 0; k < MLCM_FAULT__COUNT; k++)
          printf(", \"planner_fault_%s\": %d", mlcm_fault_name(k), res.p_faults[k]);
      }
      puts("}");
    } else {
      mcp_report_text(stdout, &info, &res.ep);
      printf(
          "  lcm: run %016llx%s, %d actions received, %d misses (%d ran the plan's "
          "next step, the others the last action), %d duplicates, %d statuses, "
          "%d overruns%s\n",
          (unsigned long long)res.run_id, cfg.lockstep ? " (lockstep)" : "",
          res.actions, res.misses, res.misses_plan_steps, res.duplicates, res.statuses,
          res.overruns,
          *stop ? "; interrupted" : "");
      print_counts(stdout, "  world rejected:", res.rejected);
      printf(
          "  planners: followed %lld; %d seen (%s); ignored from others: %d actions, "
          "%d statuses; %d switches\n",
          res.followed_planner, res.planners_seen, ids,
          res.actions_ignored_other_planner, res.statuses_ignored_other_planner,
          res.planner_switches);
      if (mlcm_fault_on(&cfg.lcm.fault)) print_faults(stdout, "  world faults injected:", res.faults);
      if (err_cfg->terrain > 0 || err_cfg->state_pos > 0 || err_cfg->state_vel > 0 ||
          err_cfg->model > 0)
        printf(
            "  world errors: terrain %g m (%s, %d maps published), state %g m / %g m/s "
            "(%d estimates published, %d refused by the world's model), model %g\n",
            err_cfg->terrain, err_cfg->terrain_fresh ? "re-measured every cycle" : "measured once",
            res.terrain_maps, err_cfg->state_pos, err_cfg->state_vel, res.estimates,
            res.estimates_refused, err_cfg->model);
      if (res.have_status) {
        printf(
            "  planner: %d planned, %d deadline misses, %d repeated states "
            "answered, %d statuses of other planners heard\n",
            res.p_planned,
            res.p_deadline_misses, res.p_resent, res.p_other_planners);
        print_counts(stdout, "  planner rejected:", res.p_rejected);
        print_faults(stdout, "  planner faults injected:", res.p_faults);
      }
    }
    fflush(stdout);
  }
  if (trace) fclose(trace);
  free(samples);
  mlcm_snode_free(node);
  lcm_destroy(lcm);
  return 0;
}
