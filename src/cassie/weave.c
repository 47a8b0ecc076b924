/* The weave course (terrain `weave`): the paper's "course with regularly
 * spaced barriers that the robot has to weave through", made feasible by
 * construction from our own action primitives.
 *
 * The robot starts at the origin facing +x in a corridor between two side
 * walls (inner faces at |y| = CAS_WEAVE_HALF_WIDTH). Rows of barriers
 * cross it every CAS_WEAVE_SPACING m; each row leaves one gap, on
 * alternate sides of the centre line, so the robot must move sideways
 * between every two rows. The seed draws which side comes first, each
 * gap's offset and width. The first gap never covers the centre line, so
 * walking straight on hits the first row; the side walls stop a held
 * sidestep or turn.
 *
 * A layout is kept only if a route exists: a sequence of 0.3 s action
 * segments, starting with the fixed first cycle of walk, that reaches the
 * end line (CAS_WEAVE_END) within CAS_WEAVE_ROUTE_CYCLES cycles with the
 * robot's footprint, inflated by CAS_WEAVE_CLEARANCE, touching no box,
 * under a kinematic model of the actions built from what the real model
 * does (below; docs/figures/cassie-primitives.csv); and only if no action
 * held from the start reaches the end line under that model. Otherwise
 * the generator draws again from the same seed's stream. The search is a
 * beam search over the model's poses (place, heading, filtered commands,
 * velocity lags); routes walk straight for CAS_WEAVE_RUNUP cycles, then
 * keep their heading. The layout depends on the seed alone (not on the
 * MuJoCo model loaded), so a planner on another model sees the same
 * course. docs/cassie-weave.md says how well the model predicts
 * MuJoCo and how many found routes, replayed in MuJoCo, clear every box. */
#include "cassie/course.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cassie/control.h"
#include "mcplan/rng.h"

/* ---- the kinematic model ----------------------------------------------
 * A linear model of how the walking controller answers its commands,
 * built from what the real model does (docs/cassie-weave.md):
 *  - the heading is the controller's own (its yaw-rate command filtered
 *    with time constant CAS_WEAVE_CMD_TAU at CAS_WEAVE_CTRL_DT and
 *    integrated, as src/cassie/control.c does): exact whatever the switches;
 *  - the pelvis velocity in the heading frame follows the same filtered
 *    commands through first-order lags: forward, X_STAGES lags of X_TAU;
 *    sideways, Y_GAIN times the command (plus VY_TURN of the yaw rate)
 *    through Y_STAGES lags of Y_TAU. The measured answer to a switch takes
 *    about two seconds (docs/figures/cassie-primitives.csv: a sidestep
 *    reaches half its sideways speed ~1.2 s after the switch from walk).
 *    The constants are a least-squares fit (tools/weave-fit.py) of the
 *    pelvis positions of MuJoCo replays of 30 routes: per cycle error
 *    0.06 m RMS on each axis, at most 0.2-0.25 m forward and 0.15-0.17 m
 *    sideways, on the fitted and on held-out routes alike;
 *  - the start's own transient (the first steps from standing lag and sway
 *    sideways by up to 0.4 m, which the controller's velocity integrator
 *    takes back over ~7 s): START[c] is where walking from the start put
 *    the pelvis after cycle c, and the model adds START[c] less where the
 *    model itself puts walking from rest, as a world-frame correction
 *    (constant after the table). */
#define CAS_WEAVE_NSTART 40
#define X_TAU 0.9
#define X_STAGES 3
#define Y_TAU 0.6
#define Y_STAGES 2
#define Y_GAIN 1.2
#define VY_TURN 0.12
#define SUB 15 /* velocity substeps per segment (20 ms, 5 controller periods) */
/* the beam's sideways guide: m of progress a m off the next gap costs */
#define GUIDE 4.0

/* BEGIN primitives (tools/weave-primitives.sh rewrites this block) */
/* measured by `mcplan-cassie-walk primitives` on models/cassie.xml:
 * the pelvis x, y after each cycle of walking from the start */
