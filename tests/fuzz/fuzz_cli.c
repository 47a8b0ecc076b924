/* The LCM programs' flag loop (mlcm_cli_parse: mcplan-sim's and
 * mcplan-planner's shared flags, the LCM URL and channels, and the
 * injected faults --fault-*): the input split at NUL bytes into argv.
 * Every refusal names the flag it refused (or the unknown one); every
 * accepted fault setting lies in its documented range. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fuzz.h"
#include "mcplan/lcm.h"
#include "mcplan/opts.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static fuzz_args in;
  if (!fuzz_argv(&in, data, size)) return 0;
  mcp_opts o;
  mcp_opts_default(&o);
  mlcm_cli c;
  mlcm_cli_default(&c);
  char err[512];
  err[0] = '\0';
  int rc = mlcm_cli_parse(&o, &c, NULL, NULL, in.argc, in.argv, err, sizeof err);
  FUZZ_CHECK(rc == 0 || rc == MCP_ERR_ARG);
  if (rc) {
    /* The message names one of the arguments given: the refused flag, or
     * the argument that is no flag at all, quoted ('' for an empty one; its
     * first 80 bytes and "..." when longer). */
    int named = 0;
    for (int i = 1; i < in.argc && !named; i++) {
      char quoted[4096 + 32];
      snprintf(quoted, sizeof quoted, "unknown flag '%.80s%s'", in.argv[i],
               strlen(in.argv[i]) > 80 ? "..." : "");
      named = (in.argv[i][0] == '-' && strstr(err, in.argv[i]) != NULL) || strstr(err, quoted) != NULL;
    }
    FUZZ_CHECK(err[0] != '\0' && named);
    return 0;
  }
  FUZZ_ACCEPT();
  const mlcm_fault_cfg *f = &c.fault;
  FUZZ_CHECK(f->drop >= 0 && f->drop <= 1 && f->dup >= 0 && f->dup <= 1);
  FUZZ_CHECK(f->reorder >= 0 && f->reorder <= 1);
  FUZZ_CHECK(isfinite(f->delay) && f->delay >= 0 && f->delay <= 10);
  FUZZ_CHECK(c.ch_state && c.ch_state[0] && c.ch_action && c.ch_action[0]);
  FUZZ_CHECK(isfinite(o.planner.budget) && o.planner.budget > 0);
  return 0;
}
