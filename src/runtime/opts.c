#include "mcplan/opts.h"
#include "runtime/model_path.h"

#include <errno.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"
#include "mcplan/terrain_file.h"
#include "mcplan/version.h"

/* Seed streams: a run's --seed feeds independent generators, so adding
 * noise does not change the planner's random choices and vice versa. */
enum { STREAM_PLANNER = 1,
       STREAM_NOISE = 2,
       STREAM_ERRORS = 3 };

void mcp_opts_default(mcp_opts *o) {
  memset(o, 0, sizeof *o);
  o->world.domain = "biped2d";
  o->world.terrain_seed = 1;
  mcp_planner_cfg_default(&o->planner, MCP_PLANNER_BLIND);
  mcp_episode_cfg_default(&o->episode);
  o->seed = 1;
}

int mcp_opts_double(const char *s, double lo, double hi, double *out) {
  if (!s || !*s) return MCP_ERR_ARG;
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || *end || !isfinite(v) || v < lo || v > hi) return MCP_ERR_ARG;
  *out = v;
  return 0;
}

int mcp_opts_u64(const char *s, uint64_t *out) {
  if (!s || !*s || *s == '-' || *s == '+') return MCP_ERR_ARG;
  char *end;
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return MCP_ERR_ARG;
  *out = (uint64_t)v;
  return 0;
}

int mcp_opts_int(const char *s, long lo, long hi, long *out) {
  if (!s || !*s) return MCP_ERR_ARG;
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || *end || v < lo || v > hi) return MCP_ERR_ARG;
  *out = v;
  return 0;
}

/* The flag table: every shared flag written once (name, value, where it
 * goes, bounds, help), as MuJoCo's mjxmacro.h names each model field once.
 * Parsing, range checks, the refusal messages and --help all come from it,
 * so they cannot drift apart. */
typedef enum flag_type {
  F_SECTION, /* a heading of the help text, not a flag */
  F_BOOL,    /* no value: sets an int to 1 */
  F_REAL,    /* a finite double in [lo, hi], stored times `scale` */
  F_WHOLE,   /* an int in [lo, hi] */
  F_SEED,    /* a uint64_t */
  F_TEXT,    /* a string, kept as given (argv outlives the options) */
  F_CHOICE,  /* a name, stored as the index `choice` gives it */
  F_CUSTOM   /* handled by `custom` */
} flag_type;

typedef struct flag_def {
  const char *name; /* "--horizon"; for F_SECTION the heading */
  const char *meta; /* the value's placeholder in --help ("S") */
  flag_type type;
  size_t off;                   /* offset of the field in mcp_opts */
  double lo, hi;                /* F_REAL, F_WHOLE bounds */
  double scale;                 /* F_REAL: stored = value * scale (0 = 1) */
  const char *what;             /* what the value is, for refusals ("seconds") */
  int (*choice)(const char *v); /* F_CHOICE: index or < 0 */
  int (*custom)(mcp_opts *o, const char *v, char *err, size_t n);
  size_t set_off;    /* nonzero: an int set to 1 when given */
  const char *field; /* the mcp_planner_cfg field it fills (for
                        mcp_opts_planner_why), NULL if none */
  const char *def;   /* the default as shown; NULL: printed from
                        mcp_opts_default for numbers, "off" for F_BOOL */
  const char *help;  /* one or more lines ('\n' continues) */
} flag_def;

static int noise_rank_parse(const char *v) {
  return !strcmp(v, "falls") ? 0 : !strcmp(v, "mean") ? 1
                                                      : -1;
}

/* The names are the results file's (one list of them). */
static int preset_parse(const char *v) { return mcp_exp_preset_parse(v); }

/* Read now, so a bad line stops the program before anything runs; the
 * data lives in these options, not in the parser. */
static int terrain_file_set(mcp_opts *o, const char *v, char *err, size_t n) {
  char why[480];
  if (mtf_load(v, &o->terrain_store, why, sizeof why) != MCP_OK) {
    snprintf(err, n, "--terrain-file: %s", why);
    return MCP_ERR_ARG;
  }
  o->terrain_file = v;
  o->terrain_data = &o->terrain_store;
  return MCP_OK;
}

/* An argument as a refusal quotes it: up to 80 bytes, "..." after a longer
 * one, so the flag's name and what it expects always fit the message. */
typedef struct quoted {
  char s[88];
} quoted;
static quoted quote(const char *v) {
  quoted q;
  snprintf(q.s, sizeof q.s, "%.80s%s", v, strlen(v) > 80 ? "..." : "");
  return q;
}

/* --state-error-axes: base coordinate names (biped2d's base order) to a
 * mask; the same name twice or an unknown one is refused. */
static int axes_parse(const char *flag, const char *v, unsigned *out, char *err, size_t n) {
  static const char *const names[] = {"x", "z", "pitch", "vx", "vz", "w"};
  unsigned mask = 0;
  const char *at = v;
  while (*at) {
    size_t len = strcspn(at, ",");
    int k = 0;
    while (k < 6 && !(strlen(names[k]) == len && !strncmp(at, names[k], len))) k++;
    if (k == 6 || (mask & (1u << k))) {
      snprintf(err, n,
               "bad value '%s' for %s: expected distinct names "
               "among x, z, pitch, vx, vz, w, comma-separated",
               quote(v).s, flag);
      return MCP_ERR_ARG;
    }
    mask |= 1u << k;
    at += len;
    if (*at == ',') at++;
  }
  if (!mask) {
    snprintf(err, n, "bad value '%s' for %s: no coordinate named", quote(v).s, flag);
    return MCP_ERR_ARG;
  }
  *out = mask;
  return MCP_OK;
}

static int state_axes_set(mcp_opts *o, const char *v, char *err, size_t n) {
  return axes_parse("--state-error-axes", v, &o->view.state_error_axes, err, n);
}

static int filter_axes_set(mcp_opts *o, const char *v, char *err, size_t n) {
  return axes_parse("--state-filter-axes", v, &o->view.state_filter_axes, err, n);
}

