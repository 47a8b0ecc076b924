/* The shared flag parser (mcplan-run, -sim, -planner, -experiment): the
 * input split at NUL bytes into argv, parsed as the programs do. Every
 * refusal comes with a message naming the flag; every accepted value lies
 * in the documented range. */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "mcplan/opts.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static fuzz_args in;
  if (!fuzz_argv(&in, data, size)) return 0;
  mcp_opts o;
  mcp_opts_default(&o);
  char err[512];
  int refused = 0;
  for (int i = 1; i < in.argc; i++) {
    err[0] = '\0';
    const char *flag = in.argv[i];
    int rc = mcp_opts_parse_one(&o, in.argc, in.argv, &i, err, sizeof err);
    FUZZ_CHECK(rc == -1 || rc == 0 || rc == 1);
    if (rc < 0) {
      FUZZ_CHECK(err[0] != '\0' && strstr(err, flag) != NULL);
      refused = 1;
      break;
    }
    FUZZ_CHECK(i < in.argc);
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
  if (in.argc > 1) {
    double d;
    long l;
    uint64_t u;
    if (!mcp_opts_double(in.argv[1], -1e3, 1e3, &d)) FUZZ_CHECK(d >= -1e3 && d <= 1e3);
    if (!mcp_opts_int(in.argv[1], -5, 5, &l)) FUZZ_CHECK(l >= -5 && l <= 5);
    (void)mcp_opts_u64(in.argv[1], &u);
  }
  return 0;
}
