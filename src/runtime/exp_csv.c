/* Results files: one CSV row per trial, strict to read, atomic to rewrite. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mcplan/experiment.h"

#define HEADER_KEYS                                                       \
  "domain,terrain,planner,horizon,budget,noise,cp,duration,trial,"          \
  "terrain_seed,seed,success,fell_at,rms_velocity_error,distance,"          \
  "cycles,sim_s_mean,sim_s_max,rollouts_mean,"

const char *mcp_exp_header(void) {
  return HEADER_KEYS "dgen,reuse,noise_samples,fall_tau,wall_ms_mean,wall_ms_max";
}
const char *mcp_exp_header_v3(void) {
  return HEADER_KEYS "dgen,reuse,noise_samples,wall_ms_mean,wall_ms_max";
}
const char *mcp_exp_header_v2(void) {
  return HEADER_KEYS "dgen,reuse,wall_ms_mean,wall_ms_max";
}
const char *mcp_exp_header_v1(void) {
  return HEADER_KEYS "wall_ms_mean,wall_ms_max";
}

/* Every version's header and column count, oldest first (version k is
 * versions[k - 1]; the last is this one). Each version added columns just
 * before the two wall-time ones, so an older row is this version's row
 * with a run of columns missing there (row_parse). */
static const struct {
  const char *(*header)(void);
  int columns;
} versions[] = {{mcp_exp_header_v1, MCP_EXP_COLUMNS_V1},
                {mcp_exp_header_v2, MCP_EXP_COLUMNS_V2},
                {mcp_exp_header_v3, MCP_EXP_COLUMNS_V3},
                {mcp_exp_header, MCP_EXP_COLUMNS}};
enum { N_VERSIONS = sizeof versions / sizeof versions[0] };

/* The version of a header line (1 to N_VERSIONS), or 0. */
static int header_version(const char *line, size_t len) {
  for (int v = 0; v < N_VERSIONS; v++) {
    const char *h = versions[v].header();
    if (len == strlen(h) && !memcmp(line, h, len)) return v + 1;
  }
  return 0;
}

/* 1 if `line` (len bytes, no newline) begins some version's header. */
static int header_prefix(const char *line, size_t len) {
  for (int v = 0; v < N_VERSIONS; v++)
    if (!strncmp(line, versions[v].header(), len)) return 1;
  return 0;
}

/* 1 if `nf` is some version's column count. */
static int columns_known(int nf) {
  for (int v = 0; v < N_VERSIONS; v++)
    if (versions[v].columns == nf) return 1;
  return 0;
}

int mcp_exp_file_old(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char line[MCP_EXP_LINE];
  int v = fgets(line, sizeof line, f) ? header_version(line, strcspn(line, "\n")) : 0;
  fclose(f);
  return v >= 1 && v < N_VERSIONS;
}

void mcp_exp_fmt_double(char *buf, size_t n, double x) {
  if (isnan(x)) {
    if (n) buf[0] = '\0';
    return;
  }
  /* The shortest precision that reads back exactly keeps keys such as
   * "0.6" readable and still exact; "30" reads better than "3e+01". */
  int first = 0;
  for (int prec = 1; prec <= 17; prec++) {
    snprintf(buf, n, "%.*g", prec, x);
    if (strtod(buf, NULL) != x) continue;
    if (!strchr(buf, 'e')) return;
    if (!first) first = prec;
  }
  snprintf(buf, n, "%.*g", first ? first : 17, x);
}

int mcp_exp_row_format(const mcp_exp_row *r, char *buf, size_t n) {
  char d[14][32];
  const double v[14] = {r->cfg.horizon, r->cfg.budget, r->cfg.noise,
                        r->cfg.cp, r->cfg.duration, r->fell_at,
                        r->rms_velocity_error, r->distance, r->sim_mean,
                        r->sim_max, r->rollouts_mean, r->wall_ms_mean,
                        r->wall_ms_max, r->cfg.fall_tau};
  for (int k = 0; k < 14; k++) mcp_exp_fmt_double(d[k], sizeof d[k], v[k]);
  int len = snprintf(buf, n,
                     "%s,%s,%s,%s,%s,%s,%s,%s,%ld,%llu,%llu,%d,%s,%s,%s,%d,"
                     "%s,%s,%s,%s,%d,%d,%s,%s,%s\n",
                     r->cfg.domain, r->cfg.terrain,
                     mcp_exp_planner_name(&r->cfg), d[0], d[1], d[2], d[3],
                     d[4], r->trial, (unsigned long long)r->terrain_seed,
                     (unsigned long long)r->seed, r->success ? 1 : 0, d[5],
                     d[6], d[7], r->cycles, d[8], d[9], d[10],
                     mcp_dgen_kind_name(r->cfg.dgen), r->cfg.reuse ? 1 : 0,
                     r->cfg.noise_samples, d[13], d[11], d[12]);
  if (len < 0 || (size_t)len >= n) return -1;
  return len;
}

