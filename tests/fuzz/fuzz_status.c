/* The planner's status message (planner -> world, monitors): decode and
 * the world's check for both domains; what is accepted can be printed. */
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcm.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mcplan_planner_status_t m;
  static uint8_t again[4096];
  const fuzz_world *fw = fuzz_worlds();
  FUZZ_LCM_DECODE(mlcm_status_parse, mcplan_planner_status_t_encode, m, again);
  char name[17];
  mlcm_name_get(m.domain, name);
  FUZZ_CHECK(strlen(name) <= 16);
  for (size_t i = 0; name[i]; i++) FUZZ_CHECK(name[i] >= 0x20 && name[i] < 0x7f);
  for (int k = 0; k < 2; k++) {
    const mcp_domain *d = fw[k].d;
    int r = mlcm_status_check(&m, d, FUZZ_RUN, FUZZ_CYCLE);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
    if (r != MLCM_ACCEPT) continue;
    FUZZ_CHECK(m.best_len >= 0 && m.best_len <= 64);
    FUZZ_CHECK(m.planner_id > 0 && m.other_planners >= 0);
    for (int f = 0; f < MLCM_FAULT__COUNT; f++) FUZZ_CHECK(m.faults[f] >= 0);
    FUZZ_CHECK(m.planner >= 0 && m.planner < MCP_PLANNER__COUNT);
    FUZZ_CHECK(mcp_planner_name((mcp_planner_kind)m.planner) != NULL);
    FUZZ_CHECK(mcp_end_name((mcp_end)m.end) != NULL);
  }
  return 0;
}
