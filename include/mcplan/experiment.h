/* Experiments: many episodes over a grid of configurations.
 *
 * A grid is the cross product of planners, horizons, budgets, noise levels,
 * UCT constants and terrains; every configuration runs the same trials
 * 0..N-1. Trial i's terrain seed and run seed derive from the base seed and
 * i alone, so every configuration walks the same terrains with the same
 * noise and planner streams: comparisons are paired. A row of the results
 * file records one trial; `mcplan-run --terrain-seed T --seed S` with the
 * row's configuration replays it.
 *
 * The unit of work is (trial, configuration), numbered trial-major:
 * unit = trial * n_configs + config. Shards and workers take units, so
 * the results never depend on how the work was split. Rows are keyed by
 * configuration and trial; a finished results file is sorted by that key.
 */
#ifndef MCPLAN_EXPERIMENT_H
#define MCPLAN_EXPERIMENT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "mcplan/planner.h"
#include "mcplan/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest domain or terrain name a results file may hold. */
#define MCP_EXP_NAME 24
/* Most values in one grid list. */
#define MCP_EXP_MAX_LIST 64
/* Most generators in one grid. */
#define MCP_MAX_LIST_DGEN MCP_DGEN__COUNT
/* Longest results line written (a row is far shorter; version 8's header
 * is 535 characters). */
#define MCP_EXP_LINE 1024

/* One configuration: the key of a results row, with the trial index.
 * The blind planner ignores horizon, budget and cp: they are 0 in its key. */
typedef struct mcp_exp_config {
  char domain[MCP_EXP_NAME];
  char terrain[MCP_EXP_NAME];
  mcp_planner_kind planner;
  int no_seed;        /* MCDS without its seed plan: named "mcds-noseed" */
  int uct_choice;     /* UCT's final choice (mcp_uct_choice): "uct-visits",
                      "uct-best" */
  int reroot;         /* UCT keeping its subtree: "uct-reroot" */
  int noise_tree;     /* MCDS with its noise samples in the tree:
                      "mcds-tree" (cfg.noise_tree) */
  int noise_samples;  /* plans scored under K noise samples (0: the
                        deterministic model); its own column (20th,
                        before the wall times), so results files of the
                        previous version still load (with 0) */
  double fall_tau;    /* the reward's fall_tau, s (0: the paper's; --fall-tau);
                         its own column, after noise_samples */
  mcp_dgen_kind dgen; /* MCDS's discrepancy generator (uniform otherwise) */
  int reuse;          /* MCDS --reuse (0 otherwise) */
  double horizon;     /* s */
  double budget;      /* simulated s per cycle */
  double noise;       /* m/s per simulator call */
  double cp;          /* UCB1 constant as used (the planner's default if none
                      was given) */
  double duration;    /* s per trial */
  /* Version 5: the preset (0 paper, 1 robot: its expansion is in the
   * columns above and below). */
  int preset;
  /* What the planner is told and what it does about it, as the view takes
   * it (mcp_view_cfg; the fields without a column stay 0). Version 5: the
   * imperfect model (err's terrain, terrain_fresh, state_pos, state_vel,
   * model) and ground_fix, map_fusion (with a fresh map error),
   * edge_margin (m), world_samples (K, 0: none). Version 6: the
   * planner-side state estimator (contact_base, leg_velocity,
   * state_filter, state_filter_axes, state_kalman) and online
   * identification of the world's parameters (model_id K hypotheses, 0 =
   * off; model_id_sigma m, 0 = its default). Version 7: the Kalman
   * filter's innovation gate (state_kalman_gate, a chi-square bound, 0 =
   * off) and the grid identification (model_id_grid G values a
   * parameter, 0 = off; model_id_params, bit k: parameter k + 1, 0 = its
   * default set). Version 8: foot_fusion (the top under a felt foot fused
   * from the map and the reports' foot heights; 1 only with a position
   * error and a map error). Version 9: margin_shrink (the margin over
   * sqrt(maps fused); 1 only with map_fusion and an edge_margin).
   * err.world_model stays NULL:
   * the file is the spec's, named by world_model below. */
  mcp_view_cfg view;
  /* The --world-model file's name without folder and extension ("" = the
   * planner's own). */
  char world_model[MCP_EXP_NAME];
  double noise_share; /* the budget's share for noise re-checks (0.1; the
                         blind walker's key keeps it 0.1 too) */
} mcp_exp_config;

