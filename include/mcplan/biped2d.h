/* The reduced-order planar biped domain (biped2d).
 *
 * A 30 kg body with two point feet, each leg a pair of series spring-dampers
 * (length and angle) driven by geared motors, on a platform terrain with
 * bottomless gaps; a clock-driven ATRIAS-style blind-walking controller
 * whose parameter sets are the domain's six actions. Fixed-step RK4.
 *
 * Conventions: x forward, z up, pitch theta counter-clockwise (nose back is
 * positive). A leg's absolute angle a = phi + theta; the foot sits at
 * hip + l (sin a, -cos a). The hip is at the body's centre of mass.
 *
 * Memory: b2d_terrain, b2d_ctx and b2d_state are plain fixed-size structs
 * the caller owns; nothing here allocates.
 */
#ifndef MCPLAN_BIPED2D_H
#define MCPLAN_BIPED2D_H

#include <stdint.h>

#include "mcplan/domain.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Terrain ------------------------------------------------------------ */

#define B2D_MAX_PLATFORMS 512
#define B2D_GRID 4096

enum { B2D_TERRAIN_FLAT = 0,
       B2D_TERRAIN_STEPS = 1,
       B2D_TERRAIN_GAPS = 2,
       B2D_TERRAIN_KINDS = 3 };

/* A platform: solid ground for x0 <= x < x1 and every z <= h. Where two
 * platforms touch (x1 of one == x0 of the next) the height change is a
 * vertical side face; where they do not, the space between is a bottomless
 * gap. */
typedef struct b2d_platform {
  double x0, x1, h;
} b2d_platform;

typedef struct b2d_terrain {
  int kind; /* B2D_TERRAIN_* */
  int n;    /* platforms in use, sorted by x, non-overlapping */
  uint64_t seed;
  double length; /* ground reaches at least this far, m */
  b2d_platform p[B2D_MAX_PLATFORMS];
  /* Lookup grid (built by b2d_terrain_finish): cell c covers
   * [grid_x0 + c / grid_inv, ...) and holds the first platform whose x1 is
   * beyond the cell's start. */
  double grid_x0, grid_inv;
  int ncell;
  uint16_t cell[B2D_GRID];
} b2d_terrain;

/* Fill `t` with terrain of `kind`, reproducible from `seed` on any machine.
 * All kinds start with a flat platform from x = -2 to 2 m at height 0 (the
 * robot starts at x = 0). flat: one platform. steps: platforms 0.3-1 m wide
 * touching each other, adjacent heights differing by -0.1..0.1 m. gaps: the
 * paper's terrain: the same platforms separated by bottomless gaps
 * 0.1-0.2 m wide. `length` <= 0 means 60 m (30 s at the fastest action
 * plus margin). Returns MCP_OK, MCP_ERR_ARG (NULL, bad kind, NaN length)
 * or MCP_ERR_SIZE (more platforms than B2D_MAX_PLATFORMS needed). */
int b2d_terrain_generate(b2d_terrain *t, int kind, uint64_t seed, double length);

/* Build the lookup grid after editing t->p / t->n by hand (tests and
 * hand-made courses). Returns MCP_OK, or MCP_ERR_ARG when the platforms are
 * unsorted, overlapping or empty. */
int b2d_terrain_finish(b2d_terrain *t);

/* Kind from its name ("flat", "steps", "gaps"); -1 if unknown. */
int b2d_terrain_parse_kind(const char *name);
/* Name of a kind; NULL if out of range. */
const char *b2d_terrain_kind_name(int kind);

/* Distance from x to the nearest edge of the platform under it that
 * borders a gap (where a foot could slip in); INFINITY over a platform with
 * no such edge, 0 over a gap. */
double b2d_terrain_edge_distance(const b2d_terrain *t, double x);

/* Ground height under x; NAN over a gap or beyond the terrain. */
double b2d_terrain_height(const b2d_terrain *t, double x);

/* Contact of a point with the solid ground: returns 1 if (x, z) is inside,
 * with `depth` the distance to the nearest boundary point (top, exposed
 * side face, or the corner where a side face meets a lower neighbour) and
 * (nx, nz) the unit direction from the point to that boundary point (the
 * way the ground pushes). Returns 0 (depth 0) outside. A pure function of
 * its arguments. */
int b2d_terrain_contact(const b2d_terrain *t, double x, double z,
                        double *depth, double *nx, double *nz);

/* ---- Model parameters --------------------------------------------------- */

