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
/* Move the model's barrier pool (geoms geom0.. geom0+pool-1) onto the
 * layout; unused pool geoms stay parked and stop colliding. */
void cas_course_place(mjModel *m, int geom0, int pool, const cas_barrier *b,
                      int n);

#endif
