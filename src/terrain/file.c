/* Terrain files (include/mcplan/terrain_file.h): parser, checks, writer. */
#include "mcplan/terrain_file.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/domain.h"

static int failf(char *why, size_t n, int err, const char *fmt, ...) {
  if (why && n) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, n, fmt, ap);
    va_end(ap);
  }
  return err;
}

static int check_number(double v, const char *what, char *msg, size_t n) {
  if (!isfinite(v)) {
    snprintf(msg, n, "%s is not finite", what);
    return 0;
  }
  if (fabs(v) > MTF_MAX_COORD) {
    snprintf(msg, n, "%s %g is out of range (|value| <= %g)", what, v, MTF_MAX_COORD);
    return 0;
  }
  return 1;
}

/* Platform i against its predecessor; 1 when fine, else a reason. */
static int check_platform(const mtf_terrain *t, int i, char *msg, size_t n) {
  const mtf_platform *p = &t->platform[i];
  if (!check_number(p->x0, "X0", msg, n) || !check_number(p->x1, "X1", msg, n) ||
      !check_number(p->z, "Z", msg, n))
    return 0;
  if (!(p->x0 < p->x1)) {
    snprintf(msg, n, "X0 %g must be less than X1 %g", p->x0, p->x1);
    return 0;
  }
  if (i > 0 && p->x0 < t->platform[i - 1].x1) {
    snprintf(msg, n,
             "starts at %g, before the previous platform ends (%g): "
             "platforms must be in order along x and must not overlap",
             p->x0, t->platform[i - 1].x1);
    return 0;
  }
  return 1;
}

static int check_box(const mtf_box *b, char *msg, size_t n) {
  const double v[6] = {b->x, b->y, b->yaw, b->hx, b->hy, b->hz};
  static const char *const names[6] = {"X", "Y", "YAW", "HX", "HY", "HZ"};
  for (int k = 0; k < 6; k++)
    if (!check_number(v[k], names[k], msg, n)) return 0;
  for (int k = 3; k < 6; k++)
    if (!(v[k] > 0)) {
      snprintf(msg, n, "half extent %s must be positive, not %g", names[k], v[k]);
      return 0;
    }
  return 1;
}

int mtf_check(const mtf_terrain *t, char *why, size_t n) {
  if (!t) return failf(why, n, MCP_ERR_ARG, "no terrain");
  if (t->n_platforms < 0 || t->n_platforms > MTF_MAX_PLATFORMS)
    return failf(why, n, MCP_ERR_CONFIG, "%d platforms (at most %d)",
                 t->n_platforms, MTF_MAX_PLATFORMS);
  if (t->n_boxes < 0 || t->n_boxes > MTF_MAX_BOXES)
    return failf(why, n, MCP_ERR_CONFIG, "%d boxes (at most %d)", t->n_boxes,
                 MTF_MAX_BOXES);
  char msg[200];
  for (int i = 0; i < t->n_platforms; i++)
    if (!check_platform(t, i, msg, sizeof msg))
      return failf(why, n, MCP_ERR_CONFIG, "platform %d: %s", i, msg);
  for (int i = 0; i < t->n_boxes; i++)
    if (!check_box(&t->box[i], msg, sizeof msg))
      return failf(why, n, MCP_ERR_CONFIG, "box %d: %s", i, msg);
  return MCP_OK;
}

/* A word for a message: printable ASCII only, at most 16 characters. */
static void printable(const char *w, char out[17]) {
  int i = 0;
  for (; i < 16 && w[i]; i++)
    out[i] = (w[i] >= 0x20 && w[i] < 0x7f) ? w[i] : '?';
  out[i] = 0;
}

/* The next whitespace-separated word of *s (advanced), copied into w. */
static int word(const char **s, char *w, size_t n) {
  const char *p = *s;
  while (*p == ' ' || *p == '\t' || *p == '\r') p++;
  size_t k = 0;
  while (*p && *p != ' ' && *p != '\t' && *p != '\r') {
    if (k + 1 < n) w[k++] = *p;
    p++;
  }
  w[k] = 0;
  *s = p;
  return k > 0;
}

