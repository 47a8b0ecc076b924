/* Command-line options shared by the mcplan programs.
 *
 * Every program takes the same flags for the world, the planner and the
 * episode, so a run in process (mcplan-run), over LCM (mcplan-sim with
 * mcplan-planner) and in a sweep (mcplan-experiment) are described alike.
 * Parsing is strict: a number must be a whole, finite number in range, and
 * every error names the flag. Programs exit with status 2 on a bad flag.
 */
#ifndef MCPLAN_OPTS_H
#define MCPLAN_OPTS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "mcplan/planner.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Presets (--preset): named sets of flags applied under the flags given. */
enum { MCP_PRESET_PAPER = 0,
       MCP_PRESET_ROBOT = 1 };
/* Room for a mark per row of the flag table (src/runtime/opts.c). */
#define MCP_OPTS_MAX_FLAGS 96

typedef struct mcp_opts {
  mcp_world_cfg world;
  mcp_planner_cfg planner;  /* kind, horizon, budget, cp, deadline, nodes */
  mcp_episode_cfg episode;  /* duration, noise */
  uint64_t seed;            /* --seed: planner and noise streams derive */
  const char *action;       /* --action NAME (blind action, first action) */
  const char *dgen_model;   /* --dgen-model FILE (NULL: models/dgen-learned.txt,
                              as the cassie model is found); read by
                              mcp_opts_resolve for --dgen learned */
  const char *trace;        /* --trace FILE.csv */
  const char *trace_plan;   /* --trace-plan FILE.csv: each cycle's predicted path */
  const char *svg;          /* --svg FILE.svg */
  const char *terrain_file; /* --terrain-file PATH (read at parse time) */
  /* Its contents (mcp_world_create_on's terrain), NULL without the flag:
   * points into terrain_store (so copying the options by value keeps a
   * pointer to the original's copy; re-point it if that one goes). */
  const struct mtf_terrain *terrain_data;
  mtf_terrain terrain_store;
  mcp_view_cfg view;                       /* --terrain-error, --state-error-*, --model-error,
                              --world-model, --ground-fix, --diagnose (its
                              seed derives from --seed at resolve) */
  int preset, preset_set;                  /* --preset (MCP_PRESET_*) */
  int json;                                /* --json */
  int list_actions;                        /* --list-actions */
  int help;                                /* --help */
  int version;                             /* --version */
  unsigned char given[MCP_OPTS_MAX_FLAGS]; /* the flags given, by table row:
                              a preset sets only the others */
  double plan_noise;                       /* --plan-noise, if plan_noise_set; else the
                              planner's noise model is the world's --noise */
  int plan_noise_set;
} mcp_opts;

/* Defaults: biped2d on gaps terrain, seed 1, blind walk, 30 s, no noise,
 * and the planner defaults of mcp_planner_cfg_default. */
void mcp_opts_default(mcp_opts *o);

/* Try to parse argv[*i] (and its value). Returns 1 if it was one of the
 * shared flags (and advances *i past its value), 0 if it is not a shared
 * flag (nothing consumed), MCP_ERR_ARG on a bad value (message in err,
 * naming the flag). */
int mcp_opts_parse_one(mcp_opts *o, int argc, char **argv, int *i,
                       char *err, size_t err_len);

/* A program's own flags, tried after the shared ones; as
 * mcp_opts_parse_one (1 consumed, 0 not one of them, MCP_ERR_ARG bad with
 * the message in err). */
typedef int (*mcp_opts_own_fn)(void *user, int argc, char **argv, int *i, char *err,
                               size_t err_len);
/* A program's whole flag loop: each argument a shared flag or one of
 * `own`'s (NULL: none). MCP_OK, or MCP_ERR_ARG with the message in err
 * (an unknown flag: "unknown flag '--x' (see --help)"). */
int mcp_opts_parse(mcp_opts *o, mcp_opts_own_fn own, void *user, int argc, char **argv,
                   char *err, size_t err_len);

