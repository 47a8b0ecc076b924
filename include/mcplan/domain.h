/* The domain interface: everything a planner may know about a robot.
 *
 * A planner never includes a domain's own header. It sees a state as
 * `state_size` plain bytes (copied into node pools with memcpy), a small
 * discrete action set, the decision cycle, and `advance`, which simulates
 * the robot's blind-walking controller under one action and accumulates the
 * reward features the planner scores whole plans with.
 */
#ifndef MCPLAN_DOMAIN_H
#define MCPLAN_DOMAIN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Upper bound on any domain's action count, so tables can be fixed-size. */
#define MCP_MAX_ACTIONS 16

/* Reward features, accumulated by advance() over the simulated interval.
 * They add: the features of a plan are the sum over its segments. */
typedef struct mcp_features {
  double time;     /* simulated seconds advanced (stops at a terminal state) */
  double vel_err2; /* integral of (v - v_goal)^2 dt over that time, m^2/s */
  double tilt2;    /* integral of pitch^2 (+ roll^2 in 3-D) dt, rad^2 s */
  double progress; /* displacement along the goal direction, m */
  int terminal;    /* nonzero once a terminal state was reached: a domain
                      that can tell why says MCP_TERMINAL_CONTACT (an
                      obstacle touched); MCP_TERMINAL_FALL (1) otherwise.
                      Summed features keep only nonzero (core/reward.c). */
  double risk;     /* integral of the domain's own hazard measure, s (e.g.
                      a stance foot near a gap's edge, weighted by how near;
                      0 for domains without one) */
} mcp_features;

/* Why a state is terminal (mcp_features.terminal). */
enum { MCP_TERMINAL_FALL = 1,
       MCP_TERMINAL_CONTACT = 2 };

/* Named quantities for people: traces, pictures, LCM monitoring.
 * Planners must not use these. Unused fields are zero. */
typedef struct mcp_obs {
  double t;                /* simulated time of the state, s */
  double x, y, z;          /* body position; planar domains use x (forward)
                               and z (up) and leave y zero */
  double roll, pitch, yaw; /* body orientation, rad */
  double vx, vy;           /* body velocity in the world frame, m/s */
  double foot[2][3];       /* foot positions, world frame */
  int contact[2];          /* foot in contact with the ground */
  double ground;           /* ground height under the body, m */
} mcp_obs;

/* Error codes returned by domain (and planner) calls; 0 is success. */
enum {
  MCP_OK = 0,
  MCP_ERR_ARG = -1,    /* a bad argument (NULL, negative time, ...) */
  MCP_ERR_ACTION = -2, /* action index out of range */
  MCP_ERR_STATE = -3,  /* state holds NaN / inf or is otherwise invalid */
  MCP_ERR_SIZE = -4,   /* a buffer is too small for the configuration */
  MCP_ERR_CONFIG = -5, /* an invalid configuration value */
  MCP_ERR_IO = -6      /* a file or system call failed (results files) */
};

/* Message for an MCP_ERR_* code (static storage). */
const char *mcp_strerror(int err);

typedef struct mcp_domain {
  const char *name;  /* "biped2d", "cassie", ... */
  size_t state_size; /* bytes of one state snapshot */
  int n_actions;     /* <= MCP_MAX_ACTIONS */
  const char *const *action_names;
  int default_action; /* the plain "walk" action */
  double cycle;       /* decision cycle, s (0.3) */
  double goal_speed;  /* m/s the velocity reward matches */
  int n_noise;        /* velocity coordinates perturb() takes */
  void *ctx;          /* the domain's model and scratch */

  /* Simulate `seconds` under `action` from `state` (updated in place),
   * adding to `acc`. Stops early at a terminal state (acc->terminal set,
   * acc->time counts only what was simulated). Allocates nothing.
   * Returns MCP_OK or an MCP_ERR_* code (state left unchanged then). */
  int (*advance)(void *ctx, void *state, int action, double seconds,
                 mcp_features *acc);
  /* Nonzero when `state` is terminal (fallen, or collided). */
  int (*terminal)(void *ctx, const void *state);
  /* Add dv[0..n_noise-1] to the state's velocities: the paper's stochastic
   * world (random impulses). */
  void (*perturb)(void *ctx, void *state, const double *dv);
  /* Fill `out` from `state`. */
  void (*observe)(void *ctx, const void *state, mcp_obs *out);
  /* Check a state from outside (over the wire): MCP_OK or MCP_ERR_STATE. */
  int (*validate)(void *ctx, const void *state);
  /* The controller parameters action `a` stands for (n <= 8 values),
   * for messages and people; returns the count written. */
  int (*action_params)(void *ctx, int action, double *params, int max);

  /* Parallel rollouts (optional: a domain that leaves these zero can only
   * be planned for with one thread). A planner with T threads advances
   * with ctx on its own thread (worker 0) and with worker_ctx[i - 1] on
   * worker i = 1..T-1 while i <= n_worker_ctx; beyond that, only if
   * ctx_shared says advance() merely reads ctx. Each context must give
   * bit-identical results, so that plans do not depend on which worker
   * ran a rollout. */
  void *const *worker_ctx;
  int n_worker_ctx;
  int ctx_shared;

  /* Sampled worlds (optional): contexts of the same domain on worlds drawn
   * from an error model (another map, other parameters). Noise-aware
   * scoring (mcp_planner_cfg.noise_samples) runs sample s of a cycle on
   * sample_ctx[s % n_sample_ctx] instead of its thread's context, so a
   * plan is scored under the worlds it may be in. They are only read
   * (any thread may use any one) and the caller may rewrite them between
   * cycles, never during one. */
  void *const *sample_ctx;
  int n_sample_ctx;
} mcp_domain;

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_DOMAIN_H */
