/* Reading back the trace mcplan-run writes (--trace), so frames can be drawn
 * from a run after the fact, and checking a replayed state against its row
 * (the frames are of the run that was measured, not of another). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/opts.h"
#include "mcplan/frames.h"

/* The columns mcplan-run writes (mcp_report_trace_header). */
static const char TRACE_HEAD[] = "cycle,time,action,x,y,z,pitch,vx,";

int frm_trace_read(FILE *f, const mcp_domain *dom, frm_row *rows, int max,
                   char *why, size_t n) {
  char line[512];
  if (!fgets(line, sizeof line, f) || strncmp(line, TRACE_HEAD, sizeof TRACE_HEAD - 1)) {
    snprintf(why, n, "not an mcplan-run trace (header: %s...)", TRACE_HEAD);
    return -1;
  }
  int count = 0;
  for (int ln = 2; fgets(line, sizeof line, f); ln++) {
    if (count == max) {
      snprintf(why, n, "line %d: more than %d cycles", ln, max);
      return -1;
    }
    frm_row *r = &rows[count];
    char name[64];
    int used = 0;
    if (sscanf(line, "%d,%lf,%63[^,],%lf,%lf,%lf,%lf,%lf,%n", &r->cycle, &r->t,
               name, &r->x, &r->y, &r->z, &r->pitch, &r->vx, &used) != 8 ||
        used == 0) {
      snprintf(why, n, "line %d: cannot read it", ln);
      return -1;
    }
    r->action = mcp_opts_action_index(dom, name);
    if (r->action < 0) {
      snprintf(why, n, "line %d: unknown %s action '%s'", ln, dom->name, name);
      return -1;
    }
    if (r->cycle != count) {
      snprintf(why, n, "line %d: cycle %d where %d was expected", ln, r->cycle, count);
      return -1;
    }
    count++;
  }
  return count;
}

int frm_row_differs(const frm_row *r, const mcp_obs *o) {
  /* The trace prints time with 4 decimals and the rest with 6: a replayed
   * value within rounding of the printed one is the same. */
  const double e = 6e-7;
  return !(fabs(o->t - r->t) <= 6e-5 && fabs(o->x - r->x) <= e &&
           fabs(o->y - r->y) <= e && fabs(o->z - r->z) <= e &&
           fabs(o->pitch - r->pitch) <= e && fabs(o->vx - r->vx) <= e);
}
