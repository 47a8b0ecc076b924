/* Model lookup relative to the running program (see model_path.h). */
#include "runtime/model_path.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mcplan/domain.h"

/* The directory holding the running program (Linux: /proc/self/exe), or
 * 0 when it cannot be read. */
static int exe_dir(char *buf, size_t n) {
  if (n < 2) return 0;
  ssize_t len = readlink("/proc/self/exe", buf, n - 1);
  if (len <= 0 || (size_t)len >= n - 1) return 0;
  buf[len] = '\0';
  char *slash = strrchr(buf, '/');
  if (!slash) return 0;
  *slash = '\0';
  return 1;
}

/* Append ", path" (or the first "path") to the list of paths tried. */
static void tried(char *list, size_t n, const char *path) {
  size_t used = strlen(list);
  if (used + 1 < n)
    snprintf(list + used, n - used, "%s%s", used ? ", " : "", path);
}

int mcp_model_path(const char *given, const char *file, char *buf, size_t n,
                   char *why, size_t why_len) {
  char dummy[8];
  if (!why) {
    why = dummy;
    why_len = sizeof dummy;
  }
  if (!file || !buf || n == 0) {
    snprintf(why, why_len, "no model file or buffer");
    return MCP_ERR_ARG;
  }
  if (given) {
    if (access(given, R_OK) != 0) {
      snprintf(why, why_len, "cannot read model %s (--model): %s", given,
               strerror(errno));
      return MCP_ERR_ARG;
    }
    snprintf(buf, n, "%s", given);
    return MCP_OK;
  }
  const char *env = getenv(MCP_MODEL_DIR_ENV);
  if (env && *env) {
    snprintf(buf, n, "%s/%s", env, file);
    if (access(buf, R_OK) == 0) return MCP_OK;
    snprintf(why, why_len, "cannot read model %s (from $" MCP_MODEL_DIR_ENV "): %s; unset " MCP_MODEL_DIR_ENV " or give --model FILE",
             buf, strerror(errno));
    return MCP_ERR_ARG;
  }
  char list[1536] = "";
  snprintf(buf, n, "models/%s", file);
  if (access(buf, R_OK) == 0) return MCP_OK;
  tried(list, sizeof list, buf);
  char dir[1024];
  if (exe_dir(dir, sizeof dir)) {
    int w = snprintf(buf, n, "%s/../share/mcplan/models/%s", dir, file);
    if (w > 0 && (size_t)w < n && access(buf, R_OK) == 0) return MCP_OK;
    tried(list, sizeof list, buf);
  } else {
    tried(list, sizeof list, "(the program's own directory: /proc/self/exe unreadable)");
  }
  snprintf(why, why_len,
           "model %s not found; tried %s; give --model FILE "
           "or set " MCP_MODEL_DIR_ENV,
           file, list);
  return MCP_ERR_ARG;
}
