/* The action message (planner -> world): decode and the world's check for
 * both domains; an accepted action names an action of the table with the
 * table's own parameters. */
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcm.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mcplan_action_cmd_t m;
  static uint8_t again[4096];
  const fuzz_world *fw = fuzz_worlds();
  FUZZ_LCM_DECODE(mlcm_action_parse, mcplan_action_cmd_t_encode, m, again);
  for (int k = 0; k < 2; k++) {
    const mcp_domain *d = fw[k].d;
    int r = mlcm_action_check(&m, d, FUZZ_RUN, FUZZ_CYCLE);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
    if (r == MLCM_ACCEPT)
      FUZZ_CHECK(m.action >= 0 && m.action < d->n_actions && m.planner_id > 0);
    /* The checks must not depend on the cycle they are asked about. */
    r = mlcm_action_check(&m, d, m.run_id, m.cycle);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
  }
  return 0;
}