static const float START[CAS_WEAVE_NSTART][2] = {
    {0.0018f, -0.0464f},
    {0.0086f, -0.1655f},
    {0.0284f, -0.2265f},
    {0.0670f, -0.3257f},
    {0.1272f, -0.3391f},
    {0.2100f, -0.3987f},
    {0.3163f, -0.3792f},
    {0.4455f, -0.4041f},
    {0.5950f, -0.3673f},
    {0.7610f, -0.3643f},
    {0.9403f, -0.3256f},
    {1.1290f, -0.2993f},
    {1.3251f, -0.2715f},
    {1.5260f, -0.2268f},
    {1.7297f, -0.2120f},
    {1.9343f, -0.1591f},
    {2.1377f, -0.1562f},
    {2.3411f, -0.1020f},
    {2.5433f, -0.1065f},
    {2.7443f, -0.0562f},
    {2.9432f, -0.0646f},
    {3.1405f, -0.0230f},
    {3.3347f, -0.0298f},
    {3.5260f, -0.0027f},
    {3.7141f, -0.0015f},
    {3.8999f, 0.0049f},
    {4.0837f, 0.0180f},
    {4.2658f, 0.0055f},
    {4.4475f, 0.0279f},
    {4.6289f, 0.0032f},
    {4.8104f, 0.0304f},
    {4.9916f, -0.0001f},
    {5.1727f, 0.0279f},
    {5.3537f, -0.0031f},
    {5.5348f, 0.0216f},
    {5.7163f, -0.0041f},
    {5.8970f, 0.0121f},
    {6.0769f, -0.0019f},
    {6.2560f, -0.0001f},
    {6.4348f, 0.0026f},
};
/* END primitives */

/* One segment of `action` on the model's own state (no correction). */
static void raw_step(cas_weave_pose *p, int action) {
  const double dt = CAS_WEAVE_CTRL_DT, al = dt / (CAS_WEAVE_CMD_TAU + dt), r = 1 - al;
  const int per = (int)lround(0.3 / dt) / SUB; /* controller periods per substep */
  const double h = per * dt, bx = 1 - exp(-h / X_TAU), by = 1 - exp(-h / Y_TAU);
  const double *tgt = cas_action_table[action];
  double rn = pow(r, per), geo = r * (1 - rn) / (1 - r);
  for (int j = 0; j < SUB; j++) {
    /* the heading over `per` controller periods, exactly (c_i = t + (c0 - t) r^i) */
    double c2 = p->cmd[2];
    p->psi += dt * (per * tgt[2] + (c2 - tgt[2]) * geo);
    for (int i = 0; i < 3; i++) p->cmd[i] = tgt[i] + (p->cmd[i] - tgt[i]) * rn;
    double u = p->cmd[0], v = Y_GAIN * p->cmd[1] + VY_TURN * p->cmd[2];
    for (int s = 0; s < X_STAGES; s++) u = p->v[s][0] += bx * (u - p->v[s][0]);
    for (int s = 0; s < Y_STAGES; s++) v = p->v[s][1] += by * (v - p->v[s][1]);
    double c = cos(p->psi), sn = sin(p->psi);
    p->bx += h * (c * u - sn * v);
    p->by += h * (sn * u + c * v);
  }
}

static double walk_rest[CAS_WEAVE_NSTART][2];
static pthread_once_t walk_once = PTHREAD_ONCE_INIT;
static void walk_init(void) {
  cas_weave_pose p;
  memset(&p, 0, sizeof p);
  for (int c = 0; c < CAS_WEAVE_NSTART; c++) {
    raw_step(&p, CAS_WALK);
    walk_rest[c][0] = p.bx;
    walk_rest[c][1] = p.by;
  }
}

void cas_weave_model_start(cas_weave_pose *p) {
  memset(p, 0, sizeof *p);
  pthread_once(&walk_once, walk_init);
}

void cas_weave_model_step(cas_weave_pose *p, int action) {
  raw_step(p, action);
  int i = p->cycle < CAS_WEAVE_NSTART ? p->cycle : CAS_WEAVE_NSTART - 1;
  p->x = p->bx + START[i][0] - walk_rest[i][0];
  p->y = p->by + START[i][1] - walk_rest[i][1];
  p->cycle++;
}

/* ---- collision: the footprint against the boxes ------------------------ */

/* Separating-axis test of two rectangles (centre, half extents, heading). */
static int rects_overlap(double ax, double ay, double ahx, double ahy, double ayaw,
                         double bx, double by, double bhx, double bhy, double byaw) {
  double axes[4][2] = {{cos(ayaw), sin(ayaw)}, {-sin(ayaw), cos(ayaw)}, {cos(byaw), sin(byaw)}, {-sin(byaw), cos(byaw)}};
  double dx = bx - ax, dy = by - ay;
  for (int i = 0; i < 4; i++) {
    double ux = axes[i][0], uy = axes[i][1];
    double ra = ahx * fabs(ux * axes[0][0] + uy * axes[0][1]) +
                ahy * fabs(ux * axes[1][0] + uy * axes[1][1]);
    double rb = bhx * fabs(ux * axes[2][0] + uy * axes[2][1]) +
                bhy * fabs(ux * axes[3][0] + uy * axes[3][1]);
    if (fabs(dx * ux + dy * uy) > ra + rb) return 0;
  }
  return 1;
}

