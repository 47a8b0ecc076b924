/* The biped's terrain: generator, height query and contact geometry. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mcplan/biped2d.h"
#include "support/world.h"

static b2d_terrain a, b;

static void test_kind_names(void **st) {
  (void)st;
  assert_int_equal(b2d_terrain_parse_kind("flat"), B2D_TERRAIN_FLAT);
  assert_int_equal(b2d_terrain_parse_kind("steps"), B2D_TERRAIN_STEPS);
  assert_int_equal(b2d_terrain_parse_kind("gaps"), B2D_TERRAIN_GAPS);
  assert_int_equal(b2d_terrain_parse_kind("Gaps"), -1);
  assert_int_equal(b2d_terrain_parse_kind(NULL), -1);
  for (int k = 0; k < B2D_TERRAIN_KINDS; k++)
    assert_int_equal(b2d_terrain_parse_kind(b2d_terrain_kind_name(k)), k);
  assert_null(b2d_terrain_kind_name(B2D_TERRAIN_KINDS));
  assert_null(b2d_terrain_kind_name(-1));
}

static void test_bad_arguments(void **st) {
  (void)st;
  assert_int_equal(b2d_terrain_generate(NULL, 0, 1, 0), MCP_ERR_ARG);
  assert_int_equal(b2d_terrain_generate(&a, 3, 1, 0), MCP_ERR_ARG);
  assert_int_equal(b2d_terrain_generate(&a, -1, 1, 0), MCP_ERR_ARG);
  assert_int_equal(b2d_terrain_generate(&a, 0, 1, NAN), MCP_ERR_ARG);
  /* 512 platforms of at most 1.2 m cannot reach 1000 km. */
  assert_int_equal(b2d_terrain_generate(&a, B2D_TERRAIN_GAPS, 1, 1e6), MCP_ERR_SIZE);
  memset(&a, 0, sizeof a);
  a.n = 2;
  a.p[0] = (b2d_platform){0, 1, 0};
  a.p[1] = (b2d_platform){0.5, 2, 0};
  assert_int_equal(b2d_terrain_finish(&a), MCP_ERR_ARG);
  a.p[1] = (b2d_platform){1, 1, 0};
  assert_int_equal(b2d_terrain_finish(&a), MCP_ERR_ARG);
}

static void test_same_seed_same_terrain(void **st) {
  (void)st;
  for (int k = 0; k < B2D_TERRAIN_KINDS; k++) {
    assert_int_equal(b2d_terrain_generate(&a, k, 99, 0), MCP_OK);
    assert_int_equal(b2d_terrain_generate(&b, k, 99, 0), MCP_OK);
    assert_memory_equal(&a, &b, sizeof a);
  }
  b2d_terrain_generate(&b, B2D_TERRAIN_GAPS, 100, 0);
  assert_true(a.p[1].x1 != b.p[1].x1);
  /* The stream is the project's own PRNG, so these are the same on every
   * machine: gaps seed 99 begins with this gap after the start platform. */
  b2d_terrain_generate(&a, B2D_TERRAIN_GAPS, 99, 0);
  b2d_terrain_generate(&b, B2D_TERRAIN_STEPS, 99, 0);
  assert_true(a.p[1].x0 > 2.1 && a.p[1].x0 < 2.2);
  /* steps and gaps draw the same widths and heights */
  assert_true(fabs((a.p[1].x1 - a.p[1].x0) - (b.p[1].x1 - b.p[1].x0)) < 1e-12);
  assert_true(a.p[3].h == b.p[3].h);
}

/* The paper's terrain: platforms 0.3-1 m wide, adjacent heights within
 * 0.1 m, bottomless gaps 0.1-0.2 m; a flat start from -2 to 2 m; long
 * enough for 30 s. */
static void test_shapes(void **st) {
  (void)st;
  for (uint64_t seed = 1; seed <= 20; seed++) {
    for (int k = 0; k < B2D_TERRAIN_KINDS; k++) {
      assert_int_equal(b2d_terrain_generate(&a, k, seed, 0), MCP_OK);
      assert_true(a.p[0].x0 == -2.0 && a.p[0].h == 0.0 && a.p[0].x1 >= 2.0);
      assert_true(a.p[a.n - 1].x1 >= 60.0);
      if (k == B2D_TERRAIN_FLAT) {
        assert_int_equal(a.n, 1);
        continue;
      }
      for (int i = 1; i < a.n; i++) {
        double gap = a.p[i].x0 - a.p[i - 1].x1, w = a.p[i].x1 - a.p[i].x0;
        double dh = a.p[i].h - a.p[i - 1].h;
        if (i < a.n - 1) assert_true(w >= 0.3 && w <= 1.0);
        assert_true(fabs(dh) <= 0.1);
        if (k == B2D_TERRAIN_STEPS) assert_true(gap == 0.0);
        else assert_true(gap >= 0.1 - 1e-12 && gap <= 0.2);
      }
    }
  }
}

