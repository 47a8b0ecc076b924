/* Terrain files (mtf_parse): any text is accepted or refused with a
 * "NAME:LINE" reason; what is accepted passes mtf_check, writes back to
 * text that parses to exactly the same lists, and a biped2d world is built
 * on it or refused with a reason (as --terrain-file does). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "mcplan/domain.h"
#include "mcplan/runtime.h"
#include "mcplan/terrain_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static mtf_terrain t, back;
  static char text[MTF_MAX_BYTES + 1];
  if (size > MTF_MAX_BYTES) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  char why[512] = "";
  int rc = mtf_parse(text, "fuzz", &t, why, sizeof why);
  FUZZ_CHECK(rc == MCP_OK || rc == MCP_ERR_CONFIG);
  if (rc != MCP_OK) {
    FUZZ_CHECK(!strncmp(why, "fuzz:", 5));
    return 0;
  }
  FUZZ_ACCEPT();
  FUZZ_CHECK(mtf_check(&t, NULL, 0) == MCP_OK);
  char *out = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&out, &len);
  FUZZ_CHECK(f != NULL);
  FUZZ_CHECK(mtf_write(f, &t, "fuzz") == MCP_OK);
  fclose(f);
  FUZZ_CHECK(mtf_parse(out, "again", &back, why, sizeof why) == MCP_OK);
  free(out);
  FUZZ_CHECK(back.n_platforms == t.n_platforms && back.n_boxes == t.n_boxes);
  FUZZ_CHECK(!memcmp(back.platform, t.platform, sizeof t.platform[0] * (size_t)t.n_platforms));
  FUZZ_CHECK(!memcmp(back.box, t.box, sizeof t.box[0] * (size_t)t.n_boxes));
  mcp_world_cfg wc = {0};
  wc.domain = "biped2d";
  mcp_world *w = mcp_world_create_on(&wc, &t, why, sizeof why);
  if (w) mcp_world_free(w);
  else FUZZ_CHECK(why[0] != '\0');
  return 0;
}
