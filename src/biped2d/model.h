/* The biped's equations of motion and RK4 step (private to biped2d).
 *
 * The state vector y is b2d_state.y (coordinates, then rates). The mass
 * matrix is diagonal in these coordinates (body, Cartesian feet, motor
 * outputs), so the model is M dv/dt = F(q, v, u): the series springs are
 * functions of the leg length l = |foot - hip| and angle phi, and their
 * forces follow from the gradient of the spring energy. */
#ifndef BIPED2D_MODEL_H
#define BIPED2D_MODEL_H

#include "mcplan/biped2d.h"

#define B2D_PI 3.14159265358979323846

/* Fill ctx's derived constants from ctx->prm; MCP_ERR_CONFIG if a
 * parameter is out of range. */
int b2d_model_init(b2d_ctx *c);

/* Leg geometry of leg i from y: length, relative angle, their rates, and
 * the foot's position relative to the hip. */
typedef struct b2d_leg {
  double l, phi, dl, dphi, rx, rz;
} b2d_leg;
void b2d_leg_state(const double *y, int i, b2d_leg *g);

/* Clamp output-side commands to the motor limits. */
void b2d_clamp_u(const b2d_ctx *m, const double *u_in, double *u_out);

/* Each leg's direction at the start of a step: absolute angle and unit
 * vector. Within a step, leg angles are measured from it (a small-angle
 * series instead of an atan2 per RK4 stage). */
typedef struct b2d_ref {
  double a[2], ux[2], uz[2];
  double grip[2]; /* grip points (b2d_state.grip) for the step */
  int gripped;    /* 0: viscous friction only (b2d_leg_ref sets 0) */
} b2d_ref;
void b2d_leg_ref(const double *y, b2d_ref *ref);

/* After a step: move each foot's grip point with it while it is off a
 * platform top or slipping (spring force beyond mu Fn). `before` holds the
 * feet's positions at the step's start (x0, z0, x1, z1). */
void b2d_grip_update(const b2d_ctx *m, b2d_state *s, const double *before);
/* dy/dt with leg angles measured from `ref`; equal to b2d_deriv to
 * rounding. */
void b2d_deriv_ref(const b2d_ctx *m, const double *y, const b2d_ref *ref,
                   const double *u, double fx, double *dy);

/* dy/dt for clamped commands u[4] and an extra horizontal body force fx. */
void b2d_deriv(const b2d_ctx *m, const double *y, const double *u, double fx,
               double *dy);

/* One RK4 step of prm.dt in place (u already clamped). */
void b2d_rk4(const b2d_ctx *m, double *y, const double *u, double fx);
/* The same with the step's leg reference already computed from y. */
void b2d_rk4_ref(const b2d_ctx *m, double *y, const b2d_ref *r, const double *u,
                 double fx);

/* Total mechanical energy: kinetic + gravity + series springs + ground
 * springs + hard-stop springs (exact when their dampers are zero and the
 * caps are not reached). */
double b2d_energy(const b2d_ctx *m, const double *y);

#endif
