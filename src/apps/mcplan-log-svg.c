/* mcplan-log-svg: the picture of a run recorded with lcm-logger, the same one
 * `mcplan-run --svg` (and `mcplan-sim --svg`) draws.
 *   mcplan-log-svg LOG OUT.svg [--model FILE] [--ch-state NAME]
 *               [--ch-status NAME] [--ch-terrain NAME]
 * The world is rebuilt from the first terrain message (domain, generator,
 * seed); each logged state is then advanced through its cycle with the
 * action that ran (mcp_world_cycle, sampled every 0.02 s as mcplan-run
 * does), so a noiseless run gives exactly mcplan-run's picture. With
 * --noise the world's impulses are not in the log: the paths within each
 * cycle are then the noiseless ones from each logged state.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "lcm/msg.h"
#include "lcm/terrain.h"
#include "mcplan/runtime.h"
#include "mcplan/svg.h"

typedef struct cycle_rec {
  int cycle, executing;
  size_t off; /* into the state arena */
} cycle_rec;

static void on_sample(void *user, const mcp_obs *o) { mcp_svg_rec_add(user, o); }

int main(int argc, char **argv) {
  const char *log_path = NULL, *out_path = NULL, *model = NULL;
  const char *ch_state = MLCM_CH_STATE, *ch_status = MLCM_CH_STATUS,
             *ch_terrain = MLCM_CH_TERRAIN;
  for (int i = 1; i < argc; i++) {
    int v = i + 1 < argc;
    if (v && !strcmp(argv[i], "--model")) model = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-state")) ch_state = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-status")) ch_status = argv[++i];
    else if (v && !strcmp(argv[i], "--ch-terrain")) ch_terrain = argv[++i];
    else if (!log_path && argv[i][0] != '-') log_path = argv[i];
    else if (!out_path && argv[i][0] != '-') out_path = argv[i];
    else {
      log_path = NULL;
      break;
    }
  }
  if (!log_path || !out_path) {
    fprintf(stderr, "usage: mcplan-log-svg LOG OUT.svg [--model FILE] [--ch-state NAME] "
                    "[--ch-status NAME] [--ch-terrain NAME]\n");
    return 2;
  }
  lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
  if (!log) {
    fprintf(stderr, "mcplan-log-svg: cannot read %s\n", log_path);
    return 1;
  }
  static mcplan_terrain_t terrain;
  static mcplan_robot_state_t st;
  static mcplan_planner_status_t status;
  int have_terrain = 0, have_status = 0, ncyc = 0, cap = 0;
  long bad = 0;
  cycle_rec *cyc = NULL;
  unsigned char *arena = NULL;
  size_t state_size = 0;
  int64_t run_id = 0;
  mcp_world *world = NULL;
  const mcp_domain *dom = NULL;
  char kind[17] = "", why[256];

  for (lcm_eventlog_event_t *e; (e = lcm_eventlog_read_next_event(log));
       lcm_eventlog_free_event(e)) {
    if (!have_terrain && !strcmp(e->channel, ch_terrain)) {
      if (mlcm_terrain_parse(e->data, e->datalen, &terrain) != MLCM_ACCEPT ||
          mlcm_terrain_check(&terrain) != MLCM_ACCEPT) {
        bad++;
        continue;
      }
      char domain[17];
      mlcm_name_get(terrain.domain, domain);
      mlcm_name_get(terrain.kind, kind);
      mcp_world_cfg wc = {domain, kind, (uint64_t)terrain.terrain_seed, model};
      world = mcp_world_create(&wc, why, sizeof why);
      if (!world) {
        fprintf(stderr, "mcplan-log-svg: cannot rebuild the world: %s\n", why);
        return 1;
      }
      dom = mcp_world_domain(world);
      static mcplan_terrain_t mine;
      if (mlcm_terrain_fill(&mine, world, kind, (uint64_t)terrain.terrain_seed,
                            terrain.run_id) != terrain.terrain_id) {
        fprintf(stderr, "mcplan-log-svg: the rebuilt %s terrain differs from the "
                "logged one\n", kind);
        return 1;
      }
      state_size = dom->state_size;
      run_id = terrain.run_id;
      have_terrain = 1;
    } else if (have_terrain && !strcmp(e->channel, ch_state)) {
      static _Alignas(64) unsigned char scratch[MCPLAN_ROBOT_STATE_T_MAX_STATE_BYTES];
      if (mlcm_state_parse(e->data, e->datalen, &st) != MLCM_ACCEPT ||
          mlcm_state_check(&st, dom, terrain.terrain_id, scratch) != MLCM_ACCEPT) {
        bad++;
        continue;
      }
      /* One run (the terrain's); repeated states only once. */
      if (st.run_id != run_id || (ncyc && st.cycle <= cyc[ncyc - 1].cycle)) continue;
      if (ncyc == cap) {
        cap = cap ? 2 * cap : 256;
        cyc = realloc(cyc, sizeof *cyc * (size_t)cap);
        arena = realloc(arena, state_size * (size_t)cap);
        if (!cyc || !arena) return 1;
      }
      cyc[ncyc] = (cycle_rec){st.cycle, st.executing, state_size * (size_t)ncyc};
      memcpy(arena + cyc[ncyc].off, scratch, state_size);
      ncyc++;
    } else if (have_terrain && !strcmp(e->channel, ch_status)) {
      if (mlcm_status_parse(e->data, e->datalen, &status) == MLCM_ACCEPT &&
          status.run_id == run_id)
        have_status = 1;
    }
  }
  lcm_eventlog_destroy(log);
  if (!have_terrain || ncyc == 0) {
    fprintf(stderr, "mcplan-log-svg: no terrain message or no states in %s\n", log_path);
    return 1;
  }

  /* Replay each cycle from its logged start. */
  double sample_dt = 0.02;
  int per_cycle = (int)(dom->cycle / sample_dt) + 2;
  mcp_obs *samples = malloc(sizeof *samples * (size_t)per_cycle * (size_t)ncyc);
  void *state = aligned_alloc(64, (state_size + 63) / 64 * 64);
  if (!samples || !state) return 1;
  mcp_svg_rec rec;
  mcp_svg_rec_init(&rec, samples, per_cycle * ncyc);
  int fell = 0, gaps = 0;
  for (int i = 0; i < ncyc && !fell; i++) {
    if (i && cyc[i].cycle != cyc[i - 1].cycle + 1) gaps++;
    memcpy(state, arena + cyc[i].off, state_size);
    mcp_features acc = {0};
    if (mcp_world_cycle(world, state, cyc[i].executing, 0, NULL, &acc, sample_dt,
                        on_sample, &rec) != MCP_OK) {
      fprintf(stderr, "mcplan-log-svg: cycle %d does not replay\n", cyc[i].cycle);
      return 1;
    }
    fell = acc.terminal;
  }
  char title[256];
  snprintf(title, sizeof title, "%s %s on %s terrain (seed %llu), %s", dom->name,
           have_status ? mcp_planner_name((mcp_planner_kind)status.planner) : "unknown",
           kind, (unsigned long long)terrain.terrain_seed,
           fell ? "fell" : "walked the whole run");
  rec.fell = fell;
  FILE *f = fopen(out_path, "w");
  if (!f || mcp_svg_write(f, &rec, world,
                          strcmp(dom->name, "cassie") ? MCP_SVG_SIDE : MCP_SVG_TOP,
                          title) || fclose(f)) {
    fprintf(stderr, "mcplan-log-svg: cannot write %s\n", out_path);
    return 1;
  }
  printf("mcplan-log-svg: %d cycles of run %016llx%s%s -> %s", ncyc,
         (unsigned long long)run_id, fell ? " (fell)" : "",
         gaps ? " (with missing cycles)" : "", out_path);
  if (bad) printf(" (%ld malformed messages skipped)", bad);
  putchar('\n');
  free(samples);
  free(state);
  free(cyc);
  free(arena);
  mcp_world_free(world);
  return 0;
}
