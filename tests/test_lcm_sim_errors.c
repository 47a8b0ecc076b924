/* The world node's errors over memq:// (mcplan-sim --robot with
 * --state-error-pos/-vel, --model-error, --terrain-error[-fresh]), with a
 * scripted planner that answers every state with the domain's default
 * action and records what it was told: with every error zero the node
 * publishes exactly what it does without them; a state error moves only
 * the floating base of what is published (by about the configured sigma,
 * the joint encoders and the controller's memory exact) and never the
 * world itself; a model error changes the world's walk and not what
 * names it; a re-measured map is a new terrain message before every
 * state, named by that state, off by about sigma (Cassie's floor exact);
 * the same seed gives the same messages, another seed others; every
 * published estimate passes a planner's checks; nothing is allocated
 * while the node runs; bad settings are refused with the flag named.
 * Both domains. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "lcm/msg.h"
#include "lcm/robot.h"
#include "lcm/snode.h"
#include "lcm/terrain.h"
#include "mcplan/cassie.h"
#include "mcplan/runtime.h"
#include "mcplan/runtime_cassie.h"
#include "mcplan/terrain_file.h"
#include "support/alloc.h"
#include "support/lcm.h"

#define FAKE_ID 11
#define MAX_C 16 /* cycles recorded */

/* What the fake planner heard. */
typedef struct heard {
  int states, terrains, bad_states;
  int nq[MAX_C], nv[MAX_C], nmem[MAX_C];
  double q[MAX_C][64], v[MAX_C][64], mem[MAX_C][32];
  double named[MAX_C][4]; /* x, z, pitch, vx */
  int64_t state_terrain[MAX_C];
  int64_t terrain_ids[4 * MAX_C]; /* every terrain message's id, in order */
  int64_t last_terrain;
  mtf_terrain first_map, maps[MAX_C]; /* the first map; the map each state names */
  char *trace;
  size_t trace_len;
} heard;

typedef struct fake {
  lcm_t *lcm;
  const mcp_domain *dom;
  mcp_world *check_world; /* a planner's nominal world, for its checks */
  void *scratch;
  heard *h;
  mtf_terrain last_map;
  uint8_t buf[65536];
  mcplan_robot_state_t st;
  mcplan_terrain_t tm;
  mcplan_action_cmd_t a;
  mcplan_planner_status_t s;
} fake;

static void on_terrain(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  fake *f = user;
  assert_int_equal(mlcm_terrain_accept(rb->data, (int)rb->data_size, f->dom, &f->tm),
                   MLCM_ACCEPT);
  heard *h = f->h;
  if (h->terrains < 4 * MAX_C) h->terrain_ids[h->terrains] = f->tm.terrain_id;
  assert_int_equal(mlcm_terrain_get(&f->tm, &f->last_map), MLCM_ACCEPT);
  if (!h->terrains) h->first_map = f->last_map;
  h->terrains++;
  h->last_terrain = f->tm.terrain_id;
}

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  fake *f = user;
  heard *h = f->h;
  assert_int_equal(mlcm_state_parse(rb->data, (int)rb->data_size, &f->st), MLCM_ACCEPT);
  int c = f->st.cycle;
  assert_true(c >= 0);
  /* A robot's state only, named by the last map announced, and one a
   * planner takes (its own import agrees with the named fields). */
  assert_int_equal(f->st.state_size, 0);
  assert_true(f->st.terrain_id == h->last_terrain);
  if (mlcm_state_check_world(&f->st, f->check_world, f->st.terrain_id, 1, f->scratch) !=
      MLCM_ACCEPT)
    h->bad_states++;
  if (c < MAX_C) {
    h->nq[c] = f->st.nq;
    h->nv[c] = f->st.nv;
    h->nmem[c] = f->st.n_mem;
    memcpy(h->q[c], f->st.q, sizeof h->q[c]);
    memcpy(h->v[c], f->st.v, sizeof h->v[c]);
    memcpy(h->mem[c], f->st.mem, sizeof h->mem[c]);
    double named[4] = {f->st.x, f->st.z, f->st.pitch, f->st.vx};
    memcpy(h->named[c], named, sizeof named);
    h->state_terrain[c] = f->st.terrain_id;
    h->maps[c] = f->last_map;
  }
  h->states++;
  int act = f->dom->default_action;
  mlcm_action_fill(&f->a, f->dom, f->st.run_id, FAKE_ID, c + 1, act);
  int n = mcplan_action_cmd_t_encode(f->buf, 0, sizeof f->buf, &f->a);
  lcm_publish(f->lcm, MLCM_CH_ACTION, f->buf, n);
  mcp_planner_cfg pc;
  mcp_planner_cfg_default(&pc, MCP_PLANNER_BLIND);
  mcp_cycle_stats cs;
  memset(&cs, 0, sizeof cs);
  mlcm_pcounts pcnt;
  memset(&pcnt, 0, sizeof pcnt);
  mlcm_status_fill(&f->s, f->dom, &pc, 1, f->st.run_id, FAKE_ID, c, act, &cs, 0.001, 1, &pcnt);
  n = mcplan_planner_status_t_encode(f->buf, 0, sizeof f->buf, &f->s);
  lcm_publish(f->lcm, MLCM_CH_STATUS, f->buf, n);
}

