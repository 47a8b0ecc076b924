/* mcplan-experiment: trials over a grid of configurations, one CSV row per
 * trial, a summary with 95 % intervals; workers, shards, resume, merge. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"

static void usage(FILE *f) {
  fputs(
      "usage: mcplan-experiment --out FILE.csv [grid] [run flags]\n"
      "       mcplan-experiment --merge OUT.csv IN1.csv IN2.csv ...\n"
      "       mcplan-experiment --report FILE.csv [--summary S.csv] [--summary-md S.md]\n"
      "Runs --trials trials (30 s each, or until a fall) of every configuration\n"
      "of the grid. Trial i walks the same terrain with the same seeds under\n"
      "every configuration. One row per trial is appended to --out as it\n"
      "finishes; a summary per configuration goes to stdout.\n\n"
      "grid (comma-separated lists):\n"
      "  --planner LIST      blind,uct,mcds (blind); mcds-noseed: MCDS without\n"
      "                      last cycle's plan (an ablation)\n"
      "  --horizon LIST      lookahead, s, each in [0.3, 19.2] (3)\n"
      "  --budget LIST       simulated s per 0.3 s cycle (30)\n"
      "  --noise LIST        velocity noise sigma per simulator call, m/s (0)\n"
      "  --cp LIST           UCB1 constant (the planner's default)\n"
      "  --terrain LIST      biped2d: flat|steps|gaps, cassie: flat|course|field\n"
      "                      (the domain's default: gaps, course)\n"
      "  (the blind walker runs once per terrain and noise: it has no horizon)\n"
      "run:\n"
      "  --domain NAME       biped2d|cassie (biped2d)\n"
      "  --model FILE        cassie MJCF\n"
      "  --duration S        seconds per trial (30)\n"
      "  --trials N          trials per configuration (10)\n"
      "  --seed N            base seed of the trial seeds (1)\n"
      "  --out FILE.csv      results, one row per trial (required)\n"
      "  --resume            carry on a results file: skip trials already there\n"
      "  -j, --jobs N        worker processes (1)\n"
      "  --shard K/N         run only slice K of N (1 <= K <= N) of the trials\n"
      "  --summary FILE.csv  the summary as CSV too\n"
      "  --summary-md FILE   the summary as a Markdown table\n"
      "  --quiet             no progress line on stderr\n"
      "Exit status: 0 done, 1 a trial or a write failed, 2 bad input or a bad\n"
      "results file (which is then left as it was).\n",
      f);
}

static int fail(const char *msg, const char *arg) {
  fprintf(stderr, "mcplan-experiment: %s%s%s\n", msg, arg ? " " : "",
          arg ? arg : "");
  return 2;
}

/* Split a comma-separated list in place. Returns the count, or -1 with a
 * message for an empty list or an empty item. */
static int split(const char *arg, char **items, int max, const char *flag) {
  /* Lists are cut up in a copy: argv stays as given (ps shows it). The
   * items live until exit, so the copies come from static storage. */
  static char pool[16384];
  static size_t used;
  size_t len = strlen(arg) + 1;
  if (len > sizeof pool - used) {
    fprintf(stderr, "mcplan-experiment: %s: list too long\n", flag);
    return -1;
  }
  char *s = memcpy(pool + used, arg, len);
  used += len;
  int n = 0;
  if (!*s) {
    fprintf(stderr, "mcplan-experiment: %s: empty list\n", flag);
    return -1;
  }
  for (char *p = s;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    if (!*p) {
      fprintf(stderr, "mcplan-experiment: %s: empty item in list\n", flag);
      return -1;
    }
    if (n == max) {
      fprintf(stderr, "mcplan-experiment: %s: more than %d values\n", flag,
              max);
      return -1;
    }
    items[n++] = p;
    if (!comma) break;
    p = comma + 1;
  }
  return n;
}

static int num_list(const char *s, const char *flag, double lo, double hi,
                    const char *want, double *out, int *n_out) {
  char *items[MCP_EXP_MAX_LIST];
  int n = split(s, items, MCP_EXP_MAX_LIST, flag);
  if (n < 0) return -1;
  for (int k = 0; k < n; k++) {
    if (mcp_opts_double(items[k], lo, hi, &out[k])) {
      fprintf(stderr, "mcplan-experiment: bad value '%s' in %s: expected %s\n",
              items[k], flag, want);
      return -1;
    }
    for (int j = 0; j < k; j++)
      if (out[j] == out[k]) {
        fprintf(stderr, "mcplan-experiment: %s: '%s' given twice\n", flag,
                items[k]);
        return -1;
      }
  }
  *n_out = n;
  return 0;
}

