/* mcplan-experiment: trials over a grid of configurations, one CSV row per
 * trial, a summary with 95 % intervals; workers, shards, resume, merge. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"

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
      "  --planner LIST      blind,uct,mcds,sampling (blind); mcds-noseed: MCDS\n"
      "                      without last cycle's plan (an ablation); uct-visits,\n"
      "                      uct-best: UCT choosing by visits / the best plan;\n"
      "                      uct-reroot: UCT keeping its chosen subtree;\n"
      "                      mcds-tree: MCDS with its noise samples in the tree\n"
      "  --noise-samples LIST  plans scored under K noise samples (0 = the\n"
      "                      deterministic model), the world's noise as model\n"
      "  --horizon LIST      lookahead, s, each in [0.3, 19.2] (3)\n"
      "  --budget LIST       simulated s per 0.3 s cycle (30)\n"
      "  --noise LIST        velocity noise sigma per simulator call, m/s (0)\n"
      "  --cp LIST           UCB1 constant (the planner's default)\n"
      "  --dgen LIST         MCDS generators: uniform,hazard,learned (uniform)\n"
      "  --reuse LIST        MCDS reuse of last cycle's plan states: 0,1 (0)\n"
      "  --fall-tau LIST     a fall predicted t s ahead costs exp(-t/tau) of the\n"
      "                      paper's penalty, s (0 = off, the paper's)\n"
      "  --terrain LIST      biped2d: flat|steps|gaps, cassie: flat|course|field|weave\n"
      "                      (the domain's default: gaps, course)\n"
      "  --terrain-file PATH every trial on this terrain file (named after it)\n"
      "  (the blind walker runs once per terrain and noise: it has no horizon)\n"
      "imperfect model (lists; in process the world walks the truth):\n"
      "  --preset LIST       paper,robot: robot stands for the settings we\n"
      "                      recommend (docs/results/imperfect.md; mcplan-run\n"
      "                      --preset robot --json prints them) for the axes\n"
      "                      not given here (paper)\n"
      "  --terrain-error LIST  m of map error, N(0, SIGMA) per edge, height and box\n"
      "                      centre, drawn once a trial (0)\n"
      "  --terrain-error-fresh  the map error drawn anew every cycle\n"
      "  --state-error-pos LIST  m (rad) of estimate error on the floating base (0)\n"
      "  --state-error-vel LIST  m/s (rad/s) on its velocity (0)\n"
      "  --model-error LIST  the world's parameters scaled by U[1-F, 1+F] (0)\n"
      "  --ground-fix LIST   0,1: the map under the feet on the ground corrected (0)\n"
      "  --world-model FILE  cassie: the world's MJCF (rows name it by its file)\n"
      "  --world-samples LIST  robust: re-check plans on K worlds drawn each cycle\n"
      "                      from the error model (0)\n"
      "  --noise-share LIST  the budget's share for those re-checks (0.1)\n"
      "  --map-fusion LIST   0,1: with a fresh map error, the planner's map is the\n"
      "                      mean of every map measured so far (0)\n"
      "  --edge-margin LIST  m: gap edges moved inward on the planner's map (0)\n"
      "  --contact-base 0|1  the state estimate's base moved so the stance feet\n"
      "                      rest on the planner's ground (0; one value)\n"
      "  --leg-velocity 0|1  its velocity from the stance leg's kinematics (0)\n"
      "  --state-filter A    its base pulled A toward the model's prediction (0)\n"
      "  --state-filter-axes LIST  the coordinates filtered: x,z,pitch,vx,vz,w (all)\n"
      "  --state-kalman Q    a Kalman filter on its base, model error Q x report's (0)\n"
      "  --state-kalman-bias QB  and bias states in it, random walk QB x report's\n"
      "                      (0; not a column of the results file: one value a file)\n"
      "  --model-id LIST     robust: K hypotheses of the parameters identified (0)\n"
      "  --model-id-sigma LIST  m: their prediction error scale (0 = 0.002)\n",
      f);
  /* Two strings: one would pass the 4095 characters C requires compilers
   * to take. */
  fputs(
      "  --state-kalman-gate LIST  with the Kalman filter: a report further from its\n"
      "                      prediction than G (chi-square, six coordinates; 22.5 is\n"
      "                      1 in 1000) restarts it from the report (0 = off)\n"
      "  --model-id-grid LIST  with the Kalman filter: G values a parameter (2 to 9)\n"
      "                      on a grid weighed by its innovations, the planner's model\n"
      "                      their posterior mean (0 = off; not with --model-id)\n"
      "  --model-id-params P the parameters on that grid: P is one set for every\n"
      "                      configuration (not a list of sets), e.g. 1,3 (1 body\n"
      "                      mass, 3 leg length stiffness: the default); the column\n"
      "                      model_id_params holds its mask (bit k: parameter k+1)\n"
      "  (gate and grid run only where there is a Kalman filter: --state-kalman or\n"
      "  the robot preset with a state error; the others run once, with 0)\n"
      "  --foot-fusion LIST  0,1: the top under a felt foot fused from the map and the\n"
      "                      reports' foot heights (biped2d; only with a position and\n"
      "                      a map error, the others run once with 0; the robot\n"
      "                      preset's with both)\n"
      "  --margin-shrink LIST  0,1: with --map-fusion, the margin over sqrt(maps fused)\n"
      "                      (only with fusion and a margin, the others run once with\n"
      "                      0; the robot preset's on Cassie with a fresh map error)\n"
      "run:\n"
      "  --domain NAME       biped2d|cassie (biped2d)\n"
      "  --model FILE        cassie MJCF\n"
      "  --dgen-model FILE   model of --dgen learned (models/dgen-learned.txt)\n"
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

/* Split a comma-separated list in place. Returns the count, or MCP_ERR_ARG
 * with a message for an empty list or an empty item. */
static int split(const char *arg, char **items, int max, const char *flag) {
  /* Lists are cut up in a copy: argv stays as given (ps shows it). The
   * items live until exit, so the copies come from static storage. */
  static char pool[16384];
  static size_t used;
  size_t len = strlen(arg) + 1;
  if (len > sizeof pool - used) {
    fprintf(stderr, "mcplan-experiment: %s: list too long\n", flag);
    return MCP_ERR_ARG;
  }
  char *s = memcpy(pool + used, arg, len);
  used += len;
  int n = 0;
  if (!*s) {
    fprintf(stderr, "mcplan-experiment: %s: empty list\n", flag);
    return MCP_ERR_ARG;
  }
  for (char *p = s;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    if (!*p) {
      fprintf(stderr, "mcplan-experiment: %s: empty item in list\n", flag);
      return MCP_ERR_ARG;
    }
    if (n == max) {
      fprintf(stderr, "mcplan-experiment: %s: more than %d values\n", flag,
              max);
      return MCP_ERR_ARG;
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
  if (n < 0) return MCP_ERR_ARG;
  for (int k = 0; k < n; k++) {
    if (mcp_opts_double(items[k], lo, hi, &out[k])) {
      fprintf(stderr, "mcplan-experiment: bad value '%s' in %s: expected %s in [%.10g, %.10g]\n",
              items[k], flag, want, lo, hi);
      return MCP_ERR_ARG;
    }
    for (int j = 0; j < k; j++)
      if (out[j] == out[k]) {
        fprintf(stderr, "mcplan-experiment: %s: '%s' given twice\n", flag,
                items[k]);
        return MCP_ERR_ARG;
      }
  }
  *n_out = n;
  return 0;
}

/* A list of sample counts: whole numbers in [0, MCP_MAX_SAMPLES]. 0, or
 * MCP_ERR_ARG after saying why. */
static int count_list(const char *s, const char *flag, int *out, int *n_out) {
  double ks[MCP_EXP_MAX_LIST];
  if (num_list(s, flag, 0, MCP_MAX_SAMPLES, "sample counts in [0, 32]", ks, n_out)) return MCP_ERR_ARG;
  for (int k = 0; k < *n_out; k++) {
    if (ks[k] != (double)(int)ks[k]) {
      fprintf(stderr, "mcplan-experiment: %s: not a whole number: %s\n", flag, s);
      return MCP_ERR_ARG;
    }
    out[k] = (int)ks[k];
  }
  return 0;
}

/* One flag's value parsed by the shared flag table into `t` (mcplan-run's
 * bounds and messages). 1, or 0 with the reason in err. */
static int table_parse(const char *flag, const char *v, mcp_opts *t, char *err, size_t n) {
  mcp_opts_default(t);
  int j = 0;
  char *fv[2] = {(char *)flag, (char *)v};
  return mcp_opts_parse_one(t, 2, fv, &j, err, n) == 1;
}

/* A list whose every item the shared flag table parses (mcplan-run's
 * bounds and messages): --state-kalman-gate's bounds, --model-id-grid's
 * whole numbers. 0, or MCP_ERR_ARG after saying why. */
static int table_list(const char *flag, const char *s, double *out, int *n_out) {
  char *items[MCP_EXP_MAX_LIST];
  int n = split(s, items, MCP_EXP_MAX_LIST, flag);
  if (n < 0) return MCP_ERR_ARG;
  int grid = !strcmp(flag, "--model-id-grid");
  for (int k = 0; k < n; k++) {
    mcp_opts t;
    char err[512];
    if (!table_parse(flag, items[k], &t, err, sizeof err)) {
      fprintf(stderr, "mcplan-experiment: %s\n", err);
      return MCP_ERR_ARG;
    }
    out[k] = grid ? (double)t.view.model_id_grid : t.view.state_kalman_gate;
    for (int i = 0; i < k; i++)
      if (out[i] == out[k]) {
        fprintf(stderr, "mcplan-experiment: %s: '%s' given twice\n", flag, items[k]);
        return MCP_ERR_ARG;
      }
  }
  *n_out = n;
  return 0;
}

/* The progress line: a live line on a terminal, a line every 30 s in a
 * log. */
typedef struct progress {
  int on, tty;
  double t0, last;
} progress;

static void fmt_time(char *buf, size_t n, double s) {
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, n, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
  else
    snprintf(buf, n, "%lds", t);
}

static void on_progress(void *user, long done, long total, long earlier,
                        int final) {
  progress *pg = user;
  if (!pg->on || (!final && total == 0)) return;
  if (total == 0) {
    fprintf(stderr, "mcplan-experiment: nothing to run (%ld trials done before)\n",
            earlier);
    return;
  }
  double now = mcp_clock_monotonic_now(NULL);
  if (!final && !pg->tty && now - pg->last < 30.0) return;
  pg->last = now;
  char el[32], eta[32];
  fmt_time(el, sizeof el, now - pg->t0);
  if (done > 0 && done < total)
    fmt_time(eta, sizeof eta,
             (now - pg->t0) / (double)done * (double)(total - done));
  else
    snprintf(eta, sizeof eta, done ? "0s" : "?");
  fprintf(stderr, "%smcplan-experiment: %ld/%ld trials", pg->tty ? "\r" : "",
          done, total);
  if (earlier) fprintf(stderr, " (+%ld done before)", earlier);
  fprintf(stderr, ", %s elapsed, about %s left%s", el, eta,
          pg->tty ? "\033[K" : "\n");
  if (final && pg->tty) fputc('\n', stderr);
  fflush(stderr);
}

static void on_note(void *user, const char *text) {
  (void)user;
  fprintf(stderr, "mcplan-experiment: %s\n", text);
}

/* The summary on stdout and into the summary files. 0, or 1 when a file
 * cannot be written. */
static int summarize(const mcp_exp_rows *rows, const char *csv,
                     const char *md) {
  mcp_exp_summary *sum;
  long m = mcp_exp_summarize(rows, &sum);
  if (m < 0) {
    fprintf(stderr, "mcplan-experiment: out of memory\n");
    return 1;
  }
  int rc = 0;
  mcp_exp_summary_print(stdout, sum, m);
  const char *paths[2] = {csv, md};
  for (int k = 0; k < 2; k++) {
    if (!paths[k]) continue;
    FILE *f = fopen(paths[k], "w");
    if (!f) {
      fprintf(stderr, "mcplan-experiment: cannot write %s: %s\n", paths[k],
              strerror(errno));
      rc = 1;
      continue;
    }
    if (k == 0) mcp_exp_summary_csv(f, sum, m);
    else mcp_exp_summary_md(f, sum, m);
    if (fclose(f)) rc = 1;
  }
  free(sum);
  return rc;
}

/* --report: summarize an existing results file. 0, 2 for a bad file, 1 if
 * a summary cannot be written. */
static int report(const char *path, const char *csv, const char *md) {
  mcp_exp_rows rows = {0};
  long partial;
  char why[512];
  if (mcp_exp_load(path, &rows, &partial, why, sizeof why)) {
    fprintf(stderr, "mcplan-experiment: %s\n", why);
    mcp_exp_rows_free(&rows);
    return 2;
  }
  if (partial >= 0)
    fprintf(stderr, "mcplan-experiment: %s: ignoring a cut-off last line\n",
            path);
  long dup;
  if (mcp_exp_rows_sort(&rows, &dup)) {
    fprintf(stderr, "mcplan-experiment: %s: trial %ld appears twice\n", path,
            rows.v[dup].trial);
    mcp_exp_rows_free(&rows);
    return 2;
  }
  int rc = summarize(&rows, csv, md);
  mcp_exp_rows_free(&rows);
  return rc;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-experiment");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  mcp_exp_spec s;
  mcp_exp_spec_default(&s);
  mcp_opts o;
  mcp_opts_default(&o);
  o.episode.duration = s.duration;
  const char *merge_out = NULL, *report_in = NULL;
  const char *summary_csv = NULL, *summary_md = NULL;
  int quiet = 0;
  char err[512];
  int i = 1;
  for (; i < argc; i++) {
    const char *f = argv[i];
    if (!strcmp(f, "--help") || !strcmp(f, "-h")) {
      usage(stdout);
      return 0;
    }
    if (!strcmp(f, "--resume")) {
      s.resume = 1;
      continue;
    }
    if (!strcmp(f, "--terrain-error-fresh")) {
      s.terrain_fresh = 1;
      continue;
    }
    if (!strcmp(f, "--quiet")) {
      quiet = 1;
      continue;
    }
    /* Flags with a value. */
    static const char *const own[] = {
        "--planner", "--horizon", "--budget", "--noise", "--cp", "--terrain",
        "--trials", "--out", "-j", "--jobs", "--shard", "--summary",
        "--summary-md", "--merge", "--report", "--noise-samples", "--dgen",
        "--reuse", "--fall-tau", "--preset", "--terrain-error", "--state-error-pos",
        "--state-error-vel", "--model-error", "--ground-fix", "--world-model", "--world-samples",
        "--noise-share", "--map-fusion", "--edge-margin", "--contact-base", "--leg-velocity",
        "--state-filter", "--state-filter-axes", "--state-kalman", "--state-kalman-bias", "--model-id",
        "--model-id-sigma", "--state-kalman-gate", "--model-id-grid", "--model-id-params",
        "--foot-fusion", "--margin-shrink", NULL};
    int mine = 0;
    for (int k = 0; own[k]; k++) mine |= !strcmp(f, own[k]);
    if (!mine) {
      static const char *const shared[] = {"--domain", "--model", "--duration",
                                           "--seed", "--dgen-model", "--terrain-file",
                                           NULL};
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
        mcp_exp_config pc;
        memset(&pc, 0, sizeof pc);
        if (mcp_exp_planner_parse_cfg(items[k], &pc)) {
          fprintf(stderr,
                  "mcplan-experiment: unknown planner '%s' (blind, uct, "
                  "uct-visits, uct-best, uct-reroot, mcds, mcds-noseed, "
                  "mcds-tree or sampling)\n",
                  items[k]);
          return 2;
        }
        for (int j = 0; j < k; j++)
          if (s.planners[j] == pc.planner && s.planner_no_seed[j] == pc.no_seed &&
              s.planner_uct_choice[j] == pc.uct_choice &&
              s.planner_reroot[j] == pc.reroot &&
              s.planner_noise_tree[j] == pc.noise_tree)
            return fail("--planner: given twice:", items[k]);
        s.planners[k] = pc.planner;
        s.planner_no_seed[k] = pc.no_seed;
        s.planner_uct_choice[k] = pc.uct_choice;
        s.planner_reroot[k] = pc.reroot;
        s.planner_noise_tree[k] = pc.noise_tree;
      }
      s.n_planners = n;
    } else if (!strcmp(f, "--dgen")) {
      char *items[MCP_EXP_MAX_LIST];
      int n = split(v, items, MCP_EXP_MAX_LIST, f);
      if (n < 0) return 2;
      if (n > MCP_MAX_LIST_DGEN) return fail("--dgen: a generator given twice:", v);
      for (int k = 0; k < n; k++) {
        int g = mcp_dgen_kind_parse(items[k]);
        if (g < 0) {
          fprintf(stderr,
                  "mcplan-experiment: --dgen: unknown generator '%s' "
                  "(uniform, hazard or learned)\n",
                  items[k]);
          return 2;
        }
        for (int j = 0; j < k; j++)
          if ((int)s.dgens[j] == g) return fail("--dgen: given twice:", items[k]);
        s.dgens[k] = (mcp_dgen_kind)g;
      }
      s.n_dgens = n;
      s.given |= 1u << MCP_EXP_GIVEN_DGEN;
    } else if (!strcmp(f, "--reuse")) {
      char *items[MCP_EXP_MAX_LIST];
      int n = split(v, items, MCP_EXP_MAX_LIST, f);
      if (n < 0) return 2;
      if (n > 2) return fail("--reuse: 0, 1 or 0,1, not", v);
      for (int k = 0; k < n; k++) {
        if (strcmp(items[k], "0") && strcmp(items[k], "1")) {
          fprintf(stderr, "mcplan-experiment: --reuse: '%s' is not 0 or 1\n",
                  items[k]);
          return 2;
        }
        s.reuses[k] = items[k][0] == '1';
        if (k == 1 && s.reuses[0] == s.reuses[1])
          return fail("--reuse: given twice:", items[k]);
      }
      s.n_reuses = n;
      s.given |= 1u << MCP_EXP_GIVEN_REUSE;
    } else if (!strcmp(f, "--preset") || !strcmp(f, "--ground-fix") ||
               !strcmp(f, "--map-fusion") || !strcmp(f, "--foot-fusion") ||
               !strcmp(f, "--margin-shrink")) {
      /* Two-valued lists: presets by name, the fix and the fusions as 0/1. */
      int preset = !strcmp(f, "--preset"), fusion = !strcmp(f, "--map-fusion");
      int feet = !strcmp(f, "--foot-fusion"), shrink = !strcmp(f, "--margin-shrink");
      char *items[MCP_EXP_MAX_LIST];
      int n = split(v, items, MCP_EXP_MAX_LIST, f);
      if (n < 0) return 2;
      if (n > 2) {
        fprintf(stderr, "mcplan-experiment: %s: %s, not %s\n", f,
                preset ? "paper, robot or both" : "0, 1 or 0,1", v);
        return 2;
      }
      int *dst = preset ? s.presets : fusion ? s.map_fusions
                                  : feet     ? s.foot_fusions
                                  : shrink   ? s.margin_shrinks
                                             : s.ground_fixes;
      for (int k = 0; k < n; k++) {
        int x = preset                   ? mcp_exp_preset_parse(items[k])
                : !strcmp(items[k], "0") ? 0
                : !strcmp(items[k], "1") ? 1
                                         : -1;
        if (x < 0) {
          fprintf(stderr, "mcplan-experiment: %s: '%s' is not %s\n", f, items[k],
                  preset ? "paper or robot" : "0 or 1");
          return 2;
        }
        if (k == 1 && dst[0] == x) {
          fprintf(stderr, "mcplan-experiment: %s: '%s' given twice\n", f, items[k]);
          return 2;
        }
        dst[k] = x;
      }
      if (preset) s.n_presets = n;
      else if (fusion) s.n_map_fusions = n, s.given |= 1u << MCP_EXP_GIVEN_MAP_FUSION;
      else if (feet) s.n_foot_fusions = n, s.given |= 1u << MCP_EXP_GIVEN_FOOT_FUSION;
      else if (shrink) s.n_margin_shrinks = n, s.given |= 1u << MCP_EXP_GIVEN_MARGIN_SHRINK;
      else s.n_ground_fixes = n, s.given |= 1u << MCP_EXP_GIVEN_GROUND_FIX;
    } else if (!strcmp(f, "--world-samples")) {
      if (count_list(v, f, s.world_samples, &s.n_world_samples)) return 2;
      s.given |= 1u << MCP_EXP_GIVEN_WORLD_SAMPLES;
    } else if (!strcmp(f, "--contact-base") || !strcmp(f, "--leg-velocity")) {
      /* One value for every configuration (not a grid axis). */
      int cb = !strcmp(f, "--contact-base");
      if (strcmp(v, "0") && strcmp(v, "1")) return fail("0 or 1, not", v);
      *(cb ? &s.contact_base : &s.leg_velocity) = v[0] == '1';
      s.given |= 1u << (cb ? MCP_EXP_GIVEN_CONTACT_BASE : MCP_EXP_GIVEN_LEG_VELOCITY);
    } else if (!strcmp(f, "--state-filter") || !strcmp(f, "--state-filter-axes") ||
               !strcmp(f, "--state-kalman") || !strcmp(f, "--state-kalman-bias")) {
      /* Parsed by the shared table (the same bounds and names as mcplan-run). */
      mcp_opts t;
      if (!table_parse(f, v, &t, err, sizeof err)) return fail(err, NULL);
      if (!strcmp(f, "--state-filter")) {
        s.state_filter = t.view.state_filter;
        s.given |= 1u << MCP_EXP_GIVEN_STATE_FILTER;
      } else if (!strcmp(f, "--state-kalman")) {
        s.state_kalman = t.view.state_kalman;
        s.given |= 1u << MCP_EXP_GIVEN_STATE_KALMAN;
      } else if (!strcmp(f, "--state-kalman-bias")) {
        s.state_kalman_bias = t.view.state_kalman_bias;
      } else {
        s.state_filter_axes = (int)t.view.state_filter_axes;
      }
    } else if (!strcmp(f, "--state-kalman-gate")) {
      if (table_list(f, v, s.kalman_gates, &s.n_kalman_gates)) return 2;
      s.given |= 1u << MCP_EXP_GIVEN_STATE_KALMAN_GATE;
    } else if (!strcmp(f, "--model-id-grid")) {
      double gs[MCP_EXP_MAX_LIST];
      if (table_list(f, v, gs, &s.n_model_id_grids)) return 2;
      for (int k = 0; k < s.n_model_id_grids; k++) s.model_id_grids[k] = (int)gs[k];
      s.given |= 1u << MCP_EXP_GIVEN_MODEL_ID_GRID;
    } else if (!strcmp(f, "--model-id-params")) {
      /* One set (the table's own list syntax: a list of sets would need a
       * second separator). */
      mcp_opts t;
      if (!table_parse(f, v, &t, err, sizeof err)) return fail(err, NULL);
      s.model_id_params = t.view.model_id_params;
      s.given |= 1u << MCP_EXP_GIVEN_MODEL_ID_PARAMS;
    } else if (!strcmp(f, "--model-id")) {
      double ks[MCP_EXP_MAX_LIST];
      if (num_list(v, f, 0, 64, "hypothesis counts in [0, 64]", ks, &s.n_model_ids)) return 2;
      for (int k = 0; k < s.n_model_ids; k++) {
        if (ks[k] != (double)(int)ks[k]) return fail("--model-id: not a whole number:", v);
        s.model_ids[k] = (int)ks[k];
      }
      s.given |= 1u << MCP_EXP_GIVEN_MODEL_ID;
    } else if (!strcmp(f, "--model-id-sigma")) {
      if (num_list(v, f, 0, 1, "metres", s.model_id_sigmas, &s.n_model_id_sigmas)) return 2;
      s.given |= 1u << MCP_EXP_GIVEN_MODEL_ID_SIGMA;
    } else if (!strcmp(f, "--edge-margin")) {
      if (num_list(v, f, 0, 0.2, "metres", s.edge_margins, &s.n_edge_margins)) return 2;
      s.given |= 1u << MCP_EXP_GIVEN_EDGE_MARGIN;
    } else if (!strcmp(f, "--noise-share")) {
      if (num_list(v, f, 0.01, 0.99, "a share of the budget", s.noise_shares, &s.n_noise_shares))
        return 2;
      s.given |= 1u << MCP_EXP_GIVEN_NOISE_SHARE;
    } else if (!strcmp(f, "--terrain-error")) {
      if (num_list(v, f, 0, 1, "metres", s.terrain_errors, &s.n_terrain_errors)) return 2;
    } else if (!strcmp(f, "--state-error-pos")) {
      if (num_list(v, f, 0, 1, "metres (radians)", s.state_pos, &s.n_state_pos)) return 2;
    } else if (!strcmp(f, "--state-error-vel")) {
      if (num_list(v, f, 0, 10, "m/s (rad/s)", s.state_vel, &s.n_state_vel)) return 2;
    } else if (!strcmp(f, "--model-error")) {
      if (num_list(v, f, 0, 0.9, "a fraction", s.model_errors, &s.n_model_errors)) return 2;
    } else if (!strcmp(f, "--world-model")) {
      /* Rows name the world's model by its file: models/menagerie/cassie.xml
       * is "cassie" of folder "menagerie", written "menagerie-cassie". */
      s.world_model = v;
      const char *base = strrchr(v, '/');
      const char *file = base ? base + 1 : v;
      const char *dir = v;
      size_t dl = 0;
      if (base) {
        const char *prev = base;
        while (prev > v && prev[-1] != '/') prev--;
        dir = prev;
        dl = (size_t)(base - prev);
      }
      size_t fl = strcspn(file, ".");
      if (dl) snprintf(s.world_model_label, sizeof s.world_model_label, "%.*s-%.*s", (int)dl,
                       dir, (int)fl, file);
      else snprintf(s.world_model_label, sizeof s.world_model_label, "%.*s", (int)fl, file);
    } else if (!strcmp(f, "--horizon")) {
      if (num_list(v, f, 0.3, 0.3 * MCP_MAX_PLAN, "seconds",
                   s.horizons, &s.n_horizons))
        return 2;
    } else if (!strcmp(f, "--budget")) {
      if (num_list(v, f, 1e-6, 1e6, "simulated seconds per cycle",
                   s.budgets, &s.n_budgets))
        return 2;
    } else if (!strcmp(f, "--noise")) {
      if (num_list(v, f, 0, 100, "a standard deviation in m/s", s.noises,
                   &s.n_noises))
        return 2;
    } else if (!strcmp(f, "--noise-samples")) {
      if (count_list(v, f, s.ksamples, &s.n_ksamples)) return 2;
      s.given |= 1u << MCP_EXP_GIVEN_NOISE_SAMPLES;
    } else if (!strcmp(f, "--fall-tau")) {
      if (num_list(v, f, 0, 1e6, "seconds >= 0 (0 = the paper's fall penalty)",
                   s.fall_taus, &s.n_fall_taus))
        return 2;
      s.given |= 1u << MCP_EXP_GIVEN_FALL_TAU;
    } else if (!strcmp(f, "--cp")) {
      if (num_list(v, f, 0, 1e9, "an exploration constant", s.cps, &s.n_cps)) return 2;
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
        return fail("--trials: expected a count in [1, 100000000], got", v);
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
        return fail("--shard: expected K/N with 1 <= K <= N <= 1000000, got", v);
      s.shard_k = (int)k - 1;
      s.shard_n = (int)n;
    } else if (!strcmp(f, "--summary")) {
      summary_csv = v;
    } else if (!strcmp(f, "--summary-md")) {
      summary_md = v;
    } else if (!strcmp(f, "--merge")) {
      merge_out = v;
      i++;
      break; /* the rest are input files */
    } else if (!strcmp(f, "--report")) {
      report_in = v;
    }
  }
  if (merge_out) {
    if (i >= argc) return fail("--merge OUT.csv needs input files", NULL);
    if (mcp_exp_merge(merge_out, (const char *const *)&argv[i], argc - i, err,
                      sizeof err))
      return fail(err, NULL);
    return report(merge_out, summary_csv, summary_md);
  }
  if (report_in) return report(report_in, summary_csv, summary_md);
  s.domain = o.world.domain;
  s.model = o.world.model;
  s.dgen_model = o.dgen_model;
  if (o.terrain_data) {
    /* The results name the terrain after the file: models/worlds/quarry.terrain
     * is "quarry". */
    const char *base = strrchr(o.terrain_file, '/');
    base = base ? base + 1 : o.terrain_file;
    size_t len = strcspn(base, ".");
    snprintf(s.terrain_label, sizeof s.terrain_label, "%.*s",
             (int)(len < sizeof s.terrain_label ? len : sizeof s.terrain_label - 1), base);
    s.terrain_data = o.terrain_data;
  }
  s.duration = o.episode.duration;
  s.seed = o.seed;
  progress pg = {!quiet, isatty(STDERR_FILENO), mcp_clock_monotonic_now(NULL), 0};
  pg.last = pg.t0;
  mcp_exp_events ev = {on_progress, on_note, &pg};
  mcp_exp_rows rows = {0};
  int rc = mcp_exp_run(&s, &ev, &rows, err, sizeof err);
  if (rc) {
    fprintf(stderr, "mcplan-experiment: %s\n", err);
    mcp_exp_rows_free(&rows);
    /* Bad input (flags, a world, a planner, a results file refused) left
     * the file as it was: 2; a run that failed on the way: 1. */
    return rc == MCP_ERR_CONFIG || rc == MCP_ERR_ARG ? 2 : 1;
  }
  rc = summarize(&rows, summary_csv, summary_md);
  mcp_exp_rows_free(&rows);
  return rc;
}
