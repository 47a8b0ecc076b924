/* mcplan-run: one episode in one process. The world is advanced by the
 * domain while the chosen planner decides each 0.3 s cycle. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/held.h"
#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/report.h"
#include "mcplan/runtime.h"
#include "mcplan/svg.h"
#include "mcplan/terrain_file.h"
#include "mcplan/runtime_cassie.h"

typedef struct run_io {
  const mcp_domain *dom;
  const mcp_planner *planner;
  const mcp_planner *hand_to; /* --hand-over: the planner from hand_cycle on */
  int hand_cycle;
  FILE *trace, *trace_plan;
  mcp_svg_rec svg;
  mcp_svg_plans plans; /* each cycle's predicted path, for the picture */
  int want_plans;
} run_io;

static void on_cycle(void *user, int cycle, const mcp_obs *o, int action,
                     const mcp_cycle_stats *st) {
  run_io *io = user;
  if (io->trace) mcp_report_trace_row(io->trace, io->dom, cycle, o, action, st);
  if (!io->trace_plan && !io->want_plans) return;
  /* What the planner intends, from the states its search holds (the
   * planner that planned this cycle). */
  const mcp_planner *planner =
      io->hand_to && cycle >= io->hand_cycle ? io->hand_to : io->planner;
  const void *states[MCP_MAX_PLAN + 1];
  int n = mcp_planner_plan_states(planner, st->best_plan, st->best_len,
                                  states, MCP_MAX_PLAN + 1);
  if (io->trace_plan)
    mcp_report_plan_rows(io->trace_plan, io->dom, cycle, action, st, states, n);
  if (io->want_plans) {
    double pts[MCP_MAX_PLAN + 1][3];
    for (int k = 0; k < n; k++) {
      mcp_obs p;
      io->dom->observe(io->dom->ctx, states[k], &p);
      pts[k][0] = p.x;
      pts[k][1] = p.y;
      pts[k][2] = p.z;
    }
    mcp_svg_plans_add(&io->plans, (const double(*)[3])pts, n);
  }
}

static void on_sample(void *user, const mcp_obs *o) {
  run_io *io = user;
  mcp_svg_rec_add(&io->svg, o);
}

static void usage(FILE *f) {
  fprintf(f,
          "usage: mcplan-run [flags]\n"
          "Runs one episode: a planner drives the blind-walking controller\n"
          "of the chosen domain over the chosen terrain.\n\n%s"
          "  --save-terrain FILE       write the world's terrain as a terrain file\n"
          "                            (then runs as usual; edit it, replay with --terrain-file)\n"
          "  --held-survival           each cycle, every action held for the horizon from the\n"
          "                            planner's root: which survive (--json: held_*; outside\n"
          "                            the budget, the run unchanged)\n"
          "  --held-trace FILE         the same, and one CSV row a cycle into FILE\n"
          "  --hand-over CYCLE:KIND    --planner plans cycles 0..CYCLE-1, then a second\n"
          "                            planner of KIND (blind, uct, mcds or sampling; the\n"
          "                            same flags and seed, a fresh tree) plans from CYCLE on\n",
          mcp_opts_usage());
}

/* `path` opened for writing, or NULL after saying so. */
static FILE *open_out(const char *path) {
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "mcplan-run: cannot write %s\n", path);
  return f;
}

/* This program's flags of its own. */
typedef struct own_opts {
  const char *save_terrain;
  int held;               /* --held-survival */
  const char *held_trace; /* --held-trace FILE (implies --held-survival) */
  int hand_cycle;         /* --hand-over CYCLE:KIND; -1: none */
  int hand_kind;
} own_opts;

/* A planner of `pc` in a buffer of its own (*buf, to free after stopping
 * it); NULL with the reason in err: the planner's error code, or, for a
 * configuration it refuses, the flag and the bound (mcp_opts_planner_why).
 * Both planners of a run are made here (--planner, --hand-over's). */