/* The errors of a run. */
typedef struct errs {
  double terrain, pos, vel, model;
  int fresh;
  uint64_t seed;
} errs;

/* One lockstep run of a --robot world of `domain` on `terrain` for
 * `duration` s with errors `e`, answered by the fake; what it heard into
 * *h (its trace too), the node's result into *res. Asserts that the run
 * allocated nothing. */
static void run(const char *domain, const char *terrain, double duration, const errs *e,
                heard *h, mlcm_sresult *res) {
  memset(h, 0, sizeof *h);
  fake *f = calloc(1, sizeof *f);
  assert_non_null(f);
  f->h = h;
  f->lcm = lcm_create("memq://");
  assert_non_null(f->lcm);
  mlcm_snode_cfg cfg = tlcm_snode_cfg(terrain, duration);
  cfg.robot = 1;
  cfg.opts.world.domain = domain;
  cfg.opts.world.terrain_seed = 3;
  cfg.opts.seed = e->seed;
  cfg.opts.view.err.terrain = e->terrain;
  cfg.opts.view.err.terrain_fresh = e->fresh;
  cfg.opts.view.err.state_pos = e->pos;
  cfg.opts.view.err.state_vel = e->vel;
  cfg.opts.view.err.model = e->model;
  FILE *trace = open_memstream(&h->trace, &h->trace_len);
  cfg.trace = trace;
  char why[512];
  mlcm_snode *node = mlcm_snode_create(&cfg, f->lcm, why, sizeof why);
  if (!node) fail_msg("%s", why);
  f->dom = mcp_world_domain(mlcm_snode_world(node));
  mcp_world_cfg wc = cfg.opts.world;
  f->check_world = mcp_world_create_on(&wc, NULL, why, sizeof why);
  if (!f->check_world) fail_msg("%s", why);
  f->scratch = aligned_alloc(64, (f->dom->state_size + 63) / 64 * 64);
  lcm_subscribe(f->lcm, MLCM_CH_STATE, on_state, f);
  lcm_subscribe(f->lcm, MLCM_CH_TERRAIN, on_terrain, f);
  volatile sig_atomic_t stop = 0;
  test_alloc_counts t0 = test_alloc_get();
  assert_int_equal(mlcm_snode_run(node, &stop, res), MCP_OK);
  /* Only the trace stream (libc, not counted) may allocate in the run. */
  assert_int_equal(test_alloc_since(t0), 0);
  fclose(trace);
  mlcm_snode_free(node);
  mcp_world_free(f->check_world);
  free(f->scratch);
  lcm_destroy(f->lcm);
  free(f);
  assert_int_equal(h->bad_states, 0);
  assert_int_equal(res->misses, 0);
}

static heard *heard_new(void) {
  heard *h = calloc(1, sizeof *h);
  assert_non_null(h);
  return h;
}

static void heard_free(heard *h) {
  free(h->trace);
  free(h);
}

/* The published portable states of two runs, equal? */
static int same_states(const heard *a, const heard *b) {
  if (a->states != b->states) return 0;
  int n = a->states < MAX_C ? a->states : MAX_C;
  for (int c = 0; c < n; c++)
    if (memcmp(a->q[c], b->q[c], sizeof a->q[c]) || memcmp(a->v[c], b->v[c], sizeof a->v[c]) ||
        memcmp(a->mem[c], b->mem[c], sizeof a->mem[c]) ||
        memcmp(a->named[c], b->named[c], sizeof a->named[c]))
      return 0;
  return 1;
}

static int same_trace(const heard *a, const heard *b) {
  return a->trace_len == b->trace_len && !memcmp(a->trace, b->trace, a->trace_len);
}

/* A domain the tests run on (each test runs on both: main): its name,
 * the terrain it walks and how many base coordinates it publishes. */