static void test_height_query(void **st) {
  (void)st;
  b2d_terrain_generate(&a, B2D_TERRAIN_GAPS, 5, 0);
  assert_true(b2d_terrain_height(&a, 0.0) == 0.0);
  for (int i = 1; i < 10; i++) {
    double mid = 0.5 * (a.p[i].x0 + a.p[i].x1);
    assert_true(b2d_terrain_height(&a, mid) == a.p[i].h);
    assert_true(isnan(b2d_terrain_height(&a, a.p[i].x0 - 0.05)));
  }
  assert_true(isnan(b2d_terrain_height(&a, -3.0)));
  assert_true(isnan(b2d_terrain_height(&a, 1e4)));
  assert_true(isnan(b2d_terrain_height(&a, NAN)));
}

/* Contact: the top pushes up; a higher neighbour's side face pushes back;
 * below a lower neighbour's top the nearest point is the corner; a gap's
 * walls push sideways; outside the ground, nothing. */
static void test_contact_geometry(void **st) {
  (void)st;
  tworld_ground(&a, 3, (b2d_platform[]){{-2.0, 1.0, 0.0}, {1.0, 2.0, 0.1}, {2.15, 3.0, 0.0}});
  double d, nx, nz;
  assert_int_equal(b2d_terrain_contact(&a, 0.5, 0.01, &d, &nx, &nz), 0);
  assert_int_equal(b2d_terrain_contact(&a, 0.5, -0.002, &d, &nx, &nz), 1);
  assert_true(fabs(d - 0.002) < 1e-15 && nx == 0.0 && nz == 1.0);
  /* Into the side face of the higher platform from the left. */
  assert_int_equal(b2d_terrain_contact(&a, 1.004, 0.05, &d, &nx, &nz), 1);
  assert_true(fabs(d - 0.004) < 1e-12 && nx == -1.0 && nz == 0.0);
  /* Just under the lower platform's top, by the face: the corner where the
   * face meets the lower top is nearest. */
  assert_int_equal(b2d_terrain_contact(&a, 1.003, -0.004, &d, &nx, &nz), 1);
  assert_true(fabs(d - 0.005) < 1e-12);
  assert_true(fabs(nx + 0.6) < 1e-12 && fabs(nz - 0.8) < 1e-12);
  /* Inside the lower platform next to the higher one: its own top. */
  assert_int_equal(b2d_terrain_contact(&a, 0.999, -0.003, &d, &nx, &nz), 1);
  assert_true(nz == 1.0);
  /* A gap, and the gap's walls far down. */
  assert_int_equal(b2d_terrain_contact(&a, 2.1, -0.5, &d, &nx, &nz), 0);
  assert_int_equal(b2d_terrain_contact(&a, 1.995, -0.5, &d, &nx, &nz), 1);
  assert_true(fabs(d - 0.005) < 1e-12 && nx == 1.0);
  assert_int_equal(b2d_terrain_contact(&a, 2.152, -0.5, &d, &nx, &nz), 1);
  assert_true(nx == -1.0);
  /* Off the ends. */
  assert_int_equal(b2d_terrain_contact(&a, 5.0, -1.0, &d, &nx, &nz), 0);
  assert_int_equal(b2d_terrain_contact(&a, NAN, -1.0, &d, &nx, &nz), 0);
}

/* The grid lookup agrees with a plain scan everywhere. */
static void test_lookup_matches_scan(void **st) {
  (void)st;
  b2d_terrain_generate(&a, B2D_TERRAIN_GAPS, 3, 0);
  for (double x = -2.5; x < 75.0; x += 0.00371) {
    double h = NAN;
    for (int i = 0; i < a.n; i++)
      if (x >= a.p[i].x0 && x < a.p[i].x1) h = a.p[i].h;
    double got = b2d_terrain_height(&a, x);
    assert_true((isnan(h) && isnan(got)) || h == got);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_kind_names),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_same_seed_same_terrain),
      cmocka_unit_test(test_shapes),
      cmocka_unit_test(test_height_query),
      cmocka_unit_test(test_contact_geometry),
      cmocka_unit_test(test_lookup_matches_scan),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