/* The footprint at pose (x, y, psi), grown by `clear` on every side,
 * against every box. */
static int pose_hits(double x, double y, double psi, double clear,
                     const cas_barrier *b, int n) {
  const double fwd = CAS_WEAVE_FOOT_FWD + clear, back = CAS_WEAVE_FOOT_BACK + clear;
  const double half = CAS_WEAVE_FOOT_HALF + clear;
  double hx = 0.5 * (fwd + back), off = 0.5 * (fwd - back);
  double cx = x + off * cos(psi), cy = y + off * sin(psi);
  for (int i = 0; i < n; i++) {
    if (fabs(b[i].x - cx) > hx + half + b[i].hx + b[i].hy) continue;
    if (rects_overlap(cx, cy, hx, half, psi, b[i].x, b[i].y, b[i].hx, b[i].hy, b[i].yaw))
      return 1;
  }
  return 0;
}

/* A segment from pose a to pose b, sampled at quarters. */
static int segment_hits(const cas_weave_pose *a, const cas_weave_pose *b, double clear,
                        const cas_barrier *box, int n) {
  for (int q = 1; q <= 4; q++) {
    double t = 0.25 * q;
    if (pose_hits(a->x + t * (b->x - a->x), a->y + t * (b->y - a->y),
                  a->psi + t * (b->psi - a->psi), clear, box, n))
      return 1;
  }
  return 0;
}

int cas_weave_replay_model(const cas_barrier *b, int n, const int *acts, int n_acts,
                           double clear, double *x_end) {
  cas_weave_pose p, q;
  cas_weave_model_start(&p);
  for (int c = 0; c < n_acts; c++) {
    q = p;
    cas_weave_model_step(&q, acts[c]);
    if (segment_hits(&p, &q, clear, b, n)) {
      if (x_end) *x_end = p.x;
      return c;
    }
    p = q;
  }
  if (x_end) *x_end = p.x;
  return -1;
}

/* ---- the route search -------------------------------------------------- */

enum { BEAM = 1000 };

/* The gap of row i of a weave layout: the free interval of the corridor
 * at the row's x (the complement of its boxes). */
static void row_gap(const cas_barrier *b, int n, int i, double *lo, double *hi) {
  double x = CAS_WEAVE_X1 + CAS_WEAVE_SPACING * i, W = CAS_WEAVE_HALF_WIDTH;
  *lo = -W;
  *hi = W;
  for (int j = 0; j < n; j++) {
    if (fabs(b[j].x - x) > 1e-9 || b[j].hx > 0.5) continue;
    double y0 = b[j].y - b[j].hy, y1 = b[j].y + b[j].hy;
    if (y1 >= W - 1e-9) *hi = fmin(*hi, y0);
    else if (y0 <= -W + 1e-9) *lo = fmax(*lo, y1);
  }
}

/* How promising a pose is: how far it got, less how far it is sideways
 * from where it can pass the next row (it needs many segments to get
 * there: the beam must not throw such poses away for faster ones). */
static double score(const cas_weave_pose *p, const double (*gap)[2], double clear) {
  double half = CAS_WEAVE_FOOT_HALF + clear;
  for (int i = 0; i < CAS_WEAVE_ROWS; i++) {
    double x = CAS_WEAVE_X1 + CAS_WEAVE_SPACING * i;
    if (p->x > x + 0.1 + CAS_WEAVE_FOOT_BACK + clear) continue;
    double lo = gap[i][0] + half, hi = gap[i][1] - half;
    double off = p->y < lo ? lo - p->y : p->y > hi ? p->y - hi
                                                   : 0;
    return p->x - GUIDE * off;
  }
  return p->x;
}

typedef struct node {
  cas_weave_pose p;
  double score;
  int parent;   /* index into the previous depth's nodes, -1 at the root */
  int action;   /* the action of the segment that led here */
  uint64_t key; /* the cell it occupies: dedupe */
} node;

/* The cell a pose occupies, for dedupe: place, heading, the commands the
 * filter holds (after one segment they tell the actions apart: the
 * velocity lags, and so the place, hardly do yet) and the velocity. */
