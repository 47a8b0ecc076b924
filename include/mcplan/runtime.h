/* Runtime: worlds and episodes.
 *
 * A world is a domain instance built from command-line style options
 * (terrain kind, terrain seed) by its kind (a table of backends, one per
 * domain), or by name through the list of every kind. An episode advances
 * a world cycle by cycle (one stepper for every program) while an action
 * source (a planner in process, messages over LCM) chooses the next action,
 * optionally adding the paper's velocity noise to the world (never to the
 * planner's model), and summarizes the run. The programs (mcplan-run,
 * mcplan-sim, mcplan-experiment) are thin layers over these calls.
 */
#ifndef MCPLAN_RUNTIME_H
#define MCPLAN_RUNTIME_H

#include <stdint.h>
#include <stdio.h>

#include "mcplan/domain.h"
#include "mcplan/planner.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What builds a world. */
typedef struct mcp_world_cfg {
  const char *domain;  /* "biped2d" or "cassie" */
  const char *terrain; /* biped2d: flat|steps|gaps; cassie: flat|course;
                           NULL = the domain's default (gaps, course) */
  uint64_t terrain_seed;
  const char *model; /* cassie: MJCF path; NULL = looked up (see README) */
} mcp_world_cfg;

/* What the planner is told wrong, in process (the world walks the truth
 * and the planner plans on its own world built from what it is told):
 * the --terrain-error, --state-error-*, --model-error and --world-model
 * flags. All zero: the planner's model is the world, as in the paper. */
typedef struct mcp_error_cfg {
  double terrain;          /* m: N(0, terrain) on each platform edge and height
                         and box centre, box yaw N(0, terrain / 0.5 m) rad */
  int terrain_fresh;       /* 1: drawn anew every cycle; 0: once a trial */
  double state_pos;        /* m (rad): pelvis position and orientation */
  double state_vel;        /* m/s (rad/s): pelvis velocity */
  double model;            /* the world's parameters scaled by U[1-f, 1+f] */
  const char *world_model; /* cassie: the world's MJCF (NULL: the planner's) */
} mcp_error_cfg;

/* An opaque world: the domain plus whatever owns its memory. */
typedef struct mcp_world mcp_world;

/* A kind of world: one domain's backend (world_<domain>.c), which fills a
 * world from a config or returns a negative number with a reason. */
typedef struct mcp_world_kind {
  const char *name;     /* "biped2d": --domain, and the domain's name */
  const char *terrains; /* the terrain kinds, for messages: "flat or course" */
  int (*open)(mcp_world *w, const mcp_world_cfg *cfg, char *why, size_t n);
} mcp_world_kind;

/* The planar biped's kind, in this (the core) library. Other libraries
 * declare their own kinds in their own headers (Cassie's:
 * mcplan/runtime_cassie.h). */
extern const mcp_world_kind mcp_world_kind_biped2d;

/* Build a world of `kind` (allocates, once; cfg->domain is not read). On
 * failure returns NULL and writes a one-line reason into `why` (if
 * given). */
mcp_world *mcp_world_open(const mcp_world_kind *kind, const mcp_world_cfg *cfg,
                          char *why, size_t why_len);
void mcp_world_free(mcp_world *w);
const mcp_world_kind *mcp_world_kind_of(const mcp_world *w);

/* By name (--domain), over the list of kinds the program hands in. Each
 * library offers the list of kinds it and the libraries below it define:
 * mcp_world_kinds_core() here (the planar biped), mcp_world_kinds_cassie()
 * in libmcplan-cassie (mcplan/runtime_cassie.h). A program calls
 * mcp_world_use once at start, before any world is made by name and
 * before any thread: `kinds` is NULL-terminated, must stay valid, and
 * names no kind twice (MCP_ERR_ARG otherwise, and the list in use is
 * kept); NULL restores core's list, which is also the list until a call.
 * mcp_world_kinds() is the list in use; mcp_world_kind_find, the kind in
 * it called `name` (or NULL); mcp_world_create, a world of the kind
 * cfg->domain names (an unknown name is refused with the list). */
