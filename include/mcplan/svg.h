/* Pictures of runs: the terrain, the body's path, each foot's path, the
 * footholds and where it fell (the paper's Figure 1, top), as SVG.
 * A recorder keeps observations in a caller-provided array; writing the
 * picture happens once, after the run. */
#ifndef MCPLAN_SVG_H
#define MCPLAN_SVG_H

#include <stdio.h>

#include "mcplan/domain.h"
#include "mcplan/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mcp_svg_view {
  MCP_SVG_SIDE = 0, /* x forward, z up: planar domains */
  MCP_SVG_TOP       /* x forward, y left: a course seen from above */
} mcp_svg_view;

typedef struct mcp_svg_rec {
  mcp_obs *obs; /* caller's array of `cap` samples */
  int cap, n;
  int dropped; /* samples past cap (the picture ends early then) */
  int fell;    /* the last sample is where it fell */
} mcp_svg_rec;

void mcp_svg_rec_init(mcp_svg_rec *r, mcp_obs *buf, int cap);
void mcp_svg_rec_add(mcp_svg_rec *r, const mcp_obs *o);

/* The planner's predicted paths, one per cycle (its best plan's body
 * positions at each cycle boundary, from mcp_planner_plan_states or the
 * plan message), drawn as faint lines over the run: what it intended.
 * Points go one plan after another into the caller's `pt` (`pt_cap`);
 * plan i is pt[start[i]] .. pt[start[i + 1] - 1] (`start` has cap + 1
 * entries). */
typedef struct mcp_svg_plans {
  double (*pt)[3];
  int pt_cap, n_pt;
  int *start;
  int cap, n;
  int dropped; /* plans that did not fit */
} mcp_svg_plans;

void mcp_svg_plans_init(mcp_svg_plans *pl, double (*pt)[3], int pt_cap,
                        int *start, int cap);
/* One cycle's path: `n` points (x, y, z); n < 2 is skipped. */
void mcp_svg_plans_add(mcp_svg_plans *pl, const double (*pts)[3], int n);

/* Write the whole picture; `world` draws its own terrain (may be NULL).
 * `title` goes in the caption. Returns MCP_OK, MCP_ERR_ARG (nothing
 * recorded) or MCP_ERR_IO (writing failed). */
int mcp_svg_write(FILE *f, const mcp_svg_rec *r, const mcp_world *world,
                  mcp_svg_view view, const char *title);
/* The same with the predicted paths drawn under the run (`plans` may be
 * NULL or empty: then exactly mcp_svg_write's picture). */
int mcp_svg_write_plans(FILE *f, const mcp_svg_rec *r,
                        const mcp_svg_plans *plans, const mcp_world *world,
                        mcp_svg_view view, const char *title);

#ifdef __cplusplus
}
#endif

#endif