static uint64_t cell_key(const cas_weave_pose *p) {
  uint64_t k = (uint64_t)(lround(p->x / 0.05) + 512) & 1023;
  k = k << 8 | ((uint64_t)(lround(p->y / 0.05) + 128) & 255);
  k = k << 7 | ((uint64_t)(lround(p->psi / 0.05) + 64) & 127);
  for (int i = 0; i < 3; i++) k = k << 5 | ((uint64_t)(lround(p->cmd[i] / 0.1) + 16) & 31);
  k = k << 6 | ((uint64_t)(lround(p->v[X_STAGES - 1][0] / 0.04) + 32) & 63);
  k = k << 6 | ((uint64_t)(lround(p->v[Y_STAGES - 1][1] / 0.04) + 32) & 63);
  k = k << 6 | ((uint64_t)(lround(p->v[0][1] / 0.04) + 32) & 63);
  return k; /* 10 + 8 + 7 + 15 + 18 = 58 bits */
}

static int by_key_then_score(const void *a, const void *b) {
  const node *u = a, *v = b;
  if (u->key != v->key) return u->key < v->key ? -1 : 1;
  return (u->score < v->score) - (u->score > v->score);
}

static int by_score(const void *a, const void *b) {
  const node *u = a, *v = b;
  return (u->score < v->score) - (u->score > v->score);
}

int cas_weave_route(const cas_barrier *b, int n, double clear, int *acts, int max) {
  int depth = max < CAS_WEAVE_ROUTE_CYCLES ? max : CAS_WEAVE_ROUTE_CYCLES;
  /* the run-up alone does not reach the end line */
  if (depth <= CAS_WEAVE_RUNUP) return 0;
  /* every depth's beam, kept for the way back; candidates of one depth */
  node *keep = malloc(sizeof(node) * BEAM * (size_t)depth);
  node *cand = malloc(sizeof(node) * BEAM * CAS_N_ACTIONS);
  int *width = malloc(sizeof(int) * (size_t)depth);
  int found = 0;
  if (!keep || !cand || !width) goto done;
  double gap[CAS_WEAVE_ROWS][2];
  for (int i = 0; i < CAS_WEAVE_ROWS; i++) row_gap(b, n, i, &gap[i][0], &gap[i][1]);
  /* The route walks for its first CAS_WEAVE_RUNUP cycles (cycle 0 runs
   * walk whatever a planner wants): there the model is the measured walk
   * from the start itself, and the slow, swaying first steps are over
   * before the route turns or sidesteps. */
  cas_weave_pose p0, p1;
  cas_weave_model_start(&p0);
  for (int d = 0; d < CAS_WEAVE_RUNUP; d++) {
    p1 = p0;
    cas_weave_model_step(&p1, CAS_WALK);
    if (segment_hits(&p0, &p1, clear, b, n)) goto done;
    keep[(size_t)BEAM * d] = (node){p1, 0, d - 1 < 0 ? -1 : 0, CAS_WALK, 0};
    width[d] = 1;
    p0 = p1;
  }
  for (int d = CAS_WEAVE_RUNUP; d < depth; d++) {
    int nc = 0;
    const node *prev = keep + (size_t)BEAM * (d - 1);
    for (int i = 0; i < width[d - 1]; i++)
      for (int a = 0; a < CAS_N_ACTIONS; a++) {
        /* routes that keep their heading: the model's sideways error
         * grows fast in turns (the pelvis's course swings round later
         * than its heading), so a route that turns would not be a fair
         * proof; planners may turn all they like */
        if (cas_action_table[a][CAS_P_YAWRATE] != 0) continue;
        node *c = &cand[nc];
        c->p = prev[i].p;
        cas_weave_model_step(&c->p, a);
        if (segment_hits(&prev[i].p, &c->p, clear, b, n)) continue;
        c->parent = i;
        c->action = a;
        c->key = cell_key(&c->p);
        c->score = score(&c->p, (const double(*)[2])gap, clear);
        if (c->p.x >= CAS_WEAVE_END) {
          /* the way back */
          found = d + 1;
          acts[d] = a;
          for (int j = d - 1, at = i; j >= 0; j--) {
            const node *q = keep + (size_t)BEAM * j + at;
            acts[j] = q->action;
            at = q->parent;
          }
          goto done;
        }
        nc++;
      }
    if (nc == 0) goto done;
    /* one node per cell (the best), then the best BEAM */
    qsort(cand, (size_t)nc, sizeof *cand, by_key_then_score);
    int u = 0;
    for (int i = 0; i < nc; i++)
      if (u == 0 || cand[i].key != cand[u - 1].key) cand[u++] = cand[i];
    qsort(cand, (size_t)u, sizeof *cand, by_score);
    width[d] = u < BEAM ? u : BEAM;
    memcpy(keep + (size_t)BEAM * d, cand, sizeof(node) * (size_t)width[d]);
  }
done:
  free(keep);
  free(cand);
  free(width);
  return found;
}

