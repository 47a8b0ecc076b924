/* mcplan-bench: speed figures anyone can rerun. Ratios (real-time factors,
 * a planner's share of its cycle) travel between machines better than
 * milliseconds; both are printed. No test asserts these numbers: wall time
 * on a shared machine is noisy. `make callgrind` gives the deterministic
 * instruction counts instead. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "mcplan/opts.h"
#include "mcplan/planner.h"
#include "mcplan/portable.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"

/* A domain that times its inner domain's advance, so a planner's own
 * overhead (time in a cycle not spent simulating) can be measured without
 * touching planner code. */
typedef struct timed_domain {
  mcp_domain outer;
  const mcp_domain *inner;
  double seconds;
} timed_domain;

static int timed_advance(void *ctx, void *state, int action, double s,
                         mcp_features *acc) {
  timed_domain *t = ctx;
  double t0 = mcp_clock_monotonic_now(NULL);
  int rc = t->inner->advance(t->inner->ctx, state, action, s, acc);
  t->seconds += mcp_clock_monotonic_now(NULL) - t0;
  return rc;
}
static int timed_terminal(void *ctx, const void *s) {
  timed_domain *t = ctx;
  return t->inner->terminal(t->inner->ctx, s);
}
static void timed_perturb(void *ctx, void *s, const double *dv) {
  timed_domain *t = ctx;
  t->inner->perturb(t->inner->ctx, s, dv);
}
static void timed_observe(void *ctx, const void *s, mcp_obs *o) {
  timed_domain *t = ctx;
  t->inner->observe(t->inner->ctx, s, o);
}
static int timed_validate(void *ctx, const void *s) {
  timed_domain *t = ctx;
  return t->inner->validate ? t->inner->validate(t->inner->ctx, s) : MCP_OK;
}

static void timed_wrap(timed_domain *t, const mcp_domain *inner) {
  t->inner = inner;
  t->seconds = 0;
  t->outer = *inner;
  t->outer.ctx = t;
  t->outer.advance = timed_advance;
  t->outer.terminal = timed_terminal;
  t->outer.perturb = timed_perturb;
  t->outer.observe = timed_observe;
  t->outer.validate = timed_validate;
}

/* Cassie's planning figures: the planner's MJCF (--model; NULL = the
 * project's full model) and the terrain it plans on (--terrain). With a
 * model of its own the planner plans on it while the world walks the full
 * model, the state crossing through the portable state as over LCM. */
static const char *plan_model = NULL, *plan_terrain = "field";

static mcp_world *make_world_on(const char *domain, const char *terrain, uint64_t seed,
                                const char *model) {
  mcp_world_cfg wc = {domain, terrain, seed, model};
  char why[256];
  mcp_world *w = mcp_world_create(&wc, why, sizeof why);
  if (!w) fprintf(stderr, "mcplan-bench: %s\n", why);
  return w;
}

static mcp_world *make_world(const char *domain, const char *terrain, uint64_t seed) {
  return make_world_on(domain, terrain, seed, NULL);
}

/* Simulated seconds per wall second of the blind walker on flat ground. */
static double realtime_factor(const char *domain, double sim_seconds) {
  mcp_world *w = make_world(domain, "flat", 1);
  if (!w) return NAN;
  const mcp_domain *d = mcp_world_domain(w);
  void *state = mcp_buf_state(d);
  mcp_world_start(w, state);
  double simulated = 0, t0 = mcp_clock_monotonic_now(NULL);
  while (simulated < sim_seconds) {
    mcp_features f = {0};
    if (d->advance(d->ctx, state, d->default_action, d->cycle, &f)) break;
    simulated += f.time;
    if (f.terminal) mcp_world_start(w, state);
  }
  double wall = mcp_clock_monotonic_now(NULL) - t0;
  free(state);
  mcp_world_free(w);
  return simulated / wall;
}

/* One thread's share of the aggregate real-time factor: the blind walker
 * on flat ground in its own context for `sim_seconds`. */
typedef struct walk_job {
  mcp_world *w;
  void *ctx;
  const void *start; /* made once: making it uses the default context */
  double sim_seconds, simulated;
} walk_job;

