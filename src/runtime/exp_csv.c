/* Results files: one CSV row per trial, strict to read, atomic to rewrite. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mcplan/experiment.h"

/* The columns, written once (as MuJoCo's mjxmacro.h names each field
 * once): name, type, the version of the file that added it, the value an
 * older file's row reads with, where it lives in a row and its bounds.
 * The header, the row format and the row parse all come from this table.
 * A version's file holds the columns of that version or older, in table
 * order; each version added its columns just before the two wall times
 * (the only machine-dependent ones, last, so `cut -d, -f1-N` compares
 * runs). */
typedef enum col_type {
  T_NAME,    /* a results name (letters, digits, _ - .) */
  T_LABEL,   /* the same, or empty */
  T_PLANNER, /* a planner name (mcp_exp_planner_parse_cfg) */
  T_KEY,     /* a finite number in [lo, hi] (a key column) */
  T_NUM,     /* any number (not NaN) */
  T_OPT,     /* a number or empty (NaN) */
  T_LONG,    /* a whole number in [lo, hi] into a long */
  T_INT,     /* the same into an int */
  T_U64,     /* a seed */
  T_DGEN,    /* a generator name */
  T_PRESET,  /* paper or robot */
  T_CAUSE    /* a terminal cause name */
} col_type;

typedef struct col_def {
  const char *name;
  col_type type;
  int version;
  const char *def; /* what a file older than `version` reads */
  size_t off;      /* in mcp_exp_row */
  double lo, hi;
} col_def;

#define R(m) offsetof(mcp_exp_row, m)
#define C(m) offsetof(mcp_exp_row, cfg.m)
static const col_def cols[] = {
    {"domain", T_NAME, 1, NULL, C(domain), 0, 0},
    {"terrain", T_NAME, 1, NULL, C(terrain), 0, 0},
    {"planner", T_PLANNER, 1, NULL, C(planner), 0, 0},
    {"horizon", T_KEY, 1, NULL, C(horizon), 0, HUGE_VAL},
    {"budget", T_KEY, 1, NULL, C(budget), 0, HUGE_VAL},
    {"noise", T_KEY, 1, NULL, C(noise), 0, HUGE_VAL},
    {"cp", T_KEY, 1, NULL, C(cp), 0, HUGE_VAL},
    {"duration", T_KEY, 1, NULL, C(duration), 0, HUGE_VAL},
    {"trial", T_LONG, 1, NULL, R(trial), 0, (double)LONG_MAX},
    {"terrain_seed", T_U64, 1, NULL, R(terrain_seed), 0, 0},
    {"seed", T_U64, 1, NULL, R(seed), 0, 0},
    {"success", T_INT, 1, NULL, R(success), 0, 1},
    {"fell_at", T_OPT, 1, NULL, R(fell_at), 0, 0},
    {"rms_velocity_error", T_NUM, 1, NULL, R(rms_velocity_error), 0, 0},
    {"distance", T_NUM, 1, NULL, R(distance), 0, 0},
    {"cycles", T_INT, 1, NULL, R(cycles), 0, INT32_MAX},
    {"sim_s_mean", T_NUM, 1, NULL, R(sim_mean), 0, 0},
    {"sim_s_max", T_NUM, 1, NULL, R(sim_max), 0, 0},
    {"rollouts_mean", T_NUM, 1, NULL, R(rollouts_mean), 0, 0},
    {"dgen", T_DGEN, 2, "uniform", C(dgen), 0, 0},
    {"reuse", T_INT, 2, "0", C(reuse), 0, 1},
    {"noise_samples", T_INT, 3, "0", C(noise_samples), 0, MCP_MAX_SAMPLES},
    {"fall_tau", T_KEY, 4, "0", C(fall_tau), 0, HUGE_VAL},
    {"preset", T_PRESET, 5, "paper", C(preset), 0, 0},
    {"terrain_error", T_KEY, 5, "0", C(view.err.terrain), 0, 1},
    {"terrain_fresh", T_INT, 5, "0", C(view.err.terrain_fresh), 0, 1},
    {"state_error_pos", T_KEY, 5, "0", C(view.err.state_pos), 0, 1},
    {"state_error_vel", T_KEY, 5, "0", C(view.err.state_vel), 0, 10},
    {"model_error", T_KEY, 5, "0", C(view.err.model), 0, 0.9},
    {"world_model", T_LABEL, 5, "", C(world_model), 0, 0},
    {"ground_fix", T_INT, 5, "0", C(view.ground_fix), 0, 1},
    {"map_fusion", T_INT, 5, "0", C(view.map_fusion), 0, 1},
    {"edge_margin", T_KEY, 5, "0", C(view.edge_margin), 0, 0.2},
    {"world_samples", T_INT, 5, "0", C(view.world_samples), 0, MCP_MAX_SAMPLES},
    {"noise_share", T_KEY, 5, "0.1", C(noise_share), 0, 1},
    {"cause", T_CAUSE, 5, "unknown", R(cause), 0, 0},
    {"contact_base", T_INT, 6, "0", C(view.contact_base), 0, 1},
    {"leg_velocity", T_INT, 6, "0", C(view.leg_velocity), 0, 1},
    {"state_filter", T_KEY, 6, "0", C(view.state_filter), 0, 0.99},
    {"state_filter_axes", T_INT, 6, "0", C(view.state_filter_axes), 0, 63},
    {"state_kalman", T_KEY, 6, "0", C(view.state_kalman), 0, 10},
    {"model_id", T_INT, 6, "0", C(view.model_id), 0, 64},
    {"model_id_sigma", T_KEY, 6, "0", C(view.model_id_sigma), 0, 1},
    /* model_id_params: the shared table's mask (an unsigned, read and
     * written as the int it fits), bit k = parameter k + 1. */
    {"state_kalman_gate", T_KEY, 7, "0", C(view.state_kalman_gate), 0, 1e6},
    {"model_id_grid", T_INT, 7, "0", C(view.model_id_grid), 0, 9},
    {"model_id_params", T_INT, 7, "0", C(view.model_id_params), 0, (1u << MCP_MAX_PARAMS) - 1},
    {"foot_fusion", T_INT, 8, "0", C(view.foot_fusion), 0, 1},
    {"margin_shrink", T_INT, 9, "0", C(view.margin_shrink), 0, 1},
    {"wall_ms_mean", T_NUM, 1, NULL, R(wall_ms_mean), 0, 0},
    {"wall_ms_max", T_NUM, 1, NULL, R(wall_ms_max), 0, 0},
};
#undef R
#undef C
enum { N_COLS = sizeof cols / sizeof cols[0],
       N_VERSIONS = MCP_EXP_VERSION };