const mcp_world_kind *const *mcp_world_kinds_core(void);
int mcp_world_use(const mcp_world_kind *const *kinds);
const mcp_world_kind *const *mcp_world_kinds(void);
const mcp_world_kind *mcp_world_kind_find(const char *name);
mcp_world *mcp_world_create(const mcp_world_cfg *cfg, char *why, size_t why_len);
/* The same on given terrain data (a terrain file, a terrain message;
 * include/mcplan/terrain_file.h), not a generator's: cfg->terrain is then
 * only a label ("file" if NULL) and terrain_seed unused. biped2d walks on
 * the platforms (one must be under the start, x = 0; no boxes); Cassie
 * collides with the boxes on its flat floor (no platforms, or one at z =
 * 0). `terrain` NULL: the generator, as mcp_world_create. The data is
 * copied. */
struct mtf_terrain;
mcp_world *mcp_world_create_on(const mcp_world_cfg *cfg,
                               const struct mtf_terrain *terrain, char *why,
                               size_t why_len);
mcp_world *mcp_world_open_on(const mcp_world_kind *kind,
                             const mcp_world_cfg *cfg,
                             const struct mtf_terrain *terrain, char *why,
                             size_t why_len);
/* Buffers for states (src/runtime/buf.c): 64-byte aligned, the size
 * rounded up to whole 64-byte lines (what aligned_alloc requires; 64 when
 * `bytes` is 0) and zeroed, so a state's padding never differs between two
 * runs. Allocate at init only (the planner and the rollouts allocate
 * nothing after it); release with free(). NULL when out of memory. */
void *mcp_buf_alloc(size_t bytes);
/* One state of `dom` (dom->state_size bytes). */
void *mcp_buf_state(const mcp_domain *dom);

/* The domain, for planners and episodes. */
const mcp_domain *mcp_world_domain(const mcp_world *w);
/* The standard start state into `state` (domain state_size bytes). */
void mcp_world_start(const mcp_world *w, void *state);
/* Draw the terrain as SVG elements into `f` (for pictures). The transform
 * maps world metres to SVG units: u = (x - x0) * scale, v = (ztop - z) * scale. */
void mcp_world_svg_terrain(const mcp_world *w, FILE *f, double x0, double x1,
                           double ztop, double scale);
/* Whether an episode that ran its whole duration, accumulating `acc`,
 * succeeded: it did not end terminal and met the world's own rule, if it
 * has one (Cassie's field: progress, cas_trial_success). */
int mcp_world_success(const mcp_world *w, const mcp_features *acc);
/* Ground height under x (for pictures and summaries); NAN over a gap. */
double mcp_world_ground(const mcp_world *w, double x);
/* The terrain kind's name the world was built with (the domain's default,
 * "gaps" or "course", when the config left it NULL). */
const char *mcp_world_terrain(const mcp_world *w);
/* Make the domain ready for a planner with `threads` rollout threads
 * (mcp_planner_cfg.threads): a context for every extra thread where the
 * domain needs one (Cassie: its own mjData), allocated here, once. Call
 * before mcp_world_domain's domain is given to a planner. Returns MCP_OK
 * or MCP_ERR_CONFIG (threads out of range) / MCP_ERR_SIZE (memory). */
int mcp_world_threads(mcp_world *w, int threads);

/* The world's terrain as data (include/mcplan/terrain_file.h): biped2d
 * its platforms, Cassie its floor (one platform at z = 0) and its boxes.
 * What the terrain message carries and --save-terrain writes. Returns
 * MCP_OK, or MCP_ERR_SIZE if it does not fit the lists. */
int mcp_world_terrain_data(const mcp_world *w, struct mtf_terrain *out);

/* The portable state (include/mcplan/portable.h) of a domain state, and a
 * domain state built from a portable one alone (what the import cannot
 * know it recomputes: see the domain's *_portable_import). Both return
 * MCP_OK or an MCP_ERR_* code (MCP_ERR_STATE: not a state of this world).
 * Import uses the world's default context as scratch (Cassie): call it
 * from the thread that owns the world, never while a planner searches. */
struct mcp_portable;
int mcp_world_export(const mcp_world *w, const void *state,
                     struct mcp_portable *out);
