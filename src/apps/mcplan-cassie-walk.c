/* Development tool for Cassie's controller, built, not installed
 * (build/mcplan-cassie-walk): it reads the controller's private gains
 * (src/cassie/control.h), which are no public interface.
 *   build/mcplan-cassie-walk MODE [seconds] [model] [flat|course|field|weave]
 * MODE: an action name, or "random" (a random action every cycle): prints
 *   the pelvis every 1.5 s (every cycle with CAS_EVERY=1) and the real-time
 *   factor per CPU second. CAS_NOISE=sigma adds velocity noise each cycle,
 *   CAS_SEED=n seeds it, CAS_SEQ="a:n,a:n" repeats a sequence of actions.
 * "score": the tuning objective (every action held, random switching,
 *   pushes, SCORE_NOISE noisy runs); lower is better.
 * "course": a reactive weave through the barriers (CAS_TERRAIN_SEED=n).
 * "gains": the controller gains as JSON.
 * "primitives": each action's 0.3 s segment held and in the segments after
 *   a switch from every action (docs/figures/cassie-primitives.csv, the
 *   kinematic model of src/cassie/weave.c), and the robot's extent.
 * "field-held": on CAS_SEEDS (100) field layouts (terrain seeds 1..N),
 *   each action held for `seconds` (30): how many fail by the field's
 *   success rule (cas_trial_success: a fall, a box touched, or less than
 *   half the goal distance walked), with Wilson 95 % intervals, and how
 *   many fell; CSV rows to stdout after "csv:".
 * "weave-held": the same on CAS_SEEDS (100) weave layouts: how many touch
 *   a barrier, fall or succeed (docs/figures/weave-held.csv).
 * "weave": the generator's routes replayed in MuJoCo (CAS_SEEDS, CAS_SEED0,
 *   CAS_CLEAR, CAS_EVERY; see weave_check).
 * "model-error": a planning model's next-cycle prediction against the
 *   world's model (CAS_PLAN_MODEL, CAS_SEEDS, CAS_CYCLES; see model_error).
 * "reference", "primitives": see their functions.
 * "accuracy": every action held for `seconds` (60), the mean velocity and
 *   yaw rate over its last two thirds against the targets, then a random
 *   action every cycle on CAS_SEEDS (20) seeds: the acceptance check.
 * "physics": a `seconds` (10) walk sampled every 12 ms: mean speed over
 *   the last two thirds, mean step length and period from touch-downs,
 *   mean and spread of the pelvis height (compare CAS_DT settings).
 * CAS_DT=seconds [CAS_CTRL_EVERY=n] changes the rates (cas_world_set_rates).
 * G_<gain>=value overrides a gain (see cas_gains in src/cassie/control.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <stddef.h>

#include <mujoco/mujoco.h>

#include "cassie/control.h"
#include "cassie/course.h"
#include "cassie/state.h"
#include "mcplan/cassie.h"
#include "mcplan/opts.h"
#include "mcplan/rng.h"
#include "runtime/model_path.h"

/* Wilson score interval for k of n at 95 %. */
static void wilson(int k, int n, double *lo, double *hi) {
  const double z = 1.959963984540054;
  double p = (double)k / n, d = 1 + z * z / n;
  double c = (p + z * z / (2 * n)) / d;
  double h = z * sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / d;
  *lo = fmax(0, c - h);
  *hi = fmin(1, c + h);
}

/* The start of a held action's line: `what` in k of n trials, with its
 * interval ("held walk       failed  12/100 = ..."; the caller ends it). */
static void held_rate(int action, const char *what, int k, int n) {
  double lo, hi;
  wilson(k, n, &lo, &hi);
  printf("held %-10s %s %3d/%d = %5.1f %% (95 %% CI %.1f-%.1f)", cas_action_names[action], what,
         k, n, 100.0 * k / n, 100 * lo, 100 * hi);
}

/* Each action held from the start for `secs` (or until a terminal state)
 * on terrain seeds 1..CAS_SEEDS (100) of `terrain`, after the CSV
 * `header`: `row` sees each trial's end state and features. The number
 * of seeds, or MCP_ERR_CONFIG (a world could not be made, or no seeds). */
typedef void held_row(void *acc, const cas_world *fw, const mcp_domain *dm, int sd, int a,
                      const void *st, const mcp_features *f);
static int held_trials(const char *model, int terrain, double secs, const char *header,
                       held_row *row, void *acc) {
  int seeds = getenv("CAS_SEEDS") ? atoi(getenv("CAS_SEEDS")) : 100;
  if (seeds < 1) return MCP_ERR_CONFIG;
  printf("csv:%s\n", header);
  void *st = malloc(cas_state_size());
  for (int sd = 1; sd <= seeds; sd++) {
    static cas_world fw;
    char why[256];
    if (cas_world_init(&fw, model, terrain, (uint64_t)sd, why, sizeof why)) {
      fprintf(stderr, "seed %d: %s\n", sd, why);
      free(st);
      return MCP_ERR_CONFIG;
    }
    mcp_domain dm;
    cas_domain(&fw, &dm);
    for (int a = 0; a < CAS_N_ACTIONS; a++) {
      cas_state_start(&fw, st);
      mcp_features f = {0};
      for (double t = 0; t < secs - 1e-9 && !f.terminal; t += dm.cycle)
        dm.advance(dm.ctx, st, a, dm.cycle, &f);
      row(acc, &fw, &dm, sd, a, st, &f);
    }
    cas_world_free(&fw);
  }
  free(st);
  return seeds;
}

