#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/biped2d.h"
#include "runtime/world_impl.h"

typedef struct b2d_world {
  b2d_terrain terrain;
  b2d_ctx ctx;
} b2d_world;

static void start(void *impl, void *state) {
  b2d_world *bw = impl;
  b2d_state_start(state, &bw->terrain);
}

static double ground(void *impl, double x) {
  b2d_world *bw = impl;
  return b2d_terrain_height(&bw->terrain, x);
}

/* Platforms as solid blocks reaching below the picture; gaps stay white. */
static void svg_terrain(void *impl, FILE *f, double x0, double x1, double ztop,
                        double scale) {
  b2d_world *bw = impl;
  const b2d_terrain *t = &bw->terrain;
  fputs("<g fill=\"#c8b99a\" stroke=\"#6b5b3e\" stroke-width=\"1\">\n", f);
  for (int i = 0; i < t->n; i++) {
    const b2d_platform *p = &t->p[i];
    double a = fmax(p->x0, x0), b = fmin(p->x1, x1);
    if (b <= a) continue;
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/>\n",
            (a - x0) * scale, (ztop - p->h) * scale, (b - a) * scale, 2.0 * scale);
  }
  fputs("</g>\n", f);
}

static int open_world(mcp_world *w, const mcp_world_cfg *cfg, char *why,
                      size_t n) {
  const char *name = cfg->terrain ? cfg->terrain : "gaps";
  int kind = b2d_terrain_parse_kind(name);
  if (kind < 0) {
    snprintf(why, n, "unknown biped2d terrain '%s' (flat, steps or gaps)", name);
    return -1;
  }
  b2d_world *bw = calloc(1, sizeof *bw);
  if (!bw) {
    snprintf(why, n, "out of memory");
    return -1;
  }
  int rc = b2d_terrain_generate(&bw->terrain, kind, cfg->terrain_seed, 0);
  if (!rc) rc = b2d_domain_init(&w->dom, &bw->ctx, &bw->terrain, NULL);
  if (rc) {
    snprintf(why, n, "biped2d: %s", mcp_strerror(rc));
    free(bw);
    return -1;
  }
  /* advance() only reads the context: any number of threads share it. */
  w->dom.ctx_shared = 1;
  w->impl = bw;
  w->terrain = b2d_terrain_kind_name(kind);
  w->free_impl = free;
  w->start = start;
  w->ground = ground;
  w->svg_terrain = svg_terrain;
  return 0;
}

const mcp_world_kind mcp_world_kind_biped2d = {"biped2d", "flat, steps or gaps", open_world};
