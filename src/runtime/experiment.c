/* Experiments: the grid, per-trial seeds, shards, and the run with worker
 * processes appending rows to one results file. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS for the workers' shared counter */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mcplan/experiment.h"
#include "mcplan/opts.h"
#include "mcplan/runtime.h"

/* Seed streams of a trial: the terrain and the run (planner + noise). */
enum { STREAM_TERRAIN = 1, STREAM_RUN = 2 };

void mcp_exp_spec_default(mcp_exp_spec *s) {
  memset(s, 0, sizeof *s);
  s->domain = "biped2d";
  s->n_planners = 1;
  s->planners[0] = MCP_PLANNER_BLIND;
  s->n_horizons = 1;
  s->horizons[0] = 3.0;
  s->n_budgets = 1;
  s->budgets[0] = 30.0;
  s->n_noises = 1;
  s->noises[0] = 0.0;
  s->n_terrains = 1;
  s->terrains[0] = NULL; /* the domain's default */
  s->trials = 10;
  s->seed = 1;
  s->duration = 30.0;
  s->shard_n = 1;
  s->jobs = 1;
  s->progress = 1;
}

void mcp_exp_trial_seeds(uint64_t base, long trial, uint64_t *terrain_seed,
                         uint64_t *seed) {
  uint64_t t = mcp_rng_derive(base, (uint64_t)trial);
  *terrain_seed = mcp_rng_derive(t, STREAM_TERRAIN);
  *seed = mcp_rng_derive(t, STREAM_RUN);
}

int mcp_exp_shard_has(long u, int k, int n) {
  return n > 0 && u >= 0 && u % n == k;
}