typedef struct b2d_params {
  double m_body;                                 /* 30 kg */
  double i_body;                                 /* 0.3 kg m^2 pitch inertia */
  double m_foot;                                 /* 0.4 kg each */
  double gravity;                                /* 9.81 m/s^2 */
  double k_len, b_len;                           /* leg length series spring 1e4 N/m, damper 1e2 N s/m */
  double k_ang, b_ang;                           /* leg angle series spring 1e4 N m/rad, 1e2 N m s/rad */
  double rotor_inertia;                          /* 1e-3 kg m^2 (motor side) */
  double rotor_damping;                          /* 0.1 N m s/rad (motor side) */
  double torque_limit;                           /* 12 N m (motor side) */
  double ratio_len;                              /* 48: reflected inertia 2.304 kg */
  double ratio_ang;                              /* 16: reflected inertia 0.256 kg m^2 */
  double len_min, len_max;                       /* hard stops on l_eq, 0.3 .. 1.0 m */
  double len_stop_kp, len_stop_kd, len_stop_cap; /* 4e3, 4e1, 1e5 */
  double ang_min, ang_max;                       /* hard stops on phi_eq, -1.5 .. 1.5 rad */
  double ang_stop_kp, ang_stop_kd, ang_stop_cap; /* 1e3, 1e1, 1e3 */
  double stop_fade;                              /* damping fade-in beyond a stop, 0.01 m (rad) */
  /* Ground. The prototype's 1e6 N/m contact with 1.5x critical damping and
   * a 1e4 N s/m friction ramp were stepped at 1/8 ms; at 1.25 ms they are
   * beyond RK4's stability for a 0.4 kg foot and chatter. These defaults
   * are chosen for the 1.25 ms step (test_biped2d_model compares both with
   * an 8x finer step). */
  double k_ground;     /* 2e5 N/m */
  double b_ground;     /* 4e2 N s/m (0.7 of critical for a foot) */
  double mu;           /* 1 */
  double slip_damping; /* 3e2 N s/m: friction = -clamp(c v_t / (mu Fn)) mu Fn */
  double k_grip;       /* 1e5 N/m: on a platform top the friction also has a
                           spring to where the foot gripped (b2d_state.grip),
                           so a loaded foot stands still instead of creeping;
                           past mu Fn the grip point slides. 0 = viscous only */
  double dt;           /* RK4 step, 1.25e-3 s (divides the runtime's 0.02 s
                           chunks and the 0.3 s cycle) */
  int control_div;     /* controller runs every control_div steps (1: 800 Hz) */
} b2d_params;

/* The documented defaults above. */
void b2d_params_default(b2d_params *p);

/* ---- State -------------------------------------------------------------- */

/* Generalized coordinates: index k into b2d_state.y is the coordinate,
 * B2D_V(k) its rate. */
enum {
  B2D_X = 0,
  B2D_Z,
  B2D_TH, /* body position and pitch */
  B2D_F0X,
  B2D_F0Z,
  B2D_F1X,
  B2D_F1Z, /* foot positions (world) */
  B2D_LE0,
  B2D_PE0,
  B2D_LE1,
  B2D_PE1, /* motor-side equilibrium length and
                                         angle of each leg */
  B2D_NQ
};
#define B2D_NY (2 * B2D_NQ)
#define B2D_V(k) (B2D_NQ + (k))

/* One state snapshot: plain bytes, memcpy-able, no pointers, no padding. */
typedef struct b2d_state {
  double y[B2D_NY]; /* coordinates y[0..10], rates y[11..21]: see the enum */
  double phase;     /* gait clock of leg 0 in [0, 1); leg 1 is half a cycle on */
  double lift_x[2]; /* each foot's x relative to the hip when its swing began */
  double vx_filt;   /* low-passed body forward speed the foot placement uses */
  double u[4];      /* motor commands held between controller updates:
                         output-side force/torque for le0, pe0, le1, pe1 */
  double grip[2];   /* x of each foot's grip point on a platform top (the
                         friction spring's rest point); the foot's own x
                         while it is off the top */
  uint64_t steps;   /* integration steps since the start (time = steps dt) */
  uint64_t fallen;  /* nonzero once terminal */
} b2d_state;

/* ---- Controller and actions --------------------------------------------- */

/* The five real parameters of the blind-walking controller. */
typedef struct b2d_gait {
  double speed;       /* target forward speed, m/s */
  double step_rate;   /* gait clock rate, cycles/s (two steps per cycle) */
  double step_height; /* swing foot lift, m */
  double push;        /* extra leg force in late stance (jump), N */
  double step_offset; /* foothold shift ahead of the Raibert point, m */
} b2d_gait;

enum { B2D_WALK = 0,
       B2D_SHORT,
       B2D_LONG,
       B2D_JUMP,
       B2D_HIGH,
       B2D_SLOW,
       B2D_NACTIONS };

/* The action table: the gait of action a (NULL if out of range). */
const b2d_gait *b2d_action_gait(int a);
/* Name of action a ("walk", "short", "long", "jump", "high", "slow"). */
const char *b2d_action_name(int a);
/* All B2D_NACTIONS names, in action order (static storage). */
const char *const *b2d_action_names(void);

/* ---- Domain ------------------------------------------------------------- */

