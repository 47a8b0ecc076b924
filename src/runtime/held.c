/* Held-action survival (include/mcplan/held.h): each cycle, every action
 * held for the horizon from the planner's root, on the planner's domain.
 *
 * The root is predicted here as the planner predicts it (src/core/work.c:
 * the given state advanced by the running action for one cycle on the
 * domain's own context), so the diagnosis needs nothing of the planner's
 * tree and works for every kind (the blind walker's too). The domain's
 * advance restores its context from the state it is given (Cassie: qpos,
 * qvel, the warm start, the controller), so simulating here between two
 * searches leaves the next search as it would have been. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcplan/held.h"
#include "mcplan/runtime.h"

struct mcp_held {
  const mcp_domain *dom;
  int depth;
  void *root, *sim; /* state_size bytes each, 64-aligned */
  int have_root;
  FILE *trace;
  mcp_held_stats st;
};

mcp_held *mcp_held_open(const mcp_domain *dom, double horizon, char *why, size_t n) {
  char none[1];
  if (!why || !n) {
    why = none;
    n = sizeof none;
  }
  if (!dom || !dom->advance || !(dom->cycle > 0)) {
    snprintf(why, n, "held survival: no domain");
    return NULL;
  }
  if (dom->n_actions < 1 || dom->n_actions > MCP_MAX_ACTIONS ||
      dom->n_actions > (int)(8 * sizeof(unsigned))) {
    snprintf(why, n, "held survival: %d actions (1 to %d)", dom->n_actions, MCP_MAX_ACTIONS);
    return NULL;
  }
  /* The planner's own count of cycles in a horizon (work.c's layout). */
  double steps = horizon / dom->cycle;
  if (!isfinite(steps) || !(steps >= 1.0 - 1e-9) || steps > 1e4) {
    snprintf(why, n, "held survival: horizon %g s is not at least one %g s cycle", horizon,
             dom->cycle);
    return NULL;
  }
  mcp_held *h = calloc(1, sizeof *h);
  if (!h) {
    snprintf(why, n, "held survival: out of memory");
    return NULL;
  }
  h->dom = dom;
  h->depth = (int)floor(steps + 1e-9);
  h->root = mcp_buf_state(dom);
  h->sim = mcp_buf_state(dom);
  if (!h->root || !h->sim) {
    mcp_held_free(h);
    snprintf(why, n, "held survival: out of memory");
    return NULL;
  }
  h->st.n_actions = dom->n_actions;
  h->st.depth = h->depth;
  h->st.horizon = h->depth * dom->cycle;
  return h;
}

void mcp_held_free(mcp_held *h) {
  if (!h) return;
  free(h->root);
  free(h->sim);
  free(h);
}

void mcp_held_trace(mcp_held *h, FILE *f) {
  if (!h) return;
  h->trace = f;
  if (!f) return;
  fputs("cycle,t,x,y,yaw,running,chosen,mask,survivors", f);
  for (int a = 0; a < h->dom->n_actions; a++) fprintf(f, ",t_%s", h->dom->action_names[a]);
  fputc('\n', f);
}

