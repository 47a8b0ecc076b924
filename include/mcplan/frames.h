/* Frames of a Cassie run drawn by MuJoCo's own renderer, offscreen, for
 * pictures (src/apps/mcplan-frames.c, tests/test_frames.c). Its own library,
 * libmcplan-frames (prefix frm_): it needs an OpenGL context (GLFW, a hidden window on an X
 * display such as Xvfb) and zlib.
 *
 * Rendering never touches simulation memory: a view owns a copy of the
 * world's model (barriers already placed) and its own mjData, into which
 * the pose of a state is copied.
 */
#ifndef MCPLAN_FRAMES_H
#define MCPLAN_FRAMES_H

#include <stddef.h>
#include <stdio.h>

#include <mujoco/mujoco.h>

#include "mcplan/domain.h"

/* Open the OpenGL context (a hidden GLFW window) and make it current.
 * MuJoCo's fatal errors (a rendering one included) go to mju_user_error,
 * whose default waits for Enter: a program sets its own (it must not
 * return) before calling this.
 * Returns 0, or -1 with the reason in `why` (no display, no GLX, ...).
 * One context per process; frm_gl_close releases it. */
int frm_gl_open(char *why, size_t n);
void frm_gl_close(void);

/* A camera following the pelvis, and what is drawn besides the model. */
typedef struct frm_look {
  double azimuth;   /* deg: 0 looks along +x (from behind), 90 along +y */
  double elevation; /* deg, negative looks down */
  double distance;  /* m from the look-at point */
  double ahead;     /* m the look-at point leads the pelvis along x */
  int robot;        /* draw the robot's bodies (0: the static world only) */
  int grid;         /* 1 m floor grid lines */
} frm_look;

void frm_look_default(frm_look *l);

typedef struct frm_view {
  mjModel *m; /* render copy of the world's model */
  mjData *d;  /* render data: poses are copied in here */
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  int width, height;
  unsigned char *rgb;     /* last frame, width x height RGB, top row first */
  unsigned char *scratch; /* the same, bottom row first (OpenGL order) */
} frm_view;

/* Make a view of `world_model` rendering width x height frames (needs the
 * current context of frm_gl_open). Returns 0, or -1 with a reason. */
int frm_view_init(frm_view *v, const mjModel *world_model, int width,
                  int height, char *why, size_t n);
void frm_view_free(frm_view *v);

/* Draw the robot at `qpos` (the model's nq values) into v->rgb, seen as
 * `look` says, with the pelvis path path_xy[0..n_path-1] (x, y pairs; may
 * be NULL) on the floor and `label` (may be NULL) in the top left corner.
 * Returns 0, or -1 if the offscreen buffer is unavailable. */
int frm_view_render(frm_view *v, const frm_look *look, const double *qpos,
                    const double *path_xy, int n_path, const char *label);

/* The pose of a Cassie state: observes it through the domain (whose
 * context, a cas_ctx, then holds it in its scratch mjData) and returns
 * that data's qpos, valid until the context is used again. */
const double *frm_cassie_qpos(const mcp_domain *dom, const void *state,
                              mcp_obs *obs);

/* Write an RGB image (top row first) as PNG. Returns 0 or -1. */
int frm_png_write(FILE *f, const unsigned char *rgb, int width, int height);

/* One row of an mcplan-run trace (--trace FILE.csv). */
typedef struct frm_row {
  int cycle;
  double t;
  int action; /* index into the domain's actions */
  double x, y, z, pitch, vx;
} frm_row;

/* Read up to `max` rows of a trace written by mcplan-run over `dom`.
 * Returns the row count, or -1 with a reason (line number) in `why`. */
int frm_trace_read(FILE *f, const mcp_domain *dom, frm_row *rows, int max,
                   char *why, size_t n);

/* Nonzero unless `obs` matches the trace row to the trace's printed
 * precision (the replay check). */
int frm_row_differs(const frm_row *r, const mcp_obs *obs);

#endif
