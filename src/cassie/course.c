#include "cassie/course.h"

#include <math.h>

#include "mcplan/rng.h"

/* Walls every ~4 m, alternately from the left and from the right, each
 * reaching a little past the centre line, so the robot has to move about
 * half a metre to the open side before every wall: a slalom. The seed
 * varies the spacing, which side starts, how far past the centre each
 * wall reaches and its length. */
int cas_course_layout(uint64_t seed, cas_barrier *out, int max) {
  mcp_rng r;
  mcp_rng_seed(&r, seed);
  int n = max < CAS_COURSE_WALLS ? max : CAS_COURSE_WALLS;
  double side = mcp_rng_uniform(&r) < 0.5 ? 1.0 : -1.0;
  double x = 3.0;
  const double spacing = 4.0;
  for (int i = 0; i < n; i++) {
    cas_barrier *b = &out[i];
    double reach = 0.05 + 0.15 * mcp_rng_uniform(&r); /* past centre, m */
    b->hx = 0.1;
    b->hy = 0.6 + 0.2 * mcp_rng_uniform(&r);
    b->hz = 0.5;
    b->yaw = 0;
    b->x = x + 0.3 * (2 * mcp_rng_uniform(&r) - 1);
    /* inner edge at -side * reach, wall extends towards +side */
    b->y = side * (b->hy - reach);
    side = -side;
    x += spacing;
  }
  return n;
}

void cas_course_place(mjModel *m, int geom0, int pool, const cas_barrier *b,
                      int n) {
  for (int i = 0; i < pool; i++) {
    int g = geom0 + i;
    if (i < n) {
      m->geom_pos[3 * g] = b[i].x;
      m->geom_pos[3 * g + 1] = b[i].y;
      m->geom_pos[3 * g + 2] = b[i].hz;
      m->geom_size[3 * g] = b[i].hx;
      m->geom_size[3 * g + 1] = b[i].hy;
      m->geom_size[3 * g + 2] = b[i].hz;
      m->geom_quat[4 * g] = cos(0.5 * b[i].yaw);
      m->geom_quat[4 * g + 1] = m->geom_quat[4 * g + 2] = 0;
      m->geom_quat[4 * g + 3] = sin(0.5 * b[i].yaw);
      m->geom_rbound[g] =
          sqrt(b[i].hx * b[i].hx + b[i].hy * b[i].hy + b[i].hz * b[i].hz);
    } else {
      m->geom_contype[g] = 0;
      m->geom_conaffinity[g] = 0;
    }
  }
}