/* Why a trial ended (the results file's cause column). */
enum {
  MCP_EXP_CAUSE_NONE = 0, /* a success */
  MCP_EXP_CAUSE_FALL,     /* fell */
  MCP_EXP_CAUSE_OBSTACLE, /* touched an obstacle */
  MCP_EXP_CAUSE_SHORT,    /* upright but short of the world's rule */
  MCP_EXP_CAUSE_UNKNOWN,  /* a failure in a file older than version 5 */
  MCP_EXP_CAUSE__COUNT
};
const char *mcp_exp_cause_name(int cause);
int mcp_exp_cause_parse(const char *name);
/* "paper" (0) and "robot" (1), as in --preset. */
const char *mcp_exp_preset_name(int preset);
int mcp_exp_preset_parse(const char *name);

/* One trial's results row. */
typedef struct mcp_exp_row {
  mcp_exp_config cfg;
  long trial;
  uint64_t terrain_seed, seed;
  int success;
  double fell_at;            /* s; NAN if it did not fall */
  double rms_velocity_error; /* m/s over the time alive */
  double distance;           /* m */
  int cycles;
  double sim_mean, sim_max; /* simulated s per cycle */
  double rollouts_mean;
  int cause;                        /* MCP_EXP_CAUSE_* */
  double wall_ms_mean, wall_ms_max; /* the only machine-dependent columns */
} mcp_exp_row;

/* Number of CSV columns and the header line (without newline). The two
 * wall-time columns come last so `cut -d, -f1-23` compares runs. Columns
 * 20-23 (dgen, reuse, noise_samples, fall_tau) came later: a file of the
 * first version (21 columns, no dgen, reuse, noise_samples, fall_tau), of
 * the second (23, no noise_samples, fall_tau) or of the third (24, no
 * fall_tau) reads with their defaults (uniform, 0, 0, 0), and --resume
 * rewrites it in this version first. Versions 5 to 9 (38, 45, 48, 49, 50
 * columns) each added theirs just before the wall times, read the same
 * way (version 7's three with 0: gate off, no grid; version 8's
 * foot_fusion and version 9's margin_shrink with 0). */
#define MCP_EXP_VERSION 9
#define MCP_EXP_COLUMNS 50
#define MCP_EXP_COLUMNS_V8 49
#define MCP_EXP_COLUMNS_V7 48
#define MCP_EXP_COLUMNS_V6 45
#define MCP_EXP_COLUMNS_V5 38
#define MCP_EXP_COLUMNS_V4 25
#define MCP_EXP_COLUMNS_V3 24
#define MCP_EXP_COLUMNS_V2 23
#define MCP_EXP_COLUMNS_V1 21
const char *mcp_exp_header(void);
const char *mcp_exp_header_v8(void);
const char *mcp_exp_header_v7(void);
const char *mcp_exp_header_v6(void);
const char *mcp_exp_header_v5(void);
const char *mcp_exp_header_v4(void);
const char *mcp_exp_header_v3(void);
const char *mcp_exp_header_v2(void);
const char *mcp_exp_header_v1(void);
/* 1 if `path` begins with an older version's header (v1 to v8), else 0. */
int mcp_exp_file_old(const char *path);

/* A grid's planner names: the planner kinds ("blind", "uct", "mcds") and
 * the ablation "mcds-noseed" (MCDS starting every cycle without last
 * cycle's plan). Parse: MCP_OK, or MCP_ERR_ARG for an unknown name. */