/* Numbers of one item: exactly `count` of them, each a whole number
 * token (strtod must consume all of it), then nothing but a comment. */
static int numbers(const char *rest, const char *kw, const char *const *names,
                   int count, double *out, char *msg, size_t n) {
  char w[MTF_MAX_LINE];
  for (int k = 0; k < count; k++) {
    if (!word(&rest, w, sizeof w)) {
      snprintf(msg, n, "'%s' needs %d numbers, got %d (missing %s)", kw, count,
               k, names[k]);
      return 0;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(w, &end);
    if (end == w || *end) {
      snprintf(msg, n, "%s: not a number: '%.40s'", names[k], w);
      return 0;
    }
    if (!isfinite(v) || errno == ERANGE) {
      snprintf(msg, n, "%s: '%.40s' is not a finite number", names[k], w);
      return 0;
    }
    out[k] = v;
  }
  if (word(&rest, w, sizeof w)) {
    snprintf(msg, n, "unexpected '%.40s' after the %d numbers of '%s'", w,
             count, kw);
    return 0;
  }
  return 1;
}

int mtf_parse(const char *text, const char *name, mtf_terrain *t, char *why,
              size_t n) {
  if (!text || !t) return failf(why, n, MCP_ERR_ARG, "no text or terrain");
  if (!name) name = "terrain";
  t->n_platforms = 0;
  t->n_boxes = 0;
  snprintf(t->source, sizeof t->source, "%s", name);
  static const char *const pnames[3] = {"X0", "X1", "Z"};
  static const char *const bnames[6] = {"X", "Y", "YAW", "HX", "HY", "HZ"};
  const char *p = text;
  char line[MTF_MAX_LINE + 1], kw[32], msg[256];
  for (int lineno = 1; *p; lineno++) {
    const char *eol = strchr(p, '\n');
    size_t len = eol ? (size_t)(eol - p) : strlen(p);
    if (len > MTF_MAX_LINE)
      return failf(why, n, MCP_ERR_CONFIG, "%s:%d: line longer than %d characters",
                   name, lineno, MTF_MAX_LINE);
    memcpy(line, p, len);
    line[len] = 0;
    p = eol ? eol + 1 : p + len;
    char *hash = strchr(line, '#');
    if (hash) *hash = 0;
    const char *rest = line;
    if (!word(&rest, kw, sizeof kw)) continue;
    for (const char *c = line; *c; c++)
      if ((unsigned char)*c < 0x20 && *c != '\t' && *c != '\r')
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: a control character in the line",
                     name, lineno);
    double v[6];
    if (!strcmp(kw, "platform")) {
      if (!numbers(rest, kw, pnames, 3, v, msg, sizeof msg))
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: %s", name, lineno, msg);
      if (t->n_platforms >= MTF_MAX_PLATFORMS)
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: more than %d platforms", name,
                     lineno, MTF_MAX_PLATFORMS);
      t->platform[t->n_platforms] = (mtf_platform){v[0], v[1], v[2]};
      if (!check_platform(t, t->n_platforms, msg, sizeof msg))
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: platform: %s", name, lineno, msg);
      t->platform_line[t->n_platforms++] = lineno;
    } else if (!strcmp(kw, "box")) {
      if (!numbers(rest, kw, bnames, 6, v, msg, sizeof msg))
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: %s", name, lineno, msg);
      if (t->n_boxes >= MTF_MAX_BOXES)
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: more than %d boxes", name,
                     lineno, MTF_MAX_BOXES);
      mtf_box b = {v[0], v[1], v[2], v[3], v[4], v[5]};
      if (!check_box(&b, msg, sizeof msg))
        return failf(why, n, MCP_ERR_CONFIG, "%s:%d: box: %s", name, lineno, msg);
      t->box_line[t->n_boxes] = lineno;
      t->box[t->n_boxes++] = b;
    } else {
      char shown[17];
      printable(kw, shown);
      return failf(why, n, MCP_ERR_CONFIG,
                   "%s:%d: unknown item '%s' (platform X0 X1 Z or box X Y YAW HX HY HZ)",
                   name, lineno, shown);
    }
  }
  if (t->n_platforms == 0 && t->n_boxes == 0)
    return failf(why, n, MCP_ERR_CONFIG, "%s: no platform or box in the file", name);
  return MCP_OK;
}

