/* The robot's parts of the messages: the portable state and the terrain
 * lists survive encoding exactly, and every malformed field is rejected
 * with its reason. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "lcm/robot.h"
#include "lcm/terrain.h"
#include "mcplan/biped2d.h"
#include "support/alloc.h"

static uint8_t buf[1 << 16];
static mcplan_robot_state_t sm, sm2;
static mcplan_terrain_t tm, tm2;
static mtf_terrain ta, tb;

static void portable_sample(mcp_portable *p) {
  memset(p, 0, sizeof *p);
  p->layout = MCP_PORTABLE_LAYOUT;
  p->t = 1.25;
  p->nq = 35;
  p->nv = 32;
  p->nmem = 23;
  for (int i = 0; i < 35; i++) p->q[i] = 0.1 * i - 1.0 / 3;
  for (int i = 0; i < 32; i++) p->v[i] = -0.01 * i;
  for (int i = 0; i < 23; i++) p->mem[i] = 1e-3 * i;
  p->push[0] = 30;
  p->push_left = 0.05;
}

/* The sample, put into an otherwise empty state message `sm`. */
static void put_sample(mcp_portable *p) {
  portable_sample(p);
  memset(&sm, 0, sizeof sm);
  sm.t = p->t;
  mlcm_portable_put(&sm, p);
}

static void test_portable_round_trip(void **st) {
  (void)st;
  mcp_portable p, back;
  put_sample(&p);
  int n = mcplan_robot_state_t_encode(buf, 0, sizeof buf, &sm);
  assert_true(n > 0);
  assert_int_equal(mlcm_state_parse(buf, n, &sm2), MLCM_ACCEPT);
  assert_int_equal(mlcm_portable_get(&sm2, &back), MLCM_ACCEPT);
  assert_memory_equal(&p, &back, sizeof p);
}

static void test_portable_rejects(void **st) {
  (void)st;
  mcp_portable p, out;
  put_sample(&p);
  struct {
    const char *what;
    int reason;
  } want[] = {
      {"layout 2", MLCM_REJ_DOMAIN},
      {"layout 0", MLCM_REJ_DOMAIN},
      {"nq 65", MLCM_REJ_VALUE},
      {"nq -1", MLCM_REJ_VALUE},
      {"nv 65", MLCM_REJ_VALUE},
      {"n_mem 33", MLCM_REJ_VALUE},
      {"q NaN", MLCM_REJ_VALUE},
      {"v inf", MLCM_REJ_VALUE},
      {"mem NaN", MLCM_REJ_VALUE},
      {"push NaN", MLCM_REJ_VALUE},
      {"push_left -1", MLCM_REJ_VALUE},
      {"push_left inf", MLCM_REJ_VALUE},
      {"t NaN", MLCM_REJ_VALUE},
      {"t negative", MLCM_REJ_VALUE},
      {"fallen 2", MLCM_REJ_VALUE},
  };
  for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
    mcplan_robot_state_t m = sm;
    switch (i) {
      case 0: m.layout = 2; break;
      case 1: m.layout = 0; break;
      case 2: m.nq = 65; break;
      case 3: m.nq = -1; break;
      case 4: m.nv = 65; break;
      case 5: m.n_mem = 33; break;
      case 6: m.q[34] = NAN; break;
      case 7: m.v[0] = INFINITY; break;
      case 8: m.mem[22] = NAN; break;
      case 9: m.push[1] = NAN; break;
      case 10: m.push_left = -1; break;
      case 11: m.push_left = INFINITY; break;
      case 12: m.t = NAN; break;
      case 13: m.t = -0.5; break;
      case 14: m.fallen = 2; break;
    }
    int r = mlcm_portable_get(&m, &out);
    if (r != want[i].reason)
      fail_msg("%s: got %s, want %s", want[i].what, mlcm_rej_name(r),
               mlcm_rej_name(want[i].reason));
  }
  /* NaN beyond the counts is not looked at */
  mcplan_robot_state_t m = sm;
  m.q[40] = NAN;
  assert_int_equal(mlcm_portable_get(&m, &out), MLCM_ACCEPT);
}

