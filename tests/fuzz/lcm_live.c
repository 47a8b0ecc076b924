/* lcm-fuzz: the live half of the fuzzing (the coverage-guided half is
 * tests/fuzz/fuzz_*.c, in process). It publishes malformed messages on
 * every mcplan channel while a world and a planner run, to show both
 * processes reject them without harm (tools/lcm-test.sh fuzz).
 *
 * It listens to the real traffic and sends, at --rate messages a second:
 * random bytes, real messages truncated, extended, with bytes flipped, with
 * a field overwritten by NaN or infinity, with another type's fingerprint,
 * other channels' messages, old messages replayed (cycles from the past),
 * and, with --corpus DIR, the inputs libFuzzer kept for that message type
 * (DIR/state, DIR/action, DIR/status, DIR/terrain: tests/fuzz/corpus).
 * Messages it sent itself are recognised and never reused.
 *   lcm-fuzz [--lcm-url URL] [--seconds S] [--rate HZ] [--seed N] [--corpus DIR]
 */
#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/lcm.h>

#include "lcm/msg.h"
#include "lcm/io.h"
#include "mcplan/opts.h"
#include "mcplan/rng.h"
#include "mcplan/runtime.h"

#define NCH 4
#define CAP 32768 /* the largest message (terrain_t) is about 18.5 kB */
#define RING 64

static const char *channels[NCH] = {MLCM_CH_STATE, MLCM_CH_ACTION,
                                    MLCM_CH_STATUS, MLCM_CH_TERRAIN};
/* The fuzz target (corpus directory) of each channel's message type. */
static const char *targets[NCH] = {"state", "action", "status", "terrain"};

/* Corpus inputs per channel, loaded once (at most CORPUS_MAX each). */
#define CORPUS_MAX 256
typedef struct corpus {
  uint8_t *data[CORPUS_MAX];
  int len[CORPUS_MAX];
  int n;
} corpus;

static int load_corpus(corpus *c, const char *root, const char *target) {
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/%s", root, target);
  DIR *d = opendir(dir);
  if (!d) return -1;
  struct dirent *e;
  while ((e = readdir(d)) && c->n < CORPUS_MAX) {
    if (e->d_name[0] == '.') continue;
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    FILE *f = fopen(path, "rb");
    if (!f) continue;
    uint8_t *buf = malloc(CAP);
    size_t n = buf ? fread(buf, 1, CAP, f) : 0;
    fclose(f);
    if (!n) {
      free(buf);
      continue;
    }
    c->data[c->n] = buf;
    c->len[c->n++] = (int)n;
  }
  closedir(d);
  return 0;
}

typedef struct capture {
  uint8_t latest[CAP], old[CAP];
  int latest_len, old_len;
} capture;

typedef struct fuzz {
  capture cap[NCH];
  uint64_t sent[RING]; /* hashes of what we sent */
  int sent_next;
  long heard;
} fuzz;

enum { M_RANDOM,
       M_TRUNCATE,
       M_EXTEND,
       M_FLIP,
       M_NONFINITE,
       M_FINGERPRINT,
       M_CROSS,
       M_REPLAY,
       M_CORPUS,
       M__COUNT };
static const char *mut_names[M__COUNT] = {"random", "truncate", "extend", "flip",
                                          "nonfinite", "fingerprint", "cross",
                                          "replay", "corpus"};

static volatile sig_atomic_t stop_flag;
static void on_signal(int s) {
  (void)s;
  stop_flag = 1;
}

static uint64_t hash(const uint8_t *p, int n) {
  uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < n; i++) h = (h ^ p[i]) * 1099511628211ULL;
  return h ^ (uint64_t)n;
}

static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  fuzz *fz = user;
  int n = (int)rb->data_size;
  uint64_t h = hash(rb->data, n);
  for (int i = 0; i < RING; i++)
    if (fz->sent[i] == h) return;
  for (int k = 0; k < NCH; k++) {
    if (strcmp(ch, channels[k]) || n > CAP) continue;
    capture *c = &fz->cap[k];
    memcpy(c->latest, rb->data, (size_t)n);
    c->latest_len = n;
    if (!c->old_len) {
      memcpy(c->old, rb->data, (size_t)n);
      c->old_len = n;
    }
    fz->heard++;
  }
}