static void *walk_thread(void *arg) {
  walk_job *j = arg;
  const mcp_domain *d = mcp_world_domain(j->w);
  void *state = mcp_buf_state(d);
  if (!state) return NULL;
  memcpy(state, j->start, d->state_size);
  while (j->simulated < j->sim_seconds) {
    mcp_features f = {0};
    if (d->advance(j->ctx, state, d->default_action, d->cycle, &f)) break;
    j->simulated += f.time;
    if (f.terminal) memcpy(state, j->start, d->state_size);
  }
  free(state);
  return NULL;
}

/* Simulated seconds per wall second of `threads` walkers at once, each in
 * its own context (the planner's worker contexts): the rate a planner
 * with that many threads can at best simulate at. */
static double realtime_factor_threads(const char *domain, int threads,
                                      double sim_seconds, double *per_cpu) {
  mcp_world *w = make_world_on(domain, "flat", 1, plan_model);
  if (!w || mcp_world_threads(w, threads) != MCP_OK) {
    mcp_world_free(w);
    return NAN;
  }
  const mcp_domain *d = mcp_world_domain(w);
  void *start = mcp_buf_state(d);
  if (!start) return NAN;
  mcp_world_start(w, start);
  walk_job job[MCP_MAX_THREADS];
  pthread_t tid[MCP_MAX_THREADS];
  for (int i = 0; i < threads; i++) {
    job[i].w = w;
    job[i].ctx = i == 0 || i > d->n_worker_ctx ? d->ctx : d->worker_ctx[i - 1];
    job[i].start = start;
    job[i].sim_seconds = sim_seconds / threads;
    job[i].simulated = 0;
  }
  double t0 = mcp_clock_monotonic_now(NULL);
  clock_t c0 = clock();
  int started = 0;
  for (int i = 1; i < threads; i++, started++)
    if (pthread_create(&tid[i], NULL, walk_thread, &job[i]) != 0) break;
  walk_thread(&job[0]);
  for (int i = 1; i <= started; i++) pthread_join(tid[i], NULL);
  double wall = mcp_clock_monotonic_now(NULL) - t0, simulated = 0;
  double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  for (int i = 0; i <= started; i++) simulated += job[i].simulated;
  /* On a shared machine wall time counts other people's work; CPU time
   * does not. */
  *per_cpu = cpu > 0 ? simulated / cpu : NAN;
  free(start);
  mcp_world_free(w);
  return simulated / wall;
}

typedef struct cycle_bench {
  double mean_ms, p99_ms, max_ms, overhead, sim_per_cycle;
  int cycles;
  double sim_per_cpu;  /* simulated s per process CPU s while planning */
  mcp_planner_mem mem; /* the planner's buffer for this configuration */
  /* Sums over the cycles of the stats' thread figures (cassie_cycles):
   * simulated s, the model's span, thread CPU s and its span, wall s. */
  double sim, span, cpu_t, span_cpu, wall;
  int batches;
  double p99_free_ms; /* p99 of the cycles' busiest-thread CPU, ms */
} cycle_bench;

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Wall time of planning cycles at the paper's defaults (3 s horizon, 30 s
 * budget) over `episodes` gap terrains, and the share of it spent outside
 * the simulator. */
