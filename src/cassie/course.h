/* The barrier course: regularly spaced walls to weave through, with seeded
 * variations. Private to src/cassie/. */
#ifndef CASSIE_COURSE_H
#define CASSIE_COURSE_H

#include <stdint.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"

/* Lay out up to `max` barriers from `seed`; returns how many. */
int cas_course_layout(uint64_t seed, cas_barrier *out, int max);
/* Lay out an obstacle field (src/cassie/field.c) from `seed`; returns how
 * many boxes (CAS_FIELD_BOXES), or 0 when `max` is too small or no
 * passable layout was found. */
#define CAS_FIELD_BOXES 64
#define CAS_FIELD_PI 3.14159265358979323846
int cas_field_layout(uint64_t seed, cas_barrier *out, int max);
/* The weave course (src/cassie/weave.c, docs/cassie-weave.md): rows of
 * barriers every CAS_WEAVE_SPACING m between side walls, one gap a row on
 * alternate sides, feasible by construction under a kinematic model of
 * the measured action primitives. */
#define CAS_WEAVE_HALF_WIDTH 1.8 /* the corridor: side walls' inner faces, m */
#define CAS_WEAVE_X1 4.5         /* the first row, m */
#define CAS_WEAVE_SPACING 3.5    /* between rows, m */
#define CAS_WEAVE_ROWS 3
#define CAS_WEAVE_END CAS_WEAVE_END_X /* the end line: 1 m past the last row */
#define CAS_WEAVE_GAP_MIN 1.1         /* gap widths, m */
#define CAS_WEAVE_GAP_MAX 1.4
#define CAS_WEAVE_OFFSET_FIRST 0.2 /* the first gap's near edge off the centre line, m */
#define CAS_WEAVE_CENTRE_MIN 0.4   /* any other gap's centre off it, on the other */
#define CAS_WEAVE_CENTRE_MAX 0.8   /* side from the gap before, m */
#define CAS_WEAVE_CLEARANCE 0.10   /* the route's footprint grown by this, m */
#define CAS_WEAVE_ROUTE_CYCLES 90  /* a route reaches the end line within, cycles */
#define CAS_WEAVE_ATTEMPTS 200
#define CAS_WEAVE_RUNUP 8                                                      /* a route walks straight for its first cycles */
#define CAS_WEAVE_CTRL_DT 0.004                                                /* the controller's period and command filter */
#define CAS_WEAVE_CMD_TAU 0.25 /* (models/cassie.xml, src/cassie/control.c) */ /* layouts drawn before giving up */
#define CAS_WEAVE_BOXES 18                                                     /* boxes a layout may use */
/* The robot's footprint around the pelvis in the heading frame (the
 * extent of every geom that can touch a box, measured over all actions
 * and switches by `mcplan-cassie-walk primitives`, rounded up). */
#define CAS_WEAVE_FOOT_FWD 0.41
#define CAS_WEAVE_FOOT_BACK 0.47
#define CAS_WEAVE_FOOT_HALF 0.28

/* A pose of the kinematic model (src/cassie/weave.c): the pelvis (x, y,
 * with the start's transient), the heading psi, the model's own
 * integration (bx, by), the controller's filtered commands and the
 * velocity lags' states, and the cycles run. */
typedef struct cas_weave_pose {
  double x, y, psi, bx, by;
  double cmd[3];
  double v[3][2];
  int cycle;
} cas_weave_pose;
/* The standing start (before cycle 0). */
void cas_weave_model_start(cas_weave_pose *p);
/* One 0.3 s segment of `action`. */
void cas_weave_model_step(cas_weave_pose *p, int action);
/* The weave layout of `seed` (its draw number `attempt`), unchecked:
 * returns how many boxes, or 0 if max < CAS_WEAVE_BOXES. */
int cas_weave_draw(uint64_t seed, int attempt, cas_barrier *out, int max);
/* The first accepted draw of `seed`: a route exists at
 * CAS_WEAVE_CLEARANCE and no held action gets through; returns how many
 * boxes, 0 if max is too small or no draw was accepted. */
int cas_weave_layout(uint64_t seed, cas_barrier *out, int max);
/* A route through boxes b[0..n-1] under the model at clearance `clear`:
 * writes the action of each cycle (acts[0] is walk, the fixed first
 * cycle) and returns how many cycles reach the end line, 0 if none within
 * min(max, CAS_WEAVE_ROUTE_CYCLES). */
int cas_weave_route(const cas_barrier *b, int n, double clear, int *acts, int max);
/* The model run through acts[0..n_acts-1]: the cycle whose segment hits
 * a box first (-1 if none); *x_end the pelvis x before that segment or at
 * the end. */
int cas_weave_replay_model(const cas_barrier *b, int n, const int *acts, int n_acts,
                           double clear, double *x_end);

/* Move the model's barrier pool (geoms geom0.. geom0+pool-1) onto the
 * layout; unused pool geoms stay parked and stop colliding. */
void cas_course_place(mjModel *m, int geom0, int pool, const cas_barrier *b,
                      int n);

#endif
