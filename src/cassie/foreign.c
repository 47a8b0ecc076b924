/* Loading a Cassie model not written for mcplan (see foreign.h). */
#include "cassie/foreign.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/cassie.h"
#include "mcplan/domain.h"

/* Room for the text of one model with its includes: Menagerie's Cassie
 * is 18 kB. */
#define MAX_TEXT (4 << 20)
#define MAX_DEPTH 8

int cas_model_is_native(const mjModel *m) {
  return m->opt.collision == mjCOL_PAIR && mj_name2id(m, mjOBJ_GEOM, "floor") >= 0 &&
         mj_name2id(m, mjOBJ_GEOM, "barrier0") >= 0 &&
         mj_name2id(m, mjOBJ_GEOM, "left-sole") >= 0 &&
         mj_name2id(m, mjOBJ_GEOM, "right-sole") >= 0 &&
         mj_name2id(m, mjOBJ_SITE, "left-foot") >= 0 &&
         mj_name2id(m, mjOBJ_SITE, "right-foot") >= 0;
}

/* A growing text. */
typedef struct text {
  char *s;
  size_t len, cap;
  int bad;
} text;

static void put(text *t, const char *s, size_t n) {
  if (t->bad) return;
  if (t->len + n + 1 > t->cap) {
    size_t cap = t->cap ? t->cap : 4096;
    while (cap < t->len + n + 1) cap *= 2;
    char *p = cap <= MAX_TEXT ? realloc(t->s, cap) : NULL;
    if (!p) {
      t->bad = 1;
      return;
    }
    t->s = p;
    t->cap = cap;
  }
  memcpy(t->s + t->len, s, n);
  t->len += n;
  t->s[t->len] = '\0';
}

static void puts_(text *t, const char *s) { put(t, s, strlen(s)); }

static char *read_all(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *buf = NULL;
  if (fseek(f, 0, SEEK_END) == 0) {
    long n = ftell(f);
    if (n >= 0 && n < MAX_TEXT && fseek(f, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)n + 1)) != NULL) {
      if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
      } else {
        buf[n] = '\0';
        *len = (size_t)n;
      }
    }
  }
  fclose(f);
  return buf;
}

/* The next "<tag" (followed by a space, '/' or '>') at or after `from`,
 * outside comments; NULL if none. */
static const char *find_tag(const char *from, const char *tag) {
  size_t tl = strlen(tag);
  for (const char *p = from; (p = strchr(p, '<')) != NULL;) {
    if (!strncmp(p, "<!--", 4)) {
      const char *e = strstr(p + 4, "-->");
      if (!e) return NULL;
      p = e + 3;
      continue;
    }
    if (!strncmp(p + 1, tag, tl) && strchr(" \t\r\n/>", p[1 + tl])) return p;
    p++;
  }
  return NULL;
}

/* The value of attribute `key` in the tag starting at `tag` (up to its
 * '>'), copied into out; 0 if absent. */
static int attr(const char *tag, const char *key, char *out, size_t n) {
  const char *end = strchr(tag, '>');
  size_t kl = strlen(key);
  for (const char *p = tag + 1; p && p < end; p++) {
    if ((p[-1] == ' ' || p[-1] == '\t' || p[-1] == '\n' || p[-1] == '\r') &&
        !strncmp(p, key, kl)) {
      const char *q = p + kl;
      while (*q == ' ') q++;
      if (*q != '=') continue;
      q++;
      while (*q == ' ') q++;
      char quote = *q;
      if (quote != '"' && quote != '\'') continue;
      const char *v = q + 1, *ve = strchr(v, quote);
      if (!ve || ve > end) return 0;
      size_t vl = (size_t)(ve - v);
      if (vl >= n) return 0;
      memcpy(out, v, vl);
      out[vl] = '\0';
      return 1;
    }
  }
  return 0;
}

/* `src` with every <include file=...> replaced by the included file's
 * children of <mujoco> (as MuJoCo includes them), files relative to
 * `dir`. */
