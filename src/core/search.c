/* The batch driver every searching planner shares. A batch is chosen on the calling
 * thread with the planner's RNG, each rollout reserving its worst case
 * (a budget grant and a pool block for every segment to the horizon), so
 * the choice cannot depend on thread timing and the hard budget holds
 * whatever runs first. The batch then runs on the threads, and the
 * results are integrated in batch order: unused reservations are given
 * back, complete rollouts go to the planner, and a rollout whose
 * reservation ran short continues next batch if the returns paid for more. */
#include <string.h>

#include "core/work.h"
#include "mcplan/reward.h"

#include "core/noalloc.h"

/* One segment under every noise sample (cfg.noise_samples > 0): each
 * sample's state gets its impulse for this depth, then the segment; a
 * sample that fell stays fallen and costs nothing more. The node's own
 * features are the samples' mean, terminal when every sample is; what
 * the budget is charged is the sum. */
/* The context sample s runs on: a sampled world's when the domain has
 * them (mcp_domain.sample_ctx), else the thread's own. */
static void *sample_ctx(const mcp_domain *dom, void *ctx, int s) {
  return dom->n_sample_ctx > 0 ? dom->sample_ctx[s % dom->n_sample_ctx] : ctx;
}

static void noisy_segment(mcp_planner *p, void *thread_ctx, mcp_job *j, int k,
                          int parent, mcp_node *cn) {
  const mcp_domain *dom = p->dom;
  int child = j->slot[k];
  int d = p->pool.node[parent].depth;
  double g = j->grant[k] / p->samples, spent = 0.0;
  int fallen = 0;
  memcpy(mcp_pool_state(&p->pool, child), mcp_pool_state(&p->pool, parent),
         (size_t)p->samples * p->srec);
  memset(&cn->seg, 0, sizeof cn->seg);
  for (int s = 0; s < p->samples; s++) {
    void *st = mcp_tree_sample_state(p, child, s);
    mcp_features *cum = mcp_tree_sample_f(p, child, s);
    if (cum->terminal) {
      fallen++;
      continue;
    }
    mcp_features f;
    memset(&f, 0, sizeof f);
    void *ctx = sample_ctx(dom, thread_ctx, s);
    dom->perturb(ctx, st, p->xi + ((size_t)s * (size_t)p->depth_max + (size_t)d) * (size_t)p->n_noise);
    if (dom->advance(ctx, st, j->acts[k], g, &f) != MCP_OK) {
      memset(&f, 0, sizeof f);
      f.time = g;
      f.terminal = 1;
    }
    spent += f.time;
    mcp_reward_add(cum, &f);
    if (f.terminal) fallen++;
    cn->seg.time += f.time / p->samples;
    cn->seg.vel_err2 += f.vel_err2 / p->samples;
    cn->seg.tilt2 += f.tilt2 / p->samples;
    cn->seg.progress += f.progress / p->samples;
    cn->seg.risk += f.risk / p->samples;
  }
  cn->seg.terminal = fallen == p->samples;
  j->spent[k] = spent;
}

/* Simulate a job's reserved segments with domain context `ctx` (a task
 * of the workers: it touches only the job and its own slots). */
static void job_task(void *arg, int i, void *ctx) {
  mcp_planner *p = arg;
  mcp_job *j = &p->job[p->order[i]];
  mcp_pool *pl = &p->pool;
  const mcp_domain *dom = p->dom;
  for (int k = j->done; k < j->n_res; k++) {
    if (mcp_budget_late(&p->budget)) {
      j->late = 1;
      return;
    }
    int parent = k ? j->slot[k - 1] : j->start;
    mcp_node *cn = &pl->node[j->slot[k]];
    if (p->samples > 0) {
      noisy_segment(p, ctx, j, k, parent, cn);
    } else {
      void *s = mcp_pool_state(pl, j->slot[k]);
      memcpy(s, mcp_pool_state(pl, parent), dom->state_size);
      memset(&cn->seg, 0, sizeof cn->seg);
      if (dom->advance(ctx, s, j->acts[k], j->grant[k], &cn->seg) != MCP_OK) {
        /* The domain could not simulate this (an unstable step, say):
         * count it as a fall over the whole grant, the conservative
         * reading. */
        memset(&cn->seg, 0, sizeof cn->seg);
        cn->seg.time = j->grant[k];
        cn->seg.terminal = 1;
      }
      j->spent[k] = cn->seg.time;
    }
    cn->flags |= MCP_NODE_SIM;
    j->done = k + 1;
    if (cn->seg.terminal) {
      cn->flags |= MCP_NODE_TERMINAL;
      j->terminal = 1;
      return;
    }
  }
}