/* Contact flags (message version 3): they survive encoding; a count
 * other than 0 (none) or the feet, or a flag other than 0 / 1, is a
 * value rejected by both checks. */
static void test_contacts(void **st) {
  (void)st;
  mcp_portable p;
  put_sample(&p);
  int felt[MLCM_FEET] = {1, 1}, on[MLCM_FEET] = {0, 1};
  assert_int_equal(sm.n_contacts, 0);
  assert_int_equal(mlcm_state_contacts_get(&sm, felt), 0);
  assert_true(felt[0] == 0 && felt[1] == 0);
  mlcm_state_contacts_put(&sm, on, MLCM_FEET);
  int n = mcplan_robot_state_t_encode(buf, 0, sizeof buf, &sm);
  assert_int_equal(mlcm_state_parse(buf, n, &sm2), MLCM_ACCEPT);
  assert_int_equal(mlcm_state_contacts_get(&sm2, felt), MLCM_FEET);
  assert_true(felt[0] == 0 && felt[1] == 1);
  assert_int_equal(sm2.contact[2], 0); /* the tail zeroed */
  struct {
    const char *what;
    int n_contacts, contact0;
  } bad[] = {
      {"n_contacts 1", 1, 0},
      {"n_contacts 3", 3, 0},
      {"n_contacts 4", 4, 0},
      {"n_contacts 5", 5, 0},
      {"n_contacts -1", -1, 0},
      {"contact 2", 2, 2},
      {"contact -1", 2, -1},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    mcplan_robot_state_t m = sm;
    m.n_contacts = (int8_t)bad[i].n_contacts;
    m.contact[0] = (int8_t)bad[i].contact0;
    int r = mlcm_state_contacts_get(&m, felt);
    if (r != MLCM_REJ_VALUE) fail_msg("%s: got %d, want value", bad[i].what, r);
  }
}

/* A state of message version 2 (an older sender: no contact flags, its
 * own fingerprint) is accepted as a version 3 one without contact
 * sensing, every other field as sent; cut or lengthened it is not. */
static void test_state_v2(void **st) {
  (void)st;
  mcp_portable p, back;
  put_sample(&p);
  sm.run_id = 9;
  sm.cycle = 4;
  sm.executing = 3;
  sm.x = 1.5;
  mlcm_name_put(sm.domain, "cassie");
  sm.state_size = 3;
  sm.state[2] = 0x5a;
  static mcplan_robot_state_v2_t old;
  mlcm_state_to_v2(&old, &sm);
  int n = mcplan_robot_state_v2_t_encode(buf, 0, sizeof buf, &old);
  assert_true(n > 0);
  /* another fingerprint than version 3's */
  assert_int_not_equal(mcplan_robot_state_t_decode(buf, 0, n, &sm2), n);
  assert_int_equal(mlcm_state_parse(buf, n, &sm2), MLCM_ACCEPT);
  assert_int_equal(sm2.n_contacts, 0);
  int felt[MLCM_FEET];
  assert_int_equal(mlcm_state_contacts_get(&sm2, felt), 0);
  assert_memory_equal(&sm, &sm2, sizeof sm);
  assert_int_equal(mlcm_portable_get(&sm2, &back), MLCM_ACCEPT);
  assert_memory_equal(&p, &back, sizeof p);
  assert_int_equal(mlcm_state_parse(buf, n - 1, &sm2), MLCM_REJ_DECODE);
  assert_int_equal(mlcm_state_parse(buf, n + 1, &sm2), MLCM_REJ_DECODE);
  buf[0] ^= 1; /* neither fingerprint */
  assert_int_equal(mlcm_state_parse(buf, n, &sm2), MLCM_REJ_DECODE);
}