static int name_ok(const char *s, size_t len) {
  if (len == 0 || len >= MCP_EXP_NAME) return 0;
  for (size_t k = 0; k < len; k++) {
    char c = s[k];
    int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
             (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return 0;
  }
  return 1;
}

static int num(const char *s, int allow_empty, double *out) {
  if (!*s) {
    if (!allow_empty) return -1;
    *out = NAN;
    return 0;
  }
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || *end || isnan(v)) return -1;
  *out = v;
  return 0;
}

static int u64(const char *s, uint64_t *out) {
  if (!*s || *s == '-' || *s == '+') return -1;
  char *end;
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return -1;
  *out = (uint64_t)v;
  return 0;
}

static int whole(const char *s, long lo, long hi, long *out) {
  if (!*s) return -1;
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || *end || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

/* A row of `want` fields (0: either version's count). */
static int row_parse(const char *line, mcp_exp_row *r, char *why, size_t wn,
                     int want);

int mcp_exp_row_parse(const char *line, mcp_exp_row *r, char *why,
                      size_t wn) {
  return row_parse(line, r, why, wn, 0);
}

static int row_parse(const char *line, mcp_exp_row *r, char *why, size_t wn,
                     int want) {
  char buf[MCP_EXP_LINE];
  size_t len = strcspn(line, "\n");
  if (len >= sizeof buf) {
    snprintf(why, wn, "line too long");
    return -1;
  }
  memcpy(buf, line, len);
  buf[len] = '\0';
  char *f[MCP_EXP_COLUMNS];
  int nf = 0;
  for (char *p = buf;;) {
    if (nf == MCP_EXP_COLUMNS) {
      snprintf(why, wn, "more than %d fields", MCP_EXP_COLUMNS);
      return -1;
    }
    f[nf++] = p;
    char *comma = strchr(p, ',');
    if (!comma) break;
    *comma = '\0';
    p = comma + 1;
  }
  if (want ? nf != want : !columns_known(nf)) {
    snprintf(why, wn, "%d fields, expected %d", nf, want ? want : MCP_EXP_COLUMNS);
    return -1;
  }
  /* Older versions read as this one with the later columns' defaults:
   * version 1 had no dgen, reuse, noise_samples, fall_tau (19-22);
   * version 2 no noise_samples, fall_tau; version 3 no fall_tau. The wall
   * times move to the end, the missing columns take their defaults. */
  static char uniform[] = "uniform", zero[] = "0";
  static char *const later[] = {uniform, zero, zero, zero}; /* 19-22 */
  int old = nf;
  if (nf < MCP_EXP_COLUMNS) {
    f[MCP_EXP_COLUMNS - 1] = f[nf - 1];
    f[MCP_EXP_COLUMNS - 2] = f[nf - 2];
    for (int c = nf - 2; c < MCP_EXP_COLUMNS - 2; c++) f[c] = later[c - 19];
  }
  nf = MCP_EXP_COLUMNS;
  memset(r, 0, sizeof *r);
  static const char *const names[MCP_EXP_COLUMNS] = {
      "domain", "terrain", "planner", "horizon", "budget", "noise", "cp",
      "duration", "trial", "terrain_seed", "seed", "success", "fell_at",
      "rms_velocity_error", "distance", "cycles", "sim_s_mean", "sim_s_max",
      "rollouts_mean", "dgen", "reuse", "noise_samples", "fall_tau",
      "wall_ms_mean", "wall_ms_max"};
  int bad = -1;
  long l;
  if (!name_ok(f[0], strlen(f[0]))) bad = 0;
  else if (!name_ok(f[1], strlen(f[1]))) bad = 1;
  if (bad < 0) {
    strcpy(r->cfg.domain, f[0]);
    strcpy(r->cfg.terrain, f[1]);
    if (mcp_exp_planner_parse_cfg(f[2], &r->cfg)) bad = 2;
  }
  double *dst[] = {&r->cfg.horizon, &r->cfg.budget, &r->cfg.noise, &r->cfg.cp,
                   &r->cfg.duration};
  for (int k = 0; bad < 0 && k < 5; k++)
    if (num(f[3 + k], 0, dst[k]) || !isfinite(*dst[k]) || *dst[k] < 0)
      bad = 3 + k;
  if (bad < 0 && whole(f[8], 0, LONG_MAX, &r->trial)) bad = 8;
  if (bad < 0 && u64(f[9], &r->terrain_seed)) bad = 9;
  if (bad < 0 && u64(f[10], &r->seed)) bad = 10;
  if (bad < 0) {
    if (whole(f[11], 0, 1, &l)) bad = 11;
    else r->success = (int)l;
  }
  if (bad < 0 && num(f[12], 1, &r->fell_at)) bad = 12;
  /* A trial either walked the whole run or fell at some time. */
  if (bad < 0 && r->success != isnan(r->fell_at)) bad = 12;
  double *tail[] = {&r->rms_velocity_error, &r->distance};
  for (int k = 0; bad < 0 && k < 2; k++)
    if (num(f[13 + k], 0, tail[k])) bad = 13 + k;
  if (bad < 0) {
    if (whole(f[15], 0, INT32_MAX, &l)) bad = 15;
    else r->cycles = (int)l;
  }
  double *rest[] = {&r->sim_mean, &r->sim_max, &r->rollouts_mean};
  for (int k = 0; bad < 0 && k < 3; k++)
    if (num(f[16 + k], 0, rest[k])) bad = 16 + k;
  if (bad < 0) {
    int g = mcp_dgen_kind_parse(f[19]);
    if (g < 0) bad = 19;
    else r->cfg.dgen = (mcp_dgen_kind)g;
    if (bad < 0 && whole(f[20], 0, 1, &l)) bad = 20;
    else if (bad < 0) r->cfg.reuse = (int)l;
    /* Only MCDS has generators and reuse. */
    if (bad < 0 && r->cfg.planner != MCP_PLANNER_MCDS && r->cfg.dgen) bad = 19;
    if (bad < 0 && r->cfg.planner != MCP_PLANNER_MCDS && r->cfg.reuse) bad = 20;
  }
  if (bad < 0) {
    if (whole(f[21], 0, MCP_MAX_SAMPLES, &l)) bad = 21;
    else r->cfg.noise_samples = (int)l;
  }
  if (bad < 0 && (num(f[22], 0, &r->cfg.fall_tau) || !isfinite(r->cfg.fall_tau) ||
                  r->cfg.fall_tau < 0))
    bad = 22;
  /* Blind plans nothing: its key keeps 0 (as for horizon and budget). */
  if (bad < 0 && r->cfg.planner == MCP_PLANNER_BLIND && r->cfg.fall_tau != 0)
    bad = 22;
  double *walls[] = {&r->wall_ms_mean, &r->wall_ms_max};
  for (int k = 0; bad < 0 && k < 2; k++)
    if (num(f[23 + k], 0, walls[k])) bad = 23 + k;
  if (bad >= 0) {
    /* Named by this version's columns (an older file's value is where it
     * was read from). */
    (void)old;
    snprintf(why, wn, "bad %s '%s'", names[bad], f[bad]);
    return -1;
  }
  return 0;
}

const char *mcp_exp_planner_name(const mcp_exp_config *c) {
  if (c->no_seed && c->planner == MCP_PLANNER_MCDS) return "mcds-noseed";
  if (c->noise_tree && c->planner == MCP_PLANNER_MCDS) return "mcds-tree";
  if (c->planner == MCP_PLANNER_UCT) {
    if (c->reroot) return "uct-reroot";
    if (c->uct_choice == MCP_UCT_VISITS) return "uct-visits";
    if (c->uct_choice == MCP_UCT_BEST) return "uct-best";
  }
  return mcp_planner_name(c->planner);
}

int mcp_exp_planner_parse_cfg(const char *name, mcp_exp_config *c) {
  c->no_seed = 0;
  c->uct_choice = MCP_UCT_MEAN;
  c->reroot = 0;
  c->noise_tree = 0;
  int k;
  if (!strcmp(name, "mcds-tree")) {
    k = MCP_PLANNER_MCDS;
    c->noise_tree = 1;
  } else if (!strcmp(name, "uct-visits")) {
    k = MCP_PLANNER_UCT;
    c->uct_choice = MCP_UCT_VISITS;
  } else if (!strcmp(name, "uct-best")) {
    k = MCP_PLANNER_UCT;
    c->uct_choice = MCP_UCT_BEST;
  } else if (!strcmp(name, "uct-reroot")) {
    k = MCP_PLANNER_UCT;
    c->reroot = 1;
  } else if (mcp_exp_planner_parse(name, &c->planner, &c->no_seed)) {
    return -1;
  } else {
    return 0;
  }
  c->planner = (mcp_planner_kind)k;
  return 0;
}

const char *mcp_exp_config_label(const mcp_exp_config *c, char *buf,
                                 size_t n) {
  if (c->dgen == MCP_DGEN_UNIFORM && !c->reuse) return mcp_exp_planner_name(c);
  snprintf(buf, n, "%s%s%s%s", mcp_exp_planner_name(c),
           c->dgen != MCP_DGEN_UNIFORM ? "/" : "",
           c->dgen != MCP_DGEN_UNIFORM ? mcp_dgen_kind_name(c->dgen) : "",
           c->reuse ? "+reuse" : "");
  return buf;
}

int mcp_exp_planner_parse(const char *name, mcp_planner_kind *kind,
                          int *no_seed) {
  *no_seed = !strcmp(name, "mcds-noseed");
  int k = *no_seed ? (int)MCP_PLANNER_MCDS : mcp_planner_parse(name);
  if (k < 0) return -1;
  *kind = (mcp_planner_kind)k;
  return 0;
}

static int cmp_d(double a, double b) { return (a > b) - (a < b); }

int mcp_exp_row_cmp(const mcp_exp_row *a, const mcp_exp_row *b) {
  int c = strcmp(a->cfg.domain, b->cfg.domain);
  if (!c) c = strcmp(a->cfg.terrain, b->cfg.terrain);
  if (!c) c = ((int)a->cfg.planner > (int)b->cfg.planner) -
              ((int)a->cfg.planner < (int)b->cfg.planner);
  if (!c) c = (a->cfg.no_seed > b->cfg.no_seed) - (a->cfg.no_seed < b->cfg.no_seed);
  if (!c) c = (a->cfg.uct_choice > b->cfg.uct_choice) -
              (a->cfg.uct_choice < b->cfg.uct_choice);
  if (!c) c = (a->cfg.reroot > b->cfg.reroot) - (a->cfg.reroot < b->cfg.reroot);
  if (!c) c = (a->cfg.noise_tree > b->cfg.noise_tree) -
              (a->cfg.noise_tree < b->cfg.noise_tree);
  if (!c) c = (a->cfg.noise_samples > b->cfg.noise_samples) -
              (a->cfg.noise_samples < b->cfg.noise_samples);
  if (!c) c = cmp_d(a->cfg.fall_tau, b->cfg.fall_tau);
  if (!c) c = ((int)a->cfg.dgen > (int)b->cfg.dgen) - ((int)a->cfg.dgen < (int)b->cfg.dgen);
  if (!c) c = (a->cfg.reuse > b->cfg.reuse) - (a->cfg.reuse < b->cfg.reuse);
  if (!c) c = cmp_d(a->cfg.horizon, b->cfg.horizon);
  if (!c) c = cmp_d(a->cfg.budget, b->cfg.budget);
  if (!c) c = cmp_d(a->cfg.noise, b->cfg.noise);
  if (!c) c = cmp_d(a->cfg.cp, b->cfg.cp);
  if (!c) c = cmp_d(a->cfg.duration, b->cfg.duration);
  if (!c) c = (a->trial > b->trial) - (a->trial < b->trial);
  return c;
}

int mcp_exp_config_eq(const mcp_exp_config *a, const mcp_exp_config *b) {
  mcp_exp_row x, y;
  memset(&x, 0, sizeof x);
  memset(&y, 0, sizeof y);
  x.cfg = *a;
  y.cfg = *b;
  return mcp_exp_row_cmp(&x, &y) == 0;
}

int mcp_exp_rows_push(mcp_exp_rows *r, const mcp_exp_row *row) {
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 64;
    mcp_exp_row *v = realloc(r->v, cap * sizeof *v);
    if (!v) return -1;
    r->v = v;
    r->cap = cap;
  }
  r->v[r->n++] = *row;
  return 0;
}

