/* Shared by the LCM message targets: the two real domains the checks run
 * against (a world of each, built once), and the run and cycle the seed
 * corpus uses (tests/fuzz/seeds.c). */
#ifndef MCPLAN_FUZZ_LCM_H
#define MCPLAN_FUZZ_LCM_H

#include <string.h>

#include <mujoco/mujoco.h>

#include "lcm/msg.h"
#include "lcm/terrain.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"

/* A check's result: accepted or a reason that has a name (whatever sign
 * convention the codes follow). */
#define FUZZ_REASON_OK(r) ((r) == MLCM_ACCEPT || strcmp(mlcm_rej_name(r), "unknown") != 0)

/* Every LCM target starts the same way: an input of at most 1 MiB that
 * `parse` (mlcm_*_parse) decodes exactly into `m` is accepted (else the
 * target returns), and encoding `m` again with `encode` (lcm-gen's
 * _encode) gives the same bytes. `again` is the target's buffer for it. */
#define FUZZ_LCM_DECODE(parse, encode, m, again)               \
  do {                                                         \
    if (size > (size_t)1 << 20) return 0;                      \
    if (parse(data, (int)size, &(m)) != MLCM_ACCEPT) return 0; \
    FUZZ_ACCEPT();                                             \
    int n_ = encode(again, 0, sizeof again, &(m));             \
    FUZZ_CHECK(n_ == (int)size && !memcmp(again, data, size)); \
  } while (0)

#define FUZZ_RUN 7
#define FUZZ_CYCLE 5
#define FUZZ_PLANNER 3

typedef struct fuzz_world {
  mcp_world *w;
  const mcp_domain *d;
  int64_t terrain_id;
  void *scratch; /* state_size bytes, aligned */
} fuzz_world;

static inline void fuzz_quiet(const char *msg) { (void)msg; }
/* MuJoCo's default error handler waits for Enter and exits 1: a finding
 * must abort instead, so libFuzzer and the replay both report it. */
static inline void fuzz_mj_error(const char *msg) {
  fprintf(stderr, "MuJoCo error: %s\n", msg);
  abort();
}

/* biped2d on gaps seed 7 (0) and Cassie on the course seed 3 (1); built on
 * first use, kept for the process. */
static inline const fuzz_world *fuzz_worlds(void) {
  static fuzz_world fw[2];
  static int ready;
  if (!ready) {
    /* A hostile state makes MuJoCo warn (and write MUJOCO_LOG.TXT) at
     * every step: expected here, so silenced. */
    mju_user_warning = fuzz_quiet;
    mju_user_error = fuzz_mj_error;
    mcp_world_use(mcp_world_kinds_cassie());
    static const mcp_world_cfg cfg[2] = {{"biped2d", "gaps", 7, NULL},
                                         {"cassie", "course", 3, NULL}};
    static const char *const kinds[2] = {"gaps", "course"};
    static const uint64_t seeds[2] = {7, 3};
    static mcplan_terrain_t t;
    char why[256];
    for (int k = 0; k < 2; k++) {
      fw[k].w = mcp_world_create(&cfg[k], why, sizeof why);
      if (!fw[k].w) {
        fprintf(stderr, "fuzz: world: %s\n", why);
        abort();
      }
      fw[k].d = mcp_world_domain(fw[k].w);
      fw[k].terrain_id = mlcm_terrain_fill(&t, fw[k].w, kinds[k], seeds[k], FUZZ_RUN);
      fw[k].scratch = aligned_alloc(64, (fw[k].d->state_size + 63) / 64 * 64);
    }
    ready = 1;
  }
  return fw;
}

#endif