int mcp_world_import(const mcp_world *w, const struct mcp_portable *p,
                     void *state);

/* Model error: the world's physical parameters (biped2d: body mass and
 * inertia, leg stiffness and damping, ground stiffness and friction;
 * Cassie: link masses, joint damping, spring stiffness, friction) each
 * scaled by its own factor drawn uniformly from [1-f, 1+f], in a fixed
 * order from `seed`. The planner's model stays nominal: call it on the
 * world that plays the truth only, once after open. f = 0 changes nothing.
 * Returns MCP_OK, MCP_ERR_ARG (f outside [0, 0.9]) or MCP_ERR_CONFIG (the
 * kind has no parameters to scale; reason in why). */
int mcp_world_perturb(mcp_world *w, double f, uint64_t seed, char *why,
                      size_t why_len);
/* State-estimate error, as a robot's estimator gets its floating base
 * wrong (the joint encoders are exact): N(0, pos) on each base position
 * (m, rad) and N(0, vel) on each rate (m/s, rad/s) of the portable state
 * `p`, drawn from `rng` in the base's order (biped2d: body x, z, pitch,
 * then their rates; Cassie: pelvis x, y, z, roll, pitch, yaw, then its six
 * rates), the rest moved consistently (the feet with the base). The view
 * of mcp_view_open and mcplan-sim's --state-error-* mean this. Returns
 * MCP_OK, MCP_ERR_CONFIG (the kind has no estimator model:
 * mcp_world_has_estimator is 0) or MCP_ERR_STATE. */
struct mcp_rng;
int mcp_world_has_estimator(const mcp_world *w);
int mcp_world_estimate(const mcp_world *w, struct mcp_portable *p, double pos,
                       double vel, struct mcp_rng *rng);
/* The physical parameters model error scales, as factors of the nominal
 * values the world was opened with (biped2d: 9, named by
 * mcp_world_param_name: body mass, pitch inertia, leg length stiffness and
 * damping, leg angle stiffness and damping, ground stiffness and damping,
 * friction). mcp_world_params: how many (0: the kind cannot set them in
 * place; Cassie's model error is mcp_world_perturb only).
 * mcp_world_model_factors: the factors mcp_world_perturb(w, f, seed) draws
 * (each U[1-f, 1+f], in order) into factor[mcp_world_params(w)].
 * mcp_world_set_params: every parameter made its nominal value times
 * factor[k], in place, nothing allocated (between cycles only, never while
 * a planner searches; all factors 1 is the nominal model). MCP_OK, or
 * MCP_ERR_ARG / MCP_ERR_CONFIG (reason in why; the world unchanged). */
#define MCP_MAX_PARAMS 16
int mcp_world_params(const mcp_world *w);
const char *mcp_world_param_name(const mcp_world *w, int k);
int mcp_world_model_factors(const mcp_world *w, double f, uint64_t seed, double *factor);
int mcp_world_set_params(mcp_world *w, const double *factor, char *why, size_t why_len);
/* Replace the world's terrain in place (a map re-measured): the same
 * checks as mcp_world_open_on's, within the capacity the world was opened
 * with, nothing allocated. Call between cycles, never while a planner
 * searches. Returns MCP_OK or MCP_ERR_* (reason in why; the world keeps
 * its old terrain then). */
int mcp_world_set_terrain(mcp_world *w, const struct mtf_terrain *t,
                          char *why, size_t why_len);

/* The monotonic wall clock (CLOCK_MONOTONIC), as an mcp_clock. */
mcp_clock mcp_clock_monotonic(void);
double mcp_clock_monotonic_now(void *unused);

/* Called every sample_dt of world time (paths for pictures). */
typedef void (*mcp_sample_cb)(void *user, const mcp_obs *obs);

/* Advance the world by one decision cycle under `action`: first the paper's
 * velocity noise (sigma `noise`, drawn from `rng`; none if noise is 0),
 * then the domain's advance, in sample_dt chunks calling on_sample when
 * given (chunking changes no result). Adds to `acc`. Every program that
 * steps a world (episodes, mcplan-sim) goes through here, so the same seeds
 * give the same run in process and over LCM. Returns MCP_OK or MCP_ERR_*. */
