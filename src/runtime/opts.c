#include "mcplan/opts.h"
#include "runtime/model_path.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/terrain_file.h"

/* Seed streams: a run's --seed feeds independent generators, so adding
 * noise does not change the planner's random choices and vice versa. */
enum { STREAM_PLANNER = 1, STREAM_NOISE = 2 };

void mcp_opts_default(mcp_opts *o) {
  memset(o, 0, sizeof *o);
  o->world.domain = "biped2d";
  o->world.terrain_seed = 1;
  mcp_planner_cfg_default(&o->planner, MCP_PLANNER_BLIND);
  mcp_episode_cfg_default(&o->episode);
  o->seed = 1;
}

int mcp_opts_double(const char *s, double lo, double hi, double *out) {
  if (!s || !*s) return -1;
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || *end || !isfinite(v) || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

int mcp_opts_u64(const char *s, uint64_t *out) {
  if (!s || !*s || *s == '-' || *s == '+') return -1;
  char *end;
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return -1;
  *out = (uint64_t)v;
  return 0;
}

int mcp_opts_int(const char *s, long lo, long hi, long *out) {
  if (!s || !*s) return -1;
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || *end || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

static int bad(char *err, size_t n, const char *flag, const char *val,
               const char *want) {
  snprintf(err, n, "bad value '%s' for %s: expected %s", val ? val : "",
           flag, want);
  return -1;
}

/* A number flag: the message names the flag and the accepted range from
 * the very bounds that are checked, so the two cannot drift apart. */
static int num(char *err, size_t n, const char *flag, const char *val,
               double lo, double hi, const char *what, double *out) {
  if (!mcp_opts_double(val, lo, hi, out)) return 0;
  snprintf(err, n, "bad value '%s' for %s: expected %s in [%.10g, %.10g]",
           val ? val : "", flag, what, lo, hi);
  return -1;
}

static int whole(char *err, size_t n, const char *flag, const char *val,
                 long lo, long hi, const char *what, long *out) {
  if (!mcp_opts_int(val, lo, hi, out)) return 0;
  snprintf(err, n, "bad value '%s' for %s: expected %s, a whole number in [%ld, %ld]",
           val ? val : "", flag, what, lo, hi);
  return -1;
}

static int seed(char *err, size_t n, const char *flag, const char *val,
                uint64_t *out) {
  if (!mcp_opts_u64(val, out)) return 0;
  snprintf(err, n, "bad value '%s' for %s: expected a whole number in [0, %llu]",
           val ? val : "", flag, (unsigned long long)UINT64_MAX);
  return -1;
}

int mcp_opts_parse_one(mcp_opts *o, int argc, char **argv, int *i,
                       char *err, size_t n) {
  const char *f = argv[*i];
  /* Flags without a value first. */
  if (!strcmp(f, "--json")) return o->json = 1;
  if (!strcmp(f, "--list-actions")) return o->list_actions = 1;
  if (!strcmp(f, "--help") || !strcmp(f, "-h")) return o->help = 1;
  if (!strcmp(f, "--reroot")) return o->planner.reroot = 1;
  if (!strcmp(f, "--no-seed")) return o->planner.no_seed = 1;
  if (!strcmp(f, "--uct-seed")) return o->planner.uct_seed = 1;
  if (!strcmp(f, "--noise-tree")) return o->planner.noise_tree = 1;
  if (!strcmp(f, "--reuse")) return o->planner.reuse = 1;

  static const char *const with_value[] = {
      "--domain", "--terrain", "--terrain-seed", "--model", "--planner",
      "--horizon", "--budget", "--cp", "--deadline-ms", "--nodes", "--seed",
      "--action", "--duration", "--noise", "--trace", "--svg", "--threads",
      "--batch", "--dgen", "--dgen-model", "--terrain-file", "--trace-plan",
      "--noise-samples", "--plan-noise", "--uct-choice", "--samples", "--sample-p",
      "--noise-share", "--noise-window", "--noise-rank", "--fall-tau", NULL};
  int known = 0;
  for (int k = 0; with_value[k]; k++) known |= !strcmp(f, with_value[k]);
  if (!known) return 0;
  if (*i + 1 >= argc) {
    snprintf(err, n, "%s needs a value", f);
    return -1;
  }
  const char *v = argv[++*i];
  double d;
  long l;
  if (!strcmp(f, "--domain")) {
    o->world.domain = v;
  } else if (!strcmp(f, "--terrain")) {
    o->world.terrain = v;
  } else if (!strcmp(f, "--terrain-seed")) {
    if (seed(err, n, f, v, &o->world.terrain_seed)) return -1;
  } else if (!strcmp(f, "--terrain-file")) {
    /* Read now, so a bad line stops the program before anything runs. */
    static mtf_terrain file_terrain;
    if (mtf_load(v, &file_terrain, err, n) != MCP_OK) return -1;
    o->terrain_file = v;
    o->terrain_data = &file_terrain;
  } else if (!strcmp(f, "--model")) {
    o->world.model = v;
  } else if (!strcmp(f, "--planner")) {
    int k = mcp_planner_parse(v);
    if (k < 0) return bad(err, n, f, v, "blind, uct, mcds or sampling");
    o->planner.kind = (mcp_planner_kind)k;
  } else if (!strcmp(f, "--horizon")) {
    if (num(err, n, f, v, 0.3, 0.3 * MCP_MAX_PLAN, "seconds", &o->planner.horizon))
      return -1;
  } else if (!strcmp(f, "--budget")) {
    if (num(err, n, f, v, 1e-6, 1e6, "simulated seconds per cycle", &o->planner.budget))
      return -1;
  } else if (!strcmp(f, "--cp")) {
    if (num(err, n, f, v, 0, 1e9, "an exploration constant", &o->planner.cp)) return -1;
  } else if (!strcmp(f, "--deadline-ms")) {
    if (num(err, n, f, v, 0, 1e6, "milliseconds (0 = none)", &d)) return -1;
    o->planner.deadline = d / 1000.0;
  } else if (!strcmp(f, "--nodes")) {
    if (whole(err, n, f, v, 0, 100000000, "a node count (0 = derived)", &l)) return -1;
    o->planner.max_nodes = (int)l;
  } else if (!strcmp(f, "--threads")) {
    if (whole(err, n, f, v, 1, MCP_MAX_THREADS, "a thread count", &l)) return -1;
    o->planner.threads = (int)l;
  } else if (!strcmp(f, "--batch")) {
    if (whole(err, n, f, v, 1, MCP_MAX_BATCH, "rollouts per batch", &l)) return -1;
    o->planner.batch = (int)l;
  } else if (!strcmp(f, "--dgen")) {
    int k = mcp_dgen_kind_parse(v);
    if (k < 0) return bad(err, n, f, v, "uniform, hazard or learned");
    o->planner.dgen_kind = (mcp_dgen_kind)k;
  } else if (!strcmp(f, "--dgen-model")) {
    o->dgen_model = v;
  } else if (!strcmp(f, "--seed")) {
    if (seed(err, n, f, v, &o->seed)) return -1;
  } else if (!strcmp(f, "--action")) {
    o->action = v;
  } else if (!strcmp(f, "--duration")) {
    if (num(err, n, f, v, 0.3, 1e5, "seconds", &o->episode.duration)) return -1;
  } else if (!strcmp(f, "--noise")) {
    if (num(err, n, f, v, 0, 100, "a standard deviation in m/s", &o->episode.noise))
      return -1;
  } else if (!strcmp(f, "--noise-samples")) {
    if (mcp_opts_int(v, 0, MCP_MAX_SAMPLES, &l))
      return bad(err, n, f, v, "a sample count in [0, 32] (0 = deterministic)");
    o->planner.noise_samples = (int)l;
  } else if (!strcmp(f, "--plan-noise")) {
    if (mcp_opts_double(v, 0, 100, &o->plan_noise))
      return bad(err, n, f, v, "a standard deviation >= 0 (m/s)");
    o->plan_noise_set = 1;
  } else if (!strcmp(f, "--noise-share")) {
    if (mcp_opts_double(v, 0.01, 0.99, &o->planner.noise_share))
      return bad(err, n, f, v, "a share of the budget in [0.01, 0.99]");
  } else if (!strcmp(f, "--noise-window")) {
    if (mcp_opts_double(v, 0, 0.3 * MCP_MAX_PLAN, &o->planner.noise_window))
      return bad(err, n, f, v, "seconds >= 0 (0 = the whole plan)");
  } else if (!strcmp(f, "--fall-tau")) {
    if (mcp_opts_double(v, 0, 1e6, &o->planner.reward.fall_tau))
      return bad(err, n, f, v, "seconds >= 0 (0 = the paper's fall penalty)");
  } else if (!strcmp(f, "--noise-rank")) {
    if (!strcmp(v, "falls")) o->planner.noise_rank = 0;
    else if (!strcmp(v, "mean")) o->planner.noise_rank = 1;
    else return bad(err, n, f, v, "falls or mean");
  } else if (!strcmp(f, "--uct-choice")) {
    int c = mcp_opts_uct_choice(v);
    if (c < 0) return bad(err, n, f, v, "mean, visits or best");
    o->planner.uct_choice = c;
  } else if (!strcmp(f, "--samples")) {
    if (mcp_opts_int(v, 0, 100000000, &l))
      return bad(err, n, f, v, "a count >= 0 (0 = as many as the budget pays for)");
    o->planner.sample_n = (int)l;
  } else if (!strcmp(f, "--sample-p")) {
    if (mcp_opts_double(v, 0, 1, &o->planner.sample_p))
      return bad(err, n, f, v, "a probability in [0, 1]");
  } else if (!strcmp(f, "--trace")) {
    o->trace = v;
  } else if (!strcmp(f, "--trace-plan")) {
    o->trace_plan = v;
  } else if (!strcmp(f, "--svg")) {
    o->svg = v;
  }
  return 1;
}

static const char *const uct_choices[MCP_UCT_CHOICE__COUNT] = {"mean", "visits",
                                                               "best"};

int mcp_opts_uct_choice(const char *name) {
  for (int c = 0; name && c < MCP_UCT_CHOICE__COUNT; c++)
    if (!strcmp(name, uct_choices[c])) return c;
  return -1;
}

const char *mcp_opts_uct_choice_name(int c) {
  return c >= 0 && c < MCP_UCT_CHOICE__COUNT ? uct_choices[c] : "unknown";
}

int mcp_opts_action_index(const mcp_domain *dom, const char *name) {
  for (int a = 0; a < dom->n_actions; a++)
    if (!strcmp(dom->action_names[a], name)) return a;
  return -1;
}

int mcp_opts_load_dgen_model(const char *path, mcp_dgen_model *m, char *err,
                             size_t n) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, n, "--dgen-model %s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  char text[16384];
  size_t len = fread(text, 1, sizeof text - 1, f);
  int big = len == sizeof text - 1 && fgetc(f) != EOF, rd = ferror(f);
  fclose(f);
  if (rd || big) {
    snprintf(err, n, "--dgen-model %s: %s", path,
             rd ? "read error" : "larger than 16 KB: not a model file");
    return -1;
  }
  text[len] = '\0';
  if (strlen(text) != len) {
    snprintf(err, n, "--dgen-model %s: holds a NUL byte: not a model file", path);
    return -1;
  }
  if (mcp_dgen_model_parse(text, path, m, err, n) != MCP_OK) return -1;
  return 0;
}

int mcp_opts_resolve(mcp_opts *o, const mcp_domain *dom, char *err,
                     size_t n) {
  if (o->planner.dgen_kind == MCP_DGEN_LEARNED || o->dgen_model) {
    /* As given, else found as the other models are (model_path.h). */
    char buf[4096], why[2048];
    const char *path = o->dgen_model;
    if (!path) {
      if (mcp_model_path(NULL, "dgen-learned.txt", buf, sizeof buf, why,
                         sizeof why) != MCP_OK) {
        snprintf(err, n, "--dgen learned: %s (or give --dgen-model FILE)", why);
        return -1;
      }
      path = buf;
    }
    if (mcp_opts_load_dgen_model(path, &o->planner.dgen_model, err, n))
      return -1;
    if (o->planner.dgen_model.n_actions != dom->n_actions) {
      snprintf(err, n, "--dgen-model %s: made for %d actions, %s has %d", path,
               o->planner.dgen_model.n_actions, dom->name, dom->n_actions);
      return -1;
    }
  }
  int a = dom->default_action;
  if (o->action) {
    a = mcp_opts_action_index(dom, o->action);
    if (a < 0) {
      int k = snprintf(err, n, "unknown action '%s' for %s; actions:",
                       o->action, dom->name);
      for (int j = 0; j < dom->n_actions && k > 0 && (size_t)k < n; j++)
        k += snprintf(err + k, n - (size_t)k, " %s", dom->action_names[j]);
      return -1;
    }
  }
  o->planner.blind_action = a;
  o->episode.first_action = a;
  o->planner.seed = mcp_rng_derive(o->seed, STREAM_PLANNER);
  /* The planner's noise model defaults to the world's. */
  o->planner.plan_noise = o->plan_noise_set ? o->plan_noise : o->episode.noise;
  o->episode.noise_seed = mcp_rng_derive(o->seed, STREAM_NOISE);
  return 0;
}

int mcp_opts_planner_why(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                         char *err, size_t n) {
  char why[256];
  int e = mcp_planner_check(cfg, dom, why, sizeof why);
  if (e == MCP_OK) {
    snprintf(err, n, "planner: %s", mcp_strerror(MCP_ERR_CONFIG));
    return e;
  }
  /* The planner names its config fields; a user typed flags. */
  static const char *const field_flag[][2] = {
      {"horizon ", "--horizon "}, {"budget ", "--budget "}, {"cp ", "--cp "},
      {"max_nodes ", "--nodes "}, {"threads ", "--threads "}, {"batch ", "--batch "}};
  for (size_t k = 0; k < sizeof field_flag / sizeof field_flag[0]; k++) {
    size_t fl = strlen(field_flag[k][0]);
    if (!strncmp(why, field_flag[k][0], fl)) {
      snprintf(err, n, "planner (%s): %s%s", mcp_planner_name(cfg->kind),
               field_flag[k][1], why + fl);
      return e;
    }
  }
  snprintf(err, n, "planner (%s): %s", mcp_planner_name(cfg->kind), why);
  return e;
}

const char *mcp_opts_usage(void) {
  return
      "world:\n"
      "  --domain biped2d|cassie   robot model (biped2d)\n"
      "  --terrain KIND            biped2d: flat|steps|gaps (gaps), cassie: flat|course|field (course)\n"
      "  --terrain-seed N          terrain layout seed (1)\n"
      "  --terrain-file PATH       the terrain from a file: 'platform X0 X1 Z' (biped2d)\n"
      "                            and 'box X Y YAW HX HY HZ' (cassie) lines, m and rad\n"
      "  --model FILE              cassie MJCF (models/cassie.xml)\n"
      "planner:\n"
      "  --planner blind|uct|mcds|sampling  (blind)\n"
      "  --action NAME             blind planner's action and the first action (walk)\n"
      "  --horizon S               lookahead, seconds (3)\n"
      "  --budget S                simulated seconds per 0.3 s cycle, hard (30)\n"
      "  --cp C                    UCT exploration constant\n"
      "  --reroot                  UCT: keep the chosen subtree between cycles\n"
      "  --no-seed                 MCDS: forget last cycle's plan (an ablation)\n"
      "  --uct-choice mean|visits|best  UCT's final choice (mean, the paper's)\n"
      "  --uct-seed                UCT: last cycle's plan is the first rollout (off)\n"
      "  --noise-samples K         score plans under K sampled noise sequences (0)\n"
      "  --plan-noise SIGMA        the planner's noise model, m/s (the world's --noise)\n"
      "  --noise-share F           share of the budget re-checking candidates (0.1)\n"
      "  --noise-window S          re-checks: seconds of the plan under noise (0.6; 0 = all)\n"
      "  --noise-rank falls|mean   re-checks: fewest falls, then the model's reward (falls)\n"
      "  --noise-tree              samples in every node instead (each segment costs K)\n"
      "  --fall-tau S              a fall predicted t s ahead costs exp(-t/S) of the\n"
      "                            paper's penalty: far falls count less (0 = off)\n"
      "  --samples N               sampling: perturbed plans per cycle (0 = budget)\n"
      "  --sample-p P              sampling: chance a step switches action (0.1)\n"
      "  --dgen uniform|hazard|learned  MCDS discrepancy generator (uniform, the paper's)\n"
      "  --dgen-model FILE         learned generator's model (models/dgen-learned.txt)\n"
      "  --reuse                   MCDS: keep last cycle's plan states when the world\n"
      "                            did what was predicted (off)\n"
      "  --deadline-ms MS          wall-clock deadline per cycle (0 = none)\n"
      "  --nodes N                 node pool size (0 = derived from the budget)\n"
      "  --threads N               rollout threads (1); the plan does not depend on it\n"
      "  --batch B                 rollouts chosen together, then run in parallel (4)\n"
      "  --seed N                  planner and noise seed (1)\n"
      "episode:\n"
      "  --duration S              seconds to walk (30)\n"
      "  --noise SIGMA             velocity noise per simulator call, m/s (0)\n"
      "output:\n"
      "  --json                    one JSON object on stdout\n"
      "  --trace FILE.csv          one row per decision cycle\n"
      "  --trace-plan FILE.csv     each cycle's predicted path: a row per point\n"
      "  --svg FILE.svg            picture of the run\n"
      "  --list-actions            the domain's actions, one a line\n";
}
