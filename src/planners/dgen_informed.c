/* Informed discrepancy generators (beyond the paper): where the paper's
 * uniform generator spreads discrepancies over depths and nodes, these
 * read the best plan found so far and branch where it goes wrong.
 *
 * - hazard, by hand: the best plan's trouble segment (the one that fell,
 *   else the highest hazard rate, else the largest speed error) is where
 *   a change of action must act, so half the picks branch from its open
 *   nodes up to MCP_DGEN_WINDOW segments before it, with the untried
 *   action that fared best at that depth elsewhere in the tree.
 * - learned: a logistic regression over node features (mcp_dgen_features)
 *   trained offline (src/apps/mcplan-dgen-train.c) on which uniform
 *   discrepancies improved the best plan; it ranks the best plan's open
 *   nodes and some uniform draws, and takes the best.
 * Both keep a share of uniform picks, so every discrepancy the paper's
 * generator could make stays reachable. Everything is on the stack and
 * bounded: no allocation, and the planner's RNG keeps them deterministic. */
#include <math.h>
#include <string.h>

#include "planners/dgen.h"

#include "core/noalloc.h"

/* The share of picks made by the informed rule (the rest are uniform). */
static const double hazard_focus = 0.5;
static const double learned_focus = 0.75;

int mcp_dgen_nodes(const mcp_planner *p) {
  return p->pool.bump < p->pool.cap ? p->pool.bump : p->pool.cap;
}

int mcp_dgen_best(const mcp_planner *p) {
  return p->ops->open_count ? p->best_leaf : -1;
}

static const char *const kind_names[MCP_DGEN__COUNT] = {"uniform", "hazard",
                                                        "learned"};

const char *mcp_dgen_kind_name(mcp_dgen_kind k) {
  return (unsigned)k < MCP_DGEN__COUNT ? kind_names[k] : "unknown";
}

int mcp_dgen_kind_parse(const char *name) {
  if (!name) return MCP_ERR_ARG;
  for (int k = 0; k < MCP_DGEN__COUNT; k++)
    if (!strcmp(name, kind_names[k])) return k;
  return MCP_ERR_ARG;
}

/* The best plan so far, root to leaf, and its trouble segment. */
typedef struct path_info {
  int len;                    /* segments; 0 = no plan yet */
  int node[MCP_MAX_PLAN + 1]; /* node[d] ends at depth d; node[0] = root */
  int trouble;                /* depth of the trouble segment, 0 = none */
  int fell;
} path_info;

static double rate(double integral, double time) {
  return time > 0.0 ? integral / time : 0.0;
}

static void best_path(const mcp_planner *p, path_info *pi) {
  const mcp_node *nd = p->pool.node;
  pi->len = 0;
  pi->trouble = 0;
  pi->fell = 0;
  int leaf = p->best_leaf;
  if (leaf < 0) return;
  int len = nd[leaf].depth;
  if (len <= 0 || len > MCP_MAX_PLAN) return;
  for (int i = leaf, d = len; d >= 0 && i >= 0; i = nd[i].parent, d--)
    pi->node[d] = i;
  pi->len = len;
  pi->fell = (nd[leaf].flags & MCP_NODE_TERMINAL) != 0;
  if (pi->fell) {
    pi->trouble = len;
    return;
  }
  double top = 0.0;
  for (int d = 1; d <= len; d++) {
    const mcp_features *s = &nd[pi->node[d]].seg;
    double r = rate(s->risk, s->time);
    if (r > top) top = r, pi->trouble = d;
  }
  if (pi->trouble) return;
  /* No hazard: the worst speed error, if it is more than half the
   * tolerance (else the plan is fine and the picks stay uniform). */
  double tol = p->cfg.reward.speed_tol;
  top = 0.25 * tol * tol;
  for (int d = 1; d <= len; d++) {
    const mcp_features *s = &nd[pi->node[d]].seg;
    double e = rate(s->vel_err2, s->time);
    if (e > top) top = e, pi->trouble = d;
  }
}

