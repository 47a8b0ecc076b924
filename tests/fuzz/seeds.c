/* Writes the seed inputs of the fuzz targets: for each LCM target the
 * genuine messages of both domains (the run and cycle fuzz_lcm.h checks
 * against), for the CSV a results file and a cut-off one, for the flags a
 * full valid command line. Run once by `make fuzz-seeds`; the output is
 * committed under tests/fuzz/corpus/ together with what fuzzing added.
 *   fuzz-seeds DIR */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_lcm.h"
#include "lcm/plan.h"
#include "mcplan/experiment.h"
#include "mcplan/planner.h"

static const char *root;

static void put(const char *target, const char *name, const void *p, size_t n) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", root, target);
  mkdir(path, 0777);
  snprintf(path, sizeof path, "%s/%s/seed-%s", root, target, name);
  FILE *f = fopen(path, "wb");
  if (!f || fwrite(p, 1, n, f) != n || fclose(f)) {
    fprintf(stderr, "fuzz-seeds: cannot write %s\n", path);
    exit(1);
  }
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: fuzz-seeds DIR\n");
    return 2;
  }
  root = argv[1];
  mkdir(root, 0777);
  const fuzz_world *fw = fuzz_worlds();
  static uint8_t buf[65536];
  static mcplan_robot_state_t st;
  static mcplan_action_cmd_t ac;
  static mcplan_planner_status_t ps;
  static mcplan_terrain_t te;
  static const char *const kinds[2] = {"gaps", "course"};
  static const uint64_t seeds[2] = {7, 3};
  for (int k = 0; k < 2; k++) {
    const mcp_domain *d = fw[k].d;
    mcp_world_start(fw[k].w, fw[k].scratch);
    int n;
    if (mlcm_state_fill(&st, d, fw[k].scratch, FUZZ_RUN, FUZZ_CYCLE, fw[k].terrain_id,
                        d->default_action, 0.0) != MCP_OK)
      return 1;
    n = mcplan_robot_state_t_encode(buf, 0, sizeof buf, &st);
    put("state", d->name, buf, (size_t)n);
    {
      /* The same state from an older sender (message version 2: no
       * contact flags, its own fingerprint). */
      char name[64];
      snprintf(name, sizeof name, "%s-v2", d->name);
      static mcplan_robot_state_v2_t old;
      mlcm_state_to_v2(&old, &st);
      n = mcplan_robot_state_v2_t_encode(buf, 0, sizeof buf, &old);
      put("state", name, buf, (size_t)n);
    }
    for (int a = 0; a < d->n_actions && a < 3; a++) {
      mlcm_action_fill(&ac, d, FUZZ_RUN, FUZZ_PLANNER, FUZZ_CYCLE, a);
      n = mcplan_action_cmd_t_encode(buf, 0, sizeof buf, &ac);
      char name[64];
      snprintf(name, sizeof name, "%s-%d", d->name, a);
      put("action", name, buf, (size_t)n);
    }
    mcp_planner_cfg pc;
    mcp_planner_cfg_default(&pc, MCP_PLANNER_MCDS);
    mcp_cycle_stats cs = {
        .sim_seconds = 30, .rollouts = 40, .nodes_used = 100, .best_len = 3, .best_reward = 1.5};
    mlcm_pcounts cnt = {.planned = 5};
    mlcm_status_fill(&ps, d, &pc, 1, FUZZ_RUN, FUZZ_PLANNER, FUZZ_CYCLE, d->default_action, &cs, 0.01, 1,
                     &cnt);
    n = mcplan_planner_status_t_encode(buf, 0, sizeof buf, &ps);
    put("status", d->name, buf, (size_t)n);
    /* A plan from one real planning cycle (small budget), and one with no
     * path (the blind planner's). */
    {
      static mcplan_planner_plan_t pm;
      mcp_planner_cfg qc;
      mcp_planner_cfg_default(&qc, MCP_PLANNER_MCDS);
      qc.budget = k ? 1.5 : 3;
      qc.horizon = 1.5;
      size_t need = mcp_planner_size(&qc, d);
      static _Alignas(64) unsigned char pbuf[1 << 24];
      if (need > sizeof pbuf) return 1;
      mcp_planner *p = mcp_planner_init(&qc, d, pbuf, need, NULL);
      int act = d->default_action;
      mcp_cycle_stats qs;
      if (!p || mcp_planner_plan(p, fw[k].scratch, act, NULL, &act, &qs) != MCP_OK) return 1;
      const void *states[MCPLAN_PLANNER_PLAN_T_MAX_POINTS];
      int ns = mcp_planner_plan_states(p, qs.best_plan, qs.best_len, states,
                                       MCPLAN_PLANNER_PLAN_T_MAX_POINTS);
      for (int b = 0; b < 2; b++) {
        mlcm_plan_src src = {d, &qc, FUZZ_RUN, fw[k].terrain_id, FUZZ_CYCLE,
                             fw[k].scratch, d->default_action, act, &qs, states,
                             b ? 0 : ns, 0.01, 1, FUZZ_PLANNER};
        mlcm_plan_fill(&pm, &src);
        n = mcplan_planner_plan_t_encode(buf, 0, sizeof buf, &pm);
        char name[64];
        snprintf(name, sizeof name, "%s%s", d->name, b ? "-nopath" : "");
        put("plan", name, buf, (size_t)n);
      }
      mcp_planner_stop(p);
    }
    mlcm_terrain_fill(&te, fw[k].w, kinds[k], seeds[k], FUZZ_RUN);
    n = mcplan_terrain_t_encode(buf, 0, sizeof buf, &te);
    put("terrain", d->name, buf, (size_t)n);
  }
  /* A results file: header and two rows (one walked, one fell), and the
   * same cut off mid-row (what --resume repairs). */
  char csv[4096];
  mcp_exp_row r;
  memset(&r, 0, sizeof r);
  strcpy(r.cfg.domain, "biped2d");
  strcpy(r.cfg.terrain, "gaps");
  r.cfg.planner = MCP_PLANNER_MCDS;
  r.cfg.horizon = 3;
  r.cfg.budget = 30;
  r.cfg.noise = 0.05;
  r.cfg.cp = 1;
  r.cfg.duration = 30;
  r.terrain_seed = 11;
  r.seed = 12;
  r.success = 1;
  r.fell_at = NAN;
  r.distance = 12.5;
  r.cycles = 100;
  int len = snprintf(csv, sizeof csv, "%s\n", mcp_exp_header());
  len += mcp_exp_row_format(&r, csv + len, sizeof csv - (size_t)len);
  r.trial = 1;
  r.success = 0;
  r.fell_at = 4.2;
  r.cfg.no_seed = 1;
  len += mcp_exp_row_format(&r, csv + len, sizeof csv - (size_t)len);
  put("csv", "file", csv, (size_t)len);
  put("csv", "cut", csv, (size_t)len - 9);
  put("csv", "row", strchr(csv, '\n') + 1, strlen(strchr(csv, '\n') + 1));
  /* Flags: every shared flag with a valid value, NUL-separated. */
  static const char flags[] =
      "--domain\0biped2d\0--terrain\0gaps\0--terrain-seed\0007\0--planner\0mcds\0"
      "--horizon\0003\0--budget\00030\0--cp\0001.5\0--deadline-ms\00050\0--nodes\0"
      "1000\0--seed\0003\0--action\0walk\0--duration\00030\0--noise\0000.05\0--threads\0"
      "2\0--batch\0004\0--trace\0t.csv\0--svg\0r.svg\0--json\0--reroot\0--no-seed\0"
      "--list-actions";
  put("opts", "all", flags, sizeof flags - 1);
  static const char bad[] = "--duration\0001e9";
  put("opts", "bad", bad, sizeof bad - 1);
  return 0;
}