/* --model-id-params: distinct parameter numbers 1..16 (the order of
 * --model-error-only's), comma-separated, as a mask (bit k: k + 1). */
static int id_params_set(mcp_opts *o, const char *v, char *err, size_t n) {
  unsigned mask = 0;
  const char *at = v;
  while (*at) {
    char *end;
    long k = strtol(at, &end, 10);
    if (end == at || (*end && *end != ',') || k < 1 || k > MCP_MAX_PARAMS ||
        (mask & (1u << (k - 1)))) {
      snprintf(err, n,
               "bad value '%s' for --model-id-params: expected distinct parameter "
               "numbers 1 to %d, comma-separated",
               quote(v).s, MCP_MAX_PARAMS);
      return MCP_ERR_ARG;
    }
    mask |= 1u << (k - 1);
    at = *end ? end + 1 : end;
  }
  if (!mask) {
    snprintf(err, n, "bad value '%s' for --model-id-params: no parameter named", quote(v).s);
    return MCP_ERR_ARG;
  }
  o->view.model_id_params = mask;
  return MCP_OK;
}

#define AT(m) offsetof(mcp_opts, m)
#define SECTION(t) \
  { t, NULL, F_SECTION, 0, 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL, NULL }
static const flag_def flags[] = {
    SECTION("world:"),
    {"--domain", "biped2d|cassie", F_TEXT, AT(world.domain), 0, 0, 0, NULL, NULL, NULL, 0,
     NULL, "biped2d", "robot model"},
    {"--terrain", "KIND", F_TEXT, AT(world.terrain), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     "gaps, course", "biped2d: flat|steps|gaps, cassie: flat|course|field|weave"},
    {"--terrain-seed", "N", F_SEED, AT(world.terrain_seed), 0, 0, 0, NULL, NULL, NULL, 0,
     NULL, NULL, "terrain layout seed"},
    {"--terrain-file", "PATH", F_CUSTOM, 0, 0, 0, 0, NULL, NULL, terrain_file_set, 0, NULL,
     "none",
     "the terrain from a file: 'platform X0 X1 Z' (biped2d)\n"
     "and 'box X Y YAW HX HY HZ' (cassie) lines, m and rad"},
    {"--model", "FILE", F_TEXT, AT(world.model), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     "models/cassie.xml", "cassie MJCF the planner simulates"},
    SECTION("planner:"),
    {"--preset", "paper|robot", F_CHOICE, AT(preset), 0, 0, 0, "paper or robot", preset_parse,
     NULL, AT(preset_set), NULL, "paper",
     "paper: the paper's planner; robot: the settings we\n"
     "recommend next to a robot (flags given override it)"},
    {"--planner", "KIND", F_CHOICE, AT(planner.kind), 0, 0, 0, "blind, uct, mcds or sampling",
     mcp_planner_parse, NULL, 0, NULL, "blind", "blind|uct|mcds|sampling"},
    {"--action", "NAME", F_TEXT, AT(action), 0, 0, 0, NULL, NULL, NULL, 0, NULL, "walk",
     "blind planner's action and the first action"},
    {"--horizon", "S", F_REAL, AT(planner.horizon), 0.3, 0.3 * MCP_MAX_PLAN, 0, "seconds",
     NULL, NULL, 0, "horizon", NULL, "lookahead, seconds"},
    {"--budget", "S", F_REAL, AT(planner.budget), 1e-6, 1e6, 0, "simulated seconds per cycle",
     NULL, NULL, 0, "budget", NULL, "simulated seconds per 0.3 s cycle, hard"},
    {"--cp", "C", F_REAL, AT(planner.cp), 0, 1e9, 0, "an exploration constant", NULL, NULL, 0,
     "cp", NULL, "UCT exploration constant"},
    {"--reroot", NULL, F_BOOL, AT(planner.reroot), 0, 0, 0, NULL, NULL, NULL, 0, "reroot", NULL,
     "UCT: keep the chosen subtree between cycles"},
    {"--no-seed", NULL, F_BOOL, AT(planner.no_seed), 0, 0, 0, NULL, NULL, NULL, 0, "no_seed",
     NULL, "MCDS: forget last cycle's plan (an ablation)"},
    {"--uct-choice", "RULE", F_CHOICE, AT(planner.uct_choice), 0, 0, 0, "mean, visits or best",
     mcp_opts_uct_choice, NULL, 0, "uct_choice", "mean",
     "UCT's final choice: mean (the\n"
     "paper's), visits or best"},
    {"--uct-seed", NULL, F_BOOL, AT(planner.uct_seed), 0, 0, 0, NULL, NULL, NULL, 0,
     "uct_seed", NULL, "UCT: last cycle's plan is the first rollout"},
    {"--noise-samples", "K", F_WHOLE, AT(planner.noise_samples), 0, MCP_MAX_SAMPLES, 0,
     "a sample count (0 = deterministic)", NULL, NULL, 0, "noise_samples", NULL,
     "score plans under K sampled noise sequences"},
    {"--plan-noise", "SIGMA", F_REAL, AT(plan_noise), 0, 100, 0, "a standard deviation in m/s",
     NULL, NULL, AT(plan_noise_set), "plan_noise", "the world's --noise",
     "the planner's noise model, m/s"},
    {"--noise-share", "F", F_REAL, AT(planner.noise_share), 0.01, 0.99, 0,
     "a share of the budget", NULL, NULL, 0, "noise_share", NULL,
     "share of the budget re-checking candidates"},
    {"--noise-window", "S", F_REAL, AT(planner.noise_window), 0, 0.3 * MCP_MAX_PLAN, 0,
     "seconds (0 = the whole plan)", NULL, NULL, 0, "noise_window", NULL,
     "re-checks: seconds of the plan under noise (0 = all)"},
    {"--noise-rank", "falls|mean", F_CHOICE, AT(planner.noise_rank), 0, 0, 0, "falls or mean",
     noise_rank_parse, NULL, 0, "noise_rank", "falls",
     "re-checks: fewest falls, then the model's reward"},
    {"--noise-tree", NULL, F_BOOL, AT(planner.noise_tree), 0, 0, 0, NULL, NULL, NULL, 0,
     "noise_tree", NULL, "samples in every node instead (each segment costs K)"},
    {"--fall-tau", "S", F_REAL, AT(planner.reward.fall_tau), 0, 1e6, 0,
     "seconds (0 = the paper's fall penalty)", NULL, NULL, 0, "fall_tau", NULL,
     "a fall predicted t s ahead costs exp(-t/S) of the\n"
     "paper's penalty: far falls count less (0 = off)"},
    {"--samples", "N", F_WHOLE, AT(planner.sample_n), 0, 100000000, 0,
     "a count (0 = as many as the budget pays for)", NULL, NULL, 0, "sample_n", NULL,
     "sampling: perturbed plans per cycle (0 = budget)"},
    {"--sample-p", "P", F_REAL, AT(planner.sample_p), 0, 1, 0, "a probability", NULL, NULL, 0,
     "sample_p", NULL, "sampling: chance a step switches action"},
    {"--dgen", "KIND", F_CHOICE, AT(planner.dgen_kind), 0, 0, 0, "uniform, hazard or learned",
     mcp_dgen_kind_parse, NULL, 0, "dgen_kind", "uniform",
     "MCDS discrepancy generator: uniform (the paper's),\nhazard or learned"},
    {"--dgen-model", "FILE", F_TEXT, AT(dgen_model), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     "models/dgen-learned.txt", "learned generator's model"},
    {"--reuse", NULL, F_BOOL, AT(planner.reuse), 0, 0, 0, NULL, NULL, NULL, 0, "reuse", NULL,
     "MCDS: keep last cycle's plan states when the world\ndid what was predicted"},
    {"--deadline-ms", "MS", F_REAL, AT(planner.deadline), 0, 1e6, 1e-3,
     "milliseconds (0 = none)", NULL, NULL, 0, "deadline", "0 = none",
     "wall-clock deadline per cycle"},
    {"--nodes", "N", F_WHOLE, AT(planner.max_nodes), 0, 100000000, 0,
     "a node count (0 = derived)", NULL, NULL, 0, "max_nodes", NULL,
     "node pool size (0 = derived from the budget)"},
    {"--threads", "N", F_WHOLE, AT(planner.threads), 1, MCP_MAX_THREADS, 0, "a thread count",
     NULL, NULL, 0, "threads", NULL, "rollout threads; the plan does not depend on it"},
    {"--batch", "B", F_WHOLE, AT(planner.batch), 1, MCP_MAX_BATCH, 0, "rollouts per batch",
     NULL, NULL, 0, "batch", NULL, "rollouts chosen together, then run in parallel"},
    {"--seed", "N", F_SEED, AT(seed), 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL,
     "planner, noise and error seed"},
    SECTION("imperfect model (in process the world walks the truth, the planner is told):"),
    {"--terrain-error", "SIGMA", F_REAL, AT(view.err.terrain), 0, 1, 0, "metres", NULL, NULL, 0,
     NULL, NULL,
     "m: N(0, SIGMA) on each platform edge and height and\n"
     "box centre, box yaw N(0, SIGMA / 0.5 m) rad; drawn once a trial"},
    {"--terrain-error-fresh", NULL, F_BOOL, AT(view.err.terrain_fresh), 0, 0, 0, NULL, NULL, NULL,
     0, NULL, NULL, "draw the terrain error anew every cycle (a map\nthat is re-measured)"},
    {"--state-error-pos", "SIGMA", F_REAL, AT(view.err.state_pos), 0, 1, 0, "metres (radians)",
     NULL, NULL, 0, NULL, NULL,
     "m (rad): N(0, SIGMA) on the estimated pelvis\n"
     "position and orientation, fresh every cycle"},
    {"--state-error-vel", "SIGMA", F_REAL, AT(view.err.state_vel), 0, 10, 0, "m/s (rad/s)", NULL,
     NULL, 0, NULL, NULL,
     "m/s (rad/s): N(0, SIGMA) on the estimated pelvis\n"
     "velocity, fresh every cycle (not the joint encoders)"},
    {"--state-error-axes", "LIST", F_CUSTOM, 0, 0, 0, 0, NULL, NULL, state_axes_set, 0, NULL,
     "all",
     "a diagnosis: only these base coordinates are off\n"
     "(biped2d: x,z,pitch,vx,vz,w; the others exact)"},
    {"--model-error", "F", F_REAL, AT(view.err.model), 0, 0.9, 0, "a fraction", NULL, NULL, 0, NULL,
     NULL,
     "the world's physical parameters each scaled by a\n"
     "factor from [1-F, 1+F], drawn a trial"},
    {"--world-model", "FILE", F_TEXT, AT(view.err.world_model), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     "--model", "cassie: the MJCF the world simulates"},
    {"--ground-fix", NULL, F_BOOL, AT(view.ground_fix), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "robust: each cycle the planner's map under the feet\n"
     "the robot feels on the ground is set to their height (biped2d)"},
    {"--map-fusion", NULL, F_BOOL, AT(view.map_fusion), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "robust: with --terrain-error-fresh, the planner's map is\n"
     "the mean of every map measured so far"},
    {"--foot-fusion", NULL, F_BOOL, AT(view.foot_fusion), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "robust: the top under a foot on the ground fused from\n"
     "the map and the reports' foot heights (biped2d)"},
    {"--state-filter", "A", F_REAL, AT(view.state_filter), 0, 0.99, 0, "a weight", NULL, NULL,
     0, NULL, NULL,
     "robust: the estimated floating base pulled A of the way\n"
     "toward the model's prediction of it (0 = off)"},
    {"--state-kalman", "Q", F_REAL, AT(view.state_kalman), 0, 10, 0,
     "a fraction of the report's noise", NULL, NULL, 0, NULL, NULL,
     "robust (biped2d): a Kalman filter on the estimated base:\n"
     "the model's prediction and Jacobian against the report,\n"
     "the model's error Q times the report's (0 = off)"},
    {"--state-kalman-bias", "QB", F_REAL, AT(view.state_kalman_bias), 0, 10, 0,
     "a fraction of the report's velocity noise", NULL, NULL, 0, NULL, NULL,
     "robust (biped2d): with --state-kalman, bias states for the\n"
     "model's persistent error: a constant change a cycle of vx,\n"
     "vz, pitch rate, each a random walk of QB times the report's\n"
     "velocity error a cycle (0 = off)"},
    {"--state-kalman-gate", "G", F_REAL, AT(view.state_kalman_gate), 0, 1e6, 0,
     "a chi-square bound", NULL, NULL, 0, NULL, NULL,
     "robust (biped2d): with --state-kalman, a report whose squared\n"
     "Mahalanobis distance from the prediction is above G (six\n"
     "coordinates: 22.5 is 1 in 1000) restarts the filter from it\n"
     "(the prediction failed, not the report) (0 = off)"},
    {"--state-filter-axes", "LIST", F_CUSTOM, 0, 0, 0, 0, NULL, NULL, filter_axes_set, 0, NULL,
     "all",
     "the base coordinates --state-filter filters (biped2d:\n"
     "x,z,pitch,vx,vz,w; the others as reported)"},
    {"--contact-base", NULL, F_BOOL, AT(view.contact_base), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "robust (biped2d): the estimated base moved so each stance\n"
     "foot rests on the planner's ground (with a map error: the\n"
     "difference split by the two errors' variances)"},
    {"--leg-velocity", NULL, F_BOOL, AT(view.leg_velocity), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "robust (biped2d): the estimated base velocity from the\n"
     "stance legs' kinematics (a stance foot stands still)"},
    {"--est-pos", "SIGMA", F_REAL, AT(view.est_pos), 0, 1, 0, "metres (radians)", NULL, NULL,
     0, NULL, "--state-error-pos",
     "the estimator's noise model: the report's error on the\n"
     "base position (the daemon injects none: tell it)"},
    {"--est-vel", "SIGMA", F_REAL, AT(view.est_vel), 0, 10, 0, "m/s (rad/s)", NULL, NULL, 0,
     NULL, "--state-error-vel", "the estimator's noise model: the report's\nerror on the base rates"},
    {"--est-terrain", "SIGMA", F_REAL, AT(view.est_terrain), 0, 1, 0, "metres", NULL, NULL, 0,
     NULL, "--terrain-error", "the estimator's noise model: the map's error"},
    {"--est-model", "F", F_REAL, AT(view.est_model), 0, 0.9, 0, "a fraction", NULL, NULL, 0,
     NULL, "--model-error", "the estimator's noise model: the range of\nthe parameters (--model-id)"},
    {"--edge-margin", "M", F_REAL, AT(view.edge_margin), 0, 0.2, 0, "metres", NULL, NULL, 0,
     NULL, NULL,
     "robust: the planner's map with every gap's edges moved\n"
     "M inward and every box M larger on each side"},
    {"--margin-shrink", NULL, F_BOOL, AT(view.margin_shrink), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "robust: with --map-fusion, the margin shrinks as the\n"
     "fused map's error does: M / sqrt(maps fused)"},
    {"--world-samples", "K", F_WHOLE, AT(view.world_samples), 0, MCP_MAX_SAMPLES, 0,
     "a sample count", NULL, NULL, 0, NULL, NULL,
     "robust: plans re-checked on K worlds drawn each cycle\n"
     "from the error model (--noise-samples at least K)"},
    {"--model-id", "K", F_WHOLE, AT(view.model_id), 0, 64, 0, "a hypothesis count", NULL,
     NULL, 0, NULL, NULL,
     "robust: identify the world's parameters online: K hypotheses\n"
     "from the error model moved each cycle toward what predicts\n"
     "the robot's state (ensemble Kalman); the planner's model is\n"
     "set to their mean (K one-cycle simulations a cycle, outside\n"
     "the budget; biped2d; 0 = off)"},
    {"--model-id-sigma", "S", F_REAL, AT(view.model_id_sigma), 0, 1, 0, "metres", NULL, NULL,
     0, NULL, "0.002",
     "--model-id: m (rad) of prediction error a hypothesis is\n"
     "weighed with on positions, S / 0.1 s on the forward speed"},
    {"--model-id-jitter", "J", F_REAL, AT(view.model_id_jitter), 0, 0.5, 0, "a fraction",
     NULL, NULL, 0, NULL, "0.01",
     "--model-id: the hypotheses' spread inflated by (1 + J)\n"
     "a cycle (--model-id-pf: jitter N(0, J))"},
    {"--model-id-best", NULL, F_BOOL, AT(view.model_id_best), 0, 0, 0, NULL, NULL, NULL, 0,
     NULL, NULL, "--model-id: the most likely hypothesis, not the mean"},
    {"--model-id-pf", NULL, F_BOOL, AT(view.model_id_pf), 0, 0, 0, NULL, NULL, NULL, 0,
     NULL, NULL,
     "--model-id: a particle filter (weights and resampling)\n"
     "instead of the ensemble Kalman update"},
    {"--model-id-grid", "G", F_WHOLE, AT(view.model_id_grid), 0, 9, 0, "values a parameter",
     NULL, NULL, 0, NULL, NULL,
     "robust (biped2d): with --state-kalman, identify a few of the\n"
     "world's parameters (--model-id-params) on a grid of G values\n"
     "each across the error model's range, each hypothesis's\n"
     "prediction weighed by the filter's innovation likelihood\n"
     "over the run; the planner's model is the posterior mean\n"
     "(G^d one-cycle simulations a cycle, outside the budget; for a\n"
     "noisy state report; not with --model-id; 0 = off)"},
    {"--model-id-params", "LIST", F_CUSTOM, 0, 0, 0, 0, NULL, NULL, id_params_set, 0, NULL,
     "1,3",
     "--model-id-grid: the parameters on the grid, numbered\n"
     "as for --model-error-only (1 body mass, 3 leg length stiffness)"},
    {"--model-error-only", "K", F_WHOLE, AT(view.model_only), 0, 16, 0, "a parameter number",
     NULL, NULL, 0, NULL, NULL,
     "a diagnosis: only the world's parameter K is off (biped2d:\n"
     "1 body mass, 2 pitch inertia, 3/4 leg length stiffness/damping,\n"
     "5/6 leg angle stiffness/damping, 7/8 ground stiffness/damping,\n"
     "9 friction; 0 = all)"},
    {"--model-known", NULL, F_BOOL, AT(view.model_known), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     NULL,
     "a diagnosis: the planner's model gets the world's\n"
     "parameters (what a perfect identification would give)"},
    {"--exact-near", "D", F_REAL, AT(view.exact_near), 0, 100, 0, "metres", NULL, NULL, 0, NULL,
     NULL,
     "a diagnosis: the map exact for platforms beginning within\n"
     "D m ahead of the body (where does an error matter?)"},
    {"--diagnose", NULL, F_BOOL, AT(view.diagnose), 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL,
     "measure the planner's one-cycle prediction error and\n"
     "where its stance feet start against its ground (--json)"},
    SECTION("episode:"),
    {"--duration", "S", F_REAL, AT(episode.duration), 0.3, 1e5, 0, "seconds", NULL, NULL, 0,
     NULL, NULL, "seconds to walk"},
    {"--noise", "SIGMA", F_REAL, AT(episode.noise), 0, 100, 0, "a standard deviation in m/s",
     NULL, NULL, 0, NULL, NULL, "velocity noise per simulator call, m/s"},
    SECTION("output:"),
    {"--json", NULL, F_BOOL, AT(json), 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL,
     "one JSON object on stdout"},
    {"--trace", "FILE.csv", F_TEXT, AT(trace), 0, 0, 0, NULL, NULL, NULL, 0, NULL, "none",
     "one row per decision cycle"},
    {"--trace-plan", "FILE.csv", F_TEXT, AT(trace_plan), 0, 0, 0, NULL, NULL, NULL, 0, NULL,
     "none", "each cycle's predicted path: a row per point"},
    {"--svg", "FILE.svg", F_TEXT, AT(svg), 0, 0, 0, NULL, NULL, NULL, 0, NULL, "none",
     "picture of the run"},
    {"--list-actions", NULL, F_BOOL, AT(list_actions), 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL,
     "the domain's actions, one a line"},
    {"--help", NULL, F_BOOL, AT(help), 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL, "this text"},
    {"--version", NULL, F_BOOL, AT(version), 0, 0, 0, NULL, NULL, NULL, 0, NULL, NULL,
     "the program's name and version"},
};
#undef SECTION
#undef AT
enum { N_FLAGS = sizeof flags / sizeof flags[0] };
_Static_assert(N_FLAGS <= MCP_OPTS_MAX_FLAGS, "mcp_opts.given holds a mark per table row");

