/* The state message (world -> planner): decode, then the planner's check
 * against both domains. Decoding accepts exactly the inputs that
 * re-encode to the same bytes: as the current version, or as version 2
 * (an older sender's, taken as one without contact flags). Then each input is also "repaired" into a
 * self-consistent message for each domain (its name, size, terrain and
 * named fields set from the snapshot, which is left as the fuzzer made
 * it): the check must accept it exactly when the domain's own validate()
 * accepts the snapshot, and the simulator must then run a cycle from it
 * without harm, as the planner will. This is what reaches the simulators
 * with hostile states (it found an endless loop in Cassie's yaw wrap). */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcm.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mcplan_robot_state_t m, fix;
  static mcplan_robot_state_v2_t old;
  static uint8_t again[16384];
  const fuzz_world *fw = fuzz_worlds();
  if (size > (size_t)1 << 20) return 0;
  if (mlcm_state_parse(data, (int)size, &m) != MLCM_ACCEPT) return 0;
  FUZZ_ACCEPT();
  int n = mcplan_robot_state_t_encode(again, 0, sizeof again, &m);
  if (n != (int)size || memcmp(again, data, size)) {
    FUZZ_CHECK(mcplan_robot_state_v2_t_decode(data, 0, (int)size, &old) == (int)size);
    n = mcplan_robot_state_v2_t_encode(again, 0, sizeof again, &old);
    FUZZ_CHECK(n == (int)size && !memcmp(again, data, size));
    FUZZ_CHECK(m.n_contacts == 0);
  }
  for (int k = 0; k < 2; k++) {
    const mcp_domain *d = fw[k].d;
    int r = mlcm_state_check(&m, d, fw[k].terrain_id, fw[k].scratch);
    FUZZ_CHECK(FUZZ_REASON_OK(r));

    fix = m;
    mlcm_name_put(fix.domain, d->name);
    fix.state_size = (int32_t)d->state_size;
    fix.terrain_id = fw[k].terrain_id;
    fix.run_id = fix.run_id ? fix.run_id : 1;
    fix.cycle = fix.cycle < 0 ? 0 : fix.cycle;
    fix.executing = (int16_t)((fix.executing % d->n_actions + d->n_actions) % d->n_actions);
    /* the fuzzer's contact flags, made well formed */
    int felt[MLCM_FEET] = {fix.contact[0] & 1, fix.contact[1] & 1};
    mlcm_state_contacts_put(&fix, felt, fix.n_contacts ? MLCM_FEET : 0);
    memcpy(fw[k].scratch, fix.state, d->state_size);
    if (d->validate(d->ctx, fw[k].scratch) != MCP_OK) {
      FUZZ_CHECK(mlcm_state_check(&fix, d, fw[k].terrain_id, fw[k].scratch) != MLCM_ACCEPT);
      continue;
    }
    mcp_obs o;
    d->observe(d->ctx, fw[k].scratch, &o);
    if (!isfinite(o.t) || !isfinite(o.x) || !isfinite(o.z) || !isfinite(o.pitch) ||
        !isfinite(o.vx) || o.t < 0)
      continue; /* rejected as a value: fine either way */
    fix.t = o.t;
    fix.x = o.x;
    fix.z = o.z;
    fix.height = o.z;
    fix.pitch = o.pitch;
    fix.vx = o.vx;
    r = mlcm_state_check(&fix, d, fw[k].terrain_id, fw[k].scratch);
    FUZZ_CHECK(r == MLCM_ACCEPT);
    mcp_features f = {0};
    int e = d->advance(d->ctx, fw[k].scratch, fix.executing, d->cycle, &f);
    FUZZ_CHECK(e == MCP_OK || e == MCP_ERR_STATE);
  }
  return 0;
}