static int cycle_time(const char *domain, mcp_planner_kind kind, int episodes,
                      double duration, cycle_bench *out) {
  static double ms[100000];
  int n = 0;
  double plan_wall = 0, sim_wall = 0, sim_total = 0;
  for (int e = 0; e < episodes; e++) {
    mcp_world *w = make_world(domain, strcmp(domain, "cassie") ? "gaps" : "course",
                              (uint64_t)e + 1);
    if (!w) return MCP_ERR_CONFIG;
    const mcp_domain *d = mcp_world_domain(w);
    timed_domain td;
    timed_wrap(&td, d);
    mcp_planner_cfg cfg;
    mcp_planner_cfg_default(&cfg, kind);
    cfg.blind_action = d->default_action;
    cfg.seed = (uint64_t)e + 1;
    size_t size = mcp_planner_size(&cfg, &td.outer);
    int rc = mcp_planner_memory(&cfg, &td.outer, &out->mem);
    if (rc) return rc;
    void *buf = mcp_buf_alloc(size);
    void *state = mcp_buf_state(d);
    mcp_planner *p = mcp_planner_init(&cfg, &td.outer, buf, size, NULL);
    if (!p) return MCP_ERR_SIZE;
    mcp_world_start(w, state);
    int action = d->default_action;
    mcp_features acc = {0};
    for (int c = 0; c < (int)(duration / d->cycle) && !acc.terminal; c++) {
      mcp_cycle_stats st;
      int next;
      double before = td.seconds, t0 = mcp_clock_monotonic_now(NULL);
      if ((rc = mcp_planner_plan(p, state, action, NULL, &next, &st))) return rc;
      double wall = mcp_clock_monotonic_now(NULL) - t0;
      plan_wall += wall;
      sim_wall += td.seconds - before;
      sim_total += st.sim_seconds;
      if (n < (int)(sizeof ms / sizeof ms[0])) ms[n++] = 1e3 * wall;
      if ((rc = d->advance(d->ctx, state, action, d->cycle, &acc))) return rc;
      action = next;
    }
    free(state);
    free(buf);
    mcp_world_free(w);
  }
  double sum = 0;
  for (int i = 0; i < n; i++) sum += ms[i];
  qsort(ms, (size_t)n, sizeof ms[0], cmp_double);
  out->cycles = n;
  out->mean_ms = n ? sum / n : NAN;
  out->p99_ms = n ? ms[(int)ceil(0.99 * n) - 1] : NAN;
  out->max_ms = n ? ms[n - 1] : NAN;
  out->overhead = plan_wall > 0 ? (plan_wall - sim_wall) / plan_wall : NAN;
  out->sim_per_cycle = n ? sim_total / n : NAN;
  return 0;
}

/* Wall time of MCDS planning cycles for Cassie on the obstacle field at
 * the paper's budget (30 s) and a 4.5 s horizon, with `threads` rollout
 * threads, walking the world with the chosen actions. sim_per_cycle over
 * the mean cycle is the planner's real-time factor. */
static int cassie_cycles(int threads, int cycles, cycle_bench *out) {
  static double ms[1000], free_ms[1000];
  /* w: what the planner plans on; truth: the world walked (the same
   * unless the planner has a model of its own). */
  mcp_world *w = make_world_on("cassie", plan_terrain, 1, plan_model);
  mcp_world *truth = plan_model ? make_world_on("cassie", plan_terrain, 1, NULL) : w;
  if (!w || !truth || mcp_world_threads(w, threads) != MCP_OK) return MCP_ERR_CONFIG;
  const mcp_domain *d = mcp_world_domain(w), *dt = mcp_world_domain(truth);
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, MCP_PLANNER_MCDS);
  cfg.horizon = 4.5;
  cfg.threads = threads;
  cfg.blind_action = d->default_action;
  size_t size = mcp_planner_size(&cfg, d);
  int rc = mcp_planner_memory(&cfg, d, &out->mem);
  if (rc) return rc;
  void *buf = mcp_buf_alloc(size);
  void *state = mcp_buf_state(dt);
  void *pstate = mcp_buf_state(d);
  mcp_planner *p = buf ? mcp_planner_init(&cfg, d, buf, size, NULL) : NULL;
  if (!p || !state || !pstate) return MCP_ERR_SIZE;
  mcp_world_start(truth, state);
  int action = d->default_action, n = 0;
  double sum = 0, sim = 0, cpu = 0;
  out->sim = out->span = out->cpu_t = out->span_cpu = out->wall = 0;
  out->batches = 0;
  mcp_features acc = {0};
  for (int c = 0; c < cycles && c < 1000 && !acc.terminal; c++) {
    mcp_cycle_stats st;
    int next;
    if (w != truth) {
      mcp_portable port;
      if ((rc = mcp_world_export(truth, state, &port)) ||
          (rc = mcp_world_import(w, &port, pstate)))
        return rc;
    } else {
      memcpy(pstate, state, d->state_size);
    }
    double t0 = mcp_clock_monotonic_now(NULL);
    clock_t c0 = clock();
    if ((rc = mcp_planner_plan(p, pstate, action, NULL, &next, &st))) return rc;
    ms[n] = 1e3 * (mcp_clock_monotonic_now(NULL) - t0);
    cpu += (double)(clock() - c0) / CLOCKS_PER_SEC;
    sum += ms[n++];
    sim += st.sim_seconds;
    out->span += st.span_seconds;
    out->cpu_t += st.cpu_seconds;
    out->span_cpu += st.span_cpu_seconds;
    free_ms[n - 1] = 1e3 * st.span_cpu_seconds;
    out->batches += st.batches;
    if ((rc = dt->advance(dt->ctx, state, action, dt->cycle, &acc))) return rc;
    action = next;
  }
  qsort(ms, (size_t)n, sizeof ms[0], cmp_double);
  qsort(free_ms, (size_t)n, sizeof free_ms[0], cmp_double);
  out->cycles = n;
  out->mean_ms = n ? sum / n : NAN;
  out->p99_ms = n ? ms[(int)ceil(0.99 * n) - 1] : NAN;
  out->max_ms = n ? ms[n - 1] : NAN;
  out->p99_free_ms = n ? free_ms[(int)ceil(0.99 * n) - 1] : NAN;
  out->overhead = NAN;
  out->sim_per_cycle = n ? sim / n : NAN;
  out->sim_per_cpu = cpu > 0 ? sim / cpu : NAN;
  out->sim = sim;
  out->wall = 1e-3 * sum;
  mcp_planner_stop(p);
  free(state);
  free(pstate);
  free(buf);
  if (truth != w) mcp_world_free(truth);
  mcp_world_free(w);
  return 0;
}

