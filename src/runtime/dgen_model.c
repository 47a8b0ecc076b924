/* Learned generators' model files (models/dgen-learned.txt), read here
 * in the runtime, with the other files a program loads: text input is
 * parsed above the planners, which allocate nothing and see only the
 * parsed weights (mcp_dgen_model in the planner's config). Small,
 * line-oriented and strict, with FILE:LINE errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/runtime.h"

static int fail(char *why, size_t n, const char *file, int line,
                const char *what) {
  snprintf(why, n, "%s:%d: %s", file, line, what);
  return MCP_ERR_CONFIG;
}

int mcp_dgen_model_parse(const char *text, const char *file,
                         mcp_dgen_model *m, char *why, size_t wn) {
  if (!text || !m || !why) return MCP_ERR_ARG;
  if (!file) file = "model";
  memset(m, 0, sizeof *m);
  mcp_dgen_model t;
  memset(&t, 0, sizeof t);
  int line = 0, stage = 0, nw = 0, n_actions = 0, nf = 0;
  char buf[256];
  for (const char *s = text; *s;) {
    size_t len = strcspn(s, "\n");
    line++;
    if (len >= sizeof buf) return fail(why, wn, file, line, "line too long");
    memcpy(buf, s, len);
    buf[len] = '\0';
    s += len + (s[len] == '\n');
    char *c = strchr(buf, '#');
    if (c) *c = '\0';
    char *tok[4];
    int nt = 0;
    char *save = NULL;
    for (char *w = strtok_r(buf, " \t\r", &save); w;
         w = strtok_r(NULL, " \t\r", &save)) {
      if (nt == 4) return fail(why, wn, file, line, "too many fields");
      tok[nt++] = w;
    }
    if (nt == 0) continue;
    if (stage == 0) {
      if (nt != 2 || strcmp(tok[0], "mcplan-dgen-model") || strcmp(tok[1], "1"))
        return fail(why, wn, file, line,
                    "expected 'mcplan-dgen-model 1' (not a model file of "
                    "this version)");
      stage = 1;
    } else if (stage == 1) {
      char *end;
      long v = nt == 2 && !strcmp(tok[0], "actions") ? strtol(tok[1], &end, 10) : 0;
      if (nt != 2 || strcmp(tok[0], "actions") || *end || v < 1 ||
          v > MCP_MAX_ACTIONS)
        return fail(why, wn, file, line, "expected 'actions N', N in [1, 16]");
      n_actions = (int)v;
      nf = mcp_dgen_feature_count(n_actions);
      stage = 2;
    } else {
      if (nw == nf) return fail(why, wn, file, line, "more weights than features");
      const char *want = mcp_dgen_feature_name(nw, n_actions);
      if (nt != 3 || strcmp(tok[0], "w") || strcmp(tok[1], want)) {
        char what[96];
        snprintf(what, sizeof what, "expected 'w %s VALUE'", want);
        return fail(why, wn, file, line, what);
      }
      char *end;
      double v = strtod(tok[2], &end);
      if (*end || end == tok[2] || !isfinite(v)) {
        char what[96];
        snprintf(what, sizeof what, "weight of %s is not a finite number", want);
        return fail(why, wn, file, line, what);
      }
      t.w[nw++] = v;
    }
  }
  if (stage == 0) {
    snprintf(why, wn, "%s: empty: not a model file", file);
    return MCP_ERR_CONFIG;
  }
  if (stage == 1) return fail(why, wn, file, line, "ends before 'actions N'");
  if (nw < nf) {
    char what[96];
    snprintf(what, sizeof what, "ends after %d of %d weights", nw, nf);
    return fail(why, wn, file, line, what);
  }
  t.n_actions = n_actions;
  *m = t;
  return MCP_OK;
}