typedef struct field_acc {
  int fails[CAS_N_ACTIONS], fell[CAS_N_ACTIONS];
  double dist[CAS_N_ACTIONS];
} field_acc;

static void field_row(void *acc, const cas_world *fw, const mcp_domain *dm, int sd, int a,
                      const void *st, const mcp_features *f) {
  field_acc *c = acc;
  mcp_obs o;
  dm->observe(dm->ctx, st, &o);
  int failed = !cas_trial_success(fw, f);
  c->fails[a] += failed;
  c->fell[a] += f->terminal;
  c->dist[a] += o.x;
  printf("csv:%d,%s,%d,%d,%.3f,%.3f\n", sd, dm->action_names[a], failed, f->terminal,
         f->time, o.x);
}

static int field_held(const char *model, double secs) {
  field_acc c;
  memset(&c, 0, sizeof c);
  int seeds = held_trials(model, CAS_TERRAIN_FIELD, secs, "terrain_seed,action,failed,fell,time,x",
                          field_row, &c);
  if (seeds < 0) return 1;
  for (int a = 0; a < CAS_N_ACTIONS; a++) {
    held_rate(a, "failed", c.fails[a], seeds);
    printf(", fell or touched %3d, mean x %.2f m\n", c.fell[a], c.dist[a] / seeds);
  }
  return 0;
}

/* The robot's extent around the pelvis in its heading frame: every geom
 * that can touch a box (capsule ends and box corners exactly, anything
 * else by its bounding sphere). ext: max forward, max back, max left, max
 * right (all as positive distances). */
static void extent(const cas_world *w, const mjData *d, double yaw, double ext[4]) {
  const mjModel *m = w->m;
  double c = cos(yaw), sn = sin(yaw);
  const double *p0 = d->xpos + 3 * w->pelvis_body;
  for (int k = 0; k < w->n_robot_geom; k++) {
    int g = w->robot_geom[k];
    const double *x = d->geom_xpos + 3 * g, *R = d->geom_xmat + 9 * g;
    const double *sz = m->geom_size + 3 * g;
    double pts[8][3], r = 0;
    int np = 0;
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      for (int e = -1; e <= 1; e += 2, np++)
        for (int i = 0; i < 3; i++) pts[np][i] = x[i] + e * sz[1] * R[3 * i + 2];
      r = sz[0];
    } else if (m->geom_type[g] == mjGEOM_BOX) {
      for (int cx = -1; cx <= 1; cx += 2)
        for (int cy = -1; cy <= 1; cy += 2)
          for (int cz = -1; cz <= 1; cz += 2, np++)
            for (int i = 0; i < 3; i++)
              pts[np][i] = x[i] + cx * sz[0] * R[3 * i] + cy * sz[1] * R[3 * i + 1] +
                           cz * sz[2] * R[3 * i + 2];
    } else {
      for (int i = 0; i < 3; i++) pts[0][i] = x[i];
      np = 1;
      r = m->geom_rbound[g];
    }
    for (int j = 0; j < np; j++) {
      double dx = pts[j][0] - p0[0], dy = pts[j][1] - p0[1];
      double u = c * dx + sn * dy, v = -sn * dx + c * dy;
      ext[0] = fmax(ext[0], u + r);
      ext[1] = fmax(ext[1], -u + r);
      ext[2] = fmax(ext[2], v + r);
      ext[3] = fmax(ext[3], -v + r);
    }
  }
}

static double wrap(double a) {
  return a - 6.283185307179586 * floor((a + 3.141592653589793) / 6.283185307179586);
}

/* One 0.3 s segment from `s`: its displacement in the heading frame of
 * its start (forward, left, heading change), and the robot's extent. The
 * heading is the controller's (its integrated yaw target): the pelvis yaw
 * itself swings by about 0.1 rad with every step. */
static int segment(cas_world *w, mcp_domain *dom, void *s, int a, double out[3],
                   double ext[4]) {
  mcp_obs o0, o1;
  mcp_features f = {0};
  dom->observe(dom->ctx, s, &o0);
  double h0 = ((cas_state *)s)->cs.yaw_des;
  /* sample the extent every 12 ms through the segment */
  for (int k = 0; k < 25 && !f.terminal; k++) {
    dom->advance(dom->ctx, s, a, dom->cycle / 25, &f);
    mcp_obs o;
    dom->observe(dom->ctx, s, &o); /* poses the state in ctx0's data */
    if (ext) extent(w, w->ctx0.d, ((cas_state *)s)->cs.yaw_des, ext);
  }
  dom->observe(dom->ctx, s, &o1);
  double h1 = ((cas_state *)s)->cs.yaw_des;
  double dx = o1.x - o0.x, dy = o1.y - o0.y, c = cos(h0), sn = sin(h0);
  out[0] = c * dx + sn * dy;
  out[1] = -sn * dx + c * dy;
  out[2] = wrap(h1 - h0);
  return f.terminal;
}

/* "primitives": what each action does on the real model, per 0.3 s
 * segment in the heading frame at the segment's start: held (the steady
 * segment, mean over cycles 25..44 of a hold from the start: the start's
 * own transient, a sideways sway of ~0.35 m, has died out by 7.5 s), and
 * after a switch (from action a held 25..25+P-1 cycles, so the switch meets the
 * gait at P phases, to b: the K segments after the switch, mean and the
 * largest deviation from it over the phases). CSV rows after "csv:":
 * from,to,segment (-1 = held),dx,dy,dyaw,dev_dx,dev_dy,dev_dyaw,fell;
 * rows from "start" are the pelvis x, y and heading (world frame) at the
 * end of each cycle of walking from the standing start.
 * Then the robot's extent around the pelvis (heading frame) over all of it. */
