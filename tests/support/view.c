/* The planner's view in tests: see view.h. */
#include "view.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "alloc.h"
#include "toy.h"

mcp_world *tview_world(const mcp_world_cfg *wc) {
  char why[256] = "";
  mcp_world *w = mcp_world_open(&mcp_world_kind_biped2d, wc, why, sizeof why);
  if (!w) fail_msg("world refused: %s", why);
  return w;
}

tview_run tview_episode(const char *terrain, uint64_t tseed, const mcp_view_cfg *vc,
                        const mcp_planner_cfg *pc, double seconds) {
  tview_run r;
  memset(&r, 0, sizeof r);
  mcp_world_cfg wc = {"biped2d", terrain, tseed, NULL};
  char why[256] = "";
  mcp_world *w = tview_world(&wc);
  mcp_view *v = NULL;
  if (vc) {
    v = mcp_view_open(w, &wc, NULL, vc, why, sizeof why);
    if (!v) fail_msg("view refused: %s", why);
  }
  const mcp_domain *dom = mcp_world_domain(v ? mcp_view_world(v) : w);
  size_t sz = mcp_planner_size(pc, dom);
  assert_true(sz > 0);
  void *buf = aligned_alloc(64, (sz + 63) / 64 * 64);
  int err = 0;
  mcp_planner *p = mcp_planner_init(pc, dom, buf, sz, &err);
  assert_non_null(p);
  static _Alignas(64) unsigned char state[4096];
  mcp_episode_cfg ec = toy_episode_cfg(seconds, 0, 0);
  test_alloc_counts before = test_alloc_get();
  r.rc = v ? mcp_view_episode(&ec, v, p, state, NULL, NULL, NULL, &r.res)
           : mcp_episode_run(&ec, w, p, state, NULL, NULL, NULL, &r.res);
  r.allocs = test_alloc_since(before);
  if (v) mcp_view_stats_get(v, &r.vs);
  mcp_planner_stop(p);
  free(buf);
  mcp_view_free(v);
  mcp_world_free(w);
  return r;
}

void tview_refused(mcp_world *w, const mcp_world_cfg *wc, mcp_view_cfg vc, const char *flag) {
  char why[256] = "";
  assert_null(mcp_view_open(w, wc, NULL, &vc, why, sizeof why));
  if (!strstr(why, flag)) fail_msg("refusal does not name %s: %s", flag, why);
}
