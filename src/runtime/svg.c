/* Pictures of runs as SVG (the paper's Figure 1, top): a recorder keeps
 * observations in the caller's array during the run, and the picture (the
 * terrain, the body's and the feet's paths, footholds, the fall) is written
 * once after it, so recording costs no allocation in the loop. */
#include "mcplan/svg.h"

#include <math.h>
#include <string.h>

void mcp_svg_rec_init(mcp_svg_rec *r, mcp_obs *buf, int cap) {
  memset(r, 0, sizeof *r);
  r->obs = buf;
  r->cap = cap;
}

void mcp_svg_rec_add(mcp_svg_rec *r, const mcp_obs *o) {
  if (r->n < r->cap)
    r->obs[r->n++] = *o;
  else
    r->dropped++;
}

void mcp_svg_plans_init(mcp_svg_plans *pl, double (*pt)[3], int pt_cap,
                        int *start, int cap) {
  memset(pl, 0, sizeof *pl);
  pl->pt = pt;
  pl->pt_cap = pt_cap;
  pl->start = start;
  pl->cap = cap;
  if (start && cap >= 0) start[0] = 0;
}

void mcp_svg_plans_add(mcp_svg_plans *pl, const double (*pts)[3], int n) {
  if (n < 2) return;
  if (pl->n >= pl->cap || pl->n_pt + n > pl->pt_cap) {
    pl->dropped++;
    return;
  }
  memcpy(pl->pt + pl->n_pt, pts, sizeof *pts * (size_t)n);
  pl->n_pt += n;
  pl->start[++pl->n] = pl->n_pt;
}

/* Picture coordinates: metres to pixels, with the up axis flipped. */
typedef struct frame {
  double x0, v0, scale;
  mcp_svg_view view;
} frame;

static double up_of(const frame *fr, const double p[3]) {
  return fr->view == MCP_SVG_SIDE ? p[2] : p[1];
}

static void point(FILE *f, const frame *fr, double x, double up) {
  fprintf(f, "%.1f,%.1f ", (x - fr->x0) * fr->scale, (fr->v0 - up) * fr->scale);
}

static void path(FILE *f, const frame *fr, const mcp_svg_rec *r, int which,
                 const char *color, double width) {
  fprintf(f,
          "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.1f\" "
          "stroke-linejoin=\"round\" points=\"",
          color, width);
  for (int i = 0; i < r->n; i++) {
    const mcp_obs *o = &r->obs[i];
    double body[3] = {o->x, o->y, o->z};
    const double *p = which < 0 ? body : o->foot[which];
    point(f, fr, p[0], up_of(fr, p));
  }
  fputs("\"/>\n", f);
}

/* The predicted paths that reach into [xa, xb]: a faint line each, a dot
 * where it ends. */
static void plans_draw(FILE *f, const frame *fr, const mcp_svg_plans *pl,
                       double xa, double xb) {
  fputs(
      "<g fill=\"none\" stroke=\"#9467bd\" stroke-opacity=\"0.45\" "
      "stroke-width=\"1\" stroke-linejoin=\"round\">\n",
      f);
  for (int i = 0; i < pl->n; i++) {
    int a = pl->start[i], b = pl->start[i + 1];
    double lo = INFINITY, hi = -INFINITY;
    for (int k = a; k < b; k++) {
      lo = fmin(lo, pl->pt[k][0]);
      hi = fmax(hi, pl->pt[k][0]);
    }
    if (hi < xa - 1 || lo > xb + 1) continue;
    fputs("<polyline points=\"", f);
    for (int k = a; k < b; k++) point(f, fr, pl->pt[k][0], up_of(fr, pl->pt[k]));
    fputs("\"/>\n", f);
    fprintf(f,
            "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.5\" fill=\"#9467bd\" "
            "stroke=\"none\"/>\n",
            (pl->pt[b - 1][0] - fr->x0) * fr->scale,
            (fr->v0 - up_of(fr, pl->pt[b - 1])) * fr->scale);
  }
  fputs("</g>\n", f);
}