_Static_assert(sizeof(mcp_planner_kind) == sizeof(int) && sizeof(mcp_dgen_kind) == sizeof(int),
               "choice flags store their index through an int");

static const flag_def *flag_find(const char *name) {
  if (!strcmp(name, "-h")) name = "--help";
  for (int k = 0; k < N_FLAGS; k++)
    if (flags[k].type != F_SECTION && !strcmp(flags[k].name, name)) return &flags[k];
  return NULL;
}

/* The refusal of a value: names the flag and what it accepts, from the
 * very bounds that are checked. */
static int refuse(const flag_def *d, const char *value, char *err, size_t n) {
  quoted q = quote(value);
  const char *v = q.s;
  if (d->type == F_REAL)
    snprintf(err, n, "bad value '%s' for %s: expected %s in [%.10g, %.10g]", v, d->name,
             d->what, d->lo, d->hi);
  else if (d->type == F_WHOLE)
    snprintf(err, n, "bad value '%s' for %s: expected %s, a whole number in [%.0f, %.0f]", v,
             d->name, d->what, d->lo, d->hi);
  else if (d->type == F_SEED)
    snprintf(err, n, "bad value '%s' for %s: expected a whole number in [0, %llu]", v, d->name,
             (unsigned long long)UINT64_MAX);
  else
    snprintf(err, n, "bad value '%s' for %s: expected %s", v, d->name, d->what);
  return MCP_ERR_ARG;
}

