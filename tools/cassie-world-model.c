/* Measurements for docs/cassie-world-model.md (a dev harness; built and
 * run by tools/cassie-world-model.sh against build/'s libraries).
 *
 *   walk MODEL SECONDS [DT]
 *     the blind walker (action walk) on MODEL, flat ground: distance,
 *     mean speed over the last two thirds, pelvis height mean and spread,
 *     largest roll and pitch, step period from touch-downs. DT: another
 *     timestep (cas_world_set_rates).
 *   predict TRUTH PLANNER CYCLES SEED [PLANNER_DT [MODEL_ERROR]]
 *     the world on TRUTH walks with a random action every 0.3 s cycle
 *     (seeded); at each cycle's start its portable state goes to a world
 *     on PLANNER (as the in-process runtime hands it over), both run the
 *     cycle's action for 0.3 s, and the planner's predicted end is
 *     compared with the truth's: pelvis position, velocity, yaw, and
 *     whether the prediction fell. MODEL_ERROR f: the world's model
 *     scaled first (cas_world_perturb, seeded by SEED; PLANNER_DT 0 keeps
 *     the planner's own step). One CSV row per cycle on stdout after
 *     "csv:", a summary on stderr.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"
#include "mcplan/portable.h"
#include "mcplan/rng.h"

static int open_world(cas_world *w, const char *model, double dt) {
  char why[300] = "";
  if (cas_world_init(w, model, CAS_TERRAIN_FLAT, 1, why, sizeof why)) {
    fprintf(stderr, "%s: %s\n", model, why);
    return -1;
  }
  if (dt > 0 && cas_world_set_rates(w, dt, 1)) {
    fprintf(stderr, "%s: timestep %g refused\n", model, dt);
    return -1;
  }
  return 0;
}

static double yaw_of(const mcp_obs *o) { return o->yaw; }

static int walk(const char *model, double seconds, double dt) {
  static cas_world w;
  if (open_world(&w, model, dt)) return 1;
  mcp_domain dom;
  cas_domain(&w, &dom);
  static double s[4096 / 8];
  cas_state_start(&w, s);
  const double chunk = 0.012;
  int n = (int)lround(seconds / chunk);
  double x0 = 0, t0 = seconds / 3, zs = 0, zz = 0, maxr = 0, maxp = 0;
  int nz = 0, touch = 0, was[2] = {1, 1}, npen = 0;
  double pen = 0;
  double first_touch = -1, last_touch = -1;
  mcp_features f = {0};
  mcp_obs o;
  for (int k = 0; k < n && !f.terminal; k++) {
    if (cas_advance(&w.ctx0, s, CAS_WALK, chunk, &f) != MCP_OK) break;
    dom.observe(dom.ctx, s, &o);
    /* the soles' depth in the floor (observe posed the state) */
    const mjData *d = w.ctx0.d;
    double deepest = 0;
    for (int i = 0; i < d->ncon; i++) {
      int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
      if ((g1 == w.floor_geom || g2 == w.floor_geom) && -d->contact[i].dist > deepest)
        deepest = -d->contact[i].dist;
    }
    if (o.t >= t0) {
      pen += deepest;
      npen++;
    }
    if (o.t >= t0 && nz == 0) x0 = o.x;
    if (o.t >= t0) {
      zs += o.z;
      zz += o.z * o.z;
      nz++;
      if (fabs(o.roll) > maxr) maxr = fabs(o.roll);
      if (fabs(o.pitch) > maxp) maxp = fabs(o.pitch);
      for (int l = 0; l < 2; l++) {
        if (o.contact[l] && !was[l]) {
          if (first_touch < 0) first_touch = o.t;
          last_touch = o.t;
          touch++;
        }
      }
    }
    was[0] = o.contact[0];
    was[1] = o.contact[1];
  }
  double zm = nz ? zs / nz : 0, zsd = nz ? sqrt(fmax(0, zz / nz - zm * zm)) : 0;
  printf("model %s dt %.4f: %s after %.2f s, x %.2f m, mean vx %.3f m/s (%.0f-%.0f s), "
         "pelvis z %.3f +- %.4f m, max |roll| %.3f |pitch| %.3f rad, step period %.3f s, "
         "sole depth in the floor %.2f mm\n",
         model, w.m->opt.timestep, f.terminal ? "FELL" : "upright", f.time, o.x,
         (o.x - x0) / (o.t - t0), t0, o.t, zm, zsd, maxr, maxp,
         touch > 1 ? (last_touch - first_touch) / (touch - 1) : 0, npen ? 1e3 * pen / npen : 0);
  cas_world_free(&w);
  return f.terminal;
}