/* ---- the layout -------------------------------------------------------- */

/* Side walls: boxes of 3 m along each side, from behind the start to past
 * the end line. */
static int side_walls(cas_barrier *out) {
  int k = 0;
  for (int side = -1; side <= 1; side += 2)
    for (double x = -2.0; x < CAS_WEAVE_END + 1.0; x += 3.0)
      out[k++] = (cas_barrier){.x = x + 1.5, .y = side * (CAS_WEAVE_HALF_WIDTH + 0.1), .hx = 1.5, .hy = 0.1, .hz = 0.5, .yaw = 0};
  return k;
}

/* One row at x with its gap [g - w/2, g + w/2]: a box each side of it
 * (none where the gap reaches the wall). */
static int row(cas_barrier *out, double x, double g, double w) {
  int k = 0;
  double lo = g - 0.5 * w, hi = g + 0.5 * w, W = CAS_WEAVE_HALF_WIDTH;
  if (W - hi > 0.02)
    out[k++] = (cas_barrier){.x = x, .y = 0.5 * (hi + W), .hx = 0.1, .hy = 0.5 * (W - hi), .hz = 0.5, .yaw = 0};
  if (lo + W > 0.02)
    out[k++] = (cas_barrier){.x = x, .y = 0.5 * (lo - W), .hx = 0.1, .hy = 0.5 * (lo + W), .hz = 0.5, .yaw = 0};
  return k;
}

int cas_weave_draw(uint64_t seed, int attempt, cas_barrier *out, int max) {
  if (max < CAS_WEAVE_BOXES) return 0;
  mcp_rng r;
  mcp_rng_seed(&r, mcp_rng_derive(seed, 0x7765617665ULL + (uint64_t)attempt));
  int k = side_walls(out);
  double side = mcp_rng_uniform(&r) < 0.5 ? 1.0 : -1.0;
  for (int i = 0; i < CAS_WEAVE_ROWS; i++) {
    double w = mcp_rng_range(&r, CAS_WEAVE_GAP_MIN, CAS_WEAVE_GAP_MAX);
    /* the gap's near edge at least CAS_WEAVE_OFFSET_MIN off the centre
     * line, its far edge inside the corridor */
    /* the first gap's near edge CAS_WEAVE_OFFSET_FIRST off the centre
     * line (walking straight on hits the row); the others' centres
     * CAS_WEAVE_CENTRE_MIN..MAX off it */
    double lo = i == 0 ? CAS_WEAVE_OFFSET_FIRST + 0.5 * w : CAS_WEAVE_CENTRE_MIN;
    double hi = i == 0 ? CAS_WEAVE_OFFSET_FIRST + 0.5 * w + 0.15 : CAS_WEAVE_CENTRE_MAX;
    double g = side * mcp_rng_range(&r, lo, hi);
    k += row(out + k, CAS_WEAVE_X1 + CAS_WEAVE_SPACING * i, g, w);
    side = -side;
  }
  return k;
}

int cas_weave_layout(uint64_t seed, cas_barrier *out, int max) {
  if (max < CAS_WEAVE_BOXES) return 0;
  int acts[CAS_WEAVE_ROUTE_CYCLES];
  for (int attempt = 0; attempt < CAS_WEAVE_ATTEMPTS; attempt++) {
    int n = cas_weave_draw(seed, attempt, out, max);
    /* hard: no action held from the start gets through */
    int held_through = 0;
    for (int a = 0; a < CAS_N_ACTIONS && !held_through; a++) {
      int hold[CAS_WEAVE_ROUTE_CYCLES];
      for (int c = 0; c < CAS_WEAVE_ROUTE_CYCLES; c++) hold[c] = c ? a : CAS_WALK;
      double x;
      held_through = cas_weave_replay_model(out, n, hold, CAS_WEAVE_ROUTE_CYCLES, 0, &x) < 0 &&
                     x >= CAS_WEAVE_END;
    }
    if (held_through) continue;
    if (cas_weave_route(out, n, CAS_WEAVE_CLEARANCE, acts, CAS_WEAVE_ROUTE_CYCLES) > 0)
      return n;
  }
  return 0;
}
