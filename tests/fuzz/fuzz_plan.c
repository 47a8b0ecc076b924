/* The planner's plan message (planner -> people: the lcm-spy plan view,
 * lcm-log-svg): decode, and the check with and without each domain; what
 * is accepted keeps the invariants its readers rely on. */
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcm.h"
#include "lcm/plan.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mcplan_planner_plan_t m;
  static uint8_t again[8192];
  const fuzz_world *fw = fuzz_worlds();
  FUZZ_LCM_DECODE(mlcm_plan_parse, mcplan_planner_plan_t_encode, m, again);
  for (int k = -1; k < 2; k++) {
    const mcp_domain *d = k < 0 ? NULL : fw[k].d;
    int r = mlcm_plan_check(&m, d);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
    if (r != MLCM_ACCEPT) continue;
    FUZZ_CHECK(m.plan_len >= 0 && m.plan_len <= MCPLAN_PLANNER_PLAN_T_MAX_PLAN);
    FUZZ_CHECK(m.n_points == 0 || m.n_points == m.plan_len + 1);
    FUZZ_CHECK(m.n_actions >= 1 && m.n_actions <= MCPLAN_PLANNER_PLAN_T_MAX_ACTIONS);
    FUZZ_CHECK(m.falls >= 0 && m.falls <= m.rollouts);
    for (int i = 0; i < m.plan_len; i++) FUZZ_CHECK(m.plan[i] >= 0 && m.plan[i] < m.n_actions);
    for (int a = 0; a < m.n_actions; a++) {
      char name[17];
      mlcm_name_get(m.action_names + 16 * a, name);
      FUZZ_CHECK(name[0] != 0);
      if (d) FUZZ_CHECK(!strcmp(name, d->action_names[a]));
    }
    FUZZ_CHECK(mcp_planner_name((mcp_planner_kind)m.planner) != NULL);
  }
  return 0;
}