int mcp_world_cycle(mcp_world *w, void *state, int action, double noise,
                    mcp_rng *rng, mcp_features *acc, double sample_dt,
                    mcp_sample_cb on_sample, void *user);

typedef struct mcp_episode_cfg {
  double duration; /* s (30) */
  double noise;    /* sigma of velocity noise per simulator call (0) */
  uint64_t noise_seed;
  int first_action; /* what runs during cycle 0; -1 = domain default */
  double sample_dt; /* observation callback period within a cycle, s
                          (0 = once per cycle) */
  /* In process (mcp_episode_planner_source): called after the planner
   * chose, with the state it planned from (a view's estimate, else the
   * world's), the running action and its choice, outside the planner's
   * timing and budget: diagnoses (include/mcplan/held.h). NULL: none. */
  void (*on_plan)(void *user, int cycle, const void *state, int running, int chosen);
  void *plan_user;
  /* A hand-over (in process; mcplan-run --hand-over): from decision cycle
   * hand_cycle (>= 0) on, the in-process source plans with hand_to, a
   * second planner initialized by the caller over the same domain, reset
   * when it first plans (a fresh tree on the same state); the world, the
   * view and the noise go on unchanged. NULL: the one planner throughout. */
  mcp_planner *hand_to;
  int hand_cycle;
} mcp_episode_cfg;

void mcp_episode_cfg_default(mcp_episode_cfg *cfg);

/* Called once per cycle, after the world ran it: the state at the cycle's
 * start, the action that ran during it and the planner's statistics for
 * it (all zero when the action source had none: cycle 0's fixed action
 * is planned from too, so only a remote planner that stayed silent gives
 * zeros). */
typedef void (*mcp_cycle_cb)(void *user, int cycle, const mcp_obs *obs,
                             int action, const mcp_cycle_stats *stats);
typedef struct mcp_episode_result {
  int success;               /* upright for the whole duration and the
                             world's rule met (mcp_world_success) */
  double fell_at;            /* s, or a negative number if it did not fall */
  double duration;           /* s simulated */
  double distance;           /* m along the goal direction */
  double rms_velocity_error; /* m/s over the time alive */
  int cycles;
  double sim_seconds_per_cycle_mean, sim_seconds_per_cycle_max;
  double rollouts_per_cycle_mean;
  double wall_ms_per_cycle_mean, wall_ms_per_cycle_p99, wall_ms_per_cycle_max;
  int pool_high_water;
  int end_counts[MCP_END__COUNT];
  int terminal_cause; /* MCP_CAUSE_*: why the trial ended as it did */
  /* Noise re-checks summed over the cycles (mcp_cycle_stats): cycles that
   * re-checked a candidate, candidates re-checked, those that fell in a
   * sample, cycles the re-check replaced the best plan, and of those, the
   * cycles it changed the first action. */
  int check_cycles, checked, checked_fell, check_switched, check_switched_first;
} mcp_episode_result;

/* The terminal cause of a trial (mcp_episode_result.terminal_cause):
 * none (a success), a fall, an obstacle touched (a domain that tells it,
 * mcp_features.terminal == MCP_TERMINAL_CONTACT), or upright to the end
 * but short of the world's rule (too little distance, or stopped early). */
enum { MCP_CAUSE_NONE = 0,
       MCP_CAUSE_FALL,
       MCP_CAUSE_CONTACT,
       MCP_CAUSE_SHORT,
       MCP_CAUSE__COUNT };
/* "none", "fall", "contact", "short" (NULL out of range). */
const char *mcp_cause_name(int cause);

/* The cycles an episode of `duration` s runs (a part cycle rounds up). */
int mcp_episode_cycles(double duration, double cycle);

/* The episode stepper: the one loop every program that runs a world goes
 * through (mcp_episode_run in process, the LCM world node over messages),
 * so both count, trace and end alike. Each step is one decision cycle c:
 *   1. source.ask: the state at c's start and the action running during c
 *      (a planner plans here; a remote one is sent the state);
 *   2. the world runs c (mcp_world_cycle: noise, then the domain);
 *   3. source.answer: the action for c + 1 and the statistics of the plan
 *      that chose it (a remote planner's answer is collected here);
 *   4. the statistics are tallied and on_cycle is called;
 * until a fall or the duration. The source of actions is the only thing
 * the two programs do differently. */