static int name_valid(const char *s) {
  size_t n = s ? strlen(s) : 0;
  if (n == 0 || n >= MCP_EXP_NAME) return 0;
  for (size_t k = 0; k < n; k++) {
    char c = s[k];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
          (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return 0;
  }
  return 1;
}

long mcp_exp_configs(const mcp_exp_spec *s, mcp_exp_config **out, char *why,
                     size_t wn) {
  *out = NULL;
  const struct { const char *flag; int n; } lists[] = {
      {"--planner", s->n_planners}, {"--horizon", s->n_horizons},
      {"--budget", s->n_budgets},   {"--noise", s->n_noises},
      {"--terrain", s->n_terrains}};
  for (size_t k = 0; k < sizeof lists / sizeof lists[0]; k++)
    if (lists[k].n < 1 || lists[k].n > MCP_EXP_MAX_LIST) {
      snprintf(why, wn, "%s: needs 1 to %d values", lists[k].flag,
               MCP_EXP_MAX_LIST);
      return -1;
    }
  if (s->n_cps < 0 || s->n_cps > MCP_EXP_MAX_LIST) {
    snprintf(why, wn, "--cp: at most %d values", MCP_EXP_MAX_LIST);
    return -1;
  }
  if (!name_valid(s->domain)) {
    snprintf(why, wn, "bad domain name '%s'", s->domain ? s->domain : "");
    return -1;
  }
  for (int t = 0; t < s->n_terrains; t++)
    if (!name_valid(s->terrains[t])) {
      snprintf(why, wn, "bad terrain name '%s'",
               s->terrains[t] ? s->terrains[t] : "");
      return -1;
    }
  for (int p = 0; p < s->n_planners; p++)
    if ((int)s->planners[p] < 0 || s->planners[p] >= MCP_PLANNER__COUNT) {
      snprintf(why, wn, "unknown planner %d", (int)s->planners[p]);
      return -1;
    }
  if (!(s->duration > 0) || !isfinite(s->duration)) {
    snprintf(why, wn, "--duration must be > 0");
    return -1;
  }
  size_t cap = (size_t)s->n_terrains * (size_t)s->n_noises *
               (size_t)s->n_planners * (size_t)s->n_horizons *
               (size_t)s->n_budgets * (size_t)(s->n_cps ? s->n_cps : 1);
  mcp_exp_config *c = calloc(cap, sizeof *c);
  if (!c) {
    snprintf(why, wn, "out of memory");
    return -1;
  }
  long n = 0;
  for (int t = 0; t < s->n_terrains; t++)
    for (int z = 0; z < s->n_noises; z++)
      for (int p = 0; p < s->n_planners; p++) {
        mcp_planner_kind kind = s->planners[p];
        int blind = kind == MCP_PLANNER_BLIND;
        mcp_planner_cfg def;
        mcp_planner_cfg_default(&def, kind);
        int nh = blind ? 1 : s->n_horizons, nb = blind ? 1 : s->n_budgets;
        int nc = blind || !s->n_cps ? 1 : s->n_cps;
        for (int h = 0; h < nh; h++)
          for (int b = 0; b < nb; b++)
            for (int k = 0; k < nc; k++) {
              mcp_exp_config x;
              memset(&x, 0, sizeof x);
              snprintf(x.domain, sizeof x.domain, "%s", s->domain);
              snprintf(x.terrain, sizeof x.terrain, "%s", s->terrains[t]);
              x.planner = kind;
              x.no_seed = kind == MCP_PLANNER_MCDS && s->planner_no_seed[p];
              x.noise = s->noises[z];
              x.duration = s->duration;
              if (!blind) {
                x.horizon = s->horizons[h];
                x.budget = s->budgets[b];
                x.cp = s->n_cps ? s->cps[k] : def.cp;
              }
              /* A value repeated in a list would run twice under one key. */
              int dup = 0;
              for (long j = 0; j < n && !dup; j++)
                dup = mcp_exp_config_eq(&c[j], &x);
              if (!dup) c[n++] = x;
            }
      }
  *out = c;
  return n;
}

/* One process's reusable world, planner workspace and state. */
typedef struct runner {
  const mcp_exp_spec *spec;
  mcp_world *world;
  char terrain[MCP_EXP_NAME];
  uint64_t terrain_seed;
  void *pbuf, *state;
  size_t pcap, scap;
} runner;

static void runner_free(runner *r) {
  mcp_world_destroy(r->world);
  free(r->pbuf);
  free(r->state);
  memset(r, 0, sizeof *r);
}

/* A buffer of at least `need` bytes, 64-aligned, grown only when short. */
static void *grow(void **buf, size_t *cap, size_t need) {
  if (need <= *cap && *buf) return *buf;
  free(*buf);
  size_t sz = (need + 63) / 64 * 64;
  *buf = aligned_alloc(64, sz ? sz : 64);
  *cap = *buf ? sz : 0;
  return *buf;
}

/* The world (reused when it is the same) and a planner for configuration
 * `c` under trial seeds (ts, seed); `o` receives the episode settings. */
static int runner_prepare(runner *r, const mcp_exp_config *c, uint64_t ts,
                          uint64_t seed, mcp_opts *o, mcp_planner **out,
                          char *why, size_t wn) {
  mcp_opts_default(o);
  o->world.domain = c->domain;
  o->world.terrain = c->terrain;
  o->world.terrain_seed = ts;
  o->world.model = r->spec->model;
  /* Trials of one terrain are adjacent units: build its world once. */
  if (!r->world || strcmp(r->terrain, c->terrain) || r->terrain_seed != ts) {
    mcp_world_destroy(r->world);
    r->world = mcp_world_create(&o->world, why, wn);
    if (!r->world) return MCP_ERR_CONFIG;
    snprintf(r->terrain, sizeof r->terrain, "%s", c->terrain);
    r->terrain_seed = ts;
  }
  const mcp_domain *dom = mcp_world_domain(r->world);
  mcp_planner_cfg_default(&o->planner, c->planner);
  if (c->planner != MCP_PLANNER_BLIND) {
    o->planner.horizon = c->horizon;
    o->planner.budget = c->budget;
    o->planner.cp = c->cp;
    o->planner.no_seed = c->no_seed;
  }
  o->episode.duration = c->duration;
  o->episode.noise = c->noise;
  o->seed = seed;
  if (mcp_opts_resolve(o, dom, why, wn)) return MCP_ERR_CONFIG;

  size_t psize = mcp_planner_size(&o->planner, dom);
  if (!grow(&r->pbuf, &r->pcap, psize) ||
      !grow(&r->state, &r->scap, dom->state_size)) {
    snprintf(why, wn, "out of memory");
    return MCP_ERR_SIZE;
  }
  int err = 0;
  *out = mcp_planner_init(&o->planner, dom, r->pbuf, r->pcap, &err);
  if (!*out) {
    char reason[256];
    if (!err || err == MCP_ERR_CONFIG)
      mcp_opts_planner_why(&o->planner, dom, reason, sizeof reason);
    else
      snprintf(reason, sizeof reason, "%s", mcp_strerror(err));
    snprintf(why, wn, "%s with horizon %g, budget %g, cp %g: %s",
             mcp_exp_planner_name(c), c->horizon, c->budget, c->cp, reason);
    return err ? err : MCP_ERR_CONFIG;
  }
  return MCP_OK;
}

static int runner_trial(runner *r, const mcp_exp_config *c, long trial,
                        mcp_exp_row *row, char *why, size_t wn) {
  memset(row, 0, sizeof *row);
  row->cfg = *c;
  row->trial = trial;
  mcp_exp_trial_seeds(r->spec->seed, trial, &row->terrain_seed, &row->seed);
  mcp_opts o;
  mcp_planner *p;
  int rc = runner_prepare(r, c, row->terrain_seed, row->seed, &o, &p, why, wn);
  if (rc) return rc;
  mcp_episode_result res;
  rc = mcp_episode_run(&o.episode, r->world, p, r->state, NULL, NULL, NULL,
                       &res);
  if (rc) {
    snprintf(why, wn, "trial %ld: episode failed: %s", trial,
             mcp_strerror(rc));
    return rc;
  }
  row->success = res.success;
  row->fell_at = res.fell_at >= 0 ? res.fell_at : NAN;
  /* A row is success xor fell_at; an episode cut short without a fall
   * (it cannot happen today) would be a fall at its end. */
  if (!res.success && isnan(row->fell_at)) row->fell_at = res.duration;
  row->rms_velocity_error = res.rms_velocity_error;
  row->distance = res.distance;
  row->cycles = res.cycles;
  row->sim_mean = res.sim_seconds_per_cycle_mean;
  row->sim_max = res.sim_seconds_per_cycle_max;
  row->rollouts_mean = res.rollouts_per_cycle_mean;
  row->wall_ms_mean = res.wall_ms_per_cycle_mean;
  row->wall_ms_max = res.wall_ms_per_cycle_max;
  return MCP_OK;
}

int mcp_exp_run_trial(const mcp_exp_spec *s, const mcp_exp_config *c,
                      long trial, mcp_exp_row *row, char *why, size_t wn) {
  runner r;
  memset(&r, 0, sizeof r);
  r.spec = s;
  int rc = runner_trial(&r, c, trial, row, why, wn);
  runner_free(&r);
  return rc;
}

static void fmt_time(char *buf, size_t n, double s) {
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, n, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
  else
    snprintf(buf, n, "%lds", t);
}

typedef struct progress {
  int on, tty;
  long done, total, earlier;
  double t0, last;
} progress;

static void progress_show(progress *pg, int final) {
  if (!pg->on || (!final && pg->total == 0)) return;
  if (pg->total == 0) {
    fprintf(stderr, "mcplan-experiment: nothing to run (%ld trials done before)\n",
            pg->earlier);
    return;
  }
  double now = mcp_clock_monotonic_now(NULL);
  /* A log file gets a line every 30 s, a terminal a live line. */
  if (!final && !pg->tty && now - pg->last < 30.0) return;
  pg->last = now;
  char el[32], eta[32];
  fmt_time(el, sizeof el, now - pg->t0);
  if (pg->done > 0 && pg->done < pg->total)
    fmt_time(eta, sizeof eta,
             (now - pg->t0) / (double)pg->done * (double)(pg->total - pg->done));
  else
    snprintf(eta, sizeof eta, pg->done ? "0s" : "?");
  fprintf(stderr, "%smcplan-experiment: %ld/%ld trials", pg->tty ? "\r" : "",
          pg->done, pg->total);
  if (pg->earlier) fprintf(stderr, " (+%ld done before)", pg->earlier);
  fprintf(stderr, ", %s elapsed, about %s left%s", el, eta,
          pg->tty ? "\033[K" : "\n");
  if (final && pg->tty) fputc('\n', stderr);
  fflush(stderr);
}

typedef struct sink {
  FILE *out;
  progress *pg;
} sink;

static int sink_line(sink *k, const char *line) {
  if (fputs(line, k->out) < 0 || fflush(k->out)) return -1;
  k->pg->done++;
  progress_show(k->pg, 0);
  return 0;
}

/* Workers share one counter (the next pending unit to take) and an abort
 * flag, in memory mapped before fork. */
typedef struct shared {
  atomic_long next;
  atomic_int abort;
} shared;

static int run_workers(const mcp_exp_spec *s, const mcp_exp_config *cfgs,
                       long n_cfg, const long *pending, long n_pending,
                       sink *k) {
  int jobs = s->jobs < n_pending ? s->jobs : (int)n_pending;
  shared *sh = mmap(NULL, sizeof *sh, PROT_READ | PROT_WRITE,
                    MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (sh == MAP_FAILED) {
    fprintf(stderr, "mcplan-experiment: mmap: %s\n", strerror(errno));
    return 1;
  }
  atomic_init(&sh->next, 0);
  atomic_init(&sh->abort, 0);
  int fds[2];
  if (pipe(fds)) {
    fprintf(stderr, "mcplan-experiment: pipe: %s\n", strerror(errno));
    munmap(sh, sizeof *sh);
    return 1;
  }
  fflush(NULL);
  pid_t pids[256];
  int started = 0, failed = 0;
  for (int w = 0; w < jobs; w++) {
    pid_t pid = fork();
    if (pid < 0) {
      fprintf(stderr, "mcplan-experiment: fork: %s\n", strerror(errno));
      atomic_store(&sh->abort, 1);
      failed = 1;
      break;
    }
    if (pid == 0) {
      close(fds[0]);
      runner r;
      memset(&r, 0, sizeof r);
      r.spec = s;
      int code = 0;
      for (;;) {
        long q = atomic_fetch_add(&sh->next, 1);
        if (q >= n_pending || atomic_load(&sh->abort)) break;
        long u = pending[q];
        mcp_exp_row row;
        char why[256], line[MCP_EXP_LINE];
        int len = -1;
        if (runner_trial(&r, &cfgs[u % n_cfg], u / n_cfg, &row, why,
                         sizeof why) == MCP_OK)
          len = mcp_exp_row_format(&row, line, sizeof line);
        else
          fprintf(stderr, "mcplan-experiment: %s\n", why);
        /* One write of less than PIPE_BUF bytes: rows never interleave. */
        if (len < 0 || write(fds[1], line, (size_t)len) != (ssize_t)len) {
          atomic_store(&sh->abort, 1);
          code = 1;
          break;
        }
      }
      runner_free(&r);
      _exit(code);
    }
    pids[started++] = pid;
  }
  close(fds[1]);
  /* Rows arrive whole; split the stream at newlines. */
  char buf[8192];
  size_t have = 0;
  for (;;) {
    ssize_t got = read(fds[0], buf + have, sizeof buf - 1 - have);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    have += (size_t)got;
    buf[have] = '\0';
    char *p = buf, *nl;
    while ((nl = strchr(p, '\n'))) {
      char save = nl[1];
      nl[1] = '\0';
      if (!failed && sink_line(k, p)) {
        fprintf(stderr, "mcplan-experiment: cannot append to %s: %s\n",
                s->out, strerror(errno));
        atomic_store(&sh->abort, 1);
        failed = 1;
      }
      nl[1] = save;
      p = nl + 1;
    }
    have = (size_t)(buf + have - p);
    memmove(buf, p, have);
  }
  close(fds[0]);
  for (int w = 0; w < started; w++) {
    int st;
    while (waitpid(pids[w], &st, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) failed = 1;
  }
  munmap(sh, sizeof *sh);
  return failed;
}

static int run_inline(const mcp_exp_spec *s, const mcp_exp_config *cfgs,
                      long n_cfg, const long *pending, long n_pending,
                      sink *k) {
  runner r;
  memset(&r, 0, sizeof r);
  r.spec = s;
  int failed = 0;
  for (long q = 0; q < n_pending && !failed; q++) {
    long u = pending[q];
    mcp_exp_row row;
    char why[256], line[MCP_EXP_LINE];
    if (runner_trial(&r, &cfgs[u % n_cfg], u / n_cfg, &row, why, sizeof why)) {
      fprintf(stderr, "mcplan-experiment: %s\n", why);
      failed = 1;
    } else if (mcp_exp_row_format(&row, line, sizeof line) < 0 ||
               sink_line(k, line)) {
      fprintf(stderr, "mcplan-experiment: cannot append to %s: %s\n", s->out,
              strerror(errno));
      failed = 1;
    }
  }
  runner_free(&r);
  return failed;
}

static int summarize_to(const mcp_exp_spec *s, const mcp_exp_rows *rows) {
  mcp_exp_summary *sum;
  long m = mcp_exp_summarize(rows, &sum);
  if (m < 0) return 1;
  int rc = 0;
  mcp_exp_summary_print(stdout, sum, m);
  const char *paths[2] = {s->summary_csv, s->summary_md};
  for (int k = 0; k < 2; k++) {
    if (!paths[k]) continue;
    FILE *f = fopen(paths[k], "w");
    if (!f) {
      fprintf(stderr, "mcplan-experiment: cannot write %s: %s\n", paths[k],
              strerror(errno));
      rc = 1;
      continue;
    }
    if (k == 0) mcp_exp_summary_csv(f, sum, m);
    else mcp_exp_summary_md(f, sum, m);
    if (fclose(f)) rc = 1;
  }
  free(sum);
  return rc;
}

int mcp_exp_report(const mcp_exp_spec *s, const char *path) {
  mcp_exp_rows rows = {0};
  long partial;
  char why[512];
  if (mcp_exp_load(path, &rows, &partial, why, sizeof why)) {
    fprintf(stderr, "mcplan-experiment: %s\n", why);
    mcp_exp_rows_free(&rows);
    return 2;
  }
  if (partial >= 0)
    fprintf(stderr, "mcplan-experiment: %s: ignoring a cut-off last line\n",
            path);
  long dup = mcp_exp_rows_sort(&rows);
  if (dup >= 0) {
    fprintf(stderr, "mcplan-experiment: %s: trial %ld appears twice\n", path,
            rows.v[dup].trial);
    mcp_exp_rows_free(&rows);
    return 2;
  }
  int rc = summarize_to(s, &rows);
  mcp_exp_rows_free(&rows);
  return rc;
}

/* Check the results file before anything runs: nothing is written to it
 * unless it is absent, empty, or a valid file being resumed. Fills the
 * rows already there. Returns 0 or 2. */
static int check_out(const mcp_exp_spec *s, mcp_exp_rows *done, int *fresh) {
  char why[512];
  struct stat st;
  *fresh = 1;
  if (stat(s->out, &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      fprintf(stderr, "mcplan-experiment: %s is not a regular file\n", s->out);
      return 2;
    }
    if (st.st_size > 0 && !s->resume) {
      fprintf(stderr,
              "mcplan-experiment: %s already holds results: pass --resume to "
              "carry on, or choose another --out (results are never "
              "overwritten)\n",
              s->out);
      return 2;
    }
    *fresh = st.st_size == 0;
  }
  if (*fresh) return 0;
  long partial;
  if (mcp_exp_load(s->out, done, &partial, why, sizeof why)) {
    fprintf(stderr, "mcplan-experiment: %s (file left as it is)\n", why);
    return 2;
  }
  long dup = mcp_exp_rows_sort(done);
  if (dup >= 0) {
    fprintf(stderr,
            "mcplan-experiment: %s: trial %ld of one configuration appears "
            "twice (file left as it is)\n",
            s->out, done->v[dup].trial);
    return 2;
  }
  for (size_t k = 0; k < done->n; k++) {
    uint64_t ts, sd;
    mcp_exp_trial_seeds(s->seed, done->v[k].trial, &ts, &sd);
    if (ts != done->v[k].terrain_seed || sd != done->v[k].seed) {
      fprintf(stderr,
              "mcplan-experiment: %s: trial %ld was run with another --seed "
              "(terrain seed %llu, expected %llu); file left as it is\n",
              s->out, done->v[k].trial,
              (unsigned long long)done->v[k].terrain_seed,
              (unsigned long long)ts);
      return 2;
    }
  }
  if (partial >= 0) {
    /* An interrupted write: the cut-off row is run again. */
    if (truncate(s->out, (off_t)partial)) {
      fprintf(stderr, "mcplan-experiment: %s: cannot cut off the partial "
                      "last line: %s\n",
              s->out, strerror(errno));
      return 2;
    }
    fprintf(stderr,
            "mcplan-experiment: %s: dropped a cut-off last line (that trial "
            "runs again)\n",
            s->out);
    *fresh = partial == 0;
  }
  return 0;
}

static int cmp_row(const void *a, const void *b) {
  return mcp_exp_row_cmp(a, b);
}

/* Name the domain's default terrain where the spec leaves it NULL: the
 * results file keys rows by name. */
static int resolve_terrains(mcp_exp_spec *s, char names[][MCP_EXP_NAME],
                            char *why, size_t wn) {
  for (int t = 0; t < s->n_terrains && t < MCP_EXP_MAX_LIST; t++) {
    if (s->terrains[t]) continue;
    mcp_world_cfg wc = {s->domain, NULL, 1, s->model};
    mcp_world *w = mcp_world_create(&wc, why, wn);
    if (!w) return -1;
    snprintf(names[t], MCP_EXP_NAME, "%s", mcp_world_terrain(w));
    mcp_world_destroy(w);
    s->terrains[t] = names[t];
  }
  return 0;
}

int mcp_exp_run(const mcp_exp_spec *spec) {
  char why[512];
  static char names[MCP_EXP_MAX_LIST][MCP_EXP_NAME];
  mcp_exp_spec resolved = *spec;
  const mcp_exp_spec *s = &resolved;
  if (resolve_terrains(&resolved, names, why, sizeof why)) {
    fprintf(stderr, "mcplan-experiment: %s\n", why);
    return 2;
  }
  if (!s->out) {
    fprintf(stderr, "mcplan-experiment: no results file (--out FILE.csv)\n");
    return 2;
  }
  if (s->trials < 1 || s->shard_n < 1 || s->shard_k < 0 ||
      s->shard_k >= s->shard_n || s->jobs < 1 || s->jobs > 256) {
    fprintf(stderr, "mcplan-experiment: bad trials, shard or jobs\n");
    return 2;
  }
  mcp_exp_config *cfgs;
  long n_cfg = mcp_exp_configs(s, &cfgs, why, sizeof why);
  if (n_cfg < 0) {
    fprintf(stderr, "mcplan-experiment: %s\n", why);
    return 2;
  }
  /* A world or planner that cannot be built is bad input: find out before
   * any file is touched, with trial 0's seeds. */
  {
    runner r;
    memset(&r, 0, sizeof r);
    r.spec = s;
    uint64_t ts, sd;
    mcp_exp_trial_seeds(s->seed, 0, &ts, &sd);
    int bad = 0;
    for (long c = 0; c < n_cfg && !bad; c++) {
      mcp_opts o;
      mcp_planner *p;
      bad = runner_prepare(&r, &cfgs[c], ts, sd, &o, &p, why, sizeof why);
    }
    runner_free(&r);
    if (bad) {
      fprintf(stderr, "mcplan-experiment: %s\n", why);
      free(cfgs);
      return 2;
    }
  }
  /* One run per results file: a second one appending to it at the same
   * time would interleave rows with its own sort. */
  int lk = open(s->out, O_RDWR | O_CREAT, 0666);
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (lk < 0 || fcntl(lk, F_SETLK, &fl) < 0) {
    if (lk >= 0)
      fprintf(stderr, "mcplan-experiment: %s is in use by another run\n",
              s->out);
    else
      fprintf(stderr, "mcplan-experiment: cannot open %s: %s\n", s->out,
              strerror(errno));
    if (lk >= 0) close(lk);
    free(cfgs);
    return 2;
  }
  mcp_exp_rows done = {0};
  int fresh;
  int rc = check_out(s, &done, &fresh);
  long *pending = NULL, n_pending = 0, n_slice = 0;
  long total = (long)n_cfg * s->trials;
  if (!rc) {
    pending = malloc(sizeof *pending * (size_t)(total / s->shard_n + 1));
    if (!pending) rc = 1;
  }
  for (long u = 0; !rc && u < total; u++) {
    if (!mcp_exp_shard_has(u, s->shard_k, s->shard_n)) continue;
    n_slice++;
    mcp_exp_row key;
    memset(&key, 0, sizeof key);
    key.cfg = cfgs[u % n_cfg];
    key.trial = u / n_cfg;
    if (done.n && bsearch(&key, done.v, done.n, sizeof key, cmp_row))
      continue;
    pending[n_pending++] = u;
  }
  FILE *out = NULL;
  if (!rc) {
    out = fopen(s->out, "a");
    if (!out || (fresh && (fprintf(out, "%s\n", mcp_exp_header()) < 0 ||
                           fflush(out)))) {
      fprintf(stderr, "mcplan-experiment: cannot write %s: %s\n", s->out,
              strerror(errno));
      rc = 2;
    }
  }
  if (!rc) {
    progress pg = {s->progress, isatty(STDERR_FILENO), 0, n_pending,
                   n_slice - n_pending, mcp_clock_monotonic_now(NULL), 0};
    pg.last = pg.t0;
    sink k = {out, &pg};
    if (n_pending)
      rc = s->jobs > 1 ? run_workers(s, cfgs, n_cfg, pending, n_pending, &k)
                       : run_inline(s, cfgs, n_cfg, pending, n_pending, &k);
    progress_show(&pg, 1);
  }
  if (out && fclose(out) && !rc) rc = 1;
  /* A finished file is in key order whatever the workers' order was, so
   * runs compare line by line. */
  if (!rc) {
    mcp_exp_rows_free(&done);
    long partial;
    snprintf(why, sizeof why, "it changed during the run");
    if (mcp_exp_load(s->out, &done, &partial, why, sizeof why) ||
        partial >= 0 || mcp_exp_rows_sort(&done) >= 0 ||
        mcp_exp_write_atomic(s->out, &done, why, sizeof why)) {
      fprintf(stderr, "mcplan-experiment: sorting %s: %s\n", s->out, why);
      rc = 1;
    }
  }
  if (!rc) rc = summarize_to(s, &done);
  close(lk);
  free(pending);
  free(cfgs);
  mcp_exp_rows_free(&done);
  return rc;
}