_Static_assert(N_COLS == MCP_EXP_COLUMNS, "experiment.h's column count is the table's");

/* Columns a file of version v holds. */
static int version_columns(int v) {
  int n = 0;
  for (int k = 0; k < N_COLS; k++) n += cols[k].version <= v;
  return n;
}

/* Each version's header, made from the table once. */
static const char *header_of(int v) {
  static char text[MCP_EXP_VERSION][1024];
  char *h = text[v - 1];
  if (h[0]) return h;
  size_t at = 0;
  for (int k = 0; k < N_COLS; k++)
    if (cols[k].version <= v)
      at += (size_t)snprintf(h + at, sizeof text[0] - at, "%s%s", at ? "," : "", cols[k].name);
  return h;
}

const char *mcp_exp_header(void) { return header_of(MCP_EXP_VERSION); }
const char *mcp_exp_header_v8(void) { return header_of(8); }
const char *mcp_exp_header_v7(void) { return header_of(7); }
const char *mcp_exp_header_v6(void) { return header_of(6); }
const char *mcp_exp_header_v5(void) { return header_of(5); }
const char *mcp_exp_header_v4(void) { return header_of(4); }
const char *mcp_exp_header_v3(void) { return header_of(3); }
const char *mcp_exp_header_v2(void) { return header_of(2); }
const char *mcp_exp_header_v1(void) { return header_of(1); }

/* The version of a header line (1 to N_VERSIONS), or 0. */
static int header_version(const char *line, size_t len) {
  for (int v = 1; v <= N_VERSIONS; v++) {
    const char *h = header_of(v);
    if (len == strlen(h) && !memcmp(line, h, len)) return v;
  }
  return 0;
}

/* 1 if `line` (len bytes, no newline) begins some version's header. */
static int header_prefix(const char *line, size_t len) {
  for (int v = 1; v <= N_VERSIONS; v++)
    if (!strncmp(line, header_of(v), len)) return 1;
  return 0;
}