const char *mtf_where(const mtf_terrain *t, char what, int i, char *buf, size_t n) {
  if (!buf || !n) return "";
  buf[0] = '\0';
  if (!t || !t->source[0]) return buf;
  int line = 0;
  if (what == 'p' && i >= 0 && i < t->n_platforms) line = t->platform_line[i];
  if (what == 'b' && i >= 0 && i < t->n_boxes) line = t->box_line[i];
  if (line > 0)
    snprintf(buf, n, "%s:%d: ", t->source, line);
  else
    snprintf(buf, n, "%s: ", t->source);
  return buf;
}

int mtf_load(const char *path, mtf_terrain *t, char *why, size_t n) {
  if (!path || !t) return failf(why, n, MCP_ERR_ARG, "no path or terrain");
  FILE *f = fopen(path, "rb");
  if (!f) return failf(why, n, MCP_ERR_ARG, "%s: %s", path, strerror(errno));
  char *buf = malloc(MTF_MAX_BYTES + 1);
  if (!buf) {
    fclose(f);
    return failf(why, n, MCP_ERR_SIZE, "%s: out of memory", path);
  }
  size_t len = fread(buf, 1, MTF_MAX_BYTES + 1, f);
  int bad = ferror(f);
  int err_no = errno;
  fclose(f);
  int rc;
  if (bad) {
    rc = failf(why, n, MCP_ERR_ARG, "%s: %s", path, strerror(err_no));
  } else if (len > MTF_MAX_BYTES) {
    rc = failf(why, n, MCP_ERR_ARG, "%s: larger than %d bytes", path, MTF_MAX_BYTES);
  } else {
    buf[len] = 0;
    const char *nul = memchr(buf, 0, len);
    if (nul) {
      int lineno = 1;
      for (const char *c = buf; c < nul; c++) lineno += *c == '\n';
      rc = failf(why, n, MCP_ERR_CONFIG, "%s:%d: a NUL byte in the line", path, lineno);
    } else {
      rc = mtf_parse(buf, path, t, why, n);
    }
  }
  free(buf);
  return rc;
}

int mtf_write(FILE *f, const mtf_terrain *t, const char *comment) {
  if (!f || !t) return MCP_ERR_ARG;
  if (comment) {
    const char *c = comment;
    while (*c) {
      const char *eol = strchr(c, '\n');
      int len = eol ? (int)(eol - c) : (int)strlen(c);
      fprintf(f, "# %.*s\n", len, c);
      c += len + (eol ? 1 : 0);
    }
  }
  if (t->n_platforms > 0) fputs("# platform X0 X1 Z (m)\n", f);
  for (int i = 0; i < t->n_platforms; i++) {
    const mtf_platform *p = &t->platform[i];
    fprintf(f, "platform %.17g %.17g %.17g\n", p->x0, p->x1, p->z);
  }
  if (t->n_boxes > 0) fputs("# box X Y YAW HX HY HZ (m, rad)\n", f);
  for (int i = 0; i < t->n_boxes; i++) {
    const mtf_box *b = &t->box[i];
    fprintf(f, "box %.17g %.17g %.17g %.17g %.17g %.17g\n", b->x, b->y, b->yaw,
            b->hx, b->hy, b->hz);
  }
  return ferror(f) ? MCP_ERR_ARG : MCP_OK;
}

int mtf_save(const char *path, const mtf_terrain *t, const char *comment,
             char *why, size_t n) {
  if (!path || !t) return failf(why, n, MCP_ERR_ARG, "no path or terrain");
  FILE *f = fopen(path, "w");
  if (!f) return failf(why, n, MCP_ERR_ARG, "%s: %s", path, strerror(errno));
  int rc = mtf_write(f, t, comment);
  if (fclose(f) != 0 || rc != MCP_OK)
    return failf(why, n, MCP_ERR_ARG, "%s: write failed: %s", path, strerror(errno));
  return MCP_OK;
}