typedef struct mcp_episode mcp_episode;
typedef struct mcp_action_source {
  /* Before the world runs cycle ep->cycle from `state` under `running`.
   * Returns MCP_OK or an MCP_ERR_* code (the episode stops). */
  int (*ask)(void *user, const mcp_episode *ep, const void *state,
             int running);
  /* After the world ran it (ep->acc is up to date): *next (preset to the
   * running action) becomes the action for the next cycle, and *st and
   * *wall_ms the statistics of the plan. Returns 1 with statistics, 0
   * without (they are not tallied), or an MCP_ERR_* code. */
  int (*answer)(void *user, const mcp_episode *ep, int *next,
                mcp_cycle_stats *st, double *wall_ms);
  void *user;
} mcp_action_source;

/* The stepper's state; the caller owns it (on the stack is fine) and reads
 * the first block, the rest is the stepper's. */
struct mcp_episode {
  const mcp_domain *dom;
  int cycle;        /* the cycle the next step runs */
  int cycles;       /* the cycles the duration asks for */
  int action;       /* the action running during `cycle` */
  mcp_features acc; /* the world's features so far */
  mcp_episode_result res;
  /* private */
  mcp_episode_cfg cfg;
  mcp_world *world;
  void *state;
  mcp_rng noise;
  mcp_cycle_cb on_cycle;
  mcp_sample_cb on_sample;
  void *user;
  double *wall_ms; /* one per cycle, for the p99 */
  int own_wall, timed, planned;
  double sim_sum, rollouts_sum, wall_sum;
};

/* Start an episode of `world` from its start state, written into `state`
 * (caller-owned, state_size bytes, holding the current state throughout).
 * The wall-time storage (one double a cycle) is `wall_ms` with room for
 * `wall_cap` when the caller gives it, else allocated here, once: nothing
 * is allocated by the steps. Callbacks may be NULL. Returns MCP_OK or an
 * MCP_ERR_* code (nothing to end then). */
int mcp_episode_begin(mcp_episode *ep, const mcp_episode_cfg *cfg,
                      mcp_world *world, void *state, double *wall_ms,
                      int wall_cap, mcp_cycle_cb on_cycle,
                      mcp_sample_cb on_sample, void *user);
/* Nonzero once the world fell or ran all its cycles. */
int mcp_episode_done(const mcp_episode *ep);
/* One cycle (see above). Returns MCP_OK or an MCP_ERR_* code. */
int mcp_episode_step(mcp_episode *ep, const mcp_action_source *src);
/* The result of the cycles run so far (a stopped episode covers those),
 * and the storage begin allocated released. Call once after every
 * successful begin. */
void mcp_episode_end(mcp_episode *ep, mcp_episode_result *res);

/* The in-process action source: planner `p` plans at ask from the state at
 * the cycle's start (on the monotonic clock, for a deadline) and its
 * choice is the answer. `s` is its storage and must outlive the episode. */
typedef struct mcp_episode_planner {
  mcp_planner *p;
  mcp_clock clock;
  int next;
  mcp_cycle_stats st;
  double ms;
} mcp_episode_planner;
mcp_action_source mcp_episode_planner_source(mcp_episode_planner *s,
                                             mcp_planner *p);

/* Run one episode of `world` with planner `p` (already initialized over a
 * model of the same domain; it is reset here) as the action source.
 * `state` is caller-owned scratch of state_size bytes; it ends holding the
 * final state. Callbacks may be NULL. Returns MCP_OK or an MCP_ERR_* code. */
int mcp_episode_run(const mcp_episode_cfg *cfg, mcp_world *world,
                    mcp_planner *p, void *state, mcp_cycle_cb on_cycle,
                    mcp_sample_cb on_sample, void *user,
                    mcp_episode_result *res);