static int primitives(cas_world *w, mcp_domain *dom, void *s) {
  enum { K = 8,
         P = 6,
         HOLD = 25 };
  double ext[4] = {0};
  int nact = dom->n_actions, bad = 0;
  printf("csv:from,to,segment,dx,dy,dyaw,dev_dx,dev_dy,dev_dyaw,fell\n");
  for (int a = 0; a < nact; a++) {
    double sum[3] = {0}, seg[20][3];
    int fell = 0;
    cas_state_start(w, s);
    for (int c = 0; c < HOLD + 20; c++) {
      double d3[3];
      fell |= segment(w, dom, s, a, d3, ext);
      if (c >= HOLD)
        for (int i = 0; i < 3; i++) sum[i] += (seg[c - HOLD][i] = d3[i]) / 20;
    }
    double dev[3] = {0};
    for (int c = 0; c < 20; c++)
      for (int i = 0; i < 3; i++) dev[i] = fmax(dev[i], fabs(seg[c][i] - sum[i]));
    printf("csv:%s,%s,-1,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n", dom->action_names[a],
           dom->action_names[a], sum[0], sum[1], sum[2], dev[0], dev[1], dev[2], fell);
    bad |= fell;
  }
  for (int a = 0; a < nact; a++)
    for (int b = 0; b < nact; b++) {
      double v[P][K][3];
      int fell = 0;
      for (int p = 0; p < P; p++) {
        cas_state_start(w, s);
        double d3[3];
        for (int c = 0; c < HOLD + p; c++) fell |= segment(w, dom, s, a, d3, ext);
        for (int k = 0; k < K; k++) fell |= segment(w, dom, s, b, v[p][k], ext);
      }
      for (int k = 0; k < K; k++) {
        double mean[3] = {0}, dev[3] = {0};
        for (int p = 0; p < P; p++)
          for (int i = 0; i < 3; i++) mean[i] += v[p][k][i] / P;
        for (int p = 0; p < P; p++)
          for (int i = 0; i < 3; i++) dev[i] = fmax(dev[i], fabs(v[p][k][i] - mean[i]));
        printf("csv:%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n", dom->action_names[a],
               dom->action_names[b], k, mean[0], mean[1], mean[2], dev[0], dev[1], dev[2], fell);
      }
      bad |= fell;
    }
  /* the start: walk held from standing, the pelvis (world frame) and the
   * heading at the end of each cycle: the start's own transient */
  cas_state_start(w, s);
  for (int c = 0; c < 40; c++) {
    double d3[3];
    bad |= segment(w, dom, s, CAS_WALK, d3, ext);
    const cas_state *cs = s;
    printf("csv:start,walk,%d,%.4f,%.4f,%.4f,0,0,0,0\n", c, cs->qpos[0], cs->qpos[1],
           cs->cs.yaw_des);
  }
  printf("extent forward %.3f back %.3f left %.3f right %.3f m (heading frame, from the pelvis)\n",
         ext[0], ext[1], ext[2], ext[3]);
  return bad;
}

/* "reference": how far the robot strays from a command-integral model
 * (the controller's filtered commands integrated: its heading target
 * exactly, and the place its velocity integrator would pull the pelvis
 * to; a first candidate for src/cassie/weave.c's model, off by up to
 * 1.5 m in 30 s, so not used), on CAS_SEEDS (50) random action sequences of `seconds`
 * (30), each action held 1-5 cycles. Prints the largest distance after
 * each time mark, forward and sideways in the heading frame. */
static int reference(cas_world *w, mcp_domain *dom, void *s, double secs) {
  int seeds = getenv("CAS_SEEDS") ? atoi(getenv("CAS_SEEDS")) : 50;
  int cycles = (int)(secs / dom->cycle + 0.5);
  enum { NB = 6 };
  static const double marks[NB] = {0, 1.5, 3, 4.5, 6, 9};
  double worst_u[NB] = {0}, worst_v[NB] = {0};
  int fell = 0;
  const double tau = ((cas_ctrl_cfg *)w->ctrl_cfg)->g.cmd_tau, dt = w->ctrl_dt;
  for (int sd = 1; sd <= seeds; sd++) {
    mcp_rng r;
    mcp_rng_seed(&r, (uint64_t)sd);
    cas_state_start(w, s);
    cas_state *cs = s;
    double cmd[3] = {cs->cs.cmd[0], cs->cs.cmd[1], cs->cs.cmd[2]};
    double x = cs->qpos[0], y = cs->qpos[1], psi = cs->cs.yaw_des;
    mcp_features f = {0};
    int a = CAS_WALK, left = 1;
    for (int c = 0; c < cycles && !f.terminal; c++) {
      if (--left <= 0 && c > 0) {
        a = (int)mcp_rng_below(&r, (uint32_t)dom->n_actions);
        left = 1 + (int)mcp_rng_below(&r, 5);
      }
      dom->advance(dom->ctx, s, a, dom->cycle, &f);
      long n = lround(dom->cycle / dt);
      for (long k = 0; k < n; k++) {
        double al = dt / (tau + dt);
        for (int i = 0; i < 3; i++) cmd[i] += al * (cas_action_table[a][i] - cmd[i]);
        psi += cmd[2] * dt;
        x += (cos(psi) * cmd[0] - sin(psi) * cmd[1]) * dt;
        y += (sin(psi) * cmd[0] + cos(psi) * cmd[1]) * dt;
      }
      double ex = cs->qpos[0] - x, ey = cs->qpos[1] - y;
      double u = cos(psi) * ex + sin(psi) * ey, v = -sin(psi) * ex + cos(psi) * ey;
      double t = (c + 1) * dom->cycle;
      for (int b = 0; b < NB; b++)
        if (t >= marks[b]) {
          worst_u[b] = fmax(worst_u[b], fabs(u));
          worst_v[b] = fmax(worst_v[b], fabs(v));
        }
      if (getenv("CAS_EVERY") && sd == 1)
        printf("t %.1f a %d ref %.3f %.3f %.3f real %.3f %.3f %.3f  u %+.3f v %+.3f\n", t, a,
               x, y, psi, cs->qpos[0], cs->qpos[1], cs->cs.yaw_des, u, v);
    }
    fell += f.terminal;
  }
  for (int b = 0; b < NB; b++)
    printf("after %4.1f s: largest |forward| %.3f m, |sideways| %.3f m\n", marks[b],
           worst_u[b], worst_v[b]);
  printf("fell %d/%d\n", fell, seeds);
  return fell > 0;
}