static mcp_planner *planner_make(const mcp_planner_cfg *pc, const mcp_domain *dom, void **buf,
                                 char *err, size_t n) {
  size_t size = mcp_planner_size(pc, dom);
  *buf = size ? mcp_buf_alloc(size) : NULL;
  int perr = 0;
  mcp_planner *p = *buf ? mcp_planner_init(pc, dom, *buf, size, &perr) : NULL;
  if (p) return p;
  if (perr && perr != MCP_ERR_CONFIG) snprintf(err, n, "planner: %s", mcp_strerror(perr));
  else mcp_opts_planner_why(pc, dom, err, n);
  return NULL;
}

/* --hand-over's value: CYCLE:KIND, a decision cycle >= 0 and a planner
 * kind. MCP_OK, or MCP_ERR_ARG with the message. */
static int parse_hand_over(const char *v, own_opts *own, char *err, size_t n) {
  const char *colon = strchr(v, ':');
  char num[32];
  long c = -1;
  int kind = MCP_ERR_ARG;
  if (colon && (size_t)(colon - v) < sizeof num) {
    memcpy(num, v, (size_t)(colon - v));
    num[colon - v] = '\0';
    if (mcp_opts_int(num, 0, 1000000, &c) == 0) kind = mcp_planner_parse(colon + 1);
  }
  if (c < 0 || kind < 0) {
    snprintf(err, n,
             "bad value '%.80s' for --hand-over: expected CYCLE:KIND, a decision cycle in "
             "[0, 1000000] and blind, uct, mcds or sampling",
             v);
    return MCP_ERR_ARG;
  }
  own->hand_cycle = (int)c;
  own->hand_kind = kind;
  return MCP_OK;
}