static int inline_includes(text *out, const char *src, const char *dir, int depth,
                           char *why, size_t n) {
  const char *p = src;
  for (const char *inc; (inc = find_tag(p, "include")) != NULL;) {
    const char *end = strchr(inc, '>');
    char file[512];
    if (!end || !attr(inc, "file", file, sizeof file)) {
      snprintf(why, n, "an <include> without a file");
      return MCP_ERR_CONFIG;
    }
    if (depth >= MAX_DEPTH) {
      snprintf(why, n, "includes nested deeper than %d", MAX_DEPTH);
      return MCP_ERR_CONFIG;
    }
    put(out, p, (size_t)(inc - p));
    char path[1024];
    snprintf(path, sizeof path, "%s%s", file[0] == '/' ? "" : dir, file);
    size_t len = 0;
    char *sub = read_all(path, &len);
    if (!sub) {
      snprintf(why, n, "cannot read included %s", path);
      return MCP_ERR_CONFIG;
    }
    /* the children of its <mujoco> element */
    const char *open = find_tag(sub, "mujoco"), *body = open ? strchr(open, '>') : NULL;
    char *close = NULL;
    for (char *c = sub; (c = strstr(c, "</mujoco>")) != NULL; c++) close = c;
    if (!body || !close || close < body) {
      snprintf(why, n, "included %s has no <mujoco> element", path);
      free(sub);
      return MCP_ERR_CONFIG;
    }
    *close = '\0';
    int rc = inline_includes(out, body + 1, dir, depth + 1, why, n);
    free(sub);
    if (rc) return rc;
    p = end + 1;
  }
  puts_(out, p);
  return MCP_OK;
}

/* The end of the opening tag of <body name="NAME">, where a child goes;
 * NULL if there is none (or it is empty: <body .../>). */
static const char *body_inside(const char *s, const char *name) {
  for (const char *b = s; (b = find_tag(b, "body")) != NULL; b++) {
    char v[128];
    const char *end = strchr(b, '>');
    if (end && attr(b, "name", v, sizeof v) && !strcmp(v, name))
      return end[-1] == '/' ? NULL : end + 1;
  }
  return NULL;
}

/* The collision bits of the robot's (non-static) geoms, or'ed. */
static void robot_bits(const mjModel *m, int *contype, int *conaff) {
  *contype = *conaff = 0;
  for (int g = 0; g < m->ngeom; g++) {
    if (m->body_weldid[m->geom_bodyid[g]] == 0) continue;
    *contype |= m->geom_contype[g];
    *conaff |= m->geom_conaffinity[g];
  }
}

static int has_floor(const mjModel *m) {
  for (int g = 0; g < m->ngeom; g++)
    if (m->geom_bodyid[g] == 0 && m->geom_type[g] == mjGEOM_PLANE) return 1;
  return 0;
}

static void add(char *note, size_t nn, const char *what) {
  size_t used = strlen(note);
  if (used < nn) snprintf(note + used, nn - used, "%s%s", used ? ", " : "", what);
}