/* "weave": on CAS_SEEDS (20) weave layouts from CAS_SEED0 (1): the
 * route the generator found (src/cassie/weave.c), replayed in MuJoCo for
 * `seconds` (30; walk after the route ends): whether it clears every box,
 * stays upright and passes the end line, and how far the pelvis strayed
 * from the model's prediction (largest distance over the route). CSV rows
 * after "csv:". */
static int weave_check(const char *model, double secs) {
  int seeds = getenv("CAS_SEEDS") ? atoi(getenv("CAS_SEEDS")) : 20;
  int seed0 = getenv("CAS_SEED0") ? atoi(getenv("CAS_SEED0")) : 1;
  double clear = getenv("CAS_CLEAR") ? atof(getenv("CAS_CLEAR")) : CAS_WEAVE_CLEARANCE;
  int ok = 0, cleared = 0;
  double worst = 0;
  printf("csv:terrain_seed,route_cycles,cleared,fell,touched,success,x,max_dev,time_ms\n");
  for (int sd = seed0; sd < seed0 + seeds; sd++) {
    static cas_world fw;
    char why[256];
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (cas_world_init(&fw, model, CAS_TERRAIN_WEAVE, (uint64_t)sd, why, sizeof why)) {
      fprintf(stderr, "seed %d: %s\n", sd, why);
      return 1;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ms = 1e3 * (double)(t1.tv_sec - t0.tv_sec) + 1e-6 * (double)(t1.tv_nsec - t0.tv_nsec);
    int acts[CAS_WEAVE_ROUTE_CYCLES];
    int len = cas_weave_route(fw.barrier, fw.n_barriers, clear, acts, CAS_WEAVE_ROUTE_CYCLES);
    mcp_domain dm;
    cas_domain(&fw, &dm);
    void *st = malloc(cas_state_size());
    cas_state_start(&fw, st);
    cas_weave_pose p;
    cas_weave_model_start(&p);
    mcp_features f = {0};
    double dev = 0;
    int cycles = (int)(secs / dm.cycle + 0.5), touched = 0, c;
    for (c = 0; c < cycles && !f.terminal; c++) {
      int a = c < len ? acts[c] : CAS_WALK;
      dm.advance(dm.ctx, st, a, dm.cycle, &f);
      const cas_state *cs = st;
      if (c < len) {
        cas_weave_model_step(&p, a);
        dev = fmax(dev, hypot(cs->qpos[0] - p.x, cs->qpos[1] - p.y));
      }
      if (f.terminal) touched = cas_touching_barrier(dm.ctx, st);
      if (getenv("CAS_EVERY") && c < len)
        printf("c %d a %d model %.3f %.3f %.3f real %.3f %.3f %.3f\n", c, a, p.x, p.y, p.psi,
               cs->qpos[0], cs->qpos[1], cs->cs.yaw_des);
    }
    const cas_state *cs = st;
    int success = cas_trial_success(&fw, &f);
    int clr = len > 0 && !f.terminal;
    ok += success;
    cleared += clr;
    worst = fmax(worst, dev);
    printf("csv:%d,%d,%d,%d,%d,%d,%.3f,%.3f,%.1f\n", sd, len, clr, f.terminal && !touched,
           touched, success, cs->qpos[0], dev, ms);
    free(st);
    cas_world_free(&fw);
  }
  printf(
      "weave: routes replayed in MuJoCo cleared %d/%d, succeeded %d/%d, largest model "
      "error %.3f m (clearance %.2f m)\n",
      cleared, seeds, ok, seeds, worst, clear);
  return 0;
}

/* "weave-held": on CAS_SEEDS (100) weave layouts (terrain seeds 1..N),
 * each action held from the start for `seconds` (30): whether it touched
 * a barrier, fell, or succeeded by the weave's rule (cas_trial_success:
 * upright, no box touched, past the end line), with Wilson 95 %
 * intervals; CSV rows to stdout after "csv:". */
typedef struct weave_acc {
  int hit[CAS_N_ACTIONS], fell[CAS_N_ACTIONS], ok[CAS_N_ACTIONS];
  double tsum[CAS_N_ACTIONS];
} weave_acc;

static void weave_row(void *acc, const cas_world *fw, const mcp_domain *dm, int sd, int a,
                      const void *st, const mcp_features *f) {
  weave_acc *c = acc;
  const cas_state *cs = st;
  int touched = f->terminal == MCP_TERMINAL_CONTACT, fl = f->terminal == MCP_TERMINAL_FALL;
  int success = cas_trial_success(fw, f);
  c->hit[a] += touched;
  c->fell[a] += fl;
  c->ok[a] += success;
  c->tsum[a] += f->time;
  printf("csv:%d,%s,%d,%d,%d,%.1f,%.3f,%.3f\n", sd, dm->action_names[a], touched, fl,
         success, f->time, cs->qpos[0], cs->qpos[1]);
}

static int weave_held(const char *model, double secs) {
  weave_acc c;
  memset(&c, 0, sizeof c);
  int seeds = held_trials(model, CAS_TERRAIN_WEAVE, secs,
                          "terrain_seed,action,touched,fell,success,time,x,y", weave_row, &c);
  if (seeds < 0) return 1;
  for (int a = 0; a < CAS_N_ACTIONS; a++) {
    held_rate(a, "touched a barrier", c.hit[a], seeds);
    printf(", fell %d, succeeded %d, mean time %.1f s\n", c.fell[a], c.ok[a], c.tsum[a] / seeds);
  }
  return 0;
}

/* "model-error": how well a planning model (CAS_PLAN_MODEL, default
 * models/cassie-plan.xml) predicts the world's model (`model`): from
 * CAS_SEEDS (300) states sampled along random walking on the world's model
 * (a random action every cycle, one state every cycle, restarting at the
 * start after a fall), the next 0.3 s cycle under a random action, on
 * both (CAS_CYCLES=k: the next k cycles, a random action each, the same
 * on both; stopped at a fall); the state is copied as it is (the planning
 * model's couplings pull its passive joints onto their curves within a
 * few steps). Prints the
 * pelvis position, heading and velocity errors (mean, 95th percentile,
 * max) and how many predicted a fall the world did not (or back). */
static int cmp_dbl(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int model_error(const char *model) {
  const char *plan = getenv("CAS_PLAN_MODEL") ? getenv("CAS_PLAN_MODEL") : "models/cassie-plan.xml";
  int n = getenv("CAS_SEEDS") ? atoi(getenv("CAS_SEEDS")) : 300;
  int cycles = getenv("CAS_CYCLES") ? atoi(getenv("CAS_CYCLES")) : 1;
  if (n < 1 || n > 100000 || cycles < 1 || cycles > 100) return 1;
  static cas_world wf, wp;
  char why[256];
  if (cas_world_init(&wf, model, CAS_TERRAIN_FLAT, 1, why, sizeof why) ||
      cas_world_init(&wp, plan, CAS_TERRAIN_FLAT, 1, why, sizeof why)) {
    fprintf(stderr, "%s\n", why);
    return 1;
  }
  mcp_domain df, dp;
  cas_domain(&wf, &df);
  cas_domain(&wp, &dp);
  cas_state *walker = malloc(sizeof *walker), *a = malloc(sizeof *a), *b = malloc(sizeof *b);
  double *err[6];
  for (int i = 0; i < 6; i++) err[i] = malloc(sizeof(double) * (size_t)n);
  static const char *const what[6] = {"position (m)", "sideways (m)", "height (m)",
                                      "pelvis yaw (rad)", "speed (m/s)", "pelvis tilt (rad)"};
  mcp_rng r;
  mcp_rng_seed(&r, 11);
  cas_state_start(&wf, walker);
  int fall_only_plan = 0, fall_only_world = 0, k = 0;
  double ahead = 0; /* signed: the planning model ahead of the world, along its heading */
  while (k < n) {
    mcp_features fw = {0};
    df.advance(df.ctx, walker, (int)mcp_rng_below(&r, CAS_N_ACTIONS), df.cycle, &fw);
    if (fw.terminal) {
      cas_state_start(&wf, walker);
      continue;
    }
    if (walker->time < 1.5) continue; /* past the first steps */
    *a = *walker;
    *b = *walker;
    mcp_features fa = {0}, fb = {0};
    for (int c = 0; c < cycles && !fa.terminal && !fb.terminal; c++) {
      int act = (int)mcp_rng_below(&r, CAS_N_ACTIONS);
      df.advance(df.ctx, a, act, df.cycle, &fa);
      dp.advance(dp.ctx, b, act, dp.cycle, &fb);
    }
    fall_only_world += fa.terminal && !fb.terminal;
    fall_only_plan += fb.terminal && !fa.terminal;
    mcp_obs oa, ob;
    df.observe(df.ctx, a, &oa);
    dp.observe(dp.ctx, b, &ob);
    double c = cos(oa.yaw), s = sin(oa.yaw);
    double ex = ob.x - oa.x, ey = ob.y - oa.y;
    err[0][k] = hypot(ex, ey);
    err[1][k] = fabs(-s * ex + c * ey);
    ahead += c * ex + s * ey;
    err[2][k] = fabs(ob.z - oa.z);
    err[3][k] = fabs(wrap(ob.yaw - oa.yaw));
    err[4][k] = hypot(ob.vx - oa.vx, ob.vy - oa.vy);
    err[5][k] = hypot(ob.roll - oa.roll, ob.pitch - oa.pitch);
    k++;
  }
  if (cycles == 1)
    printf("model-error: %s predicting %s, %d states, the next 0.3 s cycle\n", plan, model, n);
  else
    printf("model-error: %s predicting %s, %d states, the next %d cycles (%.1f s)\n", plan, model,
           n, cycles, 0.3 * cycles);
  for (int i = 0; i < 6; i++) {
    double sum = 0;
    for (int j = 0; j < n; j++) sum += err[i][j];
    qsort(err[i], (size_t)n, sizeof(double), cmp_dbl);
    printf("  %-18s mean %.4f p95 %.4f max %.4f\n", what[i], sum / n, err[i][(int)(0.95 * (n - 1))],
           err[i][n - 1]);
    free(err[i]);
  }
  if (cycles > 1) printf("  ahead, signed (m)  mean %.4f\n", ahead / n);
  printf("  falls: the world only %d, the planning model only %d\n", fall_only_world, fall_only_plan);
  free(walker);
  free(a);
  free(b);
  cas_world_free(&wf);
  cas_world_free(&wp);
  return 0;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-cassie-walk");
  const char *act = argc > 1 ? argv[1] : "walk";
  int held = !strcmp(act, "field-held") || !strcmp(act, "weave-held");
  double secs = held ? 30 : 10;
  if (argc > 5 || (argc > 1 && argv[1][0] == '-')) {
    fprintf(stderr, "usage: mcplan-cassie-walk MODE [seconds] [model] [flat|course|field|weave]\n");
    return 2;
  }
  if (argc > 2 && mcp_opts_double(argv[2], 0, 1e6, &secs)) {
    fprintf(stderr, "mcplan-cassie-walk: seconds '%s': expected a number 0..1e6\n", argv[2]);
    return 2;
  }
  int terrain = argc > 4 ? cas_terrain_parse(argv[4]) : CAS_TERRAIN_FLAT;
  if (terrain < 0) {
    fprintf(stderr, "mcplan-cassie-walk: terrain '%s': expected flat, course, field or weave\n", argv[4]);
    return 2;
  }
  static cas_world w;
  char why[256];
  char model[1024];
  if (mcp_model_path(argc > 3 ? argv[3] : NULL, "cassie.xml", model, sizeof model,
                     why, sizeof why)) {
    fprintf(stderr, "mcplan-cassie-walk: %s\n", why);
    return 2;
  }
  if (held) return !strcmp(act, "weave-held") ? weave_held(model, secs) : field_held(model, secs);
  if (!strcmp(act, "weave")) return weave_check(model, argc > 2 ? secs : 30);
  if (!strcmp(act, "model-error")) return model_error(model);
  uint64_t tseed = getenv("CAS_TERRAIN_SEED") ? strtoull(getenv("CAS_TERRAIN_SEED"), NULL, 10) : 1;
  if (cas_world_init(&w, model, terrain, tseed, why, sizeof why)) {
    fprintf(stderr, "%s\n", why);
    return 1;
  }
  if (getenv("CAS_DT") &&
      cas_world_set_rates(&w, atof(getenv("CAS_DT")),
                          getenv("CAS_CTRL_EVERY") ? atoi(getenv("CAS_CTRL_EVERY")) : 1)) {
    fprintf(stderr, "bad CAS_DT / CAS_CTRL_EVERY\n");
    return 1;
  }
  /* gain overrides from the environment: G_<field>=value */
  static const struct {
    const char *n;
    size_t off;
  } gf[] = {
#define F(x) {#x, offsetof(cas_gains, x)}
      F(height), F(kp_z), F(kd_z), F(kp_roll), F(kd_roll), F(kp_pitch),
      F(kd_pitch), F(kp_yaw), F(kd_yaw), F(kp_swing), F(kd_swing),
      F(kp_swing_yaw), F(kd_swing_yaw), F(kp_foot), F(kd_foot),
      F(width), F(clearance), F(blend), F(ki_place_x), F(ki_place_y), F(hlip), F(lat_drift), F(max_step), F(min_width), F(max_width), F(early), F(late),
      F(cmd_tau), F(pitch_ref)};
#undef F
  cas_gains *g = &((cas_ctrl_cfg *)w.ctrl_cfg)->g;
  for (size_t i = 0; i < sizeof gf / sizeof gf[0]; i++) {
    char env[64];
    snprintf(env, sizeof env, "G_%s", gf[i].n);
    const char *v = getenv(env);
    if (v) *(double *)((char *)g + gf[i].off) = atof(v);
  }
  if (!strcmp(act, "gains")) {
    printf("{");
    for (size_t i = 0; i < sizeof gf / sizeof gf[0]; i++)
      printf("%s\"%s\": %.10g", i ? ", " : "", gf[i].n,
             *(double *)((char *)g + gf[i].off));
    printf("}\n");
    cas_world_free(&w);
    return 0;
  }
  mcp_domain dom;
  cas_domain(&w, &dom);
  void *s = malloc(dom.state_size);
  if (!strcmp(act, "reference")) {
    int bad = reference(&w, &dom, s, argc > 2 ? secs : 30);
    free(s);
    cas_world_free(&w);
    return bad;
  }
  if (!strcmp(act, "primitives")) {
    int bad = primitives(&w, &dom, s);
    free(s);
    cas_world_free(&w);
    return bad;
  }
  if (!strcmp(act, "score")) {
    /* every action held, then random switching with two seeds:
     * score = sum of (1 - survived fraction) * 10 + relative speed error */
    double score = 0;
    static const double pushes[4][2] = {{0, 70}, {0, -70}, {70, 0}, {-70, 0}};
    /* 0..6 actions held, 7..8 random switching, 9..10 sideways pushes,
     * then SCORE_NOISE runs with velocity noise (walk and random alternately) */
    int n_noise = getenv("SCORE_NOISE") ? atoi(getenv("SCORE_NOISE")) : 3;
    for (int k = 0; k < dom.n_actions + 4 + n_noise; k++) {
      int rnd = k == 7 || k == 8 || (k >= 11 && k % 2 == 0);
      int push = k == 9 || k == 10 ? k - 9 : -1;
      double sigma = k >= 11 ? 0.1 : 0;
      mcp_rng r;
      mcp_rng_seed(&r, (uint64_t)k);
      cas_state_start(&w, s);
      mcp_features f = {0}, f2 = {0};
      int cycles = (int)(secs / dom.cycle + 0.5);
      for (int c = 0; c < cycles && !f.terminal; c++) {
        int ak = rnd                      ? (int)mcp_rng_below(&r, (uint32_t)dom.n_actions)
                 : push >= 0 || sigma > 0 ? 0
                                          : k;
        if (push >= 0 && c == 20) {
          double fp[3] = {pushes[push][0], pushes[push][1], 0};
          cas_state_push(s, fp, 0.2);
        }
        if (sigma > 0) {
          double dv[2] = {sigma * mcp_rng_normal(&r), sigma * mcp_rng_normal(&r)};
          dom.perturb(dom.ctx, s, dv);
        }
        dom.advance(dom.ctx, s, ak, dom.cycle, &f);
        if (c == cycles / 3) f2 = f;
      }
      double alive = f.time / (cycles * dom.cycle);
      double sc = 10 * (1 - alive) + 100 * f.tilt2 / (f.time > 0 ? f.time : 1);
      double vmean = 0, vt = 0;
      if (!rnd && push < 0 && sigma == 0 && !f.terminal) {
        double params[4];
        dom.action_params(dom.ctx, k, params, 4);
        vt = params[0];
        vmean = (f.progress - f2.progress) / (f.time - f2.time);
        if (params[2] == 0) sc += fabs(vmean - vt) / vt;
      }
      printf("%s alive %.2f v %.2f/%.2f; ", sigma > 0 ? "noise" : rnd     ? "rnd"
                                                              : push >= 0 ? "push"
                                                                          : dom.action_names[k],
             alive, vmean, vt);
      score += sc;
    }
    printf("\nSCORE %.3f\n", score);
    free(s);
    cas_world_free(&w);
    return 0;
  }
  if (!strcmp(act, "accuracy")) {
    if (argc <= 2) secs = 60;
    int cycles = (int)(secs / dom.cycle + 0.5), third = cycles / 3;
    double worst = 0;
    for (int k = 0; k < dom.n_actions; k++) {
      double params[4];
      dom.action_params(dom.ctx, k, params, 4);
      cas_state_start(&w, s);
      mcp_features f = {0};
      mcp_obs o, o3 = {0};
      double yaw = 0, yaw_prev = 0, yaw3 = 0;
      for (int c = 0; c < cycles && !f.terminal; c++) {
        dom.advance(dom.ctx, s, k, dom.cycle, &f);
        dom.observe(dom.ctx, s, &o);
        double dy = o.yaw - yaw_prev;
        dy -= 6.283185307179586 * floor((dy + 3.141592653589793) / 6.283185307179586);
        yaw += dy;
        yaw_prev = o.yaw;
        if (c + 1 == third) {
          o3 = o;
          yaw3 = yaw;
        }
      }
      double span = o.t - o3.t;
      double vx = (o.x - o3.x) / span, vy = (o.y - o3.y) / span;
      double wz = (yaw - yaw3) / span;
      /* the error that matters: speed for straight walking, the sideways
       * speed for sidesteps, the yaw rate for turns */
      double err = params[2] != 0   ? (wz - params[2]) / params[2]
                   : params[1] != 0 ? (vy - params[1]) / params[1]
                                    : (vx - params[0]) / params[0];
      double errx = params[2] == 0 ? (vx - params[0]) / params[0] : 0;
      if (f.terminal) err = 1;
      if (fabs(err) > worst) worst = fabs(err);
      printf("%-10s fell %d vx %.4f/%.2f vy %+.4f/%+.2f yaw %+.4f/%+.2f err %+.2f %% (vx %+.2f %%)\n",
             dom.action_names[k], f.terminal, vx, params[0], vy, params[1], wz, params[2],
             100 * err, 100 * errx);
    }
    int seeds = getenv("CAS_SEEDS") ? atoi(getenv("CAS_SEEDS")) : 20, fell = 0;
    for (int sd = 1; sd <= seeds; sd++) {
      mcp_rng r;
      mcp_rng_seed(&r, (uint64_t)sd);
      cas_state_start(&w, s);
      mcp_features f = {0};
      for (int c = 0; c < cycles && !f.terminal; c++)
        dom.advance(dom.ctx, s, (int)mcp_rng_below(&r, (uint32_t)dom.n_actions), dom.cycle, &f);
      if (f.terminal) {
        fell++;
        printf("random seed %d fell at %.2f s\n", sd, f.time);
      }
    }
    printf("ACCURACY worst %.2f %% random %d/%d upright\n", 100 * worst, seeds - fell, seeds);
    free(s);
    cas_world_free(&w);
    return 0;
  }
  if (!strcmp(act, "physics")) {
    /* 12 ms is a whole number of steps at 0.5, 1, 2, 3 and 4 ms */
    const double h = 0.012;
    int n = (int)(secs / h + 0.5), skip = n / 3;
    cas_state_start(&w, s);
    mcp_features f = {0};
    mcp_obs o, o3 = {0};
    int was[2] = {1, 1}, steps = 0, last_l = -1;
    double last_x = 0, last_t = 0, len = 0, per = 0, zs = 0, zz = 0;
    int nz = 0;
    for (int k = 0; k < n && !f.terminal; k++) {
      dom.advance(dom.ctx, s, CAS_WALK, h, &f);
      dom.observe(dom.ctx, s, &o);
      if (k + 1 == skip) o3 = o;
      if (k < skip) {
        was[0] = o.contact[0];
        was[1] = o.contact[1];
        continue;
      }
      zs += o.z;
      zz += o.z * o.z;
      nz++;
      for (int l = 0; l < 2; l++) {
        /* a touch-down counts when feet alternate (no bounce) */
        if (o.contact[l] && !was[l] && l != last_l) {
          last_l = l;
          if (last_t > 0) {
            len += o.foot[l][0] - last_x;
            per += o.t - last_t;
            steps++;
          }
          last_x = o.foot[l][0];
          last_t = o.t;
        }
        was[l] = o.contact[l];
      }
    }
    double zm = zs / nz;
    printf("PHYSICS dt %.4f ctrl_every %d fell %d vx %.4f step %.4f m period %.4f s (%d steps) z %.4f sd %.4f\n",
           w.m->opt.timestep, w.ctrl_every, f.terminal, (o.x - o3.x) / (o.t - o3.t),
           steps ? len / steps : 0, steps ? per / steps : 0, steps, zm, sqrt(fmax(0, zz / nz - zm * zm)));
    free(s);
    cas_world_free(&w);
    return 0;
  }
  if (!strcmp(act, "course")) {
    /* a reactive weave: aim for the open side of the next wall */
    cas_state_start(&w, s);
    mcp_features f = {0};
    int cycles = (int)(secs / dom.cycle + 0.5);
    for (int c = 0; c < cycles && !f.terminal; c++) {
      mcp_obs o;
      dom.observe(dom.ctx, s, &o);
      int next = 0;
      while (next < w.n_barriers && w.barrier[next].x + 0.3 < o.x) next++;
      int ak = 0;
      if (next < w.n_barriers) {
        const cas_barrier *b = &w.barrier[next];
        double edge = b->y > 0 ? b->y - b->hy : b->y + b->hy;
        double goal = b->y > 0 ? edge - 0.45 : edge + 0.45;
        double yaw_fix = -o.yaw;
        if (yaw_fix > 0.15) ak = 5;
        else if (yaw_fix < -0.15) ak = 6;
        else if (o.y < goal - 0.08) ak = 3;
        else if (o.y > goal + 0.08) ak = 4;
      }
      dom.advance(dom.ctx, s, ak, dom.cycle, &f);
      if (getenv("CAS_EVERY") || c % 10 == 0 || f.terminal)
        printf("t %6.2f next %d a %d x %6.2f y %6.2f yaw %6.3f\n", o.t, next, ak, o.x, o.y, o.yaw);
    }
    printf("barriers:");
    for (int i = 0; i < 3; i++) printf(" (%.2f %.2f hy %.2f)", w.barrier[i].x, w.barrier[i].y, w.barrier[i].hy);
    printf("\n");
    printf("course: sim %.2f s terminal %d x %.2f\n", f.time, f.terminal, f.progress);
    free(s);
    cas_world_free(&w);
    return 0;
  }
  int a = -1;
  for (int i = 0; i < dom.n_actions; i++)
    if (!strcmp(dom.action_names[i], act)) a = i;
  int random = !strcmp(act, "random");
  if (a < 0 && !random) {
    fprintf(stderr, "mcplan-cassie-walk: unknown mode or action '%s'\n", act);
    return 2;
  }
  cas_state_start(&w, s);
  double noise = getenv("CAS_NOISE") ? atof(getenv("CAS_NOISE")) : 0;
  mcp_rng r;
  mcp_rng_seed(&r, getenv("CAS_SEED") ? strtoull(getenv("CAS_SEED"), NULL, 10) : 5);
  mcp_features f = {0};
  struct timespec t0, t1;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
  int cycles = (int)(secs / dom.cycle + 0.5);
  for (int k = 0; k < cycles && !f.terminal; k++) {
    int ak = random ? (int)mcp_rng_below(&r, (uint32_t)dom.n_actions) : a;
    if (getenv("CAS_SEQ")) {
      /* CAS_SEQ="a:n,a:n,...": action a for n cycles, repeating */
      const char *q = getenv("CAS_SEQ");
      int total = 0, acts[16], lens[16], m = 0;
      while (*q && m < 16) {
        acts[m] = atoi(q);
        q = strchr(q, ':');
        if (!q) break;
        lens[m] = atoi(++q);
        total += lens[m++];
        q = strchr(q, ',');
        if (!q) break;
        q++;
      }
      int pos = total > 0 ? k % total : 0;
      for (int i = 0; i < m; i++) {
        if (pos < lens[i]) {
          ak = acts[i];
          break;
        }
        pos -= lens[i];
      }
    }
    if (noise > 0) {
      double dv[2] = {noise * mcp_rng_normal(&r), noise * mcp_rng_normal(&r)};
      dom.perturb(dom.ctx, s, dv);
    }
    dom.advance(dom.ctx, s, ak, dom.cycle, &f);
    mcp_obs o;
    dom.observe(dom.ctx, s, &o);
    if (getenv("CAS_EVERY") || k % 5 == 0 || f.terminal)
      printf("t %6.2f a %d x %6.2f y %6.2f z %5.3f r %6.3f p %6.3f yaw %6.3f vx %5.2f vy %5.2f\n",
             o.t, ak, o.x, o.y, o.z, o.roll, o.pitch, o.yaw, o.vx, o.vy);
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
  double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  printf("sim %.2f s terminal %d mean vx %.3f rtf %.1f (per CPU second)\n", f.time, f.terminal,
         f.progress / (f.time > 0 ? f.time : 1), f.time / wall);
  free(s);
  cas_world_free(&w);
  return 0;
}