static int own_flag(void *user, int argc, char **argv, int *i, char *err, size_t n) {
  own_opts *own = user;
  if (!strcmp(argv[*i], "--held-survival")) {
    own->held = 1;
    return 1;
  }
  int save = !strcmp(argv[*i], "--save-terrain");
  int hand = !strcmp(argv[*i], "--hand-over");
  if (!save && !hand && strcmp(argv[*i], "--held-trace")) return 0;
  if (*i + 1 >= argc) {
    snprintf(err, n, "%s needs a value", argv[*i]);
    return MCP_ERR_ARG;
  }
  if (hand) return parse_hand_over(argv[++*i], own, err, n) == MCP_OK ? 1 : MCP_ERR_ARG;
  if (save) {
    own->save_terrain = argv[++*i];
  } else {
    own->held_trace = argv[++*i];
    own->held = 1;
  }
  return 1;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-run");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  mcp_opts o;
  mcp_opts_default(&o);
  char err[512];
  own_opts own = {NULL, 0, NULL, -1, -1};
  if (mcp_opts_parse(&o, own_flag, &own, argc, argv, err, sizeof err)) {
    fprintf(stderr, "mcplan-run: %s\n", err);
    return 2;
  }
  /* --hand-over's planner: the flags as given with its kind, the preset
   * applied to it as to a run of that kind (resolved below). */
  static mcp_opts hand_o;
  if (own.hand_kind >= 0) {
    hand_o = o;
    hand_o.planner.kind = (mcp_planner_kind)own.hand_kind;
  }
  if (o.help) {
    usage(stdout);
    return 0;
  }
  /* A preset's settings first: the view below is built from them. */
  if (mcp_opts_apply_preset(&o, err, sizeof err) != MCP_OK) {
    fprintf(stderr, "mcplan-run: --preset: %s\n", err);
    return 2;
  }
  /* The world walks the truth: another MJCF with --world-model. */
  mcp_world_cfg truth_cfg = o.world;
  if (o.view.err.world_model) truth_cfg.model = o.view.err.world_model;
  mcp_world *world = mcp_world_create_on(&truth_cfg, o.terrain_data, err, sizeof err);
  if (!world) {
    fprintf(stderr, "mcplan-run: %s\n", err);
    return 2;
  }
  /* What the planner is told (a view), when anything is wrong with it. */
  mcp_view *view = NULL;
  if (mcp_view_needed(&o.view)) {
    mcp_opts_resolve_seeds(&o);
    /* The identification allows for the noise the planner models. */
    o.view.model_id_noise = o.plan_noise_set ? o.plan_noise : o.episode.noise;
    view = mcp_view_open(world, &o.world, o.terrain_data, &o.view, err, sizeof err);
    if (!view) {
      fprintf(stderr, "mcplan-run: %s\n", err);
      mcp_world_free(world);
      return 2;
    }
  }
  mcp_world *pworld = view ? mcp_view_world(view) : world;
  const mcp_domain *dom = mcp_world_domain(pworld);
  const char *save_terrain = own.save_terrain;
  if (save_terrain) {
    static mtf_terrain t;
    char note[256];
    if (o.terrain_file)
      snprintf(note, sizeof note, "%s terrain from %s\nwritten by mcplan-run --save-terrain",
               dom->name, o.terrain_file);
    else
      snprintf(note, sizeof note,
               "%s terrain %s, seed %llu (mcplan-run --terrain %s --terrain-seed %llu)\n"
               "written by mcplan-run --save-terrain; replay with --terrain-file",
               dom->name, mcp_world_terrain(world), (unsigned long long)o.world.terrain_seed,
               mcp_world_terrain(world), (unsigned long long)o.world.terrain_seed);
    int src = mcp_world_terrain_data(world, &t);
    if (src != MCP_OK || mtf_save(save_terrain, &t, note, err, sizeof err) != MCP_OK) {
      fprintf(stderr, "mcplan-run: --save-terrain: %s\n",
              src != MCP_OK ? mcp_strerror(src) : err);
      mcp_world_free(world);
      return 2;
    }
  }
  if (o.list_actions) {
    for (int a = 0; a < dom->n_actions; a++) puts(dom->action_names[a]);
    mcp_world_free(world);
    return 0;
  }
  if (mcp_opts_resolve(&o, dom, err, sizeof err)) {
    fprintf(stderr, "mcplan-run: %s\n", err);
    mcp_world_free(world);
    return 2;
  }

  /* Everything the run needs is allocated here, before the first cycle. */
  if (mcp_world_threads(pworld, o.planner.threads) != MCP_OK) {
    fprintf(stderr, "mcplan-run: cannot make %d thread contexts\n", o.planner.threads);
    mcp_world_free(world);
    return 2;
  }
  void *pbuf = NULL;
  void *state = mcp_buf_state(dom);
  mcp_planner *p = planner_make(&o.planner, dom, &pbuf, err, sizeof err);
  if (!p || !state) {
    if (p) snprintf(err, sizeof err, "planner: %s", mcp_strerror(MCP_ERR_SIZE));
    fprintf(stderr, "mcplan-run: %s\n", err);
    mcp_planner_stop(p);
    free(pbuf);
    free(state);
    mcp_view_free(view);
    mcp_world_free(world);
    return 2;
  }
  /* --hand-over: the second planner, made here with the first, on the
   * same domain, with the same flags (seed included: handed over at cycle
   * 0 it runs as a run of its kind from the start). */
  mcp_planner *p2 = NULL;
  void *pbuf2 = NULL;
  if (own.hand_kind >= 0) {
    if (mcp_opts_resolve(&hand_o, dom, err, sizeof err) == MCP_OK)
      p2 = planner_make(&hand_o.planner, dom, &pbuf2, err, sizeof err);
    if (!p2) {
      /* Refused: everything made so far released (a leak checker counts
       * an error path too). */
      fprintf(stderr, "mcplan-run: --hand-over: %s\n", err);
      free(pbuf2);
      mcp_planner_stop(p);
      free(pbuf);
      free(state);
      mcp_view_free(view);
      mcp_world_free(world);
      return 2;
    }
  }
  run_io io;
  memset(&io, 0, sizeof io);
  io.dom = dom;
  io.planner = p;
  io.hand_to = p2;
  io.hand_cycle = own.hand_cycle;
  mcp_obs *samples = NULL;
  double(*plan_pts)[3] = NULL;
  int *plan_start = NULL;
  if ((o.trace && !(io.trace = open_out(o.trace))) ||
      (o.trace_plan && !(io.trace_plan = open_out(o.trace_plan))))
    return 2;
  if (io.trace) mcp_report_trace_header(io.trace);
  if (io.trace_plan) mcp_report_plan_header(io.trace_plan);
  mcp_episode_cfg ecfg = o.episode;
  ecfg.hand_to = p2;
  ecfg.hand_cycle = own.hand_cycle;
  /* --held-survival: on the planner's domain (its model and map), from the
   * state it plans from, after each choice. */
  mcp_held *held = NULL;
  FILE *held_trace = NULL;
  if (own.held) {
    held = mcp_held_open(dom, o.planner.horizon, err, sizeof err);
    if (!held) {
      fprintf(stderr, "mcplan-run: --held-survival: %s\n", err);
      return 2;
    }
    if (own.held_trace && !(held_trace = open_out(own.held_trace))) return 2;
    mcp_held_trace(held, held_trace);
    ecfg.on_plan = mcp_held_on_plan;
    ecfg.plan_user = held;
  }
  if (o.svg) {
    ecfg.sample_dt = 0.02;
    int cap = (int)(o.episode.duration / ecfg.sample_dt) + 16;
    samples = malloc(sizeof *samples * (size_t)cap);
    if (!samples) return 2;
    mcp_svg_rec_init(&io.svg, samples, cap);
    /* A predicted path per cycle (the blind planner has none). */
    if (o.planner.kind != MCP_PLANNER_BLIND) {
      int ncyc = mcp_episode_cycles(o.episode.duration, dom->cycle) + 1;
      plan_pts = malloc(sizeof *plan_pts * (size_t)ncyc * (MCP_MAX_PLAN + 1));
      plan_start = malloc(sizeof *plan_start * (size_t)(ncyc + 1));
      if (!plan_pts || !plan_start) return 2;
      mcp_svg_plans_init(&io.plans, plan_pts, ncyc * (MCP_MAX_PLAN + 1), plan_start, ncyc);
      io.want_plans = 1;
    }
  }

  mcp_episode_result res;
  int rc = view ? mcp_view_episode(&ecfg, view, p, state, on_cycle, o.svg ? on_sample : NULL,
                                   &io, &res)
                : mcp_episode_run(&ecfg, world, p, state, on_cycle, o.svg ? on_sample : NULL,
                                  &io, &res);
  if (rc) {
    fprintf(stderr, "mcplan-run: episode failed: %s\n", mcp_strerror(rc));
    return 1;
  }
  if (io.trace) fclose(io.trace);
  if (io.trace_plan) fclose(io.trace_plan);
  if (held_trace) fclose(held_trace);
  const char *action_name = dom->action_names[o.planner.blind_action];
  if (o.svg) {
    FILE *f = fopen(o.svg, "w");
    char title[256];
    const char *file = o.terrain_file ? strrchr(o.terrain_file, '/') : NULL;
    if (o.terrain_file)
      snprintf(title, sizeof title, "%s %s on %s, %s", dom->name,
               mcp_planner_name(o.planner.kind), file ? file + 1 : o.terrain_file,
               res.success ? "walked the whole run" : "fell");
    else
      snprintf(title, sizeof title, "%s %s on %s terrain (seed %llu), %s",
               dom->name, mcp_planner_name(o.planner.kind), mcp_world_terrain(world),
               (unsigned long long)o.world.terrain_seed,
               res.success ? "walked the whole run" : "fell");
    io.svg.fell = !res.success;
    if (!f || mcp_svg_write_plans(f, &io.svg, &io.plans, world,
                                  strcmp(dom->name, "cassie") ? MCP_SVG_SIDE : MCP_SVG_TOP,
                                  title)) {
      fprintf(stderr, "mcplan-run: cannot write %s\n", o.svg);
      return 1;
    }
    fclose(f);
  }
  /* the ablation is named as mcplan-experiment names it */
  const char *pname = o.planner.kind == MCP_PLANNER_MCDS && o.planner.no_seed
                          ? "mcds-noseed"
                          : mcp_planner_name(o.planner.kind);
  const char *hname = !p2 ? NULL
                      : hand_o.planner.kind == MCP_PLANNER_MCDS && hand_o.planner.no_seed
                          ? "mcds-noseed"
                          : mcp_planner_name(hand_o.planner.kind);
  mcp_report_info info = {dom->name, pname,
                          action_name, mcp_world_terrain(world), o.world.terrain_seed,
                          o.seed, o.planner.horizon, o.planner.budget,
                          o.planner.cp, o.episode.noise,
                          o.planner.kind == MCP_PLANNER_BLIND, o.svg};
  if (o.json) {
    putchar('{');
    mcp_report_json(stdout, &info, &res);
    mcp_planner_mem mem;
    mcp_planner_memory(&o.planner, dom, &mem);
    printf(", \"terminal_cause\": \"%s\"", mcp_cause_name(res.terminal_cause));
    printf(", \"buffer_bytes\": %zu, \"pool_nodes\": %d, \"state_arena_bytes\": %zu",
           mem.buffer_bytes, mem.pool_nodes, mem.arena_bytes);
    /* The options beyond the paper (noise samples, UCT's rule, sampling,
     * the fall discount). */
    printf(
        ", \"noise_samples\": %d, \"plan_noise\": %.17g, \"noise_tree\": %d, "
        "\"noise_share\": %.17g, \"uct_choice\": \"%s\", \"samples\": %d, "
        "\"sample_p\": %.17g, \"fall_tau\": %.17g",
        o.planner.noise_samples, o.planner.plan_noise, o.planner.noise_tree,
        o.planner.noise_share, mcp_opts_uct_choice_name(o.planner.uct_choice),
        o.planner.sample_n, o.planner.sample_p, o.planner.reward.fall_tau);
    if (o.planner.kind == MCP_PLANNER_MCDS)
      printf(", \"dgen\": \"%s\", \"reuse\": %d",
             mcp_dgen_kind_name(o.planner.dgen_kind), o.planner.reuse);
    char preset[256];
    mcp_opts_preset_expansion(&o, preset, sizeof preset);
    printf(", \"preset\": \"%s\", \"preset_flags\": \"%s\"",
           mcp_opts_preset_name(o.preset), preset);
    const mcp_view_cfg *vc = &o.view;
    printf(
        ", \"terrain_error\": %.17g, \"terrain_error_fresh\": %d, \"state_error_pos\": "
        "%.17g, \"state_error_vel\": %.17g, \"model_error\": %.17g, \"world_model\": ",
        vc->err.terrain, vc->err.terrain_fresh, vc->err.state_pos, vc->err.state_vel,
        vc->err.model);
    if (vc->err.world_model) printf("\"%s\"", vc->err.world_model);
    else fputs("null", stdout);
    printf(", \"ground_fix\": %d, \"model_id\": %d, \"model_id_sigma\": %.17g", vc->ground_fix,
           vc->model_id, vc->model_id_sigma);
    printf(", \"state_kalman_gate\": %.17g, \"model_id_grid\": %d, \"model_id_params\": %u",
           vc->state_kalman_gate, vc->model_id_grid, vc->model_id_params);
    printf(", \"foot_fusion\": %d, \"margin_shrink\": %d", vc->foot_fusion, vc->margin_shrink);
    /* --hand-over: the cycle, both planners, and whether the run got there. */
    if (p2)
      printf(", \"hand_over\": {\"cycle\": %d, \"from\": \"%s\", \"to\": \"%s\", \"reached\": %d}",
             own.hand_cycle, pname, hname, res.cycles > own.hand_cycle);
    if (held) {
      mcp_held_stats hs;
      mcp_held_stats_get(held, &hs);
      fputs(", ", stdout);
      mcp_held_json(stdout, &hs, dom);
    }
    if (view) {
      mcp_view_stats vs;
      mcp_view_stats_get(view, &vs);
      printf(
          ", \"view\": {\"cycles\": %d, \"import_refused\": %d, \"height_fixes\": %d, "
          "\"edge_fixes\": %d, \"base_fixes\": %d, \"velocity_fixes\": %d, "
          "\"kalman_updates\": %d, \"kalman_gated\": %d, \"contact_rejected\": %d, "
          "\"foot_fusions\": %d",
          vs.cycles, vs.est.import_refused, vs.est.height_fixes, vs.est.edge_fixes,
          vs.est.base_fixes, vs.est.velocity_fixes, vs.est.kalman_updates, vs.est.kalman_gated,
          vs.est.contact_rejected, vs.est.foot_fusions);
      if (vc->diagnose)
        printf(
            ", \"predicted\": %d, \"predicted_falls\": %d, \"pred_x_rms\": %.6g, "
            "\"pred_z_rms\": %.6g, \"pred_pitch_rms\": %.6g, \"pred_vx_rms\": %.6g, "
            "\"contact_gap_mean\": %.6g, \"contact_gap_max\": %.6g, \"contact_inside\": %d, "
            "\"contact_above\": %d, \"contact_over_gap\": %d, \"ground_err_rms\": %.6g",
            vs.predicted, vs.predicted_falls, vs.pred_x_rms, vs.pred_z_rms, vs.pred_pitch_rms,
            vs.pred_vx_rms, vs.contact_gap_mean, vs.contact_gap_max, vs.contact_inside,
            vs.contact_above, vs.contact_over_gap, vs.ground_err_rms);
      if (vc->diagnose)
        printf(", \"est_rms\": [%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]", vs.est_rms[0],
               vs.est_rms[1], vs.est_rms[2], vs.est_rms[3], vs.est_rms[4], vs.est_rms[5]);
      if (vc->diagnose)
        printf(", \"est_mean\": [%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]", vs.est_mean[0],
               vs.est_mean[1], vs.est_mean[2], vs.est_mean[3], vs.est_mean[4], vs.est_mean[5]);
      if (vc->model_id || vc->model_id_grid)
        printf(
            ", \"id_sim_seconds\": %.6g, \"id_updates\": %d, \"id_resamples\": %d, "
            "\"id_err_rms\": %.6g, \"id_err_max\": %.6g",
            vs.est.id_sim_seconds, vs.est.id_updates, vs.est.id_resamples, vs.id_err_rms, vs.id_err_max);
      putchar('}');
    }
    puts("}");
  } else {
    mcp_report_text(stdout, &info, &res);
    if (p2)
      printf("hand-over at cycle %d: %s to %s (%s)\n", own.hand_cycle, pname, hname,
             res.cycles > own.hand_cycle ? "reached" : "not reached: the run ended before");
    if (held) {
      mcp_held_stats hs;
      mcp_held_stats_get(held, &hs);
      printf("held survival (%g s): %d cycles, none survived %d (%.3f), one %d\n", hs.horizon,
             hs.cycles, hs.none, hs.cycles ? (double)hs.none / hs.cycles : 0.0, hs.one);
    }
  }
  free(samples);
  free(plan_pts);
  free(plan_start);
  mcp_held_free(held);
  free(state);
  mcp_planner_stop(p);
  free(pbuf);
  mcp_planner_stop(p2);
  free(pbuf2);
  mcp_view_free(view);
  mcp_world_free(world);
  return 0;
}