int mcp_opts_parse_one(mcp_opts *o, int argc, char **argv, int *i, char *err, size_t n) {
  const flag_def *d = flag_find(argv[*i]);
  if (!d) return 0;
  char *base = (char *)o;
  o->given[d - flags] = 1;
  if (d->type == F_BOOL) {
    *(int *)(base + d->off) = 1;
    return 1;
  }
  if (*i + 1 >= argc) {
    snprintf(err, n, "%s needs a value", d->name);
    return MCP_ERR_ARG;
  }
  const char *v = argv[++*i];
  double x;
  long l;
  switch (d->type) {
    case F_REAL:
      if (mcp_opts_double(v, d->lo, d->hi, &x)) return refuse(d, v, err, n);
      *(double *)(base + d->off) = d->scale ? x * d->scale : x;
      break;
    case F_WHOLE:
      if (mcp_opts_int(v, (long)d->lo, (long)d->hi, &l)) return refuse(d, v, err, n);
      *(int *)(base + d->off) = (int)l;
      break;
    case F_SEED:
      if (mcp_opts_u64(v, (uint64_t *)(base + d->off))) return refuse(d, v, err, n);
      break;
    case F_TEXT:
      *(const char **)(base + d->off) = v;
      break;
    case F_CHOICE: {
      int c = d->choice(v);
      if (c < 0) return refuse(d, v, err, n);
      *(int *)(base + d->off) = c;
      break;
    }
    case F_CUSTOM:
      if (d->custom(o, v, err, n) != MCP_OK) return MCP_ERR_ARG;
      break;
    default:
      return 0;
  }
  if (d->set_off) *(int *)(base + d->set_off) = 1;
  return 1;
}