static void terrain_sample(mtf_terrain *t) {
  memset(t, 0, sizeof *t);
  t->n_platforms = 3;
  t->platform[0] = (mtf_platform){-2, 2, 0};
  t->platform[1] = (mtf_platform){2, 2.5, 0.05};
  t->platform[2] = (mtf_platform){2.65, 40, -0.02};
  t->n_boxes = MCPLAN_TERRAIN_T_MAX_BOXES;
  for (int i = 0; i < t->n_boxes; i++)
    t->box[i] = (mtf_box){0.5 * i, i % 2 ? 0.6 : -0.6, 0.01 * i, 0.1, 0.7, 0.5};
}

static void test_terrain_round_trip(void **st) {
  (void)st;
  terrain_sample(&ta);
  memset(&tm, 0, sizeof tm);
  tm.run_id = 5;
  tm.cycle = 0.3;
  mlcm_name_put(tm.domain, "cassie");
  mlcm_terrain_put(&tm, &ta);
  tm.terrain_id = mlcm_terrain_id(&tm);
  assert_int_equal(mlcm_terrain_check(&tm), MLCM_ACCEPT);
  int n = mcplan_terrain_t_encode(buf, 0, sizeof buf, &tm);
  assert_true(n > 0 && n <= mlcm_msg_max_encoded());
  assert_int_equal(mlcm_terrain_parse(buf, n, &tm2), MLCM_ACCEPT);
  assert_int_equal(mlcm_terrain_check(&tm2), MLCM_ACCEPT);
  assert_int_equal(mlcm_terrain_get(&tm2, &tb), MLCM_ACCEPT);
  assert_int_equal(tb.n_platforms, 3);
  assert_int_equal(tb.n_boxes, 128);
  assert_memory_equal(ta.platform, tb.platform, 3 * sizeof ta.platform[0]);
  assert_memory_equal(ta.box, tb.box, 128 * sizeof ta.box[0]);
  /* the fingerprint covers the boxes */
  int64_t id = tm.terrain_id;
  tm.box_y[100] += 0.01;
  assert_true(mlcm_terrain_id(&tm) != id);
  assert_int_equal(mlcm_terrain_check(&tm), MLCM_REJ_VALUE); /* id stale */
  tm.box_y[100] -= 0.01;
  tm.n_boxes = 127;
  assert_true(mlcm_terrain_id(&tm) != id);
}

static void test_terrain_rejects(void **st) {
  (void)st;
  terrain_sample(&ta);
  /* What case i of the switch breaks. */
  static const char *const what[] = {
      "too many boxes", "negative box count", "negative half extent", "zero half extent",
      "NaN yaw", "infinite box x", "box beyond 10 km", "overlapping platforms",
      "unordered platforms", "empty platform", "NaN height", "too many platforms",
      "platform beyond 10 km", "no cycle"};
  for (int i = 0; i < (int)(sizeof what / sizeof what[0]); i++) {
    memset(&tm, 0, sizeof tm);
    tm.run_id = 5;
    tm.cycle = 0.3;
    mlcm_name_put(tm.domain, "cassie");
    mlcm_terrain_put(&tm, &ta);
    switch (i) {
      case 0: tm.n_boxes = 129; break;
      case 1: tm.n_boxes = -1; break;
      case 2: tm.box_hx[3] = -0.1; break;
      case 3: tm.box_hz[0] = 0; break;
      case 4: tm.box_yaw[7] = NAN; break;
      case 5: tm.box_x[127] = INFINITY; break;
      case 6: tm.box_y[1] = 2e4; break;
      case 7: tm.x0[1] = 1.9; break;
      case 8: tm.x0[2] = 1, tm.x1[2] = 1.5; break;
      case 9: tm.x1[0] = -2; break;
      case 10: tm.z[2] = NAN; break;
      case 11: tm.n_platforms = 513; break;
      case 12: tm.x1[2] = 1e5; break;
      case 13: tm.cycle = 0; break;
    }
    tm.terrain_id = mlcm_terrain_id(&tm);
    if (mlcm_terrain_check(&tm) != MLCM_REJ_VALUE) fail_msg("accepted: %s", what[i]);
    if (i <= 12 && mlcm_terrain_get(&tm, &tb) != MLCM_REJ_VALUE)
      fail_msg("mlcm_terrain_get accepted: %s", what[i]);
  }
}