static int predict(const char *truth_model, const char *plan_model, int cycles,
                   uint64_t seed, double plan_dt, double model_error) {
  static cas_world tw, pw;
  if (open_world(&tw, truth_model, 0) || open_world(&pw, plan_model, plan_dt)) return 1;
  if (model_error > 0) {
    /* the world's parameters scaled as --model-error scales them */
    mcp_rng pr;
    mcp_rng_seed(&pr, seed);
    char why[200];
    if (cas_world_perturb(&tw, model_error, &pr, why, sizeof why)) {
      fprintf(stderr, "%s\n", why);
      return 1;
    }
  }
  mcp_domain td, pd;
  cas_domain(&tw, &td);
  cas_domain(&pw, &pd);
  static double ts[4096 / 8], ps[4096 / 8];
  cas_state_start(&tw, ts);
  mcp_rng r;
  mcp_rng_seed(&r, seed);
  double sum_p = 0, sum_v = 0, sum_yaw = 0, max_p = 0, max_v = 0;
  int n = 0, pred_fell = 0, bad_import = 0;
  double ep[4096], ev[4096];
  printf("csv:cycle,action,truth_x,truth_vx,err_pos,err_vel,err_yaw,pred_fell\n");
  mcp_features tf = {0};
  for (int c = 0; c < cycles && !tf.terminal && c < 4096; c++) {
    int a = c < 3 ? CAS_WALK : (int)(mcp_rng_uniform(&r) * CAS_N_ACTIONS);
    mcp_portable p;
    if (cas_portable_export(&tw.ctx0, ts, &p) != MCP_OK ||
        cas_portable_import(&pw.ctx0, &p, ps) != MCP_OK) {
      bad_import++;
      break;
    }
    mcp_features pf = {0};
    cas_advance(&pw.ctx0, ps, a, 0.3, &pf);
    cas_advance(&tw.ctx0, ts, a, 0.3, &tf);
    if (tf.terminal) break;
    mcp_obs to, po;
    td.observe(td.ctx, ts, &to);
    pd.observe(pd.ctx, ps, &po);
    double dp = sqrt((to.x - po.x) * (to.x - po.x) + (to.y - po.y) * (to.y - po.y) +
                     (to.z - po.z) * (to.z - po.z));
    double dv = sqrt((to.vx - po.vx) * (to.vx - po.vx) + (to.vy - po.vy) * (to.vy - po.vy));
    double dy = fabs(remainder(yaw_of(&to) - yaw_of(&po), 2 * 3.14159265358979323846));
    printf("%d,%d,%.4f,%.4f,%.5f,%.5f,%.5f,%d\n", c, a, to.x, to.vx, dp, dv, dy, pf.terminal);
    ep[n] = dp;
    ev[n] = dv;
    sum_p += dp;
    sum_v += dv;
    sum_yaw += dy;
    if (dp > max_p) max_p = dp;
    if (dv > max_v) max_v = dv;
    pred_fell += pf.terminal;
    n++;
  }
  /* 95th percentiles */
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && ep[j - 1] > ep[j]; j--) {
      double t = ep[j]; ep[j] = ep[j - 1]; ep[j - 1] = t;
    }
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && ev[j - 1] > ev[j]; j--) {
      double t = ev[j]; ev[j] = ev[j - 1]; ev[j - 1] = t;
    }
  int k95 = n > 0 ? (int)(0.95 * (n - 1)) : 0;
  fprintf(stderr,
          "truth %s (model error %.2f), planner %s (dt %.4f), seed %llu: %d cycles%s%s; "
          "next-cycle error: "
          "pelvis position mean %.4f p95 %.4f max %.4f m, velocity mean %.4f p95 %.4f max "
          "%.4f m/s, yaw mean %.4f rad; predicted falls %d\n",
          truth_model, model_error, plan_model, pw.m->opt.timestep, (unsigned long long)seed, n,
          tf.terminal ? " (truth fell)" : "", bad_import ? " (import refused)" : "",
          n ? sum_p / n : 0, n ? ep[k95] : 0, max_p, n ? sum_v / n : 0, n ? ev[k95] : 0, max_v,
          n ? sum_yaw / n : 0, pred_fell);
  cas_world_free(&tw);
  cas_world_free(&pw);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 4 && !strcmp(argv[1], "walk"))
    return walk(argv[2], atof(argv[3]), argc > 4 ? atof(argv[4]) : 0);
  if (argc >= 6 && !strcmp(argv[1], "predict"))
    return predict(argv[2], argv[3], atoi(argv[4]), strtoull(argv[5], NULL, 10),
                   argc > 6 ? atof(argv[6]) : 0, argc > 7 ? atof(argv[7]) : 0);
  fprintf(stderr, "usage: %s walk MODEL SECONDS [DT] | predict TRUTH PLANNER CYCLES SEED "
                  "[PLANNER_DT [MODEL_ERROR]]\n", argv[0]);
  return 2;
}