/* Everything of one strip of the run: terrain, paths, footholds, the fall. */
static void strip(FILE *f, const frame *fr, const mcp_svg_rec *r,
                  const mcp_svg_plans *pl, const mcp_world *world, double xa,
                  double xb) {
  if (world) mcp_world_svg_terrain(world, f, xa, xb, fr->v0, fr->scale);
  if (pl && pl->n > 0) plans_draw(f, fr, pl, xa, xb);
  /* The legs every 0.3 s of samples, faint: the gait at a glance. */
  if (fr->view == MCP_SVG_SIDE) {
    fputs("<g stroke=\"#999\" stroke-width=\"0.8\">\n", f);
    for (int i = 0; i < r->n; i += 15) {
      const mcp_obs *o = &r->obs[i];
      if (o->x < xa - 1 || o->x > xb + 1) continue;
      for (int leg = 0; leg < 2; leg++)
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n",
                (o->x - fr->x0) * fr->scale, (fr->v0 - o->z) * fr->scale,
                (o->foot[leg][0] - fr->x0) * fr->scale,
                (fr->v0 - o->foot[leg][2]) * fr->scale);
    }
    fputs("</g>\n", f);
  }
  path(f, fr, r, 0, "#d62728", 1.2);
  path(f, fr, r, 1, "#2ca02c", 1.2);
  path(f, fr, r, -1, "#1f77b4", 2.0);
  /* Footholds: where a foot's contact begins. */
  for (int leg = 0; leg < 2; leg++)
    for (int i = 1; i < r->n; i++)
      if (r->obs[i].contact[leg] && !r->obs[i - 1].contact[leg]) {
        const double *p = r->obs[i].foot[leg];
        if (p[0] < xa - 0.5 || p[0] > xb + 0.5) continue;
        fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                (p[0] - fr->x0) * fr->scale, (fr->v0 - up_of(fr, p)) * fr->scale,
                leg ? "#2ca02c" : "#d62728");
      }
  if (r->fell) {
    const mcp_obs *o = &r->obs[r->n - 1];
    double body[3] = {o->x, o->y, o->z};
    double cx = (o->x - fr->x0) * fr->scale;
    double cy = (fr->v0 - up_of(fr, body)) * fr->scale;
    fprintf(f,
            "<path d=\"M%.1f,%.1f l12,12 m0,-12 l-12,12\" stroke=\"black\" "
            "stroke-width=\"3\"/>\n",
            cx - 6, cy - 6);
    fprintf(f,
            "<text x=\"%.1f\" y=\"%.1f\" font-family=\"sans-serif\" "
            "font-size=\"13\">fell at %.2f s</text>\n",
            cx + 10, cy - 10, o->t);
  }
}

int mcp_svg_write(FILE *f, const mcp_svg_rec *r, const mcp_world *world,
                  mcp_svg_view view, const char *title) {
  return mcp_svg_write_plans(f, r, NULL, world, view, title);
}

int mcp_svg_write_plans(FILE *f, const mcp_svg_rec *r,
                        const mcp_svg_plans *pl, const mcp_world *world,
                        mcp_svg_view view, const char *title) {
  if (r->n == 0) return MCP_ERR_ARG; /* nothing recorded */
  int with_plans = pl && pl->n > 0;
  double xmin = INFINITY, xmax = -INFINITY, umin = INFINITY, umax = -INFINITY;
  frame fr = {0, 0, 0, view};
  for (int i = 0; i < r->n; i++) {
    const mcp_obs *o = &r->obs[i];
    double body[3] = {o->x, o->y, o->z};
    const double *pts[3] = {body, o->foot[0], o->foot[1]};
    for (int k = 0; k < 3; k++) {
      xmin = fmin(xmin, pts[k][0]);
      xmax = fmax(xmax, pts[k][0]);
      umin = fmin(umin, up_of(&fr, pts[k]));
      umax = fmax(umax, up_of(&fr, pts[k]));
    }
  }
  xmin -= 0.5;
  xmax += 0.5;
  umin -= view == MCP_SVG_SIDE ? 0.4 : 1.0;
  umax += view == MCP_SVG_SIDE ? 0.3 : 1.0;
  /* A long side view is cut into strips stacked like lines of text, so the
   * legs stay visible at 100 px a metre; a top view is one frame. */
  int strips = view == MCP_SVG_SIDE ? (int)ceil((xmax - xmin) / 8.0) : 1;
  if (strips < 1) strips = 1;
  double strip_len = (xmax - xmin) / strips;
  fr.scale = view == MCP_SVG_SIDE ? 100.0 : fmin(60.0, 4000.0 / (xmax - xmin));
  fr.v0 = umax;
  /* Room on the right for the fall label, and for the caption. */
  double w = fmax(strip_len * fr.scale + 110, 760), sh = (umax - umin) * fr.scale;
  double h = strips * sh + 24;
  fprintf(f,
          "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" "
          "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n"
          "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
          w, h, w, h);
  for (int k = 0; k < strips; k++) {
    double xa = xmin + k * strip_len;
    fr.x0 = xa;
    fprintf(f,
            "<clipPath id=\"strip%d\"><rect width=\"%.1f\" height=\"%.1f\"/>"
            "</clipPath>\n<g transform=\"translate(0,%.1f)\">"
            "<g clip-path=\"url(#strip%d)\">\n",
            k, w, sh, k * sh, k);
    /* Draw as far as the strip is wide (its margin shows the next metre). */
    strip(f, &fr, r, pl, world, xa, xa + w / fr.scale);
    fprintf(f,
            "</g><text x=\"4\" y=\"14\" font-family=\"sans-serif\" "
            "font-size=\"11\" fill=\"#555\">x = %.0f m</text></g>\n",
            xa);
  }
  fprintf(f,
          "<text x=\"6\" y=\"%.0f\" font-family=\"sans-serif\" font-size=\"13\">"
          "%s &#8212; body (blue), feet (red, green), footholds (dots)%s</text>\n",
          h - 7, title ? title : "",
          with_plans ? ", predicted paths (purple)" : "");
  fputs("</svg>\n", f);
  return ferror(f) ? MCP_ERR_IO : MCP_OK;
}