/* The help text, made from the table once (its defaults from
 * mcp_opts_default), then kept: the first call fills it. */
static char usage_text[12288];

static void usage_line(char *out, size_t cap, size_t *at, const flag_def *d,
                       const mcp_opts *def) {
  char head[64], dflt[64] = "";
  snprintf(head, sizeof head, "  %s%s%s", d->name, d->meta ? " " : "", d->meta ? d->meta : "");
  const char *b = (const char *)def;
  if (d->def)
    snprintf(dflt, sizeof dflt, " (%s)", d->def);
  else if (d->type == F_BOOL && d->off != offsetof(mcp_opts, help) &&
           d->off != offsetof(mcp_opts, version) && d->off != offsetof(mcp_opts, json) &&
           d->off != offsetof(mcp_opts, list_actions))
    snprintf(dflt, sizeof dflt, " (off)");
  else if (d->type == F_REAL)
    snprintf(dflt, sizeof dflt, " (%g)", *(const double *)(b + d->off) / (d->scale ? d->scale : 1));
  else if (d->type == F_WHOLE)
    snprintf(dflt, sizeof dflt, " (%d)", *(const int *)(b + d->off));
  else if (d->type == F_SEED)
    snprintf(dflt, sizeof dflt, " (%llu)", (unsigned long long)*(const uint64_t *)(b + d->off));
  /* The help's lines: the first beside the flag, the rest under it, the
   * default after the last. */
  const char *h = d->help;
  int first = 1;
  while (*h && *at < cap) {
    const char *nl = strchr(h, '\n');
    int len = nl ? (int)(nl - h) : (int)strlen(h);
    int w = snprintf(out + *at, cap - *at, "%-28s%.*s%s\n", first ? head : "", len, h,
                     nl ? "" : dflt);
    if (w > 0) *at += (size_t)w;
    first = 0;
    h = nl ? nl + 1 : h + len;
  }
  if (*at > cap) *at = cap;
}

