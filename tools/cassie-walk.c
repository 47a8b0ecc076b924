/* Development tool: run Cassie's controller under one action (or random
 * switching) and print the pelvis trajectory and timing.
 *   build/cassie-walk [action|random] [seconds] [model] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <stddef.h>

#include "cassie/control.h"
#include "mcplan/cassie.h"
#include "mcplan/rng.h"

extern int cas_debug;
int main(int argc, char **argv) {
  extern int cas_debug_every;
  if (getenv("CAS_DEBUG_EVERY")) cas_debug_every = atoi(getenv("CAS_DEBUG_EVERY"));
  cas_debug = getenv("CAS_DEBUG") ? atoi(getenv("CAS_DEBUG")) : 0;
  const char *act = argc > 1 ? argv[1] : "walk";
  double secs = argc > 2 ? atof(argv[2]) : 10;
  const char *model = argc > 3 ? argv[3] : "models/cassie.xml";
  int terrain = argc > 4 ? cas_terrain_parse(argv[4]) : CAS_TERRAIN_FLAT;
  static cas_world w;
  char why[256];
  if (cas_world_init(&w, model, terrain, 1, why, sizeof why)) {
    fprintf(stderr, "%s\n", why);
    return 1;
  }
  /* gain overrides from the environment: G_<field>=value */
  static const struct { const char *n; size_t off; } gf[] = {
#define F(x) {#x, offsetof(cas_gains, x)}
      F(height), F(kp_z), F(kd_z), F(kp_roll), F(kd_roll), F(kp_pitch),
      F(kd_pitch), F(kp_yaw), F(kd_yaw), F(kp_swing), F(kd_swing),
      F(kp_swing_yaw), F(kd_swing_yaw), F(kp_foot), F(kd_foot),
      F(k_place_x), F(k_place_y), F(width), F(clearance), F(blend), F(ki_place), F(early), F(late),
      F(cmd_tau), F(pitch_ref)};
#undef F
  cas_gains *g = &((cas_ctrl_cfg *)w.ctrl_cfg)->g;
  for (size_t i = 0; i < sizeof gf / sizeof gf[0]; i++) {
    char env[64];
    snprintf(env, sizeof env, "G_%s", gf[i].n);
    const char *v = getenv(env);
    if (v) *(double *)((char *)g + gf[i].off) = atof(v);
  }
  mcp_domain dom;
  cas_domain(&w, &dom);
  void *s = malloc(dom.state_size);
  if (!strcmp(act, "score")) {
    /* every action held, then random switching with two seeds:
     * score = sum of (1 - survived fraction) * 10 + relative speed error */
    double score = 0;
    for (int k = 0; k < dom.n_actions + 2; k++) {
      int rnd = k >= dom.n_actions;
      mcp_rng r;
      mcp_rng_seed(&r, (uint64_t)k);
      cas_state_start(&w, s);
      mcp_features f = {0}, f2 = {0};
      int cycles = (int)(secs / dom.cycle + 0.5);
      for (int c = 0; c < cycles && !f.terminal; c++) {
        int ak = rnd ? (int)mcp_rng_below(&r, (uint32_t)dom.n_actions) : k;
        dom.advance(dom.ctx, s, ak, dom.cycle, &f);
        if (c == cycles / 3) f2 = f;
      }
      double alive = f.time / (cycles * dom.cycle);
      double sc = 10 * (1 - alive);
      double vmean = 0, vt = 0;
      if (!rnd && !f.terminal) {
        double params[4];
        dom.action_params(dom.ctx, k, params, 4);
        vt = params[0];
        vmean = (f.progress - f2.progress) / (f.time - f2.time);
        if (params[2] == 0) sc += fabs(vmean - vt) / vt;
      }
      printf("%s alive %.2f v %.2f/%.2f; ", rnd ? "rnd" : dom.action_names[k], alive, vmean, vt);
      score += sc;
    }
    printf("\nSCORE %.3f\n", score);
    free(s);
    cas_world_free(&w);
    return 0;
  }
  int a = -1;
  for (int i = 0; i < dom.n_actions; i++)
    if (!strcmp(dom.action_names[i], act)) a = i;
  int random = !strcmp(act, "random");
  if (a < 0 && !random) { fprintf(stderr, "unknown action\n"); return 1; }
  cas_state_start(&w, s);
  mcp_rng r;
  mcp_rng_seed(&r, 5);
  mcp_features f = {0};
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int cycles = (int)(secs / dom.cycle + 0.5);
  for (int k = 0; k < cycles && !f.terminal; k++) {
    int ak = random ? (int)mcp_rng_below(&r, (uint32_t)dom.n_actions) : a;
    dom.advance(dom.ctx, s, ak, dom.cycle, &f);
    mcp_obs o;
    dom.observe(dom.ctx, s, &o);
    if (getenv("CAS_EVERY") || k % 5 == 0 || f.terminal)
      printf("t %6.2f a %d x %6.2f y %6.2f z %5.3f r %6.3f p %6.3f yaw %6.3f vx %5.2f vy %5.2f\n",
             o.t, ak, o.x, o.y, o.z, o.roll, o.pitch, o.yaw, o.vx, o.vy);
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  printf("sim %.2f s terminal %d mean vx %.3f rtf %.1f\n", f.time, f.terminal,
         f.progress / (f.time > 0 ? f.time : 1), f.time / wall);
  free(s);
  cas_world_free(&w);
  return 0;
}