static int is_open(const mcp_planner *p, int i) {
  const mcp_node *n = &p->pool.node[i];
  return n->slot >= 0 && mcp_dgen_open_node(p, n->depth, n->slot) == i;
}

static int uniform(const mcp_planner *p, mcp_rng *rng, int *node,
                   int *action) {
  return mcp_dgen_uniform_pick(NULL, p, rng, node, action);
}

/* How badly a segment went: a fall is 1, else hazard and speed error. */
static double badness(const mcp_planner *p, const mcp_node *n) {
  if (n->flags & MCP_NODE_TERMINAL) return 1.0;
  double tol = p->cfg.reward.speed_tol;
  double b = 0.5 * rate(n->seg.risk, n->seg.time) +
             0.25 * rate(n->seg.vel_err2, n->seg.time) / (tol * tol);
  return b < 1.0 ? b : 1.0;
}

static int hazard_pick(void *user, const mcp_planner *p, mcp_rng *rng,
                       int *node, int *action) {
  (void)user;
  path_info pi;
  best_path(p, &pi);
  if (pi.trouble <= 0 || mcp_rng_uniform(rng) >= hazard_focus)
    return uniform(p, rng, node, action);
  int cand[MCP_DGEN_WINDOW], nc = 0;
  int lo = pi.trouble - MCP_DGEN_WINDOW;
  for (int d = lo > 0 ? lo : 0; d < pi.trouble; d++)
    if (is_open(p, pi.node[d])) cand[nc++] = pi.node[d];
  if (nc == 0) return uniform(p, rng, node, action);
  int n = cand[mcp_rng_below(rng, (uint32_t)nc)];
  int acts[MCP_MAX_ACTIONS];
  int m = mcp_dgen_untried(p, n, acts);
  if (m == 0) return uniform(p, rng, node, action);
  /* How each action fared in the segments at the trouble's depth. */
  double bad[MCP_MAX_ACTIONS] = {0}, cnt[MCP_MAX_ACTIONS] = {0};
  int top = mcp_dgen_nodes(p);
  for (int i = 1; i < top; i++) {
    const mcp_node *x = &p->pool.node[i];
    if (!(x->flags & MCP_NODE_SIM) || x->depth != pi.trouble) continue;
    bad[x->action] += badness(p, x);
    cnt[x->action] += 1.0;
  }
  /* Lowest mean badness, an unseen action counting 0.5; ties at random
   * (the scan starts at a random untried action). */
  int start = (int)mcp_rng_below(rng, (uint32_t)m), best = -1;
  double best_s = 2.0;
  for (int k = 0; k < m; k++) {
    int a = acts[(start + k) % m];
    double s = (bad[a] + 0.5) / (cnt[a] + 1.0);
    if (s < best_s) best_s = s, best = a;
  }
  *node = n;
  *action = best;
  return 0;
}

const mcp_dgen mcp_dgen_hazard = {"hazard", hazard_pick, NULL};

int mcp_dgen_feature_count(int n_actions) {
  return MCP_DGEN_BASE_FEATURES + n_actions;
}

static const char *const base_names[MCP_DGEN_BASE_FEATURES] = {
    "bias", "depth", "on_plan", "before_trouble",
    "plan_fell", "hazard_ahead", "own_hazard", "own_speed_error",
    "since_switch", "plan_action", "tried"};
static const char *const action_names[MCP_MAX_ACTIONS] = {
    "action0", "action1", "action2", "action3", "action4", "action5",
    "action6", "action7", "action8", "action9", "action10", "action11",
    "action12", "action13", "action14", "action15"};

const char *mcp_dgen_feature_name(int k, int n_actions) {
  if (k < 0 || n_actions < 0 || n_actions > MCP_MAX_ACTIONS) return NULL;
  if (k < MCP_DGEN_BASE_FEATURES) return base_names[k];
  k -= MCP_DGEN_BASE_FEATURES;
  return k < n_actions ? action_names[k] : NULL;
}

