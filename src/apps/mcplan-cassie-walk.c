/* Development tool for Cassie's controller, built, not installed
 * (build/mcplan-cassie-walk): it reads the controller's private gains
 * (src/cassie/control.h), which are no public interface.
 *   build/mcplan-cassie-walk MODE [seconds] [model] [flat|course|field]
 * MODE: an action name, or "random" (a random action every cycle): prints
 *   the pelvis every 1.5 s (every cycle with CAS_EVERY=1) and the real-time
 *   factor per CPU second. CAS_NOISE=sigma adds velocity noise each cycle,
 *   CAS_SEED=n seeds it, CAS_SEQ="a:n,a:n" repeats a sequence of actions.
 * "score": the tuning objective (every action held, random switching,
 *   pushes, SCORE_NOISE noisy runs); lower is better.
 * "course": a reactive weave through the barriers (CAS_TERRAIN_SEED=n).
 * "gains": the controller gains as JSON.
 * "field-held": on CAS_SEEDS (100) field layouts (terrain seeds 1..N),
 *   each action held for `seconds` (30): how many fail by the field's
 *   success rule (cas_trial_success: a fall, a box touched, or less than
 *   half the goal distance walked), with Wilson 95 % intervals, and how
 *   many fell; CSV rows to stdout after "csv:".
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

#include "cassie/control.h"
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

static int field_held(const char *model, double secs) {
  int seeds = getenv("CAS_SEEDS") ? atoi(getenv("CAS_SEEDS")) : 100;
  if (seeds < 1) return 1;
  int fails[CAS_N_ACTIONS] = {0}, fell[CAS_N_ACTIONS] = {0};
  double dist[CAS_N_ACTIONS] = {0};
  printf("csv:terrain_seed,action,failed,fell,time,x\n");
  for (int sd = 1; sd <= seeds; sd++) {
    static cas_world fw;
    char why[256];
    if (cas_world_init(&fw, model, CAS_TERRAIN_FIELD, (uint64_t)sd, why, sizeof why)) {
      fprintf(stderr, "%s\n", why);
      return 1;
    }
    void *st = malloc(cas_state_size());
    mcp_domain dm;
    cas_domain(&fw, &dm);
    for (int a = 0; a < CAS_N_ACTIONS; a++) {
      cas_state_start(&fw, st);
      mcp_features f = {0};
      for (double t = 0; t < secs - 1e-9 && !f.terminal; t += dm.cycle)
        dm.advance(dm.ctx, st, a, dm.cycle, &f);
      mcp_obs o;
      dm.observe(dm.ctx, st, &o);
      int failed = !cas_trial_success(&fw, &f);
      fails[a] += failed;
      fell[a] += f.terminal;
      dist[a] += o.x;
      printf("csv:%d,%s,%d,%d,%.3f,%.3f\n", sd, dm.action_names[a], failed, f.terminal,
             f.time, o.x);
    }
    free(st);
    cas_world_free(&fw);
  }
  const char *const *names = cas_action_names;
  for (int a = 0; a < CAS_N_ACTIONS; a++) {
    double lo, hi;
    wilson(fails[a], seeds, &lo, &hi);
    printf("held %-10s failed %3d/%d = %5.1f %% (95 %% CI %.1f-%.1f), fell or touched %3d, "
           "mean x %.2f m\n", names[a], fails[a], seeds, 100.0 * fails[a] / seeds, 100 * lo,
           100 * hi, fell[a], dist[a] / seeds);
  }
  return 0;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-cassie-walk");
  const char *act = argc > 1 ? argv[1] : "walk";
  int held = !strcmp(act, "field-held");
  double secs = held ? 30 : 10;
  if (argc > 5 || (argc > 1 && argv[1][0] == '-')) {
    fprintf(stderr, "usage: mcplan-cassie-walk MODE [seconds] [model] [flat|course|field]\n");
    return 2;
  }
  if (argc > 2 && mcp_opts_double(argv[2], 0, 1e6, &secs)) {
    fprintf(stderr, "mcplan-cassie-walk: seconds '%s': expected a number 0..1e6\n", argv[2]);
    return 2;
  }
  int terrain = argc > 4 ? cas_terrain_parse(argv[4]) : CAS_TERRAIN_FLAT;
  if (terrain < 0) {
    fprintf(stderr, "mcplan-cassie-walk: terrain '%s': expected flat, course or field\n", argv[4]);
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
  if (held) return field_held(model, secs);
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
  static const struct { const char *n; size_t off; } gf[] = {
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
        int ak = rnd ? (int)mcp_rng_below(&r, (uint32_t)dom.n_actions)
                     : push >= 0 || sigma > 0 ? 0 : k;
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
      printf("%s alive %.2f v %.2f/%.2f; ", sigma > 0 ? "noise" : rnd ? "rnd" : push >= 0 ? "push" : dom.action_names[k], alive, vmean, vt);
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
        if (c + 1 == third) { o3 = o; yaw3 = yaw; }
      }
      double span = o.t - o3.t;
      double vx = (o.x - o3.x) / span, vy = (o.y - o3.y) / span;
      double wz = (yaw - yaw3) / span;
      /* the error that matters: speed for straight walking, the sideways
       * speed for sidesteps, the yaw rate for turns */
      double err = params[2] != 0 ? (wz - params[2]) / params[2]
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
      if (f.terminal) { fell++; printf("random seed %d fell at %.2f s\n", sd, f.time); }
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
      if (k < skip) { was[0] = o.contact[0]; was[1] = o.contact[1]; continue; }
      zs += o.z; zz += o.z * o.z; nz++;
      for (int l = 0; l < 2; l++) {
        /* a touch-down counts when feet alternate (no bounce) */
        if (o.contact[l] && !was[l] && l != last_l) {
          last_l = l;
          if (last_t > 0) { len += o.foot[l][0] - last_x; per += o.t - last_t; steps++; }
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
  if (a < 0 && !random) { fprintf(stderr, "mcplan-cassie-walk: unknown mode or action '%s'\n", act); return 2; }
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
        if (pos < lens[i]) { ak = acts[i]; break; }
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
