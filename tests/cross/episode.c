/* A planning episode on the core library alone, for the embedded targets
 * (mk/cross.mk builds it for aarch64 and armhf and natively; the
 * test tests/test_cross.c runs the cross builds under qemu-user and compares
 * them with the native one). Takes mcplan-run's world, planner and episode
 * flags (default: gaps terrain seed 7, MCDS at the paper's defaults, seed 7,
 * 40 cycles) and prints, per cycle, the action chosen and the state at the
 * cycle's start with %a (exact), then the final result. The first line,
 * the planner's buffer bytes, depends on the target's type sizes and is
 * not compared. Exit status 2 on a bad flag, 1 if the episode fails. */
#include <stdio.h>
#include <stdlib.h>

#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/runtime.h"

static void on_cycle(void *user, int cycle, const mcp_obs *o, int action,
                     const mcp_cycle_stats *st) {
  const mcp_domain *d = user;
  printf(
      "cycle %d action %s t %a x %a z %a pitch %a vx %a foot0 %a %a "
      "foot1 %a %a reward %a\n",
      cycle, d->action_names[action], o->t, o->x, o->z, o->pitch, o->vx,
      o->foot[0][0], o->foot[0][2], o->foot[1][0], o->foot[1][2],
      st ? st->best_reward : 0.0);
}

int main(int argc, char **argv) {
  static char *defaults[] = {"episode", "--planner", "mcds", "--terrain", "gaps",
                             "--terrain-seed", "7", "--seed", "7",
                             "--duration", "12", NULL};
  if (argc < 2) {
    argv = defaults;
    argc = (int)(sizeof defaults / sizeof *defaults) - 1;
  }
  mcp_opts o;
  mcp_opts_default(&o);
  char err[512];
  /* The flags, then the world they name. */
  mcp_world *w = NULL;
  if (mcp_opts_parse(&o, NULL, NULL, argc, argv, err, sizeof err) ||
      !(w = mcp_opts_world_open(&o, err, sizeof err))) {
    fprintf(stderr, "episode: %s\n", err);
    return 2;
  }
  const mcp_domain *d = mcp_world_domain(w);
  size_t bytes = mcp_planner_size(&o.planner, d);
  void *buf = aligned_alloc(64, (bytes + 63) / 64 * 64);
  void *state = aligned_alloc(64, (d->state_size + 63) / 64 * 64);
  mcp_planner *p = buf ? mcp_planner_init(&o.planner, d, buf, bytes, NULL) : NULL;
  if (!p || !state) {
    fprintf(stderr, "episode: planner: invalid configuration or no memory\n");
    return 2;
  }
  printf("planner buffer %zu bytes\n", bytes);
  mcp_episode_result r;
  int rc = mcp_episode_run(&o.episode, w, p, state, on_cycle, NULL, (void *)d, &r);
  if (rc) {
    fprintf(stderr, "episode: %s\n", mcp_strerror(rc));
    return 1;
  }
  printf("result success %d cycles %d distance %a rms %a\n", r.success,
         r.cycles, r.distance, r.rms_velocity_error);
  mcp_planner_stop(p);
  free(buf);
  free(state);
  mcp_world_free(w);
  return 0;
}
