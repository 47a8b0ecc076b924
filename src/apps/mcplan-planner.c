/* mcplan-planner: the planner as a standalone real-time daemon. It listens
 * for the world's state over LCM and answers each cycle with the action for
 * the next one, before the boundary minus a margin, then a status. */
#include <errno.h>
#include <sched.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include <lcm/lcm.h>

#include "mcplan/lcm.h"
#include "mcplan/opts.h"
#include "mcplan/runtime_cassie.h"


static void usage(FILE *f) {
  fprintf(f,
          "usage: mcplan-planner [flags]\n"
          "Plans for a world over LCM (mcplan-sim, or a robot speaking the\n"
          "mcplan messages): each state in, the next cycle's action out.\n"
          "The planner's model of the world is built from the world flags and\n"
          "rebuilt when the world announces another terrain. With the\n"
          "estimator's flags (--contact-base, --leg-velocity, --state-kalman,\n"
          "--state-filter, --ground-fix, --map-fusion, --edge-margin, --margin-shrink,\n"
          "--model-id; --preset robot) it estimates from each report and map as\n"
          "mcplan-run does in process; the error flags (--state-error-*,\n"
          "--terrain-error[-fresh], --model-error) or --est-* tell it the\n"
          "world's errors, its noise model: it injects none.\n\n"
          "daemon:\n"
          "  --margin-ms MS            the action goes out this long before the\n"
          "                            next boundary: deadline = cycle - margin (30)\n"
          "  --no-deadline             search the whole budget every cycle\n"
          "                            (lockstep tests; --deadline-ms overrides both)\n"
          "  --no-follow-terrain       never rebuild the model from terrain messages\n"
          "  --ignore-stamps           count the deadline from a state's arrival,\n"
          "                            not from its publication stamp (used when\n"
          "                            it is 0 to 1 cycle old: same-clock hosts)\n"
          "  --portable-only           plan from the portable state even when a state\n"
          "                            carries this build's exact snapshot\n"
          "  --rt                      mlockall and SCHED_FIFO (needs privileges)\n"
          "  --mlock                   mlockall only: every page resident from the\n"
          "                            start (libraries' buffers too), so memory\n"
          "                            cannot step later (the soak, make soak)\n"
          "  --rt-priority N           SCHED_FIFO priority (20)\n"
          "  --exit-after N            stop after N planned cycles (0 = run until\n"
          "                            SIGINT or SIGTERM)\n"
          "  --verbose                 a line per cycle on stderr\n"
          "  --planner-id N            this planner's id in its messages (> 0;\n"
          "                            default: drawn at start); mcplan-sim\n"
          "                            --follow-planner N follows only it\n"
          "%s%s",
          mlcm_cli_usage(), mcp_opts_usage());
}

/* Real-time mode: report each refusal plainly and carry on without it. */
static void go_realtime(int prio) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE))
    fprintf(stderr,
            "mcplan-planner: --rt: cannot lock memory (mlockall: %s); "
            "this needs CAP_IPC_LOCK or a larger memlock limit (ulimit -l); "
            "running with pageable memory\n",
            strerror(errno));
  else
    fprintf(stderr, "mcplan-planner: --rt: memory locked\n");
  struct sched_param sp;
  memset(&sp, 0, sizeof sp);
  sp.sched_priority = prio;
  if (sched_setscheduler(0, SCHED_FIFO, &sp))
    fprintf(stderr,
            "mcplan-planner: --rt: SCHED_FIFO priority %d not permitted "
            "(%s); this needs CAP_SYS_NICE or an rtprio limit (ulimit -r); "
            "running under the normal scheduler\n",
            prio, strerror(errno));
  else
    fprintf(stderr, "mcplan-planner: --rt: SCHED_FIFO priority %d\n", prio);
}

/* The daemon's own flags (mlcm_cli_flag_fn). */
typedef struct daemon_flags {
  mlcm_pnode_cfg *cfg;
  int rt, mlock;
  long prio, exit_after;
} daemon_flags;