const char *mcp_exp_planner_name(const mcp_exp_config *c);
int mcp_exp_planner_parse(const char *name, mcp_planner_kind *kind,
                          int *no_seed);
/* The same for every variant name (also "uct-visits", "uct-best",
 * "uct-reroot" and "sampling"): sets c's planner, no_seed, uct_choice and
 * reroot. MCP_OK, or MCP_ERR_ARG for an unknown name. */
int mcp_exp_planner_parse_cfg(const char *name, mcp_exp_config *c);
/* A configuration's name for people (summaries, figures): the planner
 * name, then "/GENERATOR" unless uniform and "+reuse" with reuse, e.g.
 * "mcds/hazard+reuse"; written into buf (n >= 40) when it is not just the
 * planner name. */
const char *mcp_exp_config_label(const mcp_exp_config *c, char *buf,
                                 size_t n);

/* The imperfect model and preset of a configuration for people, each
 * part with a leading space (" @robot te=0.02 me=0.1 +gfix"; "" if none). */
const char *mcp_exp_config_errors(const mcp_exp_config *c, char *buf, size_t n);

/* Write `row` as one CSV line with its newline into buf (NUL-terminated).
 * Numbers are the shortest text that reads back to the same double.
 * Returns the length, or MCP_ERR_SIZE if it does not fit. */
int mcp_exp_row_format(const mcp_exp_row *row, char *buf, size_t n);
/* Column k's text of `row` (as the row format writes it) into out; its
 * length, MCP_ERR_ARG (no column k) or MCP_ERR_SIZE (does not fit). */
int mcp_exp_row_field(const mcp_exp_row *row, int k, char *out, size_t n);
/* Parse one CSV line (newline optional). Returns MCP_OK, or MCP_ERR_ARG
 * with a reason. */
int mcp_exp_row_parse(const char *line, mcp_exp_row *row, char *why,
                      size_t why_len);
/* Total order on (configuration, trial); 0 only for the same key. */
int mcp_exp_row_cmp(const mcp_exp_row *a, const mcp_exp_row *b);
/* Nonzero when two rows have the same configuration (trial ignored). */
int mcp_exp_config_eq(const mcp_exp_config *a, const mcp_exp_config *b);
/* Shortest decimal text of x that strtod reads back exactly ("" for NAN). */
void mcp_exp_fmt_double(char *buf, size_t n, double x);

/* A growable array of rows. */
typedef struct mcp_exp_rows {
  mcp_exp_row *v;
  size_t n, cap;
} mcp_exp_rows;

/* MCP_OK, or MCP_ERR_SIZE when out of memory. */
int mcp_exp_rows_push(mcp_exp_rows *r, const mcp_exp_row *row);
void mcp_exp_rows_free(mcp_exp_rows *r);
/* Sort by key. Returns 0 if the keys are unique, else MCP_ERR_ARG with the
 * index of the first duplicate (after sorting) in *dup (may be NULL). */
int mcp_exp_rows_sort(mcp_exp_rows *r, long *dup);

/* Read a results file. An absent or empty file gives no rows. The header
 * must match and every complete line must parse; a last line without its
 * newline (a write cut short) is dropped and its byte offset returned in
 * *partial_at (else -1), so the caller can cut it off before appending.
 * Returns MCP_OK; MCP_ERR_IO (it cannot be read), MCP_ERR_ARG (not a
 * results file of a known version, a damaged line) or MCP_ERR_SIZE (out
 * of memory), with a reason naming the file and line. */
int mcp_exp_load(const char *path, mcp_exp_rows *rows, long *partial_at,
                 char *why, size_t why_len);
/* Write header and rows to `path` through a temporary file in the same
 * directory and rename(), so a reader never sees half a file. MCP_OK,
 * or MCP_ERR_IO / MCP_ERR_SIZE with a reason. */