/* The planner's view of a world (src/runtime/view.c): in process the world
 * walks the truth and the planner plans on a world of its own, built from
 * what a robot would be told (mcp_error_cfg). The state crosses through
 * the portable state as over LCM (copied when nothing is wrong with it, so
 * a view with every error zero plans exactly as on the world itself). */
typedef struct mcp_view mcp_view;
typedef struct mcp_view_cfg {
  mcp_error_cfg err;
  uint64_t seed;              /* the error streams (terrain, state, model) derive */
  int ground_fix;             /* the map under the feet the robot feels on the ground
                     corrected each cycle: the platform's top to the foot's
                     estimated height, a mapped gap's edge out to the foot
                     (biped2d; --ground-fix) */
  int map_fusion;             /* with a map re-measured every cycle: the planner's map
                         is the mean of every measurement so far, as a
                         robot's map fusion would keep it (--map-fusion) */
  int foot_fusion;            /* the top of a platform a felt, loaded foot stands on:
                         the map's value fused by the variances with the
                         heights the reports put that foot at (before any
                         filter: the filter's estimate leans on the map and
                         measures nothing of it); needs the map's and the
                         report's noise (biped2d; --foot-fusion) */
  double state_filter;        /* in [0, 1): a model-based estimator: the reported
                          floating base pulled this far toward the model's
                          prediction of it from last cycle's estimate
                          (--state-filter; 0 = the report as it is) */
  double state_kalman;        /* > 0: a Kalman filter on the floating base instead
                          (biped2d): the model's one-cycle prediction and its
                          Jacobian (by differences of one error's size on
                          each coordinate, outside the budget) against the
                          report, whose noise is the configured state error;
                          the model's own error taken as this fraction of
                          the report's (--state-kalman Q; 0 = off) */
  double state_kalman_bias;   /* > 0: that filter's model also has a persistent
                          error (a disturbance observer): bias states, a
                          constant change per cycle of vx, vz and the pitch
                          rate (and half of it a cycle on x, z, pitch), added
                          to the model's prediction, each a random walk of
                          this fraction of the report's velocity error a
                          cycle, estimated from the innovations
                          (--state-kalman-bias QB; 0 = off) */
  double state_kalman_gate;   /* > 0: that filter's innovation gate: a report
                          whose squared Mahalanobis distance from the
                          model's prediction is above this (chi-square, six
                          coordinates) restarts the filter from the report:
                          there the prediction failed (the model put a
                          touchdown a step early or late), not the report,
                          whose noise is known (--state-kalman-gate G;
                          0 = off) */
  unsigned state_filter_axes; /* bit k: the filter acts on base coordinate k
                                 (the order of state_error_axes); 0 = all
                                 (--state-filter-axes) */
  /* The planner-side state estimator (biped2d; each off by default; they
   * act only when a state error is configured, whose sizes are their noise
   * model: an estimate with no error is trusted as it is): */
  int contact_base;          /* the floating base shifted so every stance foot (one
                       the robot feels on the ground, loaded by its leg's
                       spring) rests on the planner's ground at the depth
                       its load holds it (two stance feet far enough apart
                       fix the pitch too); with a map error the
                       discrepancy is split by the two variances, the
                       map's part left to --ground-fix (--contact-base) */
  int leg_velocity;          /* the base's velocity from the stance legs'
                       kinematics: a stance foot does not move and the
                       joint rates are exact, so vx, vz (and with two stance
                       feet the pitch rate) are what make it still
                       (--leg-velocity) */
  double edge_margin;        /* m: the planner's map has every edge that borders a
                         gap moved this far inward, and every box this much
                         larger on each side (--edge-margin; 0) */
  int margin_shrink;         /* with --map-fusion: the margin covers the fused map's
                        error, which falls as 1 / sqrt(n) with the n maps
                        averaged, so the margin applied is edge_margin /
                        sqrt(n) (a margin sized for one measurement closes
                        passages the averaged map no longer needs closed;
                        --margin-shrink) */
  int world_samples;         /* K worlds drawn each cycle from the error model around
                        the planner's map (and, with a model error, K
                        parameter draws), on which the planner's K noise
                        samples score plans (--world-samples; 0 = none) */
  double exact_near;         /* a diagnosis: the planner's map exact for platforms
                        that begin within this many m ahead of the body
                        (--exact-near; 0 = off) */
  unsigned state_error_axes; /* a diagnosis: bit k set: base coordinate k
                                (biped2d: 0 x, 1 z, 2 pitch, 3 vx, 4 vz, 5
                                pitch rate) gets its --state-error-* noise,
                                the others none (the draws stay as they
                                are); 0 = all (--state-error-axes) */
  /* --model-id K: online identification of the world's physical
   * parameters (src/runtime/model_id.c): K parameter hypotheses drawn from
   * the error model (U[1-F, 1+F] on each factor, F = err.model; with no
   * model error given, 0.2), each cycle compared with the reported state
   * by predicting it from last cycle's under the action that ran, and
   * moved toward it by an ensemble Kalman update (or, --model-id-pf,
   * weighted by it and resampled with jitter when the weights
   * degenerate); the planner's model is set to their (weighted) mean each
   * cycle, and sampled worlds (--world-samples) take hypotheses drawn by
   * weight. Its K one-cycle
   * simulations are outside the planning budget, as a robot's estimator
   * runs beside its planner; counted in mcp_est_stats.id_sim_seconds. */
  int model_id;           /* K hypotheses, 0 = off (MCP_MID_MAX at most) */
  double model_id_sigma;  /* m: the prediction error a hypothesis is
                             weighed with on each position (body x, z, feet;
                             pitch in rad), and sigma / 0.1 s on the body's
                             forward speed (0: 0.002 m); with a state error
                             (err.state_*), what it adds to a miss is added
                             in quadrature (model_id.c's caller, view.c) */
  double model_id_jitter; /* the ensemble's spread about its mean inflated
                             by (1 + J) each cycle; --model-id-pf: the
                             resampled hypotheses' factors times
                             (1 + N(0, J)) (0: 0.01) */
  int model_id_best;      /* the planner's model is the most likely
                             hypothesis, not the weighted mean */
  double model_id_noise;  /* m/s: the world's velocity noise per cycle the
                             comparison allows for (the planner's noise
                             model; set by the programs from --plan-noise
                             or --noise; 0 = none) */
  int model_id_pf;        /* the bank weighed and resampled each cycle (a
                             particle filter) instead of moved by an
                             ensemble Kalman update (--model-id-pf) */
  /* Identification when the report is noisy (biped2d, with state_kalman;
   * not with model_id): a fixed grid of hypotheses over a few parameters,
   * each one-cycle prediction of the base weighed by the state filter's
   * innovation likelihood, accumulated over the run (multiple-model
   * adaptive estimation: the filter's innovation covariance, not a
   * guessed spread, says how much a miss means); the planner's model is
   * the posterior mean. G^d one-cycle simulations a cycle (d parameters),
   * outside the budget, counted in mcp_est_stats.id_sim_seconds. */
  int model_id_grid;        /* G values a parameter, spanning the noise
                               model's range (--model-id-grid G; 0 = off) */
  unsigned model_id_params; /* bit k: parameter k + 1 is on the grid, the
                               others nominal (--model-id-params LIST;
                               0: body mass and leg length stiffness, the
                               two that cost the runs) */
  /* Diagnoses of model error (not methods): */
  int model_only;  /* the world's parameter k (1..n) alone is off, the rest
                      nominal (--model-error-only K; 0 = all) */
  int model_known; /* the planner's model gets the world's parameters (an
                      oracle's identification: --model-known) */
  /* The estimator's own noise model (src/runtime/estimate.c), which
   * never reads the world's errors: the report's sigma on the floating
   * base's positions (m, rad) and rates (m/s, rad/s), the map's (m) and
   * the parameters' range (a fraction), as --state-kalman, --contact-base,
   * --leg-velocity, --ground-fix and --model-id weigh them (--est-pos,
   * --est-vel, --est-terrain, --est-model; 0: the error flags as given,
   * err above: in process the configured errors, as before). */
  double est_pos, est_vel, est_terrain, est_model;
  int diagnose; /* measure each cycle: the planner's one-cycle prediction
                     against the world, and the stance feet's start inside
                     or above the planner's ground (costs a cycle of
                     simulation outside the budget) */
} mcp_view_cfg;
/* What the planner's estimator (include/mcplan/estimate.h) did, counted
 * since open: in process a view's (mcp_view_stats.est), over LCM the
 * daemon's. */
