/* mcplan-robot-agree: how often the action planned from a portable state differs
 * from the one planned from the exact snapshot (a robot reports only the
 * portable part).
 *   mcplan-robot-agree [mcplan-run's flags] [--cycles N]
 * One world walks N cycles (mcplan-run's world, noise and seeds); at every
 * boundary two planners with the same configuration and seed plan, one
 * from the snapshot, one from the state rebuilt from its portable form
 * (mcp_world_export, then mcp_world_import: what is not observable
 * recomputed). The world runs the snapshot planner's choice, so both see
 * the same states. Prints one JSON object: cycles, differing choices, the
 * share with its 95 % Wilson interval, and the largest state difference
 * after one cycle of the chosen action (pelvis/body position, m). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/portable.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"

/* --cycles N, its own flag. */
static int cycles_flag(void *user, int argc, char **argv, int *i, char *err, size_t n) {
  if (strcmp(argv[*i], "--cycles")) return 0;
  if (*i + 1 >= argc || mcp_opts_int(argv[*i + 1], 1, 100000, user)) {
    snprintf(err, n, "bad --cycles '%s'", *i + 1 < argc ? argv[*i + 1] : "");
    return MCP_ERR_ARG;
  }
  ++*i;
  return 1;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-robot-agree");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  mcp_opts o;
  mcp_opts_default(&o);
  o.planner.kind = MCP_PLANNER_MCDS;
  long cycles = 100;
  char err[512];
  /* The flags, then the world they name. */
  mcp_world *w = NULL;
  if (mcp_opts_parse(&o, cycles_flag, &cycles, argc, argv, err, sizeof err) ||
      !(w = mcp_opts_world_open(&o, err, sizeof err))) {
    fprintf(stderr, "robot-agree: %s\n", err);
    return 2;
  }
  const mcp_domain *d = mcp_world_domain(w);
  size_t ps = mcp_planner_size(&o.planner, d);
  void *ba = mcp_buf_alloc(ps), *bb = mcp_buf_alloc(ps);
  void *s = mcp_buf_alloc(d->state_size), *p = mcp_buf_alloc(d->state_size);
  void *sa = mcp_buf_alloc(d->state_size), *sb = mcp_buf_alloc(d->state_size);
  int e1 = 0, e2 = 0;
  mcp_planner *pa = ba ? mcp_planner_init(&o.planner, d, ba, ps, &e1) : NULL;
  mcp_planner *pb = bb ? mcp_planner_init(&o.planner, d, bb, ps, &e2) : NULL;
  if (!pa || !pb || !s || !p || !sa || !sb) {
    fprintf(stderr, "robot-agree: planner: %s\n", mcp_strerror(e1 ? e1 : e2 ? e2
                                                                            : MCP_ERR_SIZE));
    return 2;
  }
  mcp_rng noise;
  mcp_rng_seed(&noise, o.episode.noise_seed);
  mcp_world_start(w, s);
  int exec = o.episode.first_action, differ = 0, done = 0;
  double worst = 0;
  for (long c = 0; c < cycles; c++) {
    mcp_portable port;
    if (mcp_world_export(w, s, &port) || mcp_world_import(w, &port, p)) {
      fprintf(stderr, "robot-agree: cycle %ld: the portable round trip failed\n", c);
      return 1;
    }
    int a = -1, b = -1;
    if (mcp_planner_plan(pa, s, exec, NULL, &a, NULL) ||
        mcp_planner_plan(pb, p, exec, NULL, &b, NULL)) {
      fprintf(stderr, "robot-agree: cycle %ld: planning failed\n", c);
      return 1;
    }
    differ += a != b;
    /* one cycle from both, the action that runs: how far apart */
    memcpy(sa, s, d->state_size);
    memcpy(sb, p, d->state_size);
    mcp_features fa = {0}, fb = {0};
    d->advance(d->ctx, sa, exec, d->cycle, &fa);
    d->advance(d->ctx, sb, exec, d->cycle, &fb);
    mcp_obs oa, ob;
    d->observe(d->ctx, sa, &oa);
    d->observe(d->ctx, sb, &ob);
    worst = fmax(worst, sqrt((oa.x - ob.x) * (oa.x - ob.x) + (oa.y - ob.y) * (oa.y - ob.y) +
                             (oa.z - ob.z) * (oa.z - ob.z)));
    mcp_features acc = {0};
    if (mcp_world_cycle(w, s, exec, o.episode.noise, &noise, &acc, 0, NULL, NULL)) return 1;
    done++;
    exec = a;
    if (acc.terminal) break;
  }
  double lo, hi;
  mcp_exp_wilson(differ, done, 1.959963984540054, &lo, &hi);
  printf(
      "{\"domain\": \"%s\", \"terrain\": \"%s\", \"planner\": \"%s\", "
      "\"budget\": %g, \"horizon\": %g, \"noise\": %g, \"seed\": %llu, "
      "\"cycles\": %d, \"differ\": %d, \"differ_share\": %.4f, "
      "\"ci95\": [%.4f, %.4f], \"max_position_gap_after_cycle_m\": %.3g}\n",
      d->name, mcp_world_terrain(w), mcp_planner_name(o.planner.kind),
      o.planner.budget, o.planner.horizon, o.episode.noise,
      (unsigned long long)o.seed, done, differ, done ? (double)differ / done : 0,
      lo, hi, worst);
  mcp_planner_stop(pa);
  mcp_planner_stop(pb);
  free(ba);
  free(bb);
  free(s);
  free(p);
  free(sa);
  free(sb);
  mcp_world_free(w);
  return 0;
}
