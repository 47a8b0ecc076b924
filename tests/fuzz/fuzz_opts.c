/* The shared flag parser (mcplan-run, -sim, -planner, -experiment): the
 * input split at NUL bytes into argv, parsed as the programs do. Every
 * refusal comes with a message naming the flag; every accepted value lies
 * in the documented range. */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "mcplan/opts.h"

enum { MAX_ARGS = 64 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char buf[4096 + 1];
  if (size > sizeof buf - 1) return 0;
  memcpy(buf, data, size);
  buf[size] = '\0';
  char *argv[MAX_ARGS + 1];
  int argc = 0;
  argv[argc++] = "fuzz";
  for (size_t at = 0; at < size && argc < MAX_ARGS;) {
    argv[argc++] = buf + at;
    at += strlen(buf + at) + 1;
  }
  argv[argc] = NULL;
  mcp_opts o;
  mcp_opts_default(&o);
  char err[512];
  int refused = 0;
  for (int i = 1; i < argc; i++) {
    err[0] = '\0';
    const char *flag = argv[i];
    int rc = mcp_opts_parse_one(&o, argc, argv, &i, err, sizeof err);
    FUZZ_CHECK(rc == -1 || rc == 0 || rc == 1);
    if (rc < 0) {
      FUZZ_CHECK(err[0] != '\0' && strstr(err, flag) != NULL);
      refused = 1;
      break;
    }
    FUZZ_CHECK(i < argc);
  }
  /* Every argument taken: the flags are accepted. */
  if (!refused) FUZZ_ACCEPT();
  FUZZ_CHECK(isfinite(o.planner.horizon) && o.planner.horizon > 0);
  FUZZ_CHECK(isfinite(o.planner.budget) && o.planner.budget > 0);
  FUZZ_CHECK(isfinite(o.episode.duration) && o.episode.duration > 0);
  FUZZ_CHECK(isfinite(o.episode.noise) && o.episode.noise >= 0);
  FUZZ_CHECK(o.planner.threads >= 1 && o.planner.threads <= MCP_MAX_THREADS);
  FUZZ_CHECK(o.planner.batch >= 1 && o.planner.batch <= MCP_MAX_BATCH);
  FUZZ_CHECK(o.planner.max_nodes >= 0);
  /* The number readers on their own, on the first argument. */
  if (argc > 1) {
    double d;
    long l;
    uint64_t u;
    if (!mcp_opts_double(argv[1], -1e3, 1e3, &d)) FUZZ_CHECK(d >= -1e3 && d <= 1e3);
    if (!mcp_opts_int(argv[1], -5, 5, &l)) FUZZ_CHECK(l >= -5 && l <= 5);
    (void)mcp_opts_u64(argv[1], &u);
  }
  return 0;
}