int mcp_exp_write_atomic(const char *path, const mcp_exp_rows *rows,
                         char *why, size_t why_len);
/* Combine results files into `out` (which must be absent or empty):
 * headers must match, a (configuration, trial) may appear once, and a
 * trial index must carry the same seeds in every file. Sorted output.
 * Returns MCP_OK, or with a reason MCP_ERR_ARG (the inputs disagree or
 * `out` is not empty), MCP_ERR_IO or MCP_ERR_SIZE. */
int mcp_exp_merge(const char *out, const char *const *in, int n_in,
                  char *why, size_t why_len);

/* Statistics. */
/* 95 % (or any z) Wilson score interval for k successes in n trials. */
void mcp_exp_wilson(long k, long n, double z, double *lo, double *hi);
/* Two-sided 97.5 % quantile of Student's t with `df` degrees of freedom. */
double mcp_exp_t975(long df);

/* The summary of one configuration. */
typedef struct mcp_exp_summary {
  mcp_exp_config cfg;
  long n, successes;
  double rate, rate_lo, rate_hi;     /* Wilson 95 % */
  long n_vel;                        /* successful trials */
  double vel_mean, vel_lo, vel_hi;   /* t interval (lo clamped at 0); NAN
                                      if undefined */
  double sim_mean, wall_ms_mean;     /* over all trials */
  long causes[MCP_EXP_CAUSE__COUNT]; /* trials by terminal cause */
} mcp_exp_summary;

/* Summaries of sorted, key-unique rows, one per configuration, in key
 * order, into a freshly allocated array (*out, free()). Returns the count
 * or MCP_ERR_SIZE when out of memory. */
long mcp_exp_summarize(const mcp_exp_rows *rows, mcp_exp_summary **out);
/* The summary as an aligned table for people, as CSV, as Markdown. */
void mcp_exp_summary_print(FILE *f, const mcp_exp_summary *s, long n);
void mcp_exp_summary_csv(FILE *f, const mcp_exp_summary *s, long n);
void mcp_exp_summary_md(FILE *f, const mcp_exp_summary *s, long n);

/* The grid and how to run it (exp_spec.c). */
/* Most worker processes. */
#define MCP_EXP_MAX_JOBS 256

