/* Terrain files: user-defined worlds as text, and the terrain as plain
 * data (platform and box lists) that worlds are built from and the LCM
 * terrain message carries.
 *
 * One item a line, '#' starts a comment, blank lines are ignored; metres
 * and radians:
 *
 *   platform X0 X1 Z          level ground for X0 <= x < X1, top at Z
 *                             (biped2d); in order along x, not overlapping
 *                             (X0 >= the previous X1; equal: they touch,
 *                             else the stretch between is a gap)
 *   box X Y YAW HX HY HZ      a box standing on the floor (Cassie): centre
 *                             (X, Y), turned YAW about the vertical, half
 *                             extents HX, HY, HZ > 0 (it reaches z = 2 HZ)
 *
 * The parser checks everything a world relies on and stops at the first
 * problem with "FILE:LINE: what is wrong". Nothing here allocates; the
 * data is fixed-size.
 */
#ifndef MCPLAN_TERRAIN_FILE_H
#define MCPLAN_TERRAIN_FILE_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MTF_MAX_PLATFORMS 512 /* = terrain_t MAX_PLATFORMS, B2D_MAX_PLATFORMS */
#define MTF_MAX_BOXES 128     /* = terrain_t MAX_BOXES */
#define MTF_MAX_COORD 1e4     /* |any number| in metres or radians */
#define MTF_MAX_LINE 1024     /* characters a line */

typedef struct mtf_platform {
  double x0, x1, z;
} mtf_platform;

typedef struct mtf_box {
  double x, y, yaw, hx, hy, hz;
} mtf_box;

#define MTF_MAX_SOURCE 256 /* characters of a file name kept for messages */

typedef struct mtf_terrain {
  int n_platforms;
  mtf_platform platform[MTF_MAX_PLATFORMS];
  int n_boxes;
  mtf_box box[MTF_MAX_BOXES];
  /* Where the lists came from, for a world's messages about an item it
   * cannot use: the file's name ("" when the lists are not a file's: a
   * message, a generator) and each item's line in it. mtf_parse fills
   * them; whoever fills the lists otherwise empties `source`. */
  char source[MTF_MAX_SOURCE];
  int platform_line[MTF_MAX_PLATFORMS], box_line[MTF_MAX_BOXES];
} mtf_terrain;

/* Parse `text` (NUL-terminated), named `name` in messages, into `t`.
 * Returns MCP_OK, or MCP_ERR_CONFIG with "NAME:LINE: what is wrong" in
 * `why` (`t` then holds what came before). An empty file (no items) is an
 * error. */
int mtf_parse(const char *text, const char *name, mtf_terrain *t, char *why,
              size_t n);
/* The same from a file; MCP_ERR_ARG with "PATH: reason" when it cannot be
 * read (missing, a directory, larger than MTF_MAX_BYTES). */
#define MTF_MAX_BYTES (1 << 20)
int mtf_load(const char *path, mtf_terrain *t, char *why, size_t n);

/* The checks of the parser on data from elsewhere (a message): counts in
 * range, numbers finite and within MTF_MAX_COORD, platforms with x0 < x1
 * in order without overlap, boxes with positive half extents. MCP_OK or
 * MCP_ERR_CONFIG with a reason ("platform 3: starts before platform 2
 * ends"). */
int mtf_check(const mtf_terrain *t, char *why, size_t n);

/* Where an item of `t` is, for a message: "FILE:LINE: " for platform
 * (`what` 'p') or box ('b') i of a file, "FILE: " for the whole file
 * (`what` 0, or an item without a line), "" when `t` is not a file's.
 * Into buf; returns buf. */
const char *mtf_where(const mtf_terrain *t, char what, int i, char *buf, size_t n);

/* Write `t` in the file format: `comment` (may be NULL or several lines)
 * as '#' lines first, then the items, numbers with 17 significant digits
 * so that parsing the output gives `t` back exactly. */
int mtf_write(FILE *f, const mtf_terrain *t, const char *comment);
/* mtf_write into a new file at `path`; MCP_ERR_ARG with "PATH: reason". */
int mtf_save(const char *path, const mtf_terrain *t, const char *comment,
             char *why, size_t n);

/* Perception error: add N(0, sigma) (m) to every platform edge and height
 * and every box centre (x, y), and N(0, sigma / 0.5 m) (rad) to every
 * box's yaw (its corners half a metre out move by about sigma), as a robot
 * measuring its surroundings would report them. Edges two platforms share stay shared, edges never cross
 * (a gap measured shut becomes a step; a platform keeps at least 1 cm),
 * so the result passes mtf_check. Draws from `rng` in list order.
 * MCP_OK, or MCP_ERR_ARG (sigma negative or not finite). */
struct mcp_rng;
int mtf_jitter(mtf_terrain *t, double sigma, struct mcp_rng *rng);

#ifdef __cplusplus
}
#endif

#endif /* MCPLAN_TERRAIN_FILE_H */
