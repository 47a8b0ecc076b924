#include "lcm/cli.h"

#include <lcm/lcm.h>

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

#include "lcm/msg.h"
#include "lcm/plan.h"
#include "mcplan/opts.h"

void mlcm_cli_default(mlcm_cli *c) {
  c->url = NULL;
  c->ch_state = MLCM_CH_STATE;
  c->ch_action = MLCM_CH_ACTION;
  c->ch_status = MLCM_CH_STATUS;
  c->ch_terrain = MLCM_CH_TERRAIN;
  c->ch_plan = MLCM_CH_PLAN;
  memset(&c->fault, 0, sizeof c->fault);
  c->fault.seed = 1;
}

/* --fault-*: probabilities, a delay in ms, a seed. */
static int fault_flag(mlcm_fault_cfg *fc, int argc, char **argv, int *i,
                      char *err, size_t n) {
  static const char *const prob[] = {"--fault-drop", "--fault-dup",
                                     "--fault-reorder", NULL};
  double *pslot[] = {&fc->drop, &fc->dup, &fc->reorder};
  const char *f = argv[*i];
  const char *v = *i + 1 < argc ? argv[*i + 1] : NULL;
  for (int k = 0; prob[k]; k++) {
    if (strcmp(f, prob[k])) continue;
    if (!v || mcp_opts_double(v, 0, 1, pslot[k])) {
      snprintf(err, n, "%s needs a probability in [0, 1]", f);
      return MCP_ERR_ARG;
    }
    ++*i;
    return 1;
  }
  if (!strcmp(f, "--fault-delay-ms")) {
    double ms;
    if (!v || mcp_opts_double(v, 0, 10000, &ms)) {
      snprintf(err, n, "--fault-delay-ms needs milliseconds in [0, 10000]");
      return MCP_ERR_ARG;
    }
    fc->delay = ms / 1e3;
    ++*i;
    return 1;
  }
  if (!strcmp(f, "--fault-seed")) {
    if (!v || mcp_opts_u64(v, &fc->seed)) {
      snprintf(err, n, "--fault-seed needs a whole number in [0, 2^64)");
      return MCP_ERR_ARG;
    }
    ++*i;
    return 1;
  }
  return 0;
}

int mlcm_cli_parse_one(mlcm_cli *c, int argc, char **argv, int *i, char *err,
                       size_t n) {
  static const char *const flags[] = {"--lcm-url", "--ch-state", "--ch-action",
                                      "--ch-status", "--ch-terrain",
                                      "--ch-plan", NULL};
  const char **slots[] = {&c->url, &c->ch_state, &c->ch_action, &c->ch_status,
                          &c->ch_terrain, &c->ch_plan};
  for (int k = 0; flags[k]; k++) {
    if (strcmp(argv[*i], flags[k])) continue;
    if (*i + 1 >= argc || !argv[*i + 1][0]) {
      snprintf(err, n, "%s needs a value", flags[k]);
      return MCP_ERR_ARG;
    }
    *slots[k] = argv[++*i];
    return 1;
  }
  return fault_flag(&c->fault, argc, argv, i, err, n);
}

const char *mlcm_cli_usage(void) {
  return "lcm:\n"
         "  --lcm-url URL             e.g. udpm://239.255.76.67:7667?ttl=0 (LCM default)\n"
         "  --ch-state NAME           state channel (" MLCM_CH_STATE
         ")\n"
         "  --ch-action NAME          action channel (" MLCM_CH_ACTION
         ")\n"
         "  --ch-status NAME          planner status channel (" MLCM_CH_STATUS
         ")\n"
         "  --ch-terrain NAME         terrain channel (" MLCM_CH_TERRAIN
         ")\n"
         "  --ch-plan NAME            the planner's predicted path (" MLCM_CH_PLAN
         ")\n"
         "faults injected on receive (docs/faults.md; all off by default):\n"
         "  --fault-drop P            drop each message with probability P\n"
         "  --fault-delay-ms D        deliver every message D ms late\n"
         "  --fault-dup P             deliver a message twice with probability P\n"
         "  --fault-reorder P         hold a message back behind the next one on\n"
         "                            its channel with probability P\n"
         "  --fault-seed N            seed of the faults' draws (1)\n";
}

void mlcm_log_stderr(void *user, int cycle_line, const char *text) {
  if (cycle_line)
    fprintf(stderr, "%s\n", text);
  else
    fprintf(stderr, "%s: %s\n", (const char *)user, text);
}

void mlcm_log_vsay(mlcm_log_fn log, void *user, int cycle_line, const char *fmt, va_list ap) {
  if (!log) return;
  char line[512];
  vsnprintf(line, sizeof line, fmt, ap);
  log(user, cycle_line, line);
}

lcm_t *mlcm_cli_open(const mlcm_cli *c, char *why, size_t n) {
  lcm_t *lcm = lcm_create(c->url);
  if (!lcm)
    snprintf(why, n,
             "cannot open LCM (%s); on a machine without a "
             "multicast route try: ip route add 224.0.0.0/4 dev lo",
             c->url ? c->url : "default URL");
  return lcm;
}

typedef struct cli_own {
  mlcm_cli *c;
  mlcm_cli_flag_fn own;
  void *user;
} cli_own;

/* After the shared flags: the LCM ones, then the program's own. */
static int cli_flag(void *user, int argc, char **argv, int *i, char *err, size_t n) {
  cli_own *x = user;
  int rc = mlcm_cli_parse_one(x->c, argc, argv, i, err, n);
  if (rc == 0 && x->own) rc = x->own(x->user, argc, argv, i, err, n);
  return rc;
}

int mlcm_cli_parse(mcp_opts *opts, mlcm_cli *c, mlcm_cli_flag_fn own,
                   void *user, int argc, char **argv, char *err, size_t n) {
  cli_own x = {c, own, user};
  return mcp_opts_parse(opts, cli_flag, &x, argc, argv, err, n);
}

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig) {
  (void)sig;
  stop_flag = 1;
}

volatile sig_atomic_t *mlcm_cli_stop_on_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  return &stop_flag;
}

void mlcm_cli_lock_memory(const char *program) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE))
    fprintf(stderr,
            "%s: --mlock: cannot lock memory (mlockall: %s); "
            "running with pageable memory\n",
            program, strerror(errno));
}