typedef struct mcp_exp_spec {
  const char *domain;
  const char *model;       /* cassie MJCF; NULL = default */
  const char *dgen_model;  /* --dgen learned's model; NULL = default */
  const char *world_model; /* --world-model: the truth's MJCF (NULL: model);
                              rows name it by world_model_label */
  char world_model_label[MCP_EXP_NAME];
  int n_planners, n_horizons, n_budgets, n_noises, n_cps, n_terrains;
  mcp_planner_kind planners[MCP_EXP_MAX_LIST];
  int planner_no_seed[MCP_EXP_MAX_LIST];    /* with planners[]: "mcds-noseed" */
  int planner_uct_choice[MCP_EXP_MAX_LIST]; /* with planners[]: "uct-visits" */
  int planner_reroot[MCP_EXP_MAX_LIST];     /* with planners[]: "uct-reroot" */
  int planner_noise_tree[MCP_EXP_MAX_LIST]; /* with planners[]: "mcds-tree" */
  int n_ksamples;                           /* --noise-samples list (0: 0) */
  int ksamples[MCP_EXP_MAX_LIST];
  int n_fall_taus; /* --fall-tau list (0: 0) */
  double fall_taus[MCP_EXP_MAX_LIST];
  /* MCDS only (other planners run once per value): generators and reuse. */
  int n_dgens, n_reuses;
  mcp_dgen_kind dgens[MCP_MAX_LIST_DGEN];
  int reuses[2];
  double horizons[MCP_EXP_MAX_LIST], budgets[MCP_EXP_MAX_LIST];
  double noises[MCP_EXP_MAX_LIST], cps[MCP_EXP_MAX_LIST];
  const char *terrains[MCP_EXP_MAX_LIST]; /* NULL: the domain's default */
  /* Version 5's axes: presets (MCP_PRESET_*; a robot configuration gets
   * the preset's settings for the axes not in `given`), the imperfect
   * model (0 values: none) and --ground-fix (0/1). Terrain, state and
   * ground-fix axes vary for planners only; model error for every one. */
  int n_presets, presets[2];
  int n_terrain_errors, n_state_pos, n_state_vel, n_model_errors, n_ground_fixes;
  double terrain_errors[MCP_EXP_MAX_LIST], state_pos[MCP_EXP_MAX_LIST];
  double state_vel[MCP_EXP_MAX_LIST], model_errors[MCP_EXP_MAX_LIST];
  int ground_fixes[2];
  int n_world_samples, world_samples[MCP_EXP_MAX_LIST];
  int n_map_fusions, map_fusions[2];
  int n_edge_margins;
  double edge_margins[MCP_EXP_MAX_LIST];
  int n_noise_shares;
  double noise_shares[MCP_EXP_MAX_LIST];
  /* Version 6: --model-id K and --model-id-sigma S lists. */
  int n_model_ids, model_ids[MCP_EXP_MAX_LIST];
  int n_model_id_sigmas;
  double model_id_sigmas[MCP_EXP_MAX_LIST];
  /* Version 7: --state-kalman-gate G and --model-id-grid G lists (each for
   * the configurations with a Kalman filter), --model-id-params one value
   * a file (for the configurations with a grid; the shared table's mask). */
  int n_kalman_gates;
  double kalman_gates[MCP_EXP_MAX_LIST];
  int n_model_id_grids, model_id_grids[MCP_EXP_MAX_LIST];
  unsigned model_id_params;
  /* Version 8: --foot-fusion 0/1 (for the configurations with a position
   * error and a map error: the others run once, with 0). */
  int n_foot_fusions, foot_fusions[2];
  /* Version 9: --margin-shrink 0/1 (for the configurations with map
   * fusion and a margin: the others run once, with 0). */
  int n_margin_shrinks, margin_shrinks[2];
  int terrain_fresh; /* --terrain-error-fresh for every terrain error */
  /* Version 6: the state estimator's options, one value for every
   * planner configuration (--contact-base, --leg-velocity 0|1,
   * --state-filter A, --state-filter-axes LIST); a robot preset's
   * configuration gets the preset's where not given. */
  int contact_base, leg_velocity, state_filter_axes;
  double state_filter, state_kalman; /* and --state-kalman Q */
  double state_kalman_bias;          /* --state-kalman-bias QB: every configuration
                                        with a Kalman filter (not a column of
                                        the results file) */
  unsigned given;                    /* the axes given explicitly: 1 << MCP_EXP_GIVEN_* */
  long trials;
  uint64_t seed;        /* base seed */
  double duration;      /* s per trial */
  int shard_k, shard_n; /* this run takes units with unit % shard_n == shard_k
                           (0-based k) */
  int jobs;             /* worker processes */
  int resume;
  const char *out; /* results CSV */
  /* --terrain-file: every trial walks these lists (the trial's terrain
   * seed is then unused); the results name the terrain `terrain_label`
   * (the file's name without folder and extension). NULL: generators. */
  const struct mtf_terrain *terrain_data;
  char terrain_label[MCP_EXP_NAME];
} mcp_exp_spec;