typedef struct where {
  const char *domain, *terrain;
  int nbase;
} where;
static where biped2d = {"biped2d", "gaps", 6}, cassie = {"cassie", "course", 12};

/* Every error zero, and a re-measured map with no error: the messages of
 * a run without any (the code path of before). */
static void test_zero_error_is_no_error(void **s) {
  const char *domain = ((where *)*s)->domain, *terrain = ((where *)*s)->terrain;
  heard *a = heard_new(), *b = heard_new();
  mlcm_sresult ra, rb;
  errs none = {0, 0, 0, 0, 0, 5}, zero = {0, 0, 0, 0, 1, 5};
  run(domain, terrain, 1.5, &none, a, &ra);
  run(domain, terrain, 1.5, &zero, b, &rb);
  assert_int_equal(a->states, 5);
  assert_true(same_states(a, b));
  assert_true(same_trace(a, b));
  assert_true(a->last_terrain == b->last_terrain);
  assert_int_equal(memcmp(&a->first_map, &b->first_map, sizeof a->first_map), 0);
  assert_int_equal(ra.terrain_maps, 1);
  assert_int_equal(rb.terrain_maps, 1);
  assert_int_equal(ra.estimates + rb.estimates + rb.estimates_refused, 0);
  heard_free(a);
  heard_free(b);
}

/* A state error: the world walks as without it; what is published has
 * its base off by about the sigmas, the rest exact; same seed same
 * draws, another seed others. */
static void test_state_error(void **s) {
  const char *domain = ((where *)*s)->domain;
  const int nbase = ((where *)*s)->nbase;
  const double pos = 0.01, vel = 0.05;
  heard *a = heard_new(), *b = heard_new(), *c2 = heard_new(), *d = heard_new();
  mlcm_sresult ra, rb, rc, rd;
  errs none = {0, 0, 0, 0, 0, 5}, se = {0, pos, vel, 0, 0, 5}, other = {0, pos, vel, 0, 0, 6};
  const double dur = 3.0;
  run(domain, "flat", dur, &none, a, &ra);
  run(domain, "flat", dur, &se, b, &rb);
  run(domain, "flat", dur, &se, c2, &rc);
  run(domain, "flat", dur, &other, d, &rd);
  int n = a->states;
  assert_int_equal(n, 10);
  assert_int_equal(rb.estimates, 10);
  assert_int_equal(rb.estimates_refused, 0);
  /* The truth is undisturbed by the estimates (Cassie's import into the
   * world's own context included), */
  assert_true(same_trace(a, b));
  /* the same seed draws the same errors, another seed others. */
  assert_true(same_states(b, c2));
  assert_false(same_states(b, d));
  double sum2[2] = {0, 0};
  int cnt[2] = {0, 0};
  for (int c = 0; c < n; c++) {
    double ea[12], eb[12];
    if (nbase == 6) { /* biped2d: q[0..2], v[0..2] */
      for (int k = 0; k < 3; k++) {
        ea[k] = a->q[c][k], eb[k] = b->q[c][k];
        ea[3 + k] = a->v[c][k], eb[3 + k] = b->v[c][k];
      }
      /* the motor side (encoders) and the memory exact */
      for (int k = 7; k < 11; k++) {
        assert_true(a->q[c][k] == b->q[c][k]);
        assert_true(a->v[c][k] == b->v[c][k]);
      }
    } else { /* Cassie: pelvis x y z, roll pitch yaw, six rates */
      for (int k = 0; k < 3; k++) ea[k] = a->q[c][k], eb[k] = b->q[c][k];
      cas_quat_rpy(a->q[c] + 3, ea + 3);
      cas_quat_rpy(b->q[c] + 3, eb + 3);
      for (int k = 0; k < 6; k++) ea[6 + k] = a->v[c][k], eb[6 + k] = b->v[c][k];
      for (int k = 7; k < a->nq[c]; k++) assert_true(a->q[c][k] == b->q[c][k]);
      for (int k = 6; k < a->nv[c]; k++) assert_true(a->v[c][k] == b->v[c][k]);
    }
    /* The controller's memory exact (biped2d's grip anchors, mem 8 and 9,
     * are where the feet are: they move with them). */
    int nm = nbase == 6 ? 8 : a->nmem[c];
    for (int k = 0; k < nm; k++) assert_true(a->mem[c][k] == b->mem[c][k]);
    if (nbase == 6)
      for (int i = 0; i < 2; i++)
        assert_true(fabs((b->mem[c][8 + i] - a->mem[c][8 + i]) -
                         (b->q[c][3 + 2 * i] - a->q[c][3 + 2 * i])) < 1e-12);
    for (int k = 0; k < nbase; k++) {
      double e = eb[k] - ea[k];
      if (nbase == 12 && k == 5) e = remainder(e, 2 * 3.14159265358979323846);
      sum2[k >= nbase / 2] += e * e;
      cnt[k >= nbase / 2]++;
    }
  }
  /* RMS over 10 cycles x 3 or 6 coordinates: within a factor of the
   * sigma (a chi-square with 30 or 60 degrees of freedom is in
   * [0.5, 1.6] sigma^2 far beyond 1e-4 of the time). */
  double rms_pos = sqrt(sum2[0] / cnt[0]), rms_vel = sqrt(sum2[1] / cnt[1]);
  print_message(
      "%s: published base off by %.4f m (rad) RMS (sigma %.4f), rates %.4f m/s "
      "(sigma %.4f)\n",
      domain, rms_pos, pos, rms_vel, vel);
  assert_true(rms_pos > 0.7 * pos && rms_pos < 1.3 * pos);
  assert_true(rms_vel > 0.7 * vel && rms_vel < 1.3 * vel);
  heard *all[] = {a, b, c2, d};
  for (int k = 0; k < 4; k++) heard_free(all[k]);
}

