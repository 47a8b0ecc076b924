/* Perception error on terrain data (mtf_jitter): what a robot that
 * measures its ground and obstacles would report. */
#include <math.h>

#include "mcplan/domain.h"
#include "mcplan/rng.h"
#include "mcplan/terrain_file.h"

/* Narrowest platform a jittered list keeps, m. */
#define MIN_WIDTH 0.01
/* The lever arm of a box's heading error, m (see below). */
#define BOX_YAW_ARM 0.5

int mtf_jitter(mtf_terrain *t, double sigma, mcp_rng *rng) {
  if (!t || !rng || !isfinite(sigma) || sigma < 0) return MCP_ERR_ARG;
  if (sigma == 0) return MCP_OK;
  double prev_true_x1 = -INFINITY, prev_x1 = -INFINITY;
  for (int i = 0; i < t->n_platforms; i++) {
    mtf_platform *p = &t->platform[i];
    /* Draws in a fixed order (x0, x1, z) a platform. An edge two platforms
     * share (a step) stays shared: it is one edge, measured once. */
    double e0 = sigma * mcp_rng_normal(rng);
    double e1 = sigma * mcp_rng_normal(rng);
    double ez = sigma * mcp_rng_normal(rng);
    int touches = i > 0 && p->x0 == prev_true_x1;
    double x0 = touches ? prev_x1 : p->x0 + e0;
    double x1 = p->x1 + e1;
    /* Measured edges never cross: a gap measured shut becomes a step, a
     * platform measured too narrow keeps MIN_WIDTH. */
    if (i > 0 && x0 < prev_x1) x0 = prev_x1;
    if (x1 < x0 + MIN_WIDTH) x1 = x0 + MIN_WIDTH;
    prev_true_x1 = p->x1;
    p->x0 = x0;
    p->x1 = x1;
    p->z += ez;
    prev_x1 = x1;
  }
  /* Boxes after every platform (a list of platforms alone jitters as it
   * always did): the centre, then the heading, in that order a box. The
   * heading error is sigma / BOX_YAW_ARM rad: the corners of a box about
   * a metre across move by about sigma, as its centre does. */
  for (int i = 0; i < t->n_boxes; i++) {
    mtf_box *b = &t->box[i];
    b->x += sigma * mcp_rng_normal(rng);
    b->y += sigma * mcp_rng_normal(rng);
    b->yaw += sigma / BOX_YAW_ARM * mcp_rng_normal(rng);
  }
  return MCP_OK;
}