enum { MCP_EXP_GIVEN_DGEN,
       MCP_EXP_GIVEN_REUSE,
       MCP_EXP_GIVEN_FALL_TAU,
       MCP_EXP_GIVEN_GROUND_FIX,
       MCP_EXP_GIVEN_WORLD_SAMPLES,
       MCP_EXP_GIVEN_NOISE_SHARE,
       MCP_EXP_GIVEN_MAP_FUSION,
       MCP_EXP_GIVEN_EDGE_MARGIN,
       MCP_EXP_GIVEN_CONTACT_BASE,
       MCP_EXP_GIVEN_LEG_VELOCITY,
       MCP_EXP_GIVEN_STATE_FILTER,
       MCP_EXP_GIVEN_STATE_KALMAN,
       MCP_EXP_GIVEN_MODEL_ID,
       MCP_EXP_GIVEN_MODEL_ID_SIGMA,
       MCP_EXP_GIVEN_NOISE_SAMPLES,
       MCP_EXP_GIVEN_STATE_KALMAN_GATE,
       MCP_EXP_GIVEN_MODEL_ID_GRID,
       MCP_EXP_GIVEN_MODEL_ID_PARAMS,
       MCP_EXP_GIVEN_FOOT_FUSION,
       MCP_EXP_GIVEN_MARGIN_SHRINK,
       MCP_EXP_GIVEN__COUNT };

/* Defaults: biped2d on its default terrain, blind, horizon 3, budget 30,
 * noise 0, the planner's cp, 10 trials, seed 1, 30 s, shard 0/1, 1 job. */
void mcp_exp_spec_default(mcp_exp_spec *s);

/* Storage for the names of default terrains that resolve fills in. */
typedef struct mcp_exp_names {
  char v[MCP_EXP_MAX_LIST][MCP_EXP_NAME];
} mcp_exp_names;

/* Check the run's settings (results file named, trials, shard, jobs) and
 * name the domain's default terrain where the spec leaves it NULL (the
 * results file keys rows by name), in `names`, which must outlive `s`.
 * Returns MCP_OK or MCP_ERR_CONFIG with a reason. */
int mcp_exp_spec_resolve(mcp_exp_spec *s, mcp_exp_names *names, char *why,
                         size_t why_len);

/* Expand the grid into configurations (blind collapses over horizon,
 * budget and cp), in grid order, into a freshly allocated array. Terrains
 * must be named here (resolve names NULL ones). Returns the count, or a
 * negative MCP_ERR_* with a reason (an empty list, a bad name). */
long mcp_exp_spec_configs(const mcp_exp_spec *s, mcp_exp_config **out,
                          char *why, size_t why_len);

/* Nonzero when unit `u` belongs to shard k of n (0-based). */
int mcp_exp_spec_shard_has(long u, int k, int n);

/* The units of this shard whose rows are not in `done` (sorted; NULL:
 * none done), in unit order, into a fresh array (*out, free() it even on
 * failure); *n_slice gets the shard's unit count. Returns the count or
 * MCP_ERR_SIZE. */
long mcp_exp_spec_pending(const mcp_exp_spec *s, const mcp_exp_config *cfgs,
                          long n_cfg, const mcp_exp_rows *done, long **out,
                          long *n_slice);

/* One trial (exp_trial.c). */
/* Trial i's seeds: terrain seed and run seed (the run seed is mcplan-run's
 * --seed, from which planner and noise streams derive). */
void mcp_exp_trial_seeds(uint64_t base, long trial, uint64_t *terrain_seed,
                         uint64_t *seed);

/* A process's reusable world, planner workspace and state (the world is
 * rebuilt only when the terrain or its seed changes). */
typedef struct mcp_exp_trial {
  const mcp_exp_spec *spec;
  struct mcp_world *world; /* the truth */
  struct mcp_view *view;   /* the planner's view of it (NULL: the world
                                itself), this trial's */
  int perturbed;           /* the world carries a trial's model error */
  char terrain[MCP_EXP_NAME];
  uint64_t terrain_seed;
  void *pbuf, *state;
  size_t pcap, scap;
} mcp_exp_trial;

void mcp_exp_trial_init(mcp_exp_trial *r, const mcp_exp_spec *s);
void mcp_exp_trial_free(mcp_exp_trial *r);
/* Build configuration `c`'s world and planner with trial 0's seeds, to
 * refuse a configuration before anything runs. MCP_OK or MCP_ERR_*. */