/* For callgrind: a fixed number of planning cycles and nothing else worth
 * counting; run with --toggle-collect=mcp_planner_plan. */
static int callgrind_cycles(const char *domain, mcp_planner_kind kind, int cycles) {
  mcp_world *w = make_world(domain, strcmp(domain, "cassie") ? "gaps" : "course", 1);
  if (!w) return 2;
  const mcp_domain *d = mcp_world_domain(w);
  mcp_planner_cfg cfg;
  mcp_planner_cfg_default(&cfg, kind);
  cfg.blind_action = d->default_action;
  size_t size = mcp_planner_size(&cfg, d);
  void *buf = mcp_buf_alloc(size);
  void *state = mcp_buf_state(d);
  mcp_planner *p = mcp_planner_init(&cfg, d, buf, size, NULL);
  if (!p) return 2;
  mcp_world_start(w, state);
  int action = d->default_action;
  double sim = 0;
  for (int c = 0; c < cycles; c++) {
    mcp_cycle_stats st;
    int next;
    if (mcp_planner_plan(p, state, action, NULL, &next, &st)) return 1;
    sim += st.sim_seconds;
    mcp_features acc = {0};
    d->advance(d->ctx, state, action, d->cycle, &acc);
    action = next;
  }
  printf("%s %s cycles %d simulated_seconds %.6f\n", domain, mcp_planner_name(kind),
         cycles, sim);
  free(state);
  free(buf);
  mcp_world_free(w);
  return 0;
}