static void features(const mcp_planner *p, const path_info *pi, int node,
                     int action, double *x) {
  const mcp_node *nd = p->pool.node, *n = &nd[node];
  int nf = mcp_dgen_feature_count(p->n_actions), d = n->depth;
  double dm = (double)p->depth_max, tol = p->cfg.reward.speed_tol;
  for (int k = 0; k < nf; k++) x[k] = 0.0;
  x[0] = 1.0;
  x[1] = d / dm;
  int on = d <= pi->len && pi->len > 0 && pi->node[d] == node;
  x[2] = on;
  if (on && pi->trouble > d) {
    double near = 1.0 - (double)(pi->trouble - 1 - d) / MCP_DGEN_WINDOW;
    x[3] = near > 0.0 ? near : 0.0;
  }
  x[4] = pi->len > 0 && pi->fell;
  if (d + 1 <= pi->len) {
    const mcp_features *s = &nd[pi->node[d + 1]].seg;
    x[5] = rate(s->risk, s->time);
    x[9] = nd[pi->node[d + 1]].action == action;
  }
  if (d > 0) {
    x[6] = rate(n->seg.risk, n->seg.time);
    double e = sqrt(rate(n->seg.vel_err2, n->seg.time)) / tol;
    x[7] = e < 4.0 ? e : 4.0;
    int run = 0;
    for (int i = node; i > 0 && nd[i].action == n->action; i = nd[i].parent)
      run++;
    x[8] = run / dm;
  }
  x[10] = (double)n->tried / p->n_actions;
  x[MCP_DGEN_BASE_FEATURES + action] = 1.0;
}

int mcp_dgen_features(const mcp_planner *p, int node, int action, double *x) {
  if (!p->ops->open_count || !x || action < 0 || action >= p->n_actions)
    return MCP_ERR_ARG;
  if (mcp_dgen_node(p, node, NULL, NULL, NULL, NULL) != MCP_OK)
    return MCP_ERR_ARG;
  path_info pi;
  best_path(p, &pi);
  features(p, &pi, node, action, x);
  return MCP_OK;
}

static double score(const mcp_dgen_model *m, const double *x, int nf) {
  double z = 0.0;
  for (int k = 0; k < nf; k++) z += m->w[k] * x[k];
  return z;
}

static int learned_pick(void *user, const mcp_planner *p, mcp_rng *rng,
                        int *node, int *action) {
  (void)user;
  path_info pi;
  best_path(p, &pi);
  if (pi.len == 0 || mcp_rng_uniform(rng) >= learned_focus)
    return uniform(p, rng, node, action);
  const mcp_dgen_model *m = &p->cfg.dgen_model;
  int nf = mcp_dgen_feature_count(p->n_actions);
  double x[MCP_DGEN_MAX_FEATURES], best_z = -HUGE_VAL;
  int bn = -1, ba = -1, acts[MCP_MAX_ACTIONS];
  /* Every untried action at the best plan's open nodes ... */
  for (int d = 0; d < pi.len; d++) {
    int n = pi.node[d];
    if (!is_open(p, n)) continue;
    int k = mcp_dgen_untried(p, n, acts);
    for (int j = 0; j < k; j++) {
      features(p, &pi, n, acts[j], x);
      double z = score(m, x, nf);
      if (z > best_z) best_z = z, bn = n, ba = acts[j];
    }
  }
  /* ... and a few uniform draws from the rest of the tree. */
  for (int s = 0; s < MCP_DGEN_SAMPLES; s++) {
    int n = -1, a = -1;
    if (uniform(p, rng, &n, &a) != 0) break;
    features(p, &pi, n, a, x);
    double z = score(m, x, nf);
    if (z > best_z) best_z = z, bn = n, ba = a;
  }
  if (bn < 0) return uniform(p, rng, node, action);
  *node = bn;
  *action = ba;
  return 0;
}

const mcp_dgen mcp_dgen_learned = {"learned", learned_pick, NULL};