/* Reserve segments from j->done on, as far as the budget and pool go. */
static void reserve(mcp_planner *p, mcp_job *j) {
  mcp_pool *pl = &p->pool;
  j->n_res = j->done;
  j->late = 0;
  while (j->n_res < j->n_want) {
    int k = j->n_res;
    int parent = k ? j->slot[k - 1] : j->start;
    double g = mcp_budget_take(&p->budget, p->seg_cost);
    if (g <= 0.0) {
      j->why = MCP_END_BUDGET;
      return;
    }
    int fresh = pl->node[parent].child < 0;
    if (fresh && mcp_pool_block(pl, parent) < 0) {
      mcp_budget_settle(&p->budget, g, 0.0);
      j->why = MCP_END_POOL_FULL;
      return;
    }
    j->grant[k] = g;
    j->newblk[k] = (unsigned char)fresh;
    j->slot[k] = pl->node[parent].child + j->acts[k];
    if (k == 0) pl->node[j->slot[0]].flags |= MCP_NODE_TAKEN;
    j->n_res++;
  }
}

/* Give back what a job reserved and did not simulate: budget in segment
 * order (as a one-at-a-time search would), blocks deepest first. The
 * start node's block stays: other jobs of the batch may use it. */
static void settle(mcp_planner *p, mcp_job *j, int from) {
  mcp_pool *pl = &p->pool;
  for (int k = from; k < j->done; k++)
    mcp_budget_settle(&p->budget, j->grant[k], j->spent[k]);
  for (int k = j->done; k < j->n_res; k++)
    mcp_budget_settle(&p->budget, j->grant[k], 0.0);
  for (int k = j->n_res - 1; k >= j->done && k > 0; k--) {
    if (!j->newblk[k]) continue;
    int parent = j->slot[k - 1];
    mcp_pool_release(pl, pl->node[parent].child);
    pl->node[parent].child = -1;
  }
  j->n_res = j->done;
}

/* A rollout that ends the cycle cut short: the tree's counts are made
 * whole (as if it had been integrated) and it may be the best cut plan. */
static void cut(mcp_planner *p, const mcp_job *j) {
  for (int k = 1; k < j->done; k++) p->pool.node[j->slot[k - 1]].tried++;
  if (j->done == 0) {
    /* Its pick never ran: a tree kept for the next cycle must not count it. */
    p->pool.node[j->start].tried--;
    return;
  }
  int leaf = j->slot[j->done - 1];
  mcp_features f;
  mcp_tree_sum_root_first(p, leaf, &f);
  f.terminal = 0;
  double r = mcp_reward_plan(&p->cfg.reward, &f, p->horizon_time);
  /* The longest wins (it has been seen to live longest), then the best. */
  mcp_cut *c = &p->cut;
  if (c->leaf < 0 || f.time > c->time + 1e-9 ||
      (f.time > c->time - 1e-9 && r > c->reward)) {
    c->leaf = leaf;
    c->time = f.time;
    c->reward = r;
  }
}

/* Re-check candidates: the cycle's first complete plan, and the best
 * ones that did not fall, best reward first (ties: the earlier). */
static void keep_candidate(mcp_planner *p, int leaf, double r, const mcp_features *f) {
  if (p->cand_first < 0) p->cand_first = leaf;
  if (f->terminal || leaf == p->cand_first) return;
  int n = p->n_cand;
  if (n == MCP_MAX_CANDIDATES && !(r > p->cand_r[n - 1])) return;
  if (n < MCP_MAX_CANDIDATES) n++;
  int k = n - 1;
  while (k > 0 && r > p->cand_r[k - 1]) {
    p->cand[k] = p->cand[k - 1];
    p->cand_r[k] = p->cand_r[k - 1];
    k--;
  }
  p->cand[k] = leaf;
  p->cand_r[k] = r;
  p->n_cand = n;
}

/* Sample i's rollout of the plan being re-checked, from the prediction
 * (a task of the workers: it touches only its own scratch). */
static void check_task(void *arg, int i, void *thread_ctx) {
  mcp_planner *p = arg;
  const mcp_domain *dom = p->dom;
  void *ctx = sample_ctx(dom, thread_ctx, i);
  void *s = p->chk_state + (size_t)i * ((dom->state_size + 15u) & ~(size_t)15u);
  mcp_features *f = &p->chk_f[i];
  memcpy(s, p->pred, dom->state_size);
  memset(f, 0, sizeof *f);
  int n = p->chk_len < p->chk_window ? p->chk_len : p->chk_window;
  for (int d = 0; d < n && !f->terminal; d++) {
    if (mcp_budget_late(&p->budget)) {
      f->time = -1.0; /* unfinished: the check does not count */
      return;
    }
    dom->perturb(ctx, s, p->xi + ((size_t)i * (size_t)p->depth_max + (size_t)d) * (size_t)p->n_noise);
    mcp_features g;
    memset(&g, 0, sizeof g);
    if (dom->advance(ctx, s, p->chk_plan[d], p->cycle, &g) != MCP_OK) {
      memset(&g, 0, sizeof g);
      g.time = p->cycle;
      g.terminal = 1;
    }
    mcp_reward_add(f, &g);
  }
}

