#include "cassie/course.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/rng.h"

/* The obstacle field: the robot starts at the origin facing +x and must
 * keep walking +x. Boxes of three kinds (posts, blocks, short walls at
 * any heading) are scattered over x in [-2.5, 21] m, |y| < 3 m, with two
 * rows of long walls at |y| = 3.3 m as the field's sides, and one block
 * straight ahead within 2.5-5 m so that walking straight on fails. Only
 * a disc of 0.9 m around the start is kept clear. A layout is kept only
 * if a robot 0.7 m wide can go from the start to x = 21 m moving +x and
 * sideways on a 5 cm occupancy grid (boxes inflated by half the width);
 * otherwise the generator draws again from the same stream. */
enum { GX = 480,
       GY = 120 }; /* grid: x -2.5..21.5, y -3..3 */
static const double X0 = -2.5, Y0 = -3.0, CELL = 0.05, HALF_W = 0.35;

static int inside(const cas_barrier *b, double x, double y, double pad) {
  double c = cos(b->yaw), s = sin(b->yaw);
  double dx = x - b->x, dy = y - b->y;
  double u = c * dx + s * dy, v = -s * dx + c * dy;
  return fabs(u) <= b->hx + pad && fabs(v) <= b->hy + pad;
}

/* Monotone search: reachable cells column by column (+x), spreading
 * sideways within a column through free cells. */
static int passable(const cas_barrier *b, int n, unsigned char (*occ)[GY],
                    unsigned char (*reach)[GY]) {
  memset(occ, 0, sizeof(unsigned char[GX][GY]));
  for (int i = 0; i < n; i++) {
    double r = sqrt(b[i].hx * b[i].hx + b[i].hy * b[i].hy) + HALF_W;
    int x0 = (int)floor((b[i].x - r - X0) / CELL), x1 = (int)ceil((b[i].x + r - X0) / CELL);
    int y0 = (int)floor((b[i].y - r - Y0) / CELL), y1 = (int)ceil((b[i].y + r - Y0) / CELL);
    for (int gx = x0 < 0 ? 0 : x0; gx <= x1 && gx < GX; gx++)
      for (int gy = y0 < 0 ? 0 : y0; gy <= y1 && gy < GY; gy++)
        if (inside(&b[i], X0 + (gx + 0.5) * CELL, Y0 + (gy + 0.5) * CELL, HALF_W))
          occ[gx][gy] = 1;
  }
  memset(reach, 0, sizeof(unsigned char[GX][GY]));
  int sx = (int)((0 - X0) / CELL), sy = (int)((0 - Y0) / CELL);
  if (occ[sx][sy]) return 0;
  reach[sx][sy] = 1;
  for (int gx = sx; gx < GX; gx++) {
    if (gx > sx)
      for (int gy = 0; gy < GY; gy++) reach[gx][gy] = reach[gx - 1][gy] && !occ[gx][gy];
    for (int gy = 1; gy < GY; gy++)
      if (reach[gx][gy - 1] && !occ[gx][gy]) reach[gx][gy] = 1;
    for (int gy = GY - 2; gy >= 0; gy--)
      if (reach[gx][gy + 1] && !occ[gx][gy]) reach[gx][gy] = 1;
    int any = 0;
    for (int gy = 0; gy < GY; gy++) any |= reach[gx][gy];
    if (!any) return 0;
  }
  return 1;
}

static void draw(mcp_rng *r, cas_barrier *b) {
  double kind = mcp_rng_uniform(r);
  b->yaw = mcp_rng_range(r, -CAS_FIELD_PI, CAS_FIELD_PI);
  if (kind < 0.35) { /* post */
    b->hx = b->hy = mcp_rng_range(r, 0.08, 0.15);
  } else if (kind < 0.7) { /* block */
    b->hx = mcp_rng_range(r, 0.2, 0.4);
    b->hy = mcp_rng_range(r, 0.2, 0.4);
  } else { /* short wall */
    b->hx = 0.08;
    b->hy = mcp_rng_range(r, 0.5, 0.9);
  }
  b->hz = mcp_rng_range(r, 0.3, 0.6);
}

int cas_field_layout(uint64_t seed, cas_barrier *out, int max) {
  mcp_rng r;
  mcp_rng_seed(&r, mcp_rng_derive(seed, 0x6669656c64ULL));
  int n = max < CAS_MAX_BARRIERS ? max : CAS_MAX_BARRIERS;
  if (n < CAS_FIELD_BOXES) return 0;
  /* the grids (2 x 58 kB) on the heap: init time, and any thread may call */
  unsigned char(*occ)[GY] = malloc(sizeof(unsigned char[GX][GY]));
  unsigned char(*reach)[GY] = malloc(sizeof(unsigned char[GX][GY]));
  int found = 0;
  for (int attempt = 0; attempt < 1000 && occ && reach && !found; attempt++) {
    int k = 0;
    /* the sides: long walls at |y| = 3.3 m */
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < 4; i++)
        out[k++] = (cas_barrier){.x = -2.5 + 6.0 * i + 3.0, .y = 3.3 * side, .hx = 3.0, .hy = 0.1, .hz = 0.5, .yaw = 0};
    /* a block across the straight line */
    cas_barrier *s = &out[k++];
    *s = (cas_barrier){.x = mcp_rng_range(&r, 2.5, 5.0), .y = mcp_rng_range(&r, -0.15, 0.15), .hx = mcp_rng_range(&r, 0.2, 0.35), .hy = mcp_rng_range(&r, 0.45, 0.7), .hz = 0.5, .yaw = mcp_rng_range(&r, -0.3, 0.3)};
    while (k < CAS_FIELD_BOXES) {
      cas_barrier *b = &out[k];
      draw(&r, b);
      b->x = mcp_rng_range(&r, -2.5, 21.0);
      b->y = mcp_rng_range(&r, -3.0, 3.0);
      double rr = sqrt(b->hx * b->hx + b->hy * b->hy);
      if (hypot(b->x, b->y) < 0.9 + rr) continue; /* keep the start clear */
      k++;
    }
    found = passable(out, k, occ, reach) ? k : 0;
  }
  free(occ);
  free(reach);
  return found;
}