/* A model error: another walk under the same actions, the same one for
 * the same seed; the map and the state published are the world's own. */
static void test_model_error(void **s) {
  const char *domain = ((where *)*s)->domain, *terrain = ((where *)*s)->terrain;
  heard *a = heard_new(), *b = heard_new(), *c2 = heard_new();
  mlcm_sresult ra, rb, rc;
  errs none = {0, 0, 0, 0, 0, 5}, me = {0, 0, 0, 0.1, 0, 5};
  run(domain, terrain, 1.5, &none, a, &ra);
  run(domain, terrain, 1.5, &me, b, &rb);
  run(domain, terrain, 1.5, &me, c2, &rc);
  assert_false(same_trace(a, b));
  assert_false(same_states(a, b));
  assert_true(same_trace(b, c2));
  assert_true(same_states(b, c2));
  /* The start is the same state, the map the true one. */
  assert_int_equal(memcmp(a->q[0], b->q[0], sizeof a->q[0]), 0);
  assert_true(a->last_terrain == b->last_terrain);
  assert_int_equal(rb.estimates, 0);
  assert_int_equal(rb.terrain_maps, 1);
  heard *all[] = {a, b, c2};
  for (int k = 0; k < 3; k++) heard_free(all[k]);
}

/* The map: measured once (one map, off by about sigma), or re-measured (a
 * new map before every state, named by it); the world walks the truth. */
static void test_terrain_error(void **s) {
  const char *domain = ((where *)*s)->domain, *terrain = ((where *)*s)->terrain;
  heard *a = heard_new(), *once = heard_new(), *fr = heard_new(), *fr2 = heard_new();
  mlcm_sresult ra, ro, rf, rf2;
  const double sigma = 0.02;
  errs none = {0, 0, 0, 0, 0, 5}, te = {sigma, 0, 0, 0, 0, 5}, tf = {sigma, 0, 0, 0, 1, 5};
  run(domain, terrain, 2.1, &none, a, &ra);
  run(domain, terrain, 2.1, &te, once, &ro);
  run(domain, terrain, 2.1, &tf, fr, &rf);
  run(domain, terrain, 2.1, &tf, fr2, &rf2);
  int n = a->states;
  assert_int_equal(n, 7);
  assert_true(same_trace(a, once));
  assert_true(same_trace(a, fr));
  assert_true(same_states(a, fr));
  /* Once: one map for the run; re-measured: the first and one a state. */
  assert_int_equal(ro.terrain_maps, 1);
  assert_int_equal(rf.terrain_maps, 1 + n);
  for (int c = 1; c < n; c++) {
    assert_true(once->state_terrain[c] == once->state_terrain[0]);
    assert_true(fr->state_terrain[c] != fr->state_terrain[c - 1]);
  }
  assert_true(once->state_terrain[0] != a->state_terrain[0]);
  /* The same seed, the same maps. */
  for (int c = 0; c < n; c++) assert_true(fr->state_terrain[c] == fr2->state_terrain[c]);
  /* Each map off the truth by about sigma: heights and edges (biped2d),
   * box centres (Cassie, whose floor stays exact). */
  const mtf_terrain *truth = &a->first_map;
  double s2 = 0;
  int cnt = 0;
  for (int c = 0; c < n; c++) {
    const mtf_terrain *m = &fr->maps[c];
    assert_int_equal(m->n_platforms, truth->n_platforms);
    assert_int_equal(m->n_boxes, truth->n_boxes);
    if (truth->n_boxes) {
      for (int i = 0; i < m->n_platforms; i++)
        assert_int_equal(memcmp(&m->platform[i], &truth->platform[i], sizeof m->platform[i]),
                         0);
      for (int i = 0; i < m->n_boxes; i++) {
        double dx = m->box[i].x - truth->box[i].x, dy = m->box[i].y - truth->box[i].y;
        s2 += dx * dx + dy * dy;
        cnt += 2;
      }
    } else {
      for (int i = 0; i < m->n_platforms; i++) {
        double dz = m->platform[i].z - truth->platform[i].z;
        s2 += dz * dz;
        cnt++;
      }
    }
  }
  double rms = sqrt(s2 / cnt);
  print_message("%s: %d re-measured maps, off by %.4f m RMS (sigma %.4f, %d numbers)\n", domain,
                rf.terrain_maps, rms, sigma, cnt);
  assert_true(cnt >= 50);
  assert_true(rms > 0.8 * sigma && rms < 1.2 * sigma);
  heard *all[] = {a, once, fr, fr2};
  for (int k = 0; k < 4; k++) heard_free(all[k]);
}

