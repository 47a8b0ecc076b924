/* Running the programs from tests: their path in the build directory
 * ($BUILD), their output captured, and wall-clock members dropped from JSON
 * so identical runs compare equal. */
#include "cli.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <cmocka.h>

const char *cli_program(const char *name) {
  static char path[4][512];
  static int k;
  const char *build = getenv("BUILD");
  char *p = path[k++ % 4];
  snprintf(p, sizeof path[0], "%s/%s", build && *build ? build : "build", name);
  return p;
}

int cli_run(const char *cmd, char *out, size_t cap) {
  FILE *f = popen(cmd, "r");
  if (!f) return -1;
  size_t n = 0;
  if (out && cap) {
    n = fread(out, 1, cap - 1, f);
    out[n] = 0;
  }
  char sink[4096];
  while (fread(sink, 1, sizeof sink, f) > 0) {
  }
  int st = pclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int span_has(const char *a, const char *b, const char *word) {
  size_t n = strlen(word);
  for (const char *q = a; q + n <= b; q++)
    if (!strncmp(q, word, n)) return 1;
  return 0;
}

void cli_strip_wall(const char *json, char *out, size_t cap) {
  size_t o = 0;
  const char *p = json;
  while (*p && o + 1 < cap) {
    if (*p == '"') {
      const char *end = strchr(p + 1, '"');
      if (end && span_has(p, end, "wall")) {
        /* Skip the key, its value and the separator after it. */
        const char *q = end + 1;
        while (*q && *q != ',' && *q != '}') q++;
        if (*q == ',') q++;
        while (*q == ' ') q++;
        p = q;
        continue;
      }
    }
    out[o++] = *p++;
  }
  out[o] = 0;
}

void cli_expect(const char *name, const char *args, int status, ...) {
  static char cmd[2048], out[16384];
  snprintf(cmd, sizeof cmd, "%s %s 2>&1", cli_program(name), args);
  int rc = cli_run(cmd, out, sizeof out);
  if (status == CLI_FAILS ? rc == 0 : rc != status)
    fail_msg("%s: exit %d, not %d; it said:\n%s", cmd, rc, status, out);
  va_list ap;
  va_start(ap, status);
  for (const char *says; (says = va_arg(ap, const char *));)
    if (!strstr(out, says)) fail_msg("%s: no '%s' in:\n%s", cmd, says, out);
  va_end(ap);
}