/* The version whose rows have `nf` columns, or 0. */
static int columns_version(int nf) {
  for (int v = N_VERSIONS; v >= 1; v--)
    if (version_columns(v) == nf) return v;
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

static const char *const cause_names[MCP_EXP_CAUSE__COUNT] = {"none", "fall", "obstacle",
                                                              "short", "unknown"};

const char *mcp_exp_cause_name(int c) {
  return c >= 0 && c < MCP_EXP_CAUSE__COUNT ? cause_names[c] : "unknown";
}

int mcp_exp_cause_parse(const char *s) {
  for (int c = 0; c < MCP_EXP_CAUSE__COUNT; c++)
    if (!strcmp(s, cause_names[c])) return c;
  return -1;
}

int mcp_exp_preset_parse(const char *s) {
  return !strcmp(s, "paper") ? 0 : !strcmp(s, "robot") ? 1
                                                       : -1;
}

const char *mcp_exp_preset_name(int p) { return p == 1 ? "robot" : "paper"; }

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
  const char *base = (const char *)r;
  size_t at = 0;
  for (int k = 0; k < N_COLS; k++) {
    const col_def *c = &cols[k];
    const void *p = base + c->off;
    char v[40];
    const char *text = v;
    switch (c->type) {
      case T_NAME:
      case T_LABEL: text = p; break;
      case T_PLANNER: text = mcp_exp_planner_name(&r->cfg); break;
      case T_KEY:
      case T_NUM:
      case T_OPT: mcp_exp_fmt_double(v, sizeof v, *(const double *)p); break;
      case T_LONG: snprintf(v, sizeof v, "%ld", *(const long *)p); break;
      case T_INT: snprintf(v, sizeof v, "%d", *(const int *)p); break;
      case T_U64: snprintf(v, sizeof v, "%llu", (unsigned long long)*(const uint64_t *)p); break;
      case T_DGEN: text = mcp_dgen_kind_name(*(const mcp_dgen_kind *)p); break;
      case T_PRESET: text = mcp_exp_preset_name(*(const int *)p); break;
      case T_CAUSE: text = mcp_exp_cause_name(*(const int *)p); break;
    }
    int w = snprintf(buf + at, n > at ? n - at : 0, "%s%s", k ? "," : "", text);
    if (w < 0 || (size_t)w >= (n > at ? n - at : 0)) return MCP_ERR_SIZE;
    at += (size_t)w;
  }
  if (at + 2 > n) return MCP_ERR_SIZE;
  buf[at++] = '\n';
  buf[at] = '\0';
  return (int)at;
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
    if (!allow_empty) return MCP_ERR_ARG;
    *out = NAN;
    return 0;
  }
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || *end || isnan(v)) return MCP_ERR_ARG;
  *out = v;
  return 0;
}

static int u64(const char *s, uint64_t *out) {
  if (!*s || *s == '-' || *s == '+') return MCP_ERR_ARG;
  char *end;
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return MCP_ERR_ARG;
  *out = (uint64_t)v;
  return 0;
}

static int whole(const char *s, long lo, long hi, long *out) {
  if (!*s) return MCP_ERR_ARG;
  char *end;
  errno = 0;
  long v = strtol(s, &end, 10);
  if (errno || *end || v < lo || v > hi) return MCP_ERR_ARG;
  *out = v;
  return 0;
}

/* A row of `want` fields (0: any version's count). */
static int row_parse(const char *line, mcp_exp_row *r, char *why, size_t wn,
                     int want);

int mcp_exp_row_parse(const char *line, mcp_exp_row *r, char *why,
                      size_t wn) {
  return row_parse(line, r, why, wn, 0);
}

