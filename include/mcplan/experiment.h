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

#ifdef __cplusplus
extern "C" {
#endif

/* Longest domain or terrain name a results file may hold. */
#define MCP_EXP_NAME 24
/* Most values in one grid list. */
#define MCP_EXP_MAX_LIST 64
/* Longest results line written (a row is far shorter). */
#define MCP_EXP_LINE 512

/* One configuration: the key of a results row, with the trial index.
 * The blind planner ignores horizon, budget and cp: they are 0 in its key. */
typedef struct mcp_exp_config {
  char domain[MCP_EXP_NAME];
  char terrain[MCP_EXP_NAME];
  mcp_planner_kind planner;
  int no_seed;     /* MCDS without its seed plan: named "mcds-noseed" */
  double horizon;  /* s */
  double budget;   /* simulated s per cycle */
  double noise;    /* m/s per simulator call */
  double cp;       /* UCB1 constant as used (the planner's default if none
                      was given) */
  double duration; /* s per trial */
} mcp_exp_config;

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
  double sim_mean, sim_max;  /* simulated s per cycle */
  double rollouts_mean;
  double wall_ms_mean, wall_ms_max; /* the only machine-dependent columns */
} mcp_exp_row;

/* Number of CSV columns and the header line (without newline). The two
 * wall-time columns come last so `cut -d, -f1-19` compares runs. */
#define MCP_EXP_COLUMNS 21
const char *mcp_exp_header(void);

/* A grid's planner names: the planner kinds ("blind", "uct", "mcds") and
 * the ablation "mcds-noseed" (MCDS starting every cycle without last
 * cycle's plan). Parse: 0, or -1 for an unknown name. */
const char *mcp_exp_planner_name(const mcp_exp_config *c);
int mcp_exp_planner_parse(const char *name, mcp_planner_kind *kind,
                          int *no_seed);

/* Write `row` as one CSV line with its newline into buf (NUL-terminated).
 * Numbers are the shortest text that reads back to the same double.
 * Returns the length, or -1 if it does not fit. */
int mcp_exp_row_format(const mcp_exp_row *row, char *buf, size_t n);
/* Parse one CSV line (newline optional). Returns 0, or -1 with a reason. */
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

int mcp_exp_rows_push(mcp_exp_rows *r, const mcp_exp_row *row);
void mcp_exp_rows_free(mcp_exp_rows *r);
/* Sort by key; returns the index of the first duplicate key after
 * sorting, or -1 if the keys are unique. */
long mcp_exp_rows_sort(mcp_exp_rows *r);

/* Read a results file. An absent or empty file gives no rows. The header
 * must match and every complete line must parse; a last line without its
 * newline (a write cut short) is dropped and its byte offset returned in
 * *partial_at (else -1), so the caller can cut it off before appending.
 * Returns 0, or -1 with a reason naming the file and line. */
int mcp_exp_load(const char *path, mcp_exp_rows *rows, long *partial_at,
                 char *why, size_t why_len);
/* Write header and rows to `path` through a temporary file in the same
 * directory and rename(), so a reader never sees half a file. */
int mcp_exp_write_atomic(const char *path, const mcp_exp_rows *rows,
                         char *why, size_t why_len);
/* Combine results files into `out` (which must be absent or empty):
 * headers must match, a (configuration, trial) may appear once, and a
 * trial index must carry the same seeds in every file. Sorted output.
 * Returns 0, or -1 with a reason. */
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
  double rate, rate_lo, rate_hi; /* Wilson 95 % */
  long n_vel;                    /* successful trials */
  double vel_mean, vel_lo, vel_hi; /* t interval (lo clamped at 0); NAN
                                      if undefined */
  double sim_mean, wall_ms_mean;   /* over all trials */
} mcp_exp_summary;

/* Summaries of sorted, key-unique rows, one per configuration, in key
 * order, into a freshly allocated array (*out, free()). Returns the count
 * or -1 when out of memory. */
long mcp_exp_summarize(const mcp_exp_rows *rows, mcp_exp_summary **out);
/* The summary as an aligned table for people, as CSV, as Markdown. */
void mcp_exp_summary_print(FILE *f, const mcp_exp_summary *s, long n);
void mcp_exp_summary_csv(FILE *f, const mcp_exp_summary *s, long n);
void mcp_exp_summary_md(FILE *f, const mcp_exp_summary *s, long n);

/* The grid and how to run it. */
typedef struct mcp_exp_spec {
  const char *domain;
  const char *model; /* cassie MJCF; NULL = default */
  int n_planners, n_horizons, n_budgets, n_noises, n_cps, n_terrains;
  mcp_planner_kind planners[MCP_EXP_MAX_LIST];
  int planner_no_seed[MCP_EXP_MAX_LIST]; /* with planners[]: "mcds-noseed" */
  double horizons[MCP_EXP_MAX_LIST], budgets[MCP_EXP_MAX_LIST];
  double noises[MCP_EXP_MAX_LIST], cps[MCP_EXP_MAX_LIST];
  const char *terrains[MCP_EXP_MAX_LIST]; /* NULL: the domain's default */
  long trials;
  uint64_t seed;     /* base seed */
  double duration;   /* s per trial */
  int shard_k, shard_n; /* this run takes units with unit % shard_n == shard_k
                           (0-based k) */
  int jobs;          /* worker processes */
  int resume;
  int progress;      /* 0 none, 1 on stderr */
  const char *out;   /* results CSV */
  const char *summary_csv, *summary_md; /* summary files, or NULL */
} mcp_exp_spec;

/* Defaults: biped2d on its default terrain, blind, horizon 3, budget 30,
 * noise 0, the planner's cp, 10 trials, seed 1, 30 s, shard 0/1, 1 job,
 * progress on. */
void mcp_exp_spec_default(mcp_exp_spec *s);

/* Expand the grid into configurations (blind collapses over horizon,
 * budget and cp), in grid order, into a freshly allocated array. Terrains
 * must be named here (mcp_exp_run names NULL ones). Returns the count, or
 * -1 with a reason (an empty list, a bad name). */
long mcp_exp_configs(const mcp_exp_spec *s, mcp_exp_config **out, char *why,
                     size_t why_len);

/* Trial i's seeds: terrain seed and run seed (the run seed is mcplan-run's
 * --seed, from which planner and noise streams derive). */
void mcp_exp_trial_seeds(uint64_t base, long trial, uint64_t *terrain_seed,
                         uint64_t *seed);

/* Nonzero when unit `u` belongs to shard k of n (0-based). */
int mcp_exp_shard_has(long u, int k, int n);

/* Run one trial into `row` (the world is built for it). Returns MCP_OK or
 * an error code with a reason. */
int mcp_exp_run_trial(const mcp_exp_spec *s, const mcp_exp_config *c,
                      long trial, mcp_exp_row *row, char *why, size_t why_len);

/* Run the spec: check the results file (absent/empty, or valid and
 * --resume), run the missing units of this shard with `jobs` workers
 * appending each row as it finishes, then sort the file. Returns 0 when
 * done, 2 for bad input or a bad results file (message on stderr, the file
 * untouched), 1 if a trial failed to run. */
int mcp_exp_run(const mcp_exp_spec *s);

/* Summarize an existing results file (stdout, and the spec's summary
 * files). Returns 0, 2 for a bad file, 1 if a summary cannot be written. */
int mcp_exp_report(const mcp_exp_spec *s, const char *path);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_EXPERIMENT_H */