typedef struct mcp_est_stats {
  int cycles;
  int import_refused;             /* estimates the model refused */
  int height_fixes, edge_fixes;   /* ground_fix corrections */
  int base_fixes, velocity_fixes; /* contact_base, leg_velocity corrections */
  int kalman_updates;             /* state_kalman updates made */
  int kalman_gated;               /* reports the gate took as they are */
  int contact_rejected;           /* contact_base: stance feet too far off
                                     their top to be on it (not used) */
  int foot_fusions;               /* foot_fusion: reported foot heights fused */
  double id_sim_seconds;          /* --model-id: simulated seconds it ran
                                     (outside the planning budget) */
  int id_updates, id_resamples;
} mcp_est_stats;
typedef struct mcp_view_stats {
  int cycles;
  mcp_est_stats est; /* the estimator's counts */
  /* diagnose: */
  int predicted, predicted_falls;                             /* predictions; predicted a fall that
                                     did not happen */
  double pred_x_rms, pred_z_rms, pred_pitch_rms, pred_vx_rms; /* m, rad, m/s */
  double contact_gap_mean, contact_gap_max;                   /* m: stance foot height above the
                                               planner's ground (< 0: inside) */
  int contact_inside, contact_above, contact_over_gap;        /* > 5 mm, or no ground */
  /* diagnose: m, the planner's ground under the world's stance feet
   * against the world's, RMS. */
  double ground_err_rms;
  /* diagnose: the planner's estimate of the floating base against the
   * truth's at each cycle, RMS (biped2d: x, z, pitch, vx, vz, pitch rate;
   * m, rad, m/s, rad/s), after every estimation option; and its mean
   * (the estimate's bias: estimate - truth). */
  double est_rms[6], est_mean[6];
  /* --model-id: the error of its last estimate against the world's
   * factors (RMS over the parameters, and the largest, as fractions; what
   * it ran is counted in est). */
  double id_err_rms, id_err_max;
} mcp_view_stats;
/* Whether a configuration needs a view at all (any error, fix or
 * diagnosis). */