const char *mcp_opts_usage(void) {
  if (usage_text[0]) return usage_text;
  mcp_opts def;
  mcp_opts_default(&def);
  size_t at = 0;
  for (int k = 0; k < N_FLAGS && at < sizeof usage_text; k++) {
    if (flags[k].type == F_SECTION) {
      int w = snprintf(usage_text + at, sizeof usage_text - at, "%s\n", flags[k].name);
      if (w > 0) at += (size_t)w;
    } else {
      usage_line(usage_text, sizeof usage_text, &at, &flags[k], &def);
    }
  }
  return usage_text;
}

int mcp_opts_version_asked(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (argv[i] && !strcmp(argv[i], "--version")) return 1;
  return 0;
}

int mcp_opts_print_version(FILE *f, const char *program) {
  fprintf(f, "%s %s\n", program, MCP_VERSION);
  return 0;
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
    return MCP_ERR_IO;
  }
  char text[16384];
  size_t len = fread(text, 1, sizeof text - 1, f);
  int big = len == sizeof text - 1 && fgetc(f) != EOF, rd = ferror(f);
  fclose(f);
  if (rd || big) {
    snprintf(err, n, "--dgen-model %s: %s", path,
             rd ? "read error" : "larger than 16 KB: not a model file");
    return rd ? MCP_ERR_IO : MCP_ERR_ARG;
  }
  text[len] = '\0';
  if (strlen(text) != len) {
    snprintf(err, n, "--dgen-model %s: holds a NUL byte: not a model file", path);
    return MCP_ERR_ARG;
  }
  if (mcp_dgen_model_parse(text, path, m, err, n) != MCP_OK) return MCP_ERR_ARG;
  return 0;
}

/* The presets, as the flags they stand for: applied by the same parser, only
 * for flags not given, so an explicit flag always wins whatever its place.
 * `mcds` rows apply only to MCDS (the others refuse or ignore them). */
typedef struct preset_row {
  const char *flag, *value;
  int when; /* PRE_ALL, or only for MCDS, the planar biped, a map re-measured,
               the planar biped with a state error (the estimator's noise
               model: docs/results/imperfect.md), and with a model error
               too (and no --model-id given) */
} preset_row;
enum { PRE_ALL,
       PRE_MCDS,
       PRE_MCDS_BIPED2D,
       PRE_BIPED2D,
       PRE_BIPED2D_EXACT_STATE,
       PRE_FRESH,
       PRE_STATE,
       PRE_STATE_MODEL,
       PRE_NOISE,
       PRE_QUIET,
       PRE_CASSIE_MAP,
       PRE_CASSIE_FUSED };
/* The learned generator's model (models/dgen-learned.txt) was trained on
 * the planar biped's six actions: Cassie's MCDS keeps the uniform one. */