/* One field into its place; 0, or -1 if it is not a valid value. */
static int field_parse(const col_def *c, const char *f, mcp_exp_row *r) {
  void *p = (char *)r + c->off;
  double d;
  long l;
  int k;
  switch (c->type) {
    case T_NAME:
    case T_LABEL:
      if (!(c->type == T_LABEL && !*f) && !name_ok(f, strlen(f))) return MCP_ERR_ARG;
      strcpy(p, f);
      return 0;
    case T_PLANNER: return mcp_exp_planner_parse_cfg(f, &r->cfg) ? MCP_ERR_ARG : MCP_OK;
    case T_KEY:
      if (num(f, 0, &d) || !isfinite(d) || d < c->lo || d > c->hi) return MCP_ERR_ARG;
      *(double *)p = d;
      return 0;
    case T_NUM:
    case T_OPT: return num(f, c->type == T_OPT, (double *)p);
    case T_LONG:
      if (whole(f, (long)c->lo, LONG_MAX, &l)) return MCP_ERR_ARG;
      *(long *)p = l;
      return 0;
    case T_INT:
      if (whole(f, (long)c->lo, (long)c->hi, &l)) return MCP_ERR_ARG;
      *(int *)p = (int)l;
      return 0;
    case T_U64: return u64(f, (uint64_t *)p);
    case T_DGEN:
      if ((k = mcp_dgen_kind_parse(f)) < 0) return MCP_ERR_ARG;
      *(mcp_dgen_kind *)p = (mcp_dgen_kind)k;
      return 0;
    case T_PRESET:
      if ((k = mcp_exp_preset_parse(f)) < 0) return MCP_ERR_ARG;
      *(int *)p = k;
      return 0;
    case T_CAUSE:
      if ((k = mcp_exp_cause_parse(f)) < 0) return MCP_ERR_ARG;
      *(int *)p = k;
      return 0;
  }
  return MCP_ERR_ARG;
}

/* The index of the column called `name` (it is in the table). */
static int col_index(const char *name) {
  for (int k = 0; k < N_COLS; k++)
    if (!strcmp(cols[k].name, name)) return k;
  return 0;
}

/* What no single field shows: the column it names, or -1. */
static int row_consistent(const mcp_exp_row *r) {
  const mcp_exp_config *c = &r->cfg;
  int blind = c->planner == MCP_PLANNER_BLIND, mcds = c->planner == MCP_PLANNER_MCDS;
  /* A trial either walked the whole run or fell at some time. */
  if (r->success != isnan(r->fell_at)) return col_index("fell_at");
  /* Only MCDS has generators and reuse; blind plans nothing, its key keeps
   * 0 for the planner's options (as for horizon and budget). */
  if (!mcds && c->dgen) return col_index("dgen");
  if (!mcds && c->reuse) return col_index("reuse");
  if (blind && c->fall_tau != 0) return col_index("fall_tau");
  if (blind && c->preset) return col_index("preset");
  const mcp_view_cfg *v = &c->view;
  if (blind && (v->err.terrain != 0 || v->err.terrain_fresh || v->err.state_pos != 0 ||
                v->err.state_vel != 0 || v->ground_fix || v->world_samples || v->map_fusion ||
                v->edge_margin != 0 || v->contact_base || v->leg_velocity || v->state_filter != 0 ||
                v->state_filter_axes || v->state_kalman != 0 || v->model_id || v->model_id_sigma != 0 ||
                v->state_kalman_gate != 0 || v->model_id_grid || v->model_id_params ||
                v->foot_fusion || v->margin_shrink))
    return col_index("terrain_error");
  /* A gate and a grid act through the Kalman filter, the parameters on the
   * grid only with a grid (the grid makes no such row: estimate.c refuses
   * them). */
  if (v->state_kalman_gate != 0 && !(v->state_kalman > 0)) return col_index("state_kalman_gate");
  if (v->model_id_grid && !(v->state_kalman > 0)) return col_index("model_id_grid");
  if (v->model_id_params && !v->model_id_grid) return col_index("model_id_params");
  /* Foot fusion weighs the map's error against the report's position
   * error: without both, estimate.c refuses it and the grid makes it 0. */
  if (v->foot_fusion && !(v->err.state_pos > 0 && v->err.terrain > 0))
    return col_index("foot_fusion");
  /* A margin shrinks as maps are fused: without both, estimate.c refuses
   * it and the grid makes it 0. */
  if (v->margin_shrink && !(v->map_fusion && v->edge_margin > 0)) return col_index("margin_shrink");
  /* A success ended for no cause; a failure for one. */
  if (r->success ? r->cause != MCP_EXP_CAUSE_NONE : r->cause == MCP_EXP_CAUSE_NONE) return col_index("cause");
  return MCP_ERR_ARG;
}

