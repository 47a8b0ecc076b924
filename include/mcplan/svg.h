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
  int dropped;  /* samples past cap (the picture ends early then) */
  int fell;     /* the last sample is where it fell */
} mcp_svg_rec;

void mcp_svg_rec_init(mcp_svg_rec *r, mcp_obs *buf, int cap);
void mcp_svg_rec_add(mcp_svg_rec *r, const mcp_obs *o);

/* Write the whole picture; `world` draws its own terrain (may be NULL).
 * `title` goes in the caption. Returns 0, or -1 if writing failed. */
int mcp_svg_write(FILE *f, const mcp_svg_rec *r, const mcp_world *world,
                  mcp_svg_view view, const char *title);

#ifdef __cplusplus
}
#endif

#endif