static const preset_row robot_preset[] = {{"--dgen", "learned", PRE_MCDS_BIPED2D},
                                          {"--reuse", NULL, PRE_MCDS},
                                          /* under action noise: two noise
                                             samples and a shorter discount
                                             (88 % against 82 %, 60 tuning
                                             trials, and 88 % at 200 held-out
                                             trials in docs/results/beyond.md;
                                             pooled over placebo budgets 85
                                             against 81 %, p = 0.14). What
                                             the samples buy is a re-check
                                             that vetoes a best plan falling
                                             in the deterministic model, not
                                             a model of the noise: with
                                             --plan-noise 0 the runs are bit
                                             for bit the same
                                             (docs/results/noise-tuning.md) */
                                          {"--fall-tau", "0.5", PRE_QUIET},
                                          {"--fall-tau", "0.25", PRE_NOISE},
                                          {"--noise-samples", "2", PRE_NOISE},
                                          {"--ground-fix", NULL, PRE_BIPED2D},
                                          {"--map-fusion", NULL, PRE_FRESH},
                                          {"--contact-base", NULL, PRE_STATE},
                                          {"--state-kalman", "0.3", PRE_STATE},
                                          /* the innovation gate: a report
                                             the model's prediction misses by
                                             more than 1 in 1000 restarts the
                                             filter (the prediction failed:
                                             S + 10 % model error with the
                                             ensemble 50 -> 72 %, 40 tuning
                                             trials, docs/results/imperfect.md) */
                                          {"--state-kalman-gate", "22.5", PRE_STATE},
                                          /* a noisy report with a model said
                                             to be off (--model-error or
                                             --est-model): the grid on the
                                             filter's innovations (all errors
                                             together 10 -> 42 %, 40 tuning
                                             trials) */
                                          {"--model-id-grid", "5", PRE_STATE_MODEL},
                                          /* not --foot-fusion: it halves the
                                             ground's error under the feet
                                             (6.8 -> 3.2 mm) but walks 67 of
                                             100 map + state tuning trials
                                             with and without (19 against 19
                                             discordant pairs:
                                             docs/results/imperfect.md) */
                                          /* identification, when a model error
                                             is said: 40 of 40 with a 10 % and
                                             a 20 % model error where the
                                             nominal model walks 50 % and 15 %
                                             (tuning seeds,
                                             docs/results/imperfect.md); not
                                             with a state error: 1 cm / 5 cm/s
                                             of report noise swamps the 3 mm /
                                             2 cm/s a cycle a 10 % model error
                                             shows (state error on 4242: 100 %
                                             without, 62 % with); the grid
                                             below instead */
                                          {"--model-id", "16", PRE_BIPED2D_EXACT_STATE},
                                          {"--model-id-sigma", "0.001", PRE_BIPED2D_EXACT_STATE},
                                          /* Cassie with boxes measured off:
                                             the planner's boxes 10 cm larger
                                             each side (about 2 sigma of a 5
                                             cm map; course pilot 10 of 10
                                             against 3 of 10, and no cost with
                                             exact boxes on the tuning seeds:
                                             docs/results/imperfect.md) */
                                          {"--edge-margin", "0.1", PRE_CASSIE_MAP},
                                          /* and with the boxes re-measured and
                                             fused, that margin over sqrt(maps
                                             fused): the mean's error (tuning
                                             seeds, boxes 5 cm off each cycle:
                                             course 14 against 11 of 20, field
                                             5 against 0 of 20, exact boxes 11
                                             and 7; docs/results/imperfect.md).
                                             After the margin's row: it reads
                                             the fusion and margin set by now */
                                          {"--margin-shrink", NULL, PRE_CASSIE_FUSED},
                                          {NULL, NULL, 0}};

/* Whether the reported state is off: the error configured (in process),
 * or the estimator told it is (--est-pos/--est-vel; the daemon, which
 * injects no error, from either). */
static int state_noise(const mcp_opts *o) {
  const mcp_view_cfg *v = &o->view;
  return v->err.state_pos > 0 || v->err.state_vel > 0 || v->est_pos > 0 || v->est_vel > 0;
}

/* Whether the model is said to be off: the error configured (in process),
 * or the estimator told its range (--est-model). Identification only
 * then: with none said it has nothing to find and chases what else moves
 * the robot (action noise 0.015: 67.5 % with it against 75 % without, 40
 * trials of base seed 5151; a map re-measured 2 cm off: 86.8 % against
 * 94.9 %, 38-39 of 4242; docs/results/imperfect.md). */
static int model_said(const mcp_opts *o) {
  return o->view.err.model > 0 || o->view.est_model > 0;
}

/* Whether a preset row applies to these options. */
static int preset_applies(const preset_row *r, const mcp_opts *o) {
  switch (r->when) {
    case PRE_MCDS: return o->planner.kind == MCP_PLANNER_MCDS;
    case PRE_MCDS_BIPED2D:
      return o->planner.kind == MCP_PLANNER_MCDS && o->world.domain &&
             !strcmp(o->world.domain, "biped2d");
    case PRE_BIPED2D: return o->world.domain && !strcmp(o->world.domain, "biped2d");
    case PRE_FRESH: return o->view.err.terrain_fresh && o->view.err.terrain > 0;
    case PRE_BIPED2D_EXACT_STATE:
      return o->world.domain && !strcmp(o->world.domain, "biped2d") && !state_noise(o) &&
             model_said(o);
    case PRE_NOISE: return o->episode.noise > 0;
    case PRE_QUIET: return !(o->episode.noise > 0);
    case PRE_STATE:
      return o->world.domain && !strcmp(o->world.domain, "biped2d") && state_noise(o);
    case PRE_STATE_MODEL:
      return o->world.domain && !strcmp(o->world.domain, "biped2d") && state_noise(o) &&
             model_said(o) && o->view.model_id == 0;
    case PRE_CASSIE_MAP:
      return o->world.domain && !strcmp(o->world.domain, "cassie") &&
             (o->view.err.terrain > 0 || o->view.est_terrain > 0);
    case PRE_CASSIE_FUSED:
      return o->world.domain && !strcmp(o->world.domain, "cassie") && o->view.map_fusion &&
             o->view.edge_margin > 0;
    default: return 1;
  }
}

int mcp_opts_mark_given(mcp_opts *o, const char *flag) {
  const flag_def *d = flag_find(flag);
  if (!d) return MCP_ERR_ARG;
  o->given[d - flags] = 1;
  return MCP_OK;
}