int main(int argc, char **argv) {
  const char *url = NULL;
  double seconds = 10, rate = 100;
  uint64_t seed = 1;
  const char *corpus_dir = NULL;
  for (int i = 1; i < argc; i++) {
    int ok = i + 1 < argc;
    if (ok && !strcmp(argv[i], "--lcm-url")) url = argv[++i];
    else if (ok && !strcmp(argv[i], "--seconds")) ok = !mcp_opts_double(argv[++i], 0.1, 1e6, &seconds);
    else if (ok && !strcmp(argv[i], "--rate")) ok = !mcp_opts_double(argv[++i], 1, 1e5, &rate);
    else if (ok && !strcmp(argv[i], "--seed")) ok = !mcp_opts_u64(argv[++i], &seed);
    else if (ok && !strcmp(argv[i], "--corpus")) corpus_dir = argv[++i];
    else ok = 0;
    if (!ok) {
      fprintf(stderr,
              "usage: lcm-fuzz [--lcm-url URL] [--seconds S] [--rate HZ] [--seed N] "
              "[--corpus DIR]\n");
      return 2;
    }
  }
  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    fprintf(stderr, "lcm-fuzz: cannot open LCM\n");
    return 1;
  }
  static fuzz fz;
  static corpus cps[NCH];
  for (int k = 0; corpus_dir && k < NCH; k++)
    if (load_corpus(&cps[k], corpus_dir, targets[k]) || !cps[k].n) {
      fprintf(stderr, "lcm-fuzz: no corpus in %s/%s\n", corpus_dir, targets[k]);
      return 2;
    }
  static uint8_t out[CAP + 64];
  for (int k = 0; k < NCH; k++) lcm_subscribe(lcm, channels[k], on_msg, &fz);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  mcp_rng r;
  mcp_rng_seed(&r, seed);
  long counts[NCH][M__COUNT] = {{0}};
  double t0 = mcp_clock_monotonic_now(NULL), next = t0;
  while (!stop_flag && mcp_clock_monotonic_now(NULL) - t0 < seconds) {
    /* Listen until the next send. */
    double left = next - mcp_clock_monotonic_now(NULL);
    mlcm_io_pump(lcm, left > 0 ? left : 0);
    if (mcp_clock_monotonic_now(NULL) < next) continue;
    next += 1.0 / rate;

    int k = (int)mcp_rng_below(&r, NCH);
    int m = (int)mcp_rng_below(&r, M__COUNT);
    capture *c = &fz.cap[k];
    int n = c->latest_len;
    if (m != M_RANDOM && n < 16) m = M_RANDOM;
    if (m == M_REPLAY && !c->old_len) m = M_RANDOM;
    if (m == M_CORPUS && !cps[k].n) m = M_RANDOM;
    switch (m) {
      case M_RANDOM:
        n = 1 + (int)mcp_rng_below(&r, 9000);
        for (int i = 0; i < n; i++) out[i] = (uint8_t)mcp_rng_next(&r);
        break;
      case M_TRUNCATE:
        memcpy(out, c->latest, (size_t)n);
        n = (int)mcp_rng_below(&r, (uint32_t)n);
        if (n == 0) n = 1;
        break;
      case M_EXTEND: {
        memcpy(out, c->latest, (size_t)n);
        int extra = 1 + (int)mcp_rng_below(&r, 32);
        for (int i = 0; i < extra; i++) out[n + i] = (uint8_t)mcp_rng_next(&r);
        n += extra;
        break;
      }
      case M_FLIP: {
        memcpy(out, c->latest, (size_t)n);
        int flips = 1 + (int)mcp_rng_below(&r, 8);
        for (int i = 0; i < flips; i++)
          out[8 + mcp_rng_below(&r, (uint32_t)(n - 8))] ^= (uint8_t)(1 + mcp_rng_below(&r, 255));
        break;
      }
      case M_NONFINITE: {
        memcpy(out, c->latest, (size_t)n);
        /* LCM doubles are big-endian: NaN 7ff8..., +inf 7ff0..., -inf fff0... */
        static const uint8_t pat[3][8] = {{0x7f, 0xf8, 0, 0, 0, 0, 0, 0},
                                          {0x7f, 0xf0, 0, 0, 0, 0, 0, 0},
                                          {0xff, 0xf0, 0, 0, 0, 0, 0, 0}};
        int at = 8 + (int)mcp_rng_below(&r, (uint32_t)(n - 16));
        memcpy(out + at, pat[mcp_rng_below(&r, 3)], 8);
        break;
      }
      case M_FINGERPRINT:
        memcpy(out, c->latest, (size_t)n);
        out[mcp_rng_below(&r, 8)] ^= 0x5a;
        break;
      case M_CROSS: {
        const capture *o = &fz.cap[(k + 1 + mcp_rng_below(&r, NCH - 1)) % NCH];
        n = o->latest_len ? o->latest_len : 1;
        memcpy(out, o->latest, (size_t)n);
        break;
      }
      case M_REPLAY:
        n = c->old_len;
        memcpy(out, c->old, (size_t)n);
        break;
      case M_CORPUS: {
        int j = (int)mcp_rng_below(&r, (uint32_t)cps[k].n);
        n = cps[k].len[j];
        memcpy(out, cps[k].data[j], (size_t)n);
        break;
      }
    }
    fz.sent[fz.sent_next++ % RING] = hash(out, n);
    lcm_publish(lcm, channels[k], out, n);
    counts[k][m]++;
  }
  long total = 0;
  for (int k = 0; k < NCH; k++) {
    printf("lcm-fuzz: %-15s", channels[k]);
    for (int m = 0; m < M__COUNT; m++) {
      printf(" %s %ld", mut_names[m], counts[k][m]);
      total += counts[k][m];
    }
    putchar('\n');
  }
  printf("lcm-fuzz: %ld messages sent, %ld genuine messages heard\n", total, fz.heard);
  lcm_destroy(lcm);
  for (int k = 0; k < NCH; k++)
    for (int j = 0; j < cps[k].n; j++) free(cps[k].data[j]);
  return 0;
}