void mcp_exp_rows_free(mcp_exp_rows *r) {
  free(r->v);
  memset(r, 0, sizeof *r);
}

static int cmp_rows(const void *a, const void *b) {
  return mcp_exp_row_cmp(a, b);
}

int mcp_exp_rows_sort(mcp_exp_rows *r, long *dup) {
  if (r->n > 1) qsort(r->v, r->n, sizeof r->v[0], cmp_rows);
  for (size_t k = 1; k < r->n; k++)
    if (!mcp_exp_row_cmp(&r->v[k - 1], &r->v[k])) {
      if (dup) *dup = (long)k;
      return MCP_ERR_ARG;
    }
  return MCP_OK;
}

/* Characters a results file can hold: anything else means it is not one. */
static int csv_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.' ||
         c == ',' || c == '+';
}

int mcp_exp_load(const char *path, mcp_exp_rows *rows, long *partial_at,
                 char *why, size_t wn) {
  *partial_at = -1;
  FILE *f = fopen(path, "rb");
  if (!f) {
    if (errno == ENOENT) return 0;
    snprintf(why, wn, "%s: cannot read: %s", path, strerror(errno));
    return -1;
  }
  int want = MCP_EXP_COLUMNS;
  char line[MCP_EXP_LINE + 2];
  long lineno = 0, offset = 0;
  int rc = 0;
  while (!rc) {
    long start = offset;
    size_t len = 0;
    int c, nl = 0;
    while ((c = fgetc(f)) != EOF) {
      offset++;
      if (c == '\n') {
        nl = 1;
        break;
      }
      if (len < sizeof line - 1) line[len] = (char)c;
      len++;
    }
    if (len == 0 && !nl) break; /* end of file */
    lineno++;
    if (len >= sizeof line - 1) {
      snprintf(why, wn, "%s:%ld: line too long: not a results file", path,
               lineno);
      rc = -1;
      break;
    }
    line[len] = '\0';
    if (!nl) {
      /* A cut-off write leaves a prefix of a valid line; anything else is
       * damage, and damage is never silently dropped. */
      int plausible = lineno == 1 ? header_prefix(line, len) : 1;
      for (size_t k = 0; plausible && k < len; k++)
        plausible = csv_char(line[k]);
      if (!plausible) {
        snprintf(why, wn, "%s:%ld: corrupt last line", path, lineno);
        rc = -1;
      } else {
        *partial_at = start;
      }
      break;
    }
    if (lineno == 1) {
      /* older versions read with the later columns' defaults */
      int v = header_version(line, len);
      if (v) want = versions[v - 1].columns;
      if (!v) {
        snprintf(why, wn,
                 "%s:1: not a results file of this version (header differs)",
                 path);
        rc = -1;
      }
      continue;
    }
    mcp_exp_row r;
    char rw[160];
    if (row_parse(line, &r, rw, sizeof rw, want)) {
      snprintf(why, wn, "%s:%ld: %s", path, lineno, rw);
      rc = -1;
    } else if (mcp_exp_rows_push(rows, &r)) {
      snprintf(why, wn, "out of memory");
      rc = -1;
    }
  }
  if (!rc && ferror(f)) {
    snprintf(why, wn, "%s: read error", path);
    rc = -1;
  }
  fclose(f);
  return rc;
}