mjModel *cas_model_load(const char *path, int *foreign, char *note, size_t nn,
                        char *why, size_t n) {
  char err[512] = "";
  *foreign = 0;
  if (nn) note[0] = '\0';
  mjModel *m0 = mj_loadXML(path, NULL, err, sizeof err);
  if (!m0) {
    snprintf(why, n, "cannot load %s: %s", path, err);
    return NULL;
  }
  if (cas_model_is_native(m0)) return m0;
  if (m0->nq != CAS_PORT_NQ || m0->nv != CAS_PORT_NV || m0->nu != CAS_PORT_NU) {
    snprintf(why, n,
             "%s: cassie model sizes differ from models/cassie.xml (nq %d, nv %d, "
             "nu %d; a Cassie has 35, 32, 10)",
             path, m0->nq, m0->nv, m0->nu);
    mj_deleteModel(m0);
    return NULL;
  }
  *foreign = 1;
  int contype, conaff;
  robot_bits(m0, &contype, &conaff);
  int need_floor = !has_floor(m0);
  int need_pool = mj_name2id(m0, mjOBJ_GEOM, "barrier0") < 0;
  int need_site[2] = {mj_name2id(m0, mjOBJ_SITE, "left-foot") < 0,
                      mj_name2id(m0, mjOBJ_SITE, "right-foot") < 0};
  mj_deleteModel(m0);
  if (!contype) {
    snprintf(why, n, "%s: no robot geom collides with anything (contype 0)", path);
    return NULL;
  }

  /* The text, includes inlined, with the additions. */
  char dir[1024] = "";
  const char *slash = strrchr(path, '/');
  if (slash && (size_t)(slash - path) + 2 < sizeof dir) {
    memcpy(dir, path, (size_t)(slash - path) + 1);
    dir[slash - path + 1] = '\0';
  }
  size_t len = 0;
  char *raw = read_all(path, &len);
  text src = {0}, out = {0};
  mjModel *m = NULL;
  mjVFS *vfs = NULL;
  if (!raw) {
    snprintf(why, n, "cannot read %s", path);
    goto done;
  }
  if (inline_includes(&src, raw, dir, 0, why, n)) goto done;
  if (src.bad) {
    snprintf(why, n, "%s: model text too large", path);
    goto done;
  }
  static const char *const feet[2] = {"left-foot", "right-foot"};
  const char *at[3] = {NULL, NULL, NULL}; /* insertion points, in text order */
  const char *what[3] = {NULL, NULL, NULL};
  for (int l = 0; l < 2; l++) {
    if (!need_site[l]) continue;
    at[l] = body_inside(src.s, feet[l]);
    if (!at[l]) {
      snprintf(why, n, "%s: no body '%s' to put the controller's foot site in", path,
               feet[l]);
      goto done;
    }
    what[l] = feet[l];
  }
  const char *wb = NULL;
  for (char *c = src.s; (c = strstr(c, "</worldbody>")) != NULL; c++) wb = c;
  if (!wb) {
    snprintf(why, n, "%s: no </worldbody>", path);
    goto done;
  }
  if (need_floor || need_pool) {
    at[2] = wb;
    what[2] = "world";
  }
  /* copy with insertions, earliest first */
  const char *p = src.s;
  for (;;) {
    int k = -1;
    for (int i = 0; i < 3; i++)
      if (at[i] && at[i] >= p && (k < 0 || at[i] < at[k])) k = i;
    if (k < 0) break;
    put(&out, p, (size_t)(at[k] - p));
    char buf[256];
    if (k < 2) {
      snprintf(buf, sizeof buf,
               "<site name=\"%s\" size=\"0.01\" pos=\"" CAS_FOOT_SITE_POS "\"/>", what[k]);
      puts_(&out, buf);
    } else {
      if (need_floor) {
        /* contact parameters from the model's defaults, as its own scene's
         * floor would take them */
        snprintf(buf, sizeof buf,
                 "<geom name=\"floor\" type=\"plane\" size=\"0 0 0.125\" contype=\"0\" "
                 "conaffinity=\"%d\" condim=\"3\" rgba=\"0.3 0.4 0.5 1\"/>\n",
                 contype);
        puts_(&out, buf);
      }
      if (need_pool) {
        /* massless, as models/cassie.xml's: a static body's mass moves
         * nothing, but the controller weighs the whole model */
        puts_(&out,
              "<body name=\"mcplan-boxes\">\n<inertial pos=\"0 0 0\" mass=\"1e-9\" "
              "diaginertia=\"1e-12 1e-12 1e-12\"/>\n");
        for (int i = 0; i < CAS_MAX_BARRIERS; i++) {
          snprintf(buf, sizeof buf,
                   "<geom name=\"barrier%d\" type=\"box\" size=\"0.1 0.6 0.5\" "
                   "pos=\"0 %d -5\" contype=\"0\" conaffinity=\"%d\" condim=\"3\" "
                   "rgba=\"0.8 0.3 0.2 1\"/>\n",
                   i, 100 + i, contype);
          puts_(&out, buf);
        }
        puts_(&out, "</body>\n");
      }
    }
    p = at[k];
    at[k] = NULL;
  }
  puts_(&out, p);
  if (out.bad) {
    snprintf(why, n, "%s: model text too large", path);
    goto done;
  }
  /* compiled from memory under the file's own name, so that its asset
   * directories resolve as they would from the file */
  vfs = malloc(sizeof *vfs);
  if (!vfs) {
    snprintf(why, n, "out of memory");
    goto done;
  }
  mj_defaultVFS(vfs);
  if (mj_makeEmptyFileVFS(vfs, path, (int)out.len) != 0) {
    snprintf(why, n, "%s: cannot make a virtual file", path);
    goto done;
  }
  memcpy(vfs->filedata[vfs->nfile - 1], out.s, out.len);
  m = mj_loadXML(path, vfs, err, sizeof err);
  if (!m) {
    snprintf(why, n, "cannot load %s with floor, boxes and foot sites added: %s", path, err);
    goto done;
  }
  if (need_floor) add(note, nn, "a floor plane");
  if (need_pool) add(note, nn, "64 box geoms (the obstacle capacity)");
  if (need_site[0] || need_site[1]) add(note, nn, "the controller's foot sites");
done:
  if (vfs) {
    mj_deleteVFS(vfs);
    free(vfs);
  }
  free(raw);
  free(src.s);
  free(out.s);
  return m;
}