/* Strict number parsing for programs' own flags: MCP_OK, or MCP_ERR_ARG if
 * `s` is not a finite number within [lo, hi] (or not a whole number). */
int mcp_opts_double(const char *s, double lo, double hi, double *out);
int mcp_opts_u64(const char *s, uint64_t *out);
int mcp_opts_int(const char *s, long lo, long hi, long *out);

/* After the world exists: resolve --action against the domain, fill the
 * planner's blind_action and the episode's first action, and derive the
 * planner and noise seeds from --seed. Returns MCP_OK, or with the message
 * in err MCP_ERR_ARG (a bad flag value), MCP_ERR_IO (the learned model
 * cannot be found or read) or MCP_ERR_CONFIG (a model for another
 * domain). */
int mcp_opts_resolve(mcp_opts *o, const mcp_domain *dom, char *err,
                     size_t err_len);
/* The world the options name (mcp_world_create_on with --terrain-file's
 * contents), then mcp_opts_resolve against its domain: what every program
 * does after parsing. NULL with the message in err (the world, if made,
 * freed). */
mcp_world *mcp_opts_world_open(mcp_opts *o, char *err, size_t err_len);
/* The seeds alone (planner, noise, errors from --seed), as resolve derives
 * them: for what must be built before the domain is known (a view). */
void mcp_opts_resolve_seeds(mcp_opts *o);

/* --preset robot: the flags it stands for (the learned generator and
 * reuse for MCDS, the fall discount for every planner, and the robust
 * options), set unless given explicitly; --preset paper changes nothing.
 * mcp_opts_resolve calls it; MCP_OK or MCP_ERR_ARG. The expansion, as
 * flags ("--dgen learned --reuse --fall-tau 0.5"; "" for paper), for
 * --json and the results file: call it after mcp_opts_apply_preset. */
int mcp_opts_apply_preset(mcp_opts *o, char *err, size_t err_len);
/* Count `flag` as given (a preset then leaves it): for callers that set
 * the field themselves (an experiment's grid axes). MCP_OK or MCP_ERR_ARG
 * (not a shared flag). */
int mcp_opts_mark_given(mcp_opts *o, const char *flag);
int mcp_opts_preset_expansion(const mcp_opts *o, char *out, size_t n);
const char *mcp_opts_preset_name(int preset);

/* UCT's final-choice rules by name ("mean", "visits", "best"): the
 * mcp_uct_choice, or -1 (not a rule's name: an index, not an error);
 * and the name of one. */
int mcp_opts_uct_choice(const char *name);
const char *mcp_opts_uct_choice_name(int c);
/* Read a learned generator's model file into `m`: MCP_OK, or with a
 * reason naming the file (and line) MCP_ERR_IO (cannot be read) or
 * MCP_ERR_ARG (not a model file). */
int mcp_opts_load_dgen_model(const char *path, mcp_dgen_model *m, char *err,
                             size_t err_len);

/* Index of the action called `name` in `dom`, or -1 (no such action). */
int mcp_opts_action_index(const mcp_domain *dom, const char *name);

/* The usage text of the shared flags, made from the flag table. */
const char *mcp_opts_usage(void);
/* "PROGRAM VERSION" and a newline into f (--version); returns 0, the exit
 * status. */
int mcp_opts_print_version(FILE *f, const char *program);
/* Whether --version is among the arguments: every program answers it
 * first, before its own flags. */
int mcp_opts_version_asked(int argc, char **argv);

/* Why `cfg` is refused for `dom`, in the words of the flags ("planner
 * (mcds): --nodes 1: a tree needs at least 6 ..."), into err; returns the
 * MCP_ERR_* code of mcp_planner_check (MCP_OK: nothing wrong with the
 * configuration itself, the message is then the generic one). */
int mcp_opts_planner_why(const mcp_planner_cfg *cfg, const mcp_domain *dom,
                         char *err, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_OPTS_H */