int mcp_opts_apply_preset(mcp_opts *o, char *err, size_t n) {
  if (o->preset != MCP_PRESET_ROBOT) return MCP_OK;
  for (const preset_row *r = robot_preset; r->flag; r++) {
    const flag_def *d = flag_find(r->flag);
    if (!d || o->given[d - flags] || !preset_applies(r, o)) continue;
    char *argv[3] = {(char *)"preset", (char *)r->flag, (char *)r->value};
    int i = 1;
    if (mcp_opts_parse_one(o, r->value ? 3 : 2, argv, &i, err, n) != 1) return MCP_ERR_ARG;
    o->given[d - flags] = 0; /* set by the preset, not given */
  }
  return MCP_OK;
}

const char *mcp_opts_preset_name(int preset) {
  return preset == MCP_PRESET_ROBOT ? "robot" : preset == MCP_PRESET_PAPER ? "paper"
                                                                           : "unknown";
}

int mcp_opts_preset_expansion(const mcp_opts *o, char *out, size_t n) {
  size_t at = 0;
  if (n) out[0] = '\0';
  if (o->preset != MCP_PRESET_ROBOT) return MCP_OK;
  for (const preset_row *r = robot_preset; r->flag; r++) {
    const flag_def *d = flag_find(r->flag);
    if (!d || o->given[d - flags] || !preset_applies(r, o)) continue;
    int w = snprintf(out + at, n > at ? n - at : 0, "%s%s%s%s", at ? " " : "", r->flag,
                     r->value ? " " : "", r->value ? r->value : "");
    if (w < 0 || (size_t)w >= (n > at ? n - at : 0)) return MCP_ERR_SIZE;
    at += (size_t)w;
  }
  return MCP_OK;
}

void mcp_opts_resolve_seeds(mcp_opts *o) {
  o->planner.seed = mcp_rng_derive(o->seed, STREAM_PLANNER);
  o->episode.noise_seed = mcp_rng_derive(o->seed, STREAM_NOISE);
  o->view.seed = mcp_rng_derive(o->seed, STREAM_ERRORS);
}

int mcp_opts_resolve(mcp_opts *o, const mcp_domain *dom, char *err,
                     size_t n) {
  if (mcp_opts_apply_preset(o, err, n) != MCP_OK) return MCP_ERR_ARG;
  if (o->planner.dgen_kind == MCP_DGEN_LEARNED || o->dgen_model) {
    /* As given, else found as the other models are (model_path.h). */
    char buf[4096], why[2048];
    const char *path = o->dgen_model;
    if (!path) {
      if (mcp_model_path(NULL, "dgen-learned.txt", buf, sizeof buf, why,
                         sizeof why) != MCP_OK) {
        snprintf(err, n, "--dgen learned: %s (or give --dgen-model FILE)", why);
        return MCP_ERR_IO;
      }
      path = buf;
    }
    int rc = mcp_opts_load_dgen_model(path, &o->planner.dgen_model, err, n);
    if (rc != MCP_OK) return rc;
    if (o->planner.dgen_model.n_actions != dom->n_actions) {
      snprintf(err, n, "--dgen-model %s: made for %d actions, %s has %d", path,
               o->planner.dgen_model.n_actions, dom->name, dom->n_actions);
      return MCP_ERR_CONFIG;
    }
  }
  int a = dom->default_action;
  if (o->action) {
    a = mcp_opts_action_index(dom, o->action);
    if (a < 0) {
      int k = snprintf(err, n, "--action: unknown action '%s' for %s; actions:",
                       quote(o->action).s, dom->name);
      for (int j = 0; j < dom->n_actions && k > 0 && (size_t)k < n; j++)
        k += snprintf(err + k, n - (size_t)k, " %s", dom->action_names[j]);
      return MCP_ERR_ARG;
    }
  }
  o->planner.blind_action = a;
  o->episode.first_action = a;
  mcp_opts_resolve_seeds(o);
  /* Sampled worlds are scored by the noise samples: at least one each. */
  if (o->view.world_samples > o->planner.noise_samples)
    o->planner.noise_samples = o->view.world_samples;
  /* The planner's noise model defaults to the world's. */
  o->planner.plan_noise = o->plan_noise_set ? o->plan_noise : o->episode.noise;
  return 0;
}

int mcp_opts_parse(mcp_opts *o, mcp_opts_own_fn own, void *user, int argc, char **argv,
                   char *err, size_t n) {
  for (int i = 1; i < argc; i++) {
    const char *f = argv[i];
    int rc = mcp_opts_parse_one(o, argc, argv, &i, err, n);
    if (rc == 0 && own) rc = own(user, argc, argv, &i, err, n);
    if (rc == 0) {
      /* Quoted up to 80 bytes: a long argument stays recognisable and the
       * message whole. */
      snprintf(err, n, "unknown flag '%s' (see --help)", quote(f).s);
      return MCP_ERR_ARG;
    }
    if (rc < 0) return MCP_ERR_ARG;
  }
  return MCP_OK;
}

mcp_world *mcp_opts_world_open(mcp_opts *o, char *err, size_t n) {
  mcp_world *w = mcp_world_create_on(&o->world, o->terrain_data, err, n);
  if (w && mcp_opts_resolve(o, mcp_world_domain(w), err, n)) {
    mcp_world_free(w);
    return NULL;
  }
  return w;
}

int mcp_opts_planner_why(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                         char *err, size_t n) {
  char why[256];
  int e = mcp_planner_check(cfg, dom, why, sizeof why);
  if (e == MCP_OK) {
    snprintf(err, n, "planner: %s", mcp_strerror(MCP_ERR_CONFIG));
    return e;
  }
  /* The planner's reason starts with the id of the config field it refuses
   * (planner.h); the flag table knows which flag fills that field. */
  size_t id = strcspn(why, " :");
  for (int k = 0; k < N_FLAGS; k++) {
    const char *fd = flags[k].field;
    if (fd && strlen(fd) == id && !strncmp(why, fd, id)) {
      snprintf(err, n, "planner (%s): %s%s", mcp_planner_name(cfg->kind), flags[k].name,
               why + id);
      return e;
    }
  }
  snprintf(err, n, "planner (%s): %s", mcp_planner_name(cfg->kind), why);
  return e;
}