int mcp_held_measure(mcp_held *h, int cycle, const void *state, int running, int chosen,
                     unsigned *mask) {
  if (mask) *mask = 0;
  if (!h || !state) return MCP_ERR_ARG;
  const mcp_domain *d = h->dom;
  if (running < 0 || running >= d->n_actions) return MCP_ERR_ACTION;
  /* The root: the running action to the next boundary, as the planner
   * predicts it before it searches. */
  mcp_features f;
  memset(&f, 0, sizeof f);
  memcpy(h->root, state, d->state_size);
  int rc = d->advance(d->ctx, h->root, running, d->cycle, &f);
  if (rc != MCP_OK) {
    h->st.errors++;
    h->have_root = 0;
    return rc;
  }
  h->have_root = 1;
  double sim = f.time, alive[MCP_MAX_ACTIONS];
  int cause[MCP_MAX_ACTIONS];
  unsigned m = 0;
  int n = 0;
  for (int a = 0; a < d->n_actions; a++) {
    alive[a] = 0;
    cause[a] = f.terminal ? f.terminal : 0;
    if (f.terminal) continue; /* a terminal root: nothing survives */
    mcp_features g;
    memset(&g, 0, sizeof g);
    memcpy(h->sim, h->root, d->state_size);
    /* Segment by segment, as the planner's rollouts advance. */
    for (int k = 0; k < h->depth && !g.terminal; k++) {
      rc = d->advance(d->ctx, h->sim, a, d->cycle, &g);
      if (rc != MCP_OK) {
        h->st.errors++;
        return rc;
      }
    }
    sim += g.time;
    alive[a] = g.time;
    cause[a] = g.terminal;
    if (!g.terminal) {
      m |= 1u << a;
      n++;
    }
  }
  /* Counted only once the whole cycle was simulated. */
  mcp_held_stats *s = &h->st;
  s->cycles++;
  s->sim_seconds += sim;
  s->none += n == 0;
  s->one += n == 1;
  s->root_terminal += f.terminal != 0;
  s->hist[n]++;
  for (int a = 0; a < d->n_actions; a++) {
    s->survived[a] += (m >> a) & 1u;
    s->fell[a] += cause[a] == MCP_TERMINAL_FALL;
    s->touched[a] += cause[a] == MCP_TERMINAL_CONTACT;
  }
  if (h->trace) {
    mcp_obs o;
    d->observe(d->ctx, h->root, &o);
    fprintf(h->trace, "%d,%.6g,%.6g,%.6g,%.6g,%d,%d,%u,%d", cycle, o.t, o.x, o.y, o.yaw,
            running, chosen, m, n);
    for (int a = 0; a < d->n_actions; a++) fprintf(h->trace, ",%.6g", alive[a]);
    fputc('\n', h->trace);
  }
  if (mask) *mask = m;
  return MCP_OK;
}

const void *mcp_held_root(const mcp_held *h) { return h && h->have_root ? h->root : NULL; }

void mcp_held_stats_get(const mcp_held *h, mcp_held_stats *out) {
  if (h) *out = h->st;
  else memset(out, 0, sizeof *out);
}

void mcp_held_on_plan(void *user, int cycle, const void *state, int running, int chosen) {
  /* An error is counted in the statistics; the episode goes on. */
  (void)mcp_held_measure(user, cycle, state, running, chosen, NULL);
}

void mcp_held_json(FILE *f, const mcp_held_stats *s, const mcp_domain *dom) {
  fprintf(f,
          "\"held_horizon\": %.17g, \"held_depth\": %d, \"held_cycles\": %d, "
          "\"held_none\": %d, \"held_one\": %d, \"held_share_none\": %.6g, "
          "\"held_share_one\": %.6g, \"held_root_terminal\": %d, \"held_errors\": %d, "
          "\"held_sim_seconds\": %.6g, \"held_hist\": [",
          s->horizon, s->depth, s->cycles, s->none, s->one,
          s->cycles ? (double)s->none / s->cycles : 0.0,
          s->cycles ? (double)s->one / s->cycles : 0.0, s->root_terminal, s->errors,
          s->sim_seconds);
  for (int k = 0; k <= s->n_actions; k++) fprintf(f, "%s%d", k ? ", " : "", s->hist[k]);
  const char *what[3] = {"held_survived", "held_fell", "held_touched"};
  const int *val[3] = {s->survived, s->fell, s->touched};
  fputc(']', f);
  for (int j = 0; j < 3; j++) {
    fprintf(f, ", \"%s\": {", what[j]);
    for (int a = 0; a < s->n_actions; a++)
      fprintf(f, "%s\"%s\": %d", a ? ", " : "", dom ? dom->action_names[a] : "?", val[j][a]);
    fputc('}', f);
  }
}
