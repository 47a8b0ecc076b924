/* The one allocator of state-sized buffers (mcp_buf_*): every module that
 * keeps a copy of a state (estimator, identification, held survival, the
 * daemons, the programs) needs the same 64-aligned, whole-line buffer, and
 * aligned_alloc's size rule is easy to get wrong at each call site. */
#include <stdlib.h>
#include <string.h>

#include "mcplan/runtime.h"

void *mcp_buf_alloc(size_t bytes) {
  size_t sz = bytes ? (bytes + 63) / 64 * 64 : 64;
  if (sz < bytes) return NULL; /* the rounding wrapped */
  void *p = aligned_alloc(64, sz);
  if (p) memset(p, 0, sz);
  return p;
}

void *mcp_buf_state(const mcp_domain *dom) { return dom ? mcp_buf_alloc(dom->state_size) : NULL; }
