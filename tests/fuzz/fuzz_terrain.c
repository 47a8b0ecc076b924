/* The terrain message (world -> planner): decode and check. An accepted
 * terrain has finite, ordered, non-overlapping platforms and carries its
 * own fingerprint. Each input is checked again with its fingerprint made
 * right, so the platform checks are reached by mutated platforms too.
 * Then the planner's own path (mlcm_terrain_accept, the source it builds
 * its model from: the lists) for both domains, and for biped2d the model
 * itself is built on those lists, as the planner would. */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcm.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mcplan_terrain_t m;
  static uint8_t again[32768];
  FUZZ_LCM_DECODE(mlcm_terrain_parse, mcplan_terrain_t_encode, m, again);
  const fuzz_world *fw = fuzz_worlds();
  static mcplan_terrain_t acc;
  for (int k = 0; k < 2; k++) {
    int r = mlcm_terrain_accept(data, (int)size, fw[k].d, &acc);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
    if (r != MLCM_ACCEPT) continue;
    mlcm_terrain_src src;
    mlcm_terrain_source(&acc, &src);
    FUZZ_CHECK(strlen(src.kind) <= 16);
    if (k != 0) continue;
    mcp_world_cfg wc = {"biped2d", NULL, 0, NULL};
    mlcm_terrain_world_cfg(&src, &wc);
    char why[256];
    mcp_world *w = mcp_world_create_on(&wc, &src.data, why, sizeof why);
    if (w) mcp_world_free(w);
    else FUZZ_CHECK(why[0] != '\0');
  }
  int64_t id = mlcm_terrain_id(&m);
  FUZZ_CHECK(id != 0);
  int r = mlcm_terrain_check(&m);
  FUZZ_CHECK(FUZZ_REASON_OK(r));
  if (r != MLCM_ACCEPT) {
    m.terrain_id = id;
    r = mlcm_terrain_check(&m);
    FUZZ_CHECK(FUZZ_REASON_OK(r));
    if (r != MLCM_ACCEPT) return 0;
  }
  FUZZ_CHECK(m.n_platforms >= 0 && m.n_platforms <= MCPLAN_TERRAIN_T_MAX_PLATFORMS);
  FUZZ_CHECK(id == m.terrain_id);
  for (int i = 0; i < m.n_platforms; i++) {
    FUZZ_CHECK(isfinite(m.x0[i]) && isfinite(m.x1[i]) && isfinite(m.z[i]));
    FUZZ_CHECK(m.x0[i] < m.x1[i] && (i == 0 || m.x1[i - 1] <= m.x0[i]));
  }
  FUZZ_CHECK(m.n_boxes >= 0 && m.n_boxes <= MCPLAN_TERRAIN_T_MAX_BOXES);
  for (int i = 0; i < m.n_boxes; i++)
    FUZZ_CHECK(isfinite(m.box_x[i]) && isfinite(m.box_yaw[i]) && m.box_hx[i] > 0 &&
               m.box_hy[i] > 0 && m.box_hz[i] > 0);
  return 0;
}