int main(int argc, char **argv) {
  mcp_exp_spec s;
  mcp_exp_spec_default(&s);
  mcp_opts o;
  mcp_opts_default(&o);
  o.episode.duration = s.duration;
  const char *merge_out = NULL, *report = NULL;
  char err[512];
  int i = 1;
  for (; i < argc; i++) {
    const char *f = argv[i];
    if (!strcmp(f, "--help") || !strcmp(f, "-h")) {
      usage(stdout);
      return 0;
    }
    if (!strcmp(f, "--resume")) { s.resume = 1; continue; }
    if (!strcmp(f, "--quiet")) { s.progress = 0; continue; }
    /* Flags with a value. */
    static const char *const own[] = {
        "--planner", "--horizon", "--budget", "--noise", "--cp", "--terrain",
        "--trials", "--out", "-j", "--jobs", "--shard", "--summary",
        "--summary-md", "--merge", "--report", NULL};
    int mine = 0;
    for (int k = 0; own[k]; k++) mine |= !strcmp(f, own[k]);
    if (!mine) {
      static const char *const shared[] = {"--domain", "--model", "--duration",
                                           "--seed", NULL};
      int ok = 0;
      for (int k = 0; shared[k]; k++) ok |= !strcmp(f, shared[k]);
      if (!ok) return fail("unknown flag (see --help):", f);
      int rc = mcp_opts_parse_one(&o, argc, argv, &i, err, sizeof err);
      if (rc < 0) return fail(err, NULL);
      continue;
    }
    if (i + 1 >= argc) return fail("a value is missing after", f);
    const char *v = argv[++i];
    long l;
    if (!strcmp(f, "--planner")) {
      char *items[MCP_EXP_MAX_LIST];
      int n = split(v, items, MCP_EXP_MAX_LIST, f);
      if (n < 0) return 2;
      for (int k = 0; k < n; k++) {
        mcp_planner_kind kind;
        int no_seed;
        if (mcp_exp_planner_parse(items[k], &kind, &no_seed)) {
          fprintf(stderr,
                  "mcplan-experiment: unknown planner '%s' (blind, uct, "
                  "mcds or mcds-noseed)\n",
                  items[k]);
          return 2;
        }
        for (int j = 0; j < k; j++)
          if (s.planners[j] == kind && s.planner_no_seed[j] == no_seed)
            return fail("--planner: given twice:", items[k]);
        s.planners[k] = kind;
        s.planner_no_seed[k] = no_seed;
      }
      s.n_planners = n;
    } else if (!strcmp(f, "--horizon")) {
      if (num_list(v, f, 0.3, 0.3 * MCP_MAX_PLAN, "seconds in [0.3, 19.2]",
                   s.horizons, &s.n_horizons))
        return 2;
    } else if (!strcmp(f, "--budget")) {
      if (num_list(v, f, 1e-6, 1e6, "simulated seconds per cycle, > 0",
                   s.budgets, &s.n_budgets))
        return 2;
    } else if (!strcmp(f, "--noise")) {
      if (num_list(v, f, 0, 100, "a standard deviation >= 0 (m/s)", s.noises,
                   &s.n_noises))
        return 2;
    } else if (!strcmp(f, "--cp")) {
      if (num_list(v, f, 0, 1e9, "a number >= 0", s.cps, &s.n_cps)) return 2;
    } else if (!strcmp(f, "--terrain")) {
      char *items[MCP_EXP_MAX_LIST];
      int n = split(v, items, MCP_EXP_MAX_LIST, f);
      if (n < 0) return 2;
      for (int k = 0; k < n; k++) {
        for (int j = 0; j < k; j++)
          if (!strcmp(items[j], items[k]))
            return fail("--terrain: given twice:", items[k]);
        s.terrains[k] = items[k];
      }
      s.n_terrains = n;
    } else if (!strcmp(f, "--trials")) {
      if (mcp_opts_int(v, 1, 100000000, &l))
        return fail("--trials: expected a count >= 1, got", v);
      s.trials = l;
    } else if (!strcmp(f, "--out")) {
      s.out = v;
    } else if (!strcmp(f, "-j") || !strcmp(f, "--jobs")) {
      if (mcp_opts_int(v, 1, 256, &l))
        return fail("-j: expected 1 to 256 workers, got", v);
      s.jobs = (int)l;
    } else if (!strcmp(f, "--shard")) {
      long k, n;
      char a[32], b[32];
      const char *slash = strchr(v, '/');
      size_t la = slash ? (size_t)(slash - v) : 0;
      if (!slash || la >= sizeof a || strlen(slash + 1) >= sizeof b)
        return fail("--shard: expected K/N, got", v);
      memcpy(a, v, la);
      a[la] = '\0';
      strcpy(b, slash + 1);
      if (mcp_opts_int(b, 1, 1000000, &n) || mcp_opts_int(a, 1, n, &k))
        return fail("--shard: expected K/N with 1 <= K <= N, got", v);
      s.shard_k = (int)k - 1;
      s.shard_n = (int)n;
    } else if (!strcmp(f, "--summary")) {
      s.summary_csv = v;
    } else if (!strcmp(f, "--summary-md")) {
      s.summary_md = v;
    } else if (!strcmp(f, "--merge")) {
      merge_out = v;
      i++;
      break; /* the rest are input files */
    } else if (!strcmp(f, "--report")) {
      report = v;
    }
  }
  if (merge_out) {
    if (i >= argc) return fail("--merge OUT.csv needs input files", NULL);
    if (mcp_exp_merge(merge_out, (const char *const *)&argv[i], argc - i, err,
                      sizeof err))
      return fail(err, NULL);
    return mcp_exp_report(&s, merge_out);
  }
  if (report) return mcp_exp_report(&s, report);
  s.domain = o.world.domain;
  s.model = o.world.model;
  s.duration = o.episode.duration;
  s.seed = o.seed;
  return mcp_exp_run(&s);
}