static int row_parse(const char *line, mcp_exp_row *r, char *why, size_t wn,
                     int want) {
  char buf[MCP_EXP_LINE];
  size_t len = strcspn(line, "\n");
  if (len >= sizeof buf) {
    snprintf(why, wn, "line too long");
    return MCP_ERR_ARG;
  }
  memcpy(buf, line, len);
  buf[len] = '\0';
  char *f[MCP_EXP_COLUMNS];
  int nf = 0;
  for (char *p = buf;;) {
    if (nf == MCP_EXP_COLUMNS) {
      snprintf(why, wn, "more than %d fields", MCP_EXP_COLUMNS);
      return MCP_ERR_ARG;
    }
    f[nf++] = p;
    char *comma = strchr(p, ',');
    if (!comma) break;
    *comma = '\0';
    p = comma + 1;
  }
  int v = columns_version(nf);
  if (want ? nf != want : !v) {
    snprintf(why, wn, "%d fields, expected %d", nf, want ? want : MCP_EXP_COLUMNS);
    return MCP_ERR_ARG;
  }
  memset(r, 0, sizeof *r);
  /* Column k of this version is the file's next field if the file's
   * version has it, else its default. */
  static char defs[N_COLS][16];
  int at = 0, bad = -1;
  for (int k = 0; k < N_COLS && bad < 0; k++) {
    const char *text = f[at];
    if (cols[k].version <= v) {
      at++;
    } else {
      snprintf(defs[k], sizeof defs[k], "%s", cols[k].def);
      text = defs[k];
    }
    if (field_parse(&cols[k], text, r)) {
      bad = k;
      snprintf(why, wn, "bad %s '%s'", cols[k].name, text);
    }
  }
  /* An older file names no cause: a success had none, a failure's is not
   * known. */
  if (bad < 0 && v < 5) r->cause = r->success ? MCP_EXP_CAUSE_NONE : MCP_EXP_CAUSE_UNKNOWN;
  if (bad < 0 && (bad = row_consistent(r)) >= 0) {
    char text[64];
    if (mcp_exp_row_field(r, bad, text, sizeof text) < 0) text[0] = '\0';
    snprintf(why, wn, "bad %s '%s'", cols[bad].name, text);
  }
  return bad < 0 ? MCP_OK : MCP_ERR_ARG;
}