static int daemon_flag(void *user, int argc, char **argv, int *i, char *err,
                       size_t n) {
  daemon_flags *d = user;
  const char *f = argv[*i];
  const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
  double ms;
  if (!strcmp(f, "--no-deadline")) {
    d->cfg->no_deadline = 1;
  } else if (!strcmp(f, "--no-follow-terrain")) {
    d->cfg->follow_terrain = 0;
  } else if (!strcmp(f, "--ignore-stamps")) {
    d->cfg->ignore_stamps = 1;
  } else if (!strcmp(f, "--portable-only")) {
    d->cfg->portable_only = 1;
  } else if (!strcmp(f, "--mlock")) {
    d->mlock = 1;
  } else if (!strcmp(f, "--rt")) {
    d->rt = 1;
  } else if (!strcmp(f, "--verbose")) {
    d->cfg->verbose = 1;
  } else if (!strcmp(f, "--margin-ms") && v) {
    if (mcp_opts_double(argv[++*i], 0, 1e6, &ms)) goto bad;
    d->cfg->margin = ms / 1e3;
  } else if (!strcmp(f, "--rt-priority") && v) {
    if (mcp_opts_int(argv[++*i], 1, 99, &d->prio)) goto bad;
  } else if (!strcmp(f, "--exit-after") && v) {
    if (mcp_opts_int(argv[++*i], 0, 1000000000, &d->exit_after)) goto bad;
  } else if (!strcmp(f, "--planner-id") && v) {
    long id;
    if (mcp_opts_int(argv[++*i], 1, LONG_MAX, &id)) goto bad;
    d->cfg->planner_id = id;
  } else {
    return 0;
  }
  return 1;
bad:
  snprintf(err, n, "bad value '%s' for %s: expected %s", v, f,
           !strcmp(f, "--rt-priority")  ? "a whole number in [1, 99]"
           : !strcmp(f, "--planner-id") ? "a whole number > 0"
           : !strcmp(f, "--margin-ms")  ? "milliseconds in [0, 1000000]"
                                        : "a whole number of cycles in [0, 1000000000]");
  return MCP_ERR_ARG;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-planner");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  mlcm_pnode_cfg cfg;
  mlcm_pnode_cfg_default(&cfg);
  daemon_flags df = {&cfg, 0, 0, 20, 0};
  char err[512];
  cfg.log = mlcm_log_stderr; /* the node's notes, named; --verbose: a line a cycle */
  cfg.log_user = (void *)"mcplan-planner";
  if (mlcm_cli_parse(&cfg.opts, &cfg.lcm, daemon_flag, &df, argc, argv, err,
                     sizeof err)) {
    fprintf(stderr, "mcplan-planner: %s\n", err);
    return 2;
  }
  if (cfg.opts.help) {
    usage(stdout);
    return 0;
  }
  int rt = df.rt;
  long prio = df.prio, exit_after = df.exit_after;

  lcm_t *lcm = mlcm_cli_open(&cfg.lcm, err, sizeof err);
  if (!lcm) {
    fprintf(stderr, "mcplan-planner: %s\n", err);
    return 1;
  }
  mlcm_pnode *node = mlcm_pnode_create(&cfg, lcm, err, sizeof err);
  if (!node) {
    fprintf(stderr, "mcplan-planner: %s\n", err);
    lcm_destroy(lcm);
    return 2;
  }
  volatile sig_atomic_t *stop = mlcm_cli_stop_on_signals();
  if (rt) go_realtime((int)prio);
  else if (df.mlock)
    mlcm_cli_lock_memory("mcplan-planner");

  const mcp_domain *dom = mlcm_pnode_domain(node);
  const mcp_planner_cfg *pc = mlcm_pnode_planner_cfg(node);
  fprintf(stderr,
          "mcplan-planner: %s %s, horizon %.1f s, budget %.1f s, "
          "deadline %.0f ms; planner id %lld; listening on %s\n",
          dom->name,
          mcp_planner_name(pc->kind), pc->horizon, pc->budget,
          1e3 * pc->deadline, (long long)mlcm_pnode_id(node), cfg.lcm.ch_state);
  int status = 0;
  while (!*stop) {
    int rc = mlcm_pnode_step(node, 0.1);
    if (rc < 0) {
      fprintf(stderr, "mcplan-planner: LCM error\n");
      status = 1;
      break;
    }
    if (exit_after && mlcm_pnode_counts(node)->planned >= exit_after) break;
  }

  const mlcm_pcounts *c = mlcm_pnode_counts(node);
  double met = c->planned ? 100.0 * (c->planned - c->deadline_misses) / c->planned : 100.0;
  double mean_ms = c->planned ? 1e3 * c->wall_sum / c->planned : 0;
  if (cfg.opts.json) {
    printf(
        "{\"planned\": %d, \"deadline_misses\": %d, \"deadlines_met_pct\": %.3f, "
        "\"wall_ms_mean\": %.3f, \"wall_ms_max\": %.3f, \"resent\": %d, "
        "\"from_portable\": %d, \"planner_id\": %lld, \"other_planners\": %d",
        c->planned, c->deadline_misses, met, mean_ms, 1e3 * c->wall_max,
        c->resent, c->from_portable, (long long)mlcm_pnode_id(node), c->other_planners);
    for (int r = 0; r < MLCM_REJ__COUNT; r++)
      printf(", \"rejected_%s\": %d", mlcm_rej_name(MLCM_REJ_OF_SLOT(r)), c->rejected[r]);
    for (int k = 0; k < MLCM_FAULT__COUNT; k++)
      printf(", \"fault_%s\": %d", mlcm_fault_name(k), c->faults[k]);
    printf(
        ", \"preset_flags\": \"%s\", \"estimator\": %d, \"est_cycles\": %d, "
        "\"est_refused\": %d, \"est_base_fixes\": %d, \"est_velocity_fixes\": %d, "
        "\"est_kalman_updates\": %d, \"est_kalman_gated\": %d, \"est_map_fixes\": %d, "
        "\"est_id_updates\": %d, \"est_contact_states\": %d",
        mlcm_pnode_preset_flags(node), mlcm_pnode_estimating(node), c->est_cycles,
        c->est_refused, c->est_base_fixes, c->est_velocity_fixes, c->est_kalman_updates,
        c->est_kalman_gated, c->est_map_fixes, c->est_id_updates, c->est_contact_states);
    puts("}");
  } else {
    printf(
        "mcplan-planner: %d cycles planned, %d deadline misses (%.2f %% met), "
        "wall %.2f ms mean, %.2f ms max; %d repeated states answered\n",
        c->planned, c->deadline_misses, met, mean_ms, 1e3 * c->wall_max,
        c->resent);
    printf("  rejected:");
    for (int r = 0; r < MLCM_REJ__COUNT; r++)
      printf(" %s %d", mlcm_rej_name(MLCM_REJ_OF_SLOT(r)), c->rejected[r]);
    putchar('\n');
    printf("  planner id %lld; %d statuses of other planners heard\n",
           (long long)mlcm_pnode_id(node), c->other_planners);
    if (mlcm_fault_on(&cfg.lcm.fault)) {
      printf("  faults injected:");
      for (int k = 0; k < MLCM_FAULT__COUNT; k++) printf(" %s %d", mlcm_fault_name(k), c->faults[k]);
      putchar('\n');
    }
  }
  fflush(stdout);
  mlcm_pnode_free(node);
  lcm_destroy(lcm);
  return status;
}