/* Mutated encodings of a state and a terrain message (under ASan/UBSan
 * with make SANITIZE=1): each is refused whole or accepted with fields
 * that pass every check, never a crash. */
static void test_fuzz(void **st) {
  (void)st;
  mcp_portable p, out;
  portable_sample(&p);
  memset(&sm, 0, sizeof sm);
  sm.t = p.t;
  sm.run_id = 3;
  mlcm_name_put(sm.domain, "cassie");
  mlcm_portable_put(&sm, &p);
  static uint8_t good[1 << 16], bufm[1 << 16];
  int n = mcplan_robot_state_t_encode(good, 0, sizeof good, &sm);
  terrain_sample(&ta);
  memset(&tm, 0, sizeof tm);
  tm.run_id = 5;
  tm.cycle = 0.3;
  mlcm_terrain_put(&tm, &ta);
  tm.terrain_id = mlcm_terrain_id(&tm);
  static uint8_t tgood[1 << 16];
  int tn = mcplan_terrain_t_encode(tgood, 0, sizeof tgood, &tm);
  assert_true(n > 0 && tn > 0);
  mcp_rng r;
  mcp_rng_seed(&r, 5);
  int acc = 0, rej = 0;
  for (int it = 0; it < 4000; it++) {
    int terrain = it % 2;
    const uint8_t *src = terrain ? tgood : good;
    int len = terrain ? tn : n;
    memcpy(bufm, src, (size_t)len);
    /* the fingerprint stays, so the fields themselves are tried */
    int edits = 1 + (int)mcp_rng_below(&r, 6);
    for (int e = 0; e < edits; e++)
      bufm[8 + mcp_rng_below(&r, (uint32_t)(len - 8))] = (uint8_t)mcp_rng_next(&r);
    int cut = mcp_rng_below(&r, 10) == 0 ? (int)mcp_rng_below(&r, (uint32_t)len) : len;
    if (terrain) {
      int rc = mlcm_terrain_parse(bufm, cut, &tm2);
      if (rc == MLCM_ACCEPT) rc = mlcm_terrain_check(&tm2);
      if (rc == MLCM_ACCEPT) {
        assert_int_equal(mlcm_terrain_get(&tm2, &tb), MLCM_ACCEPT);
        assert_int_equal(mtf_check(&tb, NULL, 0), MCP_OK);
        acc++;
      } else {
        rej++;
      }
    } else {
      int rc = mlcm_state_parse(bufm, cut, &sm2);
      if (rc == MLCM_ACCEPT) rc = mlcm_portable_get(&sm2, &out);
      if (rc == MLCM_ACCEPT) {
        assert_true(out.nq >= 0 && out.nq <= 64 && out.nmem >= 0 && out.nmem <= 32);
        for (int k = 0; k < out.nq; k++) assert_true(isfinite(out.q[k]));
        acc++;
      } else {
        rej++;
      }
    }
  }
  print_message("fuzz: %d accepted, %d rejected\n", acc, rej);
  assert_true(acc > 0 && rej > 1000);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_portable_round_trip),
      cmocka_unit_test(test_portable_rejects),
      cmocka_unit_test(test_contacts),
      cmocka_unit_test(test_state_v2),
      cmocka_unit_test(test_terrain_round_trip),
      cmocka_unit_test(test_terrain_rejects),
      cmocka_unit_test(test_fuzz),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
