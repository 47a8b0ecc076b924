/* Cassie in MuJoCo: the paper's full-order 3-D domain.
 *
 * A cas_world owns one mjModel (models/cassie.xml, with the barrier course
 * placed from a seed) and one default context. A context (cas_ctx) is the
 * working memory one thread needs to advance states: its own preallocated
 * mjData and controller scratch. Any number of contexts can be made from
 * one world (one per worker thread); they share the read-only model.
 *
 * A state is `cas_state_size()` plain bytes: simulated time, qpos, qvel,
 * act, qacc_warmstart, ctrl, the walking controller's state and any
 * pending external push. Restoring it into a context's mjData and stepping
 * continues bit-identically.
 */
#ifndef MCPLAN_CASSIE_H
#define MCPLAN_CASSIE_H

#include <stddef.h>
#include <stdint.h>

#include "mcplan/domain.h"

#ifdef __cplusplus
extern "C" {
#endif

struct mjModel_;
struct mjData_;

enum { CAS_TERRAIN_FLAT = 0,
       CAS_TERRAIN_COURSE = 1,
       CAS_TERRAIN_FIELD = 2,
       CAS_TERRAIN_WEAVE = 3 };

/* Actions (one table in src/cassie/control.c). */
enum {
  CAS_WALK = 0,
  CAS_FASTER,
  CAS_SLOWER,
  CAS_SIDE_LEFT,
  CAS_SIDE_RIGHT,
  CAS_TURN_LEFT,
  CAS_TURN_RIGHT,
  CAS_N_ACTIONS
};

/* Controller parameters an action stands for. */
enum { CAS_P_VX = 0,
       CAS_P_VY,
       CAS_P_YAWRATE,
       CAS_P_PERIOD,
       CAS_N_PARAMS };

/* Box geoms the model reserves (barrier0..barrier63): the course uses
 * CAS_COURSE_WALLS of them, a field up to all. */
#define CAS_MAX_BARRIERS 64
#define CAS_COURSE_WALLS 12
/* Sizes of a Cassie model (models/cassie.xml; any other must match). */
#define CAS_PORT_NQ 35
#define CAS_PORT_NV 32
#define CAS_PORT_NU 10
/* Most robot geoms that can touch a box. */
#define CAS_MAX_ROBOT_GEOMS 16

/* One box on the floor: what a course, a field (or an obstacle message)
 * is made of; cas_world_init places the list into the model's reserved
 * box geoms. */
typedef struct cas_barrier {
  double x, y;       /* centre on the floor, m */
  double hx, hy, hz; /* half extents, m */
  double yaw;        /* heading of its x side, rad */
} cas_barrier;

typedef struct cas_world cas_world;

/* Per-thread working memory; see cas_ctx_init. Opaque layout, but sized
 * here so callers can hold contexts by value. */
typedef struct cas_ctx {
  const cas_world *w;
  /* The world's model for the default context, a private copy for the
   * others: each step rewrites its collision pair table (src/cassie/step.c;
   * a private copy's pair count too). */
  struct mjModel_ *m;
  struct mjData_ *d;
  double *jac;        /* Jacobian scratch: 2 feet x (jacp, jacr) x 3 x nv */
  long pair_overflow; /* robot-box pairs the last step had no slot for
                           (then counted as touching: see cas_advance) */
} cas_ctx;

struct cas_world {
  struct mjModel_ *m;
  int terrain;
  uint64_t seed;
  int n_barriers;
  cas_barrier barrier[CAS_MAX_BARRIERS];
  int barrier_geom0; /* geom id of barrier0 */
  int n_fixed_pairs; /* sole-floor pairs at the head of the pair table */
  int npair_full;    /* pair slots in the model */
  int n_robot_geom;  /* robot geoms that collide with boxes */
  int robot_geom[CAS_MAX_ROBOT_GEOMS];
  double robot_reach; /* bound on their distance from the pelvis, m */
  int box_tail;       /* boxes are the static tail of the geom list */
  int floor_geom;
  int foot_geom[2];
  int pelvis_body;
  double ctrl_dt;   /* controller period (multiple of the timestep), s */
  int ctrl_every;   /* timesteps per controller update */
  double fall_z;    /* pelvis height below which it has fallen, m */
  double fall_tilt; /* |roll| or |pitch| beyond which it has fallen, rad */
  double dt_max;    /* longest step cas_world_set_rates takes: 4 ms, or
                           the model file's own step if longer (a model
                           that declares one, models/cassie-plan.xml) */
  void *ctrl_cfg;   /* the controller's fixed configuration */
  double *solref0;  /* the model's geom then equality time constants */
  double *damping;  /* the model's joint damping per dof, applied by
                           cas_advance (the model's own is zeroed) */
  cas_ctx ctx0;     /* the default context (cas_domain uses it) */
  /* A model not written for mcplan (docs/cassie-world-model.md): MuJoCo's
   * own collision and joint damping, and what the world added to it. */
  int foreign;
  char note[256];                     /* what was added or computed ("" for ours) */
  int n_pool;                         /* box geoms reserved: cas_world_set_boxes' room */
  int pool_contype, pool_conaffinity; /* their collision bits when placed */
  int home_key;                       /* keyframe "home", or -1: start_qpos is computed */
  double *start_qpos;                 /* the computed standing start (no "home" key) */
  /* The portable order (models/cassie.xml's) in this model: portable
   * entry k is qpos[port_q[k]], qvel[port_v[k]], ctrl[port_u[k]]. */
  int port_identity;
  int port_q[CAS_PORT_NQ], port_v[CAS_PORT_NV], port_u[CAS_PORT_NU];
};

/* "flat", "course", "field" or "weave" -> CAS_TERRAIN_*, or -1. */
int cas_terrain_parse(const char *name);

/* The field's success rule asks for progress as well as staying upright:
 * at least this share of the goal distance (goal speed x time) along +x.
 * Upright alone is not enough there: holding a turn walks circles around
 * the start, touching nothing, on some layouts. */
#define CAS_FIELD_PROGRESS 0.5
/* Whether a trial that ran its whole duration succeeded, from what it
 * accumulated (`acc`: terminal, time, progress): upright; on the field
 * also progress >= CAS_FIELD_PROGRESS * goal speed * time; on the weave
 * course, the pelvis past its end line (CAS_WEAVE_END_X, 12.5 m: through
 * every row). The course and flat ground ask only for upright (their
 * figures were made so). */
#define CAS_WEAVE_END_X 12.5
int cas_trial_success(const cas_world *w, const mcp_features *acc);

/* Load the model, place the course (terrain_kind, seed), build the default
 * context. Returns MCP_OK, or an MCP_ERR_* code with a reason in `why`.
 * The world must stay where it is afterwards (contexts point to it). */
int cas_world_init(cas_world *w, const char *model_path, int terrain_kind,
                   uint64_t seed, char *why, size_t n);
/* The same on a given box list (a terrain file, an obstacle message):
 * up to the model's CAS_MAX_BARRIERS reserved box geoms, placed as the
 * field's are (terrain CAS_TERRAIN_FIELD, seed 0). */
int cas_world_init_boxes(cas_world *w, const char *model_path,
                         const cas_barrier *boxes, int n_boxes, char *why,
                         size_t n);
void cas_world_free(cas_world *w);

/* Change the simulation timestep and run the controller every
 * `ctrl_every` steps (its output held in between), e.g. to compare with
 * the manufacturer's 0.5 ms or to trade fidelity for speed. Contact and
 * closed-chain time constants are kept at least two steps (the model's
 * 5 ms, raised to 2 dt above 2.5 ms: softer; cas_world_init applies this
 * to the model's own step). Call before making states or
 * further contexts. MCP_ERR_CONFIG unless 0.1 ms <= dt <= 4 ms and the
 * control period dt * ctrl_every is at most 4 ms (or, for both, at most
 * the model file's own timestep when that is longer: w->dt_max). */
int cas_world_set_rates(cas_world *w, double dt, int ctrl_every);

/* Model error (mcp_world_perturb, docs/cassie-world-model.md): scale, each
 * by its own factor drawn uniformly from [1-f, 1+f] from `rng`, in this
 * order: every body's mass (its inertia with it), every joint's damping,
 * every joint's spring stiffness, every geom's friction, then the
 * sole-floor pairs' friction and one factor for all box slot pairs
 * (models/cassie.xml's predefined pairs). The controller keeps the nominal
 * mass. 0 <= f <= 0.9, else MCP_ERR_ARG; f = 0 changes nothing. Call
 * before making states; cas_ctx_sync_model brings other contexts along. */
struct mcp_rng;
int cas_world_perturb(cas_world *w, double f, struct mcp_rng *rng, char *why,
                      size_t n);
/* A new box list in place: the model's reserved box geoms (w->n_pool)
 * rewritten, nothing allocated, nothing rebuilt. MCP_ERR_SIZE beyond the
 * pool, MCP_ERR_ARG on a box that is not finite or has a half size <= 0
 * or > 50 m (the reason in `why`); the world is unchanged then. Apply
 * between advances; cas_ctx_sync_model brings other contexts along. */
int cas_world_set_boxes(cas_world *w, const cas_barrier *boxes, int n_boxes,
                        char *why, size_t n);
/* Copy what cas_world_perturb and cas_world_set_boxes change from the
 * world's model into the context's private copy (none for ctx0). */
void cas_ctx_sync_model(cas_ctx *c);

/* A further context over the same world (one per extra thread). */
int cas_ctx_init(cas_ctx *c, const cas_world *w);
void cas_ctx_free(cas_ctx *c);

/* Bytes of one state snapshot. */
size_t cas_state_size(void);
/* The standing start (keyframe "home"). Uses the default context's data. */
void cas_state_start(cas_world *w, void *state);

/* Fill `dom` for the default context. For another context, copy the
 * domain and set dom.ctx to that cas_ctx. Every domain call (observe and
 * terminal included) uses its context's mjData as scratch, so one context
 * serves one thread at a time. */
void cas_domain(cas_world *w, mcp_domain *dom);

/* The domain's advance() on an explicit context (same contract).
 * `seconds` is rounded to whole timesteps (4 ms in models/cassie.xml);
 * chunks that are whole timesteps add up bit-exactly. */
int cas_advance(cas_ctx *c, void *state, int action, double seconds,
                mcp_features *acc);

/* Schedule an external force (N, world frame) on the pelvis for the next
 * `duration` seconds of simulated time; it is part of the state. */
void cas_state_push(void *state, const double force[3], double duration);

/* Move the robot of `state` by (dx, dy) on the floor, with the world-frame
 * memory of its controller (starting places, tests). */
void cas_state_translate(void *state, double dx, double dy);

/* Real-time factor of the walking controller on the calling thread:
 * simulated seconds per CPU second while walking (CAS_WALK) for `seconds`
 * of simulated time from the start state, on the default context.
 * Returns a negative number on error. */
double cas_realtime_factor(cas_world *w, double seconds);

/* Nonzero when the state's robot touches a barrier now (tests, pictures). */
int cas_touching_barrier(cas_ctx *c, const void *state);

/* ---- Portable state (include/mcplan/portable.h, docs/lcm.md) -------------
 *
 * q = MuJoCo qpos (35) and v = qvel (32) in the order of models/cassie.xml
 * (cas_portable_coord_name names each), t = MuJoCo time, push and
 * push_left the pending push (cas_state_push). The controller's memory:
 *   0 t_step s into the current step      1 period s of this step
 *   2..4 cmd: filtered vx, vy (m/s), yaw rate (rad/s) commands
 *   5 yaw_des integrated heading target, rad
 *   6, 7 verr_int: integral of the velocity error, heading frame, m
 *   8..10 swing0: the swing foot's position at lift-off, world, m
 *   11 stance: 0 left foot, 1 right     12 tick: timesteps since the last
 *   controller update (0 at the default rates)
 *   13..22 ctrl: the motor torques held (actuator order), N m (optional)
 * nmem is 13 or 23. What the import recomputes: MuJoCo's warm-start
 * accelerations (from the pose, see src/cassie/portable.c) and, with nmem
 * 13, the held torques (zero; rewritten before the next step whenever
 * tick is 0). */
#define CAS_PORT_MEM_MIN 13
#define CAS_PORT_MEM_FULL 23

struct mcp_portable;
/* Everything but the warm start (nmem 23). */
int cas_portable_export(const cas_ctx *c, const void *state,
                        struct mcp_portable *p);
/* A snapshot from `p` alone, using c's mjData as scratch: MCP_OK, or
 * MCP_ERR_STATE (wrong layout or counts, NaN or infinite values, a
 * quaternion that is not one, a stance other than 0 / 1, a tick out of
 * range, a negative push time or period, or values no Cassie state has:
 * the pelvis beyond 10 km or 100 m up, a hinge beyond two turns, a rate
 * beyond 1000, memory beyond 1e4, a push beyond 1e5 N); `state` is
 * untouched then. */
int cas_portable_import(cas_ctx *c, const struct mcp_portable *p, void *state);
/* Name of qpos (vel 0) or qvel (vel 1) entry k: the joint's name, with
 * .x .y .z .qw .qx .qy .qz (free joint position), .vx .. .wz (its
 * velocity), .qw .. .qz / .wx .. .wz (ball joints). */
int cas_portable_coord_name(const cas_world *w, int k, int vel, char *buf,
                            size_t n);
/* Name of mem[k]; NULL out of range. */
const char *cas_portable_mem_name(int k);

/* Roll, pitch, yaw (ZYX) of the unit quaternion q (w, x, y, z), as the
 * pelvis's orientation is named (the estimator's base, the diagnoses). */
void cas_quat_rpy(const double q[4], double rpy[3]);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_CASSIE_H */