int mcp_view_needed(const mcp_view_cfg *cfg);
/* A view of `truth` (which it perturbs once if cfg->err.model > 0: open
 * the truth anew for each trial). The planner's world is opened from
 * `planner` (its model, terrain kind and seed) on the truth's map as
 * measured (cfg->err.terrain > 0), else on `given` (a terrain file, or
 * NULL for the generator). Allocates, once; NULL with a reason. */
mcp_view *mcp_view_open(mcp_world *truth, const mcp_world_cfg *planner,
                        const struct mtf_terrain *given, const mcp_view_cfg *cfg,
                        char *why, size_t why_len);
void mcp_view_free(mcp_view *v);
/* The planner's world: initialize the planner (and its threads) on its
 * domain. */
mcp_world *mcp_view_world(mcp_view *v);
void mcp_view_stats_get(const mcp_view *v, mcp_view_stats *out);
/* mcp_episode_run with the planner planning on its view each cycle. */
int mcp_view_episode(const mcp_episode_cfg *cfg, mcp_view *v, mcp_planner *p, void *state,
                     mcp_cycle_cb on_cycle, mcp_sample_cb on_sample, void *user,
                     mcp_episode_result *res);
/* A learned generator's model from its text (models/dgen-learned.txt),
 * read here, above the planners, which see only the weights: '#'
 * comments, the line "mcplan-dgen-model 1", "actions N", then "w NAME
 * VALUE" for every feature in order. `file` names it in errors ("FILE:LINE: ..."). MCP_OK
 * or MCP_ERR_CONFIG with the reason. */
int mcp_dgen_model_parse(const char *text, const char *file,
                         mcp_dgen_model *m, char *why, size_t why_len);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_RUNTIME_H */