static int write_rows(FILE *f, const mcp_exp_rows *rows) {
  if (fprintf(f, "%s\n", mcp_exp_header()) < 0) return -1;
  char line[MCP_EXP_LINE];
  for (size_t k = 0; k < rows->n; k++) {
    if (mcp_exp_row_format(&rows->v[k], line, sizeof line) < 0) return -1;
    if (fputs(line, f) < 0) return -1;
  }
  return fflush(f);
}

int mcp_exp_write_atomic(const char *path, const mcp_exp_rows *rows,
                         char *why, size_t wn) {
  size_t pl = strlen(path);
  char *tmp = malloc(pl + 16);
  if (!tmp) {
    snprintf(why, wn, "out of memory");
    return -1;
  }
  memcpy(tmp, path, pl);
  memcpy(tmp + pl, ".tmp.XXXXXX", 12);
  int fd = mkstemp(tmp);
  FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
  int rc = -1;
  if (f) {
    int bad = write_rows(f, rows) || fsync(fd);
    bad |= fclose(f) != 0;
    /* The permissions an ordinary new file would get, not mkstemp's 0600. */
    mode_t um = umask(0);
    umask(um);
    if (!bad) bad = chmod(tmp, 0666 & ~um) != 0;
    if (!bad && rename(tmp, path) == 0) rc = 0;
  } else if (fd >= 0) {
    close(fd);
  }
  if (rc) {
    snprintf(why, wn, "%s: cannot write: %s", path, strerror(errno));
    if (fd >= 0) unlink(tmp);
  }
  free(tmp);
  return rc;
}