int mcp_exp_trial_check(mcp_exp_trial *r, const mcp_exp_config *c, char *why,
                        size_t why_len);
/* Run trial `trial` of `c` into `row`. MCP_OK or MCP_ERR_* with a reason. */
int mcp_exp_trial_run(mcp_exp_trial *r, const mcp_exp_config *c, long trial,
                      mcp_exp_row *row, char *why, size_t why_len);
/* The same with a runner of its own (built and freed here). */
int mcp_exp_trial_once(const mcp_exp_spec *s, const mcp_exp_config *c,
                       long trial, mcp_exp_row *row, char *why,
                       size_t why_len);

/* Worker processes (exp_pool.c). */
typedef struct mcp_exp_pool_ops {
  /* Unit q (0 .. n-1) as one line with its newline (shorter than
   * PIPE_BUF) into `line`; in a worker process when jobs > 1. MCP_OK or
   * MCP_ERR_* with a reason (the pool then stops handing out units). */
  int (*work)(void *user, long q, char *line, size_t n, char *why,
              size_t why_len);
  /* In the calling process, each line as it arrives. MCP_OK or MCP_ERR_*. */
  int (*sink)(void *user, const char *line, char *why, size_t why_len);
  /* In each worker after its last unit (may be NULL). */
  void (*fini)(void *user);
  void *user;
} mcp_exp_pool_ops;

/* Run units 0 .. n-1 with `jobs` forked workers (1: in this process).
 * Returns MCP_OK, the first failure's code with its reason (a worker's
 * comes back through the pipe), or MCP_ERR_IO (fork, pipe, a worker that
 * died). */
int mcp_exp_pool_run(int jobs, long n, const mcp_exp_pool_ops *ops,
                     char *why, size_t why_len);

/* The results file's lock (exp_lock.c): one run per file. Opens (creates)
 * `path` and takes a write lock on it into *fd. MCP_OK, or MCP_ERR_ARG
 * ("in use by another run", cannot open). */
int mcp_exp_lock_take(const char *path, int *fd, char *why, size_t why_len);
void mcp_exp_lock_release(int fd);

/* A line for the user (a program prints it). */
typedef void (*mcp_exp_note_fn)(void *user, const char *text);

/* The results file before a run (exp_resume.c): absent or empty (*fresh),
 * or, with --resume, valid, key-unique and of the same base seed; its rows
 * into `done` (sorted). A cut-off last line is cut off (and `note` told).
 * Returns MCP_OK, or MCP_ERR_ARG with a reason (the file left as it was). */
int mcp_exp_resume_check(const mcp_exp_spec *s, mcp_exp_rows *done,
                         int *fresh, mcp_exp_note_fn note, void *user,
                         char *why, size_t why_len);

/* What a run tells its program (any member may be NULL). */
typedef struct mcp_exp_events {
  /* After every row appended (final 0), and once at the end (final 1):
   * rows done of `total` pending; `earlier` were in the file before. */
  void (*progress)(void *user, long done, long total, long earlier,
                   int final);
  mcp_exp_note_fn note;
  void *user;
} mcp_exp_events;

/* Run the spec (exp_run.c): check it and every configuration, lock and
 * check the results file, run the missing units of this shard with `jobs`
 * workers appending each row as it finishes, then sort the file; `rows`
 * (may be NULL; free it in any case) receives the sorted rows for a
 * summary. Returns MCP_OK; MCP_ERR_CONFIG (bad spec, world or planner) or
 * MCP_ERR_ARG (a results file refused) before anything was written, the
 * file left as it was; anything else once the run began (a trial that
 * failed, MCP_ERR_IO for a write), with a reason. */
int mcp_exp_run(const mcp_exp_spec *s, const mcp_exp_events *ev,
                mcp_exp_rows *rows, char *why, size_t why_len);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_EXPERIMENT_H */