int mcp_exp_row_field(const mcp_exp_row *r, int k, char *out, size_t n) {
  char line[MCP_EXP_LINE];
  if (k < 0 || k >= N_COLS || mcp_exp_row_format(r, line, sizeof line) < 0) return MCP_ERR_ARG;
  const char *p = line;
  for (int j = 0; j < k; j++) p = strchr(p, ',') + 1;
  size_t len = strcspn(p, ",\n");
  if (len >= n) return MCP_ERR_SIZE;
  memcpy(out, p, len);
  out[len] = '\0';
  return (int)len;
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
    return MCP_ERR_ARG;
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

const char *mcp_exp_config_errors(const mcp_exp_config *c, char *buf, size_t n) {
  size_t at = 0;
  if (n) buf[0] = '\0';
#define ADD(...)                                                              \
  do {                                                                        \
    int w_ = snprintf(buf + at, n > at ? n - at : 0, __VA_ARGS__);            \
    if (w_ > 0) at = at + (size_t)w_ < n ? at + (size_t)w_ : (n ? n - 1 : 0); \
  } while (0)
  if (c->preset) ADD(" @%s", mcp_exp_preset_name(c->preset));
  if (c->view.err.terrain > 0)
    ADD(" te=%g%s", c->view.err.terrain, c->view.err.terrain_fresh ? "~" : "");
  if (c->view.err.state_pos > 0) ADD(" sp=%g", c->view.err.state_pos);
  if (c->view.err.state_vel > 0) ADD(" sv=%g", c->view.err.state_vel);
  if (c->view.err.model > 0) ADD(" me=%g", c->view.err.model);
  if (c->world_model[0]) ADD(" wm=%s", c->world_model);
  if (c->view.ground_fix) ADD(" +gfix");
  if (c->view.map_fusion) ADD(" +fusion");
  if (c->view.foot_fusion) ADD(" +ffuse");
  if (c->view.edge_margin > 0) ADD(" margin=%g", c->view.edge_margin);
  if (c->view.margin_shrink) ADD(" +shrink");
  if (c->view.world_samples) ADD(" W=%d", c->view.world_samples);
  if (c->view.contact_base) ADD(" +cbase");
  if (c->view.leg_velocity) ADD(" +legvel");
  if (c->view.state_filter > 0) ADD(" filter=%g", c->view.state_filter);
  if (c->view.state_filter_axes) ADD(" faxes=%d", c->view.state_filter_axes);
  if (c->view.state_kalman > 0) ADD(" kalman=%g", c->view.state_kalman);
  if (c->noise_share != 0.1 && (c->view.world_samples || c->noise_samples))
    ADD(" share=%g", c->noise_share);
  if (c->view.model_id) ADD(" id=%d", c->view.model_id);
  if (c->view.model_id_sigma > 0) ADD(" idsig=%g", c->view.model_id_sigma);
  if (c->view.state_kalman_gate > 0) ADD(" gate=%g", c->view.state_kalman_gate);
  if (c->view.model_id_grid) ADD(" idgrid=%d", c->view.model_id_grid);
  /* The parameters on the grid by number, as --model-id-params takes them
   * ("idp=1+3": a comma would split a summary's CSV field). */
  for (int k = 0, first = 1; k < MCP_MAX_PARAMS; k++)
    if (c->view.model_id_params & (1u << k)) {
      ADD("%s%d", first ? " idp=" : "+", k + 1);
      first = 0;
    }
#undef ADD
  return buf;
}

int mcp_exp_planner_parse(const char *name, mcp_planner_kind *kind,
                          int *no_seed) {
  *no_seed = !strcmp(name, "mcds-noseed");
  int k = *no_seed ? (int)MCP_PLANNER_MCDS : mcp_planner_parse(name);
  if (k < 0) return MCP_ERR_ARG;
  *kind = (mcp_planner_kind)k;
  return 0;
}

static int cmp_d(double a, double b) { return (a > b) - (a < b); }
static int cmp_i(long a, long b) { return (a > b) - (a < b); }

int mcp_exp_row_cmp(const mcp_exp_row *a, const mcp_exp_row *b) {
  const mcp_exp_config *x = &a->cfg, *y = &b->cfg;
  int c = strcmp(x->domain, y->domain);
  if (!c) c = strcmp(x->terrain, y->terrain);
  if (!c) c = cmp_i(x->planner, y->planner);
  if (!c) c = cmp_i(x->no_seed, y->no_seed);
  if (!c) c = cmp_i(x->uct_choice, y->uct_choice);
  if (!c) c = cmp_i(x->reroot, y->reroot);
  if (!c) c = cmp_i(x->noise_tree, y->noise_tree);
  if (!c) c = cmp_i(x->noise_samples, y->noise_samples);
  if (!c) c = cmp_d(x->fall_tau, y->fall_tau);
  if (!c) c = cmp_i(x->dgen, y->dgen);
  if (!c) c = cmp_i(x->reuse, y->reuse);
  if (!c) c = cmp_d(x->horizon, y->horizon);
  if (!c) c = cmp_d(x->budget, y->budget);
  if (!c) c = cmp_d(x->noise, y->noise);
  if (!c) c = cmp_d(x->cp, y->cp);
  if (!c) c = cmp_d(x->duration, y->duration);
  /* Version 5's keys come after the older ones: files sorted by an older
   * version stay sorted. */
  if (!c) c = cmp_i(x->preset, y->preset);
  if (!c) c = cmp_d(x->view.err.terrain, y->view.err.terrain);
  if (!c) c = cmp_i(x->view.err.terrain_fresh, y->view.err.terrain_fresh);
  if (!c) c = cmp_d(x->view.err.state_pos, y->view.err.state_pos);
  if (!c) c = cmp_d(x->view.err.state_vel, y->view.err.state_vel);
  if (!c) c = cmp_d(x->view.err.model, y->view.err.model);
  if (!c) c = strcmp(x->world_model, y->world_model);
  if (!c) c = cmp_i(x->view.ground_fix, y->view.ground_fix);
  if (!c) c = cmp_i(x->view.map_fusion, y->view.map_fusion);
  if (!c) c = cmp_d(x->view.edge_margin, y->view.edge_margin);
  if (!c) c = cmp_i(x->view.world_samples, y->view.world_samples);
  if (!c) c = cmp_d(x->noise_share, y->noise_share);
  if (!c) c = cmp_i(x->view.contact_base, y->view.contact_base);
  if (!c) c = cmp_i(x->view.leg_velocity, y->view.leg_velocity);
  if (!c) c = cmp_d(x->view.state_filter, y->view.state_filter);
  if (!c) c = cmp_i(x->view.state_filter_axes, y->view.state_filter_axes);
  if (!c) c = cmp_d(x->view.state_kalman, y->view.state_kalman);
  /* Version 6's after version 5's, for the same reason. */
  if (!c) c = cmp_i(x->view.model_id, y->view.model_id);
  if (!c) c = cmp_d(x->view.model_id_sigma, y->view.model_id_sigma);
  /* Version 7's after version 6's. */
  if (!c) c = cmp_d(x->view.state_kalman_gate, y->view.state_kalman_gate);
  if (!c) c = cmp_i(x->view.model_id_grid, y->view.model_id_grid);
  if (!c) c = cmp_i(x->view.model_id_params, y->view.model_id_params);
  /* Version 8's after version 7's. */
  if (!c) c = cmp_i(x->view.foot_fusion, y->view.foot_fusion);
  /* Version 9's after version 8's. */
  if (!c) c = cmp_i(x->view.margin_shrink, y->view.margin_shrink);
  if (!c) c = cmp_i(a->trial, b->trial);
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
    if (!v) return MCP_ERR_SIZE;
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
    return MCP_ERR_IO;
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
      rc = MCP_ERR_ARG;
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
        rc = MCP_ERR_ARG;
      } else {
        *partial_at = start;
      }
      break;
    }
    if (lineno == 1) {
      /* older versions read with the later columns' defaults */
      int v = header_version(line, len);
      if (v) want = version_columns(v);
      if (!v) {
        snprintf(why, wn,
                 "%s:1: not a results file of this version (header differs)",
                 path);
        rc = MCP_ERR_ARG;
      }
      continue;
    }
    mcp_exp_row r;
    char rw[160];
    if (row_parse(line, &r, rw, sizeof rw, want)) {
      snprintf(why, wn, "%s:%ld: %s", path, lineno, rw);
      rc = MCP_ERR_ARG;
    } else if (mcp_exp_rows_push(rows, &r)) {
      snprintf(why, wn, "out of memory");
      rc = MCP_ERR_SIZE;
    }
  }
  if (!rc && ferror(f)) {
    snprintf(why, wn, "%s: read error", path);
    rc = MCP_ERR_IO;
  }
  fclose(f);
  return rc;
}

