/* The planner's view of a planar-biped world in tests (tests/test_view.c,
 * tests/test_model_id.c): the world, an episode through a view, and a
 * view refused by its flag. */
#ifndef MCPLAN_TEST_VIEW_H
#define MCPLAN_TEST_VIEW_H

#include <stddef.h>
#include <stdint.h>

#include "mcplan/planner.h"
#include "mcplan/runtime.h"

/* The biped2d world of `wc` (the test fails if it cannot be made). */
mcp_world *tview_world(const mcp_world_cfg *wc);

/* One episode and what it did. */
typedef struct tview_run {
  mcp_episode_result res;
  mcp_view_stats vs;
  size_t allocs; /* allocations during the episode itself */
  int rc;
} tview_run;

/* An episode of `seconds` on biped2d `terrain` seed `tseed` planned by
 * `pc`: on the world itself (`vc` NULL) or through a view with `vc`. */
tview_run tview_episode(const char *terrain, uint64_t tseed, const mcp_view_cfg *vc,
                        const mcp_planner_cfg *pc, double seconds);

/* A view of `w` with `vc` is refused and the reason names `flag`. */
void tview_refused(mcp_world *w, const mcp_world_cfg *wc, mcp_view_cfg vc, const char *flag);

#endif