typedef struct seed_rec {
  long trial;
  uint64_t ts, s;
  int file;
} seed_rec;

static int cmp_seed(const void *a, const void *b) {
  const seed_rec *x = a, *y = b;
  return (x->trial > y->trial) - (x->trial < y->trial);
}

int mcp_exp_merge(const char *out, const char *const *in, int n_in, char *why,
                  size_t wn) {
  struct stat st;
  if (stat(out, &st) == 0 && st.st_size > 0) {
    snprintf(why, wn, "%s exists and is not empty: not overwriting results",
             out);
    return -1;
  }
  if (n_in < 1) {
    snprintf(why, wn, "no input files");
    return -1;
  }
  mcp_exp_rows all = {0};
  int *from = NULL;
  size_t from_cap = 0;
  int rc = 0;
  for (int k = 0; k < n_in && !rc; k++) {
    size_t before = all.n;
    long partial;
    struct stat is;
    if (stat(in[k], &is) != 0) {
      snprintf(why, wn, "%s: %s", in[k], strerror(errno));
      rc = -1;
    } else if (mcp_exp_load(in[k], &all, &partial, why, wn)) {
      rc = -1;
    } else if (partial >= 0) {
      snprintf(why, wn,
               "%s: last line cut off (an interrupted run): --resume it first",
               in[k]);
      rc = -1;
    }
    if (!rc && all.n > from_cap) {
      from_cap = all.cap;
      int *nf = realloc(from, from_cap * sizeof *nf);
      if (!nf) {
        snprintf(why, wn, "out of memory");
        rc = -1;
      } else {
        from = nf;
      }
    }
    /* Which file each row came from, for messages about a conflict. */
    for (size_t j = before; !rc && j < all.n; j++) from[j] = k;
  }
  seed_rec *sr = NULL;
  if (!rc && all.n) {
    sr = malloc(all.n * sizeof *sr);
    if (!sr) {
      snprintf(why, wn, "out of memory");
      rc = -1;
    }
  }
  if (!rc && all.n) {
    for (size_t j = 0; j < all.n; j++)
      sr[j] = (seed_rec){all.v[j].trial, all.v[j].terrain_seed, all.v[j].seed,
                         from[j]};
    qsort(sr, all.n, sizeof *sr, cmp_seed);
    for (size_t j = 1; j < all.n && !rc; j++)
      if (sr[j].trial == sr[j - 1].trial &&
          (sr[j].ts != sr[j - 1].ts || sr[j].s != sr[j - 1].s)) {
        snprintf(why, wn,
                 "trial %ld has different seeds in %s and %s: made with "
                 "different --seed",
                 sr[j].trial, in[sr[j - 1].file], in[sr[j].file]);
        rc = -1;
      }
  }
  if (!rc) {
    long dup;
    if (mcp_exp_rows_sort(&all, &dup)) {
      const mcp_exp_row *d = &all.v[dup];
      snprintf(why, wn,
               "trial %ld of %s %s h=%g b=%g noise=%g appears twice: "
               "overlapping shards?",
               d->trial, mcp_exp_planner_name(&d->cfg), d->cfg.terrain,
               d->cfg.horizon, d->cfg.budget, d->cfg.noise);
      rc = -1;
    }
  }
  if (!rc) rc = mcp_exp_write_atomic(out, &all, why, wn);
  free(sr);
  free(from);
  mcp_exp_rows_free(&all);
  return rc;
}