static int write_rows(FILE *f, const mcp_exp_rows *rows) {
  if (fprintf(f, "%s\n", mcp_exp_header()) < 0) return MCP_ERR_IO;
  char line[MCP_EXP_LINE];
  for (size_t k = 0; k < rows->n; k++) {
    if (mcp_exp_row_format(&rows->v[k], line, sizeof line) < 0) return MCP_ERR_SIZE;
    if (fputs(line, f) < 0) return MCP_ERR_IO;
  }
  return fflush(f);
}

int mcp_exp_write_atomic(const char *path, const mcp_exp_rows *rows,
                         char *why, size_t wn) {
  size_t pl = strlen(path);
  char *tmp = malloc(pl + 16);
  if (!tmp) {
    snprintf(why, wn, "out of memory");
    return MCP_ERR_SIZE;
  }
  memcpy(tmp, path, pl);
  memcpy(tmp + pl, ".tmp.XXXXXX", 12);
  int fd = mkstemp(tmp);
  FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
  int rc = MCP_ERR_IO;
  if (f) {
    int bad = write_rows(f, rows) || fsync(fd);
    bad |= fclose(f) != 0;
    /* The permissions an ordinary new file would get, not mkstemp's 0600. */
    mode_t um = umask(0);
    umask(um);
    if (!bad) bad = chmod(tmp, 0666 & ~um) != 0;
    if (!bad && rename(tmp, path) == 0) rc = MCP_OK;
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
    return MCP_ERR_ARG;
  }
  if (n_in < 1) {
    snprintf(why, wn, "no input files");
    return MCP_ERR_ARG;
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
      rc = MCP_ERR_IO;
    } else if ((rc = mcp_exp_load(in[k], &all, &partial, why, wn))) {
      /* its own code: unreadable (MCP_ERR_IO) or not a results file */
    } else if (partial >= 0) {
      snprintf(why, wn,
               "%s: last line cut off (an interrupted run): --resume it first",
               in[k]);
      rc = MCP_ERR_ARG;
    }
    if (!rc && all.n > from_cap) {
      from_cap = all.cap;
      int *nf = realloc(from, from_cap * sizeof *nf);
      if (!nf) {
        snprintf(why, wn, "out of memory");
        rc = MCP_ERR_SIZE;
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
      rc = MCP_ERR_SIZE;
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
        rc = MCP_ERR_ARG;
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
      rc = MCP_ERR_ARG;
    }
  }
  if (!rc) rc = mcp_exp_write_atomic(out, &all, why, wn);
  free(sr);
  free(from);
  mcp_exp_rows_free(&all);
  return rc;
}
