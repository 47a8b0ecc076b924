/* The results CSV behind --resume and --merge: a line through the row
 * parser (a parsed row formats and parses back to the same row), and the
 * whole input as a results file through mcp_exp_load (never a crash,
 * either rows or a reason). */
#include <string.h>
#include <unistd.h>

#include "fuzz.h"
#include "mcplan/experiment.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char line[MCP_EXP_LINE * 4], out[MCP_EXP_LINE], why[512];
  if (size > 1 << 16) return 0;
  /* The first line, as a C string, through the row parser. */
  size_t n = size < sizeof line - 1 ? size : sizeof line - 1;
  memcpy(line, data, n);
  line[n] = '\0';
  mcp_exp_row r, back;
  int took = 0;
  if (!mcp_exp_row_parse(line, &r, why, sizeof why)) {
    took = 1;
    int len = mcp_exp_row_format(&r, out, sizeof out);
    FUZZ_CHECK(len > 0);
    FUZZ_CHECK(!mcp_exp_row_parse(out, &back, why, sizeof why));
    FUZZ_CHECK(mcp_exp_row_cmp(&r, &back) == 0);
    FUZZ_CHECK(back.success == r.success && back.cycles == r.cycles &&
               back.seed == r.seed && back.terrain_seed == r.terrain_seed);
  } else {
    FUZZ_CHECK(why[0] != '\0');
  }
  /* The whole input as a file. */
  static char path[64];
  if (!path[0]) snprintf(path, sizeof path, "/tmp/mcplan-fuzz-csv-%ld", (long)getpid());
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(data, 1, size, f);
  fclose(f);
  mcp_exp_rows rows = {0};
  long partial = -2;
  why[0] = '\0';
  int rc = mcp_exp_load(path, &rows, &partial, why, sizeof why);
  if (rc) FUZZ_CHECK(why[0] != '\0');
  else FUZZ_CHECK(partial == -1 || (partial >= 0 && (size_t)partial <= size));
  /* Accepted: a row of this version, or a results file (any version)
   * with at least one row. */
  if (took || (!rc && rows.n > 0)) FUZZ_ACCEPT();
  mcp_exp_rows_free(&rows);
  unlink(path);
  return 0;
}
