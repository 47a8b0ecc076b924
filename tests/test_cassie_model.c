/* Cassie's model and course: loading, options chosen for speed, the seeded
 * barrier layout. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include <mujoco/mujoco.h>

#include "mcplan/cassie.h"

#define MODEL "models/cassie.xml"

static void test_loads_flat(void **st) {
  (void)st;
  static cas_world w;
  char why[256] = "";
  assert_int_equal(cas_world_init(&w, MODEL, CAS_TERRAIN_FLAT, 1, why, sizeof why), MCP_OK);
  assert_int_equal(w.m->nq, 35);
  assert_int_equal(w.m->nv, 32);
  assert_int_equal(w.m->nu, 10);
  assert_int_equal(w.m->neq, 4); /* achilles and plantar closed chains */
  assert_int_equal(w.n_barriers, 0);
  assert_true(fabs(mj_getTotalmass(w.m) - 33.3) < 0.1);
  /* joint damping moved out of MuJoCo (no second factorization a step)
   * into cas_advance, with the model's values */
  int knee = w.m->jnt_dofadr[mj_name2id(w.m, mjOBJ_JOINT, "left-knee")];
  int shin = w.m->jnt_dofadr[mj_name2id(w.m, mjOBJ_JOINT, "right-shin")];
  assert_true(fabs(w.damping[knee] - 1.0) < 1e-12);
  assert_true(fabs(w.damping[shin] - 0.1) < 1e-12);
  for (int i = 0; i < w.m->nv; i++) assert_true(w.m->dof_damping[i] == 0);
  mcp_domain dom;
  cas_domain(&w, &dom);
  assert_string_equal(dom.name, "cassie");
  assert_int_equal(dom.n_actions, 7);
  assert_true(dom.n_actions <= MCP_MAX_ACTIONS);
  assert_true(fabs(dom.cycle - 0.3) < 1e-12);
  assert_int_equal(dom.state_size, cas_state_size());
  assert_string_equal(dom.action_names[dom.default_action], "walk");
  for (int a = 0; a < dom.n_actions; a++) {
    double p[8];
    assert_int_equal(dom.action_params(dom.ctx, a, p, 8), CAS_N_PARAMS);
    assert_true(p[CAS_P_PERIOD] > 0.2 && p[CAS_P_PERIOD] < 0.5);
  }
  double p[8];
  assert_int_equal(dom.action_params(dom.ctx, 7, p, 8), 0);
  cas_world_free(&w);
}

/* The speed options (see the comment in models/cassie.xml): 4 ms steps,
 * only the soles touch the floor, the robot never collides with itself,
 * and the barriers touch only the robot. */
static void test_speed_options(void **st) {
  (void)st;
  static cas_world w;
  char why[256] = "";
  assert_int_equal(cas_world_init(&w, MODEL, CAS_TERRAIN_COURSE, 3, why, sizeof why), MCP_OK);
  const mjModel *m = w.m;
  assert_true(fabs(m->opt.timestep - 0.004) < 1e-12);
  int floor = w.floor_geom;
  int robot = 0;
  for (int g = 0; g < m->ngeom; g++) {
    if (g == floor) continue;
    int with_floor = (m->geom_contype[g] & m->geom_conaffinity[floor]) ||
                     (m->geom_contype[floor] & m->geom_conaffinity[g]);
    int sole = g == w.foot_geom[0] || g == w.foot_geom[1];
    assert_int_equal(with_floor, sole);
    /* robot geoms: those on moving bodies (the boxes' body is static) */
    if (m->body_weldid[m->geom_bodyid[g]] != 0) {
      robot++;
      for (int h = 0; h < m->ngeom; h++)
        if (m->body_weldid[m->geom_bodyid[h]] != 0)
          assert_false((m->geom_contype[g] & m->geom_conaffinity[h]) ||
                       (m->geom_contype[h] & m->geom_conaffinity[g]));
    }
  }
  assert_true(robot > 10);
  /* a placed barrier collides with pelvis geoms */
  int pelvis_geom = m->body_geomadr[w.pelvis_body];
  int b = w.barrier_geom0;
  assert_true(m->geom_contype[pelvis_geom] & m->geom_conaffinity[b]);
  cas_world_free(&w);
}

static void test_bad_inputs(void **st) {
  (void)st;
  static cas_world w;
  char why[256] = "";
  assert_int_equal(cas_world_init(&w, "models/no-such.xml", CAS_TERRAIN_FLAT, 1, why, sizeof why),
                   MCP_ERR_CONFIG);
  assert_true(strlen(why) > 0);
  why[0] = 0;
  assert_int_equal(cas_world_init(&w, MODEL, 7, 1, why, sizeof why), MCP_ERR_CONFIG);
  assert_true(strlen(why) > 0);
  assert_int_equal(cas_world_init(&w, NULL, CAS_TERRAIN_FLAT, 1, why, sizeof why), MCP_ERR_ARG);
  assert_int_equal(cas_terrain_parse("flat"), CAS_TERRAIN_FLAT);
  assert_int_equal(cas_terrain_parse("course"), CAS_TERRAIN_COURSE);
  assert_int_equal(cas_terrain_parse("gaps"), -1);
  assert_int_equal(cas_terrain_parse(NULL), -1);
}

static void test_course_from_seed(void **st) {
  (void)st;
  static cas_world a, b, c;
  char why[256];
  assert_int_equal(cas_world_init(&a, MODEL, CAS_TERRAIN_COURSE, 11, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&b, MODEL, CAS_TERRAIN_COURSE, 11, why, sizeof why), MCP_OK);
  assert_int_equal(cas_world_init(&c, MODEL, CAS_TERRAIN_COURSE, 12, why, sizeof why), MCP_OK);
  assert_int_equal(a.n_barriers, CAS_COURSE_WALLS);
  assert_memory_equal(a.barrier, b.barrier, sizeof a.barrier);
  assert_true(memcmp(a.barrier, c.barrier, sizeof a.barrier) != 0);
  for (int i = 0; i < a.n_barriers; i++) {
    const cas_barrier *r = &a.barrier[i];
    /* regular spacing with seeded jitter */
    assert_true(fabs(r->x - (3.0 + 4.0 * i)) <= 0.3 + 1e-9);
    /* each wall blocks the centre line; consecutive walls open opposite sides */
    assert_true(r->y - r->hy < 0 && r->y + r->hy > 0);
    if (i > 0) assert_true((r->y > 0) != (a.barrier[i - 1].y > 0));
    /* and the model's pool geom is where the layout says */
    int g = a.barrier_geom0 + i;
    assert_true(fabs(a.m->geom_pos[3 * g] - r->x) < 1e-12);
    assert_true(fabs(a.m->geom_pos[3 * g + 1] - r->y) < 1e-12);
    assert_true(fabs(a.m->geom_size[3 * g + 1] - r->hy) < 1e-12);
  }
  cas_world_free(&a);
  cas_world_free(&b);
  cas_world_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_loads_flat),
      cmocka_unit_test(test_speed_options),
      cmocka_unit_test(test_bad_inputs),
      cmocka_unit_test(test_course_from_seed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