/* Every error together: the world walks as with the model error alone,
 * and the counts say what was done. */
static void test_all_errors_biped2d(void **s) {
  (void)s;
  heard *m = heard_new(), *all = heard_new();
  mlcm_sresult rm, ra;
  errs me = {0, 0, 0, 0.1, 0, 7}, every = {0.02, 0.01, 0.05, 0.1, 1, 7};
  run("biped2d", "gaps", 3.0, &me, m, &rm);
  run("biped2d", "gaps", 3.0, &every, all, &ra);
  assert_true(same_trace(m, all));
  assert_int_equal(ra.estimates, all->states);
  assert_int_equal(ra.terrain_maps, 1 + all->states);
  heard_free(m);
  heard_free(all);
}

/* Refusals name the flag. */
static void refused(const mlcm_snode_cfg *cfg, const char *flag) {
  char why[512] = "";
  lcm_t *lcm = lcm_create("memq://");
  assert_non_null(lcm);
  assert_int_equal(mlcm_snode_cfg_check(cfg, why, sizeof why), MCP_ERR_ARG);
  assert_non_null(strstr(why, flag));
  why[0] = 0;
  assert_null(mlcm_snode_create(cfg, lcm, why, sizeof why));
  assert_non_null(strstr(why, flag));
  lcm_destroy(lcm);
}

static void test_refusals_name_the_flag(void **s) {
  (void)s;
  static const struct {
    int robot;
    mcp_error_cfg err;
    double terrain_error; /* the library's own field */
    const char *flag;
  } cases[] = {
      {0, {.state_pos = 0.01}, 0, "--state-error-pos needs --robot"},
      {0, {.state_vel = 0.05}, 0, "--state-error-vel needs --robot"},
      {0, {.terrain = 0.02}, 0, "--terrain-error needs --robot"},
      {1, {.state_vel = NAN}, 0, "--state-error-vel: out of range"},
      {1, {.model = 0.95}, 0, "--model-error: out of range"},
      {1, {.state_pos = -0.01}, 0, "--state-error-pos: out of range"},
      {1, {.terrain = 0}, 2, "--terrain-error: out of range"},
  };
  mlcm_snode_cfg cfg;
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    mlcm_snode_cfg_default(&cfg);
    cfg.robot = cases[k].robot;
    cfg.opts.view.err = cases[k].err;
    cfg.terrain_error = cases[k].terrain_error;
    refused(&cfg, cases[k].flag);
  }
  /* A model error needs no --robot (the world, not what it publishes). */
  mlcm_snode_cfg_default(&cfg);
  cfg.opts.view.err.model = 0.1;
  char why[256];
  assert_int_equal(mlcm_snode_cfg_check(&cfg, why, sizeof why), MCP_OK);
}

/* A test on both domains. */
#define ON_BOTH(test) \
  {#test "_biped2d", test, NULL, NULL, &biped2d}, { #test "_cassie", test, NULL, NULL, &cassie }

int main(void) {
  mcp_world_use(mcp_world_kinds_cassie());
  const struct CMUnitTest tests[] = {
      ON_BOTH(test_zero_error_is_no_error),
      ON_BOTH(test_state_error),
      ON_BOTH(test_model_error),
      ON_BOTH(test_terrain_error),
      cmocka_unit_test(test_all_errors_biped2d),
      cmocka_unit_test(test_refusals_name_the_flag),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