/* The root's child a plan starts with (its first action). */
static int first_node(const mcp_planner *p, int leaf) {
  while (leaf > 0 && p->pool.node[leaf].depth > 1) leaf = p->pool.node[leaf].parent;
  return leaf;
}

void mcp_search_recheck(mcp_planner *p) {
  int order[MCP_MAX_CANDIDATES + 1], n = 0;
  if (p->cand_first >= 0 && !(p->pool.node[p->cand_first].flags & MCP_NODE_TERMINAL))
    order[n++] = p->cand_first;
  for (int k = 0; k < p->n_cand; k++) order[n++] = p->cand[k];
  int best = -1, best_falls = 0, det_checked = 0;
  double best_r = 0.0;
  for (int c = 0; c < n; c++) {
    p->chk_len = mcp_tree_plan(p, order[c], p->chk_plan);
    if (p->chk_len < 1) continue;
    int n_noisy = p->chk_len < p->chk_window ? p->chk_len : p->chk_window;
    double g = mcp_budget_take(&p->budget, p->cycle * n_noisy * p->checks);
    if (g <= 0.0) break;
    mcp_workers_run(&p->workers, p->checks, check_task, p);
    /* Beyond the window: the plan's own segments, from the tree. */
    mcp_features rest;
    memset(&rest, 0, sizeof rest);
    for (int i = order[c]; i > 0 && p->pool.node[i].depth > n_noisy;
         i = p->pool.node[i].parent)
      mcp_reward_add(&rest, &p->pool.node[i].seg);
    double spent = 0.0, sum = 0.0;
    int late = 0, falls = 0;
    for (int i = 0; i < p->checks; i++) {
      mcp_features *f = &p->chk_f[i];
      if (f->time < 0.0) {
        late = 1;
        continue;
      }
      spent += f->time;
      falls += f->terminal != 0;
      if (!f->terminal) mcp_reward_add(f, &rest);
      sum += mcp_reward_plan(&p->cfg.reward, f, p->horizon_time);
    }
    mcp_budget_settle(&p->budget, g, late ? g : spent);
    if (late) break;
    p->chk_n++;
    p->chk_fell += falls > 0;
    det_checked |= order[c] == p->best_leaf;
    if (p->cfg.noise_rank == 0) {
      /* Falls first, then the model's own reward: a handful of samples
       * estimates how often a plan falls far better than its reward, and
       * ranking on noisy rewards would switch plans on luck (the winner's
       * curse), which costs MCDS the steadiness of its seed. */
      mcp_features own;
      mcp_tree_sum_leaf_first(p, order[c], &own);
      double r = mcp_reward_plan(&p->cfg.reward, &own, p->horizon_time);
      if (best < 0 || falls < best_falls || (falls == best_falls && r > best_r)) {
        best = order[c];
        best_r = r;
        best_falls = falls;
      }
      continue;
    }
    double r = sum / p->checks;
    if (best < 0 || r > best_r) {
      best = order[c];
      best_r = r;
    }
  }
  if (best < 0) return; /* nothing re-checked: the deterministic best */
  /* The budget did not reach the deterministic best (large K, a small
   * share): the samples cannot say it is worse, so it stands. */
  if (p->best_leaf >= 0 && !(p->pool.node[p->best_leaf].flags & MCP_NODE_TERMINAL) &&
      !det_checked)
    return;
  if (best != p->best_leaf) {
    p->chk_switched = 1;
    p->chk_switched_first = p->best_leaf < 0 || first_node(p, best) != first_node(p, p->best_leaf);
  }
  p->best_leaf = best;
  p->best_reward = best_r;
  mcp_tree_sum_leaf_first(p, best, &p->best_f);
}

/* The order the threads take a batch's jobs in: with one thread, batch
 * order; with more, longest reservation first (stable), so a long rollout
 * does not start last and leave the other threads idle while it runs
 * (longest-processing-time list scheduling). The results are integrated
 * in batch order whatever ran first, so the plan does not change. */
static void order_batch(mcp_planner *p, int n) {
  for (int i = 0; i < n; i++) {
    int left = p->job[i].n_res - p->job[i].done, k = i;
    if (p->workers.live > 0)
      while (k > 0) {
        const mcp_job *q = &p->job[p->order[k - 1]];
        if (q->n_res - q->done >= left) break;
        p->order[k] = p->order[k - 1];
        k--;
      }
    p->order[k] = i;
  }
}

