/* Faults injected on receive: a fixed queue of held and delayed messages
 * between LCM and the node's handlers (fault.h). */
#include "lcm/fault.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/io.h"
#include "lcm/msg.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"

typedef struct fsub {
  mlcm_fault *f;
  lcm_subscription_t *lcm_sub;
  lcm_msg_handler_t handler;
  void *user;
  const char *channel;
  mcp_rng rng;
  int held; /* queue slot of the message held back (-1: none) */
} fsub;

typedef struct fslot {
  int used, sub, len;
  int held;       /* waiting for the next message of its channel */
  double release; /* monotonic s (held: the latest it waits) */
  uint64_t seq;   /* order among equal release times */
  uint8_t *data;
} fslot;

struct mlcm_fault {
  mlcm_fault_cfg cfg;
  int on;
  lcm_t *lcm;
  uint64_t stream;
  fsub subs[MLCM_FAULT_SUBS];
  int nsubs;
  fslot q[MLCM_FAULT_QUEUE];
  uint8_t *arena;
  int cap; /* bytes a slot holds */
  uint64_t seq;
  int counts[MLCM_FAULT__COUNT];
};

static double now(void) { return mcp_clock_monotonic_now(NULL); }

mlcm_fault *mlcm_fault_create(const mlcm_fault_cfg *cfg, lcm_t *lcm,
                              uint64_t stream, char *why, size_t why_len) {
  const double p[] = {cfg->drop, cfg->dup, cfg->reorder};
  for (int k = 0; k < 3; k++)
    if (!(p[k] >= 0 && p[k] <= 1)) {
      snprintf(why, why_len, "fault probabilities must be in [0, 1]");
      return NULL;
    }
  if (!(cfg->delay >= 0 && cfg->delay <= 10)) {
    snprintf(why, why_len, "fault delay must be in [0, 10] s");
    return NULL;
  }
  mlcm_fault *f = calloc(1, sizeof *f);
  if (!f) {
    snprintf(why, why_len, "out of memory");
    return NULL;
  }
  f->cfg = *cfg;
  f->on = mlcm_fault_on(cfg);
  f->lcm = lcm;
  f->stream = stream;
  if (f->on) {
    f->cap = mlcm_msg_max_encoded();
    f->arena = malloc((size_t)f->cap * MLCM_FAULT_QUEUE);
    if (!f->arena) {
      snprintf(why, why_len, "out of memory for the fault queue");
      free(f);
      return NULL;
    }
    for (int k = 0; k < MLCM_FAULT_QUEUE; k++)
      f->q[k].data = f->arena + (size_t)f->cap * (size_t)k;
  }
  return f;
}

void mlcm_fault_free(mlcm_fault *f) {
  if (!f) return;
  for (int k = 0; k < f->nsubs; k++)
    if (f->subs[k].lcm_sub) lcm_unsubscribe(f->lcm, f->subs[k].lcm_sub);
  free(f->arena);
  free(f);
}

static void deliver(fsub *s, const void *data, int len) {
  lcm_recv_buf_t rb;
  memset(&rb, 0, sizeof rb);
  rb.data = (void *)data;
  rb.data_size = (uint32_t)len;
  rb.recv_utime = mlcm_utime_now();
  rb.lcm = s->f->lcm;
  s->handler(&rb, s->channel, s->user);
}

/* A copy of the message into a free slot, due at `release`; -1: full. */
static int enqueue(mlcm_fault *f, int sub, const void *data, int len,
                   double release, int held) {
  if (len > f->cap) return -1;
  for (int k = 0; k < MLCM_FAULT_QUEUE; k++) {
    fslot *q = &f->q[k];
    if (q->used) continue;
    memcpy(q->data, data, (size_t)len);
    q->used = 1;
    q->sub = sub;
    q->len = len;
    q->held = held;
    q->release = release;
    q->seq = f->seq++;
    return k;
  }
  f->counts[MLCM_FAULT_OVERFLOW]++;
  return -1;
}

/* A message released at `release`: the one held back on its channel goes
 * right behind it. */
static void release_held_after(mlcm_fault *f, fsub *s, double release) {
  if (s->held < 0) return;
  fslot *h = &f->q[s->held];
  h->held = 0;
  h->release = release;
  h->seq = f->seq++;
  s->held = -1;
}

