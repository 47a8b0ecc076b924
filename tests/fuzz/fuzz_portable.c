/* The portable state of a state message (a robot's: no snapshot), as the
 * planner takes it: for both domains, mlcm_state_check_world from the
 * portable part only must give a reason or accept; then the message's
 * portable fields are "repaired" into the domain's counts and imported
 * (mcp_world_import) as the planner's model would import them, and an
 * imported state must validate and simulate a cycle without harm. This is
 * what reaches the simulators with hostile portable states. */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcm.h"
#include "lcm/robot.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mcplan_robot_state_t m;
  const fuzz_world *fw = fuzz_worlds();
  if (size > (size_t)1 << 20) return 0;
  if (mlcm_state_parse(data, (int)size, &m) != MLCM_ACCEPT) return 0;
  FUZZ_ACCEPT();
  for (int k = 0; k < 2; k++) {
    const mcp_domain *d = fw[k].d;
    int r = mlcm_state_check_world(&m, fw[k].w, fw[k].terrain_id, 1, fw[k].scratch);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
    mcp_portable p;
    if (mlcm_portable_get(&m, &p) != MLCM_ACCEPT) continue;
    /* The domain's own counts, the fuzzer's values. */
    mcp_portable q;
    mcp_world_start(fw[k].w, fw[k].scratch);
    FUZZ_CHECK(mcp_world_export(fw[k].w, fw[k].scratch, &q) == MCP_OK);
    p.layout = MCP_PORTABLE_LAYOUT;
    p.nq = q.nq;
    p.nv = q.nv;
    if (p.nmem > q.nmem) p.nmem = q.nmem;
    int e = mcp_world_import(fw[k].w, &p, fw[k].scratch);
    FUZZ_CHECK(e == MCP_OK || e == MCP_ERR_STATE);
    if (e != MCP_OK) continue;
    FUZZ_CHECK(d->validate(d->ctx, fw[k].scratch) == MCP_OK);
    mcp_features f = {0};
    int a = (m.executing % d->n_actions + d->n_actions) % d->n_actions;
    e = d->advance(d->ctx, fw[k].scratch, a, d->cycle, &f);
    FUZZ_CHECK(e == MCP_OK || e == MCP_ERR_STATE);
  }
  return 0;
}