/* How long the batch just run kept its busiest thread, in simulated
 * seconds: the handout of mcp_workers_run (each job in `order` to the
 * thread free first) replayed with each job's cost its simulated time.
 * A model, exact and load-free, of where the threads wait for each other
 * (a segment's cost varies a little with its contacts). */
static double batch_span(const mcp_planner *p, int n, const int *from) {
  double fin[MCP_MAX_THREADS] = {0}, span = 0.0;
  int t_n = p->workers.n_threads;
  for (int i = 0; i < n; i++) {
    const mcp_job *j = &p->job[p->order[i]];
    double c = 0.0;
    for (int k = from[p->order[i]]; k < j->done; k++)
      c += p->pool.node[j->slot[k]].seg.time;
    int t = 0;
    for (int u = 1; u < t_n; u++)
      if (fin[u] < fin[t]) t = u;
    fin[t] += c;
    if (fin[t] > span) span = fin[t];
  }
  return span;
}

void mcp_search_offer(mcp_planner *p, int leaf, double r, const mcp_features *f) {
  if (p->checks) keep_candidate(p, leaf, r, f);
  if (p->best_leaf < 0 || r > p->best_reward) {
    p->best_leaf = leaf;
    p->best_reward = r;
    p->best_f = *f;
  }
}

int mcp_search_cut_wins(const mcp_planner *p, const mcp_features *f) {
  if (p->cut.leaf < 0) return 0;
  if (!f) return 1;
  return f->terminal && p->cut.time >= f->time - 1e-9;
}

int mcp_search_final_leaf(const mcp_planner *p, mcp_cycle_stats *st) {
  int leaf = p->best_leaf;
  if (mcp_search_cut_wins(p, leaf >= 0 ? &p->best_f : NULL)) {
    st->best_reward = p->cut.reward;
    st->best_cut = 1;
    return p->cut.leaf;
  }
  st->best_reward = p->best_reward;
  return leaf;
}

static mcp_end search_run(mcp_planner *p, const mcp_search_ops *ops,
                          const mcp_job *first);

/* With re-checks, the search gets (1 - noise_share) of the budget and the
 * candidates' re-checks the rest. */
mcp_end mcp_search(mcp_planner *p, const mcp_search_ops *ops,
                   const mcp_job *first) {
  p->n_cand = 0;
  p->cand_first = -1;
  if (!p->checks) return search_run(p, ops, first);
  double limit = p->budget.limit;
  p->budget.limit = limit * (1.0 - p->cfg.noise_share);
  if (p->budget.limit < p->budget.used) p->budget.limit = p->budget.used;
  mcp_end e = search_run(p, ops, first);
  p->budget.limit = limit;
  mcp_search_recheck(p);
  return e;
}

static mcp_end search_run(mcp_planner *p, const mcp_search_ops *ops,
                          const mcp_job *first) {
  p->cut.leaf = -1;
  int carry = 0;
  if (first) {
    p->job[0] = *first;
    carry = 1;
  }
  for (;;) {
    int n = 0, open = 1;
    int from[MCP_MAX_BATCH];
    if (carry) {
      mcp_job *j = &p->job[0];
      from[0] = j->done;
      reserve(p, j);
      if (j->n_res == j->done) {
        cut(p, j);
        return j->why;
      }
      n = 1;
      open = j->n_res == j->n_want;
    }
    while (open && n < p->batch) {
      mcp_job *j = &p->job[n];
      int r = ops->select(p, j);
      if (r != 0) {
        if (r == 1 && n == 0) return MCP_END_EXHAUSTED;
        break;
      }
      j->done = 0;
      j->terminal = 0;
      from[n] = 0;
      reserve(p, j);
      open = j->n_res == j->n_want;
      n++;
    }
    if (n == 0) return MCP_END_EXHAUSTED; /* a planner bug: never spin */
    order_batch(p, n);
    mcp_workers_run(&p->workers, n, job_task, p);
    p->span_sim += batch_span(p, n, from);

    carry = 0;
    int late = 0;
    for (int i = 0; i < n; i++) {
      mcp_job *j = &p->job[i];
      settle(p, j, from[i]);
      if (j->terminal || j->done == j->n_want) {
        if (j->terminal) p->falls++;
        ops->done(p, j);
        p->pool.node[j->slot[0]].flags &= (unsigned char)~MCP_NODE_TAKEN;
      } else if (j->late) {
        late = 1;
        cut(p, j);
      } else {
        /* Only the batch's last job can have run short of reservations. */
        if (i != 0) p->job[0] = *j;
        carry = 1;
      }
    }
    if (late) {
      if (carry) cut(p, &p->job[0]);
      return MCP_END_DEADLINE;
    }
  }
}