static void on_raw(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  fsub *s = user;
  mlcm_fault *f = s->f;
  int sub = (int)(s - f->subs);
  /* Three draws a message, used or not: the stream stays aligned. */
  double u_drop = mcp_rng_uniform(&s->rng);
  double u_dup = mcp_rng_uniform(&s->rng);
  double u_reorder = mcp_rng_uniform(&s->rng);
  if (u_drop < f->cfg.drop) {
    f->counts[MLCM_FAULT_DROP]++;
    return;
  }
  int copies = u_dup < f->cfg.dup ? 2 : 1;
  if (copies == 2) f->counts[MLCM_FAULT_DUP]++;
  double t = now(), release = t + f->cfg.delay;
  if (f->cfg.delay > 0) f->counts[MLCM_FAULT_DELAY]++;
  if (u_reorder < f->cfg.reorder && s->held < 0) {
    /* Held back until the next message of this channel is released. */
    int k = enqueue(f, sub, rb->data, (int)rb->data_size,
                    release + MLCM_FAULT_HOLD, 1);
    if (k >= 0) {
      s->held = k;
      f->counts[MLCM_FAULT_REORDER]++;
      if (copies == 2) enqueue(f, sub, rb->data, (int)rb->data_size,
                               release + MLCM_FAULT_HOLD, 0);
    }
    return;
  }
  int queued = f->cfg.delay > 0;
  for (int c = 0; c < copies; c++) {
    if (queued) {
      if (enqueue(f, sub, rb->data, (int)rb->data_size, release, 0) < 0) return;
    } else {
      deliver(s, rb->data, (int)rb->data_size);
    }
  }
  if (queued) {
    release_held_after(f, s, release);
  } else if (s->held >= 0) {
    /* Now, behind this one. */
    fslot *h = &f->q[s->held];
    s->held = -1;
    h->used = 0;
    deliver(s, h->data, h->len);
  }
}

lcm_subscription_t *mlcm_fault_subscribe(mlcm_fault *f, const char *channel,
                                         lcm_msg_handler_t handler, void *user) {
  if (f->nsubs == MLCM_FAULT_SUBS) return NULL;
  fsub *s = &f->subs[f->nsubs];
  if (!f->on) {
    /* Straight through, kept only for mlcm_fault_free to unsubscribe. */
    s->lcm_sub = lcm_subscribe(f->lcm, channel, handler, user);
    if (s->lcm_sub) f->nsubs++;
    return s->lcm_sub;
  }
  s->f = f;
  s->handler = handler;
  s->user = user;
  s->channel = channel;
  s->held = -1;
  mcp_rng_seed(&s->rng, mcp_rng_derive(mcp_rng_derive(f->cfg.seed, f->stream),
                                       (uint64_t)f->nsubs + 1));
  s->lcm_sub = lcm_subscribe(f->lcm, channel, on_raw, s);
  if (!s->lcm_sub) return NULL;
  f->nsubs++;
  return s->lcm_sub;
}

void mlcm_fault_unsubscribe(mlcm_fault *f, lcm_subscription_t *sub) {
  if (!sub) return;
  for (int k = 0; k < f->nsubs; k++)
    if (f->subs[k].lcm_sub == sub) {
      lcm_unsubscribe(f->lcm, sub);
      f->subs[k].lcm_sub = NULL;
    }
}

/* The earliest slot due by `t` (-1: none), by release time then order. */
static int next_due(const mlcm_fault *f, double t) {
  int best = -1;
  for (int k = 0; k < MLCM_FAULT_QUEUE; k++) {
    const fslot *q = &f->q[k];
    if (!q->used || q->release > t) continue;
    if (best < 0 || q->release < f->q[best].release ||
        (q->release == f->q[best].release && q->seq < f->q[best].seq))
      best = k;
  }
  return best;
}

static void release_due(mlcm_fault *f) {
  for (int k; (k = next_due(f, now())) >= 0;) {
    fslot *q = &f->q[k];
    fsub *s = &f->subs[q->sub];
    if (q->held) s->held = -1; /* waited its longest */
    q->used = 0;
    /* The slot is free but not reused before the handler returns: nothing
     * is enqueued from inside a handler. */
    deliver(s, q->data, q->len);
  }
}

int mlcm_fault_pump(mlcm_fault *f, double timeout) {
  if (!f->on) return mlcm_io_pump(f->lcm, timeout);
  release_due(f);
  double t = now(), wait = timeout;
  for (int k = 0; k < MLCM_FAULT_QUEUE; k++)
    if (f->q[k].used && f->q[k].release - t < wait) wait = f->q[k].release - t;
  int rc = mlcm_io_pump(f->lcm, wait > 0 ? wait : 0);
  release_due(f);
  return rc;
}

const int *mlcm_fault_counts(const mlcm_fault *f) { return f->counts; }

int mlcm_fault_in_flight(const mlcm_fault *f) {
  int n = 0;
  for (int k = 0; k < MLCM_FAULT_QUEUE; k++) n += f->q[k].used;
  return n;
}