int main(int argc, char **argv) {
  if (mcp_opts_version_asked(argc, argv)) return mcp_opts_print_version(stdout, "mcplan-bench");
  mcp_world_use(mcp_world_kinds_cassie()); /* --domain: every kind linked */
  int json = 0, quick = 0, cg_cycles = 0, cassie = 0;
  const char *cg_planner = NULL, *domain = "biped2d";
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--json")) json = 1;
    else if (!strcmp(argv[i], "--quick")) quick = 1;
    else if (!strcmp(argv[i], "--cassie")) cassie = 1;
    else if (!strcmp(argv[i], "--domain") && i + 1 < argc) domain = argv[++i];
    else if (!strcmp(argv[i], "--model") && i + 1 < argc) plan_model = argv[++i], cassie = 1;
    else if (!strcmp(argv[i], "--terrain") && i + 1 < argc) plan_terrain = argv[++i];
    else if (!strcmp(argv[i], "--callgrind") && i + 2 < argc) {
      cg_planner = argv[++i];
      long k;
      if (mcp_opts_int(argv[++i], 1, 100000, &k)) {
        fprintf(stderr, "mcplan-bench: --callgrind PLANNER CYCLES\n");
        return 2;
      }
      cg_cycles = (int)k;
    } else {
      fprintf(stderr,
              "usage: mcplan-bench [--json] [--quick] [--cassie] [--domain D] "
              "[--model FILE] [--terrain T] [--callgrind uct|mcds CYCLES]\n"
              "  --model FILE  Cassie: the planner plans on this MJCF while the world\n"
              "                walks the project's full model (e.g. models/cassie-plan.xml)\n"
              "  --terrain T   Cassie's planning terrain: course|field|weave (field)\n");
      return 2;
    }
  }
  if (cg_planner) {
    int k = mcp_planner_parse(cg_planner);
    if (k < 0) {
      fprintf(stderr, "mcplan-bench: unknown planner '%s'\n", cg_planner);
      return 2;
    }
    return callgrind_cycles(domain, (mcp_planner_kind)k, cg_cycles);
  }

  double rtf = realtime_factor("biped2d", quick ? 60 : 600);
  cycle_bench uct, mcds;
  int episodes = quick ? 1 : 3;
  double duration = quick ? 6 : 30;
  if (cycle_time("biped2d", MCP_PLANNER_UCT, episodes, duration, &uct) ||
      cycle_time("biped2d", MCP_PLANNER_MCDS, episodes, duration, &mcds)) {
    fprintf(stderr, "mcplan-bench: planning failed\n");
    return 1;
  }
  double overhead = fmax(uct.overhead, mcds.overhead);
  /* Cassie only on request (--cassie, or --domain cassie): it takes
   * tens of seconds where the biped figures take a few. */
  cassie |= !strcmp(domain, "cassie");
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  int all = cores < 1 ? 1 : cores > MCP_MAX_THREADS ? MCP_MAX_THREADS
                                                    : (int)cores;
  double cas1 = NAN, casn = NAN, cpu1 = NAN, cpun = NAN;
  cycle_bench cas = {NAN, NAN, NAN, NAN, NAN, 0, NAN, {0}, NAN, NAN, NAN, NAN, NAN, 0, NAN},
              cas_one = cas;
  if (cassie) {
    cas1 = realtime_factor_threads("cassie", 1, quick ? 10 : 60, &cpu1);
    casn = realtime_factor_threads("cassie", all, all * (quick ? 10 : 60), &cpun);
    if (cassie_cycles(all, quick ? 3 : 20, &cas) ||
        cassie_cycles(1, quick ? 3 : 20, &cas_one)) {
      fprintf(stderr, "mcplan-bench: cassie planning failed\n");
      return 1;
    }
  }
  /* How the threads were used (see mcp_cycle_stats): the batch model's
   * efficiency (load-free, deterministic), the measured one from thread
   * CPU times, the real-time factor with a free core per thread (the
   * busiest thread's CPU is the wall time then) and the share of the wall
   * time the threads ran (low when other jobs hold the cores). */
  double eff_model = cas.sim / (all * cas.span);
  double eff_cpu = cas.cpu_t / (all * cas.span_cpu);
  double free1 = cas_one.sim / cas_one.span_cpu, freen = cas.sim / cas.span_cpu;
  double busy = cas.cpu_t / (all * cas.wall), busy1 = cas_one.cpu_t / cas_one.wall;
  if (json) {
    printf(
        "{\"biped2d_realtime_factor\": %.1f, "
        "\"uct_cycle_ms_mean\": %.3f, \"uct_cycle_ms_p99\": %.3f, \"uct_cycle_ms_max\": %.3f, "
        "\"mcds_cycle_ms_mean\": %.3f, \"mcds_cycle_ms_p99\": %.3f, \"mcds_cycle_ms_max\": %.3f, "
        "\"uct_overhead_fraction\": %.4f, \"mcds_overhead_fraction\": %.4f, "
        "\"planner_overhead_fraction\": %.4f, \"cycles_timed\": %d",
        rtf, uct.mean_ms, uct.p99_ms, uct.max_ms, mcds.mean_ms, mcds.p99_ms,
        mcds.max_ms, uct.overhead, mcds.overhead, overhead, uct.cycles + mcds.cycles);
    printf(
        ", \"uct_buffer_bytes\": %zu, \"uct_pool_nodes\": %d, \"uct_state_arena_bytes\": %zu"
        ", \"mcds_buffer_bytes\": %zu, \"mcds_pool_nodes\": %d, \"mcds_state_arena_bytes\": %zu",
        uct.mem.buffer_bytes, uct.mem.pool_nodes, uct.mem.arena_bytes,
        mcds.mem.buffer_bytes, mcds.mem.pool_nodes, mcds.mem.arena_bytes);
    if (cassie)
      printf(
          ", \"cassie_realtime_factor_1thread\": %.1f, "
          "\"cassie_realtime_factor_all_threads\": %.1f, \"cassie_threads\": %d, "
          "\"cassie_sim_per_cpu_second_1thread\": %.1f, "
          "\"cassie_sim_per_cpu_second_all_threads\": %.1f, "
          "\"cassie_mcds_cycle_ms_mean\": %.1f, \"cassie_mcds_cycle_ms_p99\": %.1f, "
          "\"cassie_mcds_cycle_ms_max\": %.1f, \"cassie_cycles_timed\": %d, "
          "\"cassie_mcds_cycle_ms_mean_1thread\": %.1f, "
          "\"cassie_mcds_realtime_factor_1thread\": %.1f, "
          "\"cassie_mcds_realtime_factor_all_threads\": %.1f, "
          "\"cassie_mcds_speedup\": %.3f, \"cassie_parallel_efficiency\": %.3f, "
          "\"cassie_mcds_sim_per_cpu_second_1thread\": %.1f, "
          "\"cassie_mcds_sim_per_cpu_second_all_threads\": %.1f",
          cas1, casn, all, cpu1, cpun, cas.mean_ms, cas.p99_ms, cas.max_ms, cas.cycles,
          cas_one.mean_ms, 1e3 * cas_one.sim_per_cycle / cas_one.mean_ms,
          1e3 * cas.sim_per_cycle / cas.mean_ms,
          (cas.sim_per_cycle / cas.mean_ms) / (cas_one.sim_per_cycle / cas_one.mean_ms),
          (cas.sim_per_cycle / cas.mean_ms) / (cas_one.sim_per_cycle / cas_one.mean_ms) / all,
          cas_one.sim_per_cpu, cas.sim_per_cpu);
    if (cassie)
      printf(
          ", \"cassie_mcds_batches_per_cycle\": %.2f, "
          "\"cassie_mcds_batch_efficiency\": %.3f, "
          "\"cassie_mcds_thread_cpu_efficiency\": %.3f, "
          "\"cassie_mcds_realtime_factor_free_cores_1thread\": %.1f, "
          "\"cassie_mcds_realtime_factor_free_cores_all_threads\": %.1f, "
          "\"cassie_mcds_speedup_free_cores\": %.3f, "
          "\"cassie_mcds_cycle_ms_mean_free_cores\": %.1f, "
          "\"cassie_mcds_cycle_ms_p99_free_cores\": %.1f, "
          "\"cassie_mcds_busy_fraction_1thread\": %.3f, "
          "\"cassie_mcds_busy_fraction_all_threads\": %.3f",
          (double)cas.batches / cas.cycles, eff_model, eff_cpu, free1, freen,
          freen / free1, 1e3 * cas.span_cpu / cas.cycles, cas.p99_free_ms, busy1, busy);
    if (cassie)
      printf(", \"cassie_plan_model\": \"%s\", \"cassie_plan_terrain\": \"%s\"",
             plan_model ? plan_model : "(the world's)", plan_terrain);
    if (cassie)
      printf(
          ", \"cassie_mcds_buffer_bytes\": %zu, \"cassie_mcds_pool_nodes\": %d, "
          "\"cassie_mcds_state_arena_bytes\": %zu",
          cas.mem.buffer_bytes, cas.mem.pool_nodes, cas.mem.arena_bytes);
    printf("}\n");
  } else {
    printf(
        "biped2d simulation, blind walk on flat ground, one core:\n"
        "  real-time factor %.0fx (simulated seconds per wall second; target >= 2000x)\n",
        rtf);
    printf("planning cycle at the paper's defaults (3 s horizon, 30 s budget), gap terrain:\n");
    const cycle_bench *b[2] = {&uct, &mcds};
    const char *nm[2] = {"uct", "mcds"};
    for (int k = 0; k < 2; k++)
      printf(
          "  %-4s %4d cycles: %.2f ms mean, %.2f ms p99, %.2f ms max; "
          "%.1f simulated s a cycle; planner's own share %.2f %%\n",
          nm[k], b[k]->cycles, b[k]->mean_ms, b[k]->p99_ms, b[k]->max_ms,
          b[k]->sim_per_cycle, 100 * b[k]->overhead);
    printf("  targets: p99 < 30 ms (10x faster than the 0.3 s cycle), planner share < 5 %%\n");
    for (int k = 0; k < 2; k++)
      printf("  %-4s memory: %zu bytes of buffer, %d pool nodes, %zu bytes of state arena\n",
             nm[k], b[k]->mem.buffer_bytes, b[k]->mem.pool_nodes, b[k]->mem.arena_bytes);
    if (cassie) {
      printf("cassie planner model: %s (the world walks the project's full model)\n",
             plan_model ? plan_model : "the world's own");
      printf(
          "cassie simulation, blind walk on flat ground:\n"
          "  real-time factor %.1fx on one thread, %.1fx over %d threads at once\n"
          "  (the paper's budget, 30 s per 0.3 s cycle, needs 100x)\n"
          "  per CPU second (blind to other load): %.1fx on one thread, %.1fx per "
          "thread over %d\n",
          cas1, casn, all, cpu1, cpun, all);
      printf(
          "cassie planning cycle, mcds, 4.5 s horizon, 30 s budget, %s, %d threads:\n"
          "  %d cycles: %.0f ms mean, %.0f ms p99, %.0f ms max; %.1f simulated s a cycle\n",
          plan_terrain, all, cas.cycles, cas.mean_ms, cas.p99_ms, cas.max_ms, cas.sim_per_cycle);
      double r1 = 1e3 * cas_one.sim_per_cycle / cas_one.mean_ms;
      double rn = 1e3 * cas.sim_per_cycle / cas.mean_ms;
      printf(
          "  planning real-time factor (simulated s per wall s): %.1fx on 1 thread "
          "(%.0f ms a cycle), %.1fx on %d; ratio %.2f, parallel efficiency %.0f %%\n",
          r1, cas_one.mean_ms, rn, all, rn / r1, 100 * rn / r1 / all);
      printf(
          "  per process CPU second (blind to other load): %.1f simulated s on 1 thread, "
          "%.1f on %d\n",
          cas_one.sim_per_cpu, cas.sim_per_cpu, all);
      printf(
          "  threads: %.1f batches a cycle; efficiency %.0f %% by the batch model, "
          "%.0f %% by thread CPU time;\n"
          "  with a free core per thread %.1fx on 1 thread, %.1fx on %d (ratio %.2f), "
          "cycles %.0f ms mean, %.0f ms p99;\n"
          "  the threads ran %.0f %% (1 thread) and %.0f %% (%d) of the wall time\n",
          (double)cas.batches / cas.cycles, 100 * eff_model, 100 * eff_cpu, free1, freen,
          all, freen / free1, 1e3 * cas.span_cpu / cas.cycles, cas.p99_free_ms,
          100 * busy1, 100 * busy, all);
      printf("  memory: %zu bytes of buffer, %d pool nodes, %zu bytes of state arena\n",
             cas.mem.buffer_bytes, cas.mem.pool_nodes, cas.mem.arena_bytes);
    }
  }
  return 0;
}