/* Everything the domain's calls need; the caller owns it and the terrain,
 * which must outlive it. */
typedef struct b2d_ctx {
  b2d_params prm;
  const b2d_terrain *terrain;
  double goal_speed; /* the walk action's speed, m/s */
  /* Derived from prm at init (read-only). */
  double inv_m_body, inv_i_body, inv_m_foot;
  double j_len, j_ang, inv_j_len, inv_j_ang; /* reflected motor inertia */
  double d_len, d_ang;                       /* reflected rotor damping */
  double u_max_len, u_max_ang;               /* output-side command limits */
} b2d_ctx;

/* Fill `d` (every field) for `t` with default parameters (prm NULL) or
 * `prm`. Returns MCP_OK, MCP_ERR_ARG (NULL) or MCP_ERR_CONFIG.
 *
 * The domain: name "biped2d", state_size sizeof(b2d_state), the six
 * actions above (default walk), cycle 0.3 s, goal_speed the walk speed.
 * advance() runs whole integration steps (seconds rounded to a multiple of
 * prm.dt), so chunks that are multiples of dt give the same bytes as one
 * call. perturb() takes n_noise = 3 values: body vx, vz (m/s) and pitch
 * rate (rad/s). observe() reports obs.ground as the platform under the
 * body, or over a gap the lower of the platforms beside it. Terminal (see
 * b2d_terminal): body less than 0.5 m above that ground, |pitch| > 1 rad,
 * legs more than 0.8 pi apart, or a foot 0.12 m below the ground (in a
 * gap). */
int b2d_domain_init(mcp_domain *d, b2d_ctx *ctx, const b2d_terrain *t,
                    const b2d_params *prm);

/* The standard start state: at x = 0 on the start platform, walking at the
 * walk action's speed, leg 0 early in stance. */
void b2d_state_start(b2d_state *s, const b2d_terrain *t);

/* Advance the model `steps` integration steps under gait `g` (the
 * controller included), stopping at a terminal state; returns the steps
 * taken. A lower-level entry than the domain's advance (which takes an
 * action index and seconds). `fx` (N) is an extra horizontal force on the
 * body during these steps (pushes in tests; 0 normally). */
long b2d_run(const b2d_ctx *ctx, b2d_state *s, const b2d_gait *g, long steps,
             double fx);

/* Nonzero if `s` is terminal: body too low above the ground or below it,
 * |pitch| too large, the legs split too wide, or a foot sunk into a gap. */
int b2d_terminal(const b2d_ctx *ctx, const b2d_state *s);

/* The domain's validate() as a direct call: MCP_OK, or MCP_ERR_STATE for
 * a state that is not finite, has its phase outside [0, 1), commands
 * beyond the motor limits or a foot at the hip. */
int b2d_state_check(const b2d_ctx *ctx, const b2d_state *s);

/* ---- Portable state (include/mcplan/portable.h, docs/lcm.md) -------------
 *
 * q[0..10] are b2d_state.y[0..10] in the enum's order (body x, z, pitch;
 * foot 0 x, z; foot 1 x, z; leg 0 motor-side length, angle; leg 1 the
 * same), m and rad, and v[0..10] their rates. t = steps * dt. The
 * controller's memory, mem[]:
 *   0 phase     gait clock of leg 0 in [0, 1); leg 0 is in stance for
 *               phase < 0.5, leg 1 otherwise (the stance leg is the clock's)
 *   1, 2 lift_x each foot's x relative to the hip at its last lift-off, m
 *   3 vx_filt   low-passed forward speed the foot placement uses, m/s
 *   4..7 u      held motor commands (output side): leg 0 length force N,
 *               angle torque N m, leg 1 the same (optional)
 *   8, 9 grip   each foot's friction anchor x, m (optional)
 * nmem is 4, 8 or 10: commands left out are zero until the controller's
 * next update (the next step at the default 800 Hz: no difference), grip
 * points left out are where each foot stands (a loaded foot's friction
 * spring starts unstretched). No push: push and push_left must be 0. */
#define B2D_PORT_MEM_MIN 4
#define B2D_PORT_MEM_U 8
#define B2D_PORT_MEM_FULL 10

struct mcp_portable;
/* Everything in `s` (nmem 10): imports back bit-identically. */
int b2d_portable_export(const b2d_ctx *ctx, const b2d_state *s,
                        struct mcp_portable *p);
/* A state from `p` alone: MCP_OK, or MCP_ERR_STATE (wrong layout or
 * counts, a push, negative or non-finite time, or a state the domain's
 * validation refuses); `s` is untouched then. */
int b2d_portable_import(const b2d_ctx *ctx, const struct mcp_portable *p,
                        b2d_state *s);
/* Names of q[k] (v[k] is its rate) and mem[k], for docs and clients;
 * NULL out of range. */
const char *b2d_portable_q_name(int k);
const char *b2d_portable_mem_name(int k);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_BIPED2D_H */
